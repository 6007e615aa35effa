//! Runner `drivetrain/paper-1p5mw`: the built-in 1.5 MW drive
//! train against the paper (Table 2, Fig. 7) and the reduced model against
//! the full FE model.
//!
//! Quantities:
//! * `fn1_hz … fn12_hz`: reduced-model natural frequencies;
//! * `reduced_vs_full_max_rel_diff`, `min_mac`: the first 12 modes of the
//!   reduced model against the full FE model (MAC pairing), over
//!   `reduced_vs_full_pairs` pairs;
//! * `tvms_strongest_mesh_line_hz`: under TVMS alone at the rated speed, the
//!   frequency of the largest line of gear 4 θz among the mesh lines
//!   (harmonics 1–3 of f_p, f_e12 and f_e34);
//! * `tvms_amplitude_reduced_over_full`: gear 4 θz amplitude under TVMS,
//!   reduced over full model, over the case's `[input] full_duration_s`;
//! * `base_static_max_dev_heave`, `base_static_max_dev_pitch`: the
//!   quasi-static response `K⁻¹ (M R)_j` to a unit heave acceleration
//!   (1 m/s²) and pitch acceleration (1 rad/s²) — the response of the 0.1 Hz
//!   platform motions, 900 times below the first mode — of the reduced model
//!   against the full model over every gear DOF, as the largest difference
//!   over the largest full-model response of the same kind (translation,
//!   rotation);
//! * `dofs_reduced`, `dofs_full`;
//! * `planet_tilt_rated_mrad`, `planet_tilt_rated_posts_mrad`: the planets'
//!   mean tilt under the mean rotor torque with the radial-web carrier and
//!   with posts (reported; issue 14, item 5).

use drivetrain::config::LoadedConfig;
use drivetrain::modal::{modal, reduced_full_agreement};
use drivetrain::model::{Drivetrain, ModelKind};
use drivetrain::simulate::{ExcitationSet, SimOptions, simulate};

use crate::{CaseContext, ErrorKind, Quantities};

#[derive(serde::Deserialize)]
struct Input {
    tvms_duration_s: f64,
    full_duration_s: f64,
    full_skip_s: f64,
}

/// See the module docs (`base_static_max_dev_*`). Cost: one sparse
/// factorization per model.
fn base_static_deviation(
    dt: &Drivetrain,
    red: &drivetrain::model::LinearModel,
    full: &drivetrain::model::LinearModel,
    j: usize,
) -> Result<f64, drivetrain::DrivetrainError> {
    let solve = |m: &drivetrain::model::LinearModel| {
        fe_core::linalg::static_solve(&m.k, &m.mass_influence[j])
    };
    let (ur, uf) = (solve(red)?, solve(full)?);
    let mut pairs: Vec<(usize, f64, f64)> = Vec::new();
    for nn in dt.named.iter().filter(|n| n.gear) {
        for d in 0..6 {
            if let (Some(a), Some(b)) = (red.coordinate(nn.node, d), full.coordinate(nn.node, d)) {
                pairs.push((d / 3, ur[a], uf[b]));
            }
        }
    }
    let mut dev = 0.0f64;
    for kind in 0..2 {
        let scale = pairs
            .iter()
            .filter(|p| p.0 == kind)
            .fold(0.0f64, |s, p| s.max(p.2.abs()));
        for p in pairs.iter().filter(|p| p.0 == kind && scale > 0.0) {
            dev = dev.max((p.1 - p.2).abs() / scale);
        }
    }
    Ok(dev)
}

/// Mean tilt (mrad) of the first stage's planets, `|(θx, θy)|`, in the
/// static deflection of `red` under the mean rotor torque `t0` (N·m).
fn planet_tilt_mrad(
    dt: &Drivetrain,
    red: &drivetrain::model::LinearModel,
    t0: f64,
) -> Result<f64, ErrorKind> {
    let rotor = red
        .coordinate(dt.rotor_node, 5)
        .ok_or_else(|| ErrorKind::result("the rotor's θz is not a coordinate"))?;
    let mut f = vec![0.0; red.n()];
    f[rotor] = t0;
    let u = fe_core::linalg::static_solve(&red.k, &f).map_err(drivetrain::DrivetrainError::from)?;
    let tilts: Vec<f64> = dt
        .named
        .iter()
        .filter(|n| n.gear && (n.name.starts_with("stage1.planet") || n.name.starts_with("planet")))
        .filter_map(|n| {
            let x = red.coordinate(n.node, 3)?;
            let y = red.coordinate(n.node, 4)?;
            Some(u[x].hypot(u[y]))
        })
        .collect();
    if tilts.is_empty() {
        return Err(ErrorKind::result("no planet nodes"));
    }
    Ok(1e3 * tilts.iter().sum::<f64>() / tilts.len() as f64)
}

