//! Modal truncation with static correction ([`Modes::truncated`]): the
//! truncated set stays mass-normalised and stiffness-diagonal, reproduces the
//! full static deflection of every direction it was built for, and brings a
//! low-frequency response closer to the full model than plain truncation.

use faer::Mat;
use newmark::{Modes, dense_modes};
use proptest::prelude::*;

/// A tridiagonal (chain) stiffness with extra random couplings and a
/// positive diagonal mass: symmetric positive definite for any draw.
fn system(n: usize, seed: u64) -> (Mat<f64>, Mat<f64>) {
    let mut s = seed
        .wrapping_mul(6364136223846793005)
        .wrapping_add(1442695040888963407);
    let mut next = move || {
        s = s
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((s >> 11) as f64) / ((1u64 << 53) as f64)
    };
    let mut k = Mat::<f64>::zeros(n, n);
    for i in 0..n {
        let ki = 1e6 * (0.5 + next());
        k[(i, i)] += ki;
        if i + 1 < n {
            k[(i, i)] += ki;
            k[(i + 1, i + 1)] += ki;
            k[(i, i + 1)] -= ki;
            k[(i + 1, i)] -= ki;
        }
    }
    for _ in 0..n {
        let (i, j) = (
            (next() * n as f64) as usize % n,
            (next() * n as f64) as usize % n,
        );
        if i != j {
            let c = 1e5 * next();
            k[(i, i)] += c;
            k[(j, j)] += c;
            k[(i, j)] -= c;
            k[(j, i)] -= c;
        }
    }
    let m = Mat::from_fn(n, n, |i, j| if i == j { 1.0 + next() } else { 0.0 });
    (m, k)
}

fn unit(n: usize, i: usize) -> Vec<f64> {
    (0..n).map(|j| if j == i { 1.0 } else { 0.0 }).collect()
}

/// `K⁻¹ f` by a dense solve.
fn static_full(k: &Mat<f64>, f: &[f64]) -> Vec<f64> {
    let mut b = f.to_vec();
    newmark::dense_spd_solve(k, &mut b).expect("SPD");
    b
}

/// `Φ Λ⁻¹ Φᵀ f`: the static deflection in the span of `modes`.
fn static_modal(modes: &Modes, f: &[f64]) -> Vec<f64> {
    let (n, r) = (modes.phi.nrows(), modes.phi.ncols());
    let q: Vec<f64> = (0..r)
        .map(|j| (0..n).map(|i| modes.phi[(i, j)] * f[i]).sum::<f64>() / modes.lambda[j])
        .collect();
    (0..n)
        .map(|i| (0..r).map(|j| modes.phi[(i, j)] * q[j]).sum())
        .collect()
}

/// Harmonic response `(K − ω² M)⁻¹ f` in the span of `modes` (undamped).
fn harmonic_modal(modes: &Modes, f: &[f64], w2: f64) -> Vec<f64> {
    let (n, r) = (modes.phi.nrows(), modes.phi.ncols());
    let q: Vec<f64> = (0..r)
        .map(|j| (0..n).map(|i| modes.phi[(i, j)] * f[i]).sum::<f64>() / (modes.lambda[j] - w2))
        .collect();
    (0..n)
        .map(|i| (0..r).map(|j| modes.phi[(i, j)] * q[j]).sum())
        .collect()
}

