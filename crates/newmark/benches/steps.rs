//! Steps per second of the Newmark integrator through each system path.
//!
//! (a) reduced model: n = 200 dense DOFs with m = 8 time-varying rank-one
//!     terms (12 non-zeros each): dense refactoring, low-rank over a dense
//!     constant part (explicit S₀⁻¹), low-rank over a sparse constant part,
//!     modal (diagonal) form; plus scaling in n and m for the two fast paths.
//! (b) sparse full model: 2-D grid with n ≈ 30,000 DOFs, constant K (one
//!     factorization, two triangular solves per step), and the same with 8
//!     rank-one terms through the low-rank path.
//!
//! Criterion's throughput (elements/s) is steps per second; one thread.

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use fe_core::integrator::{Integrator, SecondOrderSystem};
use newmark::example::{ChainProblem, grid_2d};
use newmark::{LowRankSystem, NewmarkIntegrator, RankOneTerm, Scheme, SparseBase, SparseSystem};
use std::hint::black_box;
use std::time::Duration;

struct Runner {
    u: Vec<f64>,
    v: Vec<f64>,
    a: Vec<f64>,
    t: f64,
    dt: f64,
    integ: NewmarkIntegrator,
}

impl Runner {
    fn new(sys: &mut dyn SecondOrderSystem, dt: f64) -> Self {
        let n = sys.n();
        let u = vec![0.0; n];
        let v = vec![0.0; n];
        let mut a = vec![0.0; n];
        sys.consistent_acceleration(0.0, &u, &v, &mut a).unwrap();
        let mut r = Runner {
            u,
            v,
            a,
            t: 0.0,
            dt,
            integ: NewmarkIntegrator::new(Scheme::AverageAcceleration).unwrap(),
        };
        r.steps(sys, 2); // factor the stepping matrix outside the timing
        r
    }
    fn steps(&mut self, sys: &mut dyn SecondOrderSystem, k: usize) {
        for _ in 0..k {
            self.integ
                .step(sys, self.t, self.dt, &mut self.u, &mut self.v, &mut self.a)
                .unwrap();
            self.t += self.dt;
        }
        black_box(&self.u);
    }
}

fn reduced(c: &mut Criterion) {
    let dt = 5e-5;
    let p = ChainProblem::new(200, 8).unwrap();
    let mut g = c.benchmark_group("reduced_n200_m8");
    g.sample_size(10)
        .measurement_time(Duration::from_secs(3))
        .warm_up_time(Duration::from_millis(500));
    {
        let mut s = p.dense_refactoring().unwrap();
        let mut r = Runner::new(&mut s, dt);
        let k = 20;
        g.throughput(Throughput::Elements(k as u64));
        g.bench_function("dense_refactoring", |b| b.iter(|| r.steps(&mut s, k)));
    }
    let k = 2000;
    g.throughput(Throughput::Elements(k as u64));
    {
        let mut s = p.low_rank_dense().unwrap();
        let mut r = Runner::new(&mut s, dt);
        g.bench_function("low_rank_dense", |b| b.iter(|| r.steps(&mut s, k)));
    }
    {
        let mut s = p.low_rank_sparse().unwrap();
        let mut r = Runner::new(&mut s, dt);
        g.bench_function("low_rank_sparse", |b| b.iter(|| r.steps(&mut s, k)));
    }
    {
        let mut s = p.modal(None).unwrap();
        let mut r = Runner::new(&mut s, dt);
        g.bench_function("modal", |b| b.iter(|| r.steps(&mut s, k)));
    }
    g.finish();
}

fn scaling(c: &mut Criterion) {
    let dt = 5e-5;
    let k = 2000;
    let mut g = c.benchmark_group("scaling");
    g.sample_size(10)
        .measurement_time(Duration::from_secs(2))
        .warm_up_time(Duration::from_millis(300));
    g.throughput(Throughput::Elements(k as u64));
    for (n, m) in [(100, 8), (400, 8), (800, 8), (200, 2), (200, 32)] {
        let p = ChainProblem::new(n, m).unwrap();
        let id = format!("n{n}_m{m}");
        {
            let mut s = p.low_rank_dense().unwrap();
            let mut r = Runner::new(&mut s, dt);
            g.bench_function(BenchmarkId::new("low_rank_dense", &id), |b| {
                b.iter(|| r.steps(&mut s, k))
            });
        }
        {
            let mut s = p.modal(None).unwrap();
            let mut r = Runner::new(&mut s, dt);
            g.bench_function(BenchmarkId::new("modal", &id), |b| {
                b.iter(|| r.steps(&mut s, k))
            });
        }
    }
    g.finish();
}

fn sparse_full(c: &mut Criterion) {
    let (nx, ny) = (174, 173); // 30,102 DOFs
    let (m, cc, k) = grid_2d(nx, ny, 1e6, 1.0, 1e-5).unwrap();
    let n = nx * ny;
    let dt = 1e-4;
    let mut g = c.benchmark_group("sparse_n30k");
    g.sample_size(10)
        .measurement_time(Duration::from_secs(4))
        .warm_up_time(Duration::from_millis(500));
    let steps = 10;
    g.throughput(Throughput::Elements(steps as u64));
    {
        let load: newmark::TimeFn = Box::new(move |t, f| f[n / 2] = (300.0 * t).sin());
        let mut s = SparseSystem::new(m.clone(), cc.clone(), k.clone(), load).unwrap();
        let mut r = Runner::new(&mut s, dt);
        g.bench_function("sparse_constant_k", |b| b.iter(|| r.steps(&mut s, steps)));
    }
    {
        let terms: Vec<RankOneTerm> = (0..8)
            .map(|j| {
                let p = 1000 + 3000 * j;
                RankOneTerm::sparse(
                    (p..p + 12).collect(),
                    (0..12).map(|d| 0.2 + 0.1 * d as f64).collect(),
                )
                .unwrap()
            })
            .collect();
        let load: newmark::TimeFn = Box::new(move |t, f| f[n / 2] = (300.0 * t).sin());
        let kfn: newmark::TimeFn = Box::new(|t, kv| {
            for (j, x) in kv.iter_mut().enumerate() {
                *x = 1e5 * (1.0 + 0.3 * (2000.0 * t + j as f64).cos());
            }
        });
        let mut s =
            LowRankSystem::new(SparseBase::new(m, cc, k).unwrap(), terms, kfn, load).unwrap();
        let mut r = Runner::new(&mut s, dt);
        g.bench_function("sparse_low_rank_m8", |b| b.iter(|| r.steps(&mut s, steps)));
    }
    g.finish();
}

criterion_group!(benches, reduced, scaling, sparse_full);
criterion_main!(benches);
