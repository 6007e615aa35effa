//! Validation-case runners of fe-io (see `validation/cases/fe-io-*`).

use std::collections::BTreeMap;
use std::path::Path;

/// Run the fe-io runner `runner` on `case_dir`; `None` when the runner is not fe-io's.
pub fn run(runner: &str, case_dir: &Path) -> Option<Result<BTreeMap<String, f64>, String>> {
    let _ = case_dir;
    if !runner.starts_with("fe-io/") {
        return None;
    }
    Some(Err(format!("unknown fe-io runner {runner}")))
}
