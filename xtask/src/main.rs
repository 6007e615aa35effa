//! `cargo xtask <task>`: developer tasks of the flexdrive workspace.
//!
//! * `validate [--filter S] [--report FILE]`: run every case under
//!   `validation/cases/`, print a table (case, quantity, computed,
//!   reference, error, tolerance, pass), write a Markdown report and every
//!   computed quantity as JSON beside it (`.json`), exit 1 on any failure.
//! * `refgen [--filter S]`: rerun CalculiX (`ccx`) on every
//!   `validation/cases/*/ccx/*.inp` and rewrite `ccx_frequencies.toml`
//!   beside it; skips cleanly when `ccx` is not installed. (Frequency decks
//!   only: the static solid decks of `fe-shell-carrier-torsion` live in its
//!   `solid/` folder and are rerun by `validation/tools/gmsh_carrier_solid.py`.)
//! * `check-deps`: fail when a leaf crate depends on another leaf crate, or
//!   a crate other than xtask on `flexdrive-validation` (dev-dependencies of
//!   tests excepted).
//! * `bench [--criterion] [--write-readme] [--json FILE] [--paths a,b] [--reuse]`:
//!   callgrind instruction counts and native times per operation of the
//!   drive train's hot paths (see `bench.rs`).
use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode};

use anyhow::{Context, Result, bail};
use validation::{CaseContext, case, error_chain};

mod bench;
mod report;
use report::fmt_num;

/// Crates that only the composition root (and xtask) may combine.
const LEAF_CRATES: &[&str] = &[
    "fe-beam",
    "fe-shell",
    "fe-io",
    "gear-mesh",
    "cms",
    "newmark",
    "wind-loads",
    "platform",
    "fatigue",
];

/// The crate of the validation suite: not a leaf, it combines every crate
/// for `cargo xtask validate`, and only xtask depends on it.
const VALIDATION_CRATE: &str = "flexdrive-validation";

fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// Folder the validation runners write report plots into.
fn plot_dir() -> PathBuf {
    workspace_root().join("target/validation-plots")
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let res = match args.first().map(String::as_str) {
        Some("validate") => validate(&args[1..]),
        Some("refgen") => refgen(&args[1..]),
        Some("check-deps") => check_deps(),
        Some("calibrate") => calibrate(&args[1..]),
        Some("bench") => bench::bench(&args[1..]),
        _ => {
            eprintln!(
                "usage: cargo xtask <validate [--filter S] [--report FILE] | refgen [--filter S] | check-deps | calibrate [--bound B] [--holdout M,M,...] | bench [--criterion] [--write-readme] [--json FILE] [--paths a,b] [--reuse]>"
            );
            return ExitCode::from(2);
        }
    };
    match res {
        Ok(true) => ExitCode::SUCCESS,
        Ok(false) => ExitCode::from(1),
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::from(1)
        }
    }
}

fn flag(args: &[String], name: &str) -> Option<String> {
    args.iter()
        .position(|a| a == name)
        .and_then(|i| args.get(i + 1).cloned())
}

fn case_dirs(filter: Option<&str>) -> Result<Vec<PathBuf>> {
    let root = workspace_root().join("validation/cases");
    case::case_dirs(&root, filter).map_err(|e| anyhow::anyhow!(error_chain(&e)))
}