fn max_rel(a: &[f64], b: &[f64]) -> f64 {
    let scale = b.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    a.iter()
        .zip(b)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()))
        / scale
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(32))]

    /// Orthonormality, ascending eigenvalues, kept modes untouched and the
    /// exact static deflection of every correction direction. Tolerances:
    /// cond(K) of these systems is below ~1e4, so ε·cond ≈ 1e-12; 1e-9
    /// leaves margin for the dense eigen-solve's residual.
    #[test]
    fn truncated_modes_are_orthonormal_and_statically_exact(
        n in 8usize..30,
        keep_frac in 0.1f64..0.9,
        seed in any::<u64>(),
        loads in proptest::collection::vec(0usize..1000, 1..5),
    ) {
        let (m, k) = system(n, seed);
        let all = dense_modes(&m, &k, None).unwrap();
        let keep = ((keep_frac * n as f64) as usize).max(1);
        let f: Vec<Vec<f64>> = loads.iter().map(|&i| unit(n, i % n)).collect();
        let t = all.truncated(keep, &f).unwrap();
        let r = t.phi.ncols();
        prop_assert!(r >= keep && r <= keep + f.len());
        prop_assert_eq!(t.lambda.len(), r);
        let mm = t.phi.transpose() * &m * &t.phi;
        let kk = t.phi.transpose() * &k * &t.phi;
        let lmax = t.lambda[r - 1];
        for i in 0..r {
            for j in 0..r {
                let id = if i == j { 1.0 } else { 0.0 };
                prop_assert!((mm[(i, j)] - id).abs() < 1e-9, "M {i},{j}: {}", mm[(i, j)]);
                let kd = if i == j { t.lambda[i] } else { 0.0 };
                prop_assert!((kk[(i, j)] - kd).abs() < 1e-9 * lmax, "K {i},{j}");
            }
        }
        for w in t.lambda.windows(2) {
            prop_assert!(w[0] <= w[1] * (1.0 + 1e-12));
        }
        prop_assert_eq!(&t.lambda[..keep], &all.lambda[..keep]);
        for fi in &f {
            let e = max_rel(&static_modal(&t, fi), &static_full(&k, fi));
            prop_assert!(e < 1e-9, "static error {e}");
        }
    }
}

/// Below the cut-off the corrected set is much closer to the full harmonic
/// response than plain truncation: the dropped modes' share is nearly
/// static there (error falls from the residual's whole static part to its
/// dynamic part, about (ω/ω_d)² of it).
#[test]
fn static_correction_beats_plain_truncation_below_the_cut_off() {
    let n = 40;
    let (m, k) = system(n, 7);
    let all = dense_modes(&m, &k, None).unwrap();
    let keep = 10;
    let f = vec![unit(n, 3), unit(n, 17)];
    let corrected = all.truncated(keep, &f).unwrap();
    let plain = dense_modes(&m, &k, Some(keep)).unwrap();
    let w2 = 0.3 * all.lambda[keep - 1];
    for fi in &f {
        let full = harmonic_modal(&all, fi, w2);
        let e_plain = max_rel(&harmonic_modal(&plain, fi, w2), &full);
        let e_corr = max_rel(&harmonic_modal(&corrected, fi, w2), &full);
        assert!(
            e_plain > 1e-3,
            "plain truncation should miss something: {e_plain}"
        );
        assert!(
            e_corr < 0.1 * e_plain,
            "corrected {e_corr} vs plain {e_plain}"
        );
    }
}

#[test]
fn keeping_every_mode_returns_the_set() {
    let (m, k) = system(12, 3);
    let all = dense_modes(&m, &k, None).unwrap();
    let t = all.truncated(12, &[unit(12, 0)]).unwrap();
    assert_eq!(t.lambda, all.lambda);
}

#[test]
fn dependent_directions_add_one_residual_mode() {
    let n = 16;
    let (m, k) = system(n, 5);
    let all = dense_modes(&m, &k, None).unwrap();
    let f = unit(n, 4);
    let twice: Vec<f64> = f.iter().map(|v| 2.0 * v).collect();
    let t = all.truncated(5, &[f, twice, vec![0.0; n]]).unwrap();
    assert_eq!(t.phi.ncols(), 6);
}

#[test]
fn bad_truncations_are_refused() {
    let (m, k) = system(10, 1);
    let all = dense_modes(&m, &k, None).unwrap();
    let some = dense_modes(&m, &k, Some(5)).unwrap();
    let f = [unit(10, 0)];
    let msg = |r: newmark::Result<Modes>| r.unwrap_err().to_string();
    assert!(msg(some.truncated(3, &f)).contains("needs all 10 modes"));
    assert!(msg(all.truncated(0, &f)).contains("1..=10"));
    assert!(msg(all.truncated(3, &[vec![0.0; 9]])).contains("truncation load"));
    assert!(msg(all.truncated(3, &[vec![f64::NAN; 10]])).contains("not finite"));
    let mut rigid = all.clone();
    rigid.lambda[5] = 0.0;
    assert!(msg(rigid.truncated(3, &f)).contains("≤ 0"));
    assert_eq!(all.count_below(all.lambda[4] * 1.0000001), 5);
}
