//! Post-processing and output of a simulation: channel summaries (mean,
//! amplitude after the start-up transient, largest spectral lines), the
//! time-series and spectrum CSV files, and the plots of gear 4 θz.
//!
//! Output folders follow the policy of [`fe_core::output`]: written into a
//! temporary sibling folder, moved into place at the end ([`OutputDir`]),
//! never replacing files the tool did not write.
use std::path::{Path, PathBuf};

use fe_core::signal::{ChannelSummary, Spectrum, Window, amplitude_spectrum, largest_lines};
use serde::Serialize;

use crate::error::DrivetrainError;
use crate::simulate::SimResult;

type Res<T> = Result<T, DrivetrainError>;

/// Number of spectral lines kept per channel in summaries.
pub const LINES_PER_CHANNEL: usize = 5;
/// Minimum separation of reported lines (Hz).
pub const LINE_SEPARATION_HZ: f64 = 0.5;

/// The summary of one channel.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Channel {
    /// Channel name.
    pub name: String,
    /// Statistics and lines.
    #[serde(flatten)]
    pub summary: ChannelSummary,
}

/// Summaries of every channel of a run, skipping `skip_s` seconds, and the
/// Hann spectrum of each channel (mean removed) they were taken from: one
/// FFT per channel (the lines are those of [`fe_core::signal::summarize`]).
pub fn summaries(r: &SimResult, skip_s: f64) -> Res<(Vec<Channel>, Vec<Spectrum>)> {
    let k0 = r.first_after(skip_s);
    let mut out = Vec::with_capacity(r.names.len());
    let mut spectra = Vec::with_capacity(r.names.len());
    for (name, x) in r.names.iter().zip(&r.channels) {
        let y = x.get(k0..).unwrap_or(&[]);
        if y.len() < 4 {
            return Err(DrivetrainError::Model(format!(
                "channel {name}: fewer than 4 samples after the {skip_s} s transient"
            )));
        }
        let sp = channel_spectrum(r, name, skip_s)?;
        let n = y.len() as f64;
        let mean = y.iter().sum::<f64>() / n;
        let (min, max) = y
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
                (a.min(v), b.max(v))
            });
        let rms = (y.iter().map(|v| (v - mean) * (v - mean)).sum::<f64>() / n).sqrt();
        let summary = ChannelSummary {
            mean,
            amplitude: 0.5 * (max - min),
            rms,
            min,
            max,
            skipped_s: k0 as f64 * r.dt_out,
            samples: y.len(),
            lines: largest_lines(&sp, LINES_PER_CHANNEL, LINE_SEPARATION_HZ),
        };
        out.push(Channel {
            name: name.clone(),
            summary,
        });
        spectra.push(sp);
    }
    Ok((out, spectra))
}

/// At most `n` points of `pts`, keeping the largest |y| of each bucket
/// (spectral lines stay visible in plots of long records).
pub fn decimate_peaks(pts: &[(f64, f64)], n: usize) -> Vec<(f64, f64)> {
    if pts.len() <= n || n == 0 {
        return pts.to_vec();
    }
    let b = pts.len().div_ceil(n);
    pts.chunks(b)
        .filter_map(|c| {
            c.iter()
                .copied()
                .max_by(|a, b| a.1.abs().total_cmp(&b.1.abs()))
        })
        .collect()
}

/// Hann amplitude spectrum of a channel after `skip_s` (mean removed).
pub fn channel_spectrum(r: &SimResult, name: &str, skip_s: f64) -> Res<Spectrum> {
    let x = r
        .channel(name)
        .ok_or_else(|| DrivetrainError::Model(format!("no channel {name}")))?;
    let k0 = r.first_after(skip_s);
    let y = x.get(k0..).unwrap_or(&[]);
    amplitude_spectrum(y, r.dt_out, Window::Hann, true)
        .map_err(|e| DrivetrainError::Model(format!("spectrum of {name}: {e}")))
}

pub use fe_core::output::{OutputDir, OutputSpec};

/// The output spec of `command` writing the folder named by `flag`, with
/// this tool's version.
pub fn spec(flag: &str, command: &str, force: bool) -> OutputSpec {
    let mut s = OutputSpec::new(flag, command, env!("CARGO_PKG_VERSION"));
    s.force = force;
    s
}

fn io_err(p: &Path, e: std::io::Error) -> DrivetrainError {
    DrivetrainError::Config(format!("{}: {e}", p.display()))
}

fn write_text(path: &Path, s: &str) -> Res<()> {
    fe_core::output::write_atomic(path, s.as_bytes()).map_err(DrivetrainError::from)
}

/// A buffered CSV writer. Numbers in shortest round-trip form by zmij (the
/// formatter serde_json uses: exact and several times faster than
/// `format!`, which matters for records of tens of millions of numbers).
struct Csv {
    path: PathBuf,
    file: std::fs::File,
    buf: String,
    fmt: zmij::Buffer,
}

