//! Reference problems built from this crate's elements: a uniform circular
//! shaft with classical supports ([`shaft_frequencies`], the validation
//! cases `fe-beam-*` compare it with closed forms) and a clamped 3-D space
//! frame for benchmarks ([`frame`]).
use fe_core::modal::{ModalOptions, solve_modes};
use fe_core::{Assembler, Dof, DofMap, Element, MatrixKind};

use crate::{BeamError, BeamMaterial, BeamSection, TimoshenkoBeam};

/// Boundary conditions of the reference shaft of [`shaft_frequencies`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ShaftSupport {
    /// Node 1: ux uy uz θx held; last node: uy uz held.
    PinnedPinned,
    /// Node 1 clamped.
    Cantilever,
    /// Unsupported.
    FreeFree,
}

impl ShaftSupport {
    /// Parse `pinned-pinned`, `cantilever`, `free-free`.
    pub fn parse(s: &str) -> Option<Self> {
        match s {
            "pinned-pinned" => Some(ShaftSupport::PinnedPinned),
            "cantilever" => Some(ShaftSupport::Cantilever),
            "free-free" => Some(ShaftSupport::FreeFree),
            _ => None,
        }
    }
}

/// Lowest `modes` natural frequencies (Hz) of a uniform solid circular
/// shaft (diameter `d`, length `l`, m) of `n_el` elements.
pub fn shaft_frequencies(
    material: BeamMaterial,
    d: f64,
    l: f64,
    n_el: usize,
    support: ShaftSupport,
    modes: usize,
) -> Result<Vec<f64>, BeamError> {
    let sec = BeamSection::circle(d / 2.0, material.poisson)?;
    let nn = n_el + 1;
    let beams: Vec<TimoshenkoBeam> = (0..n_el)
        .map(|e| {
            let x0 = l * e as f64 / n_el as f64;
            let x1 = l * (e + 1) as f64 / n_el as f64;
            TimoshenkoBeam::new(
                e as u64 + 1,
                [e, e + 1],
                [x0, 0.0, 0.0],
                [x1, 0.0, 0.0],
                sec,
                material,
                None,
            )
        })
        .collect::<Result<_, _>>()?;
    let mut dofs = DofMap::new(nn);
    let fix = |dofs: &mut DofMap, n: usize, ds: &[Dof]| -> Result<(), BeamError> {
        for &d in ds {
            dofs.fix(n, d)?;
        }
        Ok(())
    };
    match support {
        ShaftSupport::PinnedPinned => {
            fix(&mut dofs, 0, &[Dof::Ux, Dof::Uy, Dof::Uz, Dof::Rx])?;
            fix(&mut dofs, nn - 1, &[Dof::Uy, Dof::Uz])?;
        }
        ShaftSupport::Cantilever => fix(&mut dofs, 0, &Dof::ALL)?,
        ShaftSupport::FreeFree => {}
    }
    dofs.renumber();
    let elems: Vec<&dyn Element> = beams.iter().map(|b| b as &dyn Element).collect();
    let asm = Assembler::new(&dofs, &elems)?;
    let k = asm.assemble(&elems, MatrixKind::Stiffness)?;
    let m = asm.assemble(&elems, MatrixKind::Mass)?;
    let res =
        solve_modes(&k, &m, &ModalOptions::with_modes(modes)).map_err(|e| dofs.name_dofs(e))?;
    Ok(res.frequencies_hz())
}

/// A clamped 3-D space frame for benchmarks: an `n × n` grid of steel
/// columns (4 m spacing, 3 m storeys, 0.3 × 0.4 m rectangular sections) over
/// `levels` storeys, beams along x and y at every floor, base nodes
/// clamped. `n = 30, levels = 10` gives 54,000 free DOFs.
pub fn frame(n: usize, levels: usize) -> Result<(DofMap, Vec<TimoshenkoBeam>), BeamError> {
    let id = |i: usize, j: usize, l: usize| (l * n + j) * n + i;
    let mut coords = vec![[0.0; 3]; n * n * (levels + 1)];
    for l in 0..=levels {
        for j in 0..n {
            for i in 0..n {
                coords[id(i, j, l)] = [i as f64 * 4.0, j as f64 * 4.0, l as f64 * 3.0];
            }
        }
    }
    let mat = BeamMaterial::steel();
    let sec = BeamSection::rectangle(0.3, 0.4, mat.poisson)?;
    let mut beams = Vec::new();
    let mut push = |a: usize, b: usize| -> Result<(), BeamError> {
        let e = TimoshenkoBeam::new(
            beams.len() as u64 + 1,
            [a, b],
            coords[a],
            coords[b],
            sec,
            mat,
            None,
        )?;
        beams.push(e);
        Ok(())
    };
    for l in 0..levels {
        for j in 0..n {
            for i in 0..n {
                push(id(i, j, l), id(i, j, l + 1))?;
            }
        }
    }
    for l in 1..=levels {
        for j in 0..n {
            for i in 0..n {
                if i + 1 < n {
                    push(id(i, j, l), id(i + 1, j, l))?;
                }
                if j + 1 < n {
                    push(id(i, j, l), id(i, j + 1, l))?;
                }
            }
        }
    }
    let mut dofs = DofMap::new(coords.len());
    for j in 0..n {
        for i in 0..n {
            dofs.fix_node(id(i, j, 0))?;
        }
    }
    dofs.renumber();
    Ok((dofs, beams))
}
