//! The `drivetrain` command-line tool.
//!
//! Exit codes: 0 success (also when the reader of stdout closes it early,
//! e.g. `| head`: a broken pipe ends the output quietly), 1 a model or
//! input error (message on stderr), 2 a usage error (from the argument
//! parser, including values that do not parse or are out of range).
//!
//! Every command first runs the whole validation (description, options,
//! resource estimate, output folder) and prints nothing before it passes.
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{Result, bail};
use clap::{Args, Parser, Subcommand, ValueEnum};
use drivetrain::FeModel;
use drivetrain::config::LoadedConfig;
use drivetrain::fingerprint::RunKey;
use drivetrain::limits::{Estimate, ModelSize};
use drivetrain::model::cache::ReductionCache;
use drivetrain::model::{Drivetrain, ModelKind};
use drivetrain::output::{OutputDir, SeriesFormat, spec};
use drivetrain::simulate::{ExcitationSet, SimOptions, ToothContact};
use drivetrain::studies::RpmRange;
use drivetrain::topology::gearbox;

/// stdout was closed by its reader: a normal end (exit 0).
#[derive(Debug)]
struct PipeClosed;

impl std::fmt::Display for PipeClosed {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("stdout closed")
    }
}

impl std::error::Error for PipeClosed {}

/// Write to stdout; a broken pipe becomes [`PipeClosed`].
fn emit(args: std::fmt::Arguments<'_>) -> Result<()> {
    let mut o = std::io::stdout().lock();
    match o.write_fmt(args).and_then(|_| o.flush()) {
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Err(PipeClosed.into()),
        r => Ok(r?),
    }
}

/// `println!` that ends the program quietly on a closed stdout.
macro_rules! outln {
    () => { emit(format_args!("\n"))? };
    ($($t:tt)*) => { emit(format_args!("{}\n", format_args!($($t)*)))? };
}

/// `--modes`: 1 … 100,000.
fn parse_modes(s: &str) -> Result<usize, String> {
    match s.trim().parse::<usize>() {
        Ok(n) if (1..=100_000).contains(&n) => Ok(n),
        Ok(n) => Err(format!("{n} is outside 1 … 100000")),
        Err(_) => Err(format!("`{s}` is not a whole number")),
    }
}

/// `--jobs`: ≥ 1.
fn parse_jobs(s: &str) -> Result<usize, String> {
    match s.trim().parse::<usize>() {
        Ok(n) if n >= 1 => Ok(n),
        _ => Err(format!("`{s}`: expected a whole number ≥ 1")),
    }
}

/// `--shard I/N` with `0 ≤ I < N`.
fn parse_shard(s: &str) -> Result<(usize, usize), String> {
    let (a, b) = s
        .split_once('/')
        .ok_or_else(|| format!("`{s}`: expected I/N, e.g. 3/10"))?;
    let num = |x: &str| {
        x.trim()
            .parse::<usize>()
            .map_err(|_| format!("`{s}`: `{x}` is not a whole number"))
    };
    let shard = (num(a)?, num(b)?);
    drivetrain::studies::check_shard(shard).map_err(|e| e.to_string())?;
    Ok(shard)
}

/// `--rpm start:end:step` of a sweep.
fn parse_sweep_rpm(s: &str) -> Result<RpmRange, String> {
    RpmRange::parse(s, 0.25).map_err(|e| e.to_string())
}

/// `--rpm start:end[:step]` of a Campbell map.
fn parse_campbell_rpm(s: &str) -> Result<RpmRange, String> {
    RpmRange::parse(s, 0.5).map_err(|e| e.to_string())
}

/// `--excitation`.
fn parse_format(s: &str) -> Result<SeriesFormat, String> {
    SeriesFormat::parse(s)
}

fn parse_excitation(s: &str) -> Result<ExcitationSet, String> {
    ExcitationSet::parse(s).map_err(|e| e.to_string())
}

fn parse_tooth_contact(s: &str) -> Result<ToothContact, String> {
    ToothContact::parse(s).map_err(|e| e.to_string())
}

/// `--modal-cutoff`: a multiple of the highest mesh frequency, or `none`.
#[derive(Clone, Copy)]
struct Cutoff(Option<f64>);

fn parse_cutoff(s: &str) -> Result<Cutoff, String> {
    drivetrain::simulate::parse_modal_cutoff(s)
        .map(Cutoff)
        .map_err(|e| e.to_string())
}

mod cmd_batch;
mod cmd_lifetime;
mod cmd_rainflow;

#[derive(Parser)]
#[command(
    name = "drivetrain",
    version,
    about = "Flexible dynamics of wind-turbine drive trains (flexdrive)"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
    #[command(flatten)]
    cache: CacheArgs,
}

#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
enum ModelArg {
    /// The Craig–Bampton reduced model.
    Reduced,
    /// The full FE model.
    Full,
    /// Both, with the MAC pairing (modal only).
    Both,
}

#[derive(Subcommand)]
enum Command {
    /// The main job of the built-in (or given) model: modal analysis of the
    /// reduced model and a short simulation under all excitations, with
    /// time series, spectra, plots and summaries written to a folder.
    Run(RunCmd),
    /// Print, list or check model descriptions.
    Config(ConfigCmd),
    /// Natural frequencies of the drive train.
    Modal(ModalCmd),
    /// Speeds, ratios, mesh frequencies and mesh stiffness of the gear train.
    Gears(GearsCmd),
    /// Response amplitudes against rotor speed (one simulation per speed, in
    /// parallel; resumable; shardable).
    Sweep(SweepCmd),
    /// Join sweep shards: the speeds of every DIR into --out, with sweep.csv and plots.
    Merge(MergeCmd),
    /// Critical-speed (Campbell) map: natural frequencies against mesh-frequency orders.
    Campbell(CampbellCmd),
    /// Each excitation source alone at rated speed and all combined: gear 4
    /// θz amplitudes, ranking (Table 5), amplitudes under heave (Table 4).
    Excitations(ExcitationsCmd),
    /// Time-domain simulation under the chosen excitations.
    Simulate(SimulateCmd),
    /// Natural frequencies of an Abaqus/CalculiX-style `.inp` model (beams and shells).
    FeModal(FeModalCmd),
    /// Rainflow count (ASTM E1049-85) of one channel of a CSV time series, with DELs.
    Rainflow(cmd_rainflow::RainflowArgs),
    /// Lifetime load-case set (wind bins × seeds; resumable, shardable):
    /// ISO 6336 gear damage and ISO 281 bearing life over the design life.
    /// `lifetime merge DIR...` joins shards.
    Lifetime(cmd_lifetime::LifetimeCmd),
    /// One OpenFAST-driven run per OpenFAST output file (resumable,
    /// shardable): cases/<name>.json and batch.csv.
    Batch(cmd_batch::BatchCmd),
}

