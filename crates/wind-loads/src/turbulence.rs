//! Turbulence by harmonic superposition (paper Eq. 14; docs/theory/wind-loads.md §1–§2).
//!
//! ```text
//! v(t) = V₀ (1 + Σᵢ Aᵢ sin(ωᵢ t + φᵢ)),   Aᵢ = √(2 S_u(fᵢ) Δf) / V₀,   ωᵢ = 2π fᵢ
//! ```
//! (spectral representation, Shinozuka & Deodatis 1991), with the one-sided
//! PSD `S_u` in (m/s)²/Hz. The `N` lines are equally spaced and include both
//! band edges: `fᵢ = f_min + i Δf`, `i = 0 … N−1`, `Δf = (f_max − f_min)/(N − 1)`
//! (the grid of the example of docs/theory/wind-loads.md §2: 100 lines 0.1, 0.2, …, 10 Hz). Each line
//! carries the variance `S_u(fᵢ) Δf` of the band `fᵢ ± Δf/2`. The phases
//! `φᵢ = 2π uᵢ` come from [`fe_core::rng::SplitMix64`] seeded with
//! [`TurbulenceParams::seed`], drawn in line order, so a seed gives the same
//! series on every machine and thread count.

use std::f64::consts::PI;

use crate::error::{Result, WindError, positive};
use crate::series::WindSpeed;
use fe_core::rng::SplitMix64;

/// Longitudinal turbulence spectrum (one-sided, in f; docs/theory/wind-loads.md §1–§2).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Spectrum {
    /// Dryden (MIL-F-8785C form): `S = σ² (4L/V) / (1 + (2π f L/V)²)`.
    #[default]
    Dryden,
    /// von Kármán: `S = σ² (4L/V) / (1 + 70.8 (f L/V)²)^(5/6)`.
    VonKarman,
    /// Kaimal (IEC 61400-1): `S = σ² (4L/V) / (1 + 6 f L/V)^(5/3)`.
    Kaimal,
}

impl Spectrum {
    /// One-sided PSD (m/s)²/Hz at frequency `f` (Hz) for standard deviation
    /// `sigma` (m/s), length scale `length` (m) and mean speed `v0` (m/s).
    pub fn psd(self, f: f64, sigma: f64, length: f64, v0: f64) -> f64 {
        let s0 = sigma * sigma * 4.0 * length / v0;
        let n = f * length / v0;
        match self {
            Spectrum::Dryden => s0 / (1.0 + (2.0 * PI * n).powi(2)),
            Spectrum::VonKarman => s0 / (1.0 + 70.8 * n * n).powf(5.0 / 6.0),
            Spectrum::Kaimal => s0 / (1.0 + 6.0 * n).powf(5.0 / 3.0),
        }
    }

    /// Name (`"dryden"`, `"von_karman"`, `"kaimal"`).
    pub fn name(self) -> &'static str {
        match self {
            Spectrum::Dryden => "dryden",
            Spectrum::VonKarman => "von_karman",
            Spectrum::Kaimal => "kaimal",
        }
    }
}

/// IEC 61400-1 turbulence category (reference intensity `I_ref` at 15 m/s).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum IecClass {
    /// Category A+ (`I_ref = 0.18`, IEC 61400-1 ed. 4).
    APlus,
    /// Category A (`I_ref = 0.16`).
    A,
    /// Category B (`I_ref = 0.14`).
    B,
    /// Category C (`I_ref = 0.12`).
    C,
}

impl IecClass {
    /// Reference turbulence intensity `I_ref` (-).
    pub fn i_ref(self) -> f64 {
        match self {
            IecClass::APlus => 0.18,
            IecClass::A => 0.16,
            IecClass::B => 0.14,
            IecClass::C => 0.12,
        }
    }
}

/// How a line's amplitude is obtained from the spectrum.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum AmplitudeRule {
    /// `Aᵢ = √(2 S(fᵢ) Δf)/V₀`: the spectrum sampled at the line (paper Eq. 14,
    /// docs/theory/wind-loads.md §1–§2). Exact at the lines; in the steep f⁻² tail it
    /// underestimates the band integral of the continuous spectrum (−25 % for
    /// the first 0.1 Hz band of the Dryden example, −6 % for the second).
    #[default]
    Sampled,
    /// `Aᵢ = √(2 ∫ S df)/V₀` over the band `fᵢ ± Δf/2` (Simpson, 64 panels),
    /// so that the variance of every band equals that of the continuous spectrum.
    BandIntegrated,
}

