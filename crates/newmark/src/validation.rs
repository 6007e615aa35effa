//! Validation runners (`cargo xtask validate`): runner names start with
//! `newmark/`.

use std::collections::BTreeMap;
use std::path::Path;

/// Run the validation case in `case_dir` if `runner` is one of this crate's;
/// `None` otherwise.
pub fn run(runner: &str, case_dir: &Path) -> Option<Result<BTreeMap<String, f64>, String>> {
    let _ = case_dir;
    if !runner.starts_with("newmark/") {
        return None;
    }
    Some(Err(format!("unknown newmark runner {runner}")))
}
