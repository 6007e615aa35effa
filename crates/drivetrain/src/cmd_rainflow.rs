//! `drivetrain rainflow FILE.csv --channel NAME [--bins N] [--neq N] --json`:
//! rainflow count (ASTM E1049-85 three-point method, residue as half
//! cycles of count 0.5) of one column of any CSV time series, with the
//! damage-equivalent loads for Wöhler exponents 3, 6.6 and 10.
//!
//! The file is read line by line into the streaming counter (memory: the
//! cycles found, not the series). N_eq convention: one equivalent cycle
//! per second of the series (1 Hz DEL), the duration taken from a first
//! column named `time_s`, `time` or `t`; `--neq` overrides it.

use std::fs::File;
use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};
use clap::Args;

use crate::emit;
use fatigue::{Cycle, DelAccumulator, RainflowCounter, RainflowOptions, RangeMeanMatrix};

// Wöhler exponents of the reported DELs and their JSON keys.
use drivetrain::rating::DEL_EXPONENTS as EXPONENTS;

/// Arguments of `drivetrain rainflow`.
#[derive(Args)]
pub struct RainflowArgs {
    /// CSV file with one header line (e.g. the `timeseries.csv` of `simulate`).
    file: PathBuf,
    /// Column to count (header name).
    #[arg(long)]
    channel: String,
    /// Bin the cycles into an N × N range–mean matrix and list its non-empty
    /// cells (bin centres, summed counts) instead of every cycle.
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..))]
    bins: Option<u32>,
    /// Equivalent cycle count N_eq of the DELs; default: the series'
    /// duration in seconds (1 Hz), from the time column.
    #[arg(long)]
    neq: Option<f64>,
    /// Print exactly one JSON object on stdout.
    #[arg(long)]
    json: bool,
}

/// The counted channel: cycles, DEL sums and the time span.
struct Counted {
    cycles: Vec<Cycle>,
    del: DelAccumulator,
    duration_s: Option<f64>,
}

/// Run the command; every failure is an error for exit code 1.
pub fn run(args: RainflowArgs) -> Result<()> {
    let counted = count_file(&args.file, &args.channel)?;
    let n_eq = match (args.neq, counted.duration_s) {
        (Some(n), _) if n.is_finite() && n > 0.0 => n,
        (Some(n), _) => bail!("--neq {n}: must be a finite number > 0"),
        (None, Some(t)) if t > 0.0 => t,
        (None, _) => bail!(
            "{}: no time column (first column time_s, time or t) spanning a positive duration; give --neq",
            args.file.display()
        ),
    };
    let dels = counted.del.del(n_eq)?;
    let cycles = match args.bins {
        Some(n) => binned(&counted.cycles, n as usize)?,
        None => counted
            .cycles
            .iter()
            .map(|c| serde_json::json!({"range": c.range, "mean": c.mean, "count": c.count}))
            .collect(),
    };
    let mut del = serde_json::Map::new();
    for ((_, key), d) in EXPONENTS.iter().zip(&dels) {
        del.insert((*key).to_string(), serde_json::json!(d));
    }
    if args.json {
        let out = serde_json::json!({
            "channel": args.channel,
            "cycles": cycles,
            "del": del,
            "n_eq": n_eq,
        });
        outln!("{out}");
    } else {
        outln!(
            "{}: {} cycles (total count {}), N_eq = {n_eq}",
            args.channel,
            cycles.len(),
            counted.del.count()
        );
        for ((m, _), d) in EXPONENTS.iter().zip(&dels) {
            outln!("DEL m = {m}: {d}");
        }
    }
    Ok(())
}

/// Non-empty cells of an n × n range–mean matrix as JSON cycles.
fn binned(cycles: &[Cycle], n: usize) -> Result<Vec<serde_json::Value>> {
    let m = RangeMeanMatrix::from_cycles(cycles, n, n)?;
    let mut out = Vec::new();
    for i in 0..m.range_bins().len() {
        for j in 0..m.mean_bins().len() {
            let count = m.count(i, j);
            if count > 0.0 {
                out.push(serde_json::json!({
                    "range": m.range_bins().centre(i),
                    "mean": m.mean_bins().centre(j),
                    "count": count,
                }));
            }
        }
    }
    Ok(out)
}

/// Stream column `channel` of the CSV file `path` through the counter.
fn count_file(path: &Path, channel: &str) -> Result<Counted> {
    let meta = std::fs::metadata(path).with_context(|| format!("{}", path.display()))?;
    if !meta.is_file() {
        bail!("{}: not a regular file", path.display());
    }
    let file = File::open(path).with_context(|| format!("{}", path.display()))?;
    let mut lines = BufReader::new(file).lines();
    let header = match lines.next() {
        Some(h) => h.with_context(|| format!("{}: line 1", path.display()))?,
        None => bail!("{}: empty file (no header line)", path.display()),
    };
    let names: Vec<&str> = header
        .split(',')
        .map(|s| s.trim().trim_matches('"'))
        .collect();
    let Some(col) = names.iter().position(|n| *n == channel) else {
        bail!(
            "{}: no channel `{channel}`; the header has: {}",
            path.display(),
            names.join(", ")
        );
    };
    let time_col = matches!(
        names[0].to_ascii_lowercase().as_str(),
        "time_s" | "time" | "t"
    );
    let sink = (Vec::new(), DelAccumulator::new(&EXPONENTS.map(|(m, _)| m))?);
    let mut counter = RainflowCounter::new(sink, RainflowOptions::default())?;
    let (mut first_t, mut last_t) = (None, None);
    for (k, line) in lines.enumerate() {
        let line_no = k + 2;
        let line = line.with_context(|| format!("{}: line {line_no}", path.display()))?;
        if line.trim().is_empty() || line.starts_with('#') {
            continue;
        }
        let fields: Vec<&str> = line.split(',').collect();
        let value = field(&fields, col, channel, path, line_no)?;
        if time_col {
            let t = field(&fields, 0, names[0], path, line_no)?;
            first_t.get_or_insert(t);
            last_t = Some(t);
        }
        counter
            .push(value)
            .with_context(|| format!("{}: line {line_no}", path.display()))?;
    }
    let (cycles, del) = counter.finish();
    Ok(Counted {
        cycles,
        del,
        duration_s: first_t.zip(last_t).map(|(a, b)| b - a),
    })
}

/// The number in column `col` of a data line, with file and line in errors.
fn field(fields: &[&str], col: usize, name: &str, path: &Path, line_no: usize) -> Result<f64> {
    let Some(text) = fields.get(col) else {
        bail!(
            "{}: line {line_no}: {} fields, no column `{name}` (column {})",
            path.display(),
            fields.len(),
            col + 1
        );
    };
    let text = text.trim().trim_matches('"');
    match text.parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        _ => bail!(
            "{}: line {line_no}: column `{name}`: `{text}` is not a finite number",
            path.display()
        ),
    }
}