fn validate(args: &[String]) -> Result<bool> {
    let filter = flag(args, "--filter");
    let report_path = flag(args, "--report")
        .map(PathBuf::from)
        .unwrap_or_else(|| workspace_root().join("target/validation-report.md"));
    let dirs = case_dirs(filter.as_deref())?;
    if dirs.is_empty() {
        bail!("no validation cases found");
    }
    let mut rows: Vec<[String; 7]> = Vec::new();
    let mut failures = 0usize;
    let mut all_values: report::Values = report::Values::new();
    let mut all_outcomes: Vec<case::Outcome> = Vec::new();
    let mut md = String::new();
    for dir in &dirs {
        let name = dir
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        let case = case::load(dir).map_err(|e| anyhow::anyhow!(error_chain(&e)))?;
        let ctx = CaseContext::new(dir, case.runner.as_str()).with_plot_dir(plot_dir());
        let t0 = std::time::Instant::now();
        let result = validation::run(&ctx).map_err(|e| error_chain(&e));
        let secs = t0.elapsed().as_secs_f64();
        md.push_str(&format!(
            "## {name}: {}\n\nrunner `{}`, {secs:.2} s\n\n",
            case.title, case.runner
        ));
        match result {
            Err(e) => {
                failures += 1;
                rows.push([
                    name.clone(),
                    "(runner)".into(),
                    "error".into(),
                    "".into(),
                    "".into(),
                    "".into(),
                    "FAIL".into(),
                ]);
                eprintln!("{name}: {e}");
                md.push_str(&format!("**runner error:** {e}\n\n"));
            }
            Ok(values) => {
                all_values.insert(name.clone(), values.clone());
                md.push_str("| quantity | computed | reference | error | tolerance | pass | kind | source |\n|---|---|---|---|---|---|---|---|\n");
                for o in case::evaluate(&case, &values) {
                    let classified = o.check.kind.is_some();
                    if !o.pass || !classified {
                        failures += 1;
                    }
                    if !classified {
                        eprintln!(
                            "{name}: check {} has no kind (independent, self-full-model, fitted-paper or paper): counted as a failure",
                            o.check.quantity
                        );
                    }
                    let tol = format!(
                        "{}{}",
                        fmt_num(o.check.tolerance),
                        if o.check.relative { " rel" } else { " abs" }
                    );
                    let row = [
                        name.clone(),
                        o.check.quantity.clone(),
                        o.computed.map(fmt_num).unwrap_or_else(|| "missing".into()),
                        fmt_num(o.check.reference),
                        fmt_num(o.error),
                        tol,
                        match (o.pass, classified) {
                            (true, true) => "ok".into(),
                            (true, false) => "FAIL (no kind)".into(),
                            _ => "FAIL".into(),
                        },
                    ];
                    md.push_str(&format!(
                        "| {} | {} | {} | {} | {} | {} | {} | {} |\n",
                        row[1],
                        row[2],
                        row[3],
                        row[4],
                        row[5],
                        row[6],
                        o.check.kind.map_or("(none)", |k| k.name()),
                        o.check.source
                    ));
                    rows.push(row);
                    all_outcomes.push(o);
                }
                md.push('\n');
            }
        }
        if !case.notes.trim().is_empty() {
            md.push_str(&format!("Notes: {}\n\n", case.notes.trim()));
        }
    }
    let headers = [
        "case",
        "quantity",
        "computed",
        "reference",
        "error",
        "tolerance",
        "pass",
    ];
    let mut widths: Vec<usize> = headers.iter().map(|h| h.len()).collect();
    for r in &rows {
        for (w, c) in widths.iter_mut().zip(r) {
            *w = (*w).max(c.chars().count());
        }
    }
    let line = |cells: &[String]| {
        cells
            .iter()
            .zip(&widths)
            .map(|(c, w)| format!("{c:<w$}"))
            .collect::<Vec<_>>()
            .join("  ")
    };
    println!(
        "{}",
        line(&headers.iter().map(|s| s.to_string()).collect::<Vec<_>>())
    );
    for r in &rows {
        println!("{}", line(r));
    }
    let total = rows.len();
    println!("{} passed, {} failed", total - failures, failures);
    if let Some(parent) = report_path.parent() {
        std::fs::create_dir_all(parent).ok();
    }
    let plots_rel = plot_dir()
        .strip_prefix(report_path.parent().unwrap_or(Path::new(".")))
        .map(|p| p.to_path_buf())
        .unwrap_or_else(|_| plot_dir());
    let md = report_text(&all_outcomes, &all_values, &plots_rel, failures, &md)?;
    fe_core::output::write_atomic(&report_path, md.as_bytes()).map_err(anyhow::Error::msg)?;
    eprintln!("report: {}", report_path.display());
    // every computed quantity (checked or not), for scripts and notes
    let values_path = report_path.with_extension("json");
    let json = serde_json::to_vec_pretty(&all_values)?;
    fe_core::output::write_atomic(&values_path, &json).map_err(anyhow::Error::msg)?;
    eprintln!("values: {}", values_path.display());
    Ok(failures == 0)
}