/// Where the Craig–Bampton reductions of the reduced model are cached
/// (every command that builds one; docs in `drivetrain::model::cache`).
#[derive(Args)]
struct CacheArgs {
    /// Neither read nor write the reduction cache.
    #[arg(long, global = true)]
    no_cache: bool,
    /// Folder of the reduction cache (default: $FLEXDRIVE_CACHE_DIR, else
    /// $XDG_CACHE_HOME/flexdrive/reductions, else
    /// ~/.cache/flexdrive/reductions).
    #[arg(long, global = true, value_name = "DIR")]
    cache_dir: Option<PathBuf>,
}

impl CacheArgs {
    fn policy(&self) -> ReductionCache {
        if self.no_cache {
            return ReductionCache::Off;
        }
        match self.cache_dir.clone().or_else(ReductionCache::default_dir) {
            Some(d) => ReductionCache::Dir(d),
            None => ReductionCache::Off,
        }
    }
}

/// The command line's cache policy, set once in [`run`].
static CACHE: std::sync::OnceLock<ReductionCache> = std::sync::OnceLock::new();

/// Build the drive train of `cfg` with the command line's reduction cache.
fn build_drivetrain(cfg: &LoadedConfig) -> Result<Drivetrain> {
    let cache = CACHE.get().cloned().unwrap_or_default();
    Ok(Drivetrain::build(cfg)?.with_cache(cache))
}

/// The `kind` model of `dt`; cache entries found unusable (rebuilt) or not
/// written are reported on stderr.
fn linear_model(dt: &Drivetrain, kind: ModelKind) -> Result<drivetrain::model::LinearModel> {
    let m = dt.model(kind)?;
    for p in &m.cache.problems {
        eprintln!("warning: {p}");
    }
    Ok(m)
}

/// The arguments of `drivetrain run`.
#[derive(Args)]
struct RunCmd {
    /// Model description: a TOML file or a built-in name (`config --list`);
    /// default: the built-in li2019-1p5mw.
    #[arg(long)]
    config: Option<PathBuf>,
    /// Output folder (written whole or not at all).
    #[arg(long, default_value = "flexdrive-out")]
    out: PathBuf,
    /// Simulated time (s).
    #[arg(long, default_value_t = 5.0)]
    duration: f64,
    /// Formats of the time series and spectra, comma separated: csv,
    /// npy (a NumPy .npy file per channel), outb (OpenFAST binary).
    #[arg(long, value_delimiter = ',', default_value = "csv", value_parser = parse_format)]
    format: Vec<SeriesFormat>,
    /// No progress bar.
    #[arg(long)]
    quiet: bool,
    /// Write into an existing folder that is not this command's output
    /// (only the tool's own files are replaced; others are kept).
    #[arg(long)]
    force: bool,
}

/// The arguments of `drivetrain config`.
#[derive(Args)]
struct ConfigCmd {
    /// List the built-in models (name and summary).
    #[arg(long)]
    list: bool,
    /// Print the default built-in description (with its comments) on
    /// stdout, or with `--config NAME` that built-in's.
    #[arg(long)]
    print_default: bool,
    /// Check this description (a file or a built-in name) and print it
    /// back without comments.
    #[arg(long)]
    config: Option<PathBuf>,
}

/// The arguments of `drivetrain modal`.
#[derive(Args)]
struct ModalCmd {
    /// Model description: a TOML file or a built-in name (`config --list`);
    /// default: the built-in li2019-1p5mw.
    #[arg(long)]
    config: Option<PathBuf>,
    /// Which model.
    #[arg(long, value_enum, default_value = "reduced")]
    model: ModelArg,
    /// Number of modes.
    #[arg(long, default_value = "12", value_parser = parse_modes)]
    modes: usize,
    /// Print exactly one JSON object on stdout.
    #[arg(long)]
    json: bool,
    /// Write the mode shapes (shafts, carrier and ring shells) as VTK
    /// `.vtu` files for ParaView into this folder.
    #[arg(long)]
    vtk: Option<PathBuf>,
    /// Write into an existing --vtk folder that is not this command's output.
    #[arg(long)]
    force: bool,
}

/// The arguments of `drivetrain gears`.
#[derive(Args)]
struct GearsCmd {
    /// Model description: a TOML file or a built-in name (`config --list`);
    /// default: the built-in li2019-1p5mw.
    #[arg(long)]
    config: Option<PathBuf>,
    /// Rotor speed (rpm); default: the rated speed.
    #[arg(long)]
    rpm: Option<f64>,
    /// Print exactly one JSON object on stdout.
    #[arg(long)]
    json: bool,
}

/// The arguments of `drivetrain sweep`.
#[derive(Args)]
struct SweepCmd {
    /// Model description: a TOML file or a built-in name (`config --list`);
    /// default: the built-in li2019-1p5mw.
    #[arg(long)]
    config: Option<PathBuf>,
    /// Speeds start:end:step (rpm).
    #[arg(long, default_value = "5:20:0.25", value_parser = parse_sweep_rpm)]
    rpm: RpmRange,
    /// Excitations (see `simulate`).
    #[arg(long, default_value = "tvms", value_parser = parse_excitation)]
    excitation: ExcitationSet,
    /// Simulated time per speed (s).
    #[arg(long, default_value_t = 2.0)]
    duration: f64,
    /// Start-up transient skipped per speed (s).
    #[arg(long, default_value_t = 1.0)]
    skip: f64,
    /// Time step (s); default: the description's.
    #[arg(long)]
    dt: Option<f64>,
    /// Parallel simulations (default: all cores; capped at the cores
    /// and the speeds to compute).
    #[arg(long, value_parser = parse_jobs)]
    jobs: Option<usize>,
    /// Run every N-th speed starting at the I-th (0-based): `I/N`.
    #[arg(long, value_parser = parse_shard)]
    shard: Option<(usize, usize)>,
    /// Output folder (speeds/ holds one file per finished speed).
    #[arg(long, default_value = "sweep-out")]
    out: PathBuf,
    /// Print exactly one JSON object on stdout.
    #[arg(long)]
    json: bool,
    /// No progress bar.
    #[arg(long)]
    quiet: bool,
    /// Recompute speeds whose results come from a different run, and
    /// write into a folder that is not a sweep output (other files kept).
    #[arg(long)]
    force: bool,
}

/// The arguments of `drivetrain merge`.
#[derive(Args)]
struct MergeCmd {
    /// Shard folders.
    #[arg(required = true)]
    dirs: Vec<PathBuf>,
    /// Output folder (default: the first DIR).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Write into a folder that is not a sweep or merge output (other files kept).
    #[arg(long)]
    force: bool,
}

