//! Wind-speed time functions: the [`WindSpeed`] trait and its simple
//! implementations (constant, harmonic, closure, user CSV series).
//!
//! The aerodynamic torque ([`crate::AeroTorque`]) takes one *free-stream*
//! wind `v(t)` plus any number of additive disturbances `Δv(t)`. This is how
//! a composing crate (drivetrain) feeds the platform's relative wind
//! (`Δv = −ż_hub`, paper Eq. 18) into the torque without `wind-loads`
//! knowing about platforms: wrap the platform function in a [`FnWind`].

use std::f64::consts::PI;
use std::path::Path;

use crate::error::{Result, WindError, finite, positive};

/// A wind speed (or wind-speed disturbance) as a function of time.
pub trait WindSpeed: Send + Sync {
    /// Value (m/s) at time `t` (s).
    fn speed(&self, t: f64) -> Result<f64>;

    /// Values (m/s) at the uniform grid `t_k = k·h` (s), `k = 0 … out.len() − 1`,
    /// written into `out`. The default calls [`WindSpeed::speed`] per point;
    /// a synthesised turbulence overrides it with a cheaper recurrence
    /// (docs/theory/wind-loads.md §1).
    fn speeds_on_grid(&self, h: f64, out: &mut [f64]) -> Result<()> {
        for (k, v) in out.iter_mut().enumerate() {
            *v = self.speed(k as f64 * h)?;
        }
        Ok(())
    }
}

/// A constant wind speed (m/s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ConstantWind(pub f64);

impl WindSpeed for ConstantWind {
    fn speed(&self, _t: f64) -> Result<f64> {
        Ok(self.0)
    }
}

/// A harmonic disturbance `Δv(t) = amplitude · sin(2π f t + phase)` (m/s),
/// e.g. the relative wind of a harmonic platform motion `x = A cos 2πft`
/// (paper Eq. 18: amplitude `A·2πf` for surge, `(π/180)A_deg·2πf·H` for pitch).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HarmonicWind {
    /// Amplitude (m/s).
    pub amplitude_m_s: f64,
    /// Frequency (Hz).
    pub frequency_hz: f64,
    /// Phase (rad).
    pub phase_rad: f64,
}

impl HarmonicWind {
    /// Check that all fields are finite and the frequency ≥ 0.
    pub fn validate(&self) -> Result<()> {
        finite("amplitude_m_s", self.amplitude_m_s)?;
        finite("phase_rad", self.phase_rad)?;
        if !(self.frequency_hz.is_finite() && self.frequency_hz >= 0.0) {
            return Err(WindError::InvalidParameter {
                name: "frequency_hz",
                value: self.frequency_hz,
                reason: "must be finite and >= 0".into(),
            });
        }
        Ok(())
    }
}

impl WindSpeed for HarmonicWind {
    fn speed(&self, t: f64) -> Result<f64> {
        Ok(self.amplitude_m_s * (2.0 * PI * self.frequency_hz * t + self.phase_rad).sin())
    }
}

/// Any closure `t ↦ v` (s ↦ m/s) as a [`WindSpeed`].
pub struct FnWind<F>(pub F);

impl<F> std::fmt::Debug for FnWind<F> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("FnWind(..)")
    }
}

impl<F: Fn(f64) -> f64 + Send + Sync> WindSpeed for FnWind<F> {
    fn speed(&self, t: f64) -> Result<f64> {
        Ok((self.0)(t))
    }
}

impl<W: WindSpeed + ?Sized> WindSpeed for Box<W> {
    fn speed(&self, t: f64) -> Result<f64> {
        (**self).speed(t)
    }
}

impl<W: WindSpeed + ?Sized> WindSpeed for std::sync::Arc<W> {
    fn speed(&self, t: f64) -> Result<f64> {
        (**self).speed(t)
    }
}

/// A user-supplied hub-height wind-speed series, linearly interpolated.
///
/// CSV format: optional `#` comment lines and blank lines, a header row naming
/// the columns, then one row per sample, comma-separated. The time column is
/// the one named `time`, `time_s` or `t`; the wind column `wind_speed`,
/// `wind_speed_m_s`, `v` or `v_m_s` (case-insensitive); other columns are
/// ignored. Times must be strictly increasing, all values finite, wind
/// speeds > 0. Errors name the file and the 1-based line.
#[derive(Debug, Clone, PartialEq)]
pub struct WindSeries {
    times: Vec<f64>,
    speeds: Vec<f64>,
    lines: Vec<usize>,
    source_name: String,
}

