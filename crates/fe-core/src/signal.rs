//! Post-processing of uniformly sampled response histories: one-sided
//! amplitude spectra, their largest spectral lines and per-channel summary
//! statistics (mean, amplitude, rms).
//!
//! # Conventions
//! * A channel is a slice `x` of samples taken every `dt` seconds, sample `j`
//!   at `t = j · dt` (so the first sample is at `t = 0`). Values are in the
//!   channel's own unit (m, rad, N, N·m, …); amplitudes and means carry that
//!   unit, frequencies are in Hz.
//! * [`amplitude_spectrum`] returns the one-sided spectrum at the `n/2 + 1`
//!   frequencies `k / (n · dt)` (`n` samples), scaled so that a sinusoid
//!   `A sin(2π f t)` whose frequency falls on a bin reads `A` there.
//!
//! # Cost
//! [`amplitude_spectrum`] (and therefore [`summarize`]) is O(n log n) for any
//! `n`, not only powers of two: `realfft`/`rustfft` plan mixed-radix,
//! Rader or Bluestein algorithms for the prime factors of `n`. Memory: one
//! copy of the samples and `n/2 + 1` complex values. [`largest_lines`] is
//! O(m log m) in the number `m` of bins, [`amplitude_near`] is
//! O(log m + bins in the window).

use std::cell::RefCell;
use std::f64::consts::{PI, TAU};
use std::sync::Arc;

use realfft::{RealFftPlanner, RealToComplex};

use crate::error::{CoreError, Result};

/// Context string of [`CoreError::NonFinite`] for a bad sample.
const SAMPLE_CONTEXT: &str = "signal samples";

/// Fewest samples that [`summarize`] accepts after skipping the transient.
const MIN_SUMMARY_SAMPLES: usize = 4;

/// A neighbour of a spectral maximum below this fraction of the maximum is
/// treated as rounding noise and the line is not refined (its bin value and
/// frequency are kept). This keeps an on-bin tone of a rectangular spectrum,
/// whose neighbours are ~1e-16 of the peak, exact.
const REFINE_NEIGHBOUR_FLOOR: f64 = 1e-6;

/// Window applied to the samples before the FFT.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Window {
    /// No window (all weights 1, coherent gain 1). Exact for lines on a bin,
    /// strong leakage (scalloping loss up to 36 %) off-bin.
    Rectangular,
    /// Periodic ("DFT-even") Hann window `w_j = 0.5 (1 − cos(2π j / n))`,
    /// coherent gain exactly 0.5. An on-bin line leaks only into its two
    /// neighbours (each at half its amplitude); scalloping loss off-bin is at
    /// most 15 %, recovered by [`largest_lines`]. Needs at least 2 samples.
    Hann,
}

impl Window {
    /// Coherent gain `Σ w_j / n` (dimensionless) of the window.
    fn coherent_gain(self) -> f64 {
        match self {
            Window::Rectangular => 1.0,
            Window::Hann => 0.5,
        }
    }
}

/// One-sided amplitude spectrum of a uniformly sampled signal.
///
/// `frequencies_hz[k] = k / (n dt)` for `k = 0..=n/2` (Hz), `n` the number of
/// samples. `amplitudes[k]` (unit of the signal) is scaled so that a sinusoid
/// `A sin(2π f t)` whose `f` falls on a bin gives `A` at that bin, with the
/// window's coherent gain removed (Hann: divided by 0.5):
/// `amplitudes[k] = 2 |X_k| / (n g)` for `0 < k < n/2`, and `|X_k| / (n g)`
/// for the DC bin `k = 0` (the magnitude of the mean, of the windowed mean
/// for Hann) and, for even `n`, the Nyquist bin `k = n/2`, where `X_k` is the
/// DFT of the windowed samples and `g` the coherent gain. Amplitudes are
/// non-negative.
///
/// For the rectangular window this makes Parseval's theorem read
/// `mean(x²) = a₀² + Σ_{0<k<n/2} a_k²/2 + a_{n/2}²` (last term for even `n`).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Spectrum {
    /// Bin frequencies `k / (n dt)` (Hz), ascending from 0.
    pub frequencies_hz: Vec<f64>,
    /// Amplitude at each bin (unit of the signal), see the type's docs.
    pub amplitudes: Vec<f64>,
}

