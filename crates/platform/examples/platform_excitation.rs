//! Writes CSV + SVG of the paper's platform excitations (Li et al. 2019
//! §3.2.3; motions read from `validation/reference/paper_tables.toml`):
//! the relative-wind disturbance of pitch and surge (Eq. 18) and the
//! base acceleration of the hub point under pitch, surge and heave.
//!
//! `cargo run --release -p platform --example platform_excitation -- [out_dir]`
//! (default `out/figures`).

use std::path::PathBuf;

use fe_core::output::write_csv;
use fe_core::plot::LinePlot;
use platform::{BaseExcitation, PlatformDof, PlatformMotion, RelativeWind, paper_motions};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let dir: PathBuf = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "out/figures".into())
        .into();
    std::fs::create_dir_all(&dir)?;
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../validation/reference/paper_tables.toml"
    ))?;
    let tables: toml::Table = toml::from_str(&text)?;
    let hub = tables["table3_turbine"]["hub_height_m"]
        .as_float()
        .ok_or("hub_height_m")?;
    let (pitch, surge, heave) = paper_motions(|motion, key| {
        let v = tables.get("platform_motions")?.get(motion)?.get(key)?;
        v.as_float().or_else(|| v.as_integer().map(|i| i as f64))
    })?;
    let t: Vec<f64> = (0..=2500).map(|i| i as f64 * 0.02).collect();
    let mut cols: Vec<(String, Vec<f64>)> = Vec::new();
    for (name, h) in [("pitch", pitch), ("surge", surge), ("heave", heave)] {
        let motion = PlatformMotion::harmonic(h);
        let rw = RelativeWind::new(motion.clone(), hub)?;
        let dv = t
            .iter()
            .map(|&x| rw.disturbance(x))
            .collect::<Result<Vec<_>, _>>()?;
        // hub point acceleration along z (pitch, surge) or y (heave)
        let b = BaseExcitation::from_mass_influence(vec![vec![0.0]; 6], motion.clone())?;
        let comp = if h.dof == PlatformDof::Heave { 1 } else { 2 };
        let acc = t
            .iter()
            .map(|&x| {
                motion
                    .state(x)
                    .map(|s| b.point_acceleration(&s, [0.0, hub, 0.0])[comp])
            })
            .collect::<Result<Vec<_>, _>>()?;
        cols.push((format!("{name}_relative_wind_m_s"), dv));
        cols.push((format!("{name}_hub_acceleration_m_s2"), acc));
    }
    let mut header = vec!["time_s"];
    header.extend(cols.iter().map(|c| c.0.as_str()));
    let rows: Vec<Vec<f64>> = (0..t.len())
        .map(|i| {
            std::iter::once(t[i])
                .chain(cols.iter().map(|c| c.1[i]))
                .collect()
        })
        .collect();
    write_csv(&dir.join("platform_excitation.csv"), &header, &rows)?;
    let pts = |k: usize| {
        t.iter()
            .copied()
            .zip(cols[k].1.iter().copied())
            .collect::<Vec<_>>()
    };
    LinePlot::new("Relative-wind disturbance (Eq. 18)", "t (s)", "dv (m/s)")
        .series("pitch", pts(0))
        .series("surge", pts(2))
        .series("heave", pts(4))
        .write(&dir.join("platform_relative_wind.svg"))?;
    LinePlot::new("Hub base acceleration", "t (s)", "a (m/s^2)")
        .series("pitch (z)", pts(1))
        .series("surge (z)", pts(3))
        .series("heave (y)", pts(5))
        .write(&dir.join("platform_hub_acceleration.svg"))?;
    println!(
        "wrote {}/platform_excitation.csv, platform_relative_wind.svg, platform_hub_acceleration.svg",
        dir.display()
    );
    Ok(())
}
