//! `cargo xtask bench`: benchmarks of the hot paths of the built-in li2019
//! 1.5 MW drive train that mean something on a loaded machine.
//!
//! The main numbers are instruction counts from `valgrind --tool=callgrind`,
//! which do not depend on what else the machine runs. Every path runs in the
//! harness `hot-paths` (`xtask/src/bin/hot_paths.rs`, built in release) at
//! two operation counts n₁ < n₂, each in its own callgrind process; the
//! instructions per operation are (I₂ − I₁)/(n₂ − n₁), so the set-up (the
//! model build, the simulation's own start) cancels. The harness also
//! reports the native wall time of its operations, differenced the same way
//! (the fastest of a few runs per count). Every process runs rayon on one
//! thread (`RAYON_NUM_THREADS=1`), so the counts are repeatable.
//!
//! Options: `--criterion` also runs the criterion benchmarks of the hot paths;
//! `--write-readme` replaces the block between `<!-- bench:begin -->` and
//! `<!-- bench:end -->` in the root README.md with the table; `--json FILE`
//! writes the numbers; `--paths a,b` measures only those paths; `--reuse`
//! takes a callgrind output left by an earlier run of the same command (same
//! harness, path and count) instead of running it again, for resuming a run
//! that stopped (the harness and the library must not have changed since).
use std::path::{Path, PathBuf};
use std::process::Command;

use anyhow::{Context, Result, bail};
use serde::Serialize;

use crate::workspace_root;

/// One hot path of the harness.
struct HotPath {
    /// Name, the harness's first argument.
    name: &'static str,
    /// Operation counts under callgrind.
    counts: (usize, usize),
    /// Operation counts of the native timing.
    native_counts: (usize, usize),
    /// Native runs per count (the fastest is taken).
    repeats: usize,
    /// What one operation is.
    op: &'static str,
}

/// What one operation of each path is, in the order of [`PATHS`].
const OPS: [&str; 4] = [
    "one time step of the reduced model (modal coordinates), all excitations, Δt = 5·10⁻⁵ s, channels recorded",
    "one time step of the full model (sparse), same options",
    "the lowest 12 modes of the reduced model",
    "one build of the reduced model (two-level Craig–Bampton of every component, cache off)",
];

/// The measured hot paths, in the order they are measured: name, callgrind
/// counts, native counts, native runs per count. A full-model step under
/// callgrind takes about a second, a reduction tens of minutes: their counts
/// are small, and the reduction comes last.
const PATHS: &[HotPath] = &[
    HotPath::new("reduced-step", (2000, 4000), (2000, 6000), 3, OPS[0]),
    HotPath::new("full-step", (20, 40), (20, 60), 3, OPS[1]),
    HotPath::new("modal", (1, 3), (5, 25), 3, OPS[2]),
    HotPath::new("reduction", (0, 1), (1, 2), 1, OPS[3]),
];

impl HotPath {
    const fn new(
        name: &'static str,
        counts: (usize, usize),
        native_counts: (usize, usize),
        repeats: usize,
        op: &'static str,
    ) -> Self {
        HotPath {
            name,
            counts,
            native_counts,
            repeats,
            op,
        }
    }
}

/// The criterion benchmarks of the hot paths: (package, bench target).
const CRITERION: &[(&str, &str)] = &[
    ("newmark", "steps"),
    ("drivetrain", "simulate"),
    ("cms", "reduce"),
    ("fe-shell", "modal_rim"),
];

/// The README block the table replaces.
const BEGIN: &str = "<!-- bench:begin -->";
const END: &str = "<!-- bench:end -->";

/// The measured numbers of one path.
#[derive(Debug, Clone, Serialize)]
struct Measured {
    path: String,
    op: String,
    callgrind_counts: [usize; 2],
    instructions: [u64; 2],
    instructions_per_op: f64,
    native_counts: [usize; 2],
    native_seconds: [f64; 2],
    seconds_per_op: f64,
}