impl WindSeries {
    /// Build from samples (times s, strictly increasing; speeds m/s, > 0).
    pub fn new(times: Vec<f64>, speeds: Vec<f64>) -> Result<Self> {
        let lines = (1..=times.len()).collect();
        Self::checked(times, speeds, lines, "<samples>".into())
    }

    fn checked(
        times: Vec<f64>,
        speeds: Vec<f64>,
        lines: Vec<usize>,
        source_name: String,
    ) -> Result<Self> {
        let csv = |line: usize, message: String| WindError::Csv {
            source_name: source_name.clone(),
            line,
            message,
        };
        if times.len() != speeds.len() {
            return Err(csv(
                0,
                format!("{} times but {} speeds", times.len(), speeds.len()),
            ));
        }
        if times.len() < 2 {
            return Err(csv(
                lines.last().copied().unwrap_or(0),
                "a wind series needs at least two samples".into(),
            ));
        }
        for i in 0..times.len() {
            if !times[i].is_finite() {
                return Err(csv(lines[i], format!("time {} is not finite", times[i])));
            }
            if !speeds[i].is_finite() {
                return Err(csv(
                    lines[i],
                    format!("wind speed {} is not finite", speeds[i]),
                ));
            }
            if speeds[i] <= 0.0 {
                return Err(WindError::NonPositiveWind {
                    value: speeds[i],
                    time: times[i],
                    origin: format!(" ({}:{})", source_name, lines[i]),
                });
            }
            if i > 0 && times[i] <= times[i - 1] {
                return Err(csv(
                    lines[i],
                    format!(
                        "time {} s does not increase (previous sample {} s on line {})",
                        times[i],
                        times[i - 1],
                        lines[i - 1]
                    ),
                ));
            }
        }
        Ok(WindSeries {
            times,
            speeds,
            lines,
            source_name,
        })
    }

    /// Parse CSV text (see the type documentation); `source_name` is used in
    /// error messages.
    pub fn from_csv_str(text: &str, source_name: &str) -> Result<Self> {
        let csv = |line: usize, message: String| WindError::Csv {
            source_name: source_name.to_string(),
            line,
            message,
        };
        let mut header: Option<(usize, usize, usize)> = None; // (n_cols, time col, wind col)
        let (mut times, mut speeds, mut lines) = (Vec::new(), Vec::new(), Vec::new());
        for (k, raw) in text.lines().enumerate() {
            let line_no = k + 1;
            let line = raw.trim();
            if line.is_empty() || line.starts_with('#') {
                continue;
            }
            let cells: Vec<&str> = line.split(',').map(str::trim).collect();
            match header {
                None => {
                    let find = |names: &[&str]| {
                        cells
                            .iter()
                            .position(|c| names.iter().any(|n| c.eq_ignore_ascii_case(n)))
                    };
                    let t = find(&["time", "time_s", "t"]).ok_or_else(|| {
                        csv(
                            line_no,
                            format!("header {line:?} has no time column (time, time_s or t)"),
                        )
                    })?;
                    let v = find(&["wind_speed", "wind_speed_m_s", "v", "v_m_s"]).ok_or_else(|| {
                        csv(
                            line_no,
                            format!(
                                "header {line:?} has no wind-speed column (wind_speed, wind_speed_m_s, v or v_m_s)"
                            ),
                        )
                    })?;
                    header = Some((cells.len(), t, v));
                }
                Some((n, tc, vc)) => {
                    if cells.len() != n {
                        return Err(csv(
                            line_no,
                            format!(
                                "expected {n} columns as in the header, found {}",
                                cells.len()
                            ),
                        ));
                    }
                    let num = |c: usize| -> Result<f64> {
                        let s = cells[c];
                        let x: f64 = s.parse().map_err(|_| {
                            csv(line_no, format!("column {} is not a number: {s:?}", c + 1))
                        })?;
                        if x.is_nan() {
                            return Err(csv(line_no, format!("column {} is NaN", c + 1)));
                        }
                        Ok(x)
                    };
                    times.push(num(tc)?);
                    speeds.push(num(vc)?);
                    lines.push(line_no);
                }
            }
        }
        if header.is_none() {
            return Err(csv(
                text.lines().count().max(1),
                "no header row found".into(),
            ));
        }
        Self::checked(times, speeds, lines, source_name.to_string())
    }

    /// Read a CSV file (see the type documentation).
    pub fn from_csv_file(path: impl AsRef<Path>) -> Result<Self> {
        let path = path.as_ref();
        let text = std::fs::read_to_string(path).map_err(|e| WindError::Io {
            path: path.display().to_string(),
            message: e.to_string(),
        })?;
        Self::from_csv_str(&text, &path.display().to_string())
    }

