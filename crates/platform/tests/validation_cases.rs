//! Runs every `validation/cases/platform-*` case and asserts its checks
//! (the same comparison `cargo xtask validate` makes).

use std::path::{Path, PathBuf};

fn cases_dir() -> PathBuf {
    Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../validation/cases"
    ))
    .to_path_buf()
}

fn as_f64(v: &toml::Value) -> Option<f64> {
    match v {
        toml::Value::Float(x) => Some(*x),
        toml::Value::Integer(i) => Some(*i as f64),
        _ => None,
    }
}

#[test]
fn platform_validation_cases_pass() {
    let mut dirs: Vec<PathBuf> = std::fs::read_dir(cases_dir())
        .unwrap()
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| {
            p.file_name()
                .and_then(|n| n.to_str())
                .is_some_and(|n| n.starts_with("platform-"))
        })
        .collect();
    dirs.sort();
    assert!(
        !dirs.is_empty(),
        "expected the platform cases, found {dirs:?}"
    );
    let mut failures = Vec::new();
    let mut n_checks = 0;
    for dir in &dirs {
        let case: toml::Table =
            toml::from_str(&std::fs::read_to_string(dir.join("case.toml")).unwrap()).unwrap();
        let runner = case["runner"].as_str().unwrap();
        let out = platform::validation::run(runner, dir)
            .expect("runner belongs to platform")
            .unwrap_or_else(|e| panic!("{}: {e}", dir.display()));
        for check in case["check"].as_array().unwrap() {
            let q = check["quantity"].as_str().unwrap();
            let reference = as_f64(&check["reference"]).unwrap();
            let tol = as_f64(&check["tolerance"]).unwrap();
            let relative = check
                .get("relative")
                .and_then(|r| r.as_bool())
                .unwrap_or(false);
            let got = *out
                .get(q)
                .unwrap_or_else(|| panic!("{}: runner did not return {q}", dir.display()));
            let err = if relative {
                ((got - reference) / reference).abs()
            } else {
                (got - reference).abs()
            };
            n_checks += 1;
            println!(
                "{:40} {q:40} got {got:.6e} ref {reference:.6e} err {err:.2e} (tol {tol:.1e})",
                dir.file_name().unwrap().to_string_lossy()
            );
            if err.is_nan() || err > tol {
                failures.push(format!(
                    "{}: {q} = {got} vs {reference} (err {err}, tol {tol})",
                    dir.display()
                ));
            }
        }
    }
    assert!(n_checks >= 4);
    assert!(
        failures.is_empty(),
        "failed checks:\n{}",
        failures.join("\n")
    );
}

#[test]
fn foreign_runner_is_not_ours() {
    assert!(platform::validation::run("wind-loads/table3-aero", Path::new(".")).is_none());
}
