//! Shared builders for the integration tests.
#![allow(dead_code)]

use faer::Mat;
use newmark::{RankOneTerm, Rayleigh};

/// A fixed-free spring-mass chain with n DOFs: masses 1 + 0.1 i (kg),
/// springs 1000 (1 + 0.05 i) N/m, plus a grounding spring at DOF 0.
pub fn chain(n: usize) -> (Mat<f64>, Mat<f64>) {
    let mut m = Mat::zeros(n, n);
    let mut k = Mat::zeros(n, n);
    for i in 0..n {
        m[(i, i)] = 1.0 + 0.1 * i as f64;
    }
    k[(0, 0)] += 1000.0;
    for i in 0..n.saturating_sub(1) {
        let s = 1000.0 * (1.0 + 0.05 * i as f64);
        k[(i, i)] += s;
        k[(i + 1, i + 1)] += s;
        k[(i, i + 1)] -= s;
        k[(i + 1, i)] -= s;
    }
    (m, k)
}

/// `nt` sparse rank-one directions across neighbouring DOFs, like a gear
/// mesh coupling two nodes: α = (1, −0.7, 0.3) on DOFs (j, j+1, j+2).
pub fn terms(n: usize, nt: usize) -> Vec<RankOneTerm> {
    (0..nt)
        .map(|j| {
            let i = (j * 3) % (n - 2);
            RankOneTerm::sparse(
                vec![i, i + 1, i + 2],
                vec![1.0, -0.7, 0.3 + 0.01 * j as f64],
            )
            .unwrap()
        })
        .collect()
}

/// Mean mesh stiffness of term j (N/m).
pub fn k_mean(j: usize) -> f64 {
    400.0 * (1.0 + 0.2 * j as f64)
}

/// Mathieu-type stiffness increment of term j at time t (N/m):
/// `k̄_j ε cos(Ω t + φ_j)` with ε = 0.4, Ω = 2 ω_ref.
pub fn k_increment(j: usize, t: f64, omega_mesh: f64) -> f64 {
    k_mean(j) * 0.4 * (omega_mesh * t + 0.7 * j as f64).cos()
}

/// `K₀ = K_chain + Σ k̄_j α_j α_jᵀ`.
pub fn k0_with_means(k: &Mat<f64>, terms: &[RankOneTerm]) -> Mat<f64> {
    let mut out = k.clone();
    let means: Vec<f64> = (0..terms.len()).map(k_mean).collect();
    newmark::assemble_dense_stiffness(k, terms, &means, out.as_mut());
    out
}

pub fn to_csc(a: &Mat<f64>) -> fe_core::CscMatrix {
    let n = a.nrows();
    let d: Vec<f64> = (0..n * n).map(|p| a[(p % n, p / n)]).collect();
    fe_core::CscMatrix::from_dense(n, n, &d).unwrap()
}

pub fn rayleigh() -> Rayleigh {
    Rayleigh::from_two_frequencies(20.0, 0.02, 200.0, 0.03).unwrap()
}

/// Largest |x_i − y_i| over largest |y_i|.
pub fn rel_diff(x: &[f64], y: &[f64]) -> f64 {
    let scale = y.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let d = x
        .iter()
        .zip(y)
        .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
    d / scale
}
