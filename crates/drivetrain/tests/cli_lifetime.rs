//! End-to-end tests of `drivetrain lifetime` and `lifetime merge` and of the
//! fatigue outputs of `simulate`: resumption after a kill with nothing lost
//! or computed twice, shards that merge into the whole set, refusals.
mod common;
use common::{assert_json_close, bin, json};

use std::path::Path;
use std::process::Command;

fn scratch(name: &str) -> std::path::PathBuf {
    common::scratch("lifetime", name)
}

/// A small set: 2 bins × 2 seeds of 0.4 s (0.1 s skipped) at a coarse step.
fn lifetime_cmd(out: &Path) -> Command {
    let mut c = bin();
    c.args([
        "lifetime",
        "--wind",
        "10,14",
        "--seeds",
        "2",
        "--duration",
        "0.4",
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

fn case_files(dir: &Path) -> Vec<(String, String)> {
    common::result_files(dir, "cases", "v")
}

fn lifetime_json(dir: &Path) -> serde_json::Value {
    let text = std::fs::read_to_string(dir.join("lifetime.json")).unwrap();
    serde_json::from_str(&text).unwrap()
}

fn strings(v: &serde_json::Value) -> Vec<String> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_str().unwrap().to_string())
        .collect()
}

#[test]
fn a_set_writes_every_component_and_resumes_after_a_kill() {
    let dir = scratch("resume");
    let full = dir.join("uninterrupted");
    let v = json(&lifetime_cmd(&full).output().unwrap());
    assert_eq!(strings(&v["computed"]).len(), 4);
    let reference = lifetime_json(&full);
    let comps = reference["components"].as_array().unwrap();
    // li2019: sun, 3 planets (two flanks each), ring, four parallel gears
    assert!(comps.len() > 10, "{} components", comps.len());
    for c in comps {
        let d = c["damage"].as_f64().unwrap();
        assert!(d.is_finite() && d >= 0.0, "{c}");
    }
    assert!(comps.iter().any(|c| c["kind"] == "bearing"));
    assert!(full.join("lifetime.csv").is_file());
    assert!(full.join("lifetime_damage.png").is_file());
    assert_eq!(common::assert_plots_readable(&full), 1);
    // the same command again computes nothing
    let again = json(&lifetime_cmd(&full).output().unwrap());
    assert!(strings(&again["computed"]).is_empty());
    assert_eq!(strings(&again["skipped"]).len(), 4);

    // start again elsewhere and kill it (SIGKILL) once a case is done
    let part = dir.join("interrupted");
    let mut child = lifetime_cmd(&part)
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    let t0 = std::time::Instant::now();
    while case_files(&part).is_empty() && t0.elapsed().as_secs() < 300 {
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    let before: Vec<String> = case_files(&part).into_iter().map(|f| f.0).collect();
    assert!(
        !before.is_empty() && before.len() < 4,
        "killed after {before:?}"
    );
    for (name, text) in case_files(&part) {
        assert!(
            serde_json::from_str::<serde_json::Value>(&text).is_ok(),
            "{name} is not complete"
        );
    }
    let v = json(&lifetime_cmd(&part).output().unwrap());
    let (computed, skipped) = (strings(&v["computed"]), strings(&v["skipped"]));
    assert_eq!(skipped.len(), before.len(), "finished cases are skipped");
    assert_eq!(computed.len() + skipped.len(), 4, "every case exactly once");
    assert!(computed.iter().all(|c| !skipped.contains(c)));
    assert_json_close(&lifetime_json(&part), &reference, "lifetime");
}

#[test]
fn shards_merge_into_the_whole_set() {
    let dir = scratch("shards");
    let whole = dir.join("whole");
    json(&lifetime_cmd(&whole).output().unwrap());
    let mut shards = Vec::new();
    for i in 0..3 {
        let d = dir.join(format!("shard{i}"));
        let v = json(
            &lifetime_cmd(&d)
                .args(["--shard", &format!("{i}/3")])
                .output()
                .unwrap(),
        );
        assert!(v["lifetime"].is_null(), "a shard writes no lifetime result");
        shards.push(d);
    }
    // a merge of only some shards names what is missing
    let out = bin()
        .args(["lifetime", "merge"])
        .arg(&shards[0])
        .arg("--out")
        .arg(dir.join("partial"))
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("missing"));
    assert!(!dir.join("partial").exists());
    let merged = dir.join("merged");
    let out = bin()
        .args(["lifetime", "merge"])
        .args(&shards)
        .arg("--out")
        .arg(&merged)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_json_close(&lifetime_json(&merged), &lifetime_json(&whole), "lifetime");
    assert_eq!(case_files(&merged).len(), 4);
}

#[test]
fn bad_sets_are_refused_before_computing() {
    let dir = scratch("bad");
    for (args, needle) in [
        (vec!["--wind", "12,8"], "increase"),
        (
            vec!["--wind", "8,12", "--probabilities", "0.5"],
            "2 wind bins",
        ),
        (vec!["--wind", "8,12", "--probabilities", "0.7,0.6"], "sum"),
        (vec!["--weibull", "10"], "A,k"),
        (vec!["--seeds", "0"], "--seeds"),
        (vec!["--design-life", "0"], "--design-life"),
        (vec!["--wind", "40"], "wind"),
    ] {
        let out_dir = dir.join("out");
        let out = bin()
            .arg("lifetime")
            .args(&args)
            .args(["--duration", "0.4", "--skip", "0.1", "--quiet", "--out"])
            .arg(&out_dir)
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{args:?}: {err}");
        assert!(err.contains(needle), "{args:?}: `{needle}` not in {err}");
        assert!(
            case_files(&out_dir).is_empty(),
            "{args:?}: a case was computed"
        );
    }
}

#[test]
fn a_folder_of_another_set_is_refused() {
    let dir = scratch("other");
    let out = dir.join("set");
    json(&lifetime_cmd(&out).output().unwrap());
    let o = lifetime_cmd(&out)
        .args(["--design-life", "25"])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&o.stderr).contains("different run"));
}

