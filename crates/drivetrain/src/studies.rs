//! The paper's studies as library functions: speed sweeps (Fig. 8), the
//! critical-speed (Campbell) map (Fig. 9) and the effect and ranking of
//! each excitation source (Tables 4 and 5, Figs. 12–17).
//!
//! # Sweeps
//! One simulation of the reduced model per rotor speed; speeds run in
//! parallel (rayon, `jobs` threads; each run is sequential). Every speed's
//! result is written atomically to `DIR/speeds/rpm_<rpm>.json` as soon as
//! it finishes, and a speed whose file exists is not recomputed, so an
//! interrupted sweep resumes where it stopped. `shard = (i, n)` takes every
//! n-th speed starting at the i-th (cluster job arrays); [`collect`] joins
//! the files of several shard folders.
//!
//! # Campbell map
//! The model has no speed-dependent terms (no gyroscopic or centripetal
//! stiffening, paper §2.3), so its natural frequencies do not change with
//! speed and no mode tracking is needed: the map is the set of horizontal
//! mode lines against the mesh-frequency order lines, and a crossing speed
//! is `rpm = f_k / (order slope)`.
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::error::DrivetrainError;
use crate::fingerprint::RunKey;
use crate::model::{Drivetrain, LinearModel};
use crate::simulate::{ExcitationSet, SimOptions, SimResult, platform_motion, simulate};

type Res<T> = Result<T, DrivetrainError>;

/// A closed range of rotor speeds `start:end:step` (rpm).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct RpmRange {
    /// First speed (rpm).
    pub start: f64,
    /// Last speed (rpm), included when on the grid.
    pub end: f64,
    /// Step (rpm).
    pub step: f64,
}

impl RpmRange {
    /// Parse `start:end:step` or `start:end` (step `default_step`).
    pub fn parse(s: &str, default_step: f64) -> Res<Self> {
        let parts: Vec<&str> = s.split(':').collect();
        let num = |p: &str| -> Res<f64> {
            p.trim()
                .parse::<f64>()
                .map_err(|_| DrivetrainError::Config(format!("--rpm {s}: `{p}` is not a number")))
        };
        let (start, end, step) = match parts.as_slice() {
            [a, b] => (num(a)?, num(b)?, default_step),
            [a, b, c] => (num(a)?, num(b)?, num(c)?),
            _ => {
                return Err(DrivetrainError::Config(format!(
                    "--rpm {s}: expected start:end:step (rpm)"
                )));
            }
        };
        for (name, v) in [("start", start), ("end", end), ("step", step)] {
            if !v.is_finite() {
                return Err(DrivetrainError::Config(format!(
                    "--rpm {s}: {name} = {} is not a finite number",
                    crate::checks::short(v)
                )));
            }
        }
        if !(start > 0.0 && end >= start && step > 0.0) {
            return Err(DrivetrainError::Config(format!(
                "--rpm {s}: need 0 < start ≤ end and step > 0"
            )));
        }
        if (end - start) / step > 1e6 {
            return Err(DrivetrainError::Config(format!(
                "--rpm {s}: more than a million speeds"
            )));
        }
        Ok(RpmRange { start, end, step })
    }

    /// The speeds of the range (rounded to 1e-9 rpm).
    pub fn speeds(&self) -> Vec<f64> {
        let n = ((self.end - self.start) / self.step + 1e-9).floor() as usize;
        (0..=n)
            .map(|i| ((self.start + i as f64 * self.step) * 1e9).round() / 1e9)
            .collect()
    }
}

/// The result of one speed of a sweep.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SpeedResult {
    /// Rotor speed (rpm).
    pub rpm: f64,
    /// Amplitude (half the peak-to-peak after the transient) of every
    /// channel (m, rad, N).
    pub amplitudes: BTreeMap<String, f64>,
    /// Mean of every channel.
    pub means: BTreeMap<String, f64>,
    /// Mesh frequency of every stage at this speed (Hz).
    pub mesh_frequencies_hz: Vec<f64>,
    /// Output name of every stage's mesh frequency (`f_e12`, `f_stage2`, …).
    #[serde(default)]
    pub mesh_frequency_names: Vec<String>,
    /// The reference channel (θz of the gear on the generator's shaft).
    #[serde(default)]
    pub reference_channel: String,
    /// The lowest natural frequencies of the simulated model (Hz; up to
    /// [`SWEEP_MODES`]), for the crossings that explain the sweep's peaks.
    #[serde(default)]
    pub natural_frequencies_hz: Vec<f64>,
    /// Excitations used.
    pub excitation: String,
    /// Simulated time and skipped transient (s).
    pub duration_s: f64,
    /// Skipped start-up transient (s).
    pub skip_s: f64,
    /// Time step (s).
    pub dt_s: f64,
    /// What produced the result besides the speed.
    pub key: RunKey,
    /// The fingerprint of `key` ([`RunKey::fingerprint`]).
    pub fingerprint: String,
}

