//! Property tests: every implicit solve satisfies the equation it claims to
//! solve, and the Woodbury path equals a direct dense solve for any
//! admissible stiffness coefficients (including zero and negative increments).

mod common;

use fe_core::integrator::{ImplicitCoefficients, SecondOrderSystem};
use newmark::{DenseBase, DenseSystem, LowRankSystem, SparseBase};
use proptest::prelude::*;

const N: usize = 10;
const NT: usize = 3;

fn residual_after_solve(
    sys: &mut dyn SecondOrderSystem,
    co: ImplicitCoefficients,
    u: &[f64],
    v: &[f64],
) -> f64 {
    let n = sys.n();
    let mut x = vec![0.0; n];
    sys.implicit_solve(0.3, co, u, v, &mut x).unwrap();
    // u₁ = u + c_k x, v₁ = v + c_c x, a₁ = c_m x must be in balance
    let u1: Vec<f64> = (0..n).map(|i| u[i] + co.c_k * x[i]).collect();
    let v1: Vec<f64> = (0..n).map(|i| v[i] + co.c_c * x[i]).collect();
    let a1: Vec<f64> = x.iter().map(|xi| co.c_m * xi).collect();
    let mut r = vec![0.0; n];
    sys.residual(0.3, &u1, &v1, &a1, &mut r).unwrap();
    let scale = a1.iter().chain(&u1).fold(1.0f64, |m, v| m.max(v.abs()));
    r.iter().fold(0.0f64, |m, v| m.max(v.abs())) / scale
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    /// Residual of the solved state ≈ 0 (relative to the force scale
    /// ~1e3·|u|: 1e-9 allows cond(S)·ε ≈ 1e-12 with margin).
    #[test]
    fn implicit_solve_balances(
        dk in proptest::collection::vec(-0.9f64..2.0, NT),
        u in proptest::collection::vec(-1.0f64..1.0, N),
        v in proptest::collection::vec(-1.0f64..1.0, N),
        log_dt in -5.0f64..-2.0,
    ) {
        let dt = 10f64.powf(log_dt);
        let co = ImplicitCoefficients { c_m: 1.0, c_c: 0.5 * dt, c_k: 0.25 * dt * dt };
        let (m, k) = common::chain(N);
        let terms = common::terms(N, NT);
        let k0 = common::k0_with_means(&k, &terms);
        let c = common::rayleigh().dense(&m, &k0).unwrap();
        let inc: Vec<f64> = (0..NT).map(|j| dk[j] * common::k_mean(j)).collect();
        let inc2 = inc.clone();
        let load = || -> newmark::TimeFn { Box::new(|t, f| { f[0] = 3.0 * t; f[N - 1] = -1.0; }) };
        let mut lr = LowRankSystem::new(
            DenseBase::new(m.clone(), c.clone(), k0.clone()).unwrap(),
            terms.clone(),
            Box::new(move |_t, kv| kv.copy_from_slice(&inc)),
            load(),
        ).unwrap();
        let mut lrs = LowRankSystem::new(
            SparseBase::new(common::to_csc(&m), common::to_csc(&c), common::to_csc(&k0)).unwrap(),
            terms.clone(),
            Box::new(move |_t, kv| kv.copy_from_slice(&inc2)),
            load(),
        ).unwrap();
        let mut kfull = k0.clone();
        let incs: Vec<f64> = (0..NT).map(|j| dk[j] * common::k_mean(j)).collect();
        newmark::assemble_dense_stiffness(&k0, &terms, &incs, kfull.as_mut());
        let mut dense = DenseSystem::new(m, c, kfull, load()).unwrap();
        for sys in [&mut lr as &mut dyn SecondOrderSystem, &mut lrs, &mut dense] {
            let r = residual_after_solve(sys, co, &u, &v);
            prop_assert!(r < 1e-9, "residual {}", r);
        }
        // and the two paths agree
        let (mut x1, mut x2) = (vec![0.0; N], vec![0.0; N]);
        lr.implicit_solve(0.3, co, &u, &v, &mut x1).unwrap();
        dense.implicit_solve(0.3, co, &u, &v, &mut x2).unwrap();
        prop_assert!(common::rel_diff(&x1, &x2) < 1e-10);
    }
}