/// The whole report: header with the count of checks per kind, the paper
/// comparison, the audit answers (validation/audit.md) and the per-case
/// tables `cases_md`.
fn report_text(
    outcomes: &[case::Outcome],
    values: &report::Values,
    plots: &Path,
    failures: usize,
    cases_md: &str,
) -> Result<String> {
    let root = workspace_root();
    let read = |rel: &str| {
        std::fs::read_to_string(root.join(rel)).with_context(|| format!("reading {rel}"))
    };
    let tables: toml::Table = toml::from_str(&read("validation/reference/paper_tables.toml")?)
        .context("validation/reference/paper_tables.toml")?;
    let factors = report::calibration_factors(&read("crates/drivetrain/data/paper_1p5mw.toml")?);
    let audit = read("validation/audit.md")?;
    let mut s = String::from("# flexdrive validation report\n\n");
    s.push_str(&format!(
        "Generated by `cargo xtask validate`: {} checks, {} failed. Every reference, its source and its kind are in the case's `case.toml`.\n\n",
        outcomes.len(),
        failures
    ));
    s.push_str(&report::kind_summary(outcomes));
    s.push_str(&report::paper_report(values, &tables, &factors, plots));
    s.push_str(&report::lifetime_report(values));
    s.push_str(&audit);
    s.push_str("\n\n---\n\n# Cases\n\n");
    s.push_str(cases_md);
    Ok(s)
}

fn refgen(args: &[String]) -> Result<bool> {
    let filter = flag(args, "--filter");
    let version = match Command::new("ccx").arg("-v").output() {
        Ok(o) => {
            String::from_utf8_lossy(&o.stdout).to_string() + &String::from_utf8_lossy(&o.stderr)
        }
        Err(_) => {
            println!(
                "refgen: ccx (CalculiX) is not installed; nothing regenerated (apt-get install -y calculix-ccx)"
            );
            return Ok(true);
        }
    };
    let version = version
        .split_whitespace()
        .skip_while(|w| *w != "Version")
        .nth(1)
        .unwrap_or("unknown")
        .to_string();
    let mut ok = true;
    let root = workspace_root().join("validation/cases");
    let mut dirs: Vec<PathBuf> = std::fs::read_dir(&root)
        .with_context(|| format!("reading {}", root.display()))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.join("ccx").is_dir())
        .filter(|p| {
            filter
                .as_deref()
                .is_none_or(|f| p.to_string_lossy().contains(f))
        })
        .collect();
    dirs.sort();
    for dir in dirs {
        let ccx_dir = dir.join("ccx");
        let Ok(entries) = std::fs::read_dir(&ccx_dir) else {
            continue;
        };
        for e in entries.filter_map(|e| e.ok()) {
            let p = e.path();
            if p.extension().is_none_or(|x| x != "inp") {
                continue;
            }
            let stem = p
                .file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_default();
            let t0 = std::time::Instant::now();
            let status = Command::new("ccx")
                .arg("-i")
                .arg(&stem)
                .current_dir(&ccx_dir)
                .env("OMP_NUM_THREADS", "2")
                .output()
                .with_context(|| format!("running ccx on {}", p.display()))?;
            let secs = t0.elapsed().as_secs_f64();
            let dat =
                std::fs::read_to_string(ccx_dir.join(format!("{stem}.dat"))).unwrap_or_default();
            let freqs = match fe_shell::ccx::parse_dat_frequencies(&dat) {
                Ok(f) if status.status.success() => f,
                Ok(_) => {
                    ok = false;
                    eprintln!("{}: ccx failed", p.display());
                    continue;
                }
                Err(e) => {
                    ok = false;
                    eprintln!("{}: {e}", p.display());
                    continue;
                }
            };
            let out_name = if stem == "model" {
                "ccx_frequencies.toml".to_string()
            } else {
                format!("ccx_frequencies_{stem}.toml")
            };
            let mut s = format!(
                "# generated by `cargo xtask refgen` from ccx/{stem}.inp -- do not edit\nccx_version = \"{version}\"\ninput = \"ccx/{stem}.inp\"\nccx_seconds = {secs:.2}\n"
            );
            s.push_str(&format!(
                "frequencies_hz = [{}]\n",
                freqs
                    .iter()
                    .map(|f| format!("{f:.9e}"))
                    .collect::<Vec<_>>()
                    .join(", ")
            ));
            fe_core::output::write_atomic(&dir.join(&out_name), s.as_bytes())
                .map_err(anyhow::Error::msg)?;
            for ext in ["frd", "sta", "cvg", "12d", "eig"] {
                let _ = std::fs::remove_file(ccx_dir.join(format!("{stem}.{ext}")));
            }
            let _ = std::fs::remove_file(ccx_dir.join("spooles.out"));
            println!(
                "{}: {} frequencies, {secs:.1} s",
                dir.join(&out_name).display(),
                freqs.len()
            );
        }
    }
    Ok(ok)
}

