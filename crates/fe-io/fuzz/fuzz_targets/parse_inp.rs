//! libFuzzer target: any bytes must give `Ok` or a one-line located `Err`,
//! and whatever is read must write and read back.
//!
//! `cargo +nightly fuzz run parse_inp` (from `crates/fe-io`), seeds in
//! `../tests/data/*.inp` (pass the folder as a corpus argument).
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    match fe_io::parse_inp_bytes(data, "fuzz.inp") {
        Ok(r) => {
            if let Ok(text) = fe_io::inp_string(&r.mesh) {
                assert!(fe_io::parse_inp(&text, "again.inp").is_ok());
            }
            let _ = fe_io::vtu_string(&r.mesh, &[]);
        }
        Err(e) => {
            let m = e.to_string();
            assert!(m.starts_with("fuzz.inp:") && !m.contains('\n'));
        }
    }
});