/// A spectral peak.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct SpectralLine {
    /// Frequency of the line (Hz), refined between bins (see [`largest_lines`]).
    pub frequency_hz: f64,
    /// Amplitude of the line (unit of the signal), corrected for the
    /// scalloping loss of the Hann window (see [`largest_lines`]).
    pub amplitude: f64,
}

/// Summary statistics of one channel, computed by [`summarize`] over the
/// samples left after skipping the start-up transient.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ChannelSummary {
    /// Arithmetic mean (unit of the signal).
    pub mean: f64,
    /// Half the peak-to-peak value, `(max − min) / 2` (unit of the signal).
    pub amplitude: f64,
    /// Root mean square about the mean, `sqrt(Σ (x − mean)² / samples)`
    /// (unit of the signal; the population standard deviation).
    pub rms: f64,
    /// Smallest sample (unit of the signal).
    pub min: f64,
    /// Largest sample (unit of the signal).
    pub max: f64,
    /// Time actually skipped (s): the time `i₀ · dt` of the first retained
    /// sample, i.e. the requested skip rounded up to the sampling grid.
    pub skipped_s: f64,
    /// Number of retained samples.
    pub samples: usize,
    /// The largest lines of the Hann spectrum of the retained samples (mean
    /// removed), largest first.
    pub lines: Vec<SpectralLine>,
}

/// How many forward plans each thread keeps: a run's summaries alternate
/// between a few lengths (the channel length, the order spectra's
/// power-of-two length), so one slot would re-plan on every call.
const PLANS_KEPT: usize = 4;

thread_local! {
    /// The forward plans of the most recently transformed lengths on this
    /// thread, most recent first.
    static RECENT_PLANS: RefCell<Vec<Arc<dyn RealToComplex<f64>>>> = const { RefCell::new(Vec::new()) };
}

/// Forward real FFT plan of length `n`, reusing one of this thread's
/// [`PLANS_KEPT`] most recent plans when the length matches (the channels of
/// one run share their lengths, and planning costs about as much as the
/// transform). The memory held is bounded by the few largest recent lengths.
fn forward_plan(n: usize) -> Arc<dyn RealToComplex<f64>> {
    let fresh = || RealFftPlanner::<f64>::new().plan_fft_forward(n);
    RECENT_PLANS
        .try_with(|cell| match cell.try_borrow_mut() {
            Ok(mut plans) => {
                let plan = match plans.iter().position(|p| p.len() == n) {
                    Some(i) => plans.remove(i),
                    None => fresh(),
                };
                plans.insert(0, Arc::clone(&plan));
                plans.truncate(PLANS_KEPT);
                plan
            }
            Err(_) => fresh(),
        })
        .unwrap_or_else(|_| fresh())
}

/// Multiply `input[j] = (x[j] − offset)` by the periodic Hann window
/// `0.5 (1 − cos(2π j / n))`, writing into `input` (same length as `x`,
/// `n ≥ 2`).
///
/// `cos(2π j / n)` is evaluated by angle addition, `cos(a + b) = cos a cos b
/// − sin a sin b`, from a table of `B ≈ √(n/2)` offsets `b` and one
/// `sin_cos` per block of `B` samples, so about `√(2n)` trigonometric calls
/// instead of `n/2` (each product is within a few ulp of the direct value);
/// `w_j = w_{n−j}` gives the second half.
fn apply_hann(x: &[f64], offset: f64, input: &mut [f64]) {
    let n = x.len().min(input.len());
    if n == 0 {
        return;
    }
    let nf = n as f64;
    let half = n / 2;
    let block = ((half as f64).sqrt() as usize).max(1);
    let table: Vec<(f64, f64)> = (0..block)
        .map(|i| (TAU * i as f64 / nf).sin_cos())
        .collect();
    input[0] = 0.0; // w_0 = 0
    let mut start = 0;
    while start <= half {
        let (sa, ca) = (TAU * start as f64 / nf).sin_cos();
        for (i, &(sb, cb)) in table.iter().enumerate() {
            let j = start + i;
            if j > half {
                break;
            }
            if j == 0 {
                continue;
            }
            let cos = ca * cb - sa * sb;
            let w = 0.5 - 0.5 * cos;
            input[j] = w * (x[j] - offset);
            let m = n - j;
            if m != j {
                input[m] = w * (x[m] - offset);
            }
        }
        start += block;
    }
}

