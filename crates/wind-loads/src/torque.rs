//! Aerodynamic rotor torque (paper Eq. 17; docs/theory/wind-loads.md §7, docs/theory/platform.md §2).
//!
//! ```text
//! V_h(t) = v(t) + Σ_k Δv_k(t)                      (free wind + disturbances, e.g. Eq. 18)
//! T(t)   = T_s(V_h) + G(V_h) · (v_eq^ws(V_h, θ) + v_eq^ts(V_h, θ))   (wind-loads.8)
//! ```
//! The steady torque curve `T_s` and the gain `G` of the shear and shadow
//! equivalent winds are set by one [`TorqueModel`] for every wind
//! disturbance (docs/theory/wind-loads.md §7):
//! * [`TorqueModel::PowerCurve`] (default): `T_s = P(v)/ω`, `G = dT_s/dv`,
//!   the quasi-steady torque of the fixed-speed rotor at the hub wind and
//!   every disturbance;
//! * [`TorqueModel::Eq17`]: `T_s = T₀ (v/V₀)²`, `G = 2T_s(V_h)/V_h`, the
//!   paper's Eq. 17 (torque coefficient frozen at the mean wind V₀) for
//!   every disturbance;
//! * [`TorqueModel::Paper`]: the paper's mix, `T_s = P(v)/ω` (its Fig. 11b)
//!   with Eq. 17's `G = 2T_s(V_h)/V_h` for shear and shadow only. The two
//!   disagree on the sensitivity to wind (`dP/dv ≈ 0` at 15 m/s on the
//!   surrogate curve); kept to reproduce the paper.
//!
//! The rotor azimuth is that of the [`fe_core::ExcitationContext`] when it is
//! known, otherwise `θ(t) = θ₀ + ω t` from the constant rotor speed
//! ([`AzimuthSource`]).

use fe_core::{CoreError, Excitation, ExcitationContext};

use crate::azimuth::AzimuthTable;
use crate::error::{Result, WindError};
use crate::series::{ConstantWind, WindSpeed};
use crate::turbine::Turbine;

/// The torque model every wind disturbance acts through
/// (docs/theory/wind-loads.md §7, eq. wind-loads.8 and wind-loads.9).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum TorqueModel {
    /// The power curve for every disturbance: `T_s(v) = P(v)/ω` and the
    /// shear and shadow gain `G = dT_s/dv` at the hub wind (central
    /// difference, ±0.01 m/s).
    #[default]
    PowerCurve,
    /// Eq. 17 for every disturbance: `T_s(v) = T₀ (v/V₀)²` with
    /// `T₀ = P(V₀)/ω` (the torque coefficient `C_p/λ` frozen at `V₀`), and
    /// `G = 2T_s(V_h)/V_h`.
    Eq17 {
        /// The mean wind V₀ the coefficient is frozen at (m/s, > 0).
        mean_wind_m_s: f64,
    },
    /// The paper's mix: `T_s(v) = P(v)/ω` with Eq. 17's `G = 2T_s(V_h)/V_h`
    /// for shear and shadow only.
    Paper,
}

/// Where the rotor azimuth comes from.
#[derive(Debug, Clone, PartialEq)]
pub enum AzimuthSource {
    /// The context's azimuth when finite, else `θ₀ + ω t` (rad).
    ContextOrFixedSpeed {
        /// Azimuth of blade 1 at t = 0 (rad, 0 = up).
        initial_rad: f64,
    },
    /// Always `θ₀ + ω t` with the turbine's constant rotor speed.
    FixedSpeed {
        /// Azimuth of blade 1 at t = 0 (rad, 0 = up).
        initial_rad: f64,
    },
    /// Integrated from a rotor-speed history (e.g. OpenFAST `RotSpeed`);
    /// the steady torque still uses the turbine's fixed rotor speed.
    Integrated(std::sync::Arc<AzimuthTable>),
}

