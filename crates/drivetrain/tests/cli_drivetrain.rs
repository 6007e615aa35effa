//! End-to-end tests of the drive-train commands (`config`, `modal`, `gears`,
//! `simulate`, `run`) through the built binary: JSON contracts and the
//! refusal of bad descriptions before any computing, without leaving an
//! output folder behind.
mod common;
use common::{bin, json};

use std::path::Path;
use std::process::Command;

fn scratch(name: &str) -> std::path::PathBuf {
    common::scratch("e2e", name)
}

fn default_text() -> String {
    let out = bin().args(["config", "--print-default"]).output().unwrap();
    assert!(out.status.success());
    String::from_utf8(out.stdout).unwrap()
}

/// Run `simulate` on a modified description and expect a refusal whose
/// message contains `needle`, with nothing on stdout and no output folder.
fn refused(name: &str, text: &str, extra: &[&str], needle: &str) {
    let dir = scratch(name);
    let cfg = dir.join("model.toml");
    std::fs::write(&cfg, text).unwrap();
    let out_dir = dir.join("out");
    let out = bin()
        .arg("simulate")
        .arg("--config")
        .arg(&cfg)
        .args(["--duration", "0.01", "--quiet", "--out"])
        .arg(&out_dir)
        .args(extra)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{name}: {err}");
    assert!(out.stdout.is_empty(), "{name}: stdout not empty");
    assert!(err.contains(needle), "{name}: `{needle}` not in: {err}");
    assert!(!out_dir.exists(), "{name}: output folder left behind");
    let leftovers: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .filter_map(|e| e.ok())
        .map(|e| e.file_name())
        .collect();
    assert_eq!(leftovers.len(), 1, "{name}: stray files {leftovers:?}");
}

#[test]
fn printed_default_round_trips() {
    let dir = scratch("roundtrip");
    let p = dir.join("m.toml");
    std::fs::write(&p, default_text()).unwrap();
    let print_back = |p: &Path| {
        let out = bin().arg("config").arg("--config").arg(p).output().unwrap();
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        String::from_utf8(out.stdout).unwrap()
    };
    let back = print_back(&p);
    // every value of the printed default survives, value by value
    let original: toml::Value = toml::from_str(&default_text()).unwrap();
    let printed: toml::Value = toml::from_str(&back).unwrap();
    let mut compared = 0;
    same_leaves("", &original, &printed, &mut compared);
    assert!(compared > 50, "only {compared} values compared");
    // and printing the printed description again changes nothing
    let p2 = dir.join("m2.toml");
    std::fs::write(&p2, &back).unwrap();
    assert_eq!(print_back(&p2), back);
}

/// Assert that every leaf of `a` is in `b` with the same value (numbers
/// bit-equal after the round trip); counts the leaves compared.
fn same_leaves(path: &str, a: &toml::Value, b: &toml::Value, n: &mut usize) {
    match a {
        toml::Value::Table(t) => {
            for (k, v) in t {
                let bv = b
                    .get(k)
                    .unwrap_or_else(|| panic!("{path}.{k} lost in the round trip"));
                same_leaves(&format!("{path}.{k}"), v, bv, n);
            }
        }
        toml::Value::Array(x) => {
            let y = b
                .as_array()
                .unwrap_or_else(|| panic!("{path}: not an array after the round trip"));
            assert_eq!(x.len(), y.len(), "{path}: length");
            for (i, (u, v)) in x.iter().zip(y).enumerate() {
                same_leaves(&format!("{path}[{i}]"), u, v, n);
            }
        }
        toml::Value::Integer(i) if b.is_float() => {
            assert_eq!(*i as f64, b.as_float().unwrap(), "{path}");
            *n += 1;
        }
        _ => {
            assert_eq!(a, b, "{path}");
            *n += 1;
        }
    }
}

