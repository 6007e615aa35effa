//! Turbine description and steady power / torque models (docs/theory/wind-loads.md §6).
//!
//! The paper's 1.5 MW fixed-speed turbine (Table 3) runs at a constant
//! 17.2 rpm; its power curve (paper Fig. 10, from its ref. 43) is not
//! tabulated. The built-in sample [`Turbine::paper_1p5mw`] therefore uses the
//! **Heier / MathWorks generic C_p(λ, β) surrogate** at β = 0:
//!
//! ```text
//! Cp = 0.5176 (116/λᵢ − 0.4β − 5) e^(−21/λᵢ) + 0.0068 λ,   1/λᵢ = 1/(λ + 0.08β) − 0.035/(β³ + 1)
//! ```
//! with `λ = ω R / v`, `P = ½ ρ A Cp v³`, ρ = 1.225 kg/m³. At 17.2 rpm it
//! peaks at 1.502 MW at 15.15 m/s — a stall-regulated shape peaking at the
//! rated 15 m/s as the paper describes; the curve is not capped. A tabulated
//! power curve can be used instead ([`PowerModel::Curve`]).

use std::f64::consts::PI;

use crate::error::{Result, WindError, positive};
use crate::rotor::RotorGeometry;

/// The generic C_p(λ, β) model of Heier (MathWorks "Wind Turbine" block).
#[derive(Debug, Clone, PartialEq)]
pub struct HeierCp {
    /// Coefficients c₁ … c₆ (-); defaults 0.5176, 116, 0.4, 5, 21, 0.0068.
    pub c: [f64; 6],
    /// Blade pitch angle β (deg).
    pub pitch_deg: f64,
}

impl Default for HeierCp {
    fn default() -> Self {
        HeierCp {
            c: [0.5176, 116.0, 0.4, 5.0, 21.0, 0.0068],
            pitch_deg: 0.0,
        }
    }
}

impl HeierCp {
    /// Power coefficient C_p (-) at tip-speed ratio `lambda` (-).
    pub fn cp(&self, lambda: f64) -> f64 {
        let [c1, c2, c3, c4, c5, c6] = self.c;
        let b = self.pitch_deg;
        let inv_li = 1.0 / (lambda + 0.08 * b) - 0.035 / (b * b * b + 1.0);
        c1 * (c2 * inv_li - c3 * b - c4) * (-c5 * inv_li).exp() + c6 * lambda
    }
}

/// A tabulated power curve, linearly interpolated (W against m/s).
#[derive(Debug, Clone, PartialEq)]
pub struct PowerCurve {
    /// Wind speeds (m/s), strictly increasing.
    pub wind_m_s: Vec<f64>,
    /// Electrical/aerodynamic power at those speeds (W).
    pub power_w: Vec<f64>,
}

impl PowerCurve {
    /// Check lengths, monotonic speeds, finite values.
    pub fn validate(&self) -> Result<()> {
        if self.wind_m_s.len() != self.power_w.len() || self.wind_m_s.len() < 2 {
            return Err(WindError::InvalidParameter {
                name: "power_curve",
                value: self.wind_m_s.len() as f64,
                reason: format!(
                    "needs >= 2 points and equal lengths ({} speeds, {} powers)",
                    self.wind_m_s.len(),
                    self.power_w.len()
                ),
            });
        }
        for i in 0..self.wind_m_s.len() {
            if !self.wind_m_s[i].is_finite() || !self.power_w[i].is_finite() {
                return Err(WindError::InvalidParameter {
                    name: "power_curve",
                    value: i as f64,
                    reason: format!("point {i} is not finite"),
                });
            }
            if i > 0 && self.wind_m_s[i] <= self.wind_m_s[i - 1] {
                return Err(WindError::InvalidParameter {
                    name: "power_curve.wind_m_s",
                    value: self.wind_m_s[i],
                    reason: format!("speeds must increase (point {i})"),
                });
            }
        }
        Ok(())
    }

    /// Power (W) at `v` (m/s), held constant beyond the table ends.
    pub fn power(&self, v: f64) -> f64 {
        let n = self.wind_m_s.len();
        if v <= self.wind_m_s[0] {
            return self.power_w[0];
        }
        if v >= self.wind_m_s[n - 1] {
            return self.power_w[n - 1];
        }
        let k = self.wind_m_s.partition_point(|&x| x <= v).clamp(1, n - 1);
        let (a, b) = (self.wind_m_s[k - 1], self.wind_m_s[k]);
        self.power_w[k - 1] + (v - a) / (b - a) * (self.power_w[k] - self.power_w[k - 1])
    }
}

/// Steady power model.
#[derive(Debug, Clone, PartialEq)]
pub enum PowerModel {
    /// `P = ½ ρ A C_p(λ) v³` with the Heier surrogate.
    HeierCp(HeierCp),
    /// A tabulated power curve.
    Curve(PowerCurve),
}

