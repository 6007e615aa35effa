//! Validation runners for `cargo xtask validate`; runner names start with
//! `newmark/`. Each reads its inputs from the case's `case.toml`
//! (`[parameters]`) and returns the computed quantities; the checks
//! (reference, tolerance, provenance) live in the same file.
//!
//! * `newmark/forced-sdof`: forced damped SDOF from rest, average
//!   acceleration; returns `x_end_m`, `v_end_m_per_s`, `peak_abs_x_m` and
//!   `observed_order` (from runs at Δt, Δt/2, Δt/4, no reference needed).
//! * `newmark/spectral-radius`: spectral radius of the one-step map at
//!   `omega_dt` for HHT-α (α = −0.05, −0.1, −0.2), generalized-α
//!   (ρ∞ = 0, 0.5, 0.8) and average acceleration.

use std::collections::BTreeMap;
use std::path::Path;

use faer::Mat;

use crate::dense::DenseSystem;
use crate::driver::{Channel, InitialState, RunOptions, simulate};
use crate::error::{NewmarkError, Result};
use crate::scheme::{NewmarkIntegrator, Scheme, amplification_spectral_radius};

/// Run the validation case in `case_dir` if `runner` is one of this crate's;
/// `None` otherwise.
pub fn run(runner: &str, case_dir: &Path) -> Option<Result<BTreeMap<String, f64>, String>> {
    if !runner.starts_with("newmark/") {
        return None;
    }
    let out = match runner {
        "newmark/forced-sdof" => forced_sdof(case_dir),
        "newmark/spectral-radius" => spectral_radius(case_dir),
        other => Err(NewmarkError::Validation {
            case: case_dir.display().to_string(),
            message: format!("unknown newmark runner {other}"),
        }),
    };
    Some(out.map_err(|e| e.to_string()))
}

fn parameters(case_dir: &Path) -> Result<toml::Table> {
    let path = case_dir.join("case.toml");
    let err = |message: String| NewmarkError::Validation {
        case: path.display().to_string(),
        message,
    };
    let text = std::fs::read_to_string(&path).map_err(|e| err(format!("cannot read: {e}")))?;
    let table: toml::Table = text
        .parse()
        .map_err(|e| err(format!("invalid TOML: {e}")))?;
    match table.get("parameters") {
        Some(toml::Value::Table(t)) => Ok(t.clone()),
        _ => Err(err("missing [parameters] table".into())),
    }
}

fn number(p: &toml::Table, key: &str, case_dir: &Path) -> Result<f64> {
    match p.get(key) {
        Some(toml::Value::Float(x)) => Ok(*x),
        Some(toml::Value::Integer(i)) => Ok(*i as f64),
        _ => Err(NewmarkError::Validation {
            case: case_dir.display().to_string(),
            message: format!("[parameters] needs a number `{key}`"),
        }),
    }
}

fn forced_sdof(case_dir: &Path) -> Result<BTreeMap<String, f64>> {
    let p = parameters(case_dir)?;
    let m = number(&p, "mass_kg", case_dir)?;
    let k = number(&p, "stiffness_n_per_m", case_dir)?;
    let zeta = number(&p, "damping_ratio", case_dir)?;
    let f0 = number(&p, "force_amplitude_n", case_dir)?;
    let w = number(&p, "forcing_omega_rad_per_s", case_dir)?;
    let t_end = number(&p, "t_end_s", case_dir)?;
    let dt = number(&p, "dt_s", case_dir)?;
    let c = 2.0 * zeta * (k * m).sqrt();
    let run = |dt: f64| -> Result<(f64, f64, f64)> {
        let mut sys = DenseSystem::new(
            Mat::from_fn(1, 1, |_, _| m),
            Mat::from_fn(1, 1, |_, _| c),
            Mat::from_fn(1, 1, |_, _| k),
            Box::new(move |t, f| f[0] = f0 * (w * t).sin()),
        )?;
        let mut integ = NewmarkIntegrator::new(Scheme::AverageAcceleration)?;
        let opts = RunOptions {
            dt,
            n_steps: (t_end / dt).round() as usize,
            ..Default::default()
        };
        let mut ch = [Channel::displacement("x", 0)];
        let r = simulate(
            &mut sys,
            &mut integ,
            &InitialState::at_rest(1),
            &opts,
            &mut ch,
        )?;
        let peak = r.channels[0].iter().fold(0.0f64, |s, x| s.max(x.abs()));
        Ok((r.final_state.u[0], r.final_state.v[0], peak))
    };
    let (x1, v1, peak) = run(dt)?;
    let (x2, _, _) = run(dt / 2.0)?;
    let (x4, _, _) = run(dt / 4.0)?;
    let order = ((x1 - x2).abs() / (x2 - x4).abs()).log2();
    Ok(BTreeMap::from([
        ("x_end_m".to_string(), x1),
        ("v_end_m_per_s".to_string(), v1),
        ("peak_abs_x_m".to_string(), peak),
        ("observed_order".to_string(), order),
    ]))
}

fn spectral_radius(case_dir: &Path) -> Result<BTreeMap<String, f64>> {
    let p = parameters(case_dir)?;
    let wdt = number(&p, "omega_dt", case_dir)?;
    let mut out = BTreeMap::new();
    for alpha in [-0.05, -0.1, -0.2] {
        out.insert(
            format!("rho_hht_alpha_{alpha}"),
            amplification_spectral_radius(Scheme::Hht { alpha }, wdt, 0.0)?,
        );
    }
    for rho_inf in [0.0, 0.5, 0.8] {
        out.insert(
            format!("rho_generalized_alpha_{rho_inf:.1}"),
            amplification_spectral_radius(Scheme::GeneralizedAlpha { rho_inf }, wdt, 0.0)?,
        );
    }
    out.insert(
        "rho_average_acceleration".into(),
        amplification_spectral_radius(Scheme::AverageAcceleration, wdt, 0.0)?,
    );
    Ok(out)
}