/// Parameters of a synthesised turbulent wind (plain data).
#[derive(Debug, Clone, PartialEq)]
pub struct TurbulenceParams {
    /// Mean wind speed V₀ at hub height (m/s).
    pub mean_speed_m_s: f64,
    /// Spectrum shape.
    pub spectrum: Spectrum,
    /// Turbulence intensity σ_u / V₀ (-).
    pub intensity: f64,
    /// Length scale L of the spectrum formula (m).
    pub length_scale_m: f64,
    /// Lowest harmonic frequency (Hz).
    pub f_min_hz: f64,
    /// Highest harmonic frequency (Hz).
    pub f_max_hz: f64,
    /// Number of harmonics N (≥ 2).
    pub n_harmonics: usize,
    /// Seed of the phase generator.
    pub seed: u64,
    /// Amplitude rule.
    pub amplitude_rule: AmplitudeRule,
}

impl Default for TurbulenceParams {
    /// docs/theory/wind-loads.md §1–§2 example: Dryden, V₀ = 15 m/s, σ_u = 0.12 V₀,
    /// L = 340.2 m (the IEC Kaimal scale 8.1·0.7·min(80, 60) m), the paper's
    /// band 0.1–10 Hz with 100 lines, seed 2019.
    fn default() -> Self {
        TurbulenceParams {
            mean_speed_m_s: 15.0,
            spectrum: Spectrum::Dryden,
            intensity: 0.12,
            length_scale_m: 340.2,
            f_min_hz: 0.1,
            f_max_hz: 10.0,
            n_harmonics: 100,
            seed: 2019,
            amplitude_rule: AmplitudeRule::Sampled,
        }
    }
}

impl TurbulenceParams {
    /// IEC 61400-1 normal turbulence model defaults for mean speed `v0` (m/s)
    /// at hub height `hub_height` (m): `σ_u = I_ref (0.75 V₀ + 5.6)` (NTM,
    /// clause 6.3.2.3), `Λ₁ = 0.7 min(z, 60 m)`, length scale
    /// `8.1 Λ₁` for Kaimal (Annex C), `3.5 Λ₁` for von Kármán (isotropic
    /// model of IEC 61400-1 ed. 2 Annex B) and, as an assumption (no IEC
    /// value exists), `8.1 Λ₁` for Dryden. Band and lines as [`Default`].
    pub fn iec_ntm(v0: f64, hub_height: f64, class: IecClass, spectrum: Spectrum) -> Self {
        let lambda1 = 0.7 * hub_height.min(60.0);
        let length = match spectrum {
            Spectrum::Kaimal | Spectrum::Dryden => 8.1 * lambda1,
            Spectrum::VonKarman => 3.5 * lambda1,
        };
        let sigma = class.i_ref() * (0.75 * v0 + 5.6);
        TurbulenceParams {
            mean_speed_m_s: v0,
            spectrum,
            intensity: sigma / v0,
            length_scale_m: length,
            ..TurbulenceParams::default()
        }
    }

    /// Check ranges: V₀, L > 0, 0 ≤ I < 1, 0 ≤ f_min < f_max, N ≥ 2.
    pub fn validate(&self) -> Result<()> {
        positive("mean_speed_m_s", self.mean_speed_m_s)?;
        positive("length_scale_m", self.length_scale_m)?;
        if !(self.intensity.is_finite() && (0.0..1.0).contains(&self.intensity)) {
            return Err(WindError::InvalidParameter {
                name: "intensity",
                value: self.intensity,
                reason: "turbulence intensity must lie in [0, 1)".into(),
            });
        }
        if !(self.f_min_hz.is_finite() && self.f_min_hz >= 0.0) {
            return Err(WindError::InvalidParameter {
                name: "f_min_hz",
                value: self.f_min_hz,
                reason: "must be finite and >= 0".into(),
            });
        }
        if !(self.f_max_hz.is_finite() && self.f_max_hz > self.f_min_hz) {
            return Err(WindError::InvalidParameter {
                name: "f_max_hz",
                value: self.f_max_hz,
                reason: format!("must be finite and > f_min_hz = {}", self.f_min_hz),
            });
        }
        if self.n_harmonics < 2 {
            return Err(WindError::InvalidParameter {
                name: "n_harmonics",
                value: self.n_harmonics as f64,
                reason: "at least 2 harmonics are needed".into(),
            });
        }
        Ok(())
    }

    /// σ_u (m/s).
    pub fn sigma(&self) -> f64 {
        self.intensity * self.mean_speed_m_s
    }

    /// Line spacing Δf (Hz).
    pub fn delta_f(&self) -> f64 {
        (self.f_max_hz - self.f_min_hz) / (self.n_harmonics.max(2) - 1) as f64
    }

    /// Target one-sided PSD (m/s)²/Hz at `f` (Hz).
    pub fn target_psd(&self, f: f64) -> f64 {
        self.spectrum
            .psd(f, self.sigma(), self.length_scale_m, self.mean_speed_m_s)
    }