/// The whole run, as `--json` writes it.
#[derive(Debug, Serialize)]
struct Report {
    valgrind: String,
    rayon_threads: usize,
    command: String,
    paths: Vec<Measured>,
}

/// The options of `cargo xtask bench`.
struct Options {
    criterion: bool,
    write_readme: bool,
    json: Option<PathBuf>,
    paths: Vec<&'static HotPath>,
    reuse: bool,
}

fn options(args: &[String]) -> Result<Options> {
    let mut o = Options {
        criterion: false,
        write_readme: false,
        json: None,
        paths: PATHS.iter().collect(),
        reuse: false,
    };
    let mut it = args.iter();
    while let Some(a) = it.next() {
        match a.as_str() {
            "--criterion" => o.criterion = true,
            "--write-readme" => o.write_readme = true,
            "--reuse" => o.reuse = true,
            "--json" => o.json = Some(it.next().context("--json needs a file")?.into()),
            "--paths" => o.paths = select(it.next().context("--paths needs a list")?)?,
            other => bail!(
                "bench: unknown option {other:?} (--criterion, --write-readme, --json FILE, --paths a,b, --reuse)"
            ),
        }
    }
    if o.write_readme && o.paths.len() != PATHS.len() {
        bail!("--write-readme writes the table of every path: leave out --paths");
    }
    Ok(o)
}

fn select(list: &str) -> Result<Vec<&'static HotPath>> {
    list.split(',')
        .map(|n| {
            PATHS.iter().find(|p| p.name == n).with_context(|| {
                let names: Vec<&str> = PATHS.iter().map(|p| p.name).collect();
                format!("unknown path {n:?} (one of {})", names.join(", "))
            })
        })
        .collect()
}

/// `cargo xtask bench [--criterion] [--write-readme] [--json FILE] [--paths a,b] [--reuse]`.
pub fn bench(args: &[String]) -> Result<bool> {
    let o = options(args)?;
    let valgrind = valgrind_version()?;
    let harness = build_harness()?;
    let work = harness
        .parent()
        .context("the harness has no folder")?
        .join("bench");
    std::fs::create_dir_all(&work).with_context(|| format!("creating {}", work.display()))?;
    let mut paths = Vec::new();
    for p in &o.paths {
        paths.push(measure(&harness, &work, p, o.reuse)?);
    }
    let report = Report {
        valgrind,
        rayon_threads: 1,
        command: command_line(args),
        paths,
    };
    let md = markdown(&report);
    println!("{md}");
    if let Some(f) = &o.json {
        let text = serde_json::to_string_pretty(&report)?;
        std::fs::write(f, text + "\n").with_context(|| format!("writing {}", f.display()))?;
    }
    if o.write_readme {
        let readme = workspace_root().join("README.md");
        let text = std::fs::read_to_string(&readme)
            .with_context(|| format!("reading {}", readme.display()))?;
        let text = replace_block(&text, &md).context("README.md")?;
        std::fs::write(&readme, text).with_context(|| format!("writing {}", readme.display()))?;
        eprintln!("bench: table written to {}", readme.display());
    }
    if o.criterion {
        return criterion();
    }
    Ok(true)
}

/// The command that measured, without `--json FILE` (where the numbers
/// went does not change them).
fn command_line(args: &[String]) -> String {
    let mut kept = vec!["cargo xtask bench"];
    let mut it = args.iter();
    while let Some(a) = it.next() {
        match a.as_str() {
            "--json" => {
                it.next();
            }
            a => kept.push(a),
        }
    }
    kept.join(" ")
}

/// The valgrind program: `$VALGRIND`, else `valgrind` on the PATH.
fn valgrind_program() -> String {
    std::env::var("VALGRIND").unwrap_or_else(|_| "valgrind".into())
}

/// `valgrind --version`, or an error saying how to get valgrind.
fn valgrind_version() -> Result<String> {
    let prog = valgrind_program();
    let out = match Command::new(&prog).arg("--version").output() {
        Ok(out) => out,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => bail!(
            "valgrind not found ({prog:?}): the instruction counts need valgrind's callgrind \
             (apt-get install valgrind, or set VALGRIND to its path)"
        ),
        Err(e) => return Err(e).with_context(|| format!("running {prog} --version")),
    };
    if !out.status.success() {
        bail!("{prog} --version failed ({})", out.status);
    }
    Ok(String::from_utf8_lossy(&out.stdout).trim().to_string())
}

