//! Write the CalculiX S8 decks of the `fe-shell-ccx-*` validation cases and
//! (with `--run`) run `ccx` 2.20 on them and write `ccx_frequencies.toml`
//! from the eigenvalue table of `model.dat`.
//!
//! `cargo run --release -p fe-shell --example ccx_cases -- --run`
//!
//! The meshes come from `fe_shell::problems::ccx_model`, the same function
//! the validation runner `fe-shell/ccx` uses, so both codes solve identical meshes.
use std::path::PathBuf;
use std::process::Command;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let run = std::env::args().any(|a| a == "--run");
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../validation/cases");
    for name in [
        "cantilever-plate",
        "clamped-rim",
        "free-ring",
        "clamped-annulus",
        "holed-annulus",
    ] {
        let (mesh, fixed, modes) = fe_shell::problems::ccx_model(name)?;
        let dir = root.join(format!("fe-shell-ccx-{name}")).join("ccx");
        std::fs::create_dir_all(&dir)?;
        let deck = fe_shell::ccx::write_inp(&mesh, &fixed, modes);
        std::fs::write(dir.join("model.inp"), deck)?;
        println!("wrote {}", dir.join("model.inp").display());
        if run {
            let t = std::time::Instant::now();
            let st = Command::new("ccx")
                .arg("-i")
                .arg("model")
                .current_dir(&dir)
                .output()?;
            if !st.status.success() {
                return Err(format!("ccx failed in {}", dir.display()).into());
            }
            let dat = std::fs::read_to_string(dir.join("model.dat"))?;
            let f = fe_shell::ccx::parse_dat_frequencies(&dat)?;
            let list: Vec<String> = f.iter().map(|v| format!("{v:.6e}")).collect();
            let toml = format!(
                "ccx_version = \"2.20\"\ninput = \"ccx/model.inp\"\nfrequencies_hz = [{}]\n",
                list.join(", ")
            );
            std::fs::write(dir.join("../ccx_frequencies.toml"), toml)?;
            for ext in ["frd", "sta", "cvg", "12d"] {
                let _ = std::fs::remove_file(dir.join(format!("model.{ext}")));
            }
            println!("  ccx {:.2} s: {:?}", t.elapsed().as_secs_f64(), f);
        }
    }
    Ok(())
}
