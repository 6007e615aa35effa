//! Spectral tests of the base excitation (Hann window over an integer
//! number of excitation periods, so a line on bin k shows only in bins
//! k−1..k+1: `fe_core::test_support::spectra`) and the OpenFAST sample
//! shipped in `data/`.

use std::f64::consts::PI;

use fe_core::test_support::spectra::{hann_power, stray_ratio};
use fe_core::{CscMatrix, DofMap, Excitation, ExcitationContext};
use platform::{
    BaseExcitation, OpenFastOutput, PlatformDof, PlatformMotion, RelativeWind, paper_motions,
};

fn paper_tables() -> toml::Table {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../validation/reference/paper_tables.toml"
    ))
    .unwrap();
    toml::from_str(&text).unwrap()
}

/// The number `key` of the sub-table `motion` of `[platform_motions]`.
fn motion_number(tables: &toml::Table, motion: &str, key: &str) -> Option<f64> {
    let v = tables.get("platform_motions")?.get(motion)?.get(key)?;
    v.as_float().or_else(|| v.as_integer().map(|i| i as f64))
}

/// Three lumped nodes along the shaft (z), 80 m above the reference point,
/// masses/inertias of the paper's gear 1, sun and gear 4 (Table 1).
fn three_nodes() -> (CscMatrix, DofMap, Vec<[f64; 3]>) {
    let t = paper_tables();
    let g = t["table1_gears"].as_table().unwrap();
    let mut d = Vec::new();
    for name in ["gear1", "sun", "gear4"] {
        let e = g[name].as_table().unwrap();
        let m = e["mass_kg"].as_float().unwrap();
        let i = e["I_kgm2"].as_float().unwrap();
        let j = e["J_kgm2"].as_float().unwrap();
        d.extend_from_slice(&[m, m, m, i, i, j]);
    }
    let pos = vec![[0.0, 0.0, 0.0], [0.3, 0.0, 1.0], [0.0, 0.5, 2.0]];
    (CscMatrix::diagonal(&d), DofMap::new(3), pos)
}

fn sample(
    b: &BaseExcitation,
    n_dofs: usize,
    f: f64,
    periods: usize,
    per_period: usize,
) -> Vec<Vec<f64>> {
    let times: Vec<f64> = (0..periods * per_period)
        .map(|i| i as f64 / (f * per_period as f64))
        .collect();
    let s = b.sample(n_dofs, &times, &ExcitationContext::at).unwrap();
    (0..n_dofs).map(|k| s.dof(k).unwrap()).collect()
}

#[test]
fn heave_base_excitation_holds_only_its_frequency() {
    let (_, _, heave) = paper_motions(|m, k| motion_number(&paper_tables(), m, k)).unwrap();
    let (m, map, pos) = three_nodes();
    let b = BaseExcitation::new(
        &m,
        &map,
        &pos,
        [0.0, -80.0, 0.0],
        PlatformMotion::harmonic(heave),
    )
    .unwrap();
    let periods = 8;
    let dofs = sample(&b, 18, heave.frequency_hz, periods, 64);
    let mut n_loaded = 0;
    for (k, x) in dofs.iter().enumerate() {
        if x.iter().all(|v| *v == 0.0) {
            continue;
        }
        n_loaded += 1;
        // heave loads only the y translations
        assert_eq!(k % 6, 1, "DOF {k} loaded under heave");
        let p = hann_power(x).unwrap();
        assert!(
            stray_ratio(&p, &[periods]) < 1e-24,
            "DOF {k}: {}",
            stray_ratio(&p, &[periods])
        );
    }
    assert_eq!(n_loaded, 3);
}

#[test]
fn pitch_base_excitation_linear_is_single_line_centripetal_adds_2f() {
    let (pitch, _, _) = paper_motions(|m, k| motion_number(&paper_tables(), m, k)).unwrap();
    let (m, map, pos) = three_nodes();
    let motion = PlatformMotion::harmonic(pitch);
    let lin = BaseExcitation::new(&m, &map, &pos, [0.0, -80.0, 0.0], motion.clone()).unwrap();
    let cen = lin.clone().with_centripetal(true).unwrap();
    let periods = 8;
    let uz = 2; // node 0, fore-aft translation
    let x_lin = &sample(&lin, 18, pitch.frequency_hz, periods, 64)[uz];
    let x_cen = &sample(&cen, 18, pitch.frequency_hz, periods, 64)[uz];
    let p_lin = hann_power(x_lin).unwrap();
    assert!(stray_ratio(&p_lin, &[periods]) < 1e-24);
    let p_cen = hann_power(x_cen).unwrap();
    // centripetal: ω×(ω×ρ) with ω ∝ sin → 0 and 2f lines (y direction mainly; z for ρ_z ≠ 0)
    let uy = 1;
    let p_cen_y = hann_power(&sample(&cen, 18, pitch.frequency_hz, periods, 64)[uy]).unwrap();
    assert!(stray_ratio(&p_cen_y, &[0, 2 * periods]) < 1e-24);
    assert!(p_cen_y[2 * periods] > 0.0);
    assert!(stray_ratio(&p_cen, &[0, periods, 2 * periods]) < 1e-24);
}

