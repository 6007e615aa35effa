//! Runner `drivetrain/time-step`: the time step as an accuracy choice
//! (issue 18): li2019 (reduced) under the case's excitations, integrated
//! with average acceleration and HHT-α at several steps, against a run with
//! a much smaller step.
//!
//! Every run records at the same output interval (the case's
//! `output_interval_s`, a multiple of every step), so that sampling affects
//! all amplitudes alike. The amplitude of a channel is half its
//! peak-to-peak after `skip_s`. The error of a run is the largest
//! |a − a_ref| / a_ref over the gear DOFs whose reference amplitude is at
//! least 1e-3 of the largest gear amplitude of the same kind (translations,
//! rotations): smaller ones are round-off-sized side effects.
//!
//! Quantities: `err_<scheme>_<dt>` (relative; `<scheme>` is `newmark` or
//! `hht<α>`, `<dt>` in s as written in the case); for average acceleration
//! at the two smallest steps h₁ < h₂ `ratio_newmark` = err(h₂)/err(h₁),
//! `ratio_second_order` = (h₂² − h_ref²)/(h₁² − h_ref²) (what a
//! second-order scheme gives against a reference of step h_ref) and their
//! ratio `ratio_newmark_over_second_order`; `n_compared` (gear DOFs
//! compared) and `ref_steps`.

use drivetrain::config::{IntegratorConfig, LoadedConfig};
use drivetrain::model::{Drivetrain, LinearModel, ModelKind};
use drivetrain::simulate::{ExcitationSet, SimOptions, simulate};
use rayon::prelude::*;

use crate::{CaseContext, ErrorKind, Quantities};

#[derive(serde::Deserialize)]
struct Input {
    /// Excitations (`simulate --excitation` syntax).
    excitation: String,
    /// Simulated time (s).
    duration_s: f64,
    /// Start-up transient left out of the amplitudes (s).
    skip_s: f64,
    /// Step of the reference run (s).
    reference_dt_s: f64,
    /// Steps compared (s), ascending.
    dts_s: Vec<f64>,
    /// HHT-α parameters compared besides average acceleration.
    hht_alphas: Vec<f64>,
    /// Output interval of every run (s).
    output_interval_s: f64,
}

/// Gear-DOF amplitudes `(name, is_rotation, amplitude)` of one run.
type Amplitudes = Vec<(String, bool, f64)>;

/// Half the peak-to-peak after `skip_s` of every gear DOF channel of a run
/// of `model` with step `h` (s) and scheme `scheme`.
fn gear_amplitudes(
    dt: &Drivetrain,
    model: &LinearModel,
    base: &SimOptions,
    h: f64,
    scheme: IntegratorConfig,
    interval: f64,
) -> Result<Amplitudes, ErrorKind> {
    let every = (interval / h).round();
    if every < 1.0 || (every * h - interval).abs() > 1e-9 * interval {
        return Err(ErrorKind::input(format!(
            "output_interval_s {interval} is not a multiple of the step {h}"
        )));
    }
    let mut o = base.clone();
    o.dt_s = h;
    o.output_every = every as usize;
    o.integrator = scheme;
    let r = simulate(dt, model, &o, &mut |_| {})?;
    let k0 = r.first_after(o.skip_s);
    let gears: Vec<&str> = dt
        .named
        .iter()
        .filter(|n| n.gear)
        .map(|n| n.name.as_str())
        .collect();
    Ok(r.names
        .iter()
        .zip(&r.channels)
        .filter_map(|(name, x)| {
            let (node, dof) = name.rsplit_once('.')?;
            if !gears.contains(&node) {
                return None;
            }
            let x = x.get(k0..)?;
            let (lo, hi) = x
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
                    (a.min(v), b.max(v))
                });
            Some((name.clone(), dof.starts_with("theta"), 0.5 * (hi - lo)))
        })
        .collect())
}

