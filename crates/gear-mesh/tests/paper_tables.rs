//! Compares the built-in sample with `validation/reference/paper_tables.toml`
//! (the `gear-mesh-*` validation cases run in `crates/validation`).

use std::path::Path;

use gear_mesh::paper::{PAIR_NAMES, paper_gearbox};
use gear_mesh::{Hand, MeshStiffness};

const ROOT: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../validation");

fn read_toml(p: &Path) -> toml::Table {
    let s = std::fs::read_to_string(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
    s.parse().unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

fn num(v: &toml::Value) -> f64 {
    v.as_float()
        .or_else(|| v.as_integer().map(|i| i as f64))
        .unwrap_or_else(|| panic!("not a number: {v}"))
}

#[test]
fn sample_gear_data_equals_paper_table1() {
    let t = read_toml(&Path::new(ROOT).join("reference/paper_tables.toml"));
    let gears = t["table1_gears"].as_table().expect("table1_gears");
    let g = paper_gearbox();
    for p in [
        &g.sun, &g.planet, &g.ring, &g.gear1, &g.gear2, &g.gear3, &g.gear4,
    ] {
        let r = gears[p.name.as_str()].as_table().expect("gear entry");
        assert_eq!(
            p.teeth as i64,
            r["teeth"].as_integer().expect("teeth"),
            "{}",
            p.name
        );
        assert!(
            (p.module_m * 1e3 - num(&r["module_mm"])).abs() < 1e-12,
            "{}",
            p.name
        );
        assert!(
            (p.face_width_m * 1e3 - num(&r["width_mm"])).abs() < 1e-9,
            "{}",
            p.name
        );
        assert!((p.helix_angle_rad.to_degrees() - num(&r["helix_deg"])).abs() < 1e-12);
        let hand = match r["hand"].as_str().expect("hand") {
            "left" => Hand::Left,
            "right" => Hand::Right,
            h => panic!("hand {h}"),
        };
        assert_eq!(p.hand, hand, "{}", p.name);
    }
    assert_eq!(
        g.planets as i64,
        gears["planet"]["count"].as_integer().expect("count")
    );
    let rated = t["table3_turbine"]["rated_rotor_speed_rpm"]
        .as_float()
        .expect("rpm");
    assert_eq!(g.rated_rotor_rpm, rated);
}

#[test]
fn mean_stiffness_within_5_percent_of_table1() {
    // Done-when criterion: 5 % (assumptions in the case gear-mesh-stiffness-table1).
    let t = read_toml(&Path::new(ROOT).join("reference/paper_tables.toml"));
    let k = t["table1_average_mesh_stiffness_n_per_m"]
        .as_table()
        .expect("table");
    let pairs = paper_gearbox().pairs().expect("pairs");
    for (p, name) in pairs.iter().zip(PAIR_NAMES) {
        let r = num(&k[&name.replace('-', "_")]);
        let got = p.stiffness.mean();
        assert!((got / r - 1.0).abs() < 0.05, "{name}: {got:.4e} vs {r:.4e}");
    }
}

#[test]
fn mesh_frequencies_against_paper_tables() {
    let t = read_toml(&Path::new(ROOT).join("reference/paper_tables.toml"));
    let f = t["mesh_frequencies_hz"]
        .as_table()
        .expect("mesh_frequencies_hz");
    let g = paper_gearbox();
    let rated = g.mesh_frequencies_hz(g.rated_rotor_rpm).expect("freqs");
    // ±0.01 Hz: the paper prints 2 decimals
    assert!((rated[1] - num(&f["fe12_at_rated"])).abs() < 0.01);
    let lo = g.mesh_frequencies_hz(5.0).expect("freqs");
    let hi = g.mesh_frequencies_hz(20.0).expect("freqs");
    for (i, key) in [
        "fp_range_5_to_20_rpm",
        "fe12_range_5_to_20_rpm",
        "fe34_range_5_to_20_rpm",
    ]
    .iter()
    .enumerate()
    {
        let r = f[*key].as_array().expect("range");
        assert!((lo[i] - num(&r[0])).abs() < 0.01, "{key} lo {}", lo[i]);
        assert!((hi[i] - num(&r[1])).abs() < 0.01, "{key} hi {}", hi[i]);
    }
}
