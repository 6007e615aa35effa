//! Run fe-io's validation cases and assert their checks (as `cargo xtask validate` does).

use std::path::Path;

fn run_case(name: &str) {
    let dir = Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../validation/cases"
    ))
    .join(name);
    let text = std::fs::read_to_string(dir.join("case.toml")).unwrap();
    let case: toml::Table = toml::from_str(&text).unwrap();
    let runner = case["runner"].as_str().unwrap();
    let got = fe_io::validation::run(runner, &dir)
        .expect("fe-io runner")
        .unwrap();
    let checks = case["check"].as_array().unwrap();
    assert!(!checks.is_empty());
    for c in checks {
        let q = c["quantity"].as_str().unwrap();
        let num = |v: &toml::Value| {
            v.as_float()
                .or_else(|| v.as_integer().map(|i| i as f64))
                .unwrap()
        };
        let reference = num(&c["reference"]);
        let tol = num(&c["tolerance"]);
        let relative = c
            .get("relative")
            .and_then(toml::Value::as_bool)
            .unwrap_or(false);
        let value = *got
            .get(q)
            .unwrap_or_else(|| panic!("{name}: runner gave no {q}"));
        let err = (value - reference).abs();
        let allowed = if relative { tol * reference.abs() } else { tol };
        assert!(
            err <= allowed,
            "{name}: {q} = {value}, reference {reference}, tolerance {tol} (relative {relative})"
        );
    }
}

#[test]
fn frame_sections() {
    run_case("fe-io-frame-sections");
}

#[test]
fn plate_s8r() {
    run_case("fe-io-plate-s8r");
}