/// The arguments of `drivetrain campbell`.
#[derive(Args)]
struct CampbellCmd {
    /// Model description: a TOML file or a built-in name (`config --list`);
    /// default: the built-in li2019-1p5mw.
    #[arg(long)]
    config: Option<PathBuf>,
    /// Speed range start:end[:step] (rpm).
    #[arg(long, default_value = "5:20", value_parser = parse_campbell_rpm)]
    rpm: RpmRange,
    /// Number of modes.
    #[arg(long, default_value = "12", value_parser = parse_modes)]
    modes: usize,
    /// Output folder for campbell.csv, crossings.csv and the plot.
    #[arg(long)]
    out: Option<PathBuf>,
    /// Print exactly one JSON object on stdout.
    #[arg(long)]
    json: bool,
    /// Write into an existing folder that is not this command's output.
    #[arg(long)]
    force: bool,
}

/// The arguments of `drivetrain excitations`.
#[derive(Args)]
struct ExcitationsCmd {
    /// Model description: a TOML file or a built-in name (`config --list`);
    /// default: the built-in li2019-1p5mw.
    #[arg(long)]
    config: Option<PathBuf>,
    /// Simulated time per source (s).
    #[arg(long, default_value_t = 45.0)]
    duration: f64,
    /// Start-up transient skipped (s).
    #[arg(long, default_value_t = 5.0)]
    skip: f64,
    /// Output folder for plots and summaries.
    #[arg(long)]
    out: Option<PathBuf>,
    /// Print exactly one JSON object on stdout.
    #[arg(long)]
    json: bool,
    /// Write into an existing folder that is not this command's output.
    #[arg(long)]
    force: bool,
}

/// The arguments of `drivetrain simulate`.
#[derive(Args)]
struct SimulateCmd {
    /// Model description: a TOML file or a built-in name (`config --list`);
    /// default: the built-in li2019-1p5mw.
    #[arg(long)]
    config: Option<PathBuf>,
    /// Excitations: any of tvms,wt,ws,ts,pitch,surge,heave, or all;
    /// default all (with --openfast: tvms, the only one allowed).
    #[arg(long, value_parser = parse_excitation)]
    excitation: Option<ExcitationSet>,
    /// Drive the run by an OpenFAST output file (.out or .outb): shaft
    /// torque, generator torque, shaft loads, rotor speed and platform
    /// motion from the file.
    #[arg(long, value_name = "FILE")]
    openfast: Option<PathBuf>,
    /// Tooth contact of the meshes: linear (the paper's), separation
    /// (one-sided), or backlash:<m> (one-sided with back-flank contact
    /// beyond the backlash along the line of action, metres).
    #[arg(long, default_value = "linear", value_parser = parse_tooth_contact)]
    tooth_contact: ToothContact,
    /// Modal truncation of the reduced model: keep the system modes below
    /// this multiple of the run's highest mesh frequency, with
    /// static-correction modes for the dropped ones; `none` keeps every
    /// mode; default: the description's `simulation.modal_cutoff`.
    #[arg(long, value_name = "FACTOR|none", value_parser = parse_cutoff)]
    modal_cutoff: Option<Cutoff>,
    /// File time at which an --openfast run starts (s).
    #[arg(long, default_value_t = 0.0, requires = "openfast")]
    start: f64,
    /// Simulated time (s); default: the description's (with --openfast:
    /// to the end of the file).
    #[arg(long)]
    duration: Option<f64>,
    /// Time step (s); default: the description's.
    #[arg(long)]
    dt: Option<f64>,
    /// Rotor speed (rpm); default: the rated speed.
    #[arg(long)]
    rpm: Option<f64>,
    /// Which model.
    #[arg(long, value_enum, default_value = "reduced")]
    model: ModelArg,
    /// Turbulence seed; default: the description's.
    #[arg(long)]
    seed: Option<u64>,
    /// Mean free wind speed (m/s); default: the description's.
    #[arg(long)]
    wind: Option<f64>,
    /// Output folder for time series, spectra, plots and the fatigue
    /// outputs (fatigue.json, fatigue_loads.csv).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Formats of the time series and spectra, comma separated: csv,
    /// npy (a NumPy .npy file per channel), outb (OpenFAST binary).
    #[arg(long, value_delimiter = ',', default_value = "csv", value_parser = parse_format)]
    format: Vec<SeriesFormat>,
    /// Print exactly one JSON object (the summary) on stdout.
    #[arg(long)]
    json: bool,
    /// No progress bar.
    #[arg(long)]
    quiet: bool,
    /// Write into an existing folder that is not this command's output.
    #[arg(long)]
    force: bool,
}

/// The arguments of `drivetrain fe-modal`.
#[derive(Args)]
struct FeModalCmd {
    /// The input file.
    file: PathBuf,
    /// Number of modes (default: the file's *FREQUENCY value, else 10).
    #[arg(long, value_parser = parse_modes)]
    modes: Option<usize>,
    /// Print exactly one JSON object on stdout.
    #[arg(long)]
    json: bool,
    /// Write the mode shapes as VTK (.vtu) files into this folder.
    #[arg(long)]
    vtk: Option<PathBuf>,
    /// Write into an existing --vtk folder that is not this command's output.
    #[arg(long)]
    force: bool,
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) if e.downcast_ref::<PipeClosed>().is_some() => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::from(1)
        }
    }
}

fn run(cli: Cli) -> Result<()> {
    let _ = CACHE.set(cli.cache.policy());
    match cli.command {
        Command::Rainflow(args) => cmd_rainflow::run(args),
        Command::Lifetime(c) => c.run(),
        Command::Batch(c) => c.run(),
        Command::FeModal(c) => c.run(),
        Command::Run(c) => c.run(),
        Command::Config(c) => c.run(),
        Command::Modal(c) => c.run(),
        Command::Gears(c) => c.run(),
        Command::Sweep(c) => c.run(),
        Command::Merge(c) => c.run(),
        Command::Campbell(c) => c.run(),
        Command::Excitations(c) => c.run(),
        Command::Simulate(c) => c.run(),
    }
}

impl FeModalCmd {
    fn run(self) -> Result<()> {
        let FeModalCmd {
            file,
            modes,
            json,
            vtk,
            force,
        } = self;
        fe_modal(&file, modes, json, vtk.as_deref(), force)
    }
}

impl RunCmd {
    fn run(self) -> Result<()> {
        let RunCmd {
            config,
            out,
            duration,
            format,
            quiet,
            force,
        } = self;
        run_main_job(config.as_deref(), &out, duration, &format, quiet, force)
    }
}