#[test]
fn unknown_key_is_refused_with_its_line() {
    let text = default_text().replace("overhang_m = 5.0", "overhang_m = 5.0\noverhang_ft = 16.4");
    let line = text
        .lines()
        .position(|l| l.starts_with("overhang_ft"))
        .unwrap()
        + 1;
    refused("unknown", &text, &[], &format!("model.toml:{line}:"));
}

#[test]
fn negative_stiffness_is_refused() {
    let text = default_text().replacen("stiffness = [4.0e9,", "stiffness = [-4.0e9,", 1);
    refused("negative", &text, &[], "planet_bearing: stiffness[0]");
}

#[test]
fn floating_planet_bearing_is_refused() {
    // a zero tilt entry about the axis the helix does not hold diverged at
    // step 0 (10⁹ m); zero in the axial and spin entries is allowed
    let text = default_text().replacen(
        "stiffness = [4.0e9, 4.0e9, 1.0e9, 5.0e8, 5.0e8, 0.0]",
        "stiffness = [4.0e9, 4.0e9, 1.0e9, 5.0e8, 0.0, 0.0]",
        1,
    );
    refused(
        "tilt",
        &text,
        &[],
        "planet_bearing.stiffness[4] = 0 is outside",
    );
}

#[test]
fn assembly_condition_is_refused() {
    let text = default_text().replace("planets = 3 ", "planets = 4 ");
    refused("assembly", &text, &[], "assembly condition");
}

/// The description with stage 1's generated carrier replaced by a user mesh.
fn with_carrier_mesh(text: &str, path: &str) -> String {
    text.lines()
        .map(|l| {
            if l.starts_with("carrier = { generated") {
                format!("carrier = {{ mesh = {path:?} }}")
            } else {
                l.to_string()
            }
        })
        .collect::<Vec<_>>()
        .join("\n")
}

#[test]
fn missing_mesh_file_is_refused() {
    let text = with_carrier_mesh(&default_text(), "no-such-carrier.inp");
    refused("nomesh", &text, &[], "no-such-carrier.inp does not exist");
}

#[test]
fn missing_node_set_is_refused() {
    let dir = scratch("nodeset-mesh");
    // a one-element S8 mesh without the carrier's node sets
    let inp = "*NODE\n1,0,0,0\n2,1,0,0\n3,1,1,0\n4,0,1,0\n5,0.5,0,0\n6,1,0.5,0\n7,0.5,1,0\n8,0,0.5,0\n\
               *ELEMENT, TYPE=S8, ELSET=P\n1,1,2,3,4,5,6,7,8\n*MATERIAL, NAME=STEEL\n*ELASTIC\n2.1e11,0.3\n\
               *DENSITY\n7850\n*SHELL SECTION, ELSET=P, MATERIAL=STEEL\n0.05\n";
    let mesh = dir.join("carrier.inp");
    std::fs::write(&mesh, inp).unwrap();
    let text = with_carrier_mesh(&default_text(), &mesh.display().to_string());
    refused("nodeset", &text, &[], "no node set BORE_A");
}

#[test]
fn coarse_time_step_is_refused() {
    refused("coarse", &default_text(), &["--dt", "5e-4"], "too coarse");
}

#[test]
fn gears_json_has_the_mesh_frequencies() {
    let v = json(&bin().args(["gears", "--json"]).output().unwrap());
    let f = v["stages"][1]["mesh_frequency_hz"].as_f64().unwrap();
    assert!((f - 165.6296).abs() < 1e-3, "{f}");
    let meshes: usize = v["stages"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s["meshes"].as_array().unwrap().len())
        .sum();
    assert_eq!(meshes, 8);
    assert_eq!(v["stages"][1]["meshes"][0]["name"], "gear1-gear2");
    let r = v["ratio"].as_f64().unwrap();
    assert!(
        (r - (1.0 + 123.0 / 27.0) * 104.0 / 23.0 * 98.0 / 25.0).abs() < 1e-9,
        "{r}"
    );
}

