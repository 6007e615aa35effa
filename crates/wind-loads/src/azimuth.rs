//! Rotor azimuth from a rotor-speed history.
//!
//! `θ(t) = θ₀ + ∫₀ᵗ ω(s) ds` with `ω` piecewise linear between samples (e.g.
//! OpenFAST's `RotSpeed` converted to rad/s), integrated exactly (trapezoid
//! per interval for the knots, a quadratic inside an interval). For a
//! constant rotor speed use [`crate::AzimuthSource::FixedSpeed`] instead.

use crate::error::{Result, WindError};

/// Blade-1 azimuth as a function of time, from rotor-speed samples.
#[derive(Debug, Clone, PartialEq)]
pub struct AzimuthTable {
    times: Vec<f64>,
    omega: Vec<f64>,
    theta: Vec<f64>,
}

impl AzimuthTable {
    /// From times (s, strictly increasing, ≥ 2), rotor speeds (rad/s, finite)
    /// and the azimuth at the first time (rad, 0 = blade 1 up).
    pub fn new(times: Vec<f64>, omega: Vec<f64>, initial_rad: f64) -> Result<Self> {
        let bad = |i: usize, reason: String| WindError::InvalidParameter {
            name: "rotor speed samples",
            value: i as f64,
            reason,
        };
        if times.len() != omega.len() || times.len() < 2 {
            return Err(bad(
                times.len(),
                format!(
                    "need >= 2 samples and equal lengths ({} times, {} speeds)",
                    times.len(),
                    omega.len()
                ),
            ));
        }
        if !initial_rad.is_finite() {
            return Err(bad(0, "initial azimuth is not finite".into()));
        }
        let mut theta = Vec::with_capacity(times.len());
        theta.push(initial_rad);
        for i in 0..times.len() {
            if !times[i].is_finite() || !omega[i].is_finite() {
                return Err(bad(i, format!("sample {i} is not finite")));
            }
            if i > 0 {
                let h = times[i] - times[i - 1];
                if h <= 0.0 {
                    return Err(bad(i, format!("time of sample {i} does not increase")));
                }
                theta.push(theta[i - 1] + 0.5 * h * (omega[i] + omega[i - 1]));
            }
        }
        Ok(AzimuthTable {
            times,
            omega,
            theta,
        })
    }

    /// Azimuth (rad) at `t` (s); outside the sampled span is an error.
    pub fn azimuth(&self, t: f64) -> Result<f64> {
        let n = self.times.len();
        let (a, b) = (self.times[0], self.times[n - 1]);
        if !(t >= a && t <= b) {
            return Err(WindError::TimeOutOfRange {
                time: t,
                start: a,
                end: b,
            });
        }
        let k = self.times.partition_point(|&x| x <= t).clamp(1, n - 1);
        let (t0, t1) = (self.times[k - 1], self.times[k]);
        let (w0, w1) = (self.omega[k - 1], self.omega[k]);
        let s = t - t0;
        let slope = (w1 - w0) / (t1 - t0);
        Ok(self.theta[k - 1] + w0 * s + 0.5 * slope * s * s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn linear_speed_integrates_exactly() {
        // ω = 1 + 0.2 t → θ = 0.5 + t + 0.1 t²
        let t: Vec<f64> = (0..11).map(|i| i as f64).collect();
        let w: Vec<f64> = t.iter().map(|x| 1.0 + 0.2 * x).collect();
        let a = AzimuthTable::new(t, w, 0.5).unwrap();
        for x in [0.0, 0.3, 4.75, 10.0] {
            assert!((a.azimuth(x).unwrap() - (0.5 + x + 0.1 * x * x)).abs() < 1e-12);
        }
        assert!(a.azimuth(10.5).is_err());
        assert!(AzimuthTable::new(vec![0.0, 0.0], vec![1.0, 1.0], 0.0).is_err());
    }
}