/// File name of a speed's result: the shortest decimal that reads back as
/// the same `f64`, so distinct speeds never share a file.
pub fn speed_file(rpm: f64) -> String {
    format!("rpm_{rpm}.json")
}

/// Amplitudes and means of a run after `skip_s`.
fn amplitudes(r: &SimResult, skip_s: f64) -> Res<(BTreeMap<String, f64>, BTreeMap<String, f64>)> {
    let k0 = r.first_after(skip_s);
    let mut a = BTreeMap::new();
    let mut m = BTreeMap::new();
    for (name, x) in r.names.iter().zip(&r.channels) {
        let y = x.get(k0..).filter(|y| !y.is_empty()).ok_or_else(|| {
            DrivetrainError::Model(format!("channel {name}: nothing left after the transient"))
        })?;
        let (lo, hi) = y
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &v| {
                (l.min(v), h.max(v))
            });
        a.insert(name.clone(), 0.5 * (hi - lo));
        m.insert(name.clone(), y.iter().sum::<f64>() / y.len() as f64);
    }
    Ok((a, m))
}

/// Check the run options at every speed of a sweep (time step against the
/// mesh frequencies, …) before anything is computed, the fastest speed
/// first (so that a suggested time step holds for the whole sweep).
pub fn check_speeds(
    gb: &crate::topology::Gearbox,
    template: &SimOptions,
    speeds: &[f64],
) -> Res<()> {
    let mut sorted = speeds.to_vec();
    sorted.sort_by(|a, b| b.total_cmp(a));
    for rpm in sorted {
        let mut o = template.clone();
        o.rpm = rpm;
        o.validate_with(gb)?;
    }
    Ok(())
}

/// Check `I/N` of `--shard`: `N ≥ 1`, `I < N`.
pub fn check_shard(shard: (usize, usize)) -> Res<()> {
    let (si, sn) = shard;
    if sn == 0 || si >= sn {
        return Err(DrivetrainError::Config(format!(
            "--shard {si}/{sn}: need 0 ≤ I < N"
        )));
    }
    Ok(())
}

/// Sort the existing results of `owned` speeds in `sdir`: those matching
/// `fingerprint` are finished; the others are refused (naming the fields
/// that differ), or with `force` removed and recomputed. Returns
/// (finished, to compute).
fn sort_existing(
    sdir: &Path,
    owned: &[f64],
    key: &RunKey,
    fingerprint: &str,
    force: bool,
) -> Res<(Vec<f64>, Vec<f64>)> {
    let (mut done, mut todo) = (Vec::new(), Vec::new());
    for &rpm in owned {
        let p = sdir.join(speed_file(rpm));
        if !p.exists() {
            todo.push(rpm);
            continue;
        }
        match read_speed(&p) {
            Some(r) if r.fingerprint == fingerprint => done.push(rpm),
            _ if force => {
                std::fs::remove_file(&p).map_err(|e| io_err(&p, e))?;
                todo.push(rpm);
            }
            other => {
                let why = match other {
                    Some(r) => key.differences(&r.key).join("; "),
                    None => "it is not a speed result of this version".into(),
                };
                return Err(DrivetrainError::Config(format!(
                    "{}: a result of a different run ({why}); use another --out, or --force to \
                     recompute it",
                    p.display()
                )));
            }
        }
    }
    Ok((done, todo))
}

fn io_err(p: &Path, e: std::io::Error) -> DrivetrainError {
    DrivetrainError::Config(format!("{}: {e}", p.display()))
}

/// What a resumable batch (a sweep's speeds, a lifetime set's cases) did,
/// items named by `K`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BatchReport<K> {
    /// Items this shard owns.
    pub owned: usize,
    /// Items computed now.
    pub computed: Vec<K>,
    /// Items found finished and skipped.
    pub skipped: Vec<K>,
    /// Wall time (s).
    pub seconds: f64,
}