    /// Sample times (s).
    pub fn times(&self) -> &[f64] {
        &self.times
    }

    /// Sample wind speeds (m/s).
    pub fn speeds(&self) -> &[f64] {
        &self.speeds
    }

    /// Source line of sample `i` (1-based), for error messages.
    pub fn line_of(&self, i: usize) -> Option<usize> {
        self.lines.get(i).copied()
    }

    /// Check every sample against a turbine's operating range
    /// `[cut_in, cut_out]` (m/s); the error names the file and line.
    pub fn check_operating_range(&self, cut_in: f64, cut_out: f64) -> Result<()> {
        positive("cut_in_m_s", cut_in)?;
        for i in 0..self.speeds.len() {
            let v = self.speeds[i];
            if v < cut_in || v > cut_out {
                return Err(WindError::OutsideOperatingRange {
                    value: v,
                    cut_in,
                    cut_out,
                    time: self.times[i],
                    origin: format!(" ({}:{})", self.source_name, self.lines[i]),
                });
            }
        }
        Ok(())
    }
}

impl WindSpeed for WindSeries {
    /// Linear interpolation; a time outside the series is an error.
    fn speed(&self, t: f64) -> Result<f64> {
        let n = self.times.len();
        let (t0, t1) = (self.times[0], self.times[n - 1]);
        if !(t >= t0 && t <= t1) {
            return Err(WindError::TimeOutOfRange {
                time: t,
                start: t0,
                end: t1,
            });
        }
        // index of the first sample > t, clamped so that [k-1, k] brackets t
        let k = self.times.partition_point(|&x| x <= t).clamp(1, n - 1);
        let (ta, tb) = (self.times[k - 1], self.times[k]);
        let w = (t - ta) / (tb - ta);
        Ok(self.speeds[k - 1] + w * (self.speeds[k] - self.speeds[k - 1]))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn csv_roundtrip_and_interpolation() {
        let text = "# test\ntime_s, wind_speed_m_s, other\n0, 10, 1\n1, 12, 2\n\n3, 8, 3\n";
        let s = WindSeries::from_csv_str(text, "w.csv").unwrap();
        assert_eq!(s.times(), &[0.0, 1.0, 3.0]);
        assert!((s.speed(0.5).unwrap() - 11.0).abs() < 1e-12);
        assert!((s.speed(2.0).unwrap() - 10.0).abs() < 1e-12);
        assert!((s.speed(3.0).unwrap() - 8.0).abs() < 1e-12);
        assert_eq!(s.line_of(2), Some(6));
        assert!(matches!(
            s.speed(3.5),
            Err(WindError::TimeOutOfRange { .. })
        ));
    }

    fn line_of(err: WindError) -> usize {
        match err {
            WindError::Csv { line, .. } => line,
            other => panic!("expected a CSV error, got {other}"),
        }
    }

    #[test]
    fn malformed_csv_reports_lines() {
        let e = WindSeries::from_csv_str("time,speed\n0,1\n", "a.csv").unwrap_err();
        assert_eq!(line_of(e), 1);
        let e = WindSeries::from_csv_str("t,v\n0,10\n1,11\n1,12\n", "b.csv").unwrap_err();
        assert_eq!(line_of(e), 4);
        let e = WindSeries::from_csv_str("t,v\n0,10\n1,NaN\n", "c.csv").unwrap_err();
        assert_eq!(line_of(e), 3);
        let e = WindSeries::from_csv_str("t,v\n0,10\n1\n", "d.csv").unwrap_err();
        assert_eq!(line_of(e), 3);
        let e = WindSeries::from_csv_str("t,v\n0,10\n1,abc\n", "e.csv").unwrap_err();
        assert_eq!(line_of(e), 3);
        let e = WindSeries::from_csv_str("t,v\n0,10\n1,-2\n", "f.csv").unwrap_err();
        assert!(e.to_string().contains("f.csv:3"), "{e}");
        let e = WindSeries::from_csv_str("t,v\n0,10\n1,0\n", "g.csv").unwrap_err();
        assert!(matches!(e, WindError::NonPositiveWind { .. }));
    }

    #[test]
    fn operating_range_check_names_line() {
        let s = WindSeries::from_csv_str("t,v\n0,10\n1,22\n", "h.csv").unwrap();
        let e = s.check_operating_range(5.0, 20.0).unwrap_err();
        assert!(e.to_string().contains("h.csv:3"), "{e}");
    }
}