impl Default for AzimuthSource {
    fn default() -> Self {
        AzimuthSource::ContextOrFixedSpeed { initial_rad: 0.0 }
    }
}

/// The parts of one torque evaluation.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct TorqueComponents {
    /// Hub wind speed V_h used (m/s).
    pub wind_m_s: f64,
    /// Blade-1 azimuth used (rad).
    pub azimuth_rad: f64,
    /// Steady torque P(V_h)/ω (N·m).
    pub steady_n_m: f64,
    /// Wind-shear equivalent wind v_eq^ws (m/s).
    pub shear_veq_m_s: f64,
    /// Tower-shadow equivalent wind v_eq^ts (m/s).
    pub shadow_veq_m_s: f64,
    /// Disturbance gain G (N·m per m/s).
    pub gain_n_m_per_m_s: f64,
    /// Total aerodynamic torque (N·m).
    pub total_n_m: f64,
}

/// Aerodynamic torque model of a rotor: free wind, additive disturbances,
/// wind shear and tower shadow switched on or off.
pub struct AeroTorque {
    turbine: Turbine,
    wind: Box<dyn WindSpeed>,
    disturbances: Vec<Box<dyn WindSpeed>>,
    shear: bool,
    shadow: bool,
    model: TorqueModel,
    azimuth: AzimuthSource,
}

impl std::fmt::Debug for AeroTorque {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("AeroTorque")
            .field("turbine", &self.turbine)
            .field("disturbances", &self.disturbances.len())
            .field("shear", &self.shear)
            .field("shadow", &self.shadow)
            .field("model", &self.model)
            .field("azimuth", &self.azimuth)
            .finish()
    }
}

impl AeroTorque {
    /// Uniform steady wind at the turbine's rated speed, no shear, no shadow.
    /// Validates the turbine.
    pub fn new(turbine: Turbine) -> Result<Self> {
        turbine.validate()?;
        let v = turbine.rated_wind_m_s;
        Ok(AeroTorque {
            turbine,
            wind: Box::new(ConstantWind(v)),
            disturbances: Vec::new(),
            shear: false,
            shadow: false,
            model: TorqueModel::PowerCurve,
            azimuth: AzimuthSource::default(),
        })
    }

    /// Use a uniform constant wind `v` (m/s); it must be > 0 and, unless the
    /// turbine idles outside its range, within cut-in / cut-out.
    pub fn with_constant_wind(mut self, v: f64) -> Result<Self> {
        self.turbine.check_wind(v, f64::NAN)?;
        self.wind = Box::new(ConstantWind(v));
        Ok(self)
    }

    /// Use a free-stream wind time function (turbulence, CSV series, …).
    #[must_use]
    pub fn with_wind(mut self, wind: impl WindSpeed + 'static) -> Self {
        self.wind = Box::new(wind);
        self
    }

    /// Add an additive wind-speed disturbance Δv(t) (m/s), e.g. the relative
    /// wind of platform pitch or surge (paper Eq. 18).
    #[must_use]
    pub fn with_disturbance(mut self, dv: impl WindSpeed + 'static) -> Self {
        self.disturbances.push(Box::new(dv));
        self
    }

    /// Switch wind shear (Eq. 15) on or off.
    #[must_use]
    pub fn with_shear(mut self, on: bool) -> Self {
        self.shear = on;
        self
    }

    /// Switch tower shadow (Eq. 16) on or off.
    #[must_use]
    pub fn with_shadow(mut self, on: bool) -> Self {
        self.shadow = on;
        self
    }

    /// Choose the torque model (default [`TorqueModel::PowerCurve`]); an
    /// [`TorqueModel::Eq17`] mean wind must be finite and positive.
    pub fn with_model(mut self, model: TorqueModel) -> Result<Self> {
        if let TorqueModel::Eq17 { mean_wind_m_s: v } = model
            && !(v.is_finite() && v > 0.0)
        {
            return Err(WindError::InvalidParameter {
                name: "torque model mean wind (m/s)",
                value: v,
                reason: "must be finite and > 0".into(),
            });
        }
        self.model = model;
        Ok(self)
    }

