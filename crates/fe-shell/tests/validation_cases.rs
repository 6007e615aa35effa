//! Runs every `validation/cases/fe-shell-*` case through
//! `fe_shell::validation::run` and asserts its `[[check]]`s, exactly as
//! `cargo xtask validate` does.

use std::path::PathBuf;

#[test]
fn all_fe_shell_cases_pass_their_checks() {
    let root = PathBuf::from(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../validation/cases"
    ));
    let mut n_cases = 0;
    let mut failures = Vec::new();
    let mut dirs: Vec<_> = std::fs::read_dir(&root)
        .unwrap()
        .filter_map(|e| e.ok())
        .map(|e| e.path())
        .filter(|p| {
            p.file_name()
                .and_then(|n| n.to_str())
                .is_some_and(|n| n.starts_with("fe-shell-"))
        })
        .collect();
    dirs.sort();
    for dir in dirs {
        let text = std::fs::read_to_string(dir.join("case.toml")).unwrap();
        let case: toml::Table = text.parse().unwrap();
        let runner = case["runner"].as_str().unwrap();
        let out = fe_shell::validation::run(runner, &dir)
            .expect("fe-shell runner")
            .unwrap_or_else(|e| panic!("{}: {e}", dir.display()));
        n_cases += 1;
        for c in case["check"].as_array().unwrap() {
            let q = c["quantity"].as_str().unwrap();
            let reference = c["reference"].as_float().unwrap();
            let tol = c["tolerance"].as_float().unwrap();
            let rel = c.get("relative").and_then(|v| v.as_bool()).unwrap_or(false);
            let got = *out
                .get(q)
                .unwrap_or_else(|| panic!("{}: no quantity {q}", dir.display()));
            let err = if rel {
                ((got - reference) / reference).abs()
            } else {
                (got - reference).abs()
            };
            println!(
                "{}: {q} = {got:.6e} (ref {reference:.6e}, err {err:.3e}, tol {tol})",
                dir.display()
            );
            if err > tol {
                failures.push(format!(
                    "{}: {q} = {got} vs {reference} (err {err} > {tol})",
                    dir.display()
                ));
            }
        }
    }
    assert!(n_cases >= 5, "found only {n_cases} fe-shell cases");
    assert!(failures.is_empty(), "{failures:#?}");
}
