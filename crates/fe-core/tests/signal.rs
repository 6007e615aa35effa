//! Tests of `fe_core::signal`: spectrum scaling, line extraction, channel
//! summaries, input validation and Parseval's theorem.

use std::f64::consts::TAU;

use fe_core::CoreError;
use fe_core::signal::{
    ChannelSummary, SpectralLine, Spectrum, Window, amplitude_near, amplitude_spectrum,
    largest_lines, summarize,
};
use proptest::prelude::*;

/// `a sin(2π f t + phase)` sampled at `t = j dt`.
fn sine(n: usize, dt: f64, a: f64, f: f64, phase: f64) -> Vec<f64> {
    (0..n)
        .map(|j| a * (TAU * f * j as f64 * dt + phase).sin())
        .collect()
}

fn add(a: &mut [f64], b: &[f64]) {
    for (x, y) in a.iter_mut().zip(b) {
        *x += y;
    }
}

#[test]
fn on_bin_sine_rectangular_and_hann_exact() {
    // Even, odd and prime lengths; bins near DC, mid-band and near Nyquist.
    for &n in &[1000usize, 1001, 997, 4096] {
        let dt = 1e-3;
        let df = 1.0 / (n as f64 * dt);
        for &k in &[1usize, 37, n / 2 - 1] {
            let a = 1.75;
            let x = sine(n, dt, a, k as f64 * df, 0.3);
            for w in [Window::Rectangular, Window::Hann] {
                let s = amplitude_spectrum(&x, dt, w, false).unwrap();
                assert_eq!(s.amplitudes.len(), n / 2 + 1);
                let err = (s.amplitudes[k] - a).abs();
                assert!(err < 1e-12, "n={n} k={k} {w:?}: error {err:e}");
                assert!((s.frequencies_hz[k] - k as f64 / (n as f64 * dt)).abs() < 1e-12);
            }
        }
    }
}

#[test]
fn rectangular_on_bin_line_is_exact_in_largest_lines() {
    let (n, dt) = (2000, 5e-4);
    let df = 1.0 / (n as f64 * dt);
    let x = sine(n, dt, 3.0, 123.0 * df, 0.0);
    let s = amplitude_spectrum(&x, dt, Window::Rectangular, false).unwrap();
    let lines = largest_lines(&s, 1, 0.0);
    assert_eq!(lines.len(), 1);
    assert!((lines[0].amplitude - 3.0).abs() < 1e-12);
    assert!((lines[0].frequency_hz - 123.0 * df).abs() < 1e-12);
}

#[test]
fn nyquist_cosine_and_dc_scaling() {
    let n = 64;
    let dt = 0.01;
    let x: Vec<f64> = (0..n)
        .map(|j| 0.5 + 2.0 * if j % 2 == 0 { 1.0 } else { -1.0 })
        .collect();
    let s = amplitude_spectrum(&x, dt, Window::Rectangular, false).unwrap();
    assert!((s.amplitudes[0] - 0.5).abs() < 1e-12);
    assert!((s.amplitudes[n / 2] - 2.0).abs() < 1e-12);
    assert!((s.frequencies_hz[n / 2] - 50.0).abs() < 1e-12);
}

#[test]
fn dc_with_and_without_remove_mean() {
    let (n, dt) = (1024, 1e-3);
    let df = 1.0 / (n as f64 * dt);
    let mut x = vec![-4.25; n];
    add(&mut x, &sine(n, dt, 1.0, 20.0 * df, 0.0));
    for w in [Window::Rectangular, Window::Hann] {
        let s = amplitude_spectrum(&x, dt, w, false).unwrap();
        assert!((s.amplitudes[0] - 4.25).abs() < 1e-12, "{w:?}: DC = |mean|");
        assert!((s.amplitudes[20] - 1.0).abs() < 1e-12);
    }
    let s = amplitude_spectrum(&x, dt, Window::Rectangular, true).unwrap();
    assert!(
        s.amplitudes[0] < 1e-12,
        "DC after mean removal: {}",
        s.amplitudes[0]
    );
    assert!((s.amplitudes[20] - 1.0).abs() < 1e-12);
    // Hann with the mean removed: the DC bin holds only leakage (the tone is far away).
    let s = amplitude_spectrum(&x, dt, Window::Hann, true).unwrap();
    assert!(s.amplitudes[0] < 1e-12);
    // A constant alone, Hann, mean kept: DC equals it, every other bin ~0 but bin 1
    // (Hann leaks DC into bin 1 at half, times 2 for the one-sided scaling).
    let s = amplitude_spectrum(&[2.0; 100], 0.1, Window::Hann, false).unwrap();
    assert!((s.amplitudes[0] - 2.0).abs() < 1e-12);
    assert!(s.amplitudes[2..].iter().all(|&a| a < 1e-12));
}