impl Csv {
    fn create(path: &Path) -> Res<Self> {
        let file = std::fs::File::create(path).map_err(|e| io_err(path, e))?;
        Ok(Csv {
            path: path.to_path_buf(),
            file,
            buf: String::with_capacity(1 << 21),
            fmt: zmij::Buffer::new(),
        })
    }
    fn text(&mut self, s: &str) {
        self.buf.push_str(s);
    }
    fn num(&mut self, v: f64) {
        self.buf.push_str(self.fmt.format(v));
    }
    fn flush_if_full(&mut self) -> Res<()> {
        if self.buf.len() >= 1 << 20 {
            use std::io::Write;
            self.file
                .write_all(self.buf.as_bytes())
                .map_err(|e| io_err(&self.path, e))?;
            self.buf.clear();
        }
        Ok(())
    }
    fn finish(mut self) -> Res<()> {
        use std::io::Write;
        self.file
            .write_all(self.buf.as_bytes())
            .map_err(|e| io_err(&self.path, e))?;
        Ok(())
    }
}

/// Plots of the reference channel ([`SimResult::reference_channel`], gear 4
/// θz for li2019) against time and of its spectrum up to `fmax_hz` (PNG and
/// SVG, `<prefix><channel>[_spectrum].{png,svg}` with `.` written `_`), both
/// decimated to 4,000 points keeping the peaks; `label` (e.g. ` under ts`)
/// goes into the titles.
pub fn plot_reference(
    dir: &OutputDir,
    prefix: &str,
    label: &str,
    r: &SimResult,
    sp: &Spectrum,
    fmax_hz: f64,
) -> Res<()> {
    let ch = r.reference_channel.as_str();
    let file = ch.replace('.', "_");
    let x = r.channel(ch).unwrap_or(&[]);
    let all: Vec<(f64, f64)> = r.times.iter().zip(x).map(|(t, v)| (*t, *v)).collect();
    let pts = decimate_peaks(&all, 4000);
    let spts: Vec<(f64, f64)> = sp
        .frequencies_hz
        .iter()
        .zip(&sp.amplitudes)
        .skip(1)
        .filter(|(f, _)| **f <= fmax_hz)
        .map(|(f, a)| (*f, *a))
        .collect();
    let spts = decimate_peaks(&spts, 4000);
    for ext in ["png", "svg"] {
        fe_core::plot::LinePlot::new(
            &format!("Gear 4 torsional vibration{label}"),
            "time (s)",
            "gear 4 θz (rad)",
        )
        .series(ch, pts.clone())
        .write(&dir.file(&format!("{prefix}{file}.{ext}")))?;
        fe_core::plot::LinePlot::new(
            &format!("Gear 4 θz amplitude spectrum{label}"),
            "frequency (Hz)",
            "amplitude (rad)",
        )
        .series("gear4.theta_z", spts.clone())
        .log_y(true)
        .write(&dir.file(&format!("{prefix}gear4_theta_z_spectrum.{ext}")))?;
    }
    Ok(())
}

/// Write `timeseries.csv`, `spectra.csv`, `summary.json` and the plots of
/// gear 4 θz (`gear4_theta_z.{png,svg}`, `gear4_theta_z_spectrum.{png,svg}`)
/// into `dir`. `spectra` are the channels' spectra from [`summaries`],
/// `summary` is the JSON object to store.
pub fn write_run(
    dir: &OutputDir,
    r: &SimResult,
    spectra: &[Spectrum],
    summary: &serde_json::Value,
) -> Res<()> {
    // time series and spectra: streamed into the temporary folder (the
    // folder's rename makes the result appear at once; no per-file fsync)
    let path = dir.file("timeseries.csv");
    let mut w = Csv::create(&path)?;
    w.text("time_s");
    for n in &r.names {
        w.text(",");
        w.text(n);
    }
    w.text("\n");
    for (k, t) in r.times.iter().enumerate() {
        w.num(*t);
        for c in &r.channels {
            w.text(",");
            w.num(c[k]);
        }
        w.text("\n");
        w.flush_if_full()?;
    }
    w.finish()?;
    let path = dir.file("spectra.csv");
    let mut w = Csv::create(&path)?;
    w.text("frequency_hz");
    for n in &r.names {
        w.text(",");
        w.text(n);
    }
    w.text("\n");
    if let Some(first) = spectra.first() {
        for (k, f) in first.frequencies_hz.iter().enumerate() {
            w.num(*f);
            for sp in spectra {
                w.text(",");
                w.num(sp.amplitudes.get(k).copied().unwrap_or(f64::NAN));
            }
            w.text("\n");
            w.flush_if_full()?;
        }
    }
    w.finish()?;
    // plots of gear 4 θz
    if let Some(i) = r.names.iter().position(|n| *n == r.reference_channel) {
        plot_reference(dir, "", "", r, &spectra[i], 1000.0)?;
    }
    let text =
        serde_json::to_string_pretty(summary).map_err(|e| DrivetrainError::Model(e.to_string()))?;
    write_text(&dir.file("summary.json"), &text)?;
    Ok(())
}

/// Write the design outputs of a run: `fatigue.json` (every mesh's DELs and
/// ISO 6336 damage, every rated bearing's ISO 281 life;
/// [`crate::rating::RunFatigue`]) and `fatigue_loads.csv` (the load
/// duration and cycle distributions) into `dir`.
pub fn write_fatigue(dir: &OutputDir, f: &crate::rating::RunFatigue) -> Res<()> {
    let text =
        serde_json::to_string_pretty(f).map_err(|e| DrivetrainError::Model(e.to_string()))?;
    write_text(&dir.file("fatigue.json"), &text)?;
    write_text(
        &dir.file("fatigue_loads.csv"),
        &crate::rating::load_tables_csv(f),
    )
}