    /// `∫ S df` (m/s)² over `[a, b]` (Hz, clipped at 0) by composite Simpson
    /// with 64 panels.
    pub fn band_variance(&self, a: f64, b: f64) -> f64 {
        let a = a.max(0.0);
        let n = 64;
        let h = (b - a) / n as f64;
        let mut s = self.target_psd(a) + self.target_psd(b);
        for i in 1..n {
            let w = if i % 2 == 1 { 4.0 } else { 2.0 };
            s += w * self.target_psd(a + i as f64 * h);
        }
        s * h / 3.0
    }

    /// Variance carried by line `f` (m/s)² under the amplitude rule.
    pub fn line_variance(&self, f: f64) -> f64 {
        let df = self.delta_f();
        match self.amplitude_rule {
            AmplitudeRule::Sampled => self.target_psd(f) * df,
            AmplitudeRule::BandIntegrated => self.band_variance(f - 0.5 * df, f + 0.5 * df),
        }
    }
}

/// A synthesised turbulent wind speed (Eq. 14), frozen at construction.
#[derive(Debug, Clone, PartialEq)]
pub struct Turbulence {
    params: TurbulenceParams,
    /// Line frequencies (Hz).
    freqs: Vec<f64>,
    /// Angular frequencies (rad/s).
    omegas: Vec<f64>,
    /// Relative amplitudes Aᵢ (-).
    amps: Vec<f64>,
    /// Phases φᵢ (rad).
    phases: Vec<f64>,
}

impl Turbulence {
    /// Build the harmonics from validated parameters.
    pub fn new(params: TurbulenceParams) -> Result<Self> {
        params.validate()?;
        let n = params.n_harmonics;
        let df = params.delta_f();
        let mut rng = SplitMix64::new(params.seed);
        let mut freqs = Vec::with_capacity(n);
        let mut amps = Vec::with_capacity(n);
        let mut phases = Vec::with_capacity(n);
        for i in 0..n {
            let f = params.f_min_hz + i as f64 * df;
            freqs.push(f);
            amps.push((2.0 * params.line_variance(f)).sqrt() / params.mean_speed_m_s);
            phases.push(2.0 * PI * rng.next_f64());
        }
        let omegas = freqs.iter().map(|f| 2.0 * PI * f).collect();
        Ok(Turbulence {
            params,
            freqs,
            omegas,
            amps,
            phases,
        })
    }

    /// The parameters.
    pub fn params(&self) -> &TurbulenceParams {
        &self.params
    }

    /// Line frequencies fᵢ (Hz).
    pub fn frequencies(&self) -> &[f64] {
        &self.freqs
    }

    /// Relative amplitudes Aᵢ (-).
    pub fn amplitudes(&self) -> &[f64] {
        &self.amps
    }

    /// Phases φᵢ (rad).
    pub fn phases(&self) -> &[f64] {
        &self.phases
    }

    /// Variance of the synthesised speed, `Σ (V₀ Aᵢ)²/2` (m/s)².
    pub fn variance(&self) -> f64 {
        let v0 = self.params.mean_speed_m_s;
        self.amps.iter().map(|a| 0.5 * (v0 * a).powi(2)).sum()
    }

    /// Wind speed v(t) (m/s) at time `t` (s), Eq. 14 (may be ≤ 0 for
    /// unphysically strong turbulence; [`WindSpeed::speed`] rejects that).
    pub fn value(&self, t: f64) -> f64 {
        let mut s = 0.0;
        for i in 0..self.amps.len() {
            s += self.amps[i] * (self.omegas[i] * t + self.phases[i]).sin();
        }
        self.params.mean_speed_m_s * (1.0 + s)
    }
}

/// Samples between exact re-evaluations of the harmonics' phases in
/// [`Turbulence::values_on_grid`]: the rotation recurrence's rounding grows
/// by about an ulp per step, so 512 steps keep it near 1e-13.
const GRID_ANCHOR: usize = 512;

