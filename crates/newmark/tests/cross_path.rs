//! Cross-path tests: every system form gives the same trajectory.
//!
//! A Mathieu-type (parametrically excited) chain: `K(t) = K₀ + Σ_j δk_j(t) α_j α_jᵀ`
//! with `δk_j = 0.4 k̄_j cos(Ω t + φ_j)`, solved by refactoring a dense
//! `S(t)` every step (the reference), by the Woodbury low-rank path over a
//! dense, a sparse and a modal constant part, and by the sparse refactoring
//! path. Agreement to 1e-10 relative to the largest displacement: every path
//! is exact up to round-off (≈ cond(S)·ε ≈ 1e-14 per step; the modal path
//! adds the eigen-decomposition's ≈ 1e-13), amplified at most by the growth
//! of the response over the run.

mod common;

use faer::Mat;
use fe_core::integrator::SecondOrderSystem;
use newmark::{
    Channel, DenseBase, DenseSystem, InitialState, LowRankSystem, ModalDamping, ModalSystem,
    NewmarkIntegrator, RankOneTerm, RunOptions, RunResult, Scheme, SparseBase, SparseSystem,
    simulate,
};

const N: usize = 12;
const NT: usize = 4;

struct Problem {
    m: Mat<f64>,
    c: Mat<f64>,
    k0: Mat<f64>,
    terms: Vec<RankOneTerm>,
    omega_mesh: f64,
}

fn problem() -> Problem {
    let (m, k) = common::chain(N);
    let terms = common::terms(N, NT);
    let k0 = common::k0_with_means(&k, &terms);
    let c = common::rayleigh().dense(&m, &k0).unwrap();
    // Ω near twice the lowest natural frequency: principal parametric resonance
    let modes = newmark::dense_modes(&m, &k0, Some(1)).unwrap();
    let omega_mesh = 2.0 * modes.lambda[0].sqrt() * 1.02;
    Problem {
        m,
        c,
        k0,
        terms,
        omega_mesh,
    }
}

fn stiffness_fn(w: f64) -> newmark::TimeFn {
    Box::new(move |t, kv| {
        for (j, x) in kv.iter_mut().enumerate() {
            *x = common::k_increment(j, t, w);
        }
    })
}

fn load_fn() -> newmark::TimeFn {
    Box::new(|t, f| f[N - 1] = 5.0 * (23.0 * t).sin())
}

fn init() -> InitialState {
    InitialState {
        t: 0.0,
        u: (0..N).map(|i| 1e-3 * ((i + 1) as f64).sin()).collect(),
        v: vec![0.0; N],
        a: None,
    }
}

fn run(sys: &mut dyn SecondOrderSystem, scheme: Scheme, steps: usize) -> RunResult {
    let mut integ = NewmarkIntegrator::new(scheme).unwrap();
    let opts = RunOptions {
        dt: 2e-3,
        n_steps: steps,
        decimation: 10,
        store_states: true,
        ..Default::default()
    };
    let mut ch = [Channel::displacement("u_last", N - 1)];
    simulate(sys, &mut integ, &init(), &opts, &mut ch).unwrap()
}

fn dense_reference(p: &Problem) -> DenseSystem {
    let (k0, terms, w) = (p.k0.clone(), p.terms.clone(), p.omega_mesh);
    DenseSystem::time_varying(
        p.m.clone(),
        p.c.clone(),
        Box::new(move |t, kmat| {
            let dk: Vec<f64> = (0..NT).map(|j| common::k_increment(j, t, w)).collect();
            newmark::assemble_dense_stiffness(&k0, &terms, &dk, kmat);
        }),
        load_fn(),
    )
    .unwrap()
}

fn all_states(r: &RunResult) -> Vec<f64> {
    r.states.iter().flat_map(|s| s.u.iter().copied()).collect()
}

