//! Reliability of the command-line tool, end to end through the binary:
//! one test per finding of the hostile-user review (never delete or mix a
//! user's data, bounded resources, every bad input refused up front, no
//! panic on a closed pipe, usage errors exit 2), and a property test that
//! a description accepted by the validation pass is accepted by a
//! simulation too.
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

use proptest::prelude::*;

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_drivetrain"))
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("drivetrain-rel-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn run(c: &mut Command) -> Output {
    c.output().unwrap()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn code(o: &Output) -> i32 {
    o.status.code().unwrap_or(-1)
}

fn ok(o: &Output) -> serde_json::Value {
    assert!(o.status.success(), "{}", stderr(o));
    let s = String::from_utf8_lossy(&o.stdout);
    serde_json::from_str(s.trim()).unwrap_or(serde_json::Value::Null)
}

/// Exit 1 with `needle` in the message, nothing on stdout.
fn refused(o: &Output, needle: &str) {
    assert_eq!(code(o), 1, "{}", stderr(o));
    assert!(
        o.stdout.is_empty(),
        "stdout: {}",
        String::from_utf8_lossy(&o.stdout)
    );
    assert!(
        stderr(o).contains(needle),
        "`{needle}` not in: {}",
        stderr(o)
    );
    assert!(!stderr(o).contains("panicked"), "{}", stderr(o));
}

fn default_text() -> String {
    drivetrain::config::PAPER_1P5MW_TOML.to_string()
}

/// The default description with `from` replaced by `to` (once; must exist).
fn edited(from: &str, to: &str) -> String {
    let t = default_text();
    assert!(t.contains(from), "{from}");
    t.replacen(from, to, 1)
}

/// The default description with stage 1's generated carrier replaced by
/// the user mesh `path`.
fn with_carrier_mesh(path: &str) -> String {
    let t = default_text();
    let line = t
        .lines()
        .find(|l| l.starts_with("carrier = { generated"))
        .unwrap()
        .to_string();
    t.replacen(&line, &format!("carrier = {{ mesh = {path:?} }}"), 1)
}

fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

fn simulate(out: &Path) -> Command {
    let mut c = bin();
    c.args([
        "simulate",
        "--excitation",
        "tvms",
        "--duration",
        "0.1",
        "--quiet",
        "--json",
        "--out",
    ])
    .arg(out);
    c
}

fn sweep(out: &Path, rpm: &str, duration: &str) -> Command {
    let mut c = bin();
    c.args([
        "sweep",
        "--rpm",
        rpm,
        "--duration",
        duration,
        "--skip",
        "0.02",
        "--jobs",
        "2",
        "--json",
        "--quiet",
        "--out",
    ])
    .arg(out);
    c
}

// 1. --out never deletes what the tool did not write
#[test]
fn item01_out_folder_keeps_user_files() {
    let d = scratch("i01");
    let out = d.join("thesis");
    std::fs::create_dir_all(&out).unwrap();
    write(&out, "thesis.tex", "x");
    refused(&run(&mut simulate(&out)), "--force");
    assert_eq!(
        std::fs::read_to_string(out.join("thesis.tex")).unwrap(),
        "x"
    );
    // with --force the tool's files are added, the user's kept
    ok(&run(simulate(&out).arg("--force")));
    assert!(out.join("thesis.tex").is_file() && out.join("timeseries.csv").is_file());
    // a rerun into its own output needs no --force and still keeps the user's file
    ok(&run(&mut simulate(&out)));
    assert!(out.join("thesis.tex").is_file());
    // the description inside the folder it names survives
    let proj = d.join("proj");
    std::fs::create_dir_all(&proj).unwrap();
    let cfg = write(&proj, "my.toml", &default_text());
    refused(
        &run(simulate(&proj).arg("--config").arg(&cfg)),
        "not a flexdrive output",
    );
    assert!(cfg.is_file());
    // modal --vtk follows the same policy, and names its own flag
    let vt = d.join("vt");
    std::fs::create_dir_all(&vt).unwrap();
    write(&vt, "keep.txt", "k");
    refused(&run(bin().args(["modal", "--vtk"]).arg(&vt)), "--vtk");
    assert!(vt.join("keep.txt").is_file());
    // a command's output is not another's
    refused(
        &run(bin().args(["campbell", "--out"]).arg(&out)),
        "holds the output of `simulate`",
    );
}

// 2. sweep resume reuses only results of the same run
#[test]
fn item02_sweep_resume_refuses_other_runs() {
    let d = scratch("i02");
    let s = d.join("s");
    let v = ok(&run(&mut sweep(&s, "17:17.5:0.5", "0.1")));
    assert_eq!(v["computed"].as_array().unwrap().len(), 2);
    let v = ok(&run(&mut sweep(&s, "17:17.5:0.5", "0.1")));
    assert_eq!(v["skipped"].as_array().unwrap().len(), 2);
    let o = run(&mut sweep(&s, "17:17.5:0.5", "0.12"));
    refused(&o, "different run");
    let v = ok(&run(sweep(&s, "17:17.5:0.5", "0.12").arg("--force")));
    assert_eq!(v["computed"].as_array().unwrap().len(), 2);
    assert_eq!(v["complete"], true);
}

// 3. merge refuses mixed runs and replaces the target's old speeds
#[test]
fn item03_merge_refuses_mixed_runs() {
    let d = scratch("i03");
    let (a, b) = (d.join("a"), d.join("b"));
    ok(&run(&mut sweep(&a, "17:17.5:0.5", "0.1")));
    ok(&run(&mut sweep(&b, "18:18.5:0.5", "0.12")));
    let o = run(bin()
        .args(["merge"])
        .arg(&a)
        .arg(&b)
        .arg("--out")
        .arg(d.join("m")));
    refused(&o, "duration_s: 0.1 vs 0.12");
    assert!(!d.join("m").exists());
    // merging a into b's folder (a sweep output) leaves only a's speeds there
    ok(&run(bin().args(["merge"]).arg(&a).arg("--out").arg(&b)));
    let n = std::fs::read_dir(b.join("speeds")).unwrap().count();
    assert_eq!(n, 2);
    assert!(b.join("speeds").join("rpm_17.json").is_file());
}

// 4. speeds closer than 1e-5 rpm keep their own files
#[test]
fn item04_close_speeds_do_not_collide() {
    let d = scratch("i04");
    let s = d.join("s");
    let v = ok(&run(&mut sweep(&s, "17:17.000005:0.000001", "0.06")));
    assert_eq!(v["computed"].as_array().unwrap().len(), 6);
    assert_eq!(v["complete"], true);
    assert_eq!(std::fs::read_dir(s.join("speeds")).unwrap().count(), 6);
}

// 5. bounded resources
#[test]
fn item05_resources_are_bounded() {
    let d = scratch("i05");
    refused(
        &run(bin().args(["fe-modal", "/dev/zero"])),
        "not a regular file",
    );
    refused(
        &run(bin().args(["config", "--config", "/dev/zero"])),
        "not a regular file",
    );
    let inc = write(&d, "inc.inp", "*HEADING\n*INCLUDE, INPUT=/dev/zero\n");
    refused(&run(bin().arg("fe-modal").arg(&inc)), "not a regular file");
    let cfg = write(&d, "m.toml", &default_text());
    let o = run(bin()
        .args(["config", "--config"])
        .arg(&cfg)
        .env("FLEXDRIVE_MAX_INPUT_BYTES", "100"));
    refused(&o, "FLEXDRIVE_MAX_INPUT_BYTES");
    for (from, to, needle) in [
        (
            "max_element_m = 0.15",
            "max_element_m = 1e-9",
            "max_element_m",
        ),
        ("harmonics = 100", "harmonics = 100000000", "harmonics"),
        (
            "system_modes = 60",
            "system_modes = 1000000",
            "system_modes",
        ),
        (
            "duration_s = 10.0",
            "duration_s = 90000.0",
            "FLEXDRIVE_MAX_MEMORY",
        ),
    ] {
        let p = write(&d, "bad.toml", &edited(from, to));
        refused(&run(bin().args(["config", "--config"]).arg(&p)), needle);
    }
    refused(
        &run(bin().args(["modal", "--model", "full", "--modes", "100000"])),
        "FLEXDRIVE_MAX_MEMORY",
    );
    refused(
        &run(bin().args(["simulate", "--duration", "90000", "--quiet"])),
        "memory",
    );
    // --jobs is capped at the work and the machine
    let v = ok(&run(bin()
        .args([
            "sweep",
            "--rpm",
            "17:17:1",
            "--duration",
            "0.06",
            "--skip",
            "0.02",
        ])
        .args(["--jobs", "100000", "--json", "--quiet", "--out"])
        .arg(d.join("s"))));
    assert_eq!(v["jobs"], 1);
}

// 6. a closed stdout is a normal end
#[test]
fn item06_closed_stdout_does_not_panic() {
    let mut child = bin()
        .args([
            "simulate",
            "--duration",
            "0.1",
            "--quiet",
            "--json",
            "--excitation",
            "tvms",
        ])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    let o = child.wait_with_output().unwrap();
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    assert!(!stderr(&o).contains("panicked"), "{}", stderr(&o));
}

// 7. nothing prints before every check has passed
#[test]
fn item07_no_output_before_an_error() {
    let d = scratch("i07");
    let o = run(bin()
        .args(["run", "--duration=-1", "--quiet", "--out"])
        .arg(d.join("o")));
    refused(&o, "--duration");
    let t = with_carrier_mesh("nowhere.inp");
    let p = write(&d, "m.toml", &t);
    let o = run(bin()
        .args(["run", "--quiet", "--config"])
        .arg(&p)
        .arg("--out")
        .arg(d.join("o")));
    refused(&o, "does not exist");
    assert!(!d.join("o").exists());
}

// 8. config refuses what later commands would refuse
#[test]
fn item08_config_refuses_what_later_fails() {
    let d = scratch("i08");
    for (from, to, needle) in [
        ("blades = 3", "blades = 0", "turbine.blades"),
        (
            "wind_shear_exponent = 0.1",
            "wind_shear_exponent = nan",
            "NaN",
        ),
        (
            "blade_radius_m = 36.0",
            "blade_radius_m = 1e300",
            "1.000000e300",
        ),
        ("f_max_hz = 10.0", "f_max_hz = inf", "inf"),
        (
            "torsional_stiffness_n_m_per_rad = 3.0e5",
            "torsional_stiffness_n_m_per_rad = 0.0",
            "torsional_stiffness",
        ),
        ("zeta2 = 0.05", "zeta2 = 50.0", "zeta2"),
        ("teeth = 27,", "teeth = 0,", "stages.stage1.sun.teeth"),
        ("teeth = 27,", "teeth = 1,", "stages.stage1.sun.teeth"),
        ("teeth = 27,", "teeth = 1000000,", "stages.stage1.sun.teeth"),
        ("teeth = 48,", "teeth = 2147483648,", "teeth"),
        ("z_m = 0.6", "z_m = nan", "NaN"),
        ("dt_s = 5.0e-5", "dt_s = 1.0", "dt"),
        ("duration_s = 10.0", "duration_s = 1e12", "duration"),
        ("harmonics = 100", "harmonics = 1", "harmonics"),
        ("intensity = 0.12", "intensity = 1.0", "intensity"),
    ] {
        let p = write(&d, "bad.toml", &edited(from, to));
        let o = run(bin().args(["config", "--config"]).arg(&p));
        refused(&o, needle);
    }
}

// 9. nonsense is refused with a word
#[test]
fn item09_nonsense_is_refused() {
    let d = scratch("i09");
    for (from, to, needle) in [
        ("zeta1 = 0.02", "zeta1 = 1.0", "over-critical"),
        ("radius_m = 0.86", "radius_m = 0.5", "inside the planets"),
        ("z_m = -2.4", "z_m = 1000.0", "outside shaft main"),
        (
            "at = \"stage1.carrier\"              #",
            "at = \"stage1.carrier\"\nz_m = 0.21 #",
            "give no z_m",
        ),
        ("pitch_deg = 2.0", "pitch_deg = 1e6", "pitch_deg"),
    ] {
        let p = write(&d, "bad.toml", &edited(from, to));
        refused(&run(bin().args(["config", "--config"]).arg(&p)), needle);
    }
    let o = run(bin().args(["simulate", "--excitation", ""]));
    assert_eq!(code(&o), 2, "{}", stderr(&o));
    let bow = write(&d, "bow.inp", BOW_TIE_INP);
    refused(&run(bin().arg("fe-modal").arg(&bow)), "self-crossing");
}

/// One S8 element whose corners 3 and 4 are swapped (a bow-tie).
const BOW_TIE_INP: &str = "*NODE
1, 0, 0, 0
2, 1, 0, 0
3, 0, 1, 0
4, 1, 1, 0
5, 0.5, 0, 0
6, 0.5, 0.5, 0
7, 0.5, 1, 0
8, 0.5, 0.5, 0.001
*ELEMENT, TYPE=S8, ELSET=PLATE
1, 1, 2, 3, 4, 5, 6, 7, 8
*MATERIAL, NAME=STEEL
*ELASTIC
2.1e11, 0.3
*DENSITY
7850
*SHELL SECTION, ELSET=PLATE, MATERIAL=STEEL
0.01
*BOUNDARY
1, 1, 6
";

// 10. messages say what is wrong
#[test]
fn item10_messages_name_the_problem() {
    let d = scratch("i10");
    let p = write(&d, "bad.toml", &edited("z_m = 0.6", "z_m = nan"));
    let o = run(bin().args(["config", "--config"]).arg(&p));
    refused(&o, "stages.stage2.z_m = NaN");
    assert!(!stderr(&o).contains("coincide"));
    let mesh_dir = d.join("adir.inp");
    std::fs::create_dir_all(&mesh_dir).unwrap();
    let t = with_carrier_mesh("adir.inp");
    let p = write(&d, "dir.toml", &t);
    refused(
        &run(bin().args(["config", "--config"]).arg(&p)),
        "a directory",
    );
    let f = write(&d, "afile", "x");
    refused(&run(bin().args(["modal", "--vtk"]).arg(&f)), "--vtk");
    let p = write(
        &d,
        "fine.toml",
        &edited("max_element_m = 0.15", "max_element_m = 0.001"),
    );
    refused(
        &run(bin().args(["config", "--config"]).arg(&p)),
        "max_element_m = 0.001",
    );
    let o = run(bin().args(["sweep", "--rpm", "5:6:inf"]));
    assert_eq!(code(&o), 2);
    assert!(stderr(&o).contains("not a finite number"), "{}", stderr(&o));
    // the suggested time step passes the check it is suggested for
    let o = run(sweep(&d.join("s"), "20:40:10", "0.04").args(["--dt", "1e-4"]));
    refused(&o, "use --dt");
    let e = stderr(&o);
    let dt = e
        .split("use --dt ")
        .nth(1)
        .unwrap()
        .split_whitespace()
        .next()
        .unwrap();
    ok(&run(
        sweep(&d.join("s"), "20:40:10", "0.04").args(["--dt", dt])
    ));
}

// 11. no debris of interrupted runs
#[test]
fn item11_stale_temporaries_are_removed() {
    let d = scratch("i11");
    // a temporary folder of a dead process (PID above Linux's pid_max)
    let stale = d.join(".o.partial-4194304");
    std::fs::create_dir_all(&stale).unwrap();
    write(&stale, "timeseries.csv", "half");
    ok(&run(&mut simulate(&d.join("o"))));
    if Path::new("/proc/self").exists() {
        assert!(!stale.exists());
    }
    // fe-modal --vtk writes its folder whole: only the result and the manifest
    let inp = write(&d, "plate.inp", PLATE_INP);
    let vt = d.join("vt");
    let o = run(bin()
        .arg("fe-modal")
        .arg(&inp)
        .args(["--modes", "3", "--json", "--vtk"])
        .arg(&vt));
    ok(&o);
    let mut names: Vec<String> = std::fs::read_dir(&vt)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(names, [".flexdrive-manifest.json", "modes.vtu"]);
    let left = std::fs::read_dir(&d)
        .unwrap()
        .filter(|e| {
            e.as_ref()
                .unwrap()
                .file_name()
                .to_string_lossy()
                .contains("partial")
        })
        .count();
    assert_eq!(left, 0);
}

/// A clamped square S8 plate of 2 × 2 elements.
const PLATE_INP: &str = "*NODE
1, 0, 0, 0
2, 0.5, 0, 0
3, 1, 0, 0
4, 0, 0.5, 0
5, 1, 0.5, 0
6, 0, 1, 0
7, 0.5, 1, 0
8, 1, 1, 0
*ELEMENT, TYPE=S8, ELSET=PLATE
1, 1, 3, 8, 6, 2, 5, 7, 4
*MATERIAL, NAME=STEEL
*ELASTIC
2.1e11, 0.3
*DENSITY
7850
*SHELL SECTION, ELSET=PLATE, MATERIAL=STEEL
0.01
*BOUNDARY
1, 1, 6
2, 1, 6
3, 1, 6
";

// 12. usage errors exit 2, before any model is built
#[test]
fn item12_usage_errors_exit_2() {
    for args in [
        &["sweep", "--shard", "abc"][..],
        &["sweep", "--shard", "3/2"],
        &["sweep", "--rpm", "abc"],
        &["campbell", "--rpm", "abc"],
        &["simulate", "--excitation", "foo"],
        &["simulate", "--excitation", ""],
        &["simulate", "--rpm", "abc"],
        &["campbell", "--modes", "0"],
        &["modal", "--modes", "0"],
        &["sweep", "--jobs", "0"],
    ] {
        let o = run(bin().args(args));
        assert_eq!(code(&o), 2, "{args:?}: {}", stderr(&o));
        assert!(o.stdout.is_empty());
    }
}

/// Leaves of the default description that hold numbers, as TOML paths.
fn numeric_leaves(v: &toml::Value, at: &str, out: &mut Vec<String>) {
    match v {
        toml::Value::Table(t) => {
            for (k, x) in t {
                numeric_leaves(
                    x,
                    &format!("{at}{}{k}", if at.is_empty() { "" } else { "." }),
                    out,
                );
            }
        }
        toml::Value::Array(a) => {
            for (i, x) in a.iter().enumerate() {
                numeric_leaves(x, &format!("{at}[{i}]"), out);
            }
        }
        toml::Value::Integer(_) | toml::Value::Float(_) => out.push(at.to_string()),
        _ => {}
    }
}

fn leaf<'a>(v: &'a mut toml::Value, path: &str) -> &'a mut toml::Value {
    let mut cur = v;
    for part in path.split('.') {
        let (name, idx) = match part.split_once('[') {
            Some((n, rest)) => (n, Some(rest.trim_end_matches(']'))),
            None => (part, None),
        };
        cur = cur.get_mut(name).unwrap();
        if let Some(rest) = idx {
            for i in rest.split("][") {
                cur = cur.get_mut(i.parse::<usize>().unwrap()).unwrap();
            }
        }
    }
    cur
}

