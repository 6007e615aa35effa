//! Runs every `validation/cases/cms-*` case and asserts its checks.
use fe_core::test_support::cases;

#[test]
fn cms_validation_cases_pass() {
    let dir = cases::cases_dir(env!("CARGO_MANIFEST_DIR"));
    let failures = cases::check_all(&dir, "cms", cms::validation::run).unwrap();
    assert!(failures.is_empty(), "{failures:#?}");
}
