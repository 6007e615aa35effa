//! Reference problems of the shell literature, solved with this crate's
//! element and generators (docs/theory/shells.md §8; the validation cases
//! `fe-shell-*` compare them with the published values), and the CalculiX
//! cross-check models ([`ccx_model`]).
//!
//! | problem | set-up | returns |
//! |---|---|---|
//! | [`scordelis_lo`] | Scordelis–Lo roof, ¼ model, self-weight | `w_mid_edge` (finest mesh), `w_n<N>` per mesh |
//! | [`pinched_cylinder`] | pinched cylinder with rigid diaphragms, ⅛ model | `w_load`, `w_n<N>` |
//! | [`pinched_hemisphere`] | MacNeal–Harder hemisphere with 18° hole, ¼ model | `u_load`, `u_n<N>` |
//! | [`twisted_beam`] | MacNeal–Harder twisted beam, both tip loads | `u_inplane`, `u_outofplane`, per refinement |
//! | [`leissa_cantilever`] | CFFF square plate frequencies | `lambda1`…`lambda5` |
//!
//! Each takes the mesh sizes to solve (elements per side, or the
//! refinement factor of the twisted beam) and returns the results by name;
//! the geometry and loads are the literature set-ups (not tunable).

use std::collections::BTreeMap;
use std::f64::consts::PI;

use crate::element::{ShellMaterial, ShellOptions};
use crate::error::{Result, ShellError};
use crate::from_mesh::elements_from_mesh;
use crate::generators::{self, AnnulusSpec, ShellProps};
use crate::model::{assemble, fix_orphans, fix_where, load_vector};
use fe_core::{Dof, DofMap, Mesh};

fn props(t: f64, e: f64, nu: f64, rho: f64) -> ShellProps {
    ShellProps {
        thickness: t,
        material: ShellMaterial {
            young: e,
            poisson: nu,
            density: rho,
        },
        material_name: "MAT".into(),
    }
}

fn near(a: [f64; 3], b: [f64; 3], tol: f64) -> bool {
    (a[0] - b[0]).abs() < tol && (a[1] - b[1]).abs() < tol && (a[2] - b[2]).abs() < tol
}

fn node_at(mesh: &Mesh, x: [f64; 3], tol: f64) -> Result<usize> {
    mesh.nodes
        .iter()
        .position(|n| near(n.xyz, x, tol))
        .ok_or_else(|| ShellError::Validation(format!("no node at {x:?}")))
}

/// A static solve: constraints by predicate, point loads and/or a surface load.
struct StaticCase<'a> {
    mesh: &'a Mesh,
    fixes: Vec<(Box<dyn Fn([f64; 3]) -> bool + 'a>, Vec<Dof>)>,
    q: Option<[f64; 3]>,
    points: Vec<(usize, Dof, f64)>,
}

impl StaticCase<'_> {
    fn solve(&self) -> Result<(DofMap, Vec<f64>)> {
        let elements = elements_from_mesh(self.mesh, crate::BlockSelection::AllShells)?;
        let mut dofs = DofMap::new(self.mesh.nodes.len());
        for (pred, d) in &self.fixes {
            fix_where(&mut dofs, self.mesh, pred, d)?;
        }
        fix_orphans(&mut dofs, self.mesh.nodes.len(), &elements)?;
        dofs.renumber();
        let asm = assemble(&elements, &dofs, 1)?;
        let f = load_vector(&elements, &dofs, self.q, &self.points);
        let u = fe_core::linalg::static_solve(&asm.k, &f)?;
        Ok((dofs, u))
    }
}

fn disp(dofs: &DofMap, u: &[f64], node: usize, d: Dof) -> f64 {
    dofs.free(node, d).map(|i| u[i]).unwrap_or(0.0)
}

