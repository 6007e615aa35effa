//! Table 1 of Li et al. (2019) reproduced: contact and overlap ratios, mean,
//! minimum and maximum of k(t) = c′L(t) for the four gear pairs, and the
//! mesh frequencies at the rated 17.2 rpm.
//!
//! ```text
//! cargo run --release -p gear-mesh --example paper_table1 -- --json
//! ```
//! Without `--json` a human-readable table is printed.
use gear_mesh::MeshStiffness;
use gear_mesh::paper::paper_gearbox;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let json = std::env::args().any(|a| a == "--json");
    let g = paper_gearbox();
    let pairs = g.pairs()?;
    let f = g.mesh_frequencies_hz(g.rated_rotor_rpm)?;
    if json {
        let list: Vec<_> = pairs
            .iter()
            .map(|p| {
                let (lo, hi) = p.stiffness.min_max();
                serde_json::json!({
                    "name": p.name,
                    "contact_ratio": p.geometry().contact_ratio,
                    "overlap_ratio": p.geometry().overlap_ratio,
                    "k_mean_n_per_m": p.stiffness.mean(),
                    "k_min_n_per_m": lo,
                    "k_max_n_per_m": hi,
                })
            })
            .collect();
        let out = serde_json::json!({
            "pairs": list,
            "mesh_frequencies_hz": {
                "planetary": f[0],
                "gear1_gear2": f[1],
                "gear3_gear4": f[2],
            }
        });
        println!("{out}");
        return Ok(());
    }
    println!(
        "Li et al. (2019) gearbox at {} rpm (alpha_n = 20 deg, x = 0, C_B = {:.3}, C_M = 0.8, C_R = 1)",
        g.rated_rotor_rpm, pairs[0].iso.c_b
    );
    println!(
        "{:<12} {:>7} {:>7} {:>8} {:>8} {:>11} {:>11} {:>11} {:>11}",
        "pair", "eps_a", "eps_b", "c'", "c_ga", "c_ga*b", "k_mean", "k_min", "k_max"
    );
    for p in &pairs {
        let gg = p.geometry();
        let (lo, hi) = p.stiffness.min_max();
        println!(
            "{:<12} {:>7.4} {:>7.4} {:>8.3} {:>8.3} {:>11.4e} {:>11.4e} {:>11.4e} {:>11.4e}",
            p.name,
            gg.contact_ratio,
            gg.overlap_ratio,
            p.iso.c_prime,
            p.iso.c_gamma_alpha,
            p.iso.c_gamma_alpha_times_width_n_per_m(gg.face_width_m),
            p.stiffness.mean(),
            lo,
            hi
        );
    }
    println!(
        "mesh frequencies: planetary {:.2} Hz, gear1-gear2 {:.2} Hz, gear3-gear4 {:.2} Hz",
        f[0], f[1], f[2]
    );
    Ok(())
}