#[test]
fn relative_wind_is_eq18() {
    let t = paper_tables();
    let (pitch, surge, _) = paper_motions(|m, k| motion_number(&t, m, k)).unwrap();
    let h = t["table3_turbine"].as_table().unwrap()["hub_height_m"]
        .as_float()
        .unwrap();
    let rp = RelativeWind::new(PlatformMotion::harmonic(pitch), h).unwrap();
    let rs = RelativeWind::new(PlatformMotion::harmonic(surge), h).unwrap();
    for i in 0..50 {
        let tt = 0.173 * i as f64;
        // Eq. 18 as printed: v + (π/180) A_deg 2πf H sin 2πft, v + A 2πf sin 2πft
        let w = 2.0 * PI * pitch.frequency_hz;
        let eq18p = pitch.amplitude * w * h * (w * tt).sin();
        let w = 2.0 * PI * surge.frequency_hz;
        let eq18s = surge.amplitude * w * (w * tt).sin();
        assert!((rp.disturbance(tt).unwrap() - eq18p).abs() < 1e-12);
        assert!((rs.relative(15.0, tt).unwrap() - 15.0 - eq18s).abs() < 1e-12);
    }
}

#[test]
fn openfast_sample_drives_the_model() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/data/openfast_sample.out");
    let out = OpenFastOutput::read(path).unwrap();
    let motion = PlatformMotion::from_series(out.motion_series().unwrap());
    let w = 2.0 * PI * 0.1;
    for &t in &[5.0, 12.3, 20.0] {
        let s = motion.state(t).unwrap();
        let pitch = s.displacement[PlatformDof::Pitch.model_index()];
        let surge = s.displacement[PlatformDof::Surge.model_index()];
        // 7 significant digits in the file, spline with h = 0.1 s on a 10 s period:
        // displacement error ~ h⁴ω⁴A/384 ≈ 1e-8 A, acceleration error ~ h²ω²/12 ≈ 3e-4 relative
        assert!((pitch - 2f64.to_radians() * (w * t).cos()).abs() < 1e-7);
        assert!((surge - 2.0 * (w * t).cos()).abs() < 1e-5);
        let acc = s.acceleration[PlatformDof::Heave.model_index()];
        assert!((acc + 0.3 * w * w * (w * t).cos()).abs() < 1e-3 * 0.3 * w * w);
    }
    let speed = out.rotor_speed().unwrap();
    assert!((speed.value(7.05).unwrap() - 17.2 * 2.0 * PI / 60.0).abs() < 1e-9);
    let tq = out.lss_torque().unwrap();
    assert!((tq.value(0.0).unwrap() - 833.66e3).abs() < 1e-3);
    assert!(motion.state(31.0).is_err());
}

#[test]
fn base_excitation_composes_with_other_sources() {
    let (_, _, heave) = paper_motions(|m, k| motion_number(&paper_tables(), m, k)).unwrap();
    let (m, map, pos) = three_nodes();
    let b = BaseExcitation::new(
        &m,
        &map,
        &pos,
        [0.0, -80.0, 0.0],
        PlatformMotion::harmonic(heave),
    )
    .unwrap();
    let sum = fe_core::excitation::ExcitationSum::new("two")
        .with(b.clone())
        .with(b.clone());
    let mut one = vec![0.0; 18];
    let mut two = vec![0.0; 18];
    b.add_load(&ExcitationContext::at(1.0), &mut one).unwrap();
    sum.add_load(&ExcitationContext::at(1.0), &mut two).unwrap();
    for k in 0..18 {
        assert!((two[k] - 2.0 * one[k]).abs() < 1e-12);
    }
}
