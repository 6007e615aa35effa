//! Full-versus-reduced verification of a Craig–Bampton reduction
//! (docs/theory/craig-bampton.md §8): frequency convergence from above as modes
//! are added, exactness of the static response to interface loads, and
//! recovery of the full displacement. Used by the `cms/…` validation
//! runners and by `drivetrain`'s `drivetrain/cms-…` runners (shell and beam
//! components), so both apply the same checks.

use fe_core::linalg::norm;
use fe_core::linalg::static_solve;
use fe_core::modal::{ModalOptions, solve_modes};
use fe_core::{CscMatrix, Substructure};

use crate::craig_bampton::{CbOptions, CraigBampton};
use crate::error::{CmsError, Result};

/// Result of [`convergence_study`].
#[derive(Debug, Clone, Default)]
pub struct Study {
    /// The full model's lowest frequencies (Hz).
    pub full_hz: Vec<f64>,
    /// Per mode count: `(n_k, reduced frequencies (Hz), largest relative error)`.
    pub reduced: Vec<(usize, Vec<f64>, f64)>,
    /// Every reduced frequency is ≥ the full one and non-increasing in n_k
    /// (within a relative `slack`).
    pub monotone_from_above: bool,
    /// Worst violation of the monotonicity, relative (≤ 0 when monotone).
    pub worst_violation: f64,
    /// ‖u_b,reduced − u_b,full‖ / ‖u_b,full‖ for loads on the interface DOFs.
    pub static_interface_error: f64,
    /// ‖T x − u_full‖ / ‖u_full‖ over all component DOFs for the same load.
    pub recovery_error: f64,
    /// Reduced size at the last mode count.
    pub n_reduced: usize,
}

fn keep(n: usize, fixed: &[usize]) -> Vec<usize> {
    let mut f = vec![false; n];
    for &d in fixed {
        if d < n {
            f[d] = true;
        }
    }
    (0..n).filter(|&i| !f[i]).collect()
}