/// Build the harness in release beside the running xtask; its path.
fn build_harness() -> Result<PathBuf> {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    eprintln!("bench: building the harness (cargo build --release -p xtask --bin hot-paths)");
    let status = Command::new(&cargo)
        .args([
            "build",
            "--release",
            "-q",
            "-p",
            "xtask",
            "--bin",
            "hot-paths",
        ])
        .current_dir(workspace_root())
        .status()
        .with_context(|| format!("running {cargo} build"))?;
    if !status.success() {
        bail!("building the harness failed ({status})");
    }
    let exe = std::env::current_exe().context("the path of xtask")?;
    let harness = exe
        .with_file_name("hot-paths")
        .with_extension(std::env::consts::EXE_EXTENSION);
    if !harness.is_file() {
        bail!("the harness {} was not built", harness.display());
    }
    Ok(harness)
}

/// The harness command of `count` operations of `path`, under callgrind
/// writing `callgrind_out` when given; the step and modal paths read their
/// starting model from the cache folder in `work`.
fn harness_command(
    harness: &Path,
    work: &Path,
    path: &str,
    count: usize,
    callgrind_out: Option<&Path>,
) -> Command {
    let mut c = match callgrind_out {
        Some(file) => {
            let mut c = Command::new(valgrind_program());
            c.arg("--tool=callgrind")
                .arg(format!("--callgrind-out-file={}", file.display()))
                .arg(harness);
            c
        }
        None => Command::new(harness),
    };
    c.arg(path)
        .arg(count.to_string())
        .arg("--setup-cache")
        .arg(work.join("cache"))
        .env("RAYON_NUM_THREADS", "1");
    c
}

/// Run `c`, failing with its stderr when it fails; its stdout.
fn run_checked(mut c: Command, what: &str) -> Result<String> {
    let out = c.output().with_context(|| format!("starting {what}"))?;
    if !out.status.success() {
        bail!(
            "{what} failed ({}):\n{}",
            out.status,
            String::from_utf8_lossy(&out.stderr).trim_end()
        );
    }
    Ok(String::from_utf8_lossy(&out.stdout).into_owned())
}

/// The native wall time (s) of `count` operations: the fastest of
/// `repeats` runs of the harness.
fn native_seconds(harness: &Path, work: &Path, p: &HotPath, count: usize) -> Result<f64> {
    let mut best = f64::INFINITY;
    for _ in 0..p.repeats.max(1) {
        let c = harness_command(harness, work, p.name, count, None);
        let out = run_checked(c, &format!("hot-paths {} {count}", p.name))?;
        best = best.min(harness_seconds(&out)?);
    }
    Ok(best)
}

/// The `seconds <s>` line of the harness's output.
fn harness_seconds(out: &str) -> Result<f64> {
    let v = out
        .lines()
        .find_map(|l| l.strip_prefix("seconds "))
        .context("the harness printed no `seconds` line")?;
    v.trim()
        .parse()
        .with_context(|| format!("the harness's time {v:?} is not a number"))
}

