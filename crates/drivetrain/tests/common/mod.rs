//! Helpers shared by the end-to-end tests of the `drivetrain` binary.
#![allow(dead_code)]
use std::path::PathBuf;
use std::process::{Command, Output};

/// The built `drivetrain` binary.
pub fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_drivetrain"))
}

/// A fresh scratch folder `drivetrain-<suite>-<pid>-<name>` in the temp dir.
pub fn scratch(suite: &str, name: &str) -> PathBuf {
    let dir =
        std::env::temp_dir().join(format!("drivetrain-{suite}-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// The one line of JSON a successful command printed.
pub fn json(out: &Output) -> serde_json::Value {
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let s = String::from_utf8(out.stdout.clone()).unwrap();
    assert_eq!(s.trim().lines().count(), 1, "exactly one line of JSON: {s}");
    serde_json::from_str(s.trim()).unwrap()
}

/// Two JSON values equal in structure, strings and booleans, and in every
/// number to 1e-12 relative: two processes may differ in the last bit
/// because the SIMD kernels of the dense linear algebra (faer/gemm) split
/// a product differently for differently aligned buffers. `at` names the
/// place in failure messages.
pub fn assert_json_close(x: &serde_json::Value, y: &serde_json::Value, at: &str) {
    use serde_json::Value;
    match (x, y) {
        (Value::Object(p), Value::Object(q)) => {
            assert_eq!(p.len(), q.len(), "{at}");
            for (k, v) in p {
                assert_json_close(v, &q[k], &format!("{at}.{k}"));
            }
        }
        (Value::Array(p), Value::Array(q)) => {
            assert_eq!(p.len(), q.len(), "{at}");
            for (i, (v, w)) in p.iter().zip(q).enumerate() {
                assert_json_close(v, w, &format!("{at}[{i}]"));
            }
        }
        (Value::Number(p), Value::Number(q)) => {
            let (p, q) = (p.as_f64().unwrap(), q.as_f64().unwrap());
            assert!(
                (p - q).abs() <= 1e-12 * p.abs().max(q.abs()),
                "{at}: {p} vs {q}"
            );
        }
        _ => assert_eq!(x, y, "{at}"),
    }
}

/// The result files `DIR/<sub>/<prefix>*.json` of a resumable batch (sweep
/// speeds, lifetime cases) with their text, sorted by name.
pub fn result_files(dir: &std::path::Path, sub: &str, prefix: &str) -> Vec<(String, String)> {
    let mut v: Vec<(String, String)> = std::fs::read_dir(dir.join(sub))
        .map(|rd| {
            rd.filter_map(|e| e.ok())
                .filter(|e| {
                    let n = e.file_name().to_string_lossy().into_owned();
                    n.starts_with(prefix) && n.ends_with(".json")
                })
                .map(|e| {
                    (
                        e.file_name().to_string_lossy().into_owned(),
                        std::fs::read_to_string(e.path()).unwrap_or_default(),
                    )
                })
                .collect()
        })
        .unwrap_or_default();
    v.sort();
    v
}