    /// Choose the azimuth source.
    #[must_use]
    pub fn with_azimuth(mut self, azimuth: AzimuthSource) -> Self {
        self.azimuth = azimuth;
        self
    }

    /// The turbine.
    pub fn turbine(&self) -> &Turbine {
        &self.turbine
    }

    /// Blade-1 azimuth (rad) at time `t` (s) given an optional known azimuth.
    pub fn azimuth_at(&self, t: f64, known: Option<f64>) -> Result<f64> {
        Ok(match &self.azimuth {
            AzimuthSource::ContextOrFixedSpeed { initial_rad } => {
                known.unwrap_or(initial_rad + self.turbine.omega() * t)
            }
            AzimuthSource::FixedSpeed { initial_rad } => initial_rad + self.turbine.omega() * t,
            AzimuthSource::Integrated(table) => table.azimuth(t)?,
        })
    }

    /// Hub wind speed V_h(t) = v(t) + Σ Δv(t) (m/s), checked > 0.
    pub fn hub_wind(&self, t: f64) -> Result<f64> {
        let mut v = self.wind.speed(t)?;
        for d in &self.disturbances {
            v += d.speed(t)?;
        }
        checked_hub_wind(v, t)
    }

    /// Evaluate every term at time `t` (s); `azimuth` as in [`Self::azimuth_at`].
    pub fn components(&self, t: f64, azimuth: Option<f64>) -> Result<TorqueComponents> {
        let v = self.hub_wind(t)?;
        self.components_at_wind(t, v, azimuth)
    }

    /// The total torque (N·m) at the uniform grid `t_k = k·h` (s), `k = 0 …
    /// n − 1`, azimuth from the constant rotor speed: [`Self::torque`] at each
    /// point, with the hub wind sampled by [`WindSpeed::speeds_on_grid`] (a
    /// turbulence's recurrence instead of a sine per harmonic and point; equal
    /// to rounding, about 1e-13 of the wind).
    pub fn torques_on_grid(&self, h: f64, n: usize) -> Result<Vec<f64>> {
        let mut v = vec![0.0; n];
        self.wind.speeds_on_grid(h, &mut v)?;
        let mut dv = vec![0.0; n];
        for d in &self.disturbances {
            d.speeds_on_grid(h, &mut dv)?;
            for (a, b) in v.iter_mut().zip(&dv) {
                *a += b;
            }
        }
        v.iter()
            .enumerate()
            .map(|(k, &vk)| {
                let t = k as f64 * h;
                let vk = checked_hub_wind(vk, t)?;
                Ok(self.components_at_wind(t, vk, None)?.total_n_m)
            })
            .collect()
    }

    /// Every term at time `t` (s) for the hub wind `v` (m/s).
    fn components_at_wind(&self, t: f64, v: f64, azimuth: Option<f64>) -> Result<TorqueComponents> {
        let theta = self.azimuth_at(t, azimuth)?;
        let tb = &self.turbine;
        if !tb.check_wind(v, t)? {
            return Ok(TorqueComponents {
                wind_m_s: v,
                azimuth_rad: theta,
                ..TorqueComponents::default()
            });
        }
        let steady = self.steady_at(v);
        let ws = if self.shear {
            tb.rotor.wind_shear_veq(v, theta)
        } else {
            0.0
        };
        let ts = if self.shadow {
            tb.rotor.tower_shadow_veq(v, theta)
        } else {
            0.0
        };
        let gain = if self.shear || self.shadow {
            self.gain_at(v, steady)
        } else {
            0.0
        };
        Ok(TorqueComponents {
            wind_m_s: v,
            azimuth_rad: theta,
            steady_n_m: steady,
            shear_veq_m_s: ws,
            shadow_veq_m_s: ts,
            gain_n_m_per_m_s: gain,
            total_n_m: steady + gain * (ws + ts),
        })
    }

