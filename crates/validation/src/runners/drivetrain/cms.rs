//! Runners `drivetrain/cms-...`: Craig–Bampton reduction of
//! shell and beam components built from `fe-shell` / `fe-beam` (owned by
//! the CMS work; composed here because `cms` may not depend on element crates).
//!
//! * `drivetrain/cms-clamped-rim`: a cylindrical rim (fe-shell `cylinder`)
//!   clamped at `z = 0`; interface = equally spaced nodes of the free edge.
//! * `drivetrain/cms-carrier`: a two-plate carrier (fe-shell `carrier`);
//!   interface = the reference nodes of an RBE2 spider on each bearing seat
//!   (`BORE_A`, `BORE_B`) and of an RBE3 link on each planet-pin hole pair
//!   (`PINk`, reference at mid-span on the pitch circle); the bore-A seat is
//!   held (in the full and the reduced model alike).
//! * `drivetrain/cms-beam-frame`: a 3-D frame of fe-beam Timoshenko beams,
//!   column bases clamped, interface = the four top corners.
//!
//! Each returns the quantities of `study_quantities` of the `cms/…` runners
//! (full-versus-reduced frequencies, monotone convergence from above,
//! static interface exactness, recovery).
use std::collections::BTreeMap;

use cms::mpc::{ConstrainedComponent, Mpc, Rbe2, Rbe3};
use cms::verify::convergence_study;
use fe_core::mesh::Mesh;
use fe_core::{Assembler, DofMap, Element, MatrixKind};

use drivetrain::fe_model::FeModel;

use crate::runners::cms::study_quantities;
use crate::{CaseContext, ErrorKind, Quantities};

type Out = Result<Quantities, ErrorKind>;

/// The node indices of the node set `name` of a generated `mesh`.
pub(crate) fn set(mesh: &Mesh, name: &str) -> Result<Vec<usize>, ErrorKind> {
    let ids = mesh
        .node_sets
        .get(name)
        .ok_or_else(|| ErrorKind::result(format!("the generated mesh has no node set {name}")))?;
    ids.iter()
        .map(|&id| {
            mesh.node_index(id)
                .ok_or_else(|| ErrorKind::result(format!("node set {name}: node {id} missing")))
        })
        .collect()
}

fn coords(mesh: &Mesh) -> Vec<[f64; 3]> {
    mesh.nodes.iter().map(|n| n.xyz).collect()
}

#[derive(serde::Deserialize)]
struct Study {
    mode_counts: Vec<usize>,
    documented_modes: usize,
    n_freq: usize,
}

fn finish(
    k: &fe_core::CscMatrix,
    m: &fe_core::CscMatrix,
    boundary: &[usize],
    fixed: &[usize],
    s: &Study,
) -> Out {
    let st = convergence_study(k, m, boundary, fixed, &s.mode_counts, s.n_freq, 1e-8)?;
    let mut out = Quantities::new();
    study_quantities(&st, s.documented_modes, &mut out)?;
    out.insert("n_full".into(), (k.nrows() - fixed.len()) as f64);
    out.insert("n_reduced".into(), (st.n_reduced - fixed.len()) as f64);
    out.insert("n_interface".into(), (boundary.len() - fixed.len()) as f64);
    Ok(out)
}

#[derive(serde::Deserialize)]
struct RimModel {
    radius: f64,
    length: f64,
    thickness: f64,
    n_circ: usize,
    n_axial: usize,
    interface_nodes: usize,
    #[serde(flatten)]
    study: Study,
}

pub(crate) fn rim(ctx: &CaseContext) -> Out {
    let p: RimModel = ctx.section("model")?;
    let props = fe_shell::generators::ShellProps {
        thickness: p.thickness,
        ..Default::default()
    };
    let mesh = fe_shell::generators::cylinder(p.radius, p.length, p.n_circ, p.n_axial, &props)?;
    let clamped = set(&mesh, "END0")?;
    let edge = set(&mesh, "END1")?;
    let mut model = FeModel::from_mesh(mesh)?;
    for &n in &clamped {
        model.dofs.fix_node(n)?;
    }
    model.dofs.renumber();
    let (k, m) = model.assemble()?;
    // equally spaced free-edge nodes (by angle)
    let mut by_angle: Vec<(f64, usize)> = edge
        .iter()
        .map(|&n| {
            let x = model.mesh.nodes[n].xyz;
            (x[1].atan2(x[0]).rem_euclid(2.0 * std::f64::consts::PI), n)
        })
        .collect();
    by_angle.sort_by(|a, b| a.0.total_cmp(&b.0));
    let step = by_angle.len() / p.interface_nodes.max(1);
    let mut boundary = Vec::new();
    for j in 0..p.interface_nodes {
        let n = by_angle[(j * step).min(by_angle.len() - 1)].1;
        for d in 0..6 {
            boundary.extend(model.dofs.free_index(n * 6 + d));
        }
    }
    finish(&k, &m, &boundary, &[], &p.study)
}

#[derive(serde::Deserialize)]
struct CarrierModel {
    inner_radius: f64,
    outer_radius: f64,
    pins: usize,
    pitch_radius: f64,
    hole_radius: f64,
    n_circ: usize,
    n_radial: usize,
    n_ring: usize,
    separation: f64,
    thickness: f64,
    web_thickness: f64,
    n_web: usize,
    #[serde(flatten)]
    study: Study,
}

