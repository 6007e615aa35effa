//! Validation runners for `cargo xtask validate` (runner names `fe-beam/...`).
//!
//! * `fe-beam/shaft-modal`: a uniform circular shaft of `elements` Timoshenko
//!   elements along x with boundary conditions `pinned-pinned`,
//!   `cantilever` or `free-free`; returns `f1_hz … fN_hz`.
//! * `fe-beam/convergence`: pinned-pinned shafts of several diameters and
//!   mesh sequences; returns the observed convergence rates of the first two
//!   bending frequencies, `rate_<study>_f1`, `rate_<study>_f2` (log₂ of the
//!   error ratio of the two finest meshes), and every error `err_…`.
use std::collections::BTreeMap;
use std::path::Path;

use fe_core::modal::{ModalOptions, solve_modes};
use fe_core::{Assembler, Dof, DofMap, Element, MatrixKind};

use crate::{BeamMaterial, BeamSection, TimoshenkoBeam};

/// Boundary conditions of the validation shaft.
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
) -> Result<Vec<f64>, String> {
    let sec = BeamSection::circle(d / 2.0, material.poisson).map_err(|e| e.to_string())?;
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
        .collect::<Result<_, _>>()
        .map_err(|e| e.to_string())?;
    let mut dofs = DofMap::new(nn);
    let fix = |dofs: &mut DofMap, n: usize, ds: &[Dof]| -> Result<(), String> {
        for &d in ds {
            dofs.fix(n, d).map_err(|e| e.to_string())?;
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
    let asm = Assembler::new(&dofs, &elems).map_err(|e| e.to_string())?;
    let k = asm
        .assemble(&elems, MatrixKind::Stiffness)
        .map_err(|e| e.to_string())?;
    let m = asm
        .assemble(&elems, MatrixKind::Mass)
        .map_err(|e| e.to_string())?;
    let res = solve_modes(&k, &m, &ModalOptions::with_modes(modes)).map_err(|e| e.to_string())?;
    Ok(res.frequencies_hz())
}

#[derive(serde::Deserialize)]
struct ShaftInput {
    young: f64,
    poisson: f64,
    density: f64,
    diameter: f64,
    length: f64,
    elements: usize,
    support: String,
    modes: usize,
}

fn read_input(dir: &Path) -> Result<ShaftInput, String> {
    let p = dir.join("input.toml");
    let text = std::fs::read_to_string(&p).map_err(|e| format!("{}: {e}", p.display()))?;
    toml::from_str(&text).map_err(|e| format!("{}: {e}", p.display()))
}

/// Run a `fe-beam/...` validation case in `dir`; `None` if the runner is not ours.
pub fn run(runner: &str, dir: &Path) -> Option<Result<BTreeMap<String, f64>, String>> {
    match runner {
        "fe-beam/shaft-modal" => Some(shaft_case(dir)),
        "fe-beam/convergence" => Some(convergence_case(dir)),
        _ => None,
    }
}

fn parse_case(dir: &Path) -> Result<(ShaftInput, BeamMaterial, ShaftSupport), String> {
    let inp = read_input(dir)?;
    let mat = BeamMaterial {
        young: inp.young,
        poisson: inp.poisson,
        density: inp.density,
    };
    let sup = ShaftSupport::parse(&inp.support)
        .ok_or_else(|| format!("unknown support '{}'", inp.support))?;
    Ok((inp, mat, sup))
}

fn shaft_case(dir: &Path) -> Result<BTreeMap<String, f64>, String> {
    let (inp, mat, sup) = parse_case(dir)?;
    let f = shaft_frequencies(mat, inp.diameter, inp.length, inp.elements, sup, inp.modes)?;
    Ok(f.iter()
        .enumerate()
        .map(|(i, v)| (format!("f{}_hz", i + 1), *v))
        .collect())
}

fn convergence_case(dir: &Path) -> Result<BTreeMap<String, f64>, String> {
    #[derive(serde::Deserialize)]
    struct Study {
        name: String,
        diameter: f64,
        meshes: Vec<usize>,
    }
    #[derive(serde::Deserialize)]
    struct Input {
        young: f64,
        poisson: f64,
        density: f64,
        length: f64,
        support: String,
        study: Vec<Study>,
    }
    #[derive(serde::Deserialize)]
    struct Ref {
        frequencies_hz: Vec<f64>,
    }
    let read = |name: &str| -> Result<String, String> {
        let p = dir.join(name);
        std::fs::read_to_string(&p).map_err(|e| format!("{}: {e}", p.display()))
    };
    let inp: Input =
        toml::from_str(&read("input.toml")?).map_err(|e| format!("input.toml: {e}"))?;
    let refs: BTreeMap<String, Ref> =
        toml::from_str(&read("reference.toml")?).map_err(|e| format!("reference.toml: {e}"))?;
    let mat = BeamMaterial {
        young: inp.young,
        poisson: inp.poisson,
        density: inp.density,
    };
    let sup = ShaftSupport::parse(&inp.support)
        .ok_or_else(|| format!("unknown support '{}'", inp.support))?;
    let mut out = BTreeMap::new();
    for st in &inp.study {
        let reference = &refs
            .get(&st.name)
            .ok_or_else(|| format!("reference.toml has no [{}]", st.name))?
            .frequencies_hz;
        let mut errs: Vec<Vec<f64>> = Vec::new();
        for &n in &st.meshes {
            let f = shaft_frequencies(mat, st.diameter, inp.length, n, sup, 12)?;
            // the FE mode nearest each analytic bending frequency (torsion
            // and axial modes are interleaved in the 3-D spectrum)
            let e: Vec<f64> = reference
                .iter()
                .map(|&r| {
                    f.iter()
                        .map(|&v| (v - r).abs() / r)
                        .fold(f64::INFINITY, f64::min)
                })
                .collect();
            errs.push(e);
        }
        if errs.len() < 2 {
            return Err(format!("study {} needs at least two meshes", st.name));
        }
        for (i, _) in reference.iter().enumerate() {
            let e_c = errs[errs.len() - 2][i];
            let e_f = errs[errs.len() - 1][i];
            out.insert(format!("rate_{}_f{}", st.name, i + 1), (e_c / e_f).log2());
            for (k, &n) in st.meshes.iter().enumerate() {
                out.insert(format!("err_{}_f{}_n{n}", st.name, i + 1), errs[k][i]);
            }
        }
    }
    Ok(out)
}

/// A clamped 3-D space frame for benchmarks: an `n × n` grid of steel
/// columns (4 m spacing, 3 m storeys, 0.3 × 0.4 m rectangular sections) over
/// `levels` storeys, beams along x and y at every floor, base nodes
/// clamped. `n = 30, levels = 10` gives 54,000 free DOFs.
pub fn frame(n: usize, levels: usize) -> Result<(DofMap, Vec<TimoshenkoBeam>), String> {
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
    let sec = BeamSection::rectangle(0.3, 0.4, mat.poisson).map_err(|e| e.to_string())?;
    let mut beams = Vec::new();
    let mut push = |a: usize, b: usize| -> Result<(), String> {
        let e = TimoshenkoBeam::new(
            beams.len() as u64 + 1,
            [a, b],
            coords[a],
            coords[b],
            sec,
            mat,
            None,
        )
        .map_err(|e| e.to_string())?;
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
            dofs.fix_node(id(i, j, 0)).map_err(|e| e.to_string())?;
        }
    }
    dofs.renumber();
    Ok((dofs, beams))
}
