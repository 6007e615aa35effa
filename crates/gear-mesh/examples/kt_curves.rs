//! k(t) of the four gear pairs over two mesh periods at the rated 17.2 rpm,
//! like Fig. 5 of Li et al. (2019): writes `kt_curves.csv` and one SVG per pair
//! (`kt_<pair>.svg`) plus `kt_all_cycles.svg`/`.png` (all pairs against mesh position)
//! into the directory given by `--out DIR` (default `target/gear-mesh`).
//!
//! ```text
//! cargo run --release -p gear-mesh --example kt_curves -- --out target/gear-mesh
//! ```
use std::path::PathBuf;

use fe_core::output::write_csv;
use fe_core::plot::LinePlot;
use gear_mesh::paper::{paper_gearbox, stiffness_curves};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let out = args
        .iter()
        .position(|a| a == "--out")
        .and_then(|i| args.get(i + 1))
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from("target/gear-mesh"));
    std::fs::create_dir_all(&out)?;
    let g = paper_gearbox();
    let n = 801;
    let curves = stiffness_curves(&g, g.rated_rotor_rpm, 2.0, n)?;
    // CSV: one column pair (t, k) per gear pair
    let mut header = Vec::new();
    for (name, _) in &curves {
        header.push(format!("t_{name}_s"));
        header.push(format!("k_{name}_n_per_m"));
    }
    let header_ref: Vec<&str> = header.iter().map(|s| s.as_str()).collect();
    let rows: Vec<Vec<f64>> = (0..n)
        .map(|i| curves.iter().flat_map(|(_, c)| [c[i].0, c[i].1]).collect())
        .collect();
    write_csv(&out.join("kt_curves.csv"), &header_ref, &rows)?;
    let mut all = LinePlot::new(
        "Time-varying mesh stiffness k = c' L (Li et al. 2019, Fig. 5), 17.2 rpm",
        "mesh position (mesh periods)",
        "k (N/m)",
    );
    for (name, c) in &curves {
        let t_end = c[n - 1].0;
        LinePlot::new(&format!("k(t) of {name}, 17.2 rpm"), "t (s)", "k (N/m)")
            .series(name, c.clone())
            .write(&out.join(format!("kt_{name}.svg")))?;
        all = all.series(name, c.iter().map(|&(t, k)| (2.0 * t / t_end, k)).collect());
    }
    all.write(&out.join("kt_all_cycles.svg"))?;
    all.write(&out.join("kt_all_cycles.png"))?;
    println!("wrote {}/kt_curves.csv and kt_*.svg", out.display());
    Ok(())
}