#[test]
fn mathieu_low_rank_paths_match_dense_refactoring() {
    let p = problem();
    for scheme in [
        Scheme::AverageAcceleration,
        Scheme::Hht { alpha: -0.05 },
        Scheme::GeneralizedAlpha { rho_inf: 0.8 },
    ] {
        let steps = 1500;
        let mut reference = dense_reference(&p);
        let r_ref = run(&mut reference, scheme, steps);
        // the reference refactors at every step (one K(t) per evaluation time)
        assert!(reference.stats().factorizations >= steps);
        let u_ref = all_states(&r_ref);

        let mut lr_dense = LowRankSystem::new(
            DenseBase::new(p.m.clone(), p.c.clone(), p.k0.clone()).unwrap(),
            p.terms.clone(),
            stiffness_fn(p.omega_mesh),
            load_fn(),
        )
        .unwrap();
        let r1 = run(&mut lr_dense, scheme, steps);
        // one factorization for a₀ (M alone) and one for the stepping S₀: never refactored
        assert_eq!(lr_dense.stats().factorizations, 2);
        assert_eq!(lr_dense.stats().solves, steps + 1);

        let mut lr_sparse = LowRankSystem::new(
            SparseBase::new(
                common::to_csc(&p.m),
                common::to_csc(&p.c),
                common::to_csc(&p.k0),
            )
            .unwrap(),
            p.terms.clone(),
            stiffness_fn(p.omega_mesh),
            load_fn(),
        )
        .unwrap();
        let r2 = run(&mut lr_sparse, scheme, steps);
        assert_eq!(lr_sparse.stats().factorizations, 2);

        let mut modal = ModalSystem::new(
            &p.m,
            &p.k0,
            None,
            ModalDamping::Rayleigh(common::rayleigh()),
            &p.terms,
            stiffness_fn(p.omega_mesh),
            load_fn(),
        )
        .unwrap();
        let mut q0 = vec![0.0; N];
        modal.to_modal(&init().u, &mut q0).unwrap();
        let mut integ = NewmarkIntegrator::new(scheme).unwrap();
        let opts = RunOptions {
            dt: 2e-3,
            n_steps: steps,
            decimation: 10,
            store_states: true,
            ..Default::default()
        };
        let rq = simulate(
            &mut modal,
            &mut integ,
            &InitialState {
                t: 0.0,
                u: q0,
                v: vec![0.0; N],
                a: None,
            },
            &opts,
            &mut [],
        )
        .unwrap();
        let mut u_modal = Vec::new();
        for s in &rq.states {
            let mut u = vec![0.0; N];
            modal.to_physical(&s.u, &mut u).unwrap();
            u_modal.extend(u);
        }

        let k0_csc = common::to_csc(&p.k0);
        let dense_terms: Vec<Vec<f64>> = p.terms.iter().map(|t| t.to_dense(N)).collect();
        // pattern of K(t): K₀ plus the (already included) term blocks
        let k_pattern = k0_csc.clone();
        let w = p.omega_mesh;
        let k0_dense = p.k0.clone();
        let mut sp = SparseSystem::time_varying(
            common::to_csc(&p.m),
            common::to_csc(&p.c),
            k_pattern.clone(),
            Box::new(move |t, vals| {
                let dk: Vec<f64> = (0..NT).map(|j| common::k_increment(j, t, w)).collect();
                for j in 0..N {
                    for q in k_pattern.col_ptr()[j]..k_pattern.col_ptr()[j + 1] {
                        let i = k_pattern.row_idx()[q];
                        let mut v = k0_dense[(i, j)];
                        for (a, d) in dense_terms.iter().zip(&dk) {
                            v += d * a[i] * a[j];
                        }
                        vals[q] = v;
                    }
                }
            }),
            load_fn(),
        )
        .unwrap();
        let r3 = run(&mut sp, scheme, steps);

        let growth = u_ref.iter().fold(0.0f64, |m, v| m.max(v.abs())) / 1e-3;
        for (name, u) in [
            ("low-rank dense", all_states(&r1)),
            ("low-rank sparse", all_states(&r2)),
            ("modal", u_modal),
            ("sparse refactoring", all_states(&r3)),
        ] {
            let d = common::rel_diff(&u, &u_ref);
            eprintln!("{scheme:?} {name}: relative difference {d:.2e}, growth {growth:.2}");
            assert!(
                d < 1e-10,
                "{scheme:?} {name}: relative difference {d} (growth {growth})"
            );
        }
        // the channel agrees with the stored state
        for (s, c) in r1.states.iter().zip(&r1.channels[0]) {
            assert_eq!(s.u[N - 1], *c);
        }
    }
}

/// Zero variation (δk = 0) through the low-rank path equals the constant-K
/// dense path; a zero-variation time-varying dense system equals the constant one.
#[test]
fn zero_variation_equals_constant_stiffness() {
    let p = problem();
    let mut constant = DenseSystem::new(p.m.clone(), p.c.clone(), p.k0.clone(), load_fn()).unwrap();
    let r0 = run(&mut constant, Scheme::AverageAcceleration, 500);
    assert_eq!(constant.stats().factorizations, 2);
    let mut lr = LowRankSystem::new(
        DenseBase::new(p.m.clone(), p.c.clone(), p.k0.clone()).unwrap(),
        p.terms.clone(),
        Box::new(|_t, _kv| {}),
        load_fn(),
    )
    .unwrap();
    let r1 = run(&mut lr, Scheme::AverageAcceleration, 500);
    assert!(common::rel_diff(&all_states(&r1), &all_states(&r0)) < 1e-12);
}