/// Check `dt` (s): finite and strictly positive.
fn check_dt(dt: f64) -> Result<()> {
    if !(dt.is_finite() && dt > 0.0) {
        return Err(CoreError::InvalidArgument(format!(
            "signal: the sampling interval dt must be finite and > 0 s, got {dt}"
        )));
    }
    Ok(())
}

/// Check that `x` is non-empty and all samples are finite; a bad sample is
/// reported by its index in `x`.
fn check_samples(x: &[f64]) -> Result<()> {
    if x.is_empty() {
        return Err(CoreError::InvalidArgument(
            "signal: the time series is empty (no samples)".into(),
        ));
    }
    if let Some(index) = x.iter().position(|v| !v.is_finite()) {
        return Err(CoreError::NonFinite {
            context: SAMPLE_CONTEXT,
            index,
        });
    }
    Ok(())
}

/// Compensated (Neumaier) sum, so that the mean of a long channel with a
/// large offset keeps its last digits.
fn neumaier_sum(values: impl Iterator<Item = f64>) -> f64 {
    let mut sum = 0.0_f64;
    let mut comp = 0.0_f64;
    for v in values {
        let t = sum + v;
        if sum.abs() >= v.abs() {
            comp += (sum - t) + v;
        } else {
            comp += (v - t) + sum;
        }
        sum = t;
    }
    sum + comp
}

/// Arithmetic mean of a non-empty slice.
fn mean_of(x: &[f64]) -> f64 {
    neumaier_sum(x.iter().copied()) / x.len() as f64
}

/// One-sided amplitude spectrum of `x` (sampled every `dt` s) after applying
/// `window`; with `remove_mean` the arithmetic mean of the samples is
/// subtracted first (before windowing; with the rectangular window the DC
/// bin is then zero up to rounding, with Hann it holds only the leakage of
/// the lowest lines). See [`Spectrum`] for the frequencies and the scaling.
///
/// Cost: O(n log n) for any length `n` (real-to-complex FFT planned by
/// `realfft::RealFftPlanner`), O(n) extra memory. The plan of the last length
/// used is kept per thread, so that repeated calls with the same `n` (all
/// channels of one run) skip the planning.
///
/// # Errors
/// * [`CoreError::InvalidArgument`] if `x` is empty, `dt` is not finite and
///   positive, or the Hann window is asked for fewer than 2 samples;
/// * [`CoreError::NonFinite`] naming the index of the first NaN or infinite
///   sample;
/// * [`CoreError::Backend`] if the FFT library reports an error (buffer
///   length mismatch; not expected).
pub fn amplitude_spectrum(
    x: &[f64],
    dt: f64,
    window: Window,
    remove_mean: bool,
) -> Result<Spectrum> {
    check_samples(x)?;
    check_dt(dt)?;
    let n = x.len();
    if window == Window::Hann && n < 2 {
        return Err(CoreError::InvalidArgument(format!(
            "signal: the Hann window needs at least 2 samples, got {n}"
        )));
    }
    let offset = if remove_mean { mean_of(x) } else { 0.0 };

    let fft = forward_plan(n);
    let mut input = fft.make_input_vec();
    match window {
        Window::Rectangular => {
            for (dst, &v) in input.iter_mut().zip(x) {
                *dst = v - offset;
            }
        }
        Window::Hann => apply_hann(x, offset, &mut input),
    }
    let mut output = fft.make_output_vec();
    fft.process(&mut input, &mut output).map_err(|e| {
        CoreError::Backend(format!("realfft forward transform of {n} samples: {e}"))
    })?;

    let scale = 1.0 / (n as f64 * window.coherent_gain());
    let nyquist = if n % 2 == 0 { Some(n / 2) } else { None };
    let amplitudes = output
        .iter()
        .enumerate()
        .map(|(k, c)| {
            // |c| as √(re² + im²): `norm` (hypot) guards against overflow
            // that finite samples cannot reach (|c| ≤ n·max|x|), at several
            // times the cost; the two differ by at most an ulp
            let m = (c.re * c.re + c.im * c.im).sqrt() * scale;
            if k == 0 || Some(k) == nyquist {
                m
            } else {
                2.0 * m
            }
        })
        .collect();
    let df = n as f64 * dt;
    let frequencies_hz = (0..output.len()).map(|k| k as f64 / df).collect();
    Ok(Spectrum {
        frequencies_hz,
        amplitudes,
    })
}