#[test]
fn largest_lines_ranks_two_off_bin_tones() {
    let (n, dt) = (5000, 1e-3); // df = 0.2 Hz
    let df = 1.0 / (n as f64 * dt);
    let (f1, a1) = (37.37, 0.8); // 186.85 bins
    let (f2, a2) = (101.13, 2.2); // 505.65 bins
    let mut x = sine(n, dt, a1, f1, 0.4);
    add(&mut x, &sine(n, dt, a2, f2, 1.1));
    let s = amplitude_spectrum(&x, dt, Window::Hann, true).unwrap();
    let lines = largest_lines(&s, 2, 1.0);
    assert_eq!(lines.len(), 2);
    assert!((lines[0].frequency_hz - f2).abs() < 0.1 * df, "{lines:?}");
    assert!((lines[1].frequency_hz - f1).abs() < 0.1 * df, "{lines:?}");
    assert!((lines[0].amplitude - a2).abs() < 0.02 * a2, "{lines:?}");
    assert!((lines[1].amplitude - a1).abs() < 0.02 * a1, "{lines:?}");
}

#[test]
fn ranking_uses_the_refined_amplitude() {
    // A 1.0 tone half a bin off (Hann bin value 0.849) outranks a 0.9 tone on a bin.
    let (n, dt) = (4000, 1e-3); // df = 0.25 Hz
    let df = 1.0 / (n as f64 * dt);
    let mut x = sine(n, dt, 1.0, 200.5 * df, 0.0);
    add(&mut x, &sine(n, dt, 0.9, 600.0 * df, 0.0));
    let s = amplitude_spectrum(&x, dt, Window::Hann, true).unwrap();
    let raw_off = s.amplitudes[200].max(s.amplitudes[201]);
    assert!(raw_off < 0.9, "bin value {raw_off}");
    let lines = largest_lines(&s, 2, 1.0);
    assert!(
        (lines[0].frequency_hz - 200.5 * df).abs() < 0.1 * df,
        "{lines:?}"
    );
    assert!((lines[0].amplitude - 1.0).abs() < 0.01, "{lines:?}");
    assert!(
        (lines[1].frequency_hz - 600.0 * df).abs() < 1e-9,
        "{lines:?}"
    );
    assert!((lines[1].amplitude - 0.9).abs() < 1e-12, "{lines:?}");
}

#[test]
fn hann_off_bin_refinement_accuracy_over_offsets() {
    // The amplitude error after refinement must stay below 2 % (it is below
    // 0.7 % in theory), the frequency error below 0.02 bin, for offsets 0..½.
    let (n, dt) = (4096, 1e-3);
    let df = 1.0 / (n as f64 * dt);
    let mut worst_amp: f64 = 0.0;
    let mut worst_freq: f64 = 0.0;
    for i in 0..=20 {
        let delta = 0.5 * i as f64 / 20.0;
        let f = (300.0 + delta) * df;
        let x = sine(n, dt, 1.0, f, 0.7);
        let s = amplitude_spectrum(&x, dt, Window::Hann, false).unwrap();
        let line = &largest_lines(&s, 1, 0.0)[0];
        worst_amp = worst_amp.max((line.amplitude - 1.0).abs());
        worst_freq = worst_freq.max((line.frequency_hz - f).abs() / df);
        // The raw bin value alone would be up to 15 % low.
    }
    eprintln!(
        "Hann refinement: worst amplitude error {worst_amp:.2e}, frequency {worst_freq:.2e} bin"
    );
    assert!(worst_amp < 0.01, "worst amplitude error {worst_amp}");
    assert!(worst_freq < 0.02, "worst frequency error {worst_freq} bins");
}

