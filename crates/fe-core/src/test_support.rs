//! Element conformance checks shared by every element crate (feature
//! `test-support`). Each check returns `Err(message)` describing the
//! violation, so tests can `assert!(check(..).is_ok(), ..)` or `unwrap()`.

use faer::{Mat, Side};

use crate::element::Element;

pub mod spectra;

/// Dense stiffness and mass of an element (column-major, `6n × 6n`).
pub fn element_matrices(e: &dyn Element) -> Result<(Vec<f64>, Vec<f64>), String> {
    let n = e.n_dofs();
    let mut k = vec![0.0; n * n];
    let mut m = vec![0.0; n * n];
    e.stiffness(&mut k).map_err(|x| x.to_string())?;
    e.mass(&mut m).map_err(|x| x.to_string())?;
    Ok((k, m))
}

/// The six rigid-body displacement fields of nodes at `coords` (in the
/// node-major DOF order): three translations, then rotations about x, y, z
/// through the centroid (`u = ω × (x − x̄)`, nodal rotations = ω).
pub fn rigid_body_modes(coords: &[[f64; 3]]) -> Vec<Vec<f64>> {
    let nn = coords.len();
    let mut c = [0.0; 3];
    for x in coords {
        for d in 0..3 {
            c[d] += x[d] / nn as f64;
        }
    }
    let mut out = Vec::new();
    for t in 0..3 {
        let mut v = vec![0.0; 6 * nn];
        for a in 0..nn {
            v[6 * a + t] = 1.0;
        }
        out.push(v);
    }
    for r in 0..3 {
        let mut w = [0.0; 3];
        w[r] = 1.0;
        let mut v = vec![0.0; 6 * nn];
        for (a, x) in coords.iter().enumerate() {
            let d = [x[0] - c[0], x[1] - c[1], x[2] - c[2]];
            let u = [
                w[1] * d[2] - w[2] * d[1],
                w[2] * d[0] - w[0] * d[2],
                w[0] * d[1] - w[1] * d[0],
            ];
            v[6 * a..6 * a + 3].copy_from_slice(&u);
            v[6 * a + 3 + r] = 1.0;
        }
        out.push(v);
    }
    out
}

/// K and M symmetric to `tol` (relative to their largest entry).
pub fn check_symmetry(e: &dyn Element, tol: f64) -> Result<(), String> {
    let (k, m) = element_matrices(e)?;
    let n = e.n_dofs();
    let ak = crate::element::dense::asymmetry(&k, n);
    let am = crate::element::dense::asymmetry(&m, n);
    if ak > tol || am > tol {
        return Err(format!("asymmetry K {ak:.3e}, M {am:.3e} > {tol:.1e}"));
    }
    Ok(())
}

/// Rigid-body motion produces no strain energy: `‖K r‖ ≤ tol·‖K‖·‖r‖` for
/// each of the six rigid modes.
pub fn check_rigid_body_energy(
    e: &dyn Element,
    coords: &[[f64; 3]],
    tol: f64,
) -> Result<(), String> {
    let (k, _) = element_matrices(e)?;
    let n = e.n_dofs();
    let kmax = k.iter().fold(0.0f64, |a, v| a.max(v.abs()));
    for (i, r) in rigid_body_modes(coords).iter().enumerate() {
        let rn = r.iter().map(|v| v * v).sum::<f64>().sqrt();
        let mut worst = 0.0f64;
        for row in 0..n {
            let mut s = 0.0;
            for col in 0..n {
                s += k[col * n + row] * r[col];
            }
            worst = worst.max(s.abs());
        }
        if worst > tol * kmax * rn.max(1.0) {
            return Err(format!(
                "rigid mode {i}: |K r|_max = {worst:.3e} > {tol:.1e}·|K|·|r| ({:.3e})",
                tol * kmax * rn
            ));
        }
    }
    Ok(())
}

/// Eigenvalues of the element stiffness, ascending.
pub fn stiffness_eigenvalues(e: &dyn Element) -> Result<Vec<f64>, String> {
    let (k, _) = element_matrices(e)?;
    let n = e.n_dofs();
    let km = Mat::<f64>::from_fn(n, n, |i, j| 0.5 * (k[j * n + i] + k[i * n + j]));
    km.self_adjoint_eigenvalues(Side::Lower)
        .map_err(|x| format!("{x:?}"))
}

