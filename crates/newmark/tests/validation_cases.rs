//! Every `validation/cases/newmark-*` case: run it through
//! `newmark::validation::run` and assert its checks.

use std::path::Path;

#[test]
fn newmark_validation_cases_pass() {
    let root = Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../validation/cases"
    ));
    let mut n_cases = 0;
    for entry in std::fs::read_dir(root).unwrap() {
        let dir = entry.unwrap().path();
        let name = dir.file_name().unwrap().to_string_lossy().to_string();
        if !name.starts_with("newmark-") {
            continue;
        }
        let text = std::fs::read_to_string(dir.join("case.toml")).unwrap();
        let case: toml::Table = text.parse().unwrap();
        let runner = case["runner"].as_str().unwrap();
        let got = newmark::validation::run(runner, &dir)
            .expect("a newmark runner")
            .unwrap();
        let checks = case["check"].as_array().unwrap();
        assert!(!checks.is_empty());
        for ch in checks {
            let q = ch["quantity"].as_str().unwrap();
            let reference = ch["reference"].as_float().unwrap();
            let tol = ch["tolerance"].as_float().unwrap();
            let relative = ch
                .get("relative")
                .and_then(|v| v.as_bool())
                .unwrap_or(false);
            let value = got[q];
            let err = if relative {
                ((value - reference) / reference).abs()
            } else {
                (value - reference).abs()
            };
            eprintln!(
                "{name} {q}: {value:.6e} vs {reference:.6e} (error {err:.2e}, tol {tol:.1e})"
            );
            assert!(
                err <= tol,
                "{name} {q}: {value} vs {reference}, error {err} > {tol}"
            );
        }
        n_cases += 1;
    }
    assert!(n_cases >= 1);
    assert!(newmark::validation::run("gear-mesh/x", root).is_none());
}