/// What happens to wind speeds outside `[cut_in, cut_out]`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum OutsideRange {
    /// The turbine idles: power and aerodynamic torque are zero
    /// (cut-in / cut-out behaviour).
    #[default]
    Idle,
    /// Report [`WindError::OutsideOperatingRange`].
    Error,
}

/// A fixed-speed wind turbine (plain data).
#[derive(Debug, Clone, PartialEq)]
pub struct Turbine {
    /// Rotor and tower geometry.
    pub rotor: RotorGeometry,
    /// Rotor speed (rpm), constant for a fixed-speed turbine.
    pub rotor_speed_rpm: f64,
    /// Rated wind speed (m/s).
    pub rated_wind_m_s: f64,
    /// Cut-in wind speed (m/s).
    pub cut_in_m_s: f64,
    /// Cut-out wind speed (m/s).
    pub cut_out_m_s: f64,
    /// Rated power (W), informative (the power model is not capped).
    pub rated_power_w: f64,
    /// Air density ρ (kg/m³).
    pub air_density_kg_m3: f64,
    /// Steady power model.
    pub power_model: PowerModel,
    /// Behaviour outside the operating range.
    pub outside_range: OutsideRange,
}

impl Default for Turbine {
    fn default() -> Self {
        Turbine::paper_1p5mw()
    }
}

impl Turbine {
    /// The 1.5 MW fixed-speed turbine of the paper's Table 3 (R 36 m, H 80 m,
    /// a 2 m, x 5 m, α 0.1, 17.2 rpm, 3 blades, rated 15 m/s, cut-in/out
    /// 5/20 m/s, 1.5 MW) with the Heier C_p surrogate (module docs) and
    /// ρ = 1.225 kg/m³.
    pub fn paper_1p5mw() -> Self {
        Turbine {
            rotor: RotorGeometry::default(),
            rotor_speed_rpm: 17.2,
            rated_wind_m_s: 15.0,
            cut_in_m_s: 5.0,
            cut_out_m_s: 20.0,
            rated_power_w: 1.5e6,
            air_density_kg_m3: 1.225,
            power_model: PowerModel::HeierCp(HeierCp::default()),
            outside_range: OutsideRange::Idle,
        }
    }

    /// The Table 3 turbine with every Table 3 value given by `value(key)`,
    /// the number under `key` of a `[table3_turbine]` table (keys as in
    /// `validation/reference/paper_tables.toml`: `blades`, `blade_radius_m`
    /// (m), `hub_height_m` (m), `tower_radius_m` (m), `overhang_m` (m),
    /// `wind_shear_exponent` (-), `rated_rotor_speed_rpm` (rpm),
    /// `rated_wind_speed_m_s`, `cut_in_m_s`, `cut_out_m_s` (m/s),
    /// `rated_power_w` (W)); ρ and the power model as in
    /// [`Turbine::paper_1p5mw`]. [`WindError::Table`] names a key without a
    /// number.
    pub fn from_table3(value: impl Fn(&str) -> Option<f64>) -> Result<Self> {
        let get = |key: &str| -> Result<f64> {
            value(key).ok_or_else(|| {
                WindError::Table(format!("[table3_turbine] has no numeric key {key:?}"))
            })
        };
        let blades = get("blades")?;
        if !(blades >= 1.0 && blades.fract() == 0.0 && blades < 100.0) {
            return Err(WindError::Table(format!(
                "blades = {blades} is not a blade count"
            )));
        }
        let t = Turbine {
            rotor: RotorGeometry {
                radius_m: get("blade_radius_m")?,
                hub_height_m: get("hub_height_m")?,
                tower_radius_m: get("tower_radius_m")?,
                overhang_m: get("overhang_m")?,
                shear_exponent: get("wind_shear_exponent")?,
                blades: blades as u32,
            },
            rotor_speed_rpm: get("rated_rotor_speed_rpm")?,
            rated_wind_m_s: get("rated_wind_speed_m_s")?,
            cut_in_m_s: get("cut_in_m_s")?,
            cut_out_m_s: get("cut_out_m_s")?,
            rated_power_w: get("rated_power_w")?,
            ..Turbine::paper_1p5mw()
        };
        t.validate()?;
        Ok(t)
    }

    /// Check every field.
    pub fn validate(&self) -> Result<()> {
        self.rotor.validate()?;
        positive("rotor_speed_rpm", self.rotor_speed_rpm)?;
        positive("rated_wind_m_s", self.rated_wind_m_s)?;
        positive("cut_in_m_s", self.cut_in_m_s)?;
        positive("air_density_kg_m3", self.air_density_kg_m3)?;
        positive("rated_power_w", self.rated_power_w)?;
        if !(self.cut_out_m_s.is_finite() && self.cut_out_m_s > self.cut_in_m_s) {
            return Err(WindError::InvalidParameter {
                name: "cut_out_m_s",
                value: self.cut_out_m_s,
                reason: format!("must exceed cut_in_m_s = {}", self.cut_in_m_s),
            });
        }
        if let PowerModel::Curve(c) = &self.power_model {
            c.validate()?;
        }
        Ok(())
    }