/// Exactly `expected` eigenvalues of K are zero (below `tol·λ_max`) and
/// none is negative beyond that tolerance.
pub fn check_zero_energy_modes(e: &dyn Element, expected: usize, tol: f64) -> Result<(), String> {
    let ev = stiffness_eigenvalues(e)?;
    let lmax = ev.iter().fold(0.0f64, |a, v| a.max(v.abs()));
    let zeros = ev.iter().filter(|v| v.abs() <= tol * lmax).count();
    if let Some(neg) = ev.iter().find(|&&v| v < -tol * lmax) {
        return Err(format!(
            "negative stiffness eigenvalue {neg:.3e} (λmax {lmax:.3e})"
        ));
    }
    if zeros != expected {
        return Err(format!(
            "{zeros} zero-energy modes, expected {expected} (eigenvalues: {:?})",
            &ev[..ev.len().min(expected + 3)]
        ));
    }
    Ok(())
}

/// Translational rigid-body kinetic energy gives the total mass in x, y and z.
pub fn check_total_mass(
    e: &dyn Element,
    coords: &[[f64; 3]],
    mass: f64,
    tol: f64,
) -> Result<(), String> {
    let (_, m) = element_matrices(e)?;
    let n = e.n_dofs();
    for (d, r) in rigid_body_modes(coords).iter().take(3).enumerate() {
        let got = crate::element::dense::quad(&m, n, r, r);
        if (got - mass).abs() > tol * mass.abs() {
            return Err(format!("direction {d}: mass {got} ≠ {mass}"));
        }
    }
    Ok(())
}

/// M positive definite (smallest eigenvalue > 0).
pub fn check_mass_positive_definite(e: &dyn Element) -> Result<(), String> {
    let (_, m) = element_matrices(e)?;
    let n = e.n_dofs();
    let mm = Mat::<f64>::from_fn(n, n, |i, j| 0.5 * (m[j * n + i] + m[i * n + j]));
    let ev = mm
        .self_adjoint_eigenvalues(Side::Lower)
        .map_err(|x| format!("{x:?}"))?;
    match ev.first() {
        Some(&v) if v > 0.0 => Ok(()),
        v => Err(format!(
            "mass matrix not positive definite, smallest eigenvalue {v:?}"
        )),
    }
}

/// Rotation matrix about a unit axis by `angle` (rad), Rodrigues' formula.
pub fn rotation(axis: [f64; 3], angle: f64) -> [[f64; 3]; 3] {
    let nrm = (axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]).sqrt();
    let [x, y, z] = [axis[0] / nrm, axis[1] / nrm, axis[2] / nrm];
    let (s, c) = angle.sin_cos();
    let t = 1.0 - c;
    [
        [t * x * x + c, t * x * y - s * z, t * x * z + s * y],
        [t * x * y + s * z, t * y * y + c, t * y * z - s * x],
        [t * x * z - s * y, t * y * z + s * x, t * z * z + c],
    ]
}

/// Invariance under a rigid rotation `r` of the element: with `T =
/// blkdiag(R, R, …)`, the rotated element's matrices must equal `T K Tᵀ`
/// and `T M Tᵀ` to `tol` (relative).
pub fn check_rotation_invariance(
    original: &dyn Element,
    rotated: &dyn Element,
    r: [[f64; 3]; 3],
    tol: f64,
) -> Result<(), String> {
    let (k0, m0) = element_matrices(original)?;
    let (k1, m1) = element_matrices(rotated)?;
    let n = original.n_dofs();
    let tmat = |i: usize, j: usize| -> f64 { if i / 3 == j / 3 { r[i % 3][j % 3] } else { 0.0 } };
    for (a, b, what) in [(&k0, &k1, "K"), (&m0, &m1, "M")] {
        let scale = a.iter().fold(0.0f64, |s, v| s.max(v.abs()));
        // T A Tᵀ, T block diagonal with 3×3 blocks
        let mut worst = 0.0f64;
        for i in 0..n {
            for j in 0..n {
                let mut s = 0.0;
                let bi = 3 * (i / 3);
                let bj = 3 * (j / 3);
                for p in bi..bi + 3 {
                    for q in bj..bj + 3 {
                        s += tmat(i, p) * a[q * n + p] * tmat(j, q);
                    }
                }
                worst = worst.max((s - b[j * n + i]).abs());
            }
        }
        if worst > tol * scale {
            return Err(format!(
                "{what} not rotation invariant: error {worst:.3e} vs scale {scale:.3e}"
            ));
        }
    }
    Ok(())
}