/// Scordelis–Lo roof (docs/theory/shells.md §8): R = 25, L = 50, t = 0.25, E = 4.32e8,
/// ν = 0, 80° arc, 90 per unit area downward, rigid (soft) diaphragms. ¼
/// model on [`generators::cylinder_segment`] (axis z, z = 0 diaphragm,
/// z = 25 mid-span symmetry, φ ∈ [50°, 90°], crown at φ = 90°, y vertical).
/// Returns the downward deflection at the mid-span free edge.
pub fn scordelis_lo(ns: &[usize]) -> Result<BTreeMap<String, f64>> {
    let (r, half, t) = (25.0, 25.0, 0.25);
    let mut out = BTreeMap::new();
    let mut last = 0.0;
    for &n in ns {
        let p = props(t, 4.32e8, 0.0, 1.0);
        let mesh = generators::cylinder_segment(
            r,
            half,
            50f64.to_radians(),
            90f64.to_radians(),
            n,
            n,
            &p,
        )?;
        let tol = 1e-6;
        let case = StaticCase {
            mesh: &mesh,
            fixes: vec![
                (
                    Box::new(|x: [f64; 3]| x[2].abs() < tol),
                    vec![Dof::Ux, Dof::Uy],
                ),
                (
                    Box::new(|x: [f64; 3]| (x[2] - half).abs() < tol),
                    vec![Dof::Uz, Dof::Rx, Dof::Ry],
                ),
                (
                    Box::new(|x: [f64; 3]| x[0].abs() < tol),
                    vec![Dof::Ux, Dof::Ry, Dof::Rz],
                ),
            ],
            q: Some([0.0, -90.0, 0.0]),
            points: vec![],
        };
        let (dofs, u) = case.solve()?;
        let a = 50f64.to_radians();
        let node = node_at(&mesh, [r * a.cos(), r * a.sin(), half], 1e-6)?;
        last = -disp(&dofs, &u, node, Dof::Uy);
        out.insert(format!("w_n{n}"), last);
    }
    out.insert("w_mid_edge".into(), last);
    Ok(out)
}

/// Pinched cylinder with rigid diaphragms (docs/theory/shells.md §8): R = 300,
/// L = 600, t = 3, E = 3e6, ν = 0.3, unit pinching pair at mid-length; ⅛
/// model, P/4 at the loaded corner. Returns the inward displacement under
/// the load.
pub fn pinched_cylinder(ns: &[usize]) -> Result<BTreeMap<String, f64>> {
    let (r, half, t) = (300.0, 300.0, 3.0);
    let mut out = BTreeMap::new();
    let mut last = 0.0;
    for &n in ns {
        let p = props(t, 3e6, 0.3, 1.0);
        let mesh = generators::cylinder_segment(r, half, 0.0, PI / 2.0, n, n, &p)?;
        let tol = 1e-6;
        let load = node_at(&mesh, [r, 0.0, 0.0], 1e-6)?;
        let case = StaticCase {
            mesh: &mesh,
            fixes: vec![
                (
                    Box::new(|x: [f64; 3]| x[2].abs() < tol),
                    vec![Dof::Uz, Dof::Rx, Dof::Ry],
                ),
                (
                    Box::new(|x: [f64; 3]| (x[2] - half).abs() < tol),
                    vec![Dof::Ux, Dof::Uy],
                ),
                (
                    Box::new(|x: [f64; 3]| x[1].abs() < tol),
                    vec![Dof::Uy, Dof::Rx, Dof::Rz],
                ),
                (
                    Box::new(|x: [f64; 3]| x[0].abs() < tol),
                    vec![Dof::Ux, Dof::Ry, Dof::Rz],
                ),
            ],
            q: None,
            points: vec![(load, Dof::Ux, -0.25)],
        };
        let (dofs, u) = case.solve()?;
        last = -disp(&dofs, &u, load, Dof::Ux);
        out.insert(format!("w_n{n}"), last);
    }
    out.insert("w_load".into(), last);
    Ok(out)
}

