//! Runs every `wind-loads/...` validation case and asserts its checks (the same
//! comparison `cargo xtask validate` makes, through fe-core's shared reader).
use std::path::Path;

use fe_core::test_support::cases::{cases_dir, check_all};

#[test]
fn wind_loads_validation_cases_pass() {
    let failures = check_all(
        &cases_dir(env!("CARGO_MANIFEST_DIR")),
        "wind-loads",
        wind_loads::validation::run,
    )
    .unwrap();
    assert!(
        failures.is_empty(),
        "failed checks:\n{}",
        failures.join("\n")
    );
}

#[test]
fn foreign_runner_is_not_ours() {
    assert!(wind_loads::validation::run("platform/relative-wind", Path::new(".")).is_none());
}

#[test]
fn turbine_read_from_paper_tables_equals_builtin_sample() {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../validation/reference/paper_tables.toml"
    ))
    .unwrap();
    let tables: toml::Table = toml::from_str(&text).unwrap();
    let t = wind_loads::Turbine::from_table3(tables["table3_turbine"].as_table().unwrap()).unwrap();
    assert_eq!(t, wind_loads::Turbine::paper_1p5mw());
}