/// What a sweep did (speeds in rpm).
pub type SweepReport = BatchReport<f64>;

/// Compute `todo` on `jobs` threads, each item by `one` (which writes its
/// own result file and returns its name), reporting the finished fraction
/// after each; the first error ends the batch.
pub fn compute_parallel<T: Sync, K: Send>(
    todo: &[T],
    jobs: usize,
    one: &(dyn Fn(&T) -> Res<K> + Sync),
    progress: &(dyn Fn(f64) + Sync),
) -> Res<Vec<K>> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs.clamp(1, todo.len().max(1)))
        .build()
        .map_err(|e| DrivetrainError::Model(format!("thread pool: {e}")))?;
    let done = std::sync::atomic::AtomicUsize::new(0);
    let n_todo = todo.len().max(1);
    let results: Vec<Res<K>> = pool.install(|| {
        todo.par_iter()
            .map(|item| {
                let k = one(item)?;
                let n = done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
                progress(n as f64 / n_todo as f64);
                Ok(k)
            })
            .collect()
    });
    results.into_iter().collect()
}

/// Natural frequencies stored with a sweep's speeds (the modes whose
/// crossings with the mesh orders mark its plots).
pub const SWEEP_MODES: usize = 12;

/// Run (or resume) a sweep into `dir/speeds/`: speeds whose result file
/// carries the same fingerprint are skipped, others refused (or with
/// `force` recomputed). `key` is [`RunKey::new`] of the run.
#[allow(clippy::too_many_arguments)]
pub fn sweep(
    dt: &Drivetrain,
    model: &LinearModel,
    template: &SimOptions,
    key: &RunKey,
    speeds: &[f64],
    dir: &Path,
    jobs: usize,
    shard: (usize, usize),
    force: bool,
    progress: &(dyn Fn(f64) + Sync),
) -> Res<SweepReport> {
    check_shard(shard)?;
    let (si, sn) = shard;
    check_speeds(&dt.gearbox, template, speeds)?;
    let fingerprint = key.fingerprint()?;
    let sdir = dir.join("speeds");
    std::fs::create_dir_all(&sdir).map_err(|e| io_err(&sdir, e))?;
    // temporary files left by interrupted runs (of processes now gone)
    fe_core::output::remove_stale_temps(&sdir);
    let owned: Vec<f64> = speeds
        .iter()
        .enumerate()
        .filter(|(i, _)| i % sn == si)
        .map(|(_, s)| *s)
        .collect();
    let t0 = std::time::Instant::now();
    let (skipped, todo) = sort_existing(&sdir, &owned, key, &fingerprint, force)?;
    let modes = if todo.is_empty() {
        Vec::new()
    } else {
        crate::modal::modal(model, SWEEP_MODES.min(model.k.nrows()))?.frequencies_hz
    };
    let one = |&rpm: &f64| -> Res<f64> {
        let mut res = run_speed(dt, model, template, key, &fingerprint, rpm)?;
        res.natural_frequencies_hz.clone_from(&modes);
        let text = serde_json::to_string_pretty(&res)
            .map_err(|e| DrivetrainError::Model(e.to_string()))?;
        fe_core::output::write_atomic(&sdir.join(speed_file(rpm)), text.as_bytes())?;
        Ok(rpm)
    };
    let computed = compute_parallel(&todo, jobs, &one, progress)?;
    Ok(SweepReport {
        owned: owned.len(),
        computed,
        skipped,
        seconds: t0.elapsed().as_secs_f64(),
    })
}

/// One speed of a sweep.
fn run_speed(
    dt: &Drivetrain,
    model: &LinearModel,
    template: &SimOptions,
    key: &RunKey,
    fingerprint: &str,
    rpm: f64,
) -> Res<SpeedResult> {
    let mut o = template.clone();
    o.rpm = rpm;
    let r = simulate(dt, model, &o, &mut |_| {})?;
    let (amplitudes, means) = amplitudes(&r, o.skip_s)?;
    let mf = dt.gearbox.mesh_frequencies_hz(rpm);
    Ok(SpeedResult {
        rpm,
        amplitudes,
        means,
        mesh_frequencies_hz: mf,
        mesh_frequency_names: dt.mesh_frequency_names(),
        reference_channel: dt.reference_channel(),
        natural_frequencies_hz: Vec::new(),
        excitation: o.excitation.label(),
        duration_s: o.duration_s,
        skip_s: o.skip_s,
        dt_s: o.dt_s,
        key: key.clone(),
        fingerprint: fingerprint.to_string(),
    })
}