/// Replacement values of a number: edge cases and scalings.
fn mutate(old: &toml::Value, choice: usize) -> toml::Value {
    let x = old
        .as_float()
        .or(old.as_integer().map(|i| i as f64))
        .unwrap();
    let f = [
        0.0,
        -1.0,
        1e300,
        f64::NAN,
        f64::INFINITY,
        1e-9,
        x * 10.0,
        x * 0.1,
        x * 1.5,
        x * 0.7,
    ][choice];
    match old {
        toml::Value::Integer(_) if f.is_finite() && f.abs() < 9e18 => {
            toml::Value::Integer(f as i64)
        }
        _ => toml::Value::Float(f),
    }
}

/// The property tests' case count: `PROPTEST_CASES` when set (a longer
/// search, e.g. 200 before a release), else `default` (CI).
fn cases_or(default: u32) -> u32 {
    std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: cases_or(8), failure_persistence: None, ..ProptestConfig::default() })]
    /// A description that passes the validation pass is simulated (0.02 s,
    /// reduced model); one that does not is refused by it: never accepted
    /// by `config` and refused later.
    #[test]
    fn accepted_descriptions_simulate(pick in 0usize..10_000, choice in 0usize..10) {
        use drivetrain::config::LoadedConfig;
        let mut v: toml::Value = toml::from_str(&default_text()).unwrap();
        let mut leaves = Vec::new();
        numeric_leaves(&v, "", &mut leaves);
        let path = leaves[pick % leaves.len()].clone();
        let l = leaf(&mut v, &path);
        *l = mutate(l, choice);
        let d = scratch(&format!("prop-{pick}-{choice}"));
        let p = write(&d, "m.toml", &toml::to_string(&v).unwrap());
        let Ok(cfg) = LoadedConfig::load(Some(&p)) else {
            return Ok(());
        };
        let mut o = drivetrain::simulate::SimOptions::from_config(
            &cfg.model,
            drivetrain::simulate::ExcitationSet::ALL,
        );
        o.duration_s = 0.02;
        o.skip_s = 0.005;
        let r = drivetrain::model::Drivetrain::build(&cfg)
            .and_then(|dt| dt.model(drivetrain::model::ModelKind::Reduced).map(|m| (dt, m)))
            .and_then(|(dt, m)| drivetrain::simulate::simulate(&dt, &m, &o, &mut |_| {}));
        prop_assert!(r.is_ok(), "{path} = {:?} accepted by config, refused later: {:?}", leaf(&mut v, &path), r.err());
        let _ = std::fs::remove_dir_all(&d);
    }
}
