//! Validation runners `drivetrain/cms-...`: Craig–Bampton reduction of
//! shell and beam components built from `fe-shell` / `fe-beam` (owned by
//! the CMS work; composed here because `cms` may not depend on element crates).
use std::collections::BTreeMap;
use std::path::Path;

/// Run a `drivetrain/cms-...` case; `None` for other runners.
pub fn run(_runner: &str, _dir: &Path) -> Option<Result<BTreeMap<String, f64>, String>> {
    None
}