impl Turbulence {
    /// Eq. 14 at the uniform grid `t_k = k·h` (s) into `out` (m/s), equal to
    /// [`Turbulence::value`] at each point to rounding (about 1e-13 of V₀).
    ///
    /// Each harmonic is advanced by a rotation, `(cos, sin)(θ + ωh) =
    /// R(ωh)(cos, sin)(θ)`, over blocks of 512 samples whose
    /// first phase is evaluated exactly: four multiply-adds per harmonic and
    /// sample instead of a sine (the inner loop runs over the harmonics and
    /// vectorises). Cost O(N·K) flops for N harmonics and K samples, plus
    /// N·K/512 sine-cosine pairs.
    pub fn values_on_grid(&self, h: f64, out: &mut [f64]) {
        let n = self.amps.len();
        let (step_cos, step_sin): (Vec<f64>, Vec<f64>) = self
            .omegas
            .iter()
            .map(|w| {
                let (s, c) = (w * h).sin_cos();
                (c, s)
            })
            .unzip();
        let (mut c, mut s) = (vec![0.0; n], vec![0.0; n]);
        let v0 = self.params.mean_speed_m_s;
        for (b, block) in out.chunks_mut(GRID_ANCHOR).enumerate() {
            let t0 = (b * GRID_ANCHOR) as f64 * h;
            for i in 0..n {
                (s[i], c[i]) = (self.omegas[i] * t0 + self.phases[i]).sin_cos();
            }
            for v in block.iter_mut() {
                let mut sum = 0.0;
                for i in 0..n {
                    sum += self.amps[i] * s[i];
                    let (ci, si) = (c[i], s[i]);
                    c[i] = ci * step_cos[i] - si * step_sin[i];
                    s[i] = si * step_cos[i] + ci * step_sin[i];
                }
                *v = v0 * (1.0 + sum);
            }
        }
    }
}

/// A synthesised speed that must stay positive.
fn positive_speed(v: f64, t: f64) -> Result<f64> {
    if v > 0.0 && v.is_finite() {
        Ok(v)
    } else {
        Err(WindError::NonPositiveWind {
            value: v,
            time: t,
            origin: " (synthesised turbulence; lower the intensity)".into(),
        })
    }
}

impl WindSpeed for Turbulence {
    fn speed(&self, t: f64) -> Result<f64> {
        positive_speed(self.value(t), t)
    }

    fn speeds_on_grid(&self, h: f64, out: &mut [f64]) -> Result<()> {
        self.values_on_grid(h, out);
        for (k, &v) in out.iter().enumerate() {
            positive_speed(v, k as f64 * h)?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The recurrence equals the pointwise formula: 200,001 samples at
    /// 0.25 ms (50 s, 390 blocks), worst 1e-12 of V₀ allowed (rounding of
    /// 512 rotations, ~1e-13, plus that of the exact sines at t ≈ 50 s).
    #[test]
    fn grid_values_equal_pointwise_values() {
        let t = Turbulence::new(TurbulenceParams::default()).unwrap();
        let h = 2.5e-4;
        let mut grid = vec![0.0; 200_001];
        t.speeds_on_grid(h, &mut grid).unwrap();
        let v0 = t.params().mean_speed_m_s;
        let worst = grid
            .iter()
            .enumerate()
            .map(|(k, g)| (g - t.value(k as f64 * h)).abs() / v0)
            .fold(0.0f64, f64::max);
        assert!(worst < 1e-12, "{worst}");
    }

    #[test]
    fn spectra_share_zero_frequency_limit() {
        for s in [Spectrum::Dryden, Spectrum::VonKarman, Spectrum::Kaimal] {
            let p = s.psd(0.0, 2.0, 100.0, 10.0);
            assert!((p - 4.0 * 4.0 * 100.0 / 10.0).abs() < 1e-12, "{}", s.name());
        }
    }

    #[test]
    fn same_seed_same_series_other_seed_differs() {
        let a = Turbulence::new(TurbulenceParams::default()).unwrap();
        let b = Turbulence::new(TurbulenceParams::default()).unwrap();
        let c = Turbulence::new(TurbulenceParams {
            seed: 7,
            ..TurbulenceParams::default()
        })
        .unwrap();
        for i in 0..100 {
            let t = 0.37 * i as f64;
            assert_eq!(a.value(t).to_bits(), b.value(t).to_bits());
        }
        assert_ne!(a.phases(), c.phases());
    }

    #[test]
    fn invalid_parameters_are_rejected() {
        for p in [
            TurbulenceParams {
                mean_speed_m_s: 0.0,
                ..Default::default()
            },
            TurbulenceParams {
                mean_speed_m_s: -3.0,
                ..Default::default()
            },
            TurbulenceParams {
                intensity: 1.5,
                ..Default::default()
            },
            TurbulenceParams {
                f_max_hz: 0.05,
                ..Default::default()
            },
            TurbulenceParams {
                n_harmonics: 1,
                ..Default::default()
            },
            TurbulenceParams {
                length_scale_m: f64::NAN,
                ..Default::default()
            },
        ] {
            assert!(Turbulence::new(p).is_err());
        }
    }

    #[test]
    fn iec_ntm_values() {
        // IEC 61400-1 NTM: σ = I_ref (0.75 V + 5.6); Λ₁ = 0.7·min(80, 60) = 42 m.
        let p = TurbulenceParams::iec_ntm(15.0, 80.0, IecClass::B, Spectrum::Kaimal);
        assert!((p.sigma() - 0.14 * (0.75 * 15.0 + 5.6)).abs() < 1e-12);
        assert!((p.length_scale_m - 8.1 * 42.0).abs() < 1e-9);
    }
}