/// Pinched hemisphere with an 18° hole (MacNeal–Harder 1985;
/// docs/theory/shells.md §8): R = 10, t = 0.04, E = 6.825e7, ν = 0.3, ¼ model, radial loads 1
/// (out at (R,0,0), in at (0,R,0)), one axial restraint. Returns the
/// outward displacement at (R,0,0).
pub fn pinched_hemisphere(ns: &[usize]) -> Result<BTreeMap<String, f64>> {
    let (r, t) = (10.0, 0.04);
    let top = 72f64.to_radians();
    let mut out = BTreeMap::new();
    let mut last = 0.0;
    for &n in ns {
        let p = props(t, 6.825e7, 0.3, 1.0);
        let mesh = generators::mapped_surface(
            n,
            n,
            r,
            &|u, v| {
                let (ph, th) = (u * PI / 2.0, v * top);
                [
                    r * th.cos() * ph.cos(),
                    r * th.cos() * ph.sin(),
                    r * th.sin(),
                ]
            },
            &|x| x,
            &p,
        )?;
        let tol = 1e-6;
        let a = node_at(&mesh, [r, 0.0, 0.0], 1e-6)?;
        let b = node_at(&mesh, [0.0, r, 0.0], 1e-6)?;
        let xa = mesh.nodes[a].xyz;
        let case = StaticCase {
            mesh: &mesh,
            fixes: vec![
                (
                    Box::new(|x: [f64; 3]| x[1].abs() < tol),
                    vec![Dof::Uy, Dof::Rx, Dof::Rz],
                ),
                (
                    Box::new(|x: [f64; 3]| x[0].abs() < tol),
                    vec![Dof::Ux, Dof::Ry, Dof::Rz],
                ),
                (Box::new(move |x: [f64; 3]| near(x, xa, tol)), vec![Dof::Uz]),
            ],
            q: None,
            points: vec![(a, Dof::Ux, 1.0), (b, Dof::Uy, -1.0)],
        };
        let (dofs, u) = case.solve()?;
        last = disp(&dofs, &u, a, Dof::Ux);
        out.insert(format!("u_n{n}"), last);
    }
    out.insert("u_load".into(), last);
    Ok(out)
}

/// MacNeal–Harder twisted beam (docs/theory/shells.md §8): L = 12, width 1.1,
/// t = 0.32, 90° pretwist, E = 29e6, ν = 0.22, root clamped; mesh
/// `(2f) × (12f)` for each refinement `f`; unit tip load (consistent
/// edge distribution) along the tip width ("in-plane") and normal to the
/// tip ("out-of-plane"); displacement of the tip centre along the load.
pub fn twisted_beam(fs: &[usize]) -> Result<BTreeMap<String, f64>> {
    let (l, w, t) = (12.0, 1.1, 0.32);
    let mut out = BTreeMap::new();
    let (mut li, mut lo) = (0.0, 0.0);
    for &f in fs {
        let (nl, nw) = (12 * f, 2 * f);
        let p = props(t, 29e6, 0.22, 1.0);
        let mesh = generators::mapped_surface(
            nl,
            nw,
            l,
            &|u, v| {
                let x = u * l;
                let s = (v - 0.5) * w;
                let a = 0.5 * PI * x / l;
                [x, s * a.cos(), s * a.sin()]
            },
            &|x| {
                let a = 0.5 * PI * x[0] / l;
                [0.0, -a.sin(), a.cos()]
            },
            &p,
        )?;
        // tip nodes sorted by their width coordinate (z at the tip)
        let mut tip: Vec<(usize, f64)> = mesh
            .nodes
            .iter()
            .enumerate()
            .filter(|(_, n)| (n.xyz[0] - l).abs() < 1e-9)
            .map(|(i, n)| (i, n.xyz[2]))
            .collect();
        tip.sort_by(|a, b| a.1.total_cmp(&b.1));
        if tip.len() != 2 * nw + 1 {
            return Err(ShellError::Validation(
                "twisted beam: tip node count".into(),
            ));
        }
        // consistent edge weights of quadratic edges: 1/6, 4/6, 1/6 per element
        let mut wts = vec![0.0; tip.len()];
        for e in 0..nw {
            wts[2 * e] += 1.0 / 6.0 / nw as f64;
            wts[2 * e + 1] += 4.0 / 6.0 / nw as f64;
            wts[2 * e + 2] += 1.0 / 6.0 / nw as f64;
        }
        let centre = tip[nw].0;
        let mut res = [0.0; 2];
        for (k, d) in [Dof::Uz, Dof::Uy].into_iter().enumerate() {
            let points: Vec<(usize, Dof, f64)> = tip
                .iter()
                .zip(&wts)
                .map(|(&(i, _), &wt)| (i, d, wt))
                .collect();
            let case = StaticCase {
                mesh: &mesh,
                fixes: vec![(Box::new(|x: [f64; 3]| x[0].abs() < 1e-9), Dof::ALL.to_vec())],
                q: None,
                points,
            };
            let (dofs, u) = case.solve()?;
            res[k] = disp(&dofs, &u, centre, d);
        }
        li = res[0];
        lo = res[1];
        out.insert(format!("u_inplane_f{f}"), li);
        out.insert(format!("u_outofplane_f{f}"), lo);
    }
    out.insert("u_inplane".into(), li);
    out.insert("u_outofplane".into(), lo);
    Ok(out)
}