#[test]
fn largest_lines_excludes_dc_and_respects_count_and_separation() {
    let (n, dt) = (2000, 1e-3); // df = 0.5 Hz
    let mut x = vec![100.0; n]; // big DC, kept
    add(&mut x, &sine(n, dt, 1.0, 50.25, 0.0));
    add(&mut x, &sine(n, dt, 0.5, 52.0, 0.0)); // 1.75 Hz from the first
    add(&mut x, &sine(n, dt, 0.1, 200.0, 0.0));
    let s = amplitude_spectrum(&x, dt, Window::Hann, false).unwrap();
    assert!(largest_lines(&s, 0, 0.0).is_empty());

    let all = largest_lines(&s, 3, 0.0);
    assert_eq!(all.len(), 3);
    assert!(
        all.iter().all(|l| l.frequency_hz > 1.0),
        "DC excluded: {all:?}"
    );
    assert!((all[0].frequency_hz - 50.25).abs() < 0.05);
    assert!((all[1].frequency_hz - 52.0).abs() < 0.05);
    assert!((all[2].frequency_hz - 200.0).abs() < 0.05);
    for w in all.windows(2) {
        assert!(w[0].amplitude >= w[1].amplitude);
    }

    // 2 Hz separation: the 52 Hz line is within 2 Hz of the 50.25 Hz one.
    let sep = largest_lines(&s, 2, 2.0);
    assert_eq!(sep.len(), 2);
    assert!((sep[0].frequency_hz - 50.25).abs() < 0.05);
    assert!((sep[1].frequency_hz - 200.0).abs() < 0.05);

    // Asking for more lines than maxima exist returns what there is.
    let tiny = amplitude_spectrum(&sine(16, 0.1, 1.0, 2.5, 0.0), 0.1, Window::Hann, false).unwrap();
    let lines = largest_lines(&tiny, 100, 0.0);
    assert!(!lines.is_empty() && lines.len() < 100);
    assert!(
        largest_lines(
            &Spectrum {
                frequencies_hz: vec![],
                amplitudes: vec![]
            },
            3,
            0.0
        )
        .is_empty()
    );
}

#[test]
fn amplitude_near_finds_mesh_line() {
    // A mesh line at 165.63 Hz and its second harmonic, off-bin (df = 0.5 Hz).
    let (n, dt) = (20_000, 1e-4);
    let mut x = sine(n, dt, 0.9, 165.63, 0.2);
    add(&mut x, &sine(n, dt, 0.3, 2.0 * 165.63, 0.5));
    add(&mut x, &sine(n, dt, 0.05, 12.0, 0.0));
    let s = amplitude_spectrum(&x, dt, Window::Hann, true).unwrap();
    let near = amplitude_near(&s, 165.63, 1.0).unwrap();
    assert!((near.frequency_hz - 165.63).abs() < 0.05, "{near:?}");
    assert!((near.amplitude - 0.9).abs() < 0.02 * 0.9, "{near:?}");
    let top = &largest_lines(&s, 1, 0.0)[0];
    assert_eq!(&near, top, "same refinement as largest_lines");
    let h2 = amplitude_near(&s, 331.26, 1.0).unwrap();
    assert!(h2.amplitude < near.amplitude);
    assert!((h2.amplitude - 0.3).abs() < 0.02 * 0.3);

    // Window without any bin, bad arguments, outside the band.
    assert!(amplitude_near(&s, 165.63, 0.1).is_none());
    assert!(amplitude_near(&s, 165.63, -1.0).is_none());
    assert!(amplitude_near(&s, f64::NAN, 1.0).is_none());
    assert!(amplitude_near(&s, 1.0e6, 1.0).is_none());
    // Zero tolerance on a bin frequency reads that bin.
    let on = amplitude_near(&s, s.frequencies_hz[24], 0.0).unwrap();
    assert!((on.frequency_hz - 12.0).abs() < 1e-9, "{on:?}");
    assert!((on.amplitude - 0.05).abs() < 1e-6, "{on:?}");
    // A window that only catches a skirt returns the raw bin at its edge.
    let skirt = amplitude_near(&s, 168.0, 0.6).unwrap();
    assert!(skirt.amplitude < 0.5 * near.amplitude);
    assert!((skirt.frequency_hz - 167.5).abs() < 1e-9, "{skirt:?}");
}

#[test]
fn summarize_skips_transient() {
    let dt = 1e-3;
    let n = 3000;
    let (a, f, offset) = (1.5, 10.0, 3.0);
    let x: Vec<f64> = (0..n)
        .map(|j| {
            let t = j as f64 * dt;
            offset + 5.0 * (-t / 0.05).exp() + a * (TAU * f * t).sin()
        })
        .collect();
    let full = summarize(&x, dt, 0.0, 1, 0.0).unwrap();
    assert!(full.amplitude > a + 1.0, "transient inflates the amplitude");

    let s: ChannelSummary = summarize(&x, dt, 1.0, 3, 1.0).unwrap();
    assert_eq!(s.samples, 2000);
    assert!((s.skipped_s - 1.0).abs() < 1e-12);
    assert!((s.amplitude - a).abs() < 1e-3, "amplitude {}", s.amplitude);
    assert!((s.mean - offset).abs() < 1e-3, "mean {}", s.mean);
    assert!((s.rms - a / 2f64.sqrt()).abs() < 1e-3, "rms {}", s.rms);
    assert!((s.max - (offset + a)).abs() < 1e-3 && (s.min - (offset - a)).abs() < 1e-3);
    assert!(!s.lines.is_empty());
    assert!((s.lines[0].frequency_hz - f).abs() < 0.05, "{:?}", s.lines);
    assert!((s.lines[0].amplitude - a).abs() < 0.01 * a, "{:?}", s.lines);

    // Skip not on the grid: rounded up to the next sample.
    let s = summarize(&x, dt, 1.0005, 0, 0.0).unwrap();
    assert_eq!(s.samples, 1999);
    assert!((s.skipped_s - 1.001).abs() < 1e-12);
    assert!(s.lines.is_empty());
}