impl ConfigCmd {
    fn run(self) -> Result<()> {
        let ConfigCmd {
            list,
            print_default,
            config,
        } = self;
        if list {
            for (name, file, summary, _) in drivetrain::config::BUILTINS {
                emit(format_args!("{name:<14} {summary} (data/{file})\n"))?;
            }
            return Ok(());
        }
        if print_default {
            let name = config
                .as_ref()
                .and_then(|p| p.to_str())
                .unwrap_or("li2019-1p5mw");
            let text = drivetrain::config::builtin_text(name)
                .ok_or_else(|| anyhow::anyhow!("`{name}` is not a built-in model (see --list)"))?;
            emit(format_args!("{text}"))?;
            return Ok(());
        }
        let Some(p) = config else {
            bail!("give --list, --print-default or --config FILE|NAME");
        };
        let c = LoadedConfig::load(Some(&p))?;
        emit(format_args!("{}", c.model.to_toml()?))
    }
}

impl ModalCmd {
    fn run(self) -> Result<()> {
        let ModalCmd {
            config,
            model,
            modes,
            json,
            vtk,
            force,
        } = self;
        modal_cmd(config.as_deref(), model, modes, json, vtk.as_deref(), force)
    }
}

impl GearsCmd {
    fn run(self) -> Result<()> {
        let GearsCmd { config, rpm, json } = self;
        gears_cmd(config.as_deref(), rpm, json)
    }
}

impl SweepCmd {
    fn run(self) -> Result<()> {
        let SweepCmd {
            config,
            rpm,
            excitation,
            duration,
            skip,
            dt,
            jobs,
            shard,
            out,
            json,
            quiet,
            force,
        } = self;
        let cfg = LoadedConfig::load(config.as_deref())?;
        let mut o = SimOptions::from_config(&cfg.model, excitation);
        o.duration_s = duration;
        o.skip_s = skip;
        if let Some(v) = dt {
            o.dt_s = v;
        }
        let a = SweepArgs {
            range: rpm,
            jobs,
            shard: shard.unwrap_or((0, 1)),
            out,
            json,
            quiet,
            force,
        };
        sweep_cmd(&cfg, &o, &a)
    }
}

impl MergeCmd {
    fn run(self) -> Result<()> {
        let MergeCmd { dirs, out, force } = self;
        merge_cmd(&dirs, out, force)
    }
}

impl CampbellCmd {
    fn run(self) -> Result<()> {
        let CampbellCmd {
            config,
            rpm,
            modes,
            out,
            json,
            force,
        } = self;
        campbell_cmd(config.as_deref(), &rpm, modes, out.as_deref(), json, force)
    }
}

impl ExcitationsCmd {
    fn run(self) -> Result<()> {
        let ExcitationsCmd {
            config,
            duration,
            skip,
            out,
            json,
            force,
        } = self;
        excitations_cmd(
            config.as_deref(),
            duration,
            skip,
            out.as_deref(),
            json,
            force,
        )
    }
}

impl SimulateCmd {
    fn run(self) -> Result<()> {
        let SimulateCmd {
            config,
            excitation,
            openfast,
            tooth_contact,
            modal_cutoff,
            start,
            duration,
            dt,
            rpm,
            model,
            seed,
            wind,
            out,
            format,
            json,
            quiet,
            force,
        } = self;
        let kind = match model {
            ModelArg::Reduced => ModelKind::Reduced,
            ModelArg::Full => ModelKind::Full,
            ModelArg::Both => {
                bail!("--model both is for `modal`; simulate one model at a time")
            }
        };
        let cfg = LoadedConfig::load(config.as_deref())?;
        let o = match openfast {
            None => {
                let mut o =
                    SimOptions::from_config(&cfg.model, excitation.unwrap_or(ExcitationSet::ALL));
                drivetrain::summary::SimOverrides {
                    duration_s: duration,
                    dt_s: dt,
                    rpm,
                    seed,
                    mean_wind_m_s: wind,
                }
                .apply(&mut o);
                o
            }
            Some(file) => {
                if rpm.is_some() || wind.is_some() || seed.is_some() {
                    bail!(
                        "--rpm, --wind and --seed do not apply to --openfast runs: the speed and the loads come from the file"
                    );
                }
                let e = excitation.unwrap_or(ExcitationSet {
                    tvms: true,
                    ..ExcitationSet::default()
                });
                openfast_options(&cfg, e, &file, start, duration, dt)?
            }
        };
        let o = SimOptions {
            tooth_contact,
            modal_cutoff: modal_cutoff.map_or(o.modal_cutoff, |c| c.0),
            ..o
        };
        let dir = check_simulation(&cfg, kind, &o, out, force)?;
        let dt = build_drivetrain(&cfg)?;
        let dir = dir.map(|d| (d, format.as_slice()));
        simulate_cmd(&dt, kind, &o, dir, json, quiet).map(|_| ())
    }
}

/// The options of an OpenFAST-driven run: the description's defaults, the
/// file's window, and the step if given. The excitation must be a subset
/// of tvms (checked with the other options).
fn openfast_options(
    cfg: &LoadedConfig,
    excitation: ExcitationSet,
    file: &Path,
    start: f64,
    duration: Option<f64>,
    dt: Option<f64>,
) -> Result<SimOptions> {
    let drive = drivetrain::openfast::OpenFastDrive::read(file, start, duration)?;
    let mut o = SimOptions::from_config(&cfg.model, excitation).with_openfast(drive);
    o.excitation = excitation;
    if let Some(v) = dt {
        o.dt_s = v;
    }
    Ok(o)
}

/// The checks of a simulation before anything is built: options, the
/// resource estimate, the output folder (claimed, temporary folder made).
fn check_simulation(
    cfg: &LoadedConfig,
    kind: ModelKind,
    o: &SimOptions,
    out: Option<PathBuf>,
    force: bool,
) -> Result<Option<OutputDir>> {
    drivetrain::api::check_simulation(cfg, kind, o)?;
    let mut s = spec("--out", "simulate", force);
    s.compatible.push("run".into());
    Ok(match out {
        Some(p) => Some(OutputDir::create(&p, s)?),
        None => None,
    })
}