/// Cantilever (CFFF) square plate, a = 1 m, t = 0.01 m, steel, ν = 0.3:
/// the first five `λ = ω a² √(ρt/D)` (Leissa 1969).
pub fn leissa_cantilever(ns: &[usize]) -> Result<BTreeMap<String, f64>> {
    let (a, t): (f64, f64) = (1.0, 0.01);
    let mat = ShellMaterial {
        young: 210e9,
        poisson: 0.3,
        density: 7850.0,
    };
    let d = mat.young * t.powi(3) / (12.0 * (1.0 - mat.poisson.powi(2)));
    let mut out = BTreeMap::new();
    let mut last = Vec::new();
    for &n in ns {
        let p = ShellProps {
            thickness: t,
            material: mat,
            material_name: "STEEL".into(),
        };
        let mesh = generators::rectangle(a, a, n, n, &p)?;
        let run = crate::model::modal_analysis(&mesh, &["CLAMPED"], 5, ShellOptions::default(), 1)?;
        last = run
            .frequencies_hz
            .iter()
            .map(|f| 2.0 * PI * f * a * a * (mat.density * t / d).sqrt())
            .collect();
        for (i, l) in last.iter().enumerate() {
            out.insert(format!("lambda{}_n{n}", i + 1), *l);
        }
    }
    for (i, l) in last.iter().enumerate() {
        out.insert(format!("lambda{}", i + 1), *l);
    }
    Ok(out)
}

/// A CalculiX cross-check model: the mesh, the clamped node sets, and the
/// number of modes. The same function writes the `ccx/model.inp` of the case
/// (example `ccx_cases`) and builds the flexdrive model, so both solve the
/// same mesh.
pub fn ccx_model(name: &str) -> Result<(Mesh, Vec<&'static str>, usize)> {
    let steel = ShellProps::default();
    match name {
        // 0.6 m × 0.4 m × 8 mm steel plate clamped along x = 0
        "cantilever-plate" => {
            let p = ShellProps {
                thickness: 0.008,
                ..steel
            };
            Ok((
                generators::rectangle(0.6, 0.4, 24, 16, &p)?,
                vec!["CLAMPED"],
                12,
            ))
        }
        // ring-gear rim R = 0.75 m, L = 0.3 m, t = 0.04 m, clamped at z = 0
        "clamped-rim" => {
            let p = ShellProps {
                thickness: 0.04,
                ..steel
            };
            Ok((
                generators::cylinder(0.75, 0.3, 48, 6, &p)?,
                vec!["CLAMPED"],
                12,
            ))
        }
        // free-free ring R = 0.5 m, width 0.08 m, t = 0.02 m
        "free-ring" => {
            let p = ShellProps {
                thickness: 0.02,
                ..steel
            };
            Ok((generators::cylinder(0.5, 0.08, 48, 2, &p)?, vec![], 14))
        }
        // annular plate ri = 0.15, ro = 0.5, t = 0.015, clamped at the bore
        "clamped-annulus" => {
            let p = ShellProps {
                thickness: 0.015,
                ..steel
            };
            let spec = AnnulusSpec {
                inner_radius: 0.15,
                outer_radius: 0.5,
                z: 0.0,
                n_circ: 64,
                n_radial: 12,
                holes: None,
            };
            Ok((generators::annulus(&spec, &p)?, vec!["CLAMPED"], 12))
        }
        // carrier-type plate: the annulus above with 5 pin holes (r = 0.05 m
        // on a 0.325 m pitch circle), clamped at the bore
        "holed-annulus" => {
            let p = ShellProps {
                thickness: 0.015,
                ..steel
            };
            let spec = AnnulusSpec {
                inner_radius: 0.15,
                outer_radius: 0.5,
                z: 0.0,
                n_circ: 40,
                n_radial: 8,
                holes: Some(generators::HolePattern {
                    count: 5,
                    pitch_radius: 0.325,
                    radius: 0.05,
                    n_ring: 4,
                }),
            };
            Ok((generators::annulus(&spec, &p)?, vec!["CLAMPED"], 12))
        }
        other => Err(ShellError::Validation(format!("unknown ccx model {other}"))),
    }
}