/// Magnitude of the Hann window's (continuous, `n ≫ 1`) spectral kernel at
/// `delta` bins from its centre, normalised to 1 at 0:
/// `sinc(δ) / (1 − δ²)`, with `sinc(δ) = sin(π δ) / (π δ)`. Used for
/// `|δ| ≤ 0.5`, where it falls from 1 to 0.8488.
fn hann_kernel(delta: f64) -> f64 {
    let d = delta.abs();
    if d < 1e-9 {
        return 1.0;
    }
    let sinc = (PI * d).sin() / (PI * d);
    sinc / (1.0 - d * d)
}

/// The line at the local maximum `k` of `s`, refined between bins.
///
/// Frequency: a parabola through the natural logarithm of the amplitudes at
/// bins `k − 1, k, k + 1`, `α, β, γ`, peaks at `p = (α − γ) / (2 (α − 2β + γ))`
/// bins from bin `k` (clamped to ±0.5); the line's frequency is
/// `f_k + p · Δf`. The log-parabola ("Gaussian") fit is exact for a Gaussian
/// lobe; for the Hann window its bias is below 0.016 bin.
///
/// Amplitude: the bin value divided by the Hann kernel at the offset,
/// `a_k / (sinc(p) / (1 − p²))`, which undoes the Hann scalloping loss.
/// Justification (measured for a unit tone, n = 4096, Hann): the raw bin
/// value is up to 15.1 % low (offset ½ bin), the peak of the log-parabola
/// itself up to 3.8 % high (offset ½ bin), the kernel-corrected value is
/// within 0.7 % for every offset — the < 2 % target needs the correction.
/// The correction factor lies in [1, 1.178]; on a rectangular spectrum it
/// still moves an off-bin line towards its true amplitude without
/// overshooting (the rectangular loss is larger than Hann's), and an on-bin
/// rectangular line is left exact (its neighbours are rounding noise,
/// below [`REFINE_NEIGHBOUR_FLOOR`] of the peak, so no refinement is done).
///
/// Without two positive neighbours above that floor, or at the last bin, or
/// if the log-amplitudes are not concave, the bin's own frequency and value
/// are returned.
fn refine_line(freqs: &[f64], amps: &[f64], k: usize) -> SpectralLine {
    let bin = SpectralLine {
        frequency_hz: freqs[k],
        amplitude: amps[k],
    };
    if k == 0 || k + 1 >= amps.len() || k + 1 >= freqs.len() {
        return bin;
    }
    let (l, c, r) = (lobe_value(amps, k - 1), amps[k], amps[k + 1]);
    let floor = REFINE_NEIGHBOUR_FLOOR * c;
    if !(c > 0.0 && l > floor && r > floor && c.is_finite() && l.is_finite() && r.is_finite()) {
        return bin;
    }
    let (la, lb, lc) = (l.ln(), c.ln(), r.ln());
    let curvature = la - 2.0 * lb + lc;
    if !(curvature < 0.0) {
        return bin;
    }
    let p = (0.5 * (la - lc) / curvature).clamp(-0.5, 0.5);
    let df = 0.5 * (freqs[k + 1] - freqs[k - 1]);
    SpectralLine {
        frequency_hz: freqs[k] + p * df,
        amplitude: c / hann_kernel(p),
    }
}

/// Amplitude of bin `k` on the scale of the bins `k ≥ 1` for comparing
/// neighbours: the DC bin is not doubled by the one-sided scaling, so it is
/// doubled here. Without this, a Hann spectrum with a mean would show bin 1
/// (which holds the DC leakage, equal to the mean) as a spurious maximum
/// whenever rounding puts it a hair above the DC bin.
fn lobe_value(a: &[f64], k: usize) -> f64 {
    if k == 0 { 2.0 * a[0] } else { a[k] }
}

