//! Every validation case of the leaf crates, run through the registry and
//! evaluated as `cargo xtask validate` does (the `drivetrain/...` cases take
//! minutes and run in `cargo xtask validate` only).
use std::path::Path;

use validation::case::{self, cases_dir};
use validation::{CaseContext, ErrorKind, check_all};

fn assert_cases_pass(prefix: &str) {
    let failures = check_all(&cases_dir(env!("CARGO_MANIFEST_DIR")), prefix).unwrap();
    assert!(
        failures.is_empty(),
        "{prefix}: failed checks:\n{}",
        failures.join("\n")
    );
}

#[test]
fn fe_beam_cases_pass() {
    assert_cases_pass("fe-beam");
}

#[test]
fn fe_io_cases_pass() {
    assert_cases_pass("fe-io");
}

#[test]
fn fe_shell_cases_pass() {
    assert_cases_pass("fe-shell");
}

#[test]
fn gear_mesh_cases_pass() {
    assert_cases_pass("gear-mesh");
}

#[test]
fn newmark_cases_pass() {
    assert_cases_pass("newmark");
}

#[test]
fn wind_loads_cases_pass() {
    assert_cases_pass("wind-loads");
}

#[test]
fn platform_cases_pass() {
    assert_cases_pass("platform");
}

#[test]
fn cms_cases_pass() {
    assert_cases_pass("cms");
}

#[test]
fn every_case_names_a_registered_runner() {
    let root = cases_dir(env!("CARGO_MANIFEST_DIR"));
    let dirs = case::case_dirs(&root, None).unwrap();
    assert!(dirs.len() > 30, "{dirs:?}");
    for dir in dirs {
        let c = case::load(&dir).unwrap();
        assert!(
            validation::find(&c.runner).is_some(),
            "{}: runner {} is not registered",
            dir.display(),
            c.runner
        );
    }
}

#[test]
fn an_unknown_runner_is_a_typed_error() {
    let ctx = CaseContext::new(Path::new("."), "gear-mesh/nope");
    let e = validation::run(&ctx).unwrap_err();
    assert!(matches!(*e.kind, ErrorKind::UnknownRunner), "{e:?}");
    assert_eq!(e.runner, "gear-mesh/nope");
    assert_eq!(e.case, Path::new("."));
}

#[test]
fn a_missing_case_file_names_its_path() {
    let dir = std::env::temp_dir().join("flexdrive-validation-no-such-case");
    let e = validation::run(&CaseContext::new(&dir, "newmark/forced-sdof")).unwrap_err();
    match &*e.kind {
        ErrorKind::Read { path, .. } => assert_eq!(path, &dir.join("case.toml")),
        other => panic!("{other:?}"),
    }
    let chain = validation::error_chain(&e);
    assert!(chain.contains("newmark/forced-sdof"), "{chain}");
    assert!(chain.contains("case.toml"), "{chain}");
}

#[test]
fn runner_names_are_unique() {
    let mut names: Vec<&str> = validation::RUNNERS.iter().map(|r| r.name).collect();
    names.sort_unstable();
    let n = names.len();
    names.dedup();
    assert_eq!(names.len(), n);
}
