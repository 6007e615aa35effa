//! Runner `drivetrain/builtin` for a built-in turbine (case
//! section `[model]`: `name`, `rpm`).
//!
//! Quantities:
//! * `ratio` and `f_mesh{k}_hz` (stage `k`, 1-based) at `rpm`, from the
//!   teeth;
//! * `reduced_vs_full_max_rel_diff`, `min_mac`, `reduced_vs_full_pairs`:
//!   the first 12 modes of the reduced model against the full model
//!   ([`drivetrain::modal::reduced_full_agreement`]);
//! * the first drive-train torsional mode with the rotor inertia of the
//!   description, generator rotation held (`torsion_locked_hz`) and free
//!   (`torsion_free_hz`, the first mode above 0.01 Hz), the static
//!   torsional stiffness of the train seen from the rotor with the
//!   generator held (`train_stiffness_lss_n_m_per_rad`, a unit torque on the
//!   rotor's θz), and the two-inertia frequencies of that stiffness with the
//!   rotor inertia `J_r` and the generator inertia `J_g N²` referred to the
//!   rotor: `√(k/J_r)/2π` (held) and `√(k (1/J_r + 1/(J − J_r)))/2π` (free),
//!   `J` the inertia of the whole train referred to the rotor (the kinetic
//!   energy of the free model's rigid rotation; `inertia_lss_*_kgm2` split
//!   it into rotor, generator `J_g N²` and gearbox), as ratios
//!   `torsion_*_over_two_inertia` (docs/theory/drivetrain.md §12).
use std::f64::consts::TAU;

use drivetrain::config::{LoadedConfig, TorsionBoundary};
use drivetrain::modal::{modal, reduced_full_agreement};
use drivetrain::model::{Drivetrain, ModelKind};

use crate::{CaseContext, ErrorKind, Quantities};

#[derive(serde::Deserialize)]
struct Input {
    name: String,
    rpm: f64,
}

type Out = Quantities;

/// Run the case of `ctx`.
pub(crate) fn run(ctx: &CaseContext) -> Result<Out, ErrorKind> {
    let inp: Input = ctx.section("model")?;
    let cfg = LoadedConfig::named(&inp.name)?;
    let dt = Drivetrain::build(&cfg)?;
    let mut out = Out::new();
    out.insert("ratio".into(), dt.gearbox.ratio());
    for (k, f) in dt.gearbox.mesh_frequencies_hz(inp.rpm).iter().enumerate() {
        out.insert(format!("f_mesh{}_hz", k + 1), *f);
    }
    let red = dt.model(ModelKind::Reduced)?;
    let full = dt.model(ModelKind::Full)?;
    let a = reduced_full_agreement(&red, &full, 12)?;
    out.insert("reduced_vs_full_max_rel_diff".into(), a.max_rel_diff);
    out.insert("reduced_vs_full_pairs".into(), a.pairs as f64);
    out.insert("min_mac".into(), a.min_mac);
    torsion(&cfg, &mut out)?;
    Ok(out)
}

/// The drive-train torsional modes and stiffness (see the module docs).
fn torsion(cfg: &LoadedConfig, out: &mut Out) -> Result<(), ErrorKind> {
    let with = |b: TorsionBoundary| {
        let mut c = cfg.clone();
        c.model.generator.boundary = b;
        c
    };
    let locked = Drivetrain::build(&with(TorsionBoundary::Locked))?;
    let lm = locked.model(ModelKind::Reduced)?;
    let f_locked = modal(&lm, 1)?.frequencies_hz[0];
    let k = static_torsional_stiffness(&locked, &lm)?;
    let free = Drivetrain::build(&with(TorsionBoundary::Free))?;
    let fm = free.model(ModelKind::Reduced)?;
    let modes = modal(&fm, 4)?;
    let f_free = modes
        .frequencies_hz
        .iter()
        .copied()
        .find(|f| *f > 0.01)
        .ok_or_else(|| {
            ErrorKind::result("free model: no mode above 0.01 Hz among the first four")
        })?;
    let jr = cfg.model.rotor.inertia_kgm2;
    let n = locked.gearbox.ratio();
    let jg = cfg.model.generator.inertia_kgm2 * n * n;
    let j_total = rigid_mode_inertia(&free, &fm, &modes)?;
    let two_locked = (k / jr).sqrt() / TAU;
    let two_free = (k * (1.0 / jr + 1.0 / (j_total - jr))).sqrt() / TAU;
    out.insert("inertia_lss_total_kgm2".into(), j_total);
    out.insert("inertia_lss_gearbox_kgm2".into(), j_total - jr - jg);
    out.insert("inertia_lss_generator_kgm2".into(), jg);
    out.insert("torsion_locked_hz".into(), f_locked);
    out.insert("torsion_free_hz".into(), f_free);
    out.insert("train_stiffness_lss_n_m_per_rad".into(), k);
    out.insert("torsion_locked_two_inertia_hz".into(), two_locked);
    out.insert("torsion_free_two_inertia_hz".into(), two_free);
    out.insert(
        "torsion_locked_over_two_inertia".into(),
        f_locked / two_locked,
    );
    out.insert("torsion_free_over_two_inertia".into(), f_free / two_free);
    Ok(())
}

/// The inertia of the whole train referred to the rotor (kg·m²): the
/// kinetic energy `φᵀMφ` of the free model's rigid torsional mode (the
/// first, 0 Hz) scaled to a unit rotor rotation.
fn rigid_mode_inertia(
    dt: &Drivetrain,
    m: &drivetrain::model::LinearModel,
    modes: &drivetrain::modal::ModalAnalysis,
) -> Result<f64, ErrorKind> {
    let i = m
        .coordinate(dt.rotor_node, 5)
        .ok_or_else(|| ErrorKind::result("the rotor's θz is not a model coordinate"))?;
    let phi = modes
        .result
        .modes
        .first()
        .ok_or_else(|| ErrorKind::result("free model: no mode"))?;
    if !(modes.frequencies_hz[0] < 0.01) || phi[i] == 0.0 {
        return Err(ErrorKind::result(format!(
            "free model: the first mode ({} Hz) is not the rigid rotation",
            modes.frequencies_hz[0]
        )));
    }
    let mut mphi = vec![0.0; m.n()];
    m.m.matvec(phi, &mut mphi);
    let ke: f64 = phi.iter().zip(&mphi).map(|(a, b)| a * b).sum();
    Ok(ke / (phi[i] * phi[i]))
}

/// `1/θ_rotor` under a unit torque on the rotor's θz (N·m/rad), with the
/// generator held: one sparse Cholesky solve of the reduced stiffness.
fn static_torsional_stiffness(
    dt: &Drivetrain,
    m: &drivetrain::model::LinearModel,
) -> Result<f64, ErrorKind> {
    let i = m
        .coordinate(dt.rotor_node, 5)
        .ok_or_else(|| ErrorKind::result("the rotor's θz is not a model coordinate"))?;
    let chol = fe_core::linalg::SparseCholesky::new(&m.k, "reduced stiffness (generator held)")?;
    let mut b = vec![0.0; m.n()];
    b[i] = 1.0;
    chol.solve_vec(&mut b)?;
    if !(b[i] > 0.0) {
        return Err(ErrorKind::result(format!(
            "rotor twist {} rad under a unit torque",
            b[i]
        )));
    }
    Ok(1.0 / b[i])
}
