//! Verification of the modal solver on problems with known spectra.
//!
//! The Neumann (free) Laplacian of an `nx × ny` grid with unit masses has
//! the eigenvalues `λ_pq = (2 − 2cos(pπ/nx)) + (2 − 2cos(qπ/ny))`,
//! p = 0..nx−1, q = 0..ny−1 (separable discrete cosine modes; Strang, SIAM
//! Review 41, 1999). On a square grid every λ_pq with p ≠ q is a double
//! eigenvalue, and λ_00 = 0 is a rigid mode: the hardest case for a
//! single-vector Lanczos method, and an exact reference for all of them.
use fe_core::CscMatrix;
use fe_core::linalg::sturm_count;
use fe_core::modal::{ModalOptions, solve_modes};

fn grid_laplacian(nx: usize, ny: usize) -> (CscMatrix, CscMatrix) {
    let id = |i: usize, j: usize| j * nx + i;
    let n = nx * ny;
    let mut t = Vec::new();
    let mut spring = |a: usize, b: usize| {
        t.push((a, a, 1.0));
        t.push((b, b, 1.0));
        t.push((a, b, -1.0));
        t.push((b, a, -1.0));
    };
    for j in 0..ny {
        for i in 0..nx {
            if i + 1 < nx {
                spring(id(i, j), id(i + 1, j));
            }
            if j + 1 < ny {
                spring(id(i, j), id(i, j + 1));
            }
        }
    }
    let k = CscMatrix::from_triplets(n, n, &t).unwrap();
    let m = CscMatrix::diagonal(&vec![1.0; n]);
    (k, m)
}

fn exact(nx: usize, ny: usize, count: usize) -> Vec<f64> {
    let mut v = Vec::new();
    for p in 0..nx {
        for q in 0..ny {
            let a = 2.0 - 2.0 * (p as f64 * std::f64::consts::PI / nx as f64).cos();
            let b = 2.0 - 2.0 * (q as f64 * std::f64::consts::PI / ny as f64).cos();
            v.push(a + b);
        }
    }
    v.sort_by(f64::total_cmp);
    v.truncate(count);
    v
}

fn check(nx: usize, ny: usize, modes: usize, dense: Option<bool>) {
    let (k, m) = grid_laplacian(nx, ny);
    let mut opts = ModalOptions::with_modes(modes);
    opts.dense = dense;
    opts.shift = Some(-0.01);
    let r = solve_modes(&k, &m, &opts).unwrap();
    let ex = exact(nx, ny, modes);
    for (i, (a, b)) in r.eigenvalues.iter().zip(&ex).enumerate() {
        // absolute 1e-9 on eigenvalues of order 1e-2..1: the Ritz values are
        // converged to a relative residual of 1e-10 and refined by the
        // Rayleigh quotient, whose error is quadratic in the residual
        assert!((a - b).abs() < 1e-9, "{nx}x{ny} mode {i}: {a} vs exact {b}");
    }
    for (i, res) in r.residuals.iter().enumerate() {
        // the Lanczos tolerance 1e-10 on the operator residual bounds the
        // backward error by about tol·(λ − σ)/(‖K‖ + |λ|‖M‖) < 1e-10
        assert!(*res < 1e-10, "backward error of mode {i}: {res}");
    }
    assert!(
        r.orthogonality_error < 1e-8,
        "M-orthogonality {}",
        r.orthogonality_error
    );
    if dense != Some(true) {
        let s = r.sturm.as_ref().unwrap();
        assert_eq!(s.count, modes.max(s.count.min(modes)), "Sturm {s:?}");
    }
}

#[test]
fn square_grid_with_double_eigenvalues_sparse() {
    // 40×40 = 1600 DOFs: sparse path; 20 modes hold 7 double pairs
    check(40, 40, 20, Some(false));
}

#[test]
fn square_grid_dense_path_agrees() {
    check(12, 12, 20, Some(true));
}

#[test]
fn rectangular_grid_many_modes() {
    check(60, 23, 30, None);
}

#[test]
fn sturm_count_matches_spectrum_on_large_grid() {
    // 120 × 110 = 13,200 DOFs: large enough for faer's supernodal LDLᵀ
    let (k, m) = grid_laplacian(120, 110);
    let ex = exact(120, 110, 200);
    for &bound in &[0.001, 0.01, 0.05] {
        let expected = ex.iter().filter(|&&l| l < bound).count();
        assert!(expected < 200);
        assert_eq!(
            sturm_count(&k, &m, bound).unwrap(),
            expected,
            "bound {bound}"
        );
    }
}

#[test]
fn bad_inputs_are_errors() {
    let (k, m) = grid_laplacian(5, 5);
    assert!(solve_modes(&k, &m, &ModalOptions::with_modes(0)).is_err());
    let mut o = ModalOptions::with_modes(3);
    o.shift = Some(1.0);
    o.dense = Some(false);
    assert!(solve_modes(&k, &m, &o).is_err());
    let small = CscMatrix::diagonal(&[1.0, 2.0]);
    assert!(solve_modes(&k, &small, &ModalOptions::with_modes(3)).is_err());
    // M not positive definite
    let mz = CscMatrix::diagonal(&[0.0; 25]);
    assert!(solve_modes(&k, &mz, &ModalOptions::with_modes(3)).is_err());
}