/// Whether `p` names a finished speed result (`rpm_<rpm>.json`; the
/// temporary files of an interrupted atomic write are not).
fn is_speed_file(p: &Path) -> bool {
    p.file_name()
        .and_then(|n| n.to_str())
        .is_some_and(|n| n.starts_with("rpm_") && n.ends_with(".json"))
}

fn read_speed(p: &Path) -> Option<SpeedResult> {
    let text = fe_core::input::read_text_bounded(p).ok()?;
    serde_json::from_str(&text).ok()
}

/// Join the speed results of one or more sweep folders (shards), sorted by
/// speed. Every result must carry the same fingerprint (else the message
/// names the fields that differ); the same speed in two folders must carry
/// the same result. Returns the results and the files read.
pub fn collect(dirs: &[PathBuf]) -> Res<Vec<SpeedResult>> {
    let mut all: BTreeMap<u64, SpeedResult> = BTreeMap::new();
    let mut first: Option<(PathBuf, RunKey, String)> = None;
    for d in dirs {
        let sdir = d.join("speeds");
        let rd = std::fs::read_dir(&sdir).map_err(|e| {
            DrivetrainError::Config(format!("{}: not a sweep folder ({e})", d.display()))
        })?;
        for e in rd.flatten() {
            let p = e.path();
            if !is_speed_file(&p) {
                continue;
            }
            let r = read_speed(&p).ok_or_else(|| {
                DrivetrainError::Config(format!(
                    "{}: not a speed result of this version",
                    p.display()
                ))
            })?;
            match &first {
                None => first = Some((p.clone(), r.key.clone(), r.fingerprint.clone())),
                Some((p0, k0, f0)) if *f0 != r.fingerprint => {
                    return Err(DrivetrainError::Config(format!(
                        "{} and {} are results of different runs ({}); merge only shards of one sweep",
                        p0.display(),
                        p.display(),
                        k0.differences(&r.key).join("; ")
                    )));
                }
                Some(_) => {}
            }
            let key = r.rpm.to_bits();
            if let Some(old) = all.get(&key) {
                if old != &r {
                    return Err(DrivetrainError::Config(format!(
                        "{}: {} rpm differs from the same speed in another folder",
                        p.display(),
                        r.rpm
                    )));
                }
            }
            all.insert(key, r);
        }
    }
    Ok(all.into_values().collect())
}

/// The speed result files in `dir/speeds` (relative paths `speeds/…`),
/// the tool's own files there.
pub fn speed_files(dir: &Path) -> Vec<String> {
    let Ok(rd) = std::fs::read_dir(dir.join("speeds")) else {
        return Vec::new();
    };
    rd.flatten()
        .map(|e| e.path())
        .filter(|p| is_speed_file(p) && read_speed(p).is_some())
        .filter_map(|p| {
            p.file_name()
                .map(|n| format!("speeds/{}", n.to_string_lossy()))
        })
        .collect()
}

