//! Runners `fe-beam/...`.
//!
//! * `fe-beam/shaft-modal`: a uniform circular shaft of `elements`
//!   Timoshenko elements along x with boundary conditions `pinned-pinned`,
//!   `cantilever` or `free-free` (`input.toml` of the case); returns
//!   `f1_hz … fN_hz`.
//! * `fe-beam/convergence`: pinned-pinned shafts of several diameters and
//!   mesh sequences; returns the observed convergence rates of the first two
//!   bending frequencies, `rate_<study>_f1`, `rate_<study>_f2` (log₂ of the
//!   error ratio of the two finest meshes), and every error `err_…`.
use std::collections::BTreeMap;

use fe_beam::BeamMaterial;
use fe_beam::problems::{ShaftSupport, shaft_frequencies};

use crate::{CaseContext, ErrorKind, Quantities};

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

fn support(s: &str) -> Result<ShaftSupport, ErrorKind> {
    ShaftSupport::parse(s).ok_or_else(|| ErrorKind::input(format!("unknown support '{s}'")))
}

pub(crate) fn shaft_modal(ctx: &CaseContext) -> Result<Quantities, ErrorKind> {
    let inp: ShaftInput = ctx.toml_file("input.toml")?;
    let mat = BeamMaterial {
        young: inp.young,
        poisson: inp.poisson,
        density: inp.density,
    };
    let sup = support(&inp.support)?;
    let f = shaft_frequencies(mat, inp.diameter, inp.length, inp.elements, sup, inp.modes)?;
    Ok(f.iter()
        .enumerate()
        .map(|(i, v)| (format!("f{}_hz", i + 1), *v))
        .collect())
}

pub(crate) fn convergence(ctx: &CaseContext) -> Result<Quantities, ErrorKind> {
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
    let inp: Input = ctx.toml_file("input.toml")?;
    let refs: BTreeMap<String, Ref> = ctx.toml_file("reference.toml")?;
    let mat = BeamMaterial {
        young: inp.young,
        poisson: inp.poisson,
        density: inp.density,
    };
    let sup = support(&inp.support)?;
    let mut out = Quantities::new();
    for st in &inp.study {
        let reference = &refs
            .get(&st.name)
            .ok_or_else(|| ErrorKind::input(format!("reference.toml has no [{}]", st.name)))?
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
            return Err(ErrorKind::input(format!(
                "study {} needs at least two meshes",
                st.name
            )));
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