#[test]
fn modal_json_both_models_with_mac() {
    let v = json(
        &bin()
            .args(["modal", "--json", "--model", "both", "--modes", "6"])
            .output()
            .unwrap(),
    );
    assert_eq!(v["model"], "reduced");
    let f: Vec<f64> = v["frequencies_hz"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    assert_eq!(f.len(), 6);
    assert!(f.windows(2).all(|w| w[0] <= w[1]));
    for p in v["mac_pairing"].as_array().unwrap() {
        // reduction error of the retained modes: see validation case drivetrain-paper-1p5mw
        assert!(p["mac"].as_f64().unwrap() > 0.95);
        assert!(p["relative_difference"].as_f64().unwrap().abs() < 5e-3);
    }
}

#[test]
fn simulate_writes_a_complete_folder_and_one_json_object() {
    let dir = scratch("sim");
    let out_dir = dir.join("res");
    let v = json(
        &bin()
            .args([
                "simulate",
                "--excitation",
                "tvms,ts",
                "--duration",
                "0.5",
                "--json",
                "--quiet",
                "--out",
            ])
            .arg(&out_dir)
            .output()
            .unwrap(),
    );
    assert_eq!(v["excitation"], "tvms,ts");
    let ch = &v["channels"]["gear4.theta_z"];
    assert!(ch["amplitude"].as_f64().unwrap() > 0.0);
    assert!(
        v["channels"]["mesh.gear1-gear2.force"]["mean"]
            .as_f64()
            .unwrap()
            > 1e5
    );
    for f in [
        "timeseries.csv",
        "spectra.csv",
        "summary.json",
        "gear4_theta_z.png",
        "gear4_theta_z.svg",
        "gear4_theta_z_spectrum.png",
        "gear4_theta_z_spectrum.svg",
    ] {
        assert!(Path::new(&out_dir).join(f).is_file(), "{f} missing");
    }
    let header = std::fs::read_to_string(out_dir.join("timeseries.csv")).unwrap();
    let header = header.lines().next().unwrap().to_string();
    assert!(header.starts_with("time_s,sun.x,"), "{header}");
    assert!(header.contains("mesh.planet3-ring.force"));
    // the time plot and the spectrum with its mesh-harmonic marks
    assert_eq!(common::assert_plots_readable(&out_dir), 2);
    let spectrum = std::fs::read_to_string(out_dir.join("gear4_theta_z_spectrum.svg")).unwrap();
    for mark in ["f_p", "f_e12", "2 f_e12", "f_e34"] {
        assert!(
            spectrum.contains(&format!(">\n{mark}\n</text>")),
            "{mark} not marked"
        );
    }
}

fn sweep_cmd(out: &Path) -> Command {
    let mut c = bin();
    c.args([
        "sweep",
        "--rpm",
        "14:18:0.5",
        "--duration",
        "0.3",
        "--skip",
        "0.1",
        "--jobs",
        "1",
        "--json",
        "--quiet",
        "--out",
    ])
    .arg(out);
    c
}

fn speed_files(dir: &Path) -> Vec<(String, String)> {
    common::result_files(dir, "speeds", "rpm_")
}

/// The same speeds with the same results (numbers to 1e-12 relative,
/// [`common::assert_json_close`]).
fn same_results(a: &[(String, String)], b: &[(String, String)]) {
    assert_eq!(
        a.iter().map(|x| &x.0).collect::<Vec<_>>(),
        b.iter().map(|x| &x.0).collect::<Vec<_>>()
    );
    for ((name, ta), (_, tb)) in a.iter().zip(b) {
        let va: serde_json::Value = serde_json::from_str(ta).unwrap();
        let vb: serde_json::Value = serde_json::from_str(tb).unwrap();
        common::assert_json_close(&va, &vb, name);
    }
}

#[test]
fn interrupted_sweep_resumes_and_matches_an_uninterrupted_one() {
    let dir = scratch("resume");
    let full = dir.join("uninterrupted");
    let v = json(&sweep_cmd(&full).output().unwrap());
    assert_eq!(v["computed"].as_array().unwrap().len(), 9);
    let reference = speed_files(&full);
    assert_eq!(reference.len(), 9);
    // six amplitude plots, their peaks with the crossings that explain them
    assert_eq!(common::assert_plots_readable(&full), 6);
    let peaks = std::fs::read_to_string(full.join("sweep_peaks.csv")).unwrap();
    let mut explained = 0;
    for row in peaks.lines().skip(1) {
        let c: Vec<&str> = row.split(',').collect();
        assert_eq!(c.len(), 7, "{row}");
        if !c[6].is_empty() {
            // within one 0.5 rpm step (or 1 % of the speed) of the peak
            let (peak, at): (f64, f64) = (c[1].parse().unwrap(), c[6].parse().unwrap());
            assert!((peak - at).abs() <= 0.5f64.max(0.01 * peak), "{row}");
            explained += 1;
        }
    }
    assert!(
        explained > 0,
        "no sweep peak explained by a crossing:\n{peaks}"
    );
    // start again elsewhere and kill it (SIGKILL) once some speeds are done
    let part = dir.join("interrupted");
    let mut child = sweep_cmd(&part)
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    let t0 = std::time::Instant::now();
    loop {
        let n = speed_files(&part).len();
        if n >= 2 || t0.elapsed().as_secs() > 300 {
            break;
        }
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    let done_before: Vec<String> = speed_files(&part).into_iter().map(|f| f.0).collect();
    assert!(
        !done_before.is_empty() && done_before.len() < 9,
        "killed after {} speeds",
        done_before.len()
    );
    // no half-written file: every file present parses
    for (name, text) in speed_files(&part) {
        assert!(
            serde_json::from_str::<serde_json::Value>(&text).is_ok(),
            "{name} is not complete"
        );
    }
    let v = json(&sweep_cmd(&part).output().unwrap());
    let computed: Vec<f64> = v["computed"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    let skipped: Vec<f64> = v["skipped"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    assert_eq!(
        skipped.len(),
        done_before.len(),
        "finished speeds are skipped"
    );
    assert_eq!(
        computed.len() + skipped.len(),
        9,
        "every speed exactly once"
    );
    for c in &computed {
        assert!(!skipped.contains(c));
    }
    same_results(&speed_files(&part), &reference);
    assert!(part.join("sweep.csv").is_file());
}

#[test]
fn shards_merge_into_the_whole_sweep() {
    let dir = scratch("shards");
    let whole = dir.join("whole");
    json(&sweep_cmd(&whole).output().unwrap());
    let mut shard_dirs = Vec::new();
    for i in 0..3 {
        let d = dir.join(format!("shard{i}"));
        let v = json(
            &sweep_cmd(&d)
                .args(["--shard", &format!("{i}/3")])
                .output()
                .unwrap(),
        );
        assert_eq!(v["owned"].as_u64().unwrap(), 3);
        shard_dirs.push(d);
    }
    let merged = dir.join("merged");
    let out = bin()
        .arg("merge")
        .args(&shard_dirs)
        .arg("--out")
        .arg(&merged)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    same_results(&speed_files(&merged), &speed_files(&whole));
}

#[test]
fn excitations_json_has_amplitudes_and_ranking() {
    let v = json(
        &bin()
            .args(["excitations", "--duration", "12", "--skip", "1", "--json"])
            .output()
            .unwrap(),
    );
    let amp = |k: &str| v["amplitudes_rad"][k].as_f64().unwrap();
    // every source moves gear 4 (heave only a little: through the hub's
    // height in the sheared wind), and no amplitude is NaN or infinite
    for k in ["tvms", "wt", "ws", "ts", "pitch", "surge", "heave", "all"] {
        let a = amp(k);
        assert!(a > 0.0 && a.is_finite(), "{k}: {a}");
    }
    // the ranking lists the seven single sources once each, largest first
    let ranking: Vec<&str> = v["ranking"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_str().unwrap())
        .collect();
    let mut sorted = ranking.clone();
    sorted.sort();
    assert_eq!(
        sorted,
        ["heave", "pitch", "surge", "ts", "tvms", "ws", "wt"]
    );
    for w in ranking.windows(2) {
        assert!(amp(w[0]) >= amp(w[1]), "{ranking:?}");
    }
    let y = v["heave_absolute_amplitudes"]["gear4.y"].as_f64().unwrap();
    // absolute vertical motion under heave = the 0.3 m heave amplitude (paper
    // Table 4); 11 s after the transient hold more than one 0.1 Hz period
    assert!((y - 0.3).abs() < 1e-3, "{y}");
}

#[test]
fn campbell_lists_crossings() {
    let dir = scratch("campbell");
    let v = json(
        &bin()
            .args(["campbell", "--rpm", "5:20", "--json", "--out"])
            .arg(dir.join("c"))
            .output()
            .unwrap(),
    );
    assert_eq!(common::assert_plots_readable(&dir.join("c")), 1);
    let cr = v["crossings"].as_array().unwrap();
    assert!(!cr.is_empty());
    for c in cr {
        let r = c["rpm"].as_f64().unwrap();
        assert!((5.0..=20.0).contains(&r));
    }
}

/// The columns of a CSV written by `simulate` (header, then one vector per
/// column; the shortest round-trip numbers parse back exactly).
fn csv_columns(path: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header: Vec<String> = lines.next().unwrap().split(',').map(String::from).collect();
    let mut cols = vec![Vec::new(); header.len()];
    for l in lines {
        for (c, v) in cols.iter_mut().zip(l.split(',')) {
            c.push(v.parse::<f64>().unwrap());
        }
    }
    (header, cols)
}

#[test]
fn every_series_format_reads_back_the_written_values() {
    let dir = scratch("formats");
    let out_dir = dir.join("res");
    let out = bin()
        .args([
            "simulate",
            "--excitation",
            "tvms,ts",
            "--duration",
            "0.2",
            "--quiet",
            "--format",
            "csv,npy,outb",
            "--out",
        ])
        .arg(&out_dir)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let (names, cols) = csv_columns(&out_dir.join("timeseries.csv"));
    assert!(names.len() > 100, "{} channels", names.len());
    // npy: every channel bit for bit (both are exact)
    let ts = out_dir.join("timeseries");
    let index: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(ts.join("channels.json")).unwrap()).unwrap();
    let listed = index["channels"].as_array().unwrap();
    assert_eq!(listed.len(), names.len() - 1);
    let time = fe_core::npy::read_npy(&ts.join("time_s.npy")).unwrap();
    assert_eq!(time.shape, vec![cols[0].len()]);
    assert_eq!(time.data, cols[0]);
    for (entry, (name, col)) in listed.iter().zip(names.iter().zip(&cols).skip(1)) {
        assert_eq!(entry["name"], name.as_str());
        let a = fe_core::npy::read_npy(&ts.join(entry["file"].as_str().unwrap())).unwrap();
        assert_eq!(&a.data, col, "{name}");
    }
    let (_, spectra) = csv_columns(&out_dir.join("spectra.csv"));
    let f = fe_core::npy::read_npy(&out_dir.join("spectra/frequency_hz.npy")).unwrap();
    assert_eq!(f.data, spectra[0]);
    let s = fe_core::npy::read_npy(&out_dir.join("spectra/gear4.theta_z.npy")).unwrap();
    let g4 = names.iter().position(|n| n == "gear4.theta_z").unwrap();
    assert_eq!(s.data, spectra[g4]);
    // outb (int16 codes): every channel within its derived round-trip bound
    // of the exact value (half a code of the channel's range plus the
    // float32 rounding of scale and offset, docs/theory/openfast.md §4)
    let ob = platform::OpenFastOutput::read(out_dir.join("timeseries.outb")).unwrap();
    assert_eq!(ob.channels().len(), names.len());
    let scales = ob.scales().unwrap();
    for (t, u) in ob.times().iter().zip(&cols[0]) {
        // time is stored as float64 start and step: t0 + k dt
        assert!((t - u).abs() <= 1e-12, "time {t} vs {u}");
    }
    for (c, name) in names.iter().enumerate().skip(1) {
        assert_eq!(&ob.channels()[c], name);
        let unit = &ob.units()[c];
        let want = drivetrain::output::channel_unit(name);
        assert_eq!(unit, want, "{name}");
        let bound = scales[c - 1].round_trip_bound();
        let err = ob.columns()[c]
            .iter()
            .zip(&cols[c])
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        assert!(err <= bound, "{name}: {err:e} > {bound:e}");
    }
    assert!(ob.description().contains("excitation tvms,ts"));
}

#[test]
fn unknown_series_format_is_a_usage_error() {
    let dir = scratch("badformat");
    let out = bin()
        .args([
            "simulate",
            "--duration",
            "0.1",
            "--format",
            "csv,hdf5",
            "--out",
        ])
        .arg(dir.join("res"))
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("unknown format 'hdf5'"), "{err}");
    assert!(!dir.join("res").exists());
}

/// The default description with the first stage's carrier replaced by
/// `carrier` (a TOML inline table).
fn with_carrier(carrier: &str) -> String {
    let text = default_text();
    let line = text
        .lines()
        .find(|l| l.starts_with("carrier = { generated"))
        .unwrap()
        .to_string();
    text.replacen(&line, &format!("carrier = {carrier}"), 1)
}

fn modal_frequencies(dir: &Path, name: &str, text: &str) -> Vec<f64> {
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    let v = json(
        &bin()
            .args(["modal", "--modes", "12", "--json", "--config"])
            .arg(&path)
            .output()
            .unwrap(),
    );
    v["frequencies_hz"]
        .as_array()
        .unwrap()
        .iter()
        .map(|f| f.as_f64().unwrap())
        .collect()
}

#[test]
fn gmsh_carrier_gives_the_frequencies_of_its_inp_export() {
    // the whole first-stage carrier meshed by Gmsh (two plates, three webs,
    // 1,961 nodes; validation/tools/gmsh_carrier.py), once as MSH 4.1 and
    // once in Gmsh's own Abaqus export with the same two shell sections
    let dir = scratch("gmsh_carrier");
    let data = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/gmsh_carrier");
    let msh = data.join("carrier.msh");
    let inp = data.join("carrier.inp");
    let sections =
        r#"[{ set = "PLATES", thickness_m = 0.07 }, { set = "WEBS", thickness_m = 0.06 }]"#;
    let a = modal_frequencies(
        &dir,
        "msh.toml",
        &with_carrier(&format!(
            "{{ mesh = {msh:?}, shell_sections = {sections} }}"
        )),
    );
    let b = modal_frequencies(
        &dir,
        "inp.toml",
        &with_carrier(&format!("{{ mesh = {inp:?} }}")),
    );
    assert_eq!(a.len(), 12);
    // the same nodes, elements and sections read by two readers: only the
    // round-off of the eigen solve differs (2.5e-12 measured); a section
    // off by 1 mm, or a node set missing a node, moves modes by far more
    for (k, (x, y)) in a.iter().zip(&b).enumerate() {
        assert!((x - y).abs() <= 1e-9 * y, "mode {}: {x} vs {y}", k + 1);
    }
    // a thickness changes the model: the check above can fail
    let thin = r#"[{ set = "PLATES", thickness_m = 0.069 }, { set = "WEBS", thickness_m = 0.06 }]"#;
    let c = modal_frequencies(
        &dir,
        "thin.toml",
        &with_carrier(&format!("{{ mesh = {msh:?}, shell_sections = {thin} }}")),
    );
    assert!(c.iter().zip(&b).any(|(x, y)| (x - y).abs() > 1e-6 * y));
}

#[test]
fn gmsh_carrier_without_thicknesses_is_refused() {
    let data = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/gmsh_carrier");
    let msh = data.join("carrier.msh");
    refused(
        "msh_no_sections",
        &with_carrier(&format!("{{ mesh = {msh:?} }}")),
        &[],
        "carries no shell thicknesses",
    );
    refused(
        "msh_bad_set",
        &with_carrier(&format!(
            "{{ mesh = {msh:?}, shell_sections = [{{ set = \"PLATE\", thickness_m = 0.07 }}] }}"
        )),
        &[],
        "no element set PLATE (it has: PLATES, WEBS)",
    );
    refused(
        "sections_without_mesh",
        &default_text().replacen(
            "carrier = { generated = {",
            "carrier = { shell_sections = [{ set = \"PLATES\", thickness_m = 0.07 }], generated = {",
            1,
        ),
        &[],
        "shell_sections: only for a user mesh",
    );
}

#[test]
fn reduction_cache_is_reused_and_bad_entries_are_rebuilt() {
    let dir = scratch("cache");
    let cache = dir.join("cache");
    let modal = |extra: &[&str]| {
        let out = bin()
            .args(["modal", "--modes", "12", "--json", "--cache-dir"])
            .arg(&cache)
            .args(extra)
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr).to_string();
        (json(&out)["frequencies_hz"].clone(), err)
    };
    let entries = || -> Vec<std::path::PathBuf> {
        let mut v: Vec<_> = std::fs::read_dir(&cache)
            .map(|r| r.flatten().map(|e| e.path()).collect())
            .unwrap_or_default();
        v.sort();
        v
    };
    // --no-cache neither reads nor writes
    let (uncached, _) = modal(&["--no-cache"]);
    assert!(entries().is_empty());
    // first run: carrier, ring and system reductions stored
    let (first, err) = modal(&[]);
    assert_eq!(first, uncached, "a stored reduction is the computed one");
    assert!(err.is_empty(), "{err}");
    let files = entries();
    assert_eq!(files.len(), 3, "{files:?}");
    // second run: read back, the same frequencies to the last bit
    let stamp: Vec<_> = files
        .iter()
        .map(|f| std::fs::metadata(f).unwrap().modified().unwrap())
        .collect();
    let (again, err) = modal(&[]);
    assert_eq!(again, first);
    assert!(err.is_empty(), "{err}");
    for (f, t) in files.iter().zip(&stamp) {
        assert_eq!(
            std::fs::metadata(f).unwrap().modified().unwrap(),
            *t,
            "rewritten"
        );
    }
    // a corrupted entry (one flipped byte) is detected, reported and rebuilt
    let mut bytes = std::fs::read(&files[0]).unwrap();
    let mid = bytes.len() / 2;
    bytes[mid] ^= 0x01;
    std::fs::write(&files[0], &bytes).unwrap();
    let (rebuilt, err) = modal(&[]);
    assert_eq!(rebuilt, first);
    assert!(
        err.contains("warning: cache entry") && err.contains("rebuilt"),
        "{err}"
    );
    assert_eq!(entries(), files);
    let (_, err) = modal(&[]);
    assert!(err.is_empty(), "the rebuilt entry is sound: {err}");
    // a stale entry (another reduction's file under this key) likewise
    std::fs::copy(&files[1], &files[0]).unwrap();
    let (_, err) = modal(&[]);
    assert!(err.contains("holds the entry of key"), "{err}");
    // a changed description gives new keys, never the old entries
    let text = default_text().replace("plate_thickness_m = 0.07", "plate_thickness_m = 0.071");
    let cfg = dir.join("thicker.toml");
    std::fs::write(&cfg, text).unwrap();
    let (thicker, _) = modal(&["--config", cfg.to_str().unwrap()]);
    assert_ne!(thicker, first);
    assert_eq!(entries().len(), 5, "a new carrier and system entry");
}
