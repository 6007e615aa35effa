//! Beam cross-sections.
use fe_core::mesh::BeamShape;

use crate::error::BeamError;

/// Cross-section properties in the beam's principal axes (local y, z).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BeamSection {
    /// Area A (m²).
    pub area: f64,
    /// Second moment of area about local y, I_y (m⁴): bending in the x–z plane.
    pub iy: f64,
    /// Second moment of area about local z, I_z (m⁴): bending in the x–y plane.
    pub iz: f64,
    /// Saint-Venant torsion constant J (m⁴).
    pub j: f64,
    /// Shear coefficient for shear along local y (–).
    pub ky: f64,
    /// Shear coefficient for shear along local z (–).
    pub kz: f64,
}

impl BeamSection {
    /// Solid circle of radius `r` (m); Cowper's `k = 6(1+ν)/(7+6ν)`.
    pub fn circle(r: f64, poisson: f64) -> Result<Self, BeamError> {
        if !(r > 0.0 && r.is_finite()) {
            return Err(BeamError::InvalidSection(format!(
                "circle radius must be > 0, got {r}"
            )));
        }
        let a = std::f64::consts::PI * r * r;
        let i = std::f64::consts::PI * r.powi(4) / 4.0;
        let k = 6.0 * (1.0 + poisson) / (7.0 + 6.0 * poisson);
        Ok(BeamSection {
            area: a,
            iy: i,
            iz: i,
            j: 2.0 * i,
            ky: k,
            kz: k,
        })
    }

    /// Pipe of outer radius `ro` and wall thickness `t` (m); Cowper's tube
    /// coefficient with `m = r_i/r_o`:
    /// `k = 6(1+ν)(1+m²)² / ((7+6ν)(1+m²)² + (20+12ν)m²)`.
    pub fn pipe(ro: f64, t: f64, poisson: f64) -> Result<Self, BeamError> {
        if !(ro > 0.0 && t > 0.0 && t <= ro && ro.is_finite() && t.is_finite()) {
            return Err(BeamError::InvalidSection(format!(
                "pipe needs outer radius > 0 and 0 < wall ≤ radius, got r = {ro}, t = {t}"
            )));
        }
        let ri = ro - t;
        let pi = std::f64::consts::PI;
        let a = pi * (ro * ro - ri * ri);
        let i = pi * (ro.powi(4) - ri.powi(4)) / 4.0;
        let m = ri / ro;
        let m2 = (1.0 + m * m).powi(2);
        let k = 6.0 * (1.0 + poisson) * m2
            / ((7.0 + 6.0 * poisson) * m2 + (20.0 + 12.0 * poisson) * m * m);
        Ok(BeamSection {
            area: a,
            iy: i,
            iz: i,
            j: 2.0 * i,
            ky: k,
            kz: k,
        })
    }

    /// Solid rectangle, `width_y` along local y and `height_z` along local z
    /// (m). Cowper's `k = 10(1+ν)/(12+11ν)`; torsion constant
    /// `J = β a b³`, `a ≥ b`, `β = 1/3 − 0.21 (b/a)(1 − b⁴/(12a⁴))` (Roark's
    /// Formulas for Stress and Strain, 7th ed., Table 10.7, within 4 %).
    pub fn rectangle(width_y: f64, height_z: f64, poisson: f64) -> Result<Self, BeamError> {
        if !(width_y > 0.0 && height_z > 0.0 && width_y.is_finite() && height_z.is_finite()) {
            return Err(BeamError::InvalidSection(format!(
                "rectangle sides must be > 0, got {width_y} × {height_z}"
            )));
        }
        let (a, b) = if width_y >= height_z {
            (width_y, height_z)
        } else {
            (height_z, width_y)
        };
        let beta = 1.0 / 3.0 - 0.21 * (b / a) * (1.0 - b.powi(4) / (12.0 * a.powi(4)));
        let k = 10.0 * (1.0 + poisson) / (12.0 + 11.0 * poisson);
        Ok(BeamSection {
            area: width_y * height_z,
            iy: width_y * height_z.powi(3) / 12.0,
            iz: height_z * width_y.powi(3) / 12.0,
            j: beta * a * b.powi(3),
            ky: k,
            kz: k,
        })
    }

    /// Section from a neutral-mesh shape.
    pub fn from_shape(shape: &BeamShape, poisson: f64) -> Result<Self, BeamError> {
        match *shape {
            BeamShape::Circle { radius } => Self::circle(radius, poisson),
            BeamShape::Pipe {
                outer_radius,
                thickness,
            } => Self::pipe(outer_radius, thickness, poisson),
            BeamShape::Rectangle { width_y, height_z } => {
                Self::rectangle(width_y, height_z, poisson)
            }
            BeamShape::General {
                area,
                iy,
                iz,
                j,
                ky,
                kz,
            } => {
                let s = BeamSection {
                    area,
                    iy,
                    iz,
                    j,
                    ky,
                    kz,
                };
                s.validate()?;
                Ok(s)
            }
        }
    }

    /// Check that every property is positive and finite.
    pub fn validate(&self) -> Result<(), BeamError> {
        for (name, v) in [
            ("area", self.area),
            ("I_y", self.iy),
            ("I_z", self.iz),
            ("J", self.j),
            ("k_y", self.ky),
            ("k_z", self.kz),
        ] {
            if !(v > 0.0 && v.is_finite()) {
                return Err(BeamError::InvalidSection(format!(
                    "{name} must be > 0, got {v}"
                )));
            }
        }
        Ok(())
    }

    /// Polar second moment `I_y + I_z` (m⁴), used for the torsional inertia.
    pub fn polar(&self) -> f64 {
        self.iy + self.iz
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn circle_and_thin_pipe_coefficients() {
        let c = BeamSection::circle(0.1, 0.3).unwrap();
        assert!((c.ky - 6.0 * 1.3 / 8.8).abs() < 1e-15);
        // thin-walled tube: Cowper's k → 2(1+ν)/(4+3ν) as m → 1
        let p = BeamSection::pipe(1.0, 1e-4, 0.3).unwrap();
        assert!((p.ky - 2.0 * 1.3 / 4.9).abs() < 1e-3);
        assert!(BeamSection::pipe(1.0, 2.0, 0.3).is_err());
        assert!(BeamSection::rectangle(0.0, 1.0, 0.3).is_err());
        // square: β = 0.1406 (Roark: 0.141)
        let s = BeamSection::rectangle(1.0, 1.0, 0.3).unwrap();
        assert!((s.j - 0.1406).abs() < 1e-3);
    }
}