    /// The steady torque curve `T_s(v)` (N·m) of the model at the hub wind
    /// `v` (m/s) inside the operating range (eq. wind-loads.9).
    fn steady_at(&self, v: f64) -> f64 {
        let tb = &self.turbine;
        match self.model {
            TorqueModel::PowerCurve | TorqueModel::Paper => tb.raw_power(v) / tb.omega(),
            TorqueModel::Eq17 { mean_wind_m_s: v0 } => {
                tb.raw_power(v0) / tb.omega() * (v / v0) * (v / v0)
            }
        }
    }

    /// The gain `G` (N·m per m/s) of the shear and shadow equivalent winds at
    /// the hub wind `v` (m/s) whose steady torque is `steady` (N·m).
    fn gain_at(&self, v: f64, steady: f64) -> f64 {
        match self.model {
            TorqueModel::PowerCurve => {
                let h = 0.01;
                (self.steady_at(v + h) - self.steady_at(v - h)) / (2.0 * h)
            }
            TorqueModel::Eq17 { .. } | TorqueModel::Paper => 2.0 * steady / v,
        }
    }

    /// Total aerodynamic torque (N·m) at time `t` (s).
    pub fn torque(&self, t: f64, azimuth: Option<f64>) -> Result<f64> {
        Ok(self.components(t, azimuth)?.total_n_m)
    }

    /// The torque as a plain time series (N·m) at `times` (s), azimuth from
    /// the constant rotor speed.
    pub fn sample(&self, times: &[f64]) -> Result<Vec<f64>> {
        times.iter().map(|&t| self.torque(t, None)).collect()
    }

    /// Turn into an [`Excitation`] that adds `sign · T(t)` to free DOF `dof`
    /// (the θz DOF of the rotor-end node of the main shaft, docs/theory/drivetrain.md §5).
    pub fn into_excitation(self, dof: usize, sign: f64) -> AeroTorqueLoad {
        AeroTorqueLoad {
            torque: self,
            dof,
            sign,
            name: "aerodynamic_torque".into(),
        }
    }
}

/// `v` (m/s) if it is a finite positive hub wind at `t` (s).
fn checked_hub_wind(v: f64, t: f64) -> Result<f64> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(WindError::NonPositiveWind {
            value: v,
            time: t,
            origin: " (free wind plus disturbances)".into(),
        })
    }
}

/// The aerodynamic torque applied on one DOF, as an [`fe_core::Excitation`].
#[derive(Debug)]
pub struct AeroTorqueLoad {
    torque: AeroTorque,
    dof: usize,
    sign: f64,
    name: String,
}

impl AeroTorqueLoad {
    /// The underlying torque model.
    pub fn torque(&self) -> &AeroTorque {
        &self.torque
    }

    /// Rename (name used in outputs).
    #[must_use]
    pub fn named(mut self, name: impl Into<String>) -> Self {
        self.name = name.into();
        self
    }
}

impl Excitation for AeroTorqueLoad {
    fn add_load(&self, ctx: &ExcitationContext<'_>, load: &mut [f64]) -> fe_core::Result<()> {
        let n = load.len();
        let slot = load.get_mut(self.dof).ok_or(CoreError::Dimension {
            context: "AeroTorqueLoad load vector",
            expected: self.dof + 1,
            got: n,
        })?;
        *slot += self.sign * self.torque.torque(ctx.time, ctx.known_azimuth())?;
        Ok(())
    }

    fn name(&self) -> &str {
        &self.name
    }