/// The largest relative amplitude error of `run` against `reference` over
/// the gear DOFs above 1e-3 of their kind's largest reference amplitude,
/// and how many were compared.
fn worst_error(reference: &Amplitudes, run: &Amplitudes) -> (f64, usize) {
    let largest = |rot: bool| {
        reference
            .iter()
            .filter(|a| a.1 == rot)
            .fold(0.0f64, |m, a| m.max(a.2))
    };
    let (lt, lr) = (largest(false), largest(true));
    let mut worst = 0.0f64;
    let mut n = 0;
    for (a, b) in reference.iter().zip(run) {
        let floor = 1e-3 * if a.1 { lr } else { lt };
        if a.2 > floor && a.2 > 0.0 {
            worst = worst.max((b.2 - a.2).abs() / a.2);
            n += 1;
        }
    }
    (worst, n)
}

/// Run the case of `ctx`.
pub(crate) fn run(ctx: &CaseContext) -> Result<Quantities, ErrorKind> {
    let inp: Input = ctx.section("input")?;
    let cfg = LoadedConfig::builtin()?;
    let dt = Drivetrain::build(&cfg)?;
    let red = dt.model(ModelKind::Reduced)?;
    let mut base = SimOptions::from_config(&dt.config, ExcitationSet::parse(&inp.excitation)?);
    base.duration_s = inp.duration_s;
    base.skip_s = inp.skip_s;
    let newmark = IntegratorConfig::AverageAcceleration;
    let reference = gear_amplitudes(
        &dt,
        &red,
        &base,
        inp.reference_dt_s,
        newmark,
        inp.output_interval_s,
    )?;
    let schemes: Vec<IntegratorConfig> = std::iter::once(newmark)
        .chain(inp.hht_alphas.iter().map(|&a| IntegratorConfig::Hht(a)))
        .collect();
    let jobs: Vec<(IntegratorConfig, f64)> = schemes
        .iter()
        .flat_map(|&s| inp.dts_s.iter().map(move |&h| (s, h)))
        .collect();
    let errors: Vec<(IntegratorConfig, f64, f64, usize)> = jobs
        .par_iter()
        .map(|&(s, h)| {
            let a = gear_amplitudes(&dt, &red, &base, h, s, inp.output_interval_s)?;
            let (e, n) = worst_error(&reference, &a);
            Ok((s, h, e, n))
        })
        .collect::<Result<_, ErrorKind>>()?;
    let mut out = Quantities::new();
    for (s, h, e, _) in &errors {
        out.insert(format!("err_{}_{h}", s.label()), *e);
    }
    let compared = errors.iter().map(|x| x.3).max().unwrap_or(0);
    out.insert("n_compared".into(), compared as f64);
    // second order: e(h) = C (h² − h_ref²), the reference's own error
    // included, so e(h₂)/e(h₁) = (h₂² − h_ref²)/(h₁² − h_ref²)
    let nm: Vec<(f64, f64)> = errors
        .iter()
        .filter(|x| x.0 == newmark)
        .map(|x| (x.1, x.2))
        .collect();
    if let [(h1, e1), (h2, e2), ..] = nm.as_slice() {
        let hr = inp.reference_dt_s;
        let theory = (h2 * h2 - hr * hr) / (h1 * h1 - hr * hr);
        out.insert("ratio_newmark".into(), e2 / e1);
        out.insert("ratio_second_order".into(), theory);
        out.insert("ratio_newmark_over_second_order".into(), e2 / e1 / theory);
    }
    out.insert(
        "ref_steps".into(),
        (inp.duration_s / inp.reference_dt_s).round(),
    );
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn worst_error_skips_the_negligible_dofs() {
        let r = vec![
            ("a.x".to_string(), false, 1.0),
            ("a.z".to_string(), false, 1e-6),
            ("a.theta_z".to_string(), true, 2.0),
        ];
        let mut b = r.clone();
        b[0].2 = 1.01;
        b[1].2 = 5e-6; // 400 % off, but below 1e-3 of the largest translation
        b[2].2 = 1.9;
        let (e, n) = worst_error(&r, &b);
        assert!((e - 0.05).abs() < 1e-12, "{e}");
        assert_eq!(n, 2);
    }
}