fn check_deps() -> Result<bool> {
    let out = Command::new(std::env::var("CARGO").unwrap_or_else(|_| "cargo".into()))
        .args(["metadata", "--format-version", "1", "--no-deps"])
        .current_dir(workspace_root())
        .output()
        .context("running cargo metadata")?;
    if !out.status.success() {
        bail!(
            "cargo metadata failed: {}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
    let meta: serde_json::Value = serde_json::from_slice(&out.stdout)?;
    let mut ok = true;
    let packages = meta["packages"].as_array().cloned().unwrap_or_default();
    for p in &packages {
        let name = p["name"].as_str().unwrap_or("");
        let deps = p["dependencies"].as_array().cloned().unwrap_or_default();
        let is_leaf = LEAF_CRATES.contains(&name);
        for d in &deps {
            let dn = d["name"].as_str().unwrap_or("");
            let kind = d["kind"].as_str().unwrap_or("normal");
            if is_leaf && LEAF_CRATES.contains(&dn) {
                println!(
                    "check-deps: leaf crate {name} depends on leaf crate {dn} ({kind}); leaf crates may use fe-core only"
                );
                ok = false;
            }
            if name == "fe-core" && (LEAF_CRATES.contains(&dn) || dn == "drivetrain") {
                println!("check-deps: fe-core depends on {dn}");
                ok = false;
            }
            if dn == "xtask" {
                println!("check-deps: {name} depends on xtask");
                ok = false;
            }
            // the validation suite is xtask's; other crates may use it in tests only
            if dn == VALIDATION_CRATE && name != "xtask" && kind != "dev" {
                println!(
                    "check-deps: {name} depends on {VALIDATION_CRATE} ({kind}); only xtask may (tests: dev-dependency)"
                );
                ok = false;
            }
        }
        if is_leaf || name == "fe-core" {
            let has_core = name == "fe-core" || deps.iter().any(|d| d["name"] == "fe-core");
            if !has_core {
                println!("check-deps: note: leaf crate {name} does not use fe-core");
            }
        }
    }
    let known: Vec<&str> = packages.iter().filter_map(|p| p["name"].as_str()).collect();
    for leaf in LEAF_CRATES {
        if !known.contains(leaf) {
            println!("check-deps: note: {leaf} is not in the workspace yet");
        }
    }
    if ok {
        println!(
            "check-deps: ok ({} packages; leaf crates depend on fe-core and external crates only)",
            known.len()
        );
    }
    Ok(ok)
}

/// `cargo xtask calibrate --probe`: from the written factors, the largest
/// Table 2 error with each factor alone times 1.1 and divided by 1.1 (does
/// the fit want to leave the bound of a factor that sits on it?).
fn probe_factors(cfg: &drivetrain::config::LoadedConfig, targets: &[f64]) -> anyhow::Result<bool> {
    let max = |c: &drivetrain::config::LoadedConfig| -> anyhow::Result<f64> {
        let (_, e) = drivetrain::calibrate::frequencies_against(c, targets)?;
        Ok(e.iter().fold(0.0f64, |m, x| m.max(x.abs())))
    };
    println!("as written: largest error {:.2} %", 100.0 * max(cfg)?);
    for (i, (name, v)) in cfg.model.calibration.as_pairs().iter().enumerate() {
        let mut row = format!("{name} = {v:.4}:");
        for f in [1.1, 1.0 / 1.1] {
            let mut c = cfg.clone();
            c.model.calibration.set(i, v * f);
            row.push_str(&format!(" x{f:.3} -> {:.2} %", 100.0 * max(&c)?));
        }
        println!("{row}");
    }
    Ok(true)
}

/// `cargo xtask calibrate [--bound B] [--holdout 2,5,8,11] [--probe]`: calibrate the
/// unstated parameters of the built-in drive train against the paper's
/// Table 2 ("proposed" column, read from
/// validation/reference/paper_tables.toml) and write the factors into
/// crates/drivetrain/data/paper_1p5mw.toml (see drivetrain::calibrate).
/// With `--holdout` (1-based modes) the listed modes are left out of the
/// objective and nothing is written: the table then shows the fit error of
/// the other modes and the prediction error of the held-out ones. With
/// `--bound` the factors may range over [1/B, B] (default 3); a bound other
/// than 3 also writes nothing.
fn calibrate(args: &[String]) -> anyhow::Result<bool> {
    use anyhow::Context;
    let root = workspace_root();
    let tables = root.join("validation/reference/paper_tables.toml");
    let text = std::fs::read_to_string(&tables).with_context(|| tables.display().to_string())?;
    let t: toml::Table = toml::from_str(&text).with_context(|| tables.display().to_string())?;
    let targets: Vec<f64> = t
        .get("table2_natural_frequencies_hz")
        .and_then(|v| v.get("proposed"))
        .and_then(|v| v.as_array())
        .context("paper_tables.toml: no [table2_natural_frequencies_hz] proposed")?
        .iter()
        .map(|v| v.as_float().context("Table 2 value is not a number"))
        .collect::<anyhow::Result<_>>()?;
    let mut opts = drivetrain::calibrate::CalibrationOptions::default();
    if let Some(b) = flag(args, "--bound") {
        opts.bound = b.parse().with_context(|| format!("--bound {b}"))?;
    }
    let held: Vec<usize> = match flag(args, "--holdout") {
        Some(h) => h
            .split(',')
            .map(|m| {
                m.trim()
                    .parse::<usize>()
                    .ok()
                    .filter(|&m| (1..=targets.len()).contains(&m))
                    .map(|m| m - 1)
                    .with_context(|| format!("--holdout: mode {m} is not in 1..={}", targets.len()))
            })
            .collect::<anyhow::Result<_>>()?,
        None => Vec::new(),
    };
    if !held.is_empty() {
        opts.fit_modes = Some((0..targets.len()).filter(|i| !held.contains(i)).collect());
    }
    let path = root.join("crates/drivetrain/data/paper_1p5mw.toml");
    let desc = std::fs::read_to_string(&path).with_context(|| path.display().to_string())?;
    let cfg = drivetrain::config::LoadedConfig {
        model: drivetrain::config::ModelConfig::parse(&desc, &path.display().to_string())?,
        source: path.display().to_string(),
        base_dir: root.clone(),
    };
    if args.iter().any(|a| a == "--probe") {
        return probe_factors(&cfg, &targets);
    }
    let res =
        drivetrain::calibrate::calibrate_with(&cfg, &targets, &opts, &mut |m| eprintln!("{m}"))?;
    let dry = !held.is_empty() || opts.bound != 3.0;
    if dry {
        println!(
            "{} evaluations; nothing written (hold-out or non-default bound)",
            res.evaluations
        );
    } else {
        let new = drivetrain::calibrate::write_factors(&desc, &res.factors)?;
        fe_core::output::write_atomic(&path, new.as_bytes())?;
        println!(
            "{} evaluations; factors written to {}",
            res.evaluations,
            path.display()
        );
    }
    for (name, v) in res.factors.as_pairs() {
        println!("{name} = {v:.4}");
    }
    println!(
        "{:>5} {:>10} {:>10} {:>8} {:>10}",
        "mode", "model", "Table 2", "error", "role"
    );
    let (mut fit_max, mut pred_max) = (0.0f64, 0.0f64);
    for (i, (f, e)) in res.frequencies_hz.iter().zip(&res.errors).enumerate() {
        let role = if held.contains(&i) {
            "predicted"
        } else {
            "fitted"
        };
        if held.contains(&i) {
            pred_max = pred_max.max(e.abs());
        } else {
            fit_max = fit_max.max(e.abs());
        }
        println!(
            "{:>5} {:>10.2} {:>10.2} {:>7.2}% {:>10}",
            i + 1,
            f,
            targets[i],
            100.0 * e,
            role
        );
    }
    println!("largest error: fitted modes {:.2} %", 100.0 * fit_max);
    if !held.is_empty() {
        println!("largest error: held-out modes {:.2} %", 100.0 * pred_max);
    }
    Ok(true)
}
