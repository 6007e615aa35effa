//! Print the per-mode comparison of the `fe-shell-ccx-*` cases.
//! `cargo run --release -p flexdrive-validation --example ccx_compare`
use std::path::PathBuf;

use validation::{CaseContext, error_chain};

fn main() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../validation/cases");
    for name in [
        "cantilever-plate",
        "clamped-rim",
        "free-ring",
        "clamped-annulus",
        "holed-annulus",
    ] {
        let dir = root.join(format!("fe-shell-ccx-{name}"));
        match validation::run(&CaseContext::new(dir, "fe-shell/ccx")) {
            Ok(m) => {
                println!(
                    "{name}: n_rigid {} (ccx {}), max_rel_err {:.4}",
                    m["n_rigid"], m["n_rigid_ccx"], m["max_rel_err"]
                );
                let n = m["n_compared"] as usize;
                for i in 1..=n {
                    let (a, b) = (m[&format!("f{i}_hz")], m[&format!("ccx_f{i}_hz")]);
                    println!("  {i:2}  {a:10.3}  {b:10.3}  {:+.2} %", 100.0 * (a - b) / b);
                }
            }
            Err(e) => println!("{name}: {}", error_chain(&e)),
        }
    }
}
