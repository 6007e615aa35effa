//! Steps per second of every system path, measured in on-CPU time of this
//! thread (`/proc/thread-self/schedstat`, Linux) as well as wall time, so the
//! numbers stay meaningful on a shared, loaded machine. Prints a Markdown
//! table (the one in the crate README).
//!
//! Run: `cargo run --release -p newmark --example throughput`

use std::time::Instant;

use fe_core::integrator::{Integrator, SecondOrderSystem};
use newmark::example::{ChainProblem, grid_2d};
use newmark::{LowRankSystem, NewmarkIntegrator, RankOneTerm, Scheme, SparseBase, SparseSystem};

/// On-CPU time of this thread (s), or `None` off Linux.
fn cpu_time() -> Option<f64> {
    let s = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    let ns: f64 = s.split_whitespace().next()?.parse().ok()?;
    Some(ns * 1e-9)
}

/// (steps/s on CPU, steps/s wall): steps in chunks of `chunk` until at
/// least `CPU_BUDGET` s of on-CPU time have passed (the thread's CPU clock
/// may tick at only 4 ms here), after two warm-up steps.
fn measure(
    sys: &mut dyn SecondOrderSystem,
    dt: f64,
    chunk: usize,
) -> Result<(f64, f64), Box<dyn std::error::Error>> {
    const CPU_BUDGET: f64 = 0.8;
    let n = sys.n();
    let (mut u, mut v, mut a) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    sys.consistent_acceleration(0.0, &u, &v, &mut a)?;
    let mut integ = NewmarkIntegrator::new(Scheme::AverageAcceleration)?;
    let mut t = 0.0;
    for _ in 0..2 {
        integ.step(sys, t, dt, &mut u, &mut v, &mut a)?;
        t += dt;
    }
    let (c0, w0) = (cpu_time(), Instant::now());
    let mut steps = 0usize;
    let cpu = loop {
        for _ in 0..chunk {
            integ.step(sys, t, dt, &mut u, &mut v, &mut a)?;
            t += dt;
        }
        steps += chunk;
        let used = match (c0, cpu_time()) {
            (Some(a), Some(b)) => b - a,
            _ => w0.elapsed().as_secs_f64(),
        };
        if used >= CPU_BUDGET {
            break used;
        }
    };
    let wall = w0.elapsed().as_secs_f64();
    std::hint::black_box(&u);
    Ok((steps as f64 / cpu, steps as f64 / wall))
}

fn row(path: &str, n: usize, m: usize, r: (f64, f64)) {
    println!(
        "| {path} | {n} | {m} | {:.0} | {:.2} | {:.0} |",
        r.0,
        1e6 / r.0,
        r.1
    );
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let dt = 5e-5;
    println!("| path | n | m | steps/s (CPU) | µs/step (CPU) | steps/s (wall) |");
    println!("|---|---:|---:|---:|---:|---:|");
    for (n, m) in [
        (200, 8),
        (100, 8),
        (400, 8),
        (800, 8),
        (200, 2),
        (200, 16),
        (200, 32),
    ] {
        let p = ChainProblem::new(n, m)?;
        let base_steps = 400_000 / n.max(100) * 100 / 200;
        row(
            "modal",
            n,
            m,
            measure(&mut p.modal(None)?, dt, base_steps * 2)?,
        );
        row(
            "low-rank, dense S₀⁻¹",
            n,
            m,
            measure(&mut p.low_rank_dense()?, dt, base_steps / 4)?,
        );
        row(
            "low-rank, sparse S₀",
            n,
            m,
            measure(&mut p.low_rank_sparse()?, dt, base_steps / 4)?,
        );
        if n <= 400 && (m == 8) {
            row(
                "dense refactoring",
                n,
                m,
                measure(&mut p.dense_refactoring()?, dt, 200)?,
            );
        }
    }
    let (nx, ny) = (174, 173);
    let n = nx * ny;
    let (mm, cc, kk) = grid_2d(nx, ny, 1e6, 1.0, 1e-5)?;
    let load: newmark::TimeFn = Box::new(move |t, f| f[n / 2] = (300.0 * t).sin());
    let mut s = SparseSystem::new(mm.clone(), cc.clone(), kk.clone(), load)?;
    row(
        "sparse, constant K (2-D grid)",
        n,
        0,
        measure(&mut s, 1e-4, 5)?,
    );
    let terms: Vec<RankOneTerm> = (0..8)
        .map(|j| {
            let p = 1000 + 3000 * j;
            RankOneTerm::sparse(
                (p..p + 12).collect(),
                (0..12).map(|d| 0.2 + 0.1 * d as f64).collect(),
            )
        })
        .collect::<Result<_, _>>()?;
    let load: newmark::TimeFn = Box::new(move |t, f| f[n / 2] = (300.0 * t).sin());
    let kfn: newmark::TimeFn = Box::new(|t, kv| {
        for (j, x) in kv.iter_mut().enumerate() {
            *x = 1e5 * (1.0 + 0.3 * (2000.0 * t + j as f64).cos());
        }
    });
    let mut s = LowRankSystem::new(SparseBase::new(mm, cc, kk)?, terms, kfn, load)?;
    row(
        "sparse low-rank (2-D grid)",
        n,
        8,
        measure(&mut s, 1e-4, 5)?,
    );
    Ok(())
}
