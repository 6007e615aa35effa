//! The `inp-check` binary: one-line error with file:line and a non-zero exit.

use std::process::Command;

fn run(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_inp-check"))
        .args(args)
        .output()
        .unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn good_file_exits_zero_with_summary_and_warnings() {
    let f = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/frame.inp");
    let vtu = std::env::temp_dir().join(format!("fe-io-cli-{}.vtu", std::process::id()));
    let (code, out, err) = run(&[f, "--vtu", vtu.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("7 nodes, 6 elements"), "{out}");
    assert!(err.contains("frame.inp:1: warning: *HEADING"), "{err}");
    assert!(vtu.exists());
    let _ = std::fs::remove_file(vtu);
}

#[test]
fn bad_files_exit_nonzero_with_one_line() {
    let dir = std::env::temp_dir().join(format!("fe-io-cli-bad-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let cases: [(&str, &[u8], &str); 4] = [
        ("empty.inp", b"", "empty.inp:1: empty input"),
        (
            "nan.inp",
            b"*NODE\n1, nan, 0, 0\n",
            "nan.inp:2: node 1 x coordinate is not finite",
        ),
        (
            "bin.inp",
            b"\x7fELF\x02\x01\x01\x00\x00",
            "bin.inp:1: not a text file",
        ),
        (
            "type.inp",
            b"*NODE\n1,0,0,0\n*ELEMENT, TYPE=C3D20R\n",
            "type.inp:3: unsupported element type",
        ),
    ];
    for (name, bytes, want) in cases {
        let p = dir.join(name);
        std::fs::write(&p, bytes).unwrap();
        let (code, out, err) = run(&[p.to_str().unwrap()]);
        assert_eq!(code, 1, "{name}: {err}");
        assert!(out.is_empty());
        assert_eq!(err.lines().count(), 1, "{err}");
        assert!(err.contains(want), "{name}: {err}");
    }
    let _ = std::fs::remove_dir_all(&dir);
    assert_eq!(run(&[]).0, 2);
}
