//! Spectral tests of the torque models (`fe_core::test_support::spectra`).
//!
//! Windowing: every record spans an integer number of periods of the
//! signal's fundamental and is multiplied by a periodic Hann window
//! `w_n = ½(1 − cos 2πn/N)`. A line that falls exactly on bin k then shows
//! in bins k−1, k, k+1 only (weights ¼, ½, ¼ of the amplitude), so "only
//! these lines" can be asserted bin by bin: everything more than one bin
//! away from an expected line must vanish to round-off.

use std::f64::consts::PI;

use fe_core::test_support::spectra::{hann_power, stray_ratio};
use wind_loads::{
    AeroTorque, AmplitudeRule, AzimuthSource, HarmonicWind, Spectrum, TorqueModel, Turbine,
    Turbulence, TurbulenceParams,
};

/// The number `key` of the `[table3_turbine]` table.
fn table3_number(tables: &toml::Table, key: &str) -> Option<f64> {
    let v = tables.get("table3_turbine")?.get(key)?;
    v.as_float().or_else(|| v.as_integer().map(|i| i as f64))
}

/// Table 3 turbine read from validation/reference/paper_tables.toml.
fn paper() -> (Turbine, toml::Table) {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../validation/reference/paper_tables.toml"
    ))
    .unwrap();
    let tables: toml::Table = toml::from_str(&text).unwrap();
    let t = Turbine::from_table3(|k| table3_number(&tables, k)).unwrap();
    (t, tables)
}

/// Samples over `revs` rotor revolutions with `per_rev` samples each.
fn rotor_times(t: &Turbine, revs: usize, per_rev: usize) -> Vec<f64> {
    let period = 1.0 / t.rotor_frequency_hz();
    (0..revs * per_rev)
        .map(|i| i as f64 * period / per_rev as f64)
        .collect()
}

#[test]
fn wind_shear_torque_holds_only_3p_and_dc() {
    let (turbine, _) = paper();
    let (revs, per_rev) = (16, 384); // 384 = 3·128: aliases of 3p harmonics stay on 3p multiples
    let times = rotor_times(&turbine, revs, per_rev);
    let model = AeroTorque::new(turbine.clone())
        .unwrap()
        .with_shear(true)
        .with_azimuth(AzimuthSource::FixedSpeed { initial_rad: 0.3 })
        .with_model(TorqueModel::Eq17 {
            mean_wind_m_s: 15.0,
        })
        .unwrap();
    let x = model.sample(&times).unwrap();
    let p = hann_power(&x).unwrap();
    let k3 = 3 * revs;
    // round-off floor of an FFT of length 6144 on data of size 8e5: ~1e-30 relative in power
    assert!(
        stray_ratio(&p, &[0, k3]) < 1e-20,
        "{}",
        stray_ratio(&p, &[0, k3])
    );
    // 6p must be absent too (it is a stray bin above); the 3p line itself is present:
    assert!(p[k3] > 1e-12 * p[0]);
    // DC shift equals the Eq. 15 constant term times the Eq. 17 gain
    let t0 = turbine.steady_torque(15.0).unwrap();
    let mean = x.iter().sum::<f64>() / x.len() as f64;
    let r = &turbine.rotor;
    let dc = 15.0 * r.shear_exponent * (r.shear_exponent - 1.0) / 8.0
        * (r.radius_m / r.hub_height_m).powi(2);
    assert!((mean - (t0 + 2.0 * t0 / 15.0 * dc)).abs() < 1e-6 * t0);
}

#[test]
fn tower_shadow_torque_holds_3p_and_its_harmonics() {
    let (turbine, _) = paper();
    let (revs, per_rev) = (16, 384);
    let times = rotor_times(&turbine, revs, per_rev);
    // The shadow switches on and off discontinuously at θ_b = 90°, 270°; start
    // off-grid (0.3 rad) so that no sample lands exactly on a switch, where
    // cos θ_b = ±6e-17 would decide by round-off and break exact periodicity.
    let model = AeroTorque::new(turbine)
        .unwrap()
        .with_shadow(true)
        .with_azimuth(AzimuthSource::FixedSpeed { initial_rad: 0.3 });
    let x = model.sample(&times).unwrap();
    let p = hann_power(&x).unwrap();
    let k3 = 3 * revs;
    let lines: Vec<usize> = (0..p.len()).step_by(k3).collect();
    assert!(
        stray_ratio(&p, &lines) < 1e-20,
        "{}",
        stray_ratio(&p, &lines)
    );
    // 3p, 6p, 9p all clearly present (the shadow pulse is narrow: its harmonics decay slowly)
    for n in 1..=3 {
        assert!(p[n * k3] > 1e-2 * p[k3], "{}p line too small", 3 * n);
    }
}

