//! Runners `drivetrain/...`.
//!
//! * `drivetrain/fe-modal`: reads `case_dir/<input>` (an `.inp` file named
//!   in `case_dir/input.toml` as `input = "…"`, with `modes = N`), and
//!   returns `f1_hz … fN_hz` of the FE model.
//! * `drivetrain/builtin`: a built-in turbine's kinematics, reduction
//!   accuracy and torsional modes ([`builtin`]).
//! * `drivetrain/time-step`: amplitude error against the time step for
//!   average acceleration and HHT-α ([`timestep`]).
//! * `drivetrain/lifetime`: the design outputs of li2019 — mesh forces
//!   against the torque balance and a lifetime set ([`lifetime`]).
//! * `drivetrain/shaft-modes`: the same for a shaft along global x, with
//!   each mode classified by where its kinetic energy lies (ux: axial, θx:
//!   torsion, the rest: bending); returns `axial{k}_hz`, `torsion{k}_hz`
//!   and `bending{k}_hz` (a bending pair counts as two), so references from
//!   another solver are paired by kind even when close modes swap order.
use std::collections::BTreeMap;

use drivetrain::fe_model::FeModel;

use crate::{CaseContext, ErrorKind, Quantities};

pub(crate) mod builtin;
pub(crate) mod cms;
pub(crate) mod lifetime;
pub(crate) mod paper;
pub(crate) mod studies;
pub(crate) mod timestep;

/// The case's model (`input.toml`: `input = "<file>.inp"`, `modes = N`).
fn case_model(ctx: &CaseContext) -> Result<(FeModel, usize), ErrorKind> {
    #[derive(serde::Deserialize)]
    struct Input {
        input: String,
        modes: usize,
    }
    let inp: Input = ctx.toml_file("input.toml")?;
    let model = FeModel::from_inp(&ctx.file(&inp.input))?;
    Ok((model, inp.modes))
}

pub(crate) fn fe_modal(ctx: &CaseContext) -> Result<Quantities, ErrorKind> {
    let (model, modes) = case_model(ctx)?;
    let res = model.modal(modes)?;
    Ok(res
        .frequencies_hz()
        .iter()
        .enumerate()
        .map(|(i, f)| (format!("f{}_hz", i + 1), *f))
        .collect())
}

pub(crate) fn shaft_modes(ctx: &CaseContext) -> Result<Quantities, ErrorKind> {
    let (model, modes) = case_model(ctx)?;
    let (k, m) = model.assemble()?;
    let res =
        fe_core::modal::solve_modes(&k, &m, &fe_core::modal::ModalOptions::with_modes(modes))?;
    let mut out = Quantities::new();
    let mut counts = BTreeMap::new();
    let mut mphi = vec![0.0; m.nrows()];
    for (phi, f) in res.modes.iter().zip(res.frequencies_hz()) {
        m.matvec(phi, &mut mphi);
        // kinetic-energy share per DOF kind: φ_i (Mφ)_i summed by DOF index
        let mut share = [0.0f64; 6];
        for (i, (a, b)) in phi.iter().zip(&mphi).enumerate() {
            share[model.dofs.global_of_free(i) % 6] += a * b;
        }
        let kind = if share[0] > 0.5 {
            "axial"
        } else if share[3] > 0.5 {
            "torsion"
        } else {
            "bending"
        };
        let c = counts.entry(kind).or_insert(0usize);
        *c += 1;
        out.insert(format!("{kind}{c}_hz"), f);
    }
    Ok(out)
}
