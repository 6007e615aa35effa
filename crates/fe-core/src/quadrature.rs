//! Gauss–Legendre quadrature rules on `[−1, 1]`
//! (docs/theory/gear-mesh.md §14, where the sliced mesh uses them).
//!
//! The `n` nodes are the roots of the Legendre polynomial `P_n`, found by
//! Newton's method from the asymptotic first guess
//! `x_i ≈ cos(π (i + 3/4) / (n + 1/2))`, with `P_n` and `P_n'` from the
//! three-term recurrence; the weights are `w_i = 2 / ((1 − x_i²) P_n'(x_i)²)`.
//! A rule of `n` points integrates polynomials up to degree `2n − 1`
//! exactly. Cost: O(n²) flops per Newton sweep, a few sweeps.

use crate::error::{CoreError, Result};

/// Largest number of points [`gauss_legendre`] gives.
pub const MAX_POINTS: usize = 128;

/// The `n`-point Gauss–Legendre rule on `[−1, 1]`: nodes in ascending order
/// and their weights (which sum to 2). `n = 1` is the midpoint rule.
///
/// Errors: `n = 0` or `n >` [`MAX_POINTS`].
pub fn gauss_legendre(n: usize) -> Result<(Vec<f64>, Vec<f64>)> {
    if n == 0 || n > MAX_POINTS {
        return Err(CoreError::InvalidArgument(format!(
            "a Gauss–Legendre rule needs 1 to {MAX_POINTS} points, not {n}"
        )));
    }
    let mut x = vec![0.0; n];
    let mut w = vec![0.0; n];
    // the roots come in ± pairs: solve for the upper half
    for i in 0..n.div_ceil(2) {
        let mut z = (std::f64::consts::PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
        let mut dp = 1.0;
        for _ in 0..100 {
            let (p, d) = legendre(n, z);
            dp = d;
            let step = p / d;
            z -= step;
            if step.abs() <= 4.0 * f64::EPSILON * z.abs().max(1.0) {
                dp = legendre(n, z).1;
                break;
            }
        }
        let wi = 2.0 / ((1.0 - z * z) * dp * dp);
        x[i] = -z;
        x[n - 1 - i] = z;
        w[i] = wi;
        w[n - 1 - i] = wi;
    }
    if n % 2 == 1 {
        x[n / 2] = 0.0;
    }
    Ok((x, w))
}

/// `P_n(z)` and `P_n'(z)` by the recurrence
/// `(k + 1) P_{k+1} = (2k + 1) z P_k − k P_{k−1}`.
fn legendre(n: usize, z: f64) -> (f64, f64) {
    let (mut p0, mut p1) = (1.0, z);
    for k in 1..n {
        let k = k as f64;
        let p2 = ((2.0 * k + 1.0) * z * p1 - k * p0) / (k + 1.0);
        p0 = p1;
        p1 = p2;
    }
    // n ≥ 1: p1 = P_n, p0 = P_{n−1}
    let d = n as f64 * (z * p1 - p0) / (z * z - 1.0);
    (p1, d)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn known_rules() {
        let (x, w) = gauss_legendre(1).unwrap();
        assert_eq!((x, w), (vec![0.0], vec![2.0]));
        let (x, w) = gauss_legendre(2).unwrap();
        let a = 1.0 / 3f64.sqrt();
        assert!((x[0] + a).abs() < 1e-15 && (x[1] - a).abs() < 1e-15);
        assert!((w[0] - 1.0).abs() < 1e-15 && (w[1] - 1.0).abs() < 1e-15);
        let (x, w) = gauss_legendre(3).unwrap();
        let b = 0.6f64.sqrt();
        assert!((x[0] + b).abs() < 1e-15 && x[1] == 0.0 && (x[2] - b).abs() < 1e-15);
        assert!((w[0] - 5.0 / 9.0).abs() < 1e-15 && (w[1] - 8.0 / 9.0).abs() < 1e-15);
        // 5 points (Abramowitz & Stegun Table 25.4)
        let (x, w) = gauss_legendre(5).unwrap();
        assert!((x[4] - 0.906_179_845_938_664).abs() < 1e-14);
        assert!((w[4] - 0.236_926_885_056_189).abs() < 1e-14);
        assert!((w[2] - 0.568_888_888_888_889).abs() < 1e-14);
    }

    #[test]
    fn exact_to_degree_2n_minus_1() {
        for n in [1, 2, 4, 7, 16, 40, MAX_POINTS] {
            let (x, w) = gauss_legendre(n).unwrap();
            assert!(x.windows(2).all(|p| p[0] < p[1]), "n = {n} ascending");
            for deg in 0..2 * n.min(20) {
                let q: f64 = x.iter().zip(&w).map(|(x, w)| w * x.powi(deg as i32)).sum();
                let exact = if deg % 2 == 1 {
                    0.0
                } else {
                    2.0 / (deg as f64 + 1.0)
                };
                assert!(
                    (q - exact).abs() < 1e-13,
                    "n = {n}, degree {deg}: {q} vs {exact}"
                );
            }
        }
    }

    #[test]
    fn bad_counts_are_refused() {
        assert!(gauss_legendre(0).is_err());
        assert!(gauss_legendre(MAX_POINTS + 1).is_err());
    }
}
