//! CalculiX accepts what `write_inp` writes and computes the same
//! eigenvalues as from the original file. Needs `ccx` (CalculiX 2.x) on the
//! PATH, so it is ignored by default: `cargo test -p fe-io -- --ignored`.

use std::process::Command;

/// The eigenvalue lines of a CalculiX `.dat` file.
fn eigenvalues(dat: &str) -> Vec<String> {
    dat.lines()
        .skip_while(|l| !l.contains("E I G E N V A L U E   O U T P U T"))
        .skip(6)
        .take_while(|l| !l.trim().is_empty())
        .map(str::to_string)
        .collect()
}

fn ccx(dir: &std::path::Path, job: &str) -> String {
    let st = Command::new("ccx")
        .arg(job)
        .current_dir(dir)
        .output()
        .expect("ccx (CalculiX) must be installed for this ignored test");
    assert!(
        st.status.success(),
        "ccx {job} failed: {}",
        String::from_utf8_lossy(&st.stdout)
    );
    std::fs::read_to_string(dir.join(format!("{job}.dat"))).unwrap()
}

#[test]
#[ignore = "needs CalculiX (ccx) on the PATH"]
fn calculix_reads_written_plate_identically() {
    let dir = std::env::temp_dir().join(format!("fe-io-ccx-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let src = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/plate_s8r.inp");
    std::fs::copy(src, dir.join("orig.inp")).unwrap();
    let mesh = fe_io::read_inp(src).unwrap().mesh;
    fe_io::write_inp(&mesh, dir.join("written.inp")).unwrap();
    let a = eigenvalues(&ccx(&dir, "orig"));
    let b = eigenvalues(&ccx(&dir, "written"));
    assert_eq!(a.len(), 10, "{a:?}");
    // Same model, same solver: the printed eigenvalues must agree digit for digit.
    assert_eq!(a, b);
    let _ = std::fs::remove_dir_all(&dir);
}