/// Issue 14, item 5: the planets' mean tilt under the mean rotor torque
/// with the calibrated radial-web carrier (`planet_tilt_rated_mrad`) and
/// with posts instead (`planet_tilt_rated_posts_mrad`: mid radius 0.48 m,
/// 0.20 m deep, ±12°, rigid footprints, the dimensions of case
/// `fe-shell-carrier-torsion`; the calibration is not redone). Reported.
fn carrier_twist(
    cfg: &LoadedConfig,
    dt: &Drivetrain,
    red: &drivetrain::model::LinearModel,
    out: &mut Quantities,
) -> Result<(), ErrorKind> {
    let o = SimOptions::from_config(&dt.config, ExcitationSet::parse("tvms")?);
    let (_, t0) = drivetrain::simulate::aero_torque(&dt.config, &o)?;
    out.insert(
        "planet_tilt_rated_mrad".into(),
        planet_tilt_mrad(dt, red, t0)?,
    );
    let mut c = cfg.clone();
    for st in &mut c.model.stages {
        if let Some(g) = st.carrier.as_mut().and_then(|c| c.generated.as_mut()) {
            g.posts = Some(drivetrain::config::PostsConfig {
                mid_radius_m: 0.48,
                depth_m: 0.20,
                half_angle_deg: 12.0,
                n_width: 2,
                joint: drivetrain::config::PostJointConfig::RigidFootprint,
            });
        }
    }
    let dp = Drivetrain::build(&c)?;
    let rp = dp.model(ModelKind::Reduced)?;
    out.insert(
        "planet_tilt_rated_posts_mrad".into(),
        planet_tilt_mrad(&dp, &rp, t0)?,
    );
    Ok(())
}

/// Run the case of `ctx`.
pub(crate) fn run(ctx: &CaseContext) -> Result<Quantities, ErrorKind> {
    let inp: Input = ctx.section("input")?;
    let cfg = LoadedConfig::builtin()?;
    let dt = Drivetrain::build(&cfg)?;
    let red = dt.model(ModelKind::Reduced)?;
    let full = dt.model(ModelKind::Full)?;
    let mr = modal(&red, 12)?;
    let a = reduced_full_agreement(&red, &full, 12)?;
    let mut out = Quantities::new();
    for (i, f) in mr.frequencies_hz.iter().enumerate() {
        out.insert(format!("fn{}_hz", i + 1), *f);
    }
    out.insert("reduced_vs_full_max_rel_diff".into(), a.max_rel_diff);
    // the two values above start at 0 and 1: the count shows they cover 12 pairs
    out.insert("reduced_vs_full_pairs".into(), a.pairs as f64);
    out.insert("min_mac".into(), a.min_mac);
    for (name, j) in [("heave", 1usize), ("pitch", 3)] {
        let dev = base_static_deviation(&dt, &red, &full, j)?;
        out.insert(format!("base_static_max_dev_{name}"), dev);
    }
    out.insert("dofs_reduced".into(), red.n() as f64);
    out.insert("dofs_full".into(), full.n() as f64);
    carrier_twist(&cfg, &dt, &red, &mut out)?;
    // TVMS spectrum (reduced)
    let mut o = SimOptions::from_config(&dt.config, ExcitationSet::parse("tvms")?);
    o.duration_s = inp.tvms_duration_s;
    o.skip_s = 0.25 * o.duration_s;
    let r = simulate(&dt, &red, &o, &mut |_| {})?;
    let sp = drivetrain::output::channel_spectrum(&r, "gear4.theta_z", o.skip_s)?;
    let fm = dt.gearbox.mesh_frequencies_hz(o.rpm);
    let mut best = (0.0, 0.0);
    for base in fm {
        for h in 1..=3 {
            let f = base * h as f64;
            if let Some(l) = fe_core::signal::amplitude_near(&sp, f, 1.0) {
                if l.amplitude > best.1 {
                    best = (l.frequency_hz, l.amplitude);
                }
            }
        }
    }
    out.insert("tvms_strongest_mesh_line_hz".into(), best.0);
    if let Some(pd) = ctx.plot_folder()? {
        let pts: Vec<(f64, f64)> = sp
            .frequencies_hz
            .iter()
            .zip(&sp.amplitudes)
            .skip(1)
            .filter(|(f, _)| **f <= 1000.0)
            .map(|(f, a)| (*f, *a))
            .collect();
        fe_core::plot::LinePlot::new(
            "Gear 4 θz spectrum under TVMS (17.2 rpm)",
            "frequency (Hz)",
            "amplitude (rad)",
        )
        .series("gear4.theta_z", pts)
        .log_y(true)
        .write(&pd.join("spectrum_tvms.png"))?;
    }
    // reduced against full, short TVMS run
    let mut o2 = o.clone();
    o2.duration_s = inp.full_duration_s;
    o2.skip_s = inp.full_skip_s;
    let amp = |m: &drivetrain::model::LinearModel| -> Result<f64, ErrorKind> {
        let r = simulate(&dt, m, &o2, &mut |_| {})?;
        let (s, _) = drivetrain::output::summaries(&r, o2.skip_s)?;
        s.iter()
            .find(|c| c.name == "gear4.theta_z")
            .map(|c| c.summary.amplitude)
            .ok_or_else(|| ErrorKind::result("no gear4.theta_z channel"))
    };
    let ar = amp(&red)?;
    let af = amp(&full)?;
    out.insert("tvms_amplitude_reduced_over_full".into(), ar / af);
    Ok(out)
}