pub(crate) fn carrier(ctx: &CaseContext) -> Out {
    use fe_shell::generators::{AnnulusSpec, CarrierSpec, HolePattern, ShellProps};
    let p: CarrierModel = ctx.section("model")?;
    let spec = CarrierSpec {
        plate: AnnulusSpec {
            inner_radius: p.inner_radius,
            outer_radius: p.outer_radius,
            z: 0.0,
            n_circ: p.n_circ,
            n_radial: p.n_radial,
            holes: Some(HolePattern {
                count: p.pins,
                pitch_radius: p.pitch_radius,
                radius: p.hole_radius,
                n_ring: p.n_ring,
            }),
        },
        separation: p.separation,
        web_thickness: p.web_thickness,
        n_web: p.n_web,
    };
    let props = ShellProps {
        thickness: p.thickness,
        ..Default::default()
    };
    let mesh = fe_shell::generators::carrier(&spec, &props)?;
    let mut mpcs = vec![
        Mpc::Rbe2(Rbe2 {
            reference: [0.0, 0.0, 0.0],
            nodes: set(&mesh, "BORE_A")?,
            rotations: true,
        }),
        Mpc::Rbe2(Rbe2 {
            reference: [0.0, 0.0, p.separation],
            nodes: set(&mesh, "BORE_B")?,
            rotations: true,
        }),
    ];
    for k in 0..p.pins {
        let a = 2.0 * std::f64::consts::PI * k as f64 / p.pins as f64;
        mpcs.push(Mpc::Rbe3(Rbe3 {
            reference: [
                p.pitch_radius * a.cos(),
                p.pitch_radius * a.sin(),
                0.5 * p.separation,
            ],
            nodes: set(&mesh, &format!("PIN{}", k + 1))?,
            weights: None,
        }));
    }
    let xyz = coords(&mesh);
    let model = FeModel::from_mesh(mesh)?;
    let (k, m) = model.assemble()?;
    let cc = ConstrainedComponent::new(&k, &m, &model.dofs, &xyz, &mpcs)?;
    let mut boundary = Vec::new();
    for c in 0..mpcs.len() {
        boundary.extend(
            cc.reference_dofs(c)
                .ok_or_else(|| ErrorKind::result("missing reference DOFs"))?,
        );
    }
    let fixed: Vec<usize> = boundary[..6].to_vec();
    finish(&cc.k, &cc.m, &boundary, &fixed, &p.study)
}

#[derive(serde::Deserialize)]
struct FrameModel {
    /// bay size along x, y and storey height (m)
    bay: [f64; 3],
    storeys: usize,
    elements_per_member: usize,
    /// pipe section outer radius and wall (m)
    outer_radius: f64,
    wall: f64,
    #[serde(flatten)]
    study: Study,
}

pub(crate) fn beam_frame(ctx: &CaseContext) -> Out {
    use fe_beam::{BeamMaterial, BeamSection, TimoshenkoBeam};
    let p: FrameModel = ctx.section("model")?;
    let mat = BeamMaterial::steel();
    let sec = BeamSection::pipe(p.outer_radius, p.wall, mat.poisson)?;
    let mut xyz: Vec<[f64; 3]> = Vec::new();
    let mut corner = BTreeMap::new();
    for s in 0..=p.storeys {
        for (i, j) in [(0, 0), (1, 0), (1, 1), (0, 1)] {
            corner.insert((i, j, s), xyz.len());
            xyz.push([
                i as f64 * p.bay[0],
                j as f64 * p.bay[1],
                s as f64 * p.bay[2],
            ]);
        }
    }
    let mut members = Vec::new();
    for s in 0..=p.storeys {
        let c = |i, j| corner[&(i, j, s)];
        if s > 0 {
            members.extend([
                (c(0, 0), c(1, 0)),
                (c(1, 0), c(1, 1)),
                (c(1, 1), c(0, 1)),
                (c(0, 1), c(0, 0)),
            ]);
        }
        if s < p.storeys {
            for (i, j) in [(0, 0), (1, 0), (1, 1), (0, 1)] {
                members.push((corner[&(i, j, s)], corner[&(i, j, s + 1)]));
            }
        }
    }
    let ne = p.elements_per_member.max(1);
    let mut beams = Vec::new();
    for (a, b) in members {
        let (xa, xb) = (xyz[a], xyz[b]);
        let mut prev = a;
        for e in 1..=ne {
            let node = if e == ne {
                b
            } else {
                let t = e as f64 / ne as f64;
                xyz.push([0, 1, 2].map(|q| xa[q] + t * (xb[q] - xa[q])));
                xyz.len() - 1
            };
            let id = beams.len() as u64 + 1;
            beams.push(TimoshenkoBeam::new(
                id,
                [prev, node],
                xyz[prev],
                xyz[node],
                sec,
                mat,
                None,
            )?);
            prev = node;
        }
    }
    let mut dofs = DofMap::new(xyz.len());
    for (i, j) in [(0, 0), (1, 0), (1, 1), (0, 1)] {
        dofs.fix_node(corner[&(i, j, 0)])?;
    }
    dofs.renumber();
    let refs: Vec<&dyn Element> = beams.iter().map(|b| b as &dyn Element).collect();
    let asm = Assembler::new(&dofs, &refs)?;
    let k = asm.assemble(&refs, MatrixKind::Stiffness)?;
    let m = asm.assemble(&refs, MatrixKind::Mass)?;
    let mut boundary = Vec::new();
    for (i, j) in [(0, 0), (1, 0), (1, 1), (0, 1)] {
        let n = corner[&(i, j, p.storeys)];
        for d in 0..6 {
            boundary.extend(dofs.free_index(n * 6 + d));
        }
    }
    finish(&k, &m, &boundary, &[], &p.study)
}
