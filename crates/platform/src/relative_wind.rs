//! Relative wind at the hub under platform motion (paper Eq. 18; docs/theory/platform.md §2).
//!
//! The rotor sees the free wind minus the hub's downwind velocity:
//! `v_rel(t) = v(t) − ż_hub(t)`, with the small-angle rigid-body hub velocity
//! `v_hub = ḋ + ϑ̇ × r_hub`, `r_hub` the hub position from the platform
//! reference point (model axes, z downwind). For the paper's case
//! `r_hub = (0, H, 0)` so `ż_hub = ḋ_z + H ϑ̇_x`; with `x = A cos 2πft` this is
//! Eq. 18: `v + A 2πf sin 2πft` (surge) and `v + (π/180) A_deg 2πf H sin 2πft`
//! (pitch), amplitudes 1.755 m/s and 1.257 m/s for the paper's motions.
//! Heave does not change the rotor-normal wind. The cos ϑ reduction of the
//! rotor-normal component is neglected, as in the paper.
//!
//! Moving through a sheared wind: a hub lifted by `Δy` sees the power-law
//! profile's wind at `H + Δy`, `Δv = V₀ (((H + Δy)/H)^α − 1) ≈ α V₀ Δy / H`
//! ([`RelativeWind::shear_disturbance`], docs/theory/platform.md §2), the
//! path by which heave reaches the torque.
//!
//! `wind-loads` takes this as an additive disturbance: in `drivetrain`,
//! `AeroTorque::with_disturbance(FnWind(move |t| rel.disturbance(t).unwrap_or(f64::NAN)))`
//! (a NaN makes the torque report a non-positive-wind error at that time).

use crate::error::{PlatformError, Result};
use crate::motion::{MotionState, PlatformMotion};

/// The hub's relative-wind disturbance of a prescribed platform motion.
#[derive(Debug, Clone, PartialEq)]
pub struct RelativeWind {
    /// Platform motion.
    pub motion: PlatformMotion,
    /// Hub position from the platform reference point, model axes (m).
    pub hub_position_m: [f64; 3],
}

impl RelativeWind {
    /// Hub at height `hub_height_m` (m) straight above the reference point
    /// (the paper's lever arm, Eq. 18).
    pub fn new(motion: PlatformMotion, hub_height_m: f64) -> Result<Self> {
        if !hub_height_m.is_finite() {
            return Err(PlatformError::InvalidParameter {
                name: "hub_height_m",
                value: hub_height_m,
                reason: "must be finite".into(),
            });
        }
        motion.validate()?;
        Ok(RelativeWind {
            motion,
            hub_position_m: [0.0, hub_height_m, 0.0],
        })
    }

    /// Hub velocity (m/s, model axes) of a motion state.
    pub fn hub_velocity(&self, s: &MotionState) -> [f64; 3] {
        let w = [s.velocity[3], s.velocity[4], s.velocity[5]];
        let r = self.hub_position_m;
        let wxr = [
            w[1] * r[2] - w[2] * r[1],
            w[2] * r[0] - w[0] * r[2],
            w[0] * r[1] - w[1] * r[0],
        ];
        [
            s.velocity[0] + wxr[0],
            s.velocity[1] + wxr[1],
            s.velocity[2] + wxr[2],
        ]
    }

    /// Wind-speed disturbance `Δv(t) = −ż_hub(t)` (m/s) to add to the free wind.
    pub fn disturbance(&self, t: f64) -> Result<f64> {
        Ok(-self.hub_velocity(&self.motion.state(t)?)[2])
    }

    /// Relative wind `v_free + Δv(t)` (m/s).
    pub fn relative(&self, v_free: f64, t: f64) -> Result<f64> {
        Ok(v_free + self.disturbance(t)?)
    }

    /// Hub displacement (m, model axes) of a motion state, small angles:
    /// `d + ϑ × r_hub`.
    pub fn hub_displacement(&self, s: &MotionState) -> [f64; 3] {
        let th = [s.displacement[3], s.displacement[4], s.displacement[5]];
        let r = self.hub_position_m;
        [
            s.displacement[0] + th[1] * r[2] - th[2] * r[1],
            s.displacement[1] + th[2] * r[0] - th[0] * r[2],
            s.displacement[2] + th[0] * r[1] - th[1] * r[0],
        ]
    }