/// Write `sweep.csv` (rpm, mesh frequencies, every channel's amplitude),
/// the amplitude-against-speed plots of gear 4 and the sun in x, y and θz
/// (the paper's Fig. 8) with the crossing speeds that explain their peaks
/// marked, and `sweep_peaks.csv` (those peaks and crossings) into `dir`.
pub fn write_sweep(dir: &Path, results: &[SpeedResult]) -> Res<()> {
    let Some(first) = results.first() else {
        return Err(DrivetrainError::Config("no speed results to write".into()));
    };
    let mesh_names = &first.mesh_frequency_names;
    let names: Vec<&String> = first.amplitudes.keys().collect();
    let mut s = String::from("rpm");
    for n in mesh_names {
        s.push_str(&format!(",{n}_hz"));
    }
    for n in &names {
        s.push(',');
        s.push_str(n);
    }
    s.push('\n');
    for r in results {
        s.push_str(&format!("{}", r.rpm));
        for k in 0..mesh_names.len() {
            let f = r.mesh_frequencies_hz.get(k).copied().unwrap_or(f64::NAN);
            s.push_str(&format!(",{f}"));
        }
        for n in &names {
            s.push_str(&format!(
                ",{:e}",
                r.amplitudes.get(*n).copied().unwrap_or(f64::NAN)
            ));
        }
        s.push('\n');
    }
    fe_core::output::write_atomic(&dir.join("sweep.csv"), s.as_bytes())?;
    let reference = first
        .reference_channel
        .strip_suffix(".theta_z")
        .unwrap_or("gear4")
        .to_string();
    let mut nodes = vec![reference];
    if first.amplitudes.contains_key("sun.theta_z") {
        nodes.push("sun".into());
    }
    let crossings = sweep_crossings(results);
    let mut explained = Vec::new();
    for node in &nodes {
        let label = node;
        for (d, unit) in [("x", "m"), ("y", "m"), ("theta_z", "rad")] {
            let ch = format!("{node}.{d}");
            let pts: Vec<(f64, f64)> = results
                .iter()
                .filter_map(|r| r.amplitudes.get(&ch).map(|a| (r.rpm, *a)))
                .collect();
            let peaks = explain_peaks(&ch, &pts, &crossings);
            let mut plot = fe_core::plot::LinePlot::new(
                &format!("{label} {d} amplitude against rotor speed"),
                "rotor speed (rpm)",
                &format!("amplitude ({unit})"),
            )
            .series(&ch, pts)
            .log_y(true);
            let mut marked: Vec<&Crossing> = Vec::new();
            for c in peaks.iter().filter_map(|p| p.crossing.as_ref()) {
                if !marked.contains(&c) {
                    marked.push(c);
                    plot = plot.mark(fe_core::plot::Mark::VLine {
                        x: c.rpm,
                        label: format!("mode {} × {}", c.mode, c.order),
                    });
                }
            }
            for ext in ["png", "svg"] {
                plot.write(&dir.join(format!("sweep_{node}_{d}.{ext}")))?;
            }
            explained.extend(peaks);
        }
    }
    write_peaks(dir, &explained)
}

/// `sweep_peaks.csv`: every plotted curve's largest peaks and the crossing
/// (mode, frequency, order, speed) that explains each, blank where none does.
fn write_peaks(dir: &Path, peaks: &[ExplainedPeak]) -> Res<()> {
    let mut s = String::from("channel,peak_rpm,amplitude,mode,frequency_hz,order,crossing_rpm\n");
    for p in peaks {
        s.push_str(&format!("{},{},{:e}", p.channel, p.rpm, p.amplitude));
        match &p.crossing {
            Some(c) => s.push_str(&format!(
                ",{},{},{},{}\n",
                c.mode, c.frequency_hz, c.order, c.rpm
            )),
            None => s.push_str(",,,,\n"),
        }
    }
    fe_core::output::write_atomic(&dir.join("sweep_peaks.csv"), s.as_bytes())?;
    Ok(())
}

/// A mesh-frequency order line: frequency `slope_hz_per_rpm · rpm`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct OrderLine {
    /// Name (`f_e12`, `2 f_e12`, `3P`, …).
    pub name: String,
    /// Slope (Hz per rpm).
    pub slope_hz_per_rpm: f64,
}

/// A crossing of a natural frequency with an order line.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Crossing {
    /// Mode (1-based).
    pub mode: usize,
    /// Natural frequency (Hz).
    pub frequency_hz: f64,
    /// Order line.
    pub order: String,
    /// Rotor speed of the crossing (rpm).
    pub rpm: f64,
}

/// The order lines of the paper's Fig. 9: rotor harmonics 1P, 3P, the
/// planetary mesh frequency and the two parallel-stage mesh frequencies
/// with their 2nd and 3rd harmonics.
pub fn order_lines(dt: &Drivetrain) -> Res<Vec<OrderLine>> {
    let f = dt.gearbox.mesh_frequencies_hz(1.0);
    Ok(order_lines_of(&dt.mesh_frequency_names(), &f))
}

/// [`order_lines`] from the stages' mesh-frequency names and their mesh
/// frequencies per rotor rpm (Hz/rpm).
pub fn order_lines_of(names: &[String], hz_per_rpm: &[f64]) -> Vec<OrderLine> {
    let mut v = vec![
        OrderLine {
            name: "1P".into(),
            slope_hz_per_rpm: 1.0 / 60.0,
        },
        OrderLine {
            name: "3P".into(),
            slope_hz_per_rpm: 3.0 / 60.0,
        },
    ];
    for (name, &s) in names.iter().zip(hz_per_rpm) {
        for h in 1..=3 {
            let n = if h == 1 {
                name.to_string()
            } else {
                format!("{h} {name}")
            };
            v.push(OrderLine {
                name: n,
                slope_hz_per_rpm: h as f64 * s,
            });
        }
    }
    v
}