/// A truncated modal model converges to the full one as modes are added
/// (the response is dominated by the lowest modes).
#[test]
fn truncated_modal_model_converges() {
    let p = problem();
    let full = {
        let mut s = dense_reference(&p);
        all_states(&run(&mut s, Scheme::AverageAcceleration, 400))
    };
    let mut errs = Vec::new();
    for r in [4usize, 8, N] {
        let mut modal = ModalSystem::new(
            &p.m,
            &p.k0,
            Some(r),
            ModalDamping::Rayleigh(common::rayleigh()),
            &p.terms,
            stiffness_fn(p.omega_mesh),
            load_fn(),
        )
        .unwrap();
        let mut q0 = vec![0.0; r];
        modal.to_modal(&init().u, &mut q0).unwrap();
        let mut integ = NewmarkIntegrator::new(Scheme::AverageAcceleration).unwrap();
        let opts = RunOptions {
            dt: 2e-3,
            n_steps: 400,
            decimation: 10,
            store_states: true,
            ..Default::default()
        };
        let rq = simulate(
            &mut modal,
            &mut integ,
            &InitialState {
                t: 0.0,
                u: q0,
                v: vec![0.0; r],
                a: None,
            },
            &opts,
            &mut [],
        )
        .unwrap();
        let mut u_all = Vec::new();
        for s in &rq.states {
            let mut u = vec![0.0; N];
            modal.to_physical(&s.u, &mut u).unwrap();
            u_all.extend(u);
        }
        errs.push(common::rel_diff(&u_all, &full));
    }
    assert!(errs[0] > errs[1] && errs[1] > errs[2], "{errs:?}");
    assert!(errs[2] < 1e-10, "{errs:?}");
}

/// The benchmark problem (12 non-zeros per term, 6-DOF nodes) through every
/// path, so the benchmarks time paths that agree.
#[test]
fn example_problem_paths_agree() {
    let p = newmark::example::ChainProblem::new(48, 8).unwrap();
    let n = p.n();
    let opts = RunOptions {
        dt: 5e-5,
        n_steps: 300,
        decimation: 30,
        store_states: true,
        ..Default::default()
    };
    let go = |sys: &mut dyn SecondOrderSystem| {
        let mut integ = NewmarkIntegrator::new(Scheme::AverageAcceleration).unwrap();
        let init = InitialState::at_rest(sys.n());
        simulate(sys, &mut integ, &init, &opts, &mut []).unwrap()
    };
    let u_ref = all_states(&go(&mut p.dense_refactoring().unwrap()));
    let u1 = all_states(&go(&mut p.low_rank_dense().unwrap()));
    let u2 = all_states(&go(&mut p.low_rank_sparse().unwrap()));
    let mut modal = p.modal(None).unwrap();
    let rq = go(&mut modal);
    let mut u3 = Vec::new();
    for s in &rq.states {
        let mut u = vec![0.0; n];
        modal.to_physical(&s.u, &mut u).unwrap();
        u3.extend(u);
    }
    for (name, u) in [
        ("low-rank dense", u1),
        ("low-rank sparse", u2),
        ("modal", u3),
    ] {
        let d = common::rel_diff(&u, &u_ref);
        eprintln!("example problem {name}: relative difference {d:.2e}");
        assert!(d < 1e-10, "{name}: {d}");
    }
}

/// Rank-one damping `Σ d_m α_m α_mᵀ` (mesh damping) through the Woodbury
/// path equals a dense system with those terms added to C (constant d here,
/// time-varying k), to the same round-off tolerance as above.
#[test]
fn rank_one_damping_matches_dense() {
    let p = problem();
    let d: Vec<f64> = (0..NT).map(|j| 0.8 + 0.1 * j as f64).collect();
    let mut c_full = p.c.clone();
    newmark::assemble_dense_stiffness(&p.c, &p.terms, &d, c_full.as_mut());
    let (k0, terms, w) = (p.k0.clone(), p.terms.clone(), p.omega_mesh);
    let mut reference = DenseSystem::time_varying(
        p.m.clone(),
        c_full,
        Box::new(move |t, kmat| {
            let dk: Vec<f64> = (0..NT).map(|j| common::k_increment(j, t, w)).collect();
            newmark::assemble_dense_stiffness(&k0, &terms, &dk, kmat);
        }),
        load_fn(),
    )
    .unwrap();
    let d2 = d.clone();
    let mut lr = LowRankSystem::new(
        DenseBase::new(p.m.clone(), p.c.clone(), p.k0.clone()).unwrap(),
        p.terms.clone(),
        stiffness_fn(p.omega_mesh),
        load_fn(),
    )
    .unwrap()
    .with_damping(Box::new(move |_t, dv| dv.copy_from_slice(&d2)));
    for scheme in [
        Scheme::AverageAcceleration,
        Scheme::GeneralizedAlpha { rho_inf: 0.8 },
    ] {
        let u_ref = all_states(&run(&mut reference, scheme, 800));
        let u = all_states(&run(&mut lr, scheme, 800));
        let diff = common::rel_diff(&u, &u_ref);
        assert!(diff < 1e-10, "{scheme:?}: {diff}");
    }
    // and the damping does damp: without it the response differs
    let mut undamped = LowRankSystem::new(
        DenseBase::new(p.m.clone(), p.c.clone(), p.k0.clone()).unwrap(),
        p.terms.clone(),
        stiffness_fn(p.omega_mesh),
        load_fn(),
    )
    .unwrap();
    let u0 = all_states(&run(&mut undamped, Scheme::AverageAcceleration, 800));
    let u1 = all_states(&run(&mut lr, Scheme::AverageAcceleration, 800));
    assert!(common::rel_diff(&u0, &u1) > 1e-3);
}