    /// The change of the free wind at the hub (m/s) when the platform
    /// motion lifts it through the power-law profile
    /// `V(y) = V₀ (y / H)^α` (`hub_wind_m_s` = V₀ at the hub height `H`,
    /// the reference point at the surface; `shear_exponent` = α):
    /// `Δv = V₀ (((H + Δy)/H)^α − 1)`, docs/theory/platform.md (platform.3).
    ///
    /// Errors: the motion's errors; a hub that is not above the surface
    /// (`H + Δy ≤ 0`); non-finite wind or exponent.
    pub fn shear_disturbance(&self, t: f64, hub_wind_m_s: f64, shear_exponent: f64) -> Result<f64> {
        if !(hub_wind_m_s.is_finite() && shear_exponent.is_finite()) {
            return Err(PlatformError::InvalidParameter {
                name: "shear_exponent",
                value: shear_exponent,
                reason: format!("wind {hub_wind_m_s} m/s and shear exponent must be finite"),
            });
        }
        if shear_exponent == 0.0 {
            return Ok(0.0);
        }
        let h = self.hub_position_m[1];
        let y = h + self.hub_displacement(&self.motion.state(t)?)[1];
        if !(h > 0.0 && y > 0.0) {
            return Err(PlatformError::InvalidParameter {
                name: "hub_height_m",
                value: y,
                reason: "the hub must stay above the surface for a sheared wind".into(),
            });
        }
        Ok(hub_wind_m_s * ((y / h).powf(shear_exponent) - 1.0))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::motion::Harmonic;

    #[test]
    fn heave_lifts_the_hub_through_the_shear_profile() {
        // 0.3 m heave at 0.1 Hz: Δy = 0.3 cos 2πft at the hub
        let rw = RelativeWind::new(PlatformMotion::none().with(Harmonic::heave(0.3, 0.1)), 65.0)
            .unwrap();
        assert_eq!(rw.disturbance(0.0).unwrap(), 0.0); // no downwind motion
        let (v0, a) = (14.0, 0.2);
        let dv = rw.shear_disturbance(0.0, v0, a).unwrap();
        let exact = v0 * ((65.3f64 / 65.0).powf(a) - 1.0);
        assert!((dv - exact).abs() < 1e-15, "{dv} vs {exact}");
        // first order α V₀ Δy / H = 1.292e-2 m/s; the power law is within
        // (α − 1) Δy / (2H) = 0.18 % of it
        let lin = a * v0 * 0.3 / 65.0;
        assert!((dv / lin - 1.0).abs() < 2.5e-3, "{dv} vs {lin}");
        // a quarter period later the hub is back at H
        assert!(rw.shear_disturbance(2.5, v0, a).unwrap().abs() < 1e-15);
        // no shear, no change
        assert_eq!(rw.shear_disturbance(0.0, v0, 0.0).unwrap(), 0.0);
    }

    #[test]
    fn pitch_about_a_point_below_the_hub_does_not_lift_it_to_first_order() {
        let rw = RelativeWind::new(
            PlatformMotion::none().with(Harmonic::pitch_deg(4.0, 0.1)),
            65.0,
        )
        .unwrap();
        assert_eq!(rw.hub_displacement(&rw.motion.state(0.0).unwrap())[1], 0.0);
        assert_eq!(rw.shear_disturbance(0.0, 14.0, 0.2).unwrap(), 0.0);
        // with the hub 5 m upwind of the tower axis it moves by ϑ · 5 m
        let mut up = rw.clone();
        up.hub_position_m = [0.0, 65.0, -5.0];
        let th = 4f64.to_radians();
        let dy = up.hub_displacement(&up.motion.state(0.0).unwrap())[1];
        assert!((dy - 5.0 * th).abs() < 1e-15, "{dy}");
    }

    #[test]
    fn a_hub_below_the_surface_or_bad_numbers_are_refused() {
        let rw = RelativeWind::new(
            PlatformMotion::none().with(Harmonic::heave(70.0, 0.1)),
            65.0,
        )
        .unwrap();
        assert!(rw.shear_disturbance(0.0, 14.0, 0.2).is_ok());
        assert!(rw.shear_disturbance(5.0, 14.0, 0.2).is_err()); // 65 − 70 m
        assert!(rw.shear_disturbance(1.0, f64::NAN, 0.2).is_err());
        assert!(rw.shear_disturbance(1.0, 14.0, f64::INFINITY).is_err());
    }
}
