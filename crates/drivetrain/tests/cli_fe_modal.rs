//! End-to-end tests of `drivetrain fe-modal` through the built binary.
use std::path::PathBuf;
use std::process::Command;

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_drivetrain"))
}

fn case(p: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../validation/cases")
        .join(p)
}

fn tmp(name: &str, text: &[u8]) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("drivetrain-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

#[test]
fn json_is_one_object_with_ascending_frequencies() {
    let out = bin()
        .args(["fe-modal", "--json", "--modes", "8"])
        .arg(case("drivetrain-stepped-shaft/model.inp"))
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let stdout = String::from_utf8(out.stdout).unwrap();
    assert_eq!(
        stdout.trim().lines().count(),
        1,
        "exactly one line of JSON: {stdout}"
    );
    let v: serde_json::Value = serde_json::from_str(stdout.trim()).unwrap();
    // 85 nodes × 6 DOFs, node 1 clamped
    assert_eq!(v["dofs"], 84 * 6);
    let f: Vec<f64> = v["frequencies_hz"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    assert_eq!(f.len(), 8);
    assert!(f.windows(2).all(|w| w[0] <= w[1]));
    assert!(f[0] > 50.0 && f[0] < 60.0, "{f:?}");
}

#[test]
fn modes_default_to_the_files_frequency_step_and_table_is_readable() {
    let out = bin()
        .arg("fe-modal")
        .arg(case("drivetrain-stepped-shaft/model.inp"))
        .output()
        .unwrap();
    assert!(out.status.success());
    let s = String::from_utf8(out.stdout).unwrap();
    // *FREQUENCY asks for 12 modes: 12 table rows after the header
    let rows = s
        .lines()
        .filter(|l| {
            l.trim_start()
                .chars()
                .next()
                .is_some_and(|c| c.is_ascii_digit())
        })
        .count();
    assert_eq!(rows, 12, "{s}");
    assert!(s.contains("Sturm check"));
}

#[test]
fn free_free_shaft_reports_rigid_modes_near_zero() {
    let text = "*NODE\n1,0,0,0\n2,0.5,0,0\n3,1,0,0\n4,1.5,0,0\n5,2,0,0\n*ELEMENT,TYPE=B31,ELSET=S\n1,1,2\n2,2,3\n3,3,4\n4,4,5\n\
                *MATERIAL,NAME=ST\n*ELASTIC\n2.1e11,0.3\n*DENSITY\n7850\n*BEAM SECTION,ELSET=S,MATERIAL=ST,SECTION=CIRC\n0.1\n0,1,0\n";
    let p = tmp("free.inp", text.as_bytes());
    let out = bin()
        .args(["fe-modal", "--json", "--modes", "8"])
        .arg(&p)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let f: Vec<f64> = v["frequencies_hz"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    // six rigid-body modes below 0.01 Hz (round-off), then elastic modes above 100 Hz
    assert!(f[..6].iter().all(|x| x.abs() < 0.01), "{f:?}");
    assert!(f[6] > 100.0, "{f:?}");
}

#[test]
fn bad_inputs_give_one_line_errors_with_location_and_exit_1() {
    let cases: &[(&str, &[u8], &str)] = &[
        ("empty.inp", b"", "empty.inp"),
        (
            "garbage.inp",
            &[0u8, 159, 146, 150, 255, 1, 2, 3],
            "garbage.inp",
        ),
        ("nan.inp", b"*NODE\n1, nan, 0, 0\n", "nan.inp:2"),
        ("dup.inp", b"*NODE\n1,0,0,0\n1,1,0,0\n", "dup.inp:3"),
        (
            "missing_node.inp",
            b"*NODE\n1,0,0,0\n*ELEMENT,TYPE=B31,ELSET=S\n1,1,2\n",
            "missing_node.inp:4",
        ),
        (
            "unknown_type.inp",
            b"*NODE\n1,0,0,0\n2,1,0,0\n*ELEMENT,TYPE=C3D8,ELSET=S\n1,1,2\n",
            "unknown_type.inp:4",
        ),
        (
            "bad_e.inp",
            b"*MATERIAL,NAME=M\n*ELASTIC\n-5,0.3\n",
            "bad_e.inp:3",
        ),
    ];
    for (name, text, needle) in cases {
        let p = tmp(name, text);
        let out = bin().arg("fe-modal").arg(&p).output().unwrap();
        assert_eq!(out.status.code(), Some(1), "{name}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(
            err.contains(needle),
            "{name}: stderr does not name {needle}: {err}"
        );
        assert!(!err.contains("panicked"), "{name}: {err}");
        assert!(out.stdout.is_empty(), "{name}: no output on error");
    }
    let out = bin()
        .args(["fe-modal", "/nonexistent/file.inp"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    let out = bin().args(["fe-modal", "--bogus"]).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
}