/// Whether bin `k` of `a` is a local maximum: positive, strictly above its
/// left neighbour, at least its right one (the last bin only needs the left
/// one); neighbours compared through [`lobe_value`]. A flat top is reported
/// once, at its left end.
fn is_local_max(a: &[f64], k: usize) -> bool {
    let v = a[k];
    if !(v > 0.0) || k == 0 {
        return false;
    }
    let left_ok = v > lobe_value(a, k - 1);
    let right_ok = k + 1 >= a.len() || v >= a[k + 1];
    left_ok && right_ok
}

/// The `count` largest spectral lines of `s`, largest first.
///
/// Candidates are the local maxima of the amplitude (a bin strictly above its
/// left neighbour and not below its right one; the DC bin, doubled to the
/// one-sided scale of the others, only serves as the left neighbour of bin 1),
/// excluding the DC bin, each refined as below and ranked by refined
/// amplitude (ties: lower frequency first). A candidate whose refined
/// frequency lies within `min_separation_hz` (Hz, inclusive) of a line
/// already chosen is skipped, so that side lobes and the skirts of a strong
/// line do not crowd out other lines; a `min_separation_hz` of zero,
/// negative or NaN disables this filter.
///
/// Each line is refined over the 3 bins around its maximum: the frequency by
/// parabolic interpolation of the log amplitude (bias below 0.016 bin for
/// the Hann window), the amplitude by dividing the bin value by the Hann
/// window's kernel at the interpolated offset (error below 0.7 % for a Hann
/// spectrum at any offset, instead of up to 15 % scalloping loss for the raw
/// bin value or 3.8 % for the log-parabola's peak). A line whose neighbours
/// are below 1e-6 of it (an on-bin line of a rectangular spectrum) keeps its
/// exact bin frequency and value. See the module source (`refine_line`) for
/// the measured figures.
///
/// Fewer than `count` lines are returned if the spectrum has fewer maxima.
/// `s.frequencies_hz` must be ascending and uniformly spaced, as built by
/// [`amplitude_spectrum`]; bins beyond the shorter of its two vectors are
/// ignored. Cost: O(m log m) for `m` bins plus O(m · count) at worst for the
/// separation test.
pub fn largest_lines(s: &Spectrum, count: usize, min_separation_hz: f64) -> Vec<SpectralLine> {
    largest_lines_of(&s.frequencies_hz, &s.amplitudes, count, min_separation_hz)
}

/// [`largest_lines`] on a spectrum given as its two slices: `freqs` (any
/// unit, ascending and uniformly spaced; Hz for [`Spectrum`], orders for
/// `crate::order`) and `amps`; `min_separation` is in the unit of `freqs`.
/// The returned lines carry that unit in `frequency_hz`. Shared by
/// [`largest_lines`] and `crate::order::largest_order_lines`, so that the
/// line search and refinement exist once.
pub(crate) fn largest_lines_of(
    freqs: &[f64],
    amps: &[f64],
    count: usize,
    min_separation: f64,
) -> Vec<SpectralLine> {
    let m = amps.len().min(freqs.len());
    if count == 0 || m < 2 {
        return Vec::new();
    }
    let amps = &amps[..m];
    let freqs = &freqs[..m];
    // Refine every maximum first, so that the ranking is by the corrected
    // amplitude (an off-bin line loses up to 15 % in its bin value).
    let mut candidates: Vec<SpectralLine> = (1..m)
        .filter(|&k| is_local_max(amps, k))
        .map(|k| refine_line(freqs, amps, k))
        .collect();
    candidates.sort_by(|a, b| {
        b.amplitude
            .total_cmp(&a.amplitude)
            .then(a.frequency_hz.total_cmp(&b.frequency_hz))
    });

    let separate = min_separation > 0.0;
    let mut lines: Vec<SpectralLine> = Vec::with_capacity(count.min(candidates.len()));
    for line in candidates {
        if lines.len() == count {
            break;
        }
        if separate
            && lines
                .iter()
                .any(|l| (l.frequency_hz - line.frequency_hz).abs() <= min_separation)
        {
            continue;
        }
        lines.push(line);
    }
    lines
}

