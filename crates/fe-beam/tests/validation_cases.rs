//! Runs every `fe-beam/...` validation case and asserts its checks
//! (references and tolerances live in `validation/cases/fe-beam-*/case.toml`).
use fe_core::test_support::cases::{cases_dir, check_all};

#[test]
fn fe_beam_validation_cases_pass() {
    let failures = check_all(
        &cases_dir(env!("CARGO_MANIFEST_DIR")),
        "fe-beam",
        fe_beam::validation::run,
    )
    .unwrap();
    assert!(
        failures.is_empty(),
        "failed checks:\n{}",
        failures.join("\n")
    );
}
