//! Runner `fe-io/section-mass`: read `model.inp` of the case directory and
//! return what the reader understood, as numbers a hand calculation can
//! check: `n_nodes`, `n_elements`, `constrained_dofs`, `requested_modes`,
//! `beam_length_m` (Σ end-to-end lengths), `beam_mass_kg` (Σ ρ A L with A
//! from the section shape: πr², π(r² − (r − t)²), a·b, or the general A),
//! `shell_mass_kg` (Σ ρ t A with A = ½ |d₁ × d₂| from the corner diagonals,
//! exact for flat straight-sided quadrilaterals).
use fe_core::mesh::{BeamShape, Mesh, Section};
use fe_core::vec3::{cross, norm, sub};

use crate::{CaseContext, ErrorKind, Quantities};

/// Cross-section area (m²) of a beam shape.
fn area(shape: &BeamShape) -> f64 {
    use std::f64::consts::PI;
    match *shape {
        BeamShape::Circle { radius } => PI * radius * radius,
        BeamShape::Pipe {
            outer_radius,
            thickness,
        } => {
            let ri = outer_radius - thickness;
            PI * (outer_radius * outer_radius - ri * ri)
        }
        BeamShape::Rectangle { width_y, height_z } => width_y * height_z,
        BeamShape::General { area, .. } => area,
    }
}

fn xyz(mesh: &Mesh, id: u64) -> Result<[f64; 3], ErrorKind> {
    mesh.node_index(id)
        .map(|i| mesh.nodes[i].xyz)
        .ok_or_else(|| ErrorKind::input(format!("node {id} missing")))
}

pub(crate) fn section_mass(ctx: &CaseContext) -> Result<Quantities, ErrorKind> {
    let r = fe_io::read_inp(ctx.file("model.inp"))?;
    let m = &r.mesh;
    let (mut length, mut beam_mass, mut shell_mass) = (0.0, 0.0, 0.0);
    for b in &m.blocks {
        for (id, conn) in b.ids.iter().zip(&b.connectivity) {
            let s = m
                .section_of(*id, b)
                .ok_or_else(|| ErrorKind::input(format!("element {id} has no section")))?;
            let rho = m
                .materials
                .get(s.material())
                .map(|mat| mat.density)
                .ok_or_else(|| ErrorKind::input(format!("material {} missing", s.material())))?;
            match s {
                Section::Beam { shape, .. } => {
                    let (first, last) = match (conn.first(), conn.last()) {
                        (Some(a), Some(b)) => (*a, *b),
                        _ => return Err(ErrorKind::input(format!("element {id} without nodes"))),
                    };
                    let l = norm(sub(xyz(m, last)?, xyz(m, first)?));
                    length += l;
                    beam_mass += rho * area(shape) * l;
                }
                Section::Shell { thickness, .. } => {
                    let c: Vec<[f64; 3]> = conn[..4]
                        .iter()
                        .map(|&n| xyz(m, n))
                        .collect::<Result<_, _>>()?;
                    let d1 = sub(c[2], c[0]);
                    let d2 = sub(c[3], c[1]);
                    shell_mass += rho * thickness * 0.5 * norm(cross(d1, d2));
                }
            }
        }
    }
    let mut out = Quantities::new();
    out.insert("n_nodes".into(), m.nodes.len() as f64);
    out.insert("n_elements".into(), m.n_elements() as f64);
    out.insert(
        "constrained_dofs".into(),
        m.boundary.iter().map(|b| b.dofs.len()).sum::<usize>() as f64,
    );
    out.insert(
        "requested_modes".into(),
        m.requested_modes().unwrap_or(0) as f64,
    );
    out.insert("beam_length_m".into(), length);
    out.insert("beam_mass_kg".into(), beam_mass);
    out.insert("shell_mass_kg".into(), shell_mass);
    Ok(out)
}