/// Compare the full component `(k, m)` with its Craig–Bampton reductions
/// onto `boundary` for each of `mode_counts` (ascending), over the lowest
/// `n_freq` frequencies. DOFs in `fixed` (a subset of `boundary`) are held
/// at zero in both models (so that both are supported); the remaining
/// boundary DOFs are free in both. The static check loads every free
/// boundary DOF (requires the held model to be positive definite).
pub fn convergence_study(
    k: &CscMatrix,
    m: &CscMatrix,
    boundary: &[usize],
    fixed: &[usize],
    mode_counts: &[usize],
    n_freq: usize,
    slack: f64,
) -> Result<Study> {
    let n = k.nrows();
    if fixed.iter().any(|d| !boundary.contains(d)) {
        return Err(CmsError::Invalid("fixed DOFs must be boundary DOFs".into()));
    }
    let kept = keep(n, fixed);
    let kf = k.submatrix(&kept, &kept);
    let mf = m.submatrix(&kept, &kept);
    let full = solve_modes(&kf, &mf, &ModalOptions::with_modes(n_freq))
        .map_err(CmsError::core("full model modes"))?;
    let full_hz = full.frequencies_hz();
    let mut study = Study {
        full_hz: full_hz.clone(),
        monotone_from_above: true,
        worst_violation: f64::NEG_INFINITY,
        ..Default::default()
    };
    let fixed_r: Vec<usize> = fixed
        .iter()
        .filter_map(|d| boundary.iter().position(|b| b == d))
        .collect();
    let fmax = full_hz.iter().fold(0.0f64, |a, v| a.max(v.abs()));
    let mut prev: Option<Vec<f64>> = None;
    let mut last: Option<CraigBampton> = None;
    let max_nk = mode_counts.iter().copied().max().unwrap_or(0);
    let all = CraigBampton::reduce(k, m, boundary, &CbOptions::with_modes(max_nk))?;
    for &nk in mode_counts {
        let cb = all.truncated(nk.min(all.fixed_interface_eigenvalues().len()))?;
        let nr = cb.n_reduced();
        let rk = keep(nr, &fixed_r);
        let kr = cb.reduced_stiffness().submatrix(&rk, &rk);
        let mr = cb.reduced_mass().submatrix(&rk, &rk);
        let want = n_freq.min(rk.len());
        let red = solve_modes(
            &kr,
            &mr,
            &ModalOptions {
                dense: Some(true),
                ..ModalOptions::with_modes(want)
            },
        )
        .map_err(CmsError::core(format!("reduced model modes (n_k = {nk})")))?;
        let f = red.frequencies_hz();
        let mut worst = 0.0f64;
        for (j, (&fr, &ff)) in f.iter().zip(&full_hz).enumerate() {
            // relative to the frequency itself; rigid-body modes (≈ 0 Hz)
            // relative to the highest frequency compared
            let elastic = ff > 1e-6 * fmax;
            let scale = if elastic {
                ff
            } else {
                fmax.max(f64::MIN_POSITIVE)
            };
            worst = worst.max(((fr - ff) / scale).abs());
            let below = (ff - fr) / scale; // > 0: reduced below full
            study.worst_violation = study.worst_violation.max(below);
            if below > slack {
                study.monotone_from_above = false;
            }
            if let Some(p) = &prev {
                if let Some(&fp) = p.get(j) {
                    let up = (fr - fp) / scale;
                    study.worst_violation = study.worst_violation.max(up);
                    if up > slack {
                        study.monotone_from_above = false;
                    }
                }
            }
        }
        if f.len() < full_hz.len() {
            worst = f64::INFINITY;
        }
        study.reduced.push((nk, f.clone(), worst));
        prev = Some(f);
        study.n_reduced = nr;
        last = Some(cb);
    }
    // static response to interface loads
    let cb = last.ok_or_else(|| CmsError::Invalid("no mode counts given".into()))?;
    let mut f_full = vec![0.0; n];
    let dscale = k.diag().iter().fold(0.0f64, |a, v| a.max(v.abs()));
    for (j, &b) in boundary.iter().enumerate() {
        if !fixed.contains(&b) {
            f_full[b] = dscale * 1e-6 * ((j as f64 + 1.0) * 0.7).sin();
        }
    }
    let fk: Vec<f64> = kept.iter().map(|&i| f_full[i]).collect();
    let uk = static_solve(&kf, &fk).map_err(CmsError::core("full static solve"))?;
    let mut u = vec![0.0; n];
    for (&i, v) in kept.iter().zip(uk) {
        u[i] = v;
    }
    let nr = cb.n_reduced();
    let rk = keep(nr, &fixed_r);
    let mut fr = vec![0.0; nr];
    for (j, &b) in boundary.iter().enumerate() {
        fr[j] = f_full[b];
    }
    let frk: Vec<f64> = rk.iter().map(|&i| fr[i]).collect();
    let krk = cb.reduced_stiffness().submatrix(&rk, &rk);
    let xk = static_solve(&krk, &frk).map_err(CmsError::core("reduced static solve"))?;
    let mut x = vec![0.0; nr];
    for (&i, v) in rk.iter().zip(xk) {
        x[i] = v;
    }
    let ub: Vec<f64> = boundary.iter().map(|&b| u[b]).collect();
    let db: Vec<f64> = boundary
        .iter()
        .enumerate()
        .map(|(j, &b)| x[j] - u[b])
        .collect();
    study.static_interface_error = norm(&db) / norm(&ub).max(f64::MIN_POSITIVE);
    let rec = cb.recover(&x).map_err(CmsError::core("recovery"))?;
    let d: Vec<f64> = rec.iter().zip(&u).map(|(a, b)| a - b).collect();
    study.recovery_error = norm(&d) / norm(&u).max(f64::MIN_POSITIVE);
    Ok(study)
}