fn fe_modal(
    file: &Path,
    modes: Option<usize>,
    json: bool,
    vtk: Option<&Path>,
    force: bool,
) -> Result<()> {
    let model = FeModel::from_inp(file)?;
    let n = modes.or(model.mesh.requested_modes()).unwrap_or(10);
    if n == 0 || n > model.dofs.n_free() {
        bail!(
            "--modes {n}: need 1 … {} (the model's free DOFs)",
            model.dofs.n_free()
        );
    }
    Estimate::fe_modal(model.dofs.n_free(), n).check()?;
    let dir = match vtk {
        Some(p) => Some(OutputDir::create(p, spec("--vtk", "fe-modal", force))?),
        None => None,
    };
    for w in &model.warnings {
        eprintln!("warning: {w}");
    }
    if !model.orphan_nodes.is_empty() {
        eprintln!(
            "warning: {} node(s) belong to no element and are held fixed (first: {})",
            model.orphan_nodes.len(),
            model.orphan_nodes[0]
        );
    }
    let t0 = std::time::Instant::now();
    let res = model.modal(n)?;
    let elapsed = t0.elapsed().as_secs_f64();
    let freqs = res.frequencies_hz();
    if let Some(d) = dir {
        write_modes_vtk(&model, &res, &freqs, &d)?;
        let p = d.finish()?;
        eprintln!("wrote {}", p.join("modes.vtu").display());
    }
    if json {
        let out = serde_json::json!({
            "dofs": model.dofs.n_free(),
            "frequencies_hz": freqs,
        });
        outln!("{out}");
        return Ok(());
    }
    outln!(
        "{}: {} nodes, {} elements, {} free DOFs; {} modes in {:.3} s ({})",
        file.display(),
        model.mesh.nodes.len(),
        model.elements.len(),
        model.dofs.n_free(),
        freqs.len(),
        elapsed,
        if res.stats.dense {
            "dense"
        } else {
            "shift-invert Lanczos"
        }
    );
    outln!(
        "{:>5} {:>16} {:>12}",
        "mode",
        "frequency (Hz)",
        "backward err"
    );
    for (i, (f, r)) in freqs.iter().zip(&res.residuals).enumerate() {
        outln!("{:>5} {:>16.6} {:>12.2e}", i + 1, f, r);
    }
    if let Some(s) = &res.sturm {
        outln!(
            "Sturm check: {} eigenvalues below {:.6} Hz, as found",
            s.count,
            s.bound.max(0.0).sqrt() / (2.0 * std::f64::consts::PI)
        );
    }
    Ok(())
}

fn write_modes_vtk(
    model: &FeModel,
    res: &fe_core::modal::ModalResult,
    freqs: &[f64],
    dir: &OutputDir,
) -> Result<()> {
    let mut fields = Vec::new();
    for (i, phi) in res.modes.iter().enumerate() {
        let g = model.dofs.expand(phi)?;
        fields.push(fe_io::NodalField::from_dofs(
            format!("mode{:02}_{:.3}Hz", i + 1, freqs[i]),
            g,
        ));
    }
    fe_io::write_vtu(&model.mesh, &fields, dir.file("modes.vtu"))?;
    Ok(())
}

fn model_kinds(model: ModelArg) -> Vec<ModelKind> {
    match model {
        ModelArg::Reduced => vec![ModelKind::Reduced],
        ModelArg::Full => vec![ModelKind::Full],
        ModelArg::Both => vec![ModelKind::Reduced, ModelKind::Full],
    }
}

/// Check the options of a modal analysis and its resource estimate.
fn check_modal(cfg: &LoadedConfig, kinds: &[ModelKind], modes: usize) -> Result<()> {
    Ok(drivetrain::api::check_modal(cfg, kinds, modes)?)
}

type ModalRun = (f64, drivetrain::modal::ModalAnalysis);

/// The modal analyses of `kinds`, with mode shapes into `vdir`.
fn compute_modal(
    dt: &Drivetrain,
    kinds: &[ModelKind],
    modes: usize,
    vdir: Option<&OutputDir>,
) -> Result<Vec<ModalRun>> {
    let mut results = Vec::new();
    for k in kinds {
        let lm = linear_model(dt, *k)?;
        let a = drivetrain::api::modal(&lm, modes, "--modes")?;
        if let Some(d) = vdir {
            let mesh = dt.visual_mesh();
            let mut fields = Vec::new();
            for (i, phi) in a.result.modes.iter().enumerate() {
                let s = lm.recovery.nodal(phi)?;
                let mut v = s.system;
                for c in s.components {
                    v.extend(c);
                }
                fields.push(fe_io::NodalField::from_dofs(
                    format!("mode{:02}_{:.3}Hz", i + 1, a.frequencies_hz[i]),
                    v,
                ));
            }
            fe_io::write_vtu(&mesh, &fields, d.file(&format!("{}.vtu", k.name())))?;
        }
        results.push((lm.build_seconds, a));
    }
    Ok(results)
}

fn modal_cmd(
    config: Option<&Path>,
    model: ModelArg,
    modes: usize,
    json: bool,
    vtk: Option<&Path>,
    force: bool,
) -> Result<()> {
    let cfg = LoadedConfig::load(config)?;
    let kinds = model_kinds(model);
    check_modal(&cfg, &kinds, modes)?;
    let vdir = match vtk {
        Some(p) => Some(OutputDir::create(p, spec("--vtk", "modal", force))?),
        None => None,
    };
    let dt = build_drivetrain(&cfg)?;
    let results = compute_modal(&dt, &kinds, modes, vdir.as_ref())?;
    if let Some(d) = vdir {
        let p = d.finish()?;
        if !json {
            eprintln!("wrote mode shapes to {}", p.display());
        }
    }
    print_modal(&results, json)
}

fn print_modal(results: &[ModalRun], json: bool) -> Result<()> {
    use drivetrain::modal::mac_pairing;
    let pairs = if results.len() == 2 {
        Some(mac_pairing(&results[0].1, &results[1].1)?)
    } else {
        None
    };
    if json {
        let runs: Vec<&drivetrain::modal::ModalAnalysis> = results.iter().map(|r| &r.1).collect();
        outln!("{}", drivetrain::summary::modal_json(&runs)?);
        return Ok(());
    }
    for (build, a) in results {
        outln!(
            "{} model: {} coordinates (built in {build:.2} s, eigen solve {:.2} s)",
            a.kind.name(),
            a.dofs,
            a.seconds
        );
    }
    match &pairs {
        None => {
            outln!("{:>5} {:>14}", "mode", "frequency (Hz)");
            for (i, f) in results[0].1.frequencies_hz.iter().enumerate() {
                outln!("{:>5} {:>14.3}", i + 1, f);
            }
        }
        Some(p) => {
            outln!(
                "{:>5} {:>13} {:>10} {:>11} {:>8}",
                "mode",
                "reduced (Hz)",
                "full mode",
                "full (Hz)",
                "MAC"
            );
            for q in p {
                outln!(
                    "{:>5} {:>13.3} {:>10} {:>11.3} {:>8.5}   ({:+.3} %)",
                    q.mode_a,
                    q.frequency_a_hz,
                    q.mode_b,
                    q.frequency_b_hz,
                    q.mac,
                    100.0 * q.relative_difference
                );
            }
        }
    }
    Ok(())
}
fn gears_cmd(config: Option<&Path>, rpm: Option<f64>, json: bool) -> Result<()> {
    let cfg = LoadedConfig::load(config)?;
    let rpm = rpm.unwrap_or(cfg.model.turbine.rated_rotor_speed_rpm);
    drivetrain::checks::positive("--rpm", rpm, 1000.0).map_err(anyhow::Error::msg)?;
    let dt = build_drivetrain(&cfg)?;
    let doc = drivetrain::summary::gears_json(&dt, rpm);
    if json {
        outln!("{doc}");
        return Ok(());
    }
    let gb = &dt.gearbox;
    let speeds = gb.member_speeds_rpm(rpm);
    let stages = doc["stages"].as_array().cloned().unwrap_or_default();
    outln!("rotor speed {rpm} rpm, overall ratio {:.4}", gb.ratio());
    outln!("{:<22} {:>12}", "member", "speed (rpm)");
    for (m, v) in &speeds {
        outln!("{m:<22} {v:>12.3}");
    }
    outln!(
        "{:<24} {:>8} {:>9} {:>7} {:>12} {:>12} {:>12}",
        "mesh",
        "f_m (Hz)",
        "eps_alpha",
        "eps_b",
        "k mean",
        "k min",
        "k max (N/m)"
    );
    for st in &stages {
        for m in st["meshes"].as_array().into_iter().flatten() {
            outln!(
                "{:<24} {:>8.3} {:>9.4} {:>7.4} {:>12.4e} {:>12.4e} {:>12.4e}",
                m["name"].as_str().unwrap_or(""),
                st["mesh_frequency_hz"].as_f64().unwrap_or(f64::NAN),
                m["contact_ratio"].as_f64().unwrap_or(f64::NAN),
                m["overlap_ratio"].as_f64().unwrap_or(f64::NAN),
                m["k_mean_n_per_m"].as_f64().unwrap_or(f64::NAN),
                m["k_min_n_per_m"].as_f64().unwrap_or(f64::NAN),
                m["k_max_n_per_m"].as_f64().unwrap_or(f64::NAN)
            );
        }
    }
    Ok(())
}

