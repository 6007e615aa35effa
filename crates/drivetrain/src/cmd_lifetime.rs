//! `drivetrain lifetime`: a lifetime load-case set (wind bins × seeds),
//! resumable and shardable like `sweep`, and `drivetrain lifetime merge`,
//! which aggregates the case files of every shard into `lifetime.json`,
//! `lifetime.csv` and a bar chart of damage per component.
use std::path::{Path, PathBuf};

use anyhow::{Result, bail};
use clap::{Args, Subcommand};

use drivetrain::config::LoadedConfig;
use drivetrain::lifetime::{LifetimeResult, LifetimeSpec, WindBins, collect, merge, run};
use drivetrain::limits::{Estimate, ModelSize};
use drivetrain::model::ModelKind;
use drivetrain::output::{OutputDir, spec};
use drivetrain::simulate::{ExcitationSet, SimOptions};

use crate::emit;

/// The arguments of `drivetrain lifetime`.
#[derive(Args)]
#[command(args_conflicts_with_subcommands = true)]
pub struct LifetimeCmd {
    #[command(subcommand)]
    merge: Option<LifetimeSub>,
    #[command(flatten)]
    set: SetArgs,
}

#[derive(Subcommand)]
enum LifetimeSub {
    /// Aggregate the cases of every DIR (the shards of one set) into --out.
    Merge(MergeArgs),
}

#[derive(Args)]
struct MergeArgs {
    /// Lifetime (shard) folders.
    #[arg(required = true)]
    dirs: Vec<PathBuf>,
    /// Output folder (default: the first DIR).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Print exactly one JSON object (the lifetime result) on stdout.
    #[arg(long)]
    json: bool,
    /// Write into a folder that is not a lifetime output (other files kept).
    #[arg(long)]
    force: bool,
}

#[derive(Args)]
struct SetArgs {
    /// Model description: a TOML file or a built-in name (`config --list`);
    /// default: the built-in li2019-1p5mw.
    #[arg(long)]
    config: Option<PathBuf>,
    /// Wind bin centres (m/s): `start:end:step` or a list `5,11,17`;
    /// default: every 2 m/s from cut-in + 1 to below cut-out.
    #[arg(long)]
    wind: Option<String>,
    /// Bin width (m/s); default: the spacing of --wind (2 m/s for one bin).
    #[arg(long)]
    bin_width: Option<f64>,
    /// Weibull scale and shape `A,k` of the hub-height wind (default
    /// 9.59,2: the Rayleigh distribution of IEC 61400-1 class II, mean 8.5 m/s).
    #[arg(long, conflicts_with = "probabilities")]
    weibull: Option<String>,
    /// Probability of each bin instead of a Weibull distribution: `p1,p2,…`.
    #[arg(long)]
    probabilities: Option<String>,
    /// Turbulence seeds per bin (IEC 61400-1 asks six for DLC 1.2).
    #[arg(long, default_value_t = 6)]
    seeds: u64,
    /// First seed; default: the description's.
    #[arg(long)]
    first_seed: Option<u64>,
    /// Simulated time per case (s).
    #[arg(long, default_value_t = 600.0)]
    duration: f64,
    /// Start-up transient skipped per case (s).
    #[arg(long, default_value_t = 5.0)]
    skip: f64,
    /// Time step (s); default: the description's.
    #[arg(long)]
    dt: Option<f64>,
    /// Rotor speed (rpm); default: the rated speed.
    #[arg(long)]
    rpm: Option<f64>,
    /// Excitations (see `simulate`).
    #[arg(long, default_value = "all", value_parser = crate::parse_excitation)]
    excitation: ExcitationSet,
    /// Design life (years).
    #[arg(long, default_value_t = 20.0)]
    design_life: f64,
    /// Parallel cases (default: all cores; capped at the cores and cases).
    #[arg(long, value_parser = crate::parse_jobs)]
    jobs: Option<usize>,
    /// Run every N-th case starting at the I-th (0-based): `I/N`.
    #[arg(long, value_parser = crate::parse_shard)]
    shard: Option<(usize, usize)>,
    /// Output folder (cases/ holds one file per finished case).
    #[arg(long, default_value = "lifetime-out")]
    out: PathBuf,
    /// Print exactly one JSON object on stdout.
    #[arg(long)]
    json: bool,
    /// No progress bar.
    #[arg(long)]
    quiet: bool,
    /// Recompute cases whose results come from a different run, and write
    /// into a folder that is not a lifetime output (other files kept).
    #[arg(long)]
    force: bool,
}

