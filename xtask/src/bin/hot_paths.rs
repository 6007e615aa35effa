//! `hot-paths <path> <count> [--setup-cache DIR]`: the harness that `cargo xtask bench` runs
//! natively and under callgrind. It builds the built-in li2019 1.5 MW drive
//! train (set-up), then runs `count` operations of one hot path and prints
//! `seconds <s>`, the wall time of the operations and of the per-call
//! set-up inside them (the caller differences two counts to remove both).
//!
//! Paths: `reduced-step` and `full-step` (one simulation of `count` time
//! steps under all excitations), `reduction` (`count` builds of the reduced
//! model, cache off), `modal` (`count` solves of the reduced model's lowest
//! 12 modes); a count of 0 (not for the steps) measures the set-up alone. With `--setup-cache DIR` the reduced model that the step and
//! modal paths start from is read from (or stored in) the reduction cache
//! `DIR`, which shortens their set-up; the `reduction` path never uses it.
use std::process::ExitCode;
use std::time::Instant;

use anyhow::{Context, Result, bail};
use drivetrain::config::LoadedConfig;
use drivetrain::model::cache::ReductionCache;
use drivetrain::model::{Drivetrain, ModelKind};
use drivetrain::simulate::{ExcitationSet, SimOptions, simulate};

/// Modes of one modal solve.
const MODES: usize = 12;

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match run(&args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("hot-paths: {e:#}");
            ExitCode::from(1)
        }
    }
}

fn run(args: &[String]) -> Result<()> {
    let (path, count, cache) = match args {
        [p, c] => (p, c, ReductionCache::Off),
        [p, c, flag, dir] if flag == "--setup-cache" => (p, c, ReductionCache::Dir(dir.into())),
        _ => bail!(
            "usage: hot-paths <reduced-step|full-step|reduction|modal> <count> [--setup-cache DIR]"
        ),
    };
    let count: usize = count
        .parse()
        .with_context(|| format!("count {count:?} is not a whole number"))?;
    if count == 0 && path.ends_with("-step") {
        bail!("a simulation needs at least one step");
    }
    let cfg = LoadedConfig::builtin().context("built-in description")?;
    let mut dt = Drivetrain::build(&cfg).context("building the drive train")?;
    if path != "reduction" {
        dt = dt.with_cache(cache);
    }
    let seconds = match path.as_str() {
        "reduced-step" => steps(&dt, ModelKind::Reduced, count)?,
        "full-step" => steps(&dt, ModelKind::Full, count)?,
        "reduction" => {
            let t0 = Instant::now();
            for _ in 0..count {
                std::hint::black_box(dt.model(ModelKind::Reduced).context("reduction")?);
            }
            t0.elapsed().as_secs_f64()
        }
        "modal" => {
            let red = dt.model(ModelKind::Reduced).context("reduction")?;
            let t0 = Instant::now();
            for _ in 0..count {
                let m = drivetrain::api::modal(&red, MODES, "modes").context("modal solve")?;
                std::hint::black_box(m);
            }
            t0.elapsed().as_secs_f64()
        }
        other => bail!("unknown path {other:?} (reduced-step, full-step, reduction, modal)"),
    };
    println!("seconds {seconds:e}");
    Ok(())
}

/// Wall time of one simulation of `count` steps of the `kind` model under
/// all excitations (the description's step; no skipped transient).
fn steps(dt: &Drivetrain, kind: ModelKind, count: usize) -> Result<f64> {
    let model = dt.model(kind).context("model build")?;
    let mut o = SimOptions::from_config(&dt.config, ExcitationSet::ALL);
    o.duration_s = count as f64 * o.dt_s;
    o.skip_s = 0.0;
    let t0 = Instant::now();
    let r = simulate(dt, &model, &o, &mut |_| {}).context("simulation")?;
    let seconds = t0.elapsed().as_secs_f64();
    std::hint::black_box(r);
    Ok(seconds)
}