/// Simulate (options, estimate and output folder checked by
/// [`check_simulation`]), write the folder, print the summary.
fn simulate_cmd(
    dt: &Drivetrain,
    kind: ModelKind,
    o: &SimOptions,
    dir: Option<(OutputDir, &[SeriesFormat])>,
    json: bool,
    quiet: bool,
) -> Result<serde_json::Value> {
    let model = linear_model(dt, kind)?;
    let bar = if quiet {
        indicatif::ProgressBar::hidden()
    } else {
        let b = indicatif::ProgressBar::new(1000);
        b.set_style(
            indicatif::ProgressStyle::with_template("{msg} [{bar:40}] {percent}% eta {eta}")
                .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        b.set_message(format!("simulating {} s ({})", o.duration_s, kind.name()));
        b
    };
    let run = drivetrain::api::simulate(dt, &model, o, &mut |f| {
        bar.set_position((f * 1000.0) as u64)
    })?;
    bar.finish_and_clear();
    let (r, sums, spectra, summary) = (run.result, run.channels, run.spectra, run.summary);
    if let Some((d, formats)) = dir {
        drivetrain::output::write_run(&d, &r, &spectra, &summary, formats)?;
        let fatigue = drivetrain::rating::evaluate(dt, &r, o)?;
        drivetrain::output::write_fatigue(&d, &fatigue)?;
        let p = d.finish()?;
        if !json && !quiet {
            eprintln!("wrote {}", p.display());
        }
    }
    if json {
        outln!("{summary}");
    } else {
        print_simulation(kind, o, &r, &sums)?;
    }
    Ok(summary)
}

/// The text summary of a simulation: sizes, speed, and the gear 4, sun and
/// mesh channels with their largest lines.
fn print_simulation(
    kind: ModelKind,
    o: &SimOptions,
    r: &drivetrain::simulate::SimResult,
    sums: &[drivetrain::output::Channel],
) -> Result<()> {
    outln!(
        "{} model, {} coordinates, {} steps of {} s in {:.2} s ({:.1}x real time); excitation {}",
        kind.name(),
        r.dofs,
        r.steps,
        o.dt_s,
        r.seconds,
        o.duration_s / r.seconds.max(1e-12),
        o.excitation.label()
    );
    outln!(
        "{:<28} {:>13} {:>13}  largest lines (Hz: amplitude)",
        "channel",
        "mean",
        "amplitude"
    );
    let reference = r
        .reference_channel
        .strip_suffix("theta_z")
        .unwrap_or(&r.reference_channel);
    for c in sums.iter().filter(|c| {
        c.name.starts_with(reference) || c.name.starts_with("sun.") || c.name.starts_with("mesh.")
    }) {
        let lines: Vec<String> = c
            .summary
            .lines
            .iter()
            .take(3)
            .map(|l| format!("{:.2}: {:.3e}", l.frequency_hz, l.amplitude))
            .collect();
        outln!(
            "{:<28} {:>13.5e} {:>13.5e}  {}",
            c.name,
            c.summary.mean,
            c.summary.amplitude,
            lines.join(", ")
        );
    }
    Ok(())
}

/// `run`: every check of both parts first (description, options, both
/// estimates, the output folder), then the modal table and the simulation.
fn run_main_job(
    config: Option<&Path>,
    out: &Path,
    duration: f64,
    formats: &[SeriesFormat],
    quiet: bool,
    force: bool,
) -> Result<()> {
    let cfg = LoadedConfig::load(config)?;
    let mut o = SimOptions::from_config(&cfg.model, ExcitationSet::ALL);
    o.duration_s = duration;
    if o.skip_s >= o.duration_s {
        o.skip_s = 0.2 * o.duration_s;
    }
    let kinds = [ModelKind::Reduced];
    check_modal(&cfg, &kinds, 12)?;
    let mut s = spec("--out", "run", force);
    s.compatible.push("simulate".into());
    o.validate_with(&gearbox(&cfg.model)?)?;
    Estimate::simulate(&ModelSize::of(&cfg)?, &cfg.model, ModelKind::Reduced, &o).check()?;
    let dir = OutputDir::create(out, s)?;
    let dt = build_drivetrain(&cfg)?;
    let modal = compute_modal(&dt, &kinds, 12, None)?;
    outln!("== modal analysis (reduced model) ==");
    print_modal(&modal, false)?;
    outln!();
    outln!(
        "== simulation: all excitations, {} s at {} rpm ==",
        o.duration_s,
        o.rpm
    );
    simulate_cmd(
        &dt,
        ModelKind::Reduced,
        &o,
        Some((dir, formats)),
        false,
        quiet,
    )?;
    Ok(())
}

/// Options of `sweep` besides the simulation options.
struct SweepArgs {
    range: RpmRange,
    jobs: Option<usize>,
    shard: (usize, usize),
    out: PathBuf,
    json: bool,
    quiet: bool,
    force: bool,
}

/// The files of a sweep folder that the tool wrote (for its manifest).
fn sweep_outputs(dir: &Path) -> Vec<String> {
    let mut v = drivetrain::studies::speed_files(dir);
    if let Ok(rd) = std::fs::read_dir(dir) {
        for e in rd.flatten() {
            let n = e.file_name().to_string_lossy().into_owned();
            if n == "sweep.csv"
                || n == "sweep_peaks.csv"
                || (n.starts_with("sweep_") && (n.ends_with(".png") || n.ends_with(".svg")))
            {
                v.push(n);
            }
        }
    }
    v
}

/// Claim a sweep folder: refused when it holds another command's output or
/// a sweep of a different run (unless `force`).
fn claim_sweep(out: &Path, fingerprint: &str, force: bool) -> Result<fe_core::output::OutputSpec> {
    let mut s = spec("--out", "sweep", force);
    s.compatible.push("merge".into());
    s.fingerprint = fingerprint.to_string();
    let old = fe_core::output::claim(out, &s)?;
    if let Some(m) = old {
        if m.fingerprint != fingerprint && !force && !m.fingerprint.is_empty() {
            bail!(
                "--out {}: holds a sweep of a different run (fingerprint {} vs {}); resuming it \
                 would mix results: choose another folder, or --force to recompute",
                out.display(),
                &m.fingerprint[..m.fingerprint.len().min(12)],
                &fingerprint[..12]
            );
        }
    }
    std::fs::create_dir_all(out.join("speeds"))?;
    s.manifest(sweep_outputs(out)).write(out)?;
    Ok(s)
}

fn sweep_cmd(cfg: &LoadedConfig, o: &SimOptions, a: &SweepArgs) -> Result<()> {
    use drivetrain::studies::{collect, sweep, write_sweep};
    let speeds = a.range.speeds();
    let owned = speeds.len().div_ceil(a.shard.1).max(1);
    let jobs = drivetrain::limits::jobs(a.jobs, owned);
    drivetrain::api::check_sweep(cfg, o, &speeds, owned, jobs)?;
    let key = RunKey::new(&cfg.model, o)?;
    let fingerprint = key.fingerprint()?;
    let s = claim_sweep(&a.out, &fingerprint, a.force)?;
    let dtm = build_drivetrain(cfg)?;
    let model = linear_model(&dtm, ModelKind::Reduced)?;
    let bar = if a.quiet {
        indicatif::ProgressBar::hidden()
    } else {
        indicatif::ProgressBar::new(1000)
    };
    let rep = sweep(
        &dtm,
        &model,
        o,
        &key,
        &speeds,
        &a.out,
        jobs,
        a.shard,
        a.force,
        &|f| bar.set_position((f * 1000.0) as u64),
    )?;
    bar.finish_and_clear();
    // join everything finished so far in this folder
    let results = collect(std::slice::from_ref(&a.out))?;
    let complete = results.len() >= speeds.len();
    if a.shard.1 == 1 {
        write_sweep(&a.out, &results)?;
    }
    s.manifest(sweep_outputs(&a.out)).write(&a.out)?;
    if a.json {
        outln!(
            "{}",
            serde_json::json!({"speeds": speeds.len(), "owned": rep.owned, "computed": rep.computed,
                "skipped": rep.skipped, "wall_seconds": rep.seconds, "jobs": jobs, "complete": complete})
        );
    } else {
        outln!(
            "{} speeds owned, {} computed, {} already finished (skipped), {:.2} s on {jobs} thread(s); {}",
            rep.owned,
            rep.computed.len(),
            rep.skipped.len(),
            rep.seconds,
            if a.shard.1 == 1 {
                format!("{} written", a.out.join("sweep.csv").display())
            } else {
                "run `drivetrain merge` on the shard folders".into()
            }
        );
    }
    Ok(())
}

/// `merge`: the speeds of every folder (one fingerprint) into `--out`
/// (speeds/, sweep.csv, plots); the target's old speed files are replaced.
fn merge_cmd(dirs: &[PathBuf], out: Option<PathBuf>, force: bool) -> Result<()> {
    let results = drivetrain::studies::collect(dirs)?;
    let Some(first) = results.first() else {
        bail!("no speed results in the given folders");
    };
    let out = out.unwrap_or_else(|| dirs[0].clone());
    let mut s = spec("--out", "merge", force);
    s.compatible.push("sweep".into());
    s.fingerprint = first.fingerprint.clone();
    let mut d = OutputDir::create(&out, s)?;
    d.adopt(sweep_outputs(&out));
    let sdir = d.subdir("speeds")?;
    for r in &results {
        let text = serde_json::to_string_pretty(r)?;
        fe_core::output::write_atomic(
            &sdir.join(drivetrain::studies::speed_file(r.rpm)),
            text.as_bytes(),
        )?;
    }
    drivetrain::studies::write_sweep(d.path(), &results)?;
    d.finish()?;
    outln!("merged {} speeds into {}", results.len(), out.display());
    Ok(())
}

fn campbell_cmd(
    config: Option<&Path>,
    range: &RpmRange,
    modes: usize,
    out: Option<&Path>,
    json: bool,
    force: bool,
) -> Result<()> {
    use drivetrain::studies::{crossings, order_lines};
    let cfg = LoadedConfig::load(config)?;
    check_modal(&cfg, &[ModelKind::Reduced], modes)?;
    let dir = match out {
        Some(p) => Some(OutputDir::create(p, spec("--out", "campbell", force))?),
        None => None,
    };
    let dt = build_drivetrain(&cfg)?;
    let model = linear_model(&dt, ModelKind::Reduced)?;
    let a = drivetrain::modal::modal(&model, modes)?;
    let lines = order_lines(&dt)?;
    let cr = crossings(&a.frequencies_hz, &lines, range.start, range.end);
    let rated = cfg.model.turbine.rated_rotor_speed_rpm;
    // harmonics 1–5 within 2 % of a mode at the rated speed
    let near = drivetrain::studies::near_coincidences(&dt, &a.frequencies_hz, rated, 5, 0.02);
    if let Some(d) = dir {
        let speeds = range.speeds();
        let mut s = String::from("rpm");
        for k in 0..a.frequencies_hz.len() {
            s.push_str(&format!(",mode{}_hz", k + 1));
        }
        for l in &lines {
            s.push_str(&format!(",{}_hz", l.name.replace(' ', "")));
        }
        s.push('\n');
        for r in &speeds {
            s.push_str(&format!("{r}"));
            for f in &a.frequencies_hz {
                s.push_str(&format!(",{f}"));
            }
            for l in &lines {
                s.push_str(&format!(",{}", l.slope_hz_per_rpm * r));
            }
            s.push('\n');
        }
        fe_core::output::write_atomic(&d.file("campbell.csv"), s.as_bytes())?;
        let mut c = String::from("mode,frequency_hz,order,rpm\n");
        for x in &cr {
            c.push_str(&format!(
                "{},{},{},{}\n",
                x.mode, x.frequency_hz, x.order, x.rpm
            ));
        }
        fe_core::output::write_atomic(&d.file("crossings.csv"), c.as_bytes())?;
        let fig = campbell_figure(
            &a.frequencies_hz,
            &lines,
            &cr,
            range,
            cfg.model.turbine.rated_rotor_speed_rpm,
        );
        for ext in ["png", "svg"] {
            fig.write(&d.file(&format!("campbell.{ext}")))?;
        }
        d.finish()?;
    }
    if json {
        outln!(
            "{}",
            serde_json::json!({"rpm_range": [range.start, range.end], "frequencies_hz": a.frequencies_hz,
            "orders": lines, "crossings": cr, "rated_rpm": rated, "near_coincidences_at_rated": near})
        );
        return Ok(());
    }
    outln!(
        "natural frequencies (Hz, independent of speed: no gyroscopic terms): {:?}",
        a.frequencies_hz
            .iter()
            .map(|f| (f * 100.0).round() / 100.0)
            .collect::<Vec<_>>()
    );
    outln!(
        "{:>6} {:>10} {:>10} {:>9}",
        "mode",
        "f (Hz)",
        "order",
        "rpm"
    );
    for x in &cr {
        outln!(
            "{:>6} {:>10.2} {:>10} {:>9.3}",
            x.mode,
            x.frequency_hz,
            x.order,
            x.rpm
        );
    }
    outln!("mesh harmonics within 2 % of a mode at the rated {rated} rpm:");
    for x in &near {
        outln!(
            "  mode {:>3} {:>9.2} Hz  {:<10} {:>9.2} Hz  gap {:+.2} %",
            x.mode,
            x.frequency_hz,
            x.harmonic,
            x.harmonic_hz,
            100.0 * x.gap
        );
    }
    Ok(())
}

/// The Campbell figure: modes as labelled horizontal lines, orders as
/// labelled rays, crossings as markers, the rated speed marked.
fn campbell_figure(
    modes_hz: &[f64],
    lines: &[drivetrain::studies::OrderLine],
    crossings: &[drivetrain::studies::Crossing],
    range: &RpmRange,
    rated_rpm: f64,
) -> fe_core::plot::LinePlot {
    use fe_core::plot::{CampbellCrossing, CampbellOrder, Mark, campbell_plot};
    let orders: Vec<CampbellOrder> = lines
        .iter()
        .map(|l| CampbellOrder {
            name: l.name.clone(),
            hz_per_rpm: l.slope_hz_per_rpm,
        })
        .collect();
    let marks: Vec<CampbellCrossing> = crossings
        .iter()
        .map(|c| CampbellCrossing {
            rpm: c.rpm,
            frequency_hz: c.frequency_hz,
            response: None,
        })
        .collect();
    let f_max = modes_hz.last().copied().unwrap_or(100.0) * 1.1;
    campbell_plot(
        "Campbell diagram (reduced model)",
        modes_hz,
        &orders,
        &marks,
        (range.start, range.end),
        None,
        f_max,
    )
    .mark(Mark::VLine {
        x: rated_rpm,
        label: format!("rated {rated_rpm} rpm"),
    })
}

fn excitations_cmd(
    config: Option<&Path>,
    duration: f64,
    skip: f64,
    out: Option<&Path>,
    json: bool,
    force: bool,
) -> Result<()> {
    use drivetrain::studies::run_source;
    let cfg = LoadedConfig::load(config)?;
    let mut o = SimOptions::from_config(&cfg.model, ExcitationSet::ALL);
    o.duration_s = duration;
    o.skip_s = skip;
    o.validate_with(&gearbox(&cfg.model)?)?;
    let size = ModelSize::of(&cfg)?;
    let one = Estimate::simulate(&size, &cfg.model, ModelKind::Reduced, &o);
    let build = Estimate::build(&size, &cfg.model, ModelKind::Reduced);
    let threads = drivetrain::limits::jobs(None, ExcitationSet::NAMES.len() + 1);
    Estimate::parallel(&one, &build, ExcitationSet::NAMES.len() + 1, threads).check()?;
    let dir = match out {
        Some(p) => Some(OutputDir::create(p, spec("--out", "excitations", force))?),
        None => None,
    };
    let dt = build_drivetrain(&cfg)?;
    let model = linear_model(&dt, ModelKind::Reduced)?;
    let mut sources: Vec<(String, ExcitationSet)> = ExcitationSet::NAMES
        .iter()
        .map(|n| Ok((n.to_string(), ExcitationSet::parse(n)?)))
        .collect::<Result<_>>()?;
    sources.push(("all".into(), ExcitationSet::ALL));
    use rayon::prelude::*;
    let results: Vec<_> = sources
        .par_iter()
        .map(|(n, s)| run_source(&dt, &model, &o, n, *s))
        .collect::<std::result::Result<Vec<_>, _>>()?;
    let mut ranking: Vec<(String, f64)> = results
        .iter()
        .filter(|(r, _)| r.source != "all")
        .map(|(r, _)| (r.source.clone(), r.gear4_theta_z_rad))
        .collect();
    ranking.sort_by(|a, b| b.1.total_cmp(&a.1));
    let mut amps = serde_json::Map::new();
    for (r, _) in &results {
        amps.insert(r.source.clone(), serde_json::json!(r.gear4_theta_z_rad));
    }
    let heave = results
        .iter()
        .find(|(r, _)| r.source == "heave")
        .map(|(r, _)| r);
    let summary = serde_json::json!({
        "amplitudes_rad": amps,
        "ranking": ranking.iter().map(|r| r.0.clone()).collect::<Vec<_>>(),
        "rpm": o.rpm, "duration_s": o.duration_s, "skipped_transient_s": o.skip_s,
        "sources": results.iter().map(|(r, _)| r).collect::<Vec<_>>(),
        "heave_absolute_amplitudes": heave.map(|h| h.absolute_amplitudes.clone()),
    });
    if let Some(d) = dir {
        for (r, run) in &results {
            let sp = drivetrain::output::channel_spectrum(run, &run.reference_channel, o.skip_s)?;
            let label = format!(" under {}", r.source);
            drivetrain::output::plot_reference(
                &d,
                &format!("{}_", r.source),
                &label,
                run,
                &sp,
                20.0,
            )?;
        }
        fe_core::output::write_atomic(
            &d.file("excitations.json"),
            serde_json::to_string_pretty(&summary)?.as_bytes(),
        )?;
        d.finish()?;
    }
    if json {
        outln!("{summary}");
        return Ok(());
    }
    outln!(
        "gear 4 θz amplitude at {} rpm ({} s, first {} s skipped):",
        o.rpm,
        o.duration_s,
        o.skip_s
    );
    for (i, (n, a)) in ranking.iter().enumerate() {
        outln!("{:>3}. {:<6} {:.4e} rad", i + 1, n, a);
    }
    if let Some((r, _)) = results.iter().find(|(r, _)| r.source == "all") {
        outln!("     all    {:.4e} rad", r.gear4_theta_z_rad);
    }
    Ok(())
}