/// The instructions of `count` operations, one callgrind process.
/// With `reuse`, an earlier output of the same command is read instead (a
/// failed run leaves none).
fn callgrind_instructions(
    harness: &Path,
    work: &Path,
    p: &HotPath,
    count: usize,
    reuse: bool,
) -> Result<u64> {
    let file = work.join(format!("callgrind.{}.{count}.out", p.name));
    let cache = work.join("cache");
    let cmd = format!(
        "{} {} {count} --setup-cache {}",
        harness.display(),
        p.name,
        cache.display()
    );
    let earlier = match reuse {
        true => std::fs::read_to_string(&file).ok(),
        false => None,
    };
    if let Some(text) = earlier {
        let same = text
            .lines()
            .find_map(|l| l.strip_prefix("cmd:"))
            .is_some_and(|c| c.trim() == cmd);
        if same {
            eprintln!("bench: reusing {}", file.display());
            return callgrind_total(&text).with_context(|| file.display().to_string());
        }
    }
    let c = harness_command(harness, work, p.name, count, Some(&file));
    let what = format!("callgrind on hot-paths {} {count}", p.name);
    if let Err(e) = run_checked(c, &what) {
        // callgrind writes its file when the harness fails too: never reuse it
        let _ = std::fs::remove_file(&file);
        return Err(e);
    }
    let text =
        std::fs::read_to_string(&file).with_context(|| format!("reading {}", file.display()))?;
    callgrind_total(&text).with_context(|| file.display().to_string())
}

/// Measure one path: callgrind at both counts, then the native times.
fn measure(harness: &Path, work: &Path, p: &HotPath, reuse: bool) -> Result<Measured> {
    let (n1, n2) = p.counts;
    let t0 = std::time::Instant::now();
    // the native runs first: they fill the reduction cache of the set-up
    let (m1, m2) = p.native_counts;
    let s1 = native_seconds(harness, work, p, m1)?;
    let s2 = native_seconds(harness, work, p, m2)?;
    eprintln!("bench: {}: native {m1}, {m2} ops", p.name);
    let i1 = callgrind_instructions(harness, work, p, n1, reuse)?;
    let i2 = callgrind_instructions(harness, work, p, n2, reuse)?;
    if i2 < i1 {
        bail!(
            "{}: {n2} operations took fewer instructions ({i2}) than {n1} ({i1})",
            p.name
        );
    }
    let m = Measured {
        path: p.name.into(),
        op: p.op.into(),
        callgrind_counts: [n1, n2],
        instructions: [i1, i2],
        instructions_per_op: per_op(i1 as f64, i2 as f64, n1, n2)?,
        native_counts: [m1, m2],
        native_seconds: [s1, s2],
        seconds_per_op: per_op(s1, s2, m1, m2)?,
    };
    eprintln!(
        "bench: {}: callgrind {n1}, {n2} ops: {} instructions per op, native {} per op ({:.0} s in all)",
        p.name,
        grouped(m.instructions_per_op),
        duration(m.seconds_per_op),
        t0.elapsed().as_secs_f64()
    );
    Ok(m)
}

/// The cost of one operation from the costs `x1`, `x2` of `n1` < `n2`
/// operations: (x₂ − x₁)/(n₂ − n₁).
fn per_op(x1: f64, x2: f64, n1: usize, n2: usize) -> Result<f64> {
    if n2 <= n1 {
        bail!("the second count ({n2}) must exceed the first ({n1})");
    }
    Ok((x2 - x1) / (n2 - n1) as f64)
}

/// The total instructions (`Ir`) of a callgrind output file: its
/// `summary:` line, else its `totals:` line, at the position of `Ir` in
/// the `events:` line.
fn callgrind_total(text: &str) -> Result<u64> {
    let line = |key: &str| {
        text.lines()
            .find_map(|l| l.strip_prefix(key))
            .map(str::split_whitespace)
    };
    let events: Vec<&str> = line("events:").context("no `events:` line")?.collect();
    let at = events
        .iter()
        .position(|e| *e == "Ir")
        .context("the events do not count instructions (Ir)")?;
    let values: Vec<&str> = line("summary:")
        .or_else(|| line("totals:"))
        .context("no `summary:` or `totals:` line")?
        .collect();
    let v = values
        .get(at)
        .with_context(|| format!("the total has no value for event {}", at + 1))?;
    v.parse()
        .with_context(|| format!("the instruction total {v:?} is not a whole number"))
}

/// A count with thousands separators.
fn grouped(v: f64) -> String {
    let digits = format!("{:.0}", v.abs());
    let mut out = String::new();
    for (i, c) in digits.chars().enumerate() {
        if i > 0 && (digits.len() - i) % 3 == 0 {
            out.push(',');
        }
        out.push(c);
    }
    if v < 0.0 { format!("−{out}") } else { out }
}