    fn n_dofs(&self) -> Option<usize> {
        Some(self.dof + 1)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::series::HarmonicWind;

    /// The grid sampling equals pointwise [`AeroTorque::torque`] with
    /// turbulence, shear, shadow and a harmonic disturbance (relative 1e-11:
    /// the turbulence's ~1e-13 of V₀ times the torque's sensitivity,
    /// dT/dV · V/T ≈ 3).
    #[test]
    fn torques_on_grid_equal_pointwise_torques() {
        let tb = Turbine::paper_1p5mw();
        let m = AeroTorque::new(tb)
            .unwrap()
            .with_wind(crate::turbulence::Turbulence::new(Default::default()).unwrap())
            .with_disturbance(HarmonicWind {
                amplitude_m_s: 0.4,
                frequency_hz: 0.1,
                phase_rad: 0.3,
            })
            .with_shear(true)
            .with_shadow(true);
        let h = 2.5e-4;
        let grid = m.torques_on_grid(h, 40_001).unwrap();
        for (k, g) in grid.iter().enumerate() {
            let want = m.torque(k as f64 * h, None).unwrap();
            assert!((g - want).abs() <= 1e-11 * want.abs(), "{k}: {g} vs {want}");
        }
    }

    #[test]
    fn uniform_wind_gives_steady_torque() {
        let m = AeroTorque::new(Turbine::paper_1p5mw()).unwrap();
        let t0 = m.turbine().steady_torque(15.0).unwrap();
        for i in 0..10 {
            assert_eq!(m.torque(i as f64, None).unwrap(), t0);
        }
    }

    /// The power-curve model is the power curve at the hub wind plus the
    /// shear and shadow equivalent winds, to first order: against
    /// `P(V_h + v_eq)/ω` the difference is the curvature term
    /// `T_s'' v_eq²/2`; allowed 1.5 × that with `T_s''` at V_h (the curvature
    /// changes by less than 50 % within |v_eq| ≤ 0.8 m/s of 13 m/s), plus
    /// 1e-9 T₀ of round-off.
    #[test]
    fn power_curve_model_follows_the_curve_for_every_disturbance() {
        let tb = Turbine::paper_1p5mw();
        let m = AeroTorque::new(tb.clone())
            .unwrap()
            .with_constant_wind(13.0)
            .unwrap()
            .with_shear(true)
            .with_shadow(true);
        let ts = |v: f64| tb.raw_power(v) / tb.omega();
        let h = 0.05;
        let curv = ((ts(13.0 + h) - 2.0 * ts(13.0) + ts(13.0 - h)) / (h * h)).abs();
        for k in 0..72 {
            let az = k as f64 * 5.0_f64.to_radians();
            let c = m.components(0.0, Some(az)).unwrap();
            let veq = c.shear_veq_m_s + c.shadow_veq_m_s;
            let want = ts(13.0 + veq);
            let bound = 1.5 * 0.5 * curv * veq * veq + 1e-9 * c.steady_n_m;
            assert!((c.total_n_m - want).abs() <= bound, "{az}: {c:?} vs {want}");
        }
    }

    /// Eq. 17's model: at the mean wind the steady torque is P(V₀)/ω and the
    /// gain 2T₀/V₀; at another hub wind the torque scales as (v/V₀)², so a
    /// 1 m/s step from 15 m/s raises it by (16/15)² − 1 = 13.8 %.
    #[test]
    fn eq17_model_freezes_the_torque_coefficient_at_the_mean_wind() {
        let tb = Turbine::paper_1p5mw();
        let t0 = tb.steady_torque(15.0).unwrap();
        let model = TorqueModel::Eq17 {
            mean_wind_m_s: 15.0,
        };
        let at = |v: f64| {
            AeroTorque::new(tb.clone())
                .unwrap()
                .with_constant_wind(v)
                .unwrap()
                .with_shadow(true)
                .with_model(model)
                .unwrap()
                .components(0.0, Some(0.0))
                .unwrap()
        };
        let c = at(15.0);
        assert!((c.steady_n_m - t0).abs() <= 1e-12 * t0);
        assert!((c.gain_n_m_per_m_s - 2.0 * t0 / 15.0).abs() <= 1e-12 * t0);
        let r = at(16.0).steady_n_m / t0 - 1.0;
        assert!((r - (256.0 / 225.0 - 1.0)).abs() < 1e-12, "{r}");
    }

    /// The paper's mix: the power curve's steady torque with Eq. 17's gain
    /// 2T_s/V_h; and an invalid Eq. 17 mean wind is refused.
    #[test]
    fn paper_model_mixes_the_curve_with_eq17s_gain() {
        let tb = Turbine::paper_1p5mw();
        let c = AeroTorque::new(tb.clone())
            .unwrap()
            .with_constant_wind(14.0)
            .unwrap()
            .with_shear(true)
            .with_model(TorqueModel::Paper)
            .unwrap()
            .components(0.0, Some(0.0))
            .unwrap();
        let ts = tb.raw_power(14.0) / tb.omega();
        assert_eq!(c.steady_n_m, ts);
        assert!((c.gain_n_m_per_m_s - 2.0 * ts / 14.0).abs() <= 1e-12 * ts);
        for bad in [0.0, -3.0, f64::NAN] {
            let r = AeroTorque::new(tb.clone())
                .unwrap()
                .with_model(TorqueModel::Eq17 { mean_wind_m_s: bad });
            assert!(r.is_err(), "{bad}");
        }
    }

    #[test]
    fn context_azimuth_is_used() {
        let m = AeroTorque::new(Turbine::paper_1p5mw())
            .unwrap()
            .with_shadow(true);
        let down = m.torque(0.0, Some(std::f64::consts::PI)).unwrap();
        let up = m.torque(0.0, Some(0.0)).unwrap();
        assert!(down < up);
        let exc = m.into_excitation(2, 1.0);
        let mut f = vec![0.0; 3];
        exc.add_load(
            &ExcitationContext::at(0.0).with_azimuth(std::f64::consts::PI),
            &mut f,
        )
        .unwrap();
        assert_eq!(f[2], down);
        assert!(
            exc.add_load(&ExcitationContext::at(0.0), &mut [0.0; 2])
                .is_err()
        );
    }

    #[test]
    fn integrated_azimuth_at_constant_speed_equals_fixed_speed() {
        let tb = Turbine::paper_1p5mw();
        let w = tb.omega();
        let times: Vec<f64> = (0..=100).map(|i| i as f64 * 0.1).collect();
        let table = AzimuthTable::new(times.clone(), vec![w; times.len()], 0.2).unwrap();
        let a = AeroTorque::new(tb.clone())
            .unwrap()
            .with_shadow(true)
            .with_azimuth(AzimuthSource::Integrated(std::sync::Arc::new(table)));
        let b = AeroTorque::new(tb)
            .unwrap()
            .with_shadow(true)
            .with_azimuth(AzimuthSource::FixedSpeed { initial_rad: 0.2 });
        for &t in &[0.0, 1.234, 7.7, 10.0] {
            assert!((a.torque(t, None).unwrap() - b.torque(t, None).unwrap()).abs() < 1e-6);
        }
        assert!(a.torque(10.5, None).is_err());
    }

    #[test]
    fn negative_total_wind_is_an_error() {
        let m = AeroTorque::new(Turbine::paper_1p5mw())
            .unwrap()
            .with_disturbance(HarmonicWind {
                amplitude_m_s: 20.0,
                frequency_hz: 0.1,
                phase_rad: -std::f64::consts::FRAC_PI_2,
            });
        let e = m.torque(0.0, None).unwrap_err();
        assert!(matches!(e, WindError::NonPositiveWind { .. }), "{e}");
        assert!(
            AeroTorque::new(Turbine::paper_1p5mw())
                .unwrap()
                .with_constant_wind(-3.0)
                .is_err()
        );
    }
}
