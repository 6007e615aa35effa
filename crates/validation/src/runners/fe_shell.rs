//! Runners `fe-shell/<name>` (`runner = "fe-shell/<name>"` in a case's
//! `case.toml`).
//!
//! | runner | problem | returns |
//! |---|---|---|
//! | `scordelis-lo` | [`fe_shell::problems::scordelis_lo`] | `w_mid_edge` (finest mesh), `w_n<N>` per mesh |
//! | `pinched-cylinder` | [`fe_shell::problems::pinched_cylinder`] | `w_load`, `w_n<N>` |
//! | `pinched-hemisphere` | [`fe_shell::problems::pinched_hemisphere`] | `u_load`, `u_n<N>` |
//! | `twisted-beam` | [`fe_shell::problems::twisted_beam`] | `u_inplane`, `u_outofplane`, per refinement |
//! | `leissa-cantilever` | [`fe_shell::problems::leissa_cantilever`] | `lambda1`…`lambda5` |
//! | `ccx` | modal cross-check of [`fe_shell::problems::ccx_model`] against `ccx_frequencies.toml` | `max_rel_err` (NaN when nothing is compared), `n_compared`, `n_elastic_mismatch`, `f<i>_hz`, `ccx_f<i>_hz`, `n_rigid`, `n_rigid_ccx` |
//!
//! Mesh sizes are read from the optional `[params]` table of `case.toml`
//! (`meshes = [..]`; the ccx runner's `model = ".."`); the geometry and
//! loads of each benchmark are those of docs/theory/shells.md §8.

use fe_shell::ShellOptions;
use fe_shell::model::modal_analysis;
use fe_shell::problems::{self, ccx_model};

use crate::input::as_number;
use crate::{CaseContext, ErrorKind, Quantities};

/// The optional `[params]` table of the case (empty when absent).
fn params(ctx: &CaseContext) -> Result<toml::Table, ErrorKind> {
    Ok(ctx
        .case_toml()?
        .get("params")
        .and_then(|p| p.as_table())
        .cloned()
        .unwrap_or_default())
}

/// `[params] meshes`, or `default` when absent or empty.
fn meshes(ctx: &CaseContext, default: &[usize]) -> Result<Vec<usize>, ErrorKind> {
    Ok(params(ctx)?
        .get("meshes")
        .and_then(|m| m.as_array())
        .map(|a| {
            a.iter()
                .filter_map(|v| v.as_integer())
                .filter(|&v| v > 0)
                .map(|v| v as usize)
                .collect::<Vec<_>>()
        })
        .filter(|v| !v.is_empty())
        .unwrap_or_else(|| default.to_vec()))
}

pub(crate) fn scordelis_lo(ctx: &CaseContext) -> Result<Quantities, ErrorKind> {
    Ok(problems::scordelis_lo(&meshes(ctx, &[4, 8, 16])?)?)
}

pub(crate) fn pinched_cylinder(ctx: &CaseContext) -> Result<Quantities, ErrorKind> {
    Ok(problems::pinched_cylinder(&meshes(ctx, &[8, 16, 32])?)?)
}

pub(crate) fn pinched_hemisphere(ctx: &CaseContext) -> Result<Quantities, ErrorKind> {
    Ok(problems::pinched_hemisphere(&meshes(ctx, &[4, 8, 16])?)?)
}

pub(crate) fn twisted_beam(ctx: &CaseContext) -> Result<Quantities, ErrorKind> {
    Ok(problems::twisted_beam(&meshes(ctx, &[1, 2, 4])?)?)
}

pub(crate) fn leissa_cantilever(ctx: &CaseContext) -> Result<Quantities, ErrorKind> {
    Ok(problems::leissa_cantilever(&meshes(ctx, &[4, 8, 16])?)?)
}

/// `frequencies_hz` of the case's `ccx_frequencies.toml`.
fn read_ccx_frequencies(ctx: &CaseContext) -> Result<Vec<f64>, ErrorKind> {
    let path = ctx.file("ccx_frequencies.toml");
    let t = crate::input::read_toml(&path)?;
    let arr = t
        .get("frequencies_hz")
        .and_then(|v| v.as_array())
        .ok_or_else(|| ErrorKind::input(format!("{}: no frequencies_hz", path.display())))?;
    Ok(arr.iter().filter_map(as_number).collect())
}

pub(crate) fn ccx(ctx: &CaseContext) -> Result<Quantities, ErrorKind> {
    let params = params(ctx)?;
    let model = params
        .get("model")
        .and_then(|v| v.as_str())
        .ok_or_else(|| ErrorKind::input("[params] model missing"))?;
    let (mesh, clamped, modes) = ccx_model(model)?;
    let reference = read_ccx_frequencies(ctx)?;
    let run = modal_analysis(&mesh, &clamped, modes, ShellOptions::default(), 2)?;
    let mut out = Quantities::new();
    let fmax = run
        .frequencies_hz
        .iter()
        .fold(0.0f64, |m, f| m.max(f.abs()));
    // rigid-body modes: |f| below 10⁻³ of the highest computed frequency
    let rigid = |f: f64| f.abs() < 1e-3 * fmax;
    let ours: Vec<f64> = run
        .frequencies_hz
        .iter()
        .copied()
        .filter(|&f| !rigid(f))
        .collect();
    let theirs: Vec<f64> = reference.iter().copied().filter(|&f| !rigid(f)).collect();
    out.insert(
        "n_rigid".into(),
        run.frequencies_hz.iter().filter(|&&f| rigid(f)).count() as f64,
    );
    out.insert(
        "n_rigid_ccx".into(),
        reference.iter().filter(|&&f| rigid(f)).count() as f64,
    );
    let mut errs = Vec::new();
    for (i, (a, b)) in ours.iter().zip(&theirs).enumerate() {
        out.insert(format!("f{}_hz", i + 1), *a);
        out.insert(format!("ccx_f{}_hz", i + 1), *b);
        errs.push(((a - b) / b).abs());
    }
    // NaN when nothing was compared or a pair's error is NaN, so that the
    // check fails (a fold from 0 with `max` would pass both)
    let worst = if errs.is_empty() || errs.iter().any(|e| e.is_nan()) {
        f64::NAN
    } else {
        errs.iter().fold(0.0f64, |m, &e| m.max(e))
    };
    out.insert("n_compared".into(), ours.len().min(theirs.len()) as f64);
    out.insert(
        "n_elastic_mismatch".into(),
        ours.len().abs_diff(theirs.len()) as f64,
    );
    out.insert("max_rel_err".into(), worst);
    Ok(out)
}