/// A peak of a sweep curve and the crossing (mode × mesh order) nearest to
/// it, when one lies within [`explained_by`]'s window.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ExplainedPeak {
    /// Channel.
    pub channel: String,
    /// Rotor speed of the peak (rpm).
    pub rpm: f64,
    /// Its amplitude (channel units).
    pub amplitude: f64,
    /// The crossing, if one explains the peak.
    pub crossing: Option<Crossing>,
}

/// The crossing nearest to a peak at `rpm` among `crossings`, if it is
/// within one sweep step `step` (rpm) or 1 % of the speed, whichever is
/// larger: a resonance peak sits on the sweep's grid point nearest to its
/// crossing (half a step), moved by the damped frequency shift (well under
/// 1 % at the few per cent of critical damping of a drive train). A wider
/// window would "explain" chance peaks: with twelve modes and nine orders
/// the crossings are about 0.5 rpm apart.
pub fn explained_by(rpm: f64, step: f64, crossings: &[Crossing]) -> Option<&Crossing> {
    let window = step.max(0.01 * rpm);
    crossings
        .iter()
        .filter(|c| (c.rpm - rpm).abs() <= window)
        .min_by(|a, b| (a.rpm - rpm).abs().total_cmp(&(b.rpm - rpm).abs()))
}

/// The crossings of a sweep's stored natural frequencies with its mesh
/// orders inside its speed range (empty for results without frequencies).
fn sweep_crossings(results: &[SpeedResult]) -> Vec<Crossing> {
    let (Some(first), Some(last)) = (results.first(), results.last()) else {
        return Vec::new();
    };
    let per_rpm: Vec<f64> = first
        .mesh_frequencies_hz
        .iter()
        .map(|f| f / first.rpm)
        .collect();
    let lines = order_lines_of(&first.mesh_frequency_names, &per_rpm);
    let lines: Vec<OrderLine> = lines
        .into_iter()
        .filter(|l| !l.name.ends_with('P'))
        .collect();
    crossings(&first.natural_frequencies_hz, &lines, first.rpm, last.rpm)
}

/// The five largest peaks of `pts` (rpm, amplitude) of `channel` with the
/// crossings that explain them.
fn explain_peaks(channel: &str, pts: &[(f64, f64)], crossings: &[Crossing]) -> Vec<ExplainedPeak> {
    let step = pts
        .windows(2)
        .map(|w| w[1].0 - w[0].0)
        .fold(f64::INFINITY, f64::min);
    peaks(pts)
        .into_iter()
        .take(5)
        .map(|(rpm, amplitude)| ExplainedPeak {
            channel: channel.into(),
            rpm,
            amplitude,
            crossing: explained_by(rpm, step, crossings).cloned(),
        })
        .collect()
}

/// A mesh harmonic close to a natural frequency at one speed.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct NearCoincidence {
    /// Mode number (1-based).
    pub mode: usize,
    /// Its natural frequency (Hz).
    pub frequency_hz: f64,
    /// The harmonic (`3 f_p`, `2 f_e12`, …).
    pub harmonic: String,
    /// The harmonic's frequency at the speed (Hz).
    pub harmonic_hz: f64,
    /// `(harmonic − mode)/mode` (–).
    pub gap: f64,
}

/// Harmonics 1–`h_max` of every stage's mesh frequency at `rpm` that lie
/// within `tol` (relative) of one of `frequencies`: responses there depend
/// on the damping more than anywhere else (docs/theory/drivetrain.md §8).
pub fn near_coincidences(
    dt: &Drivetrain,
    frequencies: &[f64],
    rpm: f64,
    h_max: usize,
    tol: f64,
) -> Vec<NearCoincidence> {
    let f = dt.gearbox.mesh_frequencies_hz(rpm);
    let names = dt.mesh_frequency_names();
    let mut out = Vec::new();
    for (name, &fm) in names.iter().zip(&f) {
        for h in 1..=h_max {
            let fh = h as f64 * fm;
            for (k, &fk) in frequencies.iter().enumerate() {
                let gap = (fh - fk) / fk;
                if fk > 0.0 && gap.abs() <= tol {
                    let harmonic = if h == 1 {
                        name.clone()
                    } else {
                        format!("{h} {name}")
                    };
                    out.push(NearCoincidence {
                        mode: k + 1,
                        frequency_hz: fk,
                        harmonic,
                        harmonic_hz: fh,
                        gap,
                    });
                }
            }
        }
    }
    out.sort_by(|a, b| a.gap.abs().total_cmp(&b.gap.abs()));
    out
}

