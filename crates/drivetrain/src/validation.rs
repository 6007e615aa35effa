//! Validation runners `drivetrain/...` for `cargo xtask validate`.
//!
//! * `drivetrain/fe-modal`: reads `case_dir/<input>` (an `.inp` file named
//!   in `case_dir/input.toml` as `input = "…"`, with `modes = N`), and
//!   returns `f1_hz … fN_hz` of the FE model.
use std::collections::BTreeMap;
use std::path::Path;

use crate::fe_model::FeModel;

/// Run a `drivetrain/...` case; `None` for other runners.
pub fn run(runner: &str, dir: &Path) -> Option<Result<BTreeMap<String, f64>, String>> {
    match runner {
        "drivetrain/fe-modal" => Some(fe_modal(dir)),
        r if r.starts_with("drivetrain/cms-") => crate::validation_cms::run(r, dir),
        _ => None,
    }
}

fn fe_modal(dir: &Path) -> Result<BTreeMap<String, f64>, String> {
    #[derive(serde::Deserialize)]
    struct Input {
        input: String,
        modes: usize,
    }
    let p = dir.join("input.toml");
    let text = std::fs::read_to_string(&p).map_err(|e| format!("{}: {e}", p.display()))?;
    let inp: Input = toml::from_str(&text).map_err(|e| format!("{}: {e}", p.display()))?;
    let model = FeModel::from_inp(&dir.join(&inp.input)).map_err(|e| e.to_string())?;
    let res = model.modal(inp.modes).map_err(|e| e.to_string())?;
    Ok(res
        .frequencies_hz()
        .iter()
        .enumerate()
        .map(|(i, f)| (format!("f{}_hz", i + 1), *f))
        .collect())
}