/// The line of `s` nearest to `f_hz`: the largest bin among those whose
/// frequency lies within `f_hz ± tolerance_hz` (Hz, inclusive), for checks
/// such as "the 165.63 Hz line is the strongest mesh line".
///
/// If that bin is a local maximum of the whole spectrum (and not the DC
/// bin), the line is refined exactly as by [`largest_lines`], so both report
/// the same frequency and amplitude for the same peak; otherwise (the window
/// only catches the skirt of a line outside it) the bin's own frequency and
/// value are returned.
///
/// Returns `None` if no bin lies in the window, if `f_hz` or `tolerance_hz`
/// is not finite, or if `tolerance_hz` is negative. `s.frequencies_hz` must
/// be ascending (as built by [`amplitude_spectrum`]). Cost: O(log m) to find
/// the window plus its number of bins.
pub fn amplitude_near(s: &Spectrum, f_hz: f64, tolerance_hz: f64) -> Option<SpectralLine> {
    if !(f_hz.is_finite() && tolerance_hz.is_finite() && tolerance_hz >= 0.0) {
        return None;
    }
    let m = s.amplitudes.len().min(s.frequencies_hz.len());
    let amps = &s.amplitudes[..m];
    let freqs = &s.frequencies_hz[..m];
    let lo = freqs.partition_point(|&f| f < f_hz - tolerance_hz);
    let hi = freqs.partition_point(|&f| f <= f_hz + tolerance_hz);
    if lo >= hi {
        return None;
    }
    let mut best = lo;
    for k in lo + 1..hi {
        if amps[k].total_cmp(&amps[best]).is_gt() {
            best = k;
        }
    }
    if is_local_max(amps, best) {
        Some(refine_line(freqs, amps, best))
    } else {
        Some(SpectralLine {
            frequency_hz: freqs[best],
            amplitude: amps[best],
        })
    }
}

/// Index of the first sample at or after `skip_s` seconds, for samples at
/// `j · dt`. A ratio `skip_s / dt` within 1e-9 (relative) of an integer is
/// taken as that integer, so that e.g. 0.1 s at dt = 1 ms skips exactly
/// 100 samples despite rounding.
fn first_retained(skip_s: f64, dt: f64) -> f64 {
    let r = skip_s / dt;
    let nearest = r.round();
    if (r - nearest).abs() <= 1e-9 * r.abs().max(1.0) {
        nearest
    } else {
        r.ceil()
    }
}