/// Crossings of `frequencies` with `lines` inside `[lo, hi]` rpm.
pub fn crossings(frequencies: &[f64], lines: &[OrderLine], lo: f64, hi: f64) -> Vec<Crossing> {
    let mut out = Vec::new();
    for (k, &f) in frequencies.iter().enumerate() {
        for l in lines {
            let rpm = f / l.slope_hz_per_rpm;
            if rpm >= lo - 1e-9 && rpm <= hi + 1e-9 {
                out.push(Crossing {
                    mode: k + 1,
                    frequency_hz: f,
                    order: l.name.clone(),
                    rpm,
                });
            }
        }
    }
    out.sort_by(|a, b| a.rpm.total_cmp(&b.rpm));
    out
}

/// Local maxima of `y(x)` whose value exceeds both neighbours, largest
/// first, as `(x, y)`.
pub fn peaks(points: &[(f64, f64)]) -> Vec<(f64, f64)> {
    let mut p: Vec<(f64, f64)> = points
        .windows(3)
        .filter(|w| w[1].1 > w[0].1 && w[1].1 > w[2].1)
        .map(|w| w[1])
        .collect();
    p.sort_by(|a, b| b.1.total_cmp(&a.1));
    p
}

/// One source's result in the excitation study.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SourceResult {
    /// Source name (`tvms`, …, `all`).
    pub source: String,
    /// Gear 4 θz amplitude (rad).
    pub gear4_theta_z_rad: f64,
    /// Largest spectral lines of gear 4 θz (Hz, rad).
    pub lines: Vec<fe_core::signal::SpectralLine>,
    /// Amplitude of every gear channel (relative to the nacelle).
    pub amplitudes: BTreeMap<String, f64>,
    /// Absolute amplitudes (relative motion plus the rigid platform motion
    /// of the node) of every gear channel.
    pub absolute_amplitudes: BTreeMap<String, f64>,
}

/// Run one source (or a set) at the template's speed and summarize it.
pub fn run_source(
    dt: &Drivetrain,
    model: &LinearModel,
    template: &SimOptions,
    name: &str,
    set: ExcitationSet,
) -> Res<(SourceResult, SimResult)> {
    let mut o = template.clone();
    o.excitation = set;
    let r = simulate(dt, model, &o, &mut |_| {})?;
    let (amps, _) = amplitudes(&r, o.skip_s)?;
    let s = fe_core::signal::summarize(
        r.channel(&r.reference_channel).unwrap_or(&[]),
        r.dt_out,
        o.skip_s,
        8,
        0.02,
    )
    .map_err(|e| DrivetrainError::Model(format!("{}: {e}", r.reference_channel)))?;
    // absolute motion: add the rigid platform motion of each gear node
    let motion = platform_motion(&dt.config, &set);
    let reference = dt.platform_reference();
    let mut abs = BTreeMap::new();
    let k0 = r.first_after(o.skip_s);
    for (ci, name) in r.names.iter().enumerate() {
        let Some((node_name, dof)) = name.rsplit_once('.') else {
            continue;
        };
        let Some(node) = dt.node(node_name) else {
            continue;
        };
        let Some(d) = crate::model::DOF_NAMES.iter().position(|n| *n == dof) else {
            continue;
        };
        let x = dt.positions[node];
        let rho = [
            x[0] - reference[0],
            x[1] - reference[1],
            x[2] - reference[2],
        ];
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for (k, t) in r.times.iter().enumerate().skip(k0) {
            let g = motion
                .state(*t)
                .map_err(|e| DrivetrainError::Model(format!("platform: {e}")))?
                .displacement;
            let rigid: f64 = platform::rigid_influence_row(rho, d)
                .iter()
                .zip(&g)
                .map(|(a, b)| a * b)
                .sum();
            let v = r.channels[ci][k] + rigid;
            lo = lo.min(v);
            hi = hi.max(v);
        }
        abs.insert(name.clone(), 0.5 * (hi - lo));
    }
    Ok((
        SourceResult {
            source: name.to_string(),
            gear4_theta_z_rad: s.amplitude,
            lines: s.lines,
            amplitudes: amps,
            absolute_amplitudes: abs,
        },
        r,
    ))
}