#[test]
fn bad_input_is_rejected() {
    let x = vec![1.0, 2.0, 3.0, 4.0, 5.0, 6.0];
    let invalid = |r: Result<_, CoreError>, what: &str| match r {
        Err(CoreError::InvalidArgument(msg)) => {
            assert!(
                msg.contains(what),
                "message {msg:?} should mention {what:?}"
            )
        }
        other => panic!("expected InvalidArgument mentioning {what:?}, got {other:?}"),
    };
    invalid(
        amplitude_spectrum(&[], 1e-3, Window::Hann, true).map(|_| ()),
        "empty",
    );
    invalid(summarize(&[], 1e-3, 0.0, 1, 0.0).map(|_| ()), "empty");
    for dt in [0.0, -1e-3, f64::NAN, f64::INFINITY] {
        invalid(
            amplitude_spectrum(&x, dt, Window::Rectangular, false).map(|_| ()),
            "dt",
        );
        invalid(summarize(&x, dt, 0.0, 1, 0.0).map(|_| ()), "dt");
    }
    invalid(
        summarize(&x, 1.0, 2.5, 1, 0.0).map(|_| ()),
        "leaves 3 of 6 samples",
    );
    invalid(
        summarize(&x, 1.0, 100.0, 1, 0.0).map(|_| ()),
        "leaves 0 of 6",
    );
    assert!(summarize(&x, 1.0, 2.0, 1, 0.0).is_ok()); // exactly 4 left
    invalid(summarize(&x, 1.0, -1.0, 1, 0.0).map(|_| ()), "skip");
    invalid(summarize(&x, 1.0, f64::NAN, 1, 0.0).map(|_| ()), "skip");
    invalid(
        amplitude_spectrum(&[1.0], 1.0, Window::Hann, false).map(|_| ()),
        "Hann",
    );
    assert!(amplitude_spectrum(&[1.0], 1.0, Window::Rectangular, false).is_ok());

    let mut bad = vec![0.0; 20];
    bad[7] = f64::NAN;
    bad[9] = f64::INFINITY;
    let e = amplitude_spectrum(&bad, 1e-3, Window::Hann, true).unwrap_err();
    assert!(matches!(e, CoreError::NonFinite { index: 7, .. }), "{e:?}");
    assert!(e.to_string().contains("index 7"), "{e}");
    let e = summarize(&bad, 1e-3, 0.0, 1, 0.0).unwrap_err();
    assert!(matches!(e, CoreError::NonFinite { index: 7, .. }), "{e:?}");
    bad[7] = 0.0;
    let e = summarize(&bad, 1e-3, 0.0, 1, 0.0).unwrap_err();
    assert!(matches!(e, CoreError::NonFinite { index: 9, .. }), "{e:?}");
}

#[test]
fn result_types_are_serializable() {
    fn is_serialize<T: serde::Serialize>() {}
    is_serialize::<Spectrum>();
    is_serialize::<SpectralLine>();
    is_serialize::<ChannelSummary>();
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// Parseval for the rectangular window: `Σ x² = n (a₀² + Σ a_k²/2 + a_{n/2}²)`,
    /// the Nyquist term only for even `n`.
    #[test]
    fn parseval_rectangular(
        x in prop::collection::vec(-1.0e3f64..1.0e3, 1..3000),
        dt in 1e-5f64..1.0,
        remove_mean in any::<bool>(),
    ) {
        let n = x.len();
        let s = amplitude_spectrum(&x, dt, Window::Rectangular, remove_mean).unwrap();
        let mean = if remove_mean { x.iter().sum::<f64>() / n as f64 } else { 0.0 };
        let energy: f64 = x.iter().map(|v| (v - mean) * (v - mean)).sum();
        let a = &s.amplitudes;
        let last = a.len() - 1;
        let mut spec = a[0] * a[0];
        for k in 1..a.len() {
            if n % 2 == 0 && k == last {
                spec += a[k] * a[k];
            } else {
                spec += 0.5 * a[k] * a[k];
            }
        }
        spec *= n as f64;
        let scale = energy.max(1e-300);
        prop_assert!((energy - spec).abs() <= 1e-9 * scale,
            "n={} energy={} spectrum={}", n, energy, spec);
    }
}
