//! Stability chart of the damped Mathieu equation
//! `ẍ + 2ζω ẋ + ω²(1 + ε cos Ωt) x = 0`, integrated through the low-rank
//! path (one rank-one term), for Ω/ω from 1.5 to 2.5 and three ε.
//! Writes `target/newmark-examples/mathieu_chart.csv` and `.svg`.
//!
//! Run: `cargo run --release -p newmark --example mathieu_chart --features plot`

use std::path::PathBuf;

use newmark::{
    Channel, DiagonalBase, InitialState, LowRankSystem, NewmarkIntegrator, RankOneTerm, RunOptions,
    Scheme, simulate, zero_load,
};

/// Growth exponent μ (1/s) of the per-period peaks between periods 10 and 50.
fn growth(omega: f64, zeta: f64, eps: f64, ratio: f64) -> Result<f64, Box<dyn std::error::Error>> {
    let big = ratio * omega;
    let base = DiagonalBase::new(vec![omega * omega], vec![2.0 * zeta * omega])?;
    let mut sys = LowRankSystem::new(
        base,
        vec![RankOneTerm::dense(vec![1.0])?],
        Box::new(move |t, k| k[0] = eps * omega * omega * (big * t).cos()),
        zero_load(),
    )?;
    let mut integ = NewmarkIntegrator::new(Scheme::AverageAcceleration)?;
    let per = 400usize;
    let period = 2.0 * std::f64::consts::PI / omega;
    let opts = RunOptions {
        dt: period / per as f64,
        n_steps: 60 * per,
        divergence_limit: f64::INFINITY,
        ..Default::default()
    };
    let init = InitialState {
        t: 0.0,
        u: vec![1e-3],
        v: vec![0.0],
        a: None,
    };
    let mut ch = [Channel::displacement("x", 0)];
    let r = simulate(&mut sys, &mut integ, &init, &opts, &mut ch)?;
    let x = &r.channels[0];
    let peak = |p: usize| {
        x[p * per..(p + 1) * per]
            .iter()
            .fold(0.0f64, |m, v| m.max(v.abs()))
    };
    Ok((peak(50) / peak(10)).ln() / (40.0 * period))
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let omega = 2.0 * std::f64::consts::PI * 10.0;
    let zeta = 0.005;
    let eps_list = [0.1, 0.2, 0.4];
    let ratios: Vec<f64> = (0..=100).map(|i| 1.5 + 0.01 * i as f64).collect();
    let mut rows = Vec::new();
    let mut series: Vec<Vec<(f64, f64)>> = vec![Vec::new(); eps_list.len()];
    for &r in &ratios {
        let mut row = vec![r];
        for (k, &e) in eps_list.iter().enumerate() {
            let mu = growth(omega, zeta, e, r)?;
            row.push(mu / omega);
            series[k].push((r, mu / omega));
        }
        rows.push(row);
    }
    let dir = PathBuf::from(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../target/newmark-examples"
    ));
    std::fs::create_dir_all(&dir)?;
    fe_core::output::write_csv(
        &dir.join("mathieu_chart.csv"),
        &[
            "omega_ratio",
            "mu_over_omega_eps0.1",
            "mu_over_omega_eps0.2",
            "mu_over_omega_eps0.4",
        ],
        &rows,
    )?;
    let mut plot = fe_core::plot::LinePlot::new(
        "Damped Mathieu equation (zeta = 0.005): growth exponent",
        "Omega / omega",
        "mu / omega",
    );
    for (k, s) in series.into_iter().enumerate() {
        plot = plot.series(&format!("eps = {}", eps_list[k]), s);
    }
    plot.write(&dir.join("mathieu_chart.svg"))?;
    // first-order theory: the peak growth at Ω = 2ω is ε/4 − ζ (in units of ω)
    for (k, &e) in eps_list.iter().enumerate() {
        let at2 = rows
            .iter()
            .find(|r| (r[0] - 2.0).abs() < 1e-9)
            .map(|r| r[k + 1]);
        println!(
            "eps = {e}: mu/omega at Omega = 2 omega: {:.4} (first-order theory eps/4 - zeta = {:.4})",
            at2.unwrap_or(f64::NAN),
            e / 4.0 - zeta
        );
    }
    println!("wrote {}", dir.join("mathieu_chart.svg").display());
    Ok(())
}
