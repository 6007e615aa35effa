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

/// Every SVG plot in `dir` is readable: the tick labels of each axis (the
/// texts plotters right-aligns at one x, the y ticks, or centres at one y,
/// the x ticks, in the tick font) are distinct, and the plot has at least
/// two ticks on each of its axes. Returns how many plots were checked.
pub fn assert_plots_readable(dir: &std::path::Path) -> usize {
    use std::collections::BTreeMap;
    let mut checked = 0;
    for e in std::fs::read_dir(dir).unwrap().flatten() {
        let path = e.path();
        if path.extension().is_none_or(|x| x != "svg") {
            continue;
        }
        let svg = std::fs::read_to_string(&path).unwrap().replace('\n', " ");
        // (anchor, shared coordinate, font size) -> labels
        let mut axes: BTreeMap<(String, String, String), Vec<String>> = BTreeMap::new();
        for t in svg.split("<text").skip(1) {
            let Some(end) = t.find('>') else { continue };
            let (attrs, rest) = (&t[..end], &t[end + 1..]);
            let Some(close) = rest.find("</text>") else {
                continue;
            };
            let attr = |name: &str| -> String {
                attrs
                    .split(&format!(" {name}=\""))
                    .nth(1)
                    .and_then(|v| v.split('"').next())
                    .unwrap_or("")
                    .to_string()
            };
            let anchor = attr("text-anchor");
            if attrs.contains("rotate(") {
                continue; // the y-axis description
            }
            let shared = match anchor.as_str() {
                "end" => attr("x"),
                "middle" => attr("y"),
                _ => continue,
            };
            let label = rest[..close].trim();
            if label.is_empty() {
                continue; // plotters' blank labels between categories
            }
            axes.entry((anchor, shared, attr("font-size")))
                .or_default()
                .push(label.to_string());
        }
        let ticks: Vec<&Vec<String>> = axes.values().filter(|v| v.len() >= 2).collect();
        for labels in &ticks {
            let mut s = labels.to_vec();
            s.sort();
            s.dedup();
            assert_eq!(
                s.len(),
                labels.len(),
                "{}: repeated tick labels {labels:?}",
                path.display()
            );
        }
        let has = |a: &str| axes.iter().any(|(k, v)| k.0 == a && v.len() >= 2);
        assert!(
            has("end") && has("middle"),
            "{}: an axis without ticks: {axes:?}",
            path.display()
        );
        checked += 1;
    }
    checked
}