    /// Rotor angular speed ω (rad/s).
    pub fn omega(&self) -> f64 {
        self.rotor_speed_rpm * 2.0 * PI / 60.0
    }

    /// Rotor frequency (Hz); the blade-passing ("3p") frequency is B times it.
    pub fn rotor_frequency_hz(&self) -> f64 {
        self.rotor_speed_rpm / 60.0
    }

    /// Tip-speed ratio λ = ωR/v (-).
    pub fn tip_speed_ratio(&self, v: f64) -> f64 {
        self.omega() * self.rotor.radius_m / v
    }

    /// Check a wind speed `v` (m/s) at time `time` (s, NaN if none): `Ok(true)`
    /// inside the operating range, `Ok(false)` outside with [`OutsideRange::Idle`].
    pub fn check_wind(&self, v: f64, time: f64) -> Result<bool> {
        if !(v.is_finite() && v > 0.0) {
            return Err(WindError::NonPositiveWind {
                value: v,
                time,
                origin: String::new(),
            });
        }
        let inside = v >= self.cut_in_m_s && v <= self.cut_out_m_s;
        if !inside && self.outside_range == OutsideRange::Error {
            return Err(WindError::OutsideOperatingRange {
                value: v,
                cut_in: self.cut_in_m_s,
                cut_out: self.cut_out_m_s,
                time,
                origin: String::new(),
            });
        }
        Ok(inside)
    }

    /// Power of the model (W) at `v` (m/s), ignoring the operating range.
    pub fn raw_power(&self, v: f64) -> f64 {
        match &self.power_model {
            PowerModel::HeierCp(m) => {
                0.5 * self.air_density_kg_m3
                    * self.rotor.area()
                    * m.cp(self.tip_speed_ratio(v))
                    * v
                    * v
                    * v
            }
            PowerModel::Curve(c) => c.power(v),
        }
    }

    /// Power coefficient `C_p = 2P/(ρ A v³)` (-) of the model at `v` (m/s).
    pub fn cp(&self, v: f64) -> f64 {
        2.0 * self.raw_power(v) / (self.air_density_kg_m3 * self.rotor.area() * v * v * v)
    }

    /// Steady power (W) at wind speed `v` (m/s): the model inside the
    /// operating range, 0 outside (or an error, see [`OutsideRange`]).
    pub fn power(&self, v: f64) -> Result<f64> {
        Ok(if self.check_wind(v, f64::NAN)? {
            self.raw_power(v)
        } else {
            0.0
        })
    }

    /// Steady aerodynamic torque `T₀ = P(v)/ω` (N·m), first term of Eq. 17.
    pub fn steady_torque(&self, v: f64) -> Result<f64> {
        Ok(self.power(v)? / self.omega())
    }

    /// Wind speed (m/s) of the model's power peak within the operating range
    /// and that peak (W), by golden-section search (unimodal curves).
    pub fn peak_power(&self) -> (f64, f64) {
        let (mut a, mut b) = (self.cut_in_m_s, self.cut_out_m_s);
        let g = 0.5 * (5f64.sqrt() - 1.0);
        for _ in 0..100 {
            let c = b - g * (b - a);
            let d = a + g * (b - a);
            if self.raw_power(c) > self.raw_power(d) {
                b = d;
            } else {
                a = c;
            }
        }
        let v = 0.5 * (a + b);
        (v, self.raw_power(v))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cut_in_cut_out_behaviour() {
        let t = Turbine::paper_1p5mw();
        assert_eq!(t.power(4.0).unwrap(), 0.0);
        assert_eq!(t.power(21.0).unwrap(), 0.0);
        assert!(t.power(10.0).unwrap() > 0.0);
        assert!(t.power(0.0).is_err());
        assert!(t.power(-1.0).is_err());
        assert!(t.power(f64::NAN).is_err());
        let strict = Turbine {
            outside_range: OutsideRange::Error,
            ..Turbine::paper_1p5mw()
        };
        assert!(matches!(
            strict.power(25.0),
            Err(WindError::OutsideOperatingRange { .. })
        ));
    }

    #[test]
    fn curve_model_interpolates() {
        let t = Turbine {
            power_model: PowerModel::Curve(PowerCurve {
                wind_m_s: vec![5.0, 10.0, 15.0, 20.0],
                power_w: vec![0.0, 0.8e6, 1.5e6, 1.3e6],
            }),
            ..Turbine::paper_1p5mw()
        };
        t.validate().unwrap();
        assert!((t.power(12.5).unwrap() - 1.15e6).abs() < 1e-6);
        let (v, p) = t.peak_power();
        assert!((v - 15.0).abs() < 1e-3 && (p - 1.5e6).abs() < 1.0);
    }

    #[test]
    fn invalid_turbine() {
        let mut t = Turbine::paper_1p5mw();
        t.cut_out_m_s = 4.0;
        assert!(t.validate().is_err());
        let mut t = Turbine::paper_1p5mw();
        t.rotor_speed_rpm = 0.0;
        assert!(t.validate().is_err());
    }
}