impl LifetimeCmd {
    /// Run the set (or merge shards).
    pub fn run(self) -> Result<()> {
        match self.merge {
            Some(LifetimeSub::Merge(m)) => merge_cmd(&m),
            None => set_cmd(&self.set),
        }
    }
}

/// Numbers of a comma list.
fn numbers(flag: &str, s: &str) -> Result<Vec<f64>> {
    s.split(',')
        .map(|p| {
            p.trim()
                .parse::<f64>()
                .map_err(|_| anyhow::anyhow!("{flag} {s}: `{p}` is not a number"))
        })
        .collect()
}

/// Bin centres and width from `--wind` and `--bin-width`.
fn wind_speeds(a: &SetArgs, cfg: &LoadedConfig) -> Result<(Vec<f64>, f64)> {
    let t = &cfg.model.turbine;
    let speeds = match a.wind.as_deref() {
        Some(w) if w.contains(':') => drivetrain::studies::RpmRange::parse(w, 2.0)
            .map_err(|e| anyhow::anyhow!("{}", e.to_string().replace("--rpm", "--wind")))?
            .speeds(),
        Some(w) => numbers("--wind", w)?,
        None => {
            let mut v = Vec::new();
            let mut x = t.cut_in_m_s + 1.0;
            while x < t.cut_out_m_s {
                v.push(x);
                x += 2.0;
            }
            v
        }
    };
    let spacing = match speeds.as_slice() {
        [a, b, ..] => b - a,
        _ => 2.0,
    };
    Ok((speeds, a.bin_width.unwrap_or(spacing)))
}

fn lifetime_spec(a: &SetArgs, cfg: &LoadedConfig) -> Result<LifetimeSpec> {
    let (speeds, width) = wind_speeds(a, cfg)?;
    let bins = match (&a.probabilities, &a.weibull) {
        (Some(p), _) => WindBins::table(&speeds, width, &numbers("--probabilities", p)?)?,
        (None, w) => {
            let ak = numbers("--weibull", w.as_deref().unwrap_or("9.59,2"))?;
            let [scale, shape] = ak.as_slice() else {
                bail!("--weibull: expected A,k (scale in m/s, shape)");
            };
            WindBins::weibull(&speeds, width, *scale, *shape)?
        }
    };
    let spec = LifetimeSpec {
        bins,
        seeds: a.seeds,
        first_seed: a
            .first_seed
            .unwrap_or(cfg.model.excitations.turbulence.seed),
        design_life_years: a.design_life,
    };
    spec.validate()?;
    Ok(spec)
}

fn set_options(a: &SetArgs, cfg: &LoadedConfig) -> SimOptions {
    let mut o = SimOptions::from_config(&cfg.model, a.excitation);
    o.duration_s = a.duration;
    o.skip_s = a.skip;
    if let Some(v) = a.dt {
        o.dt_s = v;
    }
    if let Some(v) = a.rpm {
        o.rpm = v;
    }
    o
}

/// The files of a lifetime folder that the tool wrote (for its manifest).
fn lifetime_outputs(dir: &Path) -> Vec<String> {
    let mut v = Vec::new();
    if let Ok(rd) = std::fs::read_dir(dir.join("cases")) {
        for e in rd.flatten() {
            let n = e.file_name().to_string_lossy().into_owned();
            if n.starts_with('v') && n.ends_with(".json") {
                v.push(format!("cases/{n}"));
            }
        }
    }
    for n in [
        "lifetime.json",
        "lifetime.csv",
        "lifetime_damage.png",
        "lifetime_damage.svg",
    ] {
        if dir.join(n).exists() {
            v.push(n.into());
        }
    }
    v.sort();
    v
}