/// A time in s, ms or µs with three significant digits.
fn duration(s: f64) -> String {
    let (v, unit) = match s.abs() {
        a if a >= 1.0 => (s, "s"),
        a if a >= 1e-3 => (s * 1e3, "ms"),
        _ => (s * 1e6, "µs"),
    };
    let decimals = match v.abs() {
        a if a >= 100.0 => 0,
        a if a >= 10.0 => 1,
        _ => 2,
    };
    format!("{v:.decimals$} {unit}")
}

/// The Markdown table of `r` with the line that says how it was measured.
fn markdown(r: &Report) -> String {
    let mut s = String::from(
        "| path | instructions per op | native time per op | one op |\n|---|---:|---:|---|\n",
    );
    for m in &r.paths {
        s.push_str(&format!(
            "| `{}` | {} | {} | {} (callgrind n = {}, {}) |\n",
            m.path,
            grouped(m.instructions_per_op),
            duration(m.seconds_per_op),
            m.op,
            m.callgrind_counts[0],
            m.callgrind_counts[1],
        ));
    }
    s.push_str(&format!(
        "\n`{}`, {}, rayon on one thread; native times: the fastest of a few runs, on whatever \
         else the machine was doing.\n",
        r.command, r.valgrind
    ));
    s
}

/// `text` with the lines between the bench markers replaced by `block`.
fn replace_block(text: &str, block: &str) -> Result<String> {
    let b = text
        .find(BEGIN)
        .with_context(|| format!("no {BEGIN} marker"))?;
    let e = text.find(END).with_context(|| format!("no {END} marker"))?;
    if e < b {
        bail!("{END} comes before {BEGIN}");
    }
    let head = &text[..b + BEGIN.len()];
    Ok(format!("{head}\n{}\n{}", block.trim_end(), &text[e..]))
}

/// Run the criterion benchmarks of the hot paths; false when one fails.
fn criterion() -> Result<bool> {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let mut ok = true;
    for (package, bench) in CRITERION {
        eprintln!("bench: cargo bench -p {package} --bench {bench}");
        let status = Command::new(&cargo)
            .args(["bench", "-p", package, "--bench", bench])
            .current_dir(workspace_root())
            .status()
            .with_context(|| format!("running {cargo} bench"))?;
        if !status.success() {
            eprintln!("bench: {package}/{bench} failed ({status})");
            ok = false;
        }
    }
    Ok(ok)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The head and tail of a callgrind output file (valgrind 3.19).
    const SAMPLE: &str = include_str!("../testdata/callgrind.sample");

    #[test]
    fn parses_the_total_and_differences_per_op() {
        assert_eq!(callgrind_total(SAMPLE).unwrap(), 4_488_584_209);
        let totals_only = SAMPLE.replace("summary:", "# summary:");
        assert_eq!(callgrind_total(&totals_only).unwrap(), 4_488_584_209);
        let two = "events: Dr Ir\nsummary: 7 1200\n";
        assert_eq!(callgrind_total(two).unwrap(), 1200);
        assert!(callgrind_total("events: Ir\n").is_err());
        assert!(callgrind_total("events: Dr\nsummary: 5\n").is_err());
        // 2,000 and 4,000 steps: the set-up cancels
        let (setup, step) = (3.0e9, 51_000.0);
        let i = |n: usize| setup + step * n as f64;
        assert_eq!(per_op(i(2000), i(4000), 2000, 4000).unwrap(), step);
        assert!(per_op(1.0, 2.0, 4, 4).is_err());
        assert_eq!(grouped(1_234_567.4), "1,234,567");
        assert_eq!(duration(2.5e-5), "25.0 µs");
        assert_eq!(duration(0.0021), "2.10 ms");
        let readme = format!("a\n{BEGIN}\nold\n{END}\nb\n");
        assert_eq!(
            replace_block(&readme, "new\n").unwrap(),
            format!("a\n{BEGIN}\nnew\n{END}\nb\n")
        );
    }
}