#[test]
fn simulate_writes_the_fatigue_outputs() {
    let dir = scratch("simulate");
    let out = dir.join("run");
    let o = bin()
        .args(["simulate", "--duration", "0.4", "--quiet", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let f: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("fatigue.json")).unwrap()).unwrap();
    let meshes = f["meshes"].as_array().unwrap();
    assert_eq!(meshes.len(), 8, "li2019 has 8 meshes");
    for m in meshes {
        for k in ["m3", "m6.6", "m10"] {
            assert!(m["del_n"][k].as_f64().unwrap() > 0.0, "{}", m["name"]);
        }
        assert!(m["pitting_damage"][0].as_f64().unwrap() > 0.0);
        assert!(m["max_contact_stress_mpa"][0].as_f64().unwrap() > 100.0);
    }
    let bearings = f["bearings"].as_array().unwrap();
    assert_eq!(bearings.len(), 12, "9 [[bearings]] and 3 planet bearings");
    for b in bearings {
        assert!(b["l10_h"].as_f64().unwrap() > 0.0, "{b}");
    }
    // a planet bearing carries the sun and ring mesh forces: about twice a
    // mesh's tangential force, at the planet's speed relative to the carrier
    let planet = bearings
        .iter()
        .find(|b| b["name"] == "stage1.planet1")
        .unwrap();
    let mesh_ft = meshes[0]["mean_tangential_force_n"].as_f64().unwrap();
    let p = planet["equivalent_load_n"].as_f64().unwrap();
    assert!(
        (p / (2.0 * mesh_ft) - 1.0).abs() < 0.1,
        "{p} vs 2 x {mesh_ft}"
    );
    let header = std::fs::read_to_string(out.join("timeseries.csv")).unwrap();
    let header = header.lines().next().unwrap();
    assert!(
        header.contains("bearing.main-front.force_radial"),
        "{header}"
    );
    let loads = std::fs::read_to_string(out.join("fatigue_loads.csv")).unwrap();
    assert!(loads.starts_with("mesh,ft_lo_n,ft_hi_n,time_s,cycles_gear1\n"));
}
