//! Runners `newmark/...`. Each reads its inputs from the case's `case.toml`
//! (`[parameters]`) and returns the computed quantities; the checks
//! (reference, tolerance, provenance) live in the same file.
//!
//! * `newmark/forced-sdof`: forced damped SDOF from rest, average
//!   acceleration; returns `x_end_m`, `v_end_m_per_s`, `peak_abs_x_m` and
//!   `observed_order` (from runs at Δt, Δt/2, Δt/4, no reference needed).
//! * `newmark/spectral-radius`: spectral radius of the one-step map at
//!   `omega_dt` for HHT-α (α = −0.05, −0.1, −0.2), generalized-α
//!   (ρ∞ = 0, 0.5, 0.8) and average acceleration.

use faer::Mat;
use newmark::{
    Channel, DenseSystem, InitialState, NewmarkError, NewmarkIntegrator, RunOptions, Scheme,
    amplification_spectral_radius, simulate,
};

use crate::input::number;
use crate::{CaseContext, ErrorKind, Quantities};

pub(crate) fn forced_sdof(ctx: &CaseContext) -> Result<Quantities, ErrorKind> {
    let p = ctx.case_table("parameters")?;
    let m = number(&p, "parameters", "mass_kg")?;
    let k = number(&p, "parameters", "stiffness_n_per_m")?;
    let zeta = number(&p, "parameters", "damping_ratio")?;
    let f0 = number(&p, "parameters", "force_amplitude_n")?;
    let w = number(&p, "parameters", "forcing_omega_rad_per_s")?;
    let t_end = number(&p, "parameters", "t_end_s")?;
    let dt = number(&p, "parameters", "dt_s")?;
    let c = 2.0 * zeta * (k * m).sqrt();
    let run = |dt: f64| -> Result<(f64, f64, f64), NewmarkError> {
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
    Ok(Quantities::from([
        ("x_end_m".to_string(), x1),
        ("v_end_m_per_s".to_string(), v1),
        ("peak_abs_x_m".to_string(), peak),
        ("observed_order".to_string(), order),
    ]))
}

pub(crate) fn spectral_radius(ctx: &CaseContext) -> Result<Quantities, ErrorKind> {
    let p = ctx.case_table("parameters")?;
    let wdt = number(&p, "parameters", "omega_dt")?;
    let mut out = Quantities::new();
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
