//! Runs every `platform/...` validation case and asserts its checks (the same
//! comparison `cargo xtask validate` makes, through fe-core's shared reader).
use std::path::Path;

use fe_core::test_support::cases::{cases_dir, check_all};

#[test]
fn platform_validation_cases_pass() {
    let failures = check_all(
        &cases_dir(env!("CARGO_MANIFEST_DIR")),
        "platform",
        platform::validation::run,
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
    assert!(platform::validation::run("wind-loads/table3-aero", Path::new(".")).is_none());
}