#[test]
fn turbulence_psd_matches_target_within_10_percent() {
    // record of 100 s = 10 periods of the 0.1 Hz line spacing; fs = 40 Hz > 2·10 Hz
    let fs = 40.0;
    let n = 4000;
    // Sampled: the target is S(f_i) Δf; band-integrated: ∫ S df over f_i ± Δf/2.
    let rules = [AmplitudeRule::Sampled, AmplitudeRule::BandIntegrated];
    for (spectrum, rule) in [Spectrum::Dryden, Spectrum::VonKarman, Spectrum::Kaimal]
        .into_iter()
        .flat_map(|s| rules.into_iter().map(move |r| (s, r)))
    {
        let seeds = 8;
        let mut band = vec![0.0; 100];
        let mut params = TurbulenceParams {
            spectrum,
            amplitude_rule: rule,
            ..TurbulenceParams::default()
        };
        for seed in 0..seeds {
            params.seed = seed;
            let turb = Turbulence::new(params.clone()).unwrap();
            let x: Vec<f64> = (0..n).map(|i| turb.value(i as f64 / fs)).collect();
            let mean = x.iter().sum::<f64>() / n as f64;
            let xc: Vec<f64> = x.iter().map(|v| v - mean).collect();
            let p = hann_power(&xc).unwrap();
            // one-sided PSD with Hann energy normalisation Σw² = 3N/8
            let norm = 2.0 / (fs * 3.0 * n as f64 / 8.0);
            let df_bin = fs / n as f64; // 0.01 Hz
            for (i, b) in band.iter_mut().enumerate() {
                // bins within ± Δf/2 = ± 0.05 Hz of line i (at 0.1 (i+1) Hz = bin 10 (i+1))
                let c = 10 * (i + 1);
                let s: f64 = (c - 5..c + 5)
                    .filter(|&k| k < p.len())
                    .map(|k| p[k] * norm * df_bin)
                    .sum();
                *b += s / seeds as f64;
            }
        }
        let df = params.delta_f();
        let mut worst = 0.0_f64;
        for (i, b) in band.iter().enumerate() {
            let f = params.f_min_hz + i as f64 * df;
            let target = match rule {
                AmplitudeRule::Sampled => params.target_psd(f) * df,
                AmplitudeRule::BandIntegrated => params.band_variance(f - df / 2.0, f + df / 2.0),
            };
            let err = (b - target).abs() / target;
            worst = worst.max(err);
            // Every line sits on an FFT bin over whole periods and the amplitudes
            // are deterministic (only the phases are random), so the band sums
            // equal the target to round-off: measured ≤ 1.0e-13 for every spectrum
            // and rule; 1e-12 leaves 10× for other platforms' libm.
            assert!(
                err < 1e-12,
                "{}: line {i} at {f} Hz: {b} vs {target} ({err})",
                spectrum.name()
            );
        }
        println!(
            "{} {rule:?}: worst band PSD error {worst:.2e}",
            spectrum.name()
        );
    }
}

#[test]
fn platform_relative_wind_torque_shows_excitation_frequency_and_harmonics() {
    let (turbine, tables) = paper();
    let pm = tables["platform_motions"].as_table().unwrap();
    let pitch = pm["pitch"].as_table().unwrap();
    let surge = pm["surge"].as_table().unwrap();
    let h = turbine.rotor.hub_height_m;
    // Eq. 18 disturbance amplitudes (the platform crate computes the same from its motion)
    let cases = [
        (
            pitch["frequency_hz"].as_float().unwrap(),
            pitch["amplitude_deg"].as_float().unwrap().to_radians()
                * 2.0
                * PI
                * pitch["frequency_hz"].as_float().unwrap()
                * h,
        ),
        (
            surge["frequency_hz"].as_float().unwrap(),
            surge["amplitude_m"].as_float().unwrap()
                * 2.0
                * PI
                * surge["frequency_hz"].as_float().unwrap(),
        ),
    ];
    for (f, amp) in cases {
        let model = AeroTorque::new(turbine.clone())
            .unwrap()
            .with_disturbance(HarmonicWind {
                amplitude_m_s: amp,
                frequency_hz: f,
                phase_rad: 0.0,
            });
        // 8 periods, 256 samples per period
        let periods = 8;
        let times: Vec<f64> = (0..periods * 256).map(|i| i as f64 / (256.0 * f)).collect();
        let x = model.sample(&times).unwrap();
        let p = hann_power(&x).unwrap();
        let lines: Vec<usize> = (0..p.len()).step_by(periods).collect();
        assert!(stray_ratio(&p, &lines) < 1e-20, "only multiples of f");
        // fundamental and at least the 2nd and 3rd harmonics are present
        let peak = lines.iter().skip(1).map(|&k| p[k]).fold(0.0, f64::max);
        for n in 1..=3 {
            assert!(
                p[n * periods] > 1e-6 * peak,
                "harmonic {n} of {f} Hz missing (amp {amp})"
            );
        }
    }
}

#[test]
fn same_seed_bit_identical_across_threads() {
    let reference: Vec<u64> = {
        let t = Turbulence::new(TurbulenceParams::default()).unwrap();
        (0..500)
            .map(|i| t.value(i as f64 * 0.05).to_bits())
            .collect()
    };
    let handles: Vec<_> = (0..4)
        .map(|_| {
            std::thread::spawn(|| {
                let t = Turbulence::new(TurbulenceParams::default()).unwrap();
                (0..500)
                    .map(|i| t.value(i as f64 * 0.05).to_bits())
                    .collect::<Vec<u64>>()
            })
        })
        .collect();
    for h in handles {
        assert_eq!(h.join().unwrap(), reference);
    }
}

#[test]
fn turbine_read_from_paper_tables_equals_builtin_sample() {
    let (t, _) = paper();
    assert_eq!(t, Turbine::paper_1p5mw());
}