fn set_cmd(a: &SetArgs) -> Result<()> {
    let cfg = LoadedConfig::load(a.config.as_deref())?;
    let spec = lifetime_spec(a, &cfg)?;
    let o = set_options(a, &cfg);
    let gb = drivetrain::topology::gearbox(&cfg.model)?;
    for v in &spec.bins.speeds_m_s {
        drivetrain::simulate::check_mean_wind(&cfg.model, *v)?;
    }
    o.validate_with(&gb)?;
    let shard = a.shard.unwrap_or((0, 1));
    let owned = spec.cases().len().div_ceil(shard.1).max(1);
    let jobs = drivetrain::limits::jobs(a.jobs, owned);
    let size = ModelSize::of(&cfg)?;
    let one = Estimate::simulate(&size, &cfg.model, ModelKind::Reduced, &o);
    let build = Estimate::build(&size, &cfg.model, ModelKind::Reduced);
    Estimate::parallel(&one, &build, owned, jobs).check()?;
    let mut s = drivetrain::output::spec("--out", "lifetime", a.force);
    s.compatible.push("lifetime-merge".into());
    fe_core::output::claim(&a.out, &s)?;
    std::fs::create_dir_all(a.out.join("cases"))?;
    s.manifest(lifetime_outputs(&a.out)).write(&a.out)?;
    let dt = crate::build_drivetrain(&cfg)?;
    let model = crate::linear_model(&dt, ModelKind::Reduced)?;
    let bar = if a.quiet || a.json {
        indicatif::ProgressBar::hidden()
    } else {
        indicatif::ProgressBar::new(1000)
    };
    let rep = run(&dt, &model, &o, &spec, &a.out, jobs, shard, a.force, &|f| {
        bar.set_position((f * 1000.0) as u64)
    })?;
    bar.finish_and_clear();
    let result = if shard.1 == 1 {
        let r = merge(&collect(std::slice::from_ref(&a.out))?)?;
        drivetrain::lifetime::write_lifetime(&a.out, &r)?;
        Some(r)
    } else {
        None
    };
    s.manifest(lifetime_outputs(&a.out)).write(&a.out)?;
    report_set(a, &spec, &rep, jobs, result.as_ref())
}

fn report_set(
    a: &SetArgs,
    spec: &LifetimeSpec,
    rep: &drivetrain::lifetime::LifetimeReport,
    jobs: usize,
    result: Option<&LifetimeResult>,
) -> Result<()> {
    if a.json {
        outln!(
            "{}",
            serde_json::json!({"cases": spec.cases().len(), "owned": rep.owned,
                "computed": rep.computed, "skipped": rep.skipped, "wall_seconds": rep.seconds,
                "jobs": jobs, "lifetime": result})
        );
        return Ok(());
    }
    outln!(
        "{} cases owned, {} computed, {} already finished (skipped), {:.2} s on {jobs} thread(s)",
        rep.owned,
        rep.computed.len(),
        rep.skipped.len(),
        rep.seconds
    );
    match result {
        Some(r) => print_result(r, &a.out)?,
        None => outln!("run `drivetrain lifetime merge` on the shard folders"),
    }
    Ok(())
}

fn print_result(r: &LifetimeResult, dir: &Path) -> Result<()> {
    outln!(
        "{} cases, {} years, operating {:.1} % of the time; damage over the life:",
        r.cases,
        r.spec.design_life_years,
        100.0 * r.operating_fraction
    );
    for c in r.components() {
        outln!("  {:<44} {:<8} {:.4e}", c.component, c.kind, c.damage);
    }
    for b in &r.bearings {
        outln!(
            "  bearing {:<36} P_eq {:.4e} N, L10 {:.4e} h",
            b.name,
            b.equivalent_load_n,
            b.l10_h
        );
    }
    outln!("wrote {}", dir.join("lifetime.json").display());
    Ok(())
}

fn merge_cmd(m: &MergeArgs) -> Result<()> {
    let cases = collect(&m.dirs)?;
    let r = merge(&cases)?;
    let out = m.out.clone().unwrap_or_else(|| m.dirs[0].clone());
    let mut s = spec("--out", "lifetime-merge", m.force);
    s.compatible.push("lifetime".into());
    let mut d = OutputDir::create(&out, s)?;
    d.adopt(lifetime_outputs(&out));
    let cdir = d.subdir("cases")?;
    for c in &cases {
        let text = serde_json::to_string_pretty(c)?;
        fe_core::output::write_atomic(&cdir.join(format!("{}.json", c.case.id)), text.as_bytes())?;
    }
    drivetrain::lifetime::write_lifetime(d.path(), &r)?;
    d.finish()?;
    if m.json {
        outln!("{}", serde_json::to_string(&r)?);
    } else {
        print_result(&r, &out)?;
    }
    Ok(())
}