/// Summary of the channel `x` sampled every `dt` s starting at `t = 0`.
///
/// The first `skip_s` seconds (start-up transient) are skipped: the retained
/// samples start at the first `t = j · dt ≥ skip_s` (see
/// [`ChannelSummary::skipped_s`]). Over the rest: the mean, the amplitude
/// `(max − min) / 2`, the rms about the mean, min and max, and the
/// `n_lines` largest lines ([`largest_lines`] with `min_separation_hz`, Hz)
/// of the Hann spectrum of the rest with its mean removed.
///
/// Cost: O(n log n) (the spectrum), O(n) memory.
///
/// # Errors
/// * [`CoreError::InvalidArgument`] if `x` is empty, `dt` is not finite and
///   positive, `skip_s` is negative or not finite, or skipping leaves fewer
///   than 4 samples;
/// * [`CoreError::NonFinite`] naming the index (in `x`) of the first NaN or
///   infinite sample — the whole series is checked, skipped part included.
pub fn summarize(
    x: &[f64],
    dt: f64,
    skip_s: f64,
    n_lines: usize,
    min_separation_hz: f64,
) -> Result<ChannelSummary> {
    check_samples(x)?;
    check_dt(dt)?;
    if !(skip_s.is_finite() && skip_s >= 0.0) {
        return Err(CoreError::InvalidArgument(format!(
            "signal: the transient to skip must be finite and >= 0 s, got {skip_s}"
        )));
    }
    let n = x.len();
    let start = first_retained(skip_s, dt);
    let remaining = if start >= n as f64 {
        0
    } else {
        n - start as usize
    };
    if remaining < MIN_SUMMARY_SAMPLES {
        return Err(CoreError::InvalidArgument(format!(
            "signal: skipping the first {skip_s} s (dt = {dt} s) leaves {remaining} of {n} samples; \
             at least {MIN_SUMMARY_SAMPLES} are needed"
        )));
    }
    let i0 = n - remaining;
    let rest = &x[i0..];

    let mean = mean_of(rest);
    let mut min = f64::INFINITY;
    let mut max = f64::NEG_INFINITY;
    for &v in rest {
        min = min.min(v);
        max = max.max(v);
    }
    let var = neumaier_sum(rest.iter().map(|&v| (v - mean) * (v - mean))) / remaining as f64;
    let spectrum = amplitude_spectrum(rest, dt, Window::Hann, true)?;
    let lines = largest_lines(&spectrum, n_lines, min_separation_hz);
    Ok(ChannelSummary {
        mean,
        amplitude: 0.5 * (max - min),
        rms: var.sqrt(),
        min,
        max,
        skipped_s: i0 as f64 * dt,
        samples: remaining,
        lines,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tone(n: usize, dt: f64, a: f64, f: f64) -> Vec<f64> {
        (0..n)
            .map(|j| a * (TAU * f * j as f64 * dt).sin())
            .collect()
    }

    #[test]
    fn frequencies_are_k_over_n_dt() {
        let s = amplitude_spectrum(&[1.0; 10], 0.01, Window::Rectangular, false).unwrap();
        assert_eq!(s.frequencies_hz.len(), 6);
        assert_eq!(s.amplitudes.len(), 6);
        for (k, f) in s.frequencies_hz.iter().enumerate() {
            assert!((f - k as f64 * 10.0).abs() < 1e-12);
        }
        let s = amplitude_spectrum(&[1.0; 11], 0.01, Window::Hann, false).unwrap();
        assert_eq!(s.frequencies_hz.len(), 6);
    }

    #[test]
    fn skip_rounds_to_grid() {
        assert_eq!(first_retained(0.1, 0.001), 100.0);
        assert_eq!(first_retained(0.1005, 0.001), 101.0);
        assert_eq!(first_retained(0.0, 0.001), 0.0);
    }

    #[test]
    fn hann_kernel_values() {
        assert_eq!(hann_kernel(0.0), 1.0);
        // sinc(1/2) / (3/4) = (2/π)(4/3)
        assert!((hann_kernel(0.5) - 8.0 / (3.0 * PI)).abs() < 1e-15);
        assert!((hann_kernel(-0.25) - hann_kernel(0.25)).abs() < 1e-16);
    }

    #[test]
    fn hann_by_angle_addition_matches_direct_cosine() {
        for n in [2usize, 3, 4, 5, 17, 1000, 1001, 65536, 99991] {
            let x: Vec<f64> = (0..n).map(|j| 1.0 + (j % 7) as f64).collect();
            let mut got = vec![f64::NAN; n];
            apply_hann(&x, 0.5, &mut got);
            for j in 0..n {
                let w = 0.5 - 0.5 * (TAU * j as f64 / n as f64).cos();
                let want = w * (x[j] - 0.5);
                assert!(
                    (got[j] - want).abs() <= 1e-14,
                    "n={n} j={j}: {} vs {want}",
                    got[j]
                );
            }
        }
    }

    #[test]
    fn plan_cache_follows_length() {
        assert_eq!(forward_plan(12).len(), 12);
        assert_eq!(forward_plan(12).len(), 12);
        assert_eq!(forward_plan(7).len(), 7);
        // alternating lengths reuse their plans instead of re-planning
        let a = forward_plan(12);
        let b = forward_plan(7);
        assert!(Arc::ptr_eq(&a, &forward_plan(12)));
        assert!(Arc::ptr_eq(&b, &forward_plan(7)));
        for n in 20..20 + PLANS_KEPT {
            assert_eq!(forward_plan(n).len(), n);
        }
        assert!(
            !Arc::ptr_eq(&a, &forward_plan(12)),
            "only the most recent lengths are kept"
        );
    }

    #[test]
    fn on_bin_tone_exact() {
        let (n, dt) = (1000, 1e-3);
        let x = tone(n, dt, 2.5, 50.0);
        for w in [Window::Rectangular, Window::Hann] {
            let s = amplitude_spectrum(&x, dt, w, false).unwrap();
            assert!((s.amplitudes[50] - 2.5).abs() < 1e-12, "{w:?}");
        }
    }
}
