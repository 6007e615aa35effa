//! Runner `drivetrain/lifetime`: the design outputs of the li2019 built-in
//! (case section `[parameters]`).
//!
//! Quantities:
//! * `sun_planet_ft_over_torque_balance`: the planets' mean transverse
//!   tangential force of the stage-1 sun–planet meshes (from the recorded
//!   mesh forces, [`drivetrain::rating`]) over the sun's torque balance
//!   `T_rotor z_s / (z_s + z_r) / (planets · d_s / 2)` (held ring, no
//!   losses), in a run under the mean torque with the mesh stiffness
//!   varying; `k_gamma_stage1`, the largest planet's share over the mean;
//! * a lifetime set ([`drivetrain::lifetime`]) of the case's wind bins ×
//!   seeds: `life_<kind>_<component>` (damage over the design life of every
//!   gear flank, tooth root and bearing), `l10h_<bearing>` and
//!   `p_eq_n_<bearing>`, `lifetime_cases`, `operating_fraction`.
use drivetrain::config::LoadedConfig;
use drivetrain::lifetime::{LifetimeSpec, WindBins, collect, merge, run};
use drivetrain::model::{Drivetrain, LinearModel, ModelKind};
use drivetrain::simulate::{ExcitationSet, SimOptions, simulate};

use crate::{CaseContext, ErrorKind, Quantities};

#[derive(serde::Deserialize)]
struct Input {
    check_duration_s: f64,
    check_skip_s: f64,
    wind_m_s: Vec<f64>,
    bin_width_m_s: f64,
    weibull_scale_m_s: f64,
    weibull_shape: f64,
    seeds: u64,
    duration_s: f64,
    skip_s: f64,
    design_life_years: f64,
}

/// Run the case of `ctx`.
pub(crate) fn run_case(ctx: &CaseContext) -> Result<Quantities, ErrorKind> {
    let inp: Input = ctx.section("parameters")?;
    let cfg = LoadedConfig::builtin()?;
    let dt = Drivetrain::build(&cfg)?;
    let model = dt.model(ModelKind::Reduced)?;
    let mut out = Quantities::new();
    torque_balance(&cfg, &dt, &model, &inp, &mut out)?;
    lifetime(&cfg, &dt, &model, &inp, &mut out)?;
    Ok(out)
}

fn torque_balance(
    cfg: &LoadedConfig,
    dt: &Drivetrain,
    model: &LinearModel,
    inp: &Input,
    out: &mut Quantities,
) -> Result<(), ErrorKind> {
    let tvms = ExcitationSet::parse("tvms")?;
    let mut o = SimOptions::from_config(&cfg.model, tvms);
    o.duration_s = inp.check_duration_s;
    o.skip_s = inp.check_skip_s;
    let r = simulate(dt, model, &o, &mut |_| {})?;
    let f = drivetrain::rating::evaluate(dt, &r, &o)?;
    let st = &cfg.model.stages[0];
    let (sun, ring) = match (&st.sun, &st.ring) {
        (Some(s), Some(r)) => (s.teeth as f64, r.teeth as f64),
        _ => return Err(ErrorKind::input("li2019's stage 1 has no sun or ring")),
    };
    let planets = f64::from(st.planets.unwrap_or(0));
    let d_sun = sun * st.normal_module_mm / st.helix_deg.to_radians().cos() / 1000.0;
    let t_sun = r.mean_torque_n_m * sun / (sun + ring);
    let balance = t_sun / (planets * d_sun / 2.0);
    let shares: Vec<f64> = f
        .meshes
        .iter()
        .filter(|m| m.gears[0].ends_with(".sun"))
        .map(|m| m.mean_tangential_force_n)
        .collect();
    if shares.len() != planets as usize || shares.is_empty() {
        return Err(ErrorKind::result("not one sun-planet mesh per planet"));
    }
    let mean = shares.iter().sum::<f64>() / planets;
    out.insert("sun_planet_ft_over_torque_balance".into(), mean / balance);
    let largest = shares.iter().copied().fold(0.0, f64::max);
    out.insert("k_gamma_stage1".into(), largest / mean);
    Ok(())
}

/// A quantity name from a component name (`stage1.sun flank (planet
/// side)` → `stage1.sun_flank_planet_side`).
fn key(s: &str) -> String {
    s.replace(['(', ')'], "").replace(' ', "_")
}

fn lifetime(
    cfg: &LoadedConfig,
    dt: &Drivetrain,
    model: &LinearModel,
    inp: &Input,
    out: &mut Quantities,
) -> Result<(), ErrorKind> {
    let spec = LifetimeSpec {
        bins: WindBins::weibull(
            &inp.wind_m_s,
            inp.bin_width_m_s,
            inp.weibull_scale_m_s,
            inp.weibull_shape,
        )?,
        seeds: inp.seeds,
        first_seed: cfg.model.excitations.turbulence.seed,
        design_life_years: inp.design_life_years,
    };
    let mut o = SimOptions::from_config(&cfg.model, ExcitationSet::ALL);
    o.duration_s = inp.duration_s;
    o.skip_s = inp.skip_s;
    let dir = std::env::temp_dir().join(format!(
        "flexdrive-validation-lifetime-{}",
        std::process::id()
    ));
    let _ = std::fs::remove_dir_all(&dir);
    let jobs = drivetrain::limits::jobs(None, spec.cases().len());
    let res = run(dt, model, &o, &spec, &dir, jobs, (0, 1), true, &|_| {})
        .and_then(|_| collect(std::slice::from_ref(&dir)))
        .and_then(|cases| merge(&cases));
    let _ = std::fs::remove_dir_all(&dir);
    let r = res?;
    for c in r.components() {
        out.insert(format!("life_{}_{}", c.kind, key(&c.component)), c.damage);
    }
    for b in &r.bearings {
        out.insert(format!("l10h_{}", b.name), b.l10_h);
        out.insert(format!("p_eq_n_{}", b.name), b.equivalent_load_n);
    }
    out.insert("lifetime_cases".into(), r.cases as f64);
    out.insert("operating_fraction".into(), r.operating_fraction);
    Ok(())
}
