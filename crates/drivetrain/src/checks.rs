//! The validation of a model description, one `validate()` per section.
//!
//! [`ModelConfig::validate`] runs them in order; it is the first step of
//! every command (and all of `config --config`), so a description that
//! passes is accepted by every analysis. Besides signs and finiteness it
//! checks ranges that keep the arithmetic exact (tooth counts in `u64`) and
//! the model physical: damping ratios below 1, the ring outside the planets,
//! stations on their shafts, the carrier holes inside the plates. Messages
//! name the key and the value in short form ([`short`]).
//!
//! The ranges are wide bounds of the physically meaningful, not design
//! rules; they are listed in the crate's README.
use gear_mesh::train::TrainStage;

use crate::config::{
    BearingConfig, BearingRatingConfig, CalibrationConfig, CarrierConfig, DampingConfig,
    ExcitationsConfig, FatigueConfig, GearConfig, GeneratorConfig, HandConfig, MaterialConfig,
    ModelConfig, ReductionConfig, RigidConfig, RingConfig, RotorConfig, ShaftConfig, ShaftDefaults,
    SimulationConfig, SpringConfig, StageConfig, StageKind, TorsionBoundary, TurbineConfig,
};

type Check = Result<(), String>;

/// A number in short form for messages: `NaN`, `inf`, `{:.6e}` for very
/// large or small magnitudes, else the shortest round-trip form.
pub fn short(v: f64) -> String {
    if v.is_nan() {
        "NaN".into()
    } else if v.is_infinite() {
        if v > 0.0 { "inf".into() } else { "-inf".into() }
    } else if v != 0.0 && !(1e-4..1e7).contains(&v.abs()) {
        format!("{v:.6e}")
    } else {
        format!("{v}")
    }
}

/// `lo ≤ v ≤ hi` (NaN fails).
pub fn within(name: &str, v: f64, lo: f64, hi: f64) -> Check {
    if v >= lo && v <= hi {
        Ok(())
    } else {
        Err(format!(
            "{name} = {} is outside [{}, {}]",
            short(v),
            short(lo),
            short(hi)
        ))
    }
}

/// `0 < v ≤ hi` (NaN fails).
pub fn positive(name: &str, v: f64, hi: f64) -> Check {
    if v > 0.0 && v <= hi {
        Ok(())
    } else {
        Err(format!(
            "{name} = {} must be > 0 and ≤ {}",
            short(v),
            short(hi)
        ))
    }
}

/// Integer `lo ≤ v ≤ hi`.
pub fn count(name: &str, v: u64, lo: u64, hi: u64) -> Check {
    if v >= lo && v <= hi {
        Ok(())
    } else {
        Err(format!("{name} = {v} is outside [{lo}, {hi}]"))
    }
}

/// Largest length anywhere in a description (m).
const MAX_LENGTH_M: f64 = 1e3;
/// Largest stiffness (N/m, N·m/rad).
const MAX_STIFFNESS: f64 = 1e15;
/// Least torsional stiffness of a spring generator boundary (N·m/rad):
/// electromagnetic stiffnesses are 10⁴–10⁷ N·m/rad on the high-speed
/// shaft; a softer spring holds the mean torque only by twisting through
/// tens of radians (10⁻⁹ N·m/rad twisted li2019's spring by 10¹² rad, which
/// the integrator's divergence guard stops), a free shaft is
/// `boundary = "free"`.
const MIN_GENERATOR_STIFFNESS: f64 = 1e2;
/// Smallest shell thickness relative to the component's radius (–).
pub const MIN_SHELL_THICKNESS_RATIO: f64 = 1e-3;
/// Largest mass or inertia (kg, kg·m²).
const MAX_MASS: f64 = 1e9;

impl TurbineConfig {
    /// Ranges of the turbine data; the blade tip must clear the ground.
    pub fn validate(&self) -> Check {
        positive("turbine.blade_radius_m", self.blade_radius_m, 500.0)?;
        positive("turbine.hub_height_m", self.hub_height_m, MAX_LENGTH_M)?;
        if !(self.hub_height_m > self.blade_radius_m) {
            return Err(format!(
                "turbine.hub_height_m = {} must exceed the blade radius {} m (the tip would hit the ground)",
                short(self.hub_height_m),
                short(self.blade_radius_m)
            ));
        }
        positive("turbine.tower_radius_m", self.tower_radius_m, 50.0)?;
        positive("turbine.overhang_m", self.overhang_m, 100.0)?;
        if !(self.tower_radius_m < self.overhang_m) {
            return Err(format!(
                "turbine.tower_radius_m = {} must be smaller than the overhang {} m (the blades would cross the tower)",
                short(self.tower_radius_m),
                short(self.overhang_m)
            ));
        }
        if !(self.wind_shear_exponent >= 0.0 && self.wind_shear_exponent < 1.0) {
            return Err(format!(
                "turbine.wind_shear_exponent = {} must lie in [0, 1)",
                short(self.wind_shear_exponent)
            ));
        }
        positive(
            "turbine.rated_rotor_speed_rpm",
            self.rated_rotor_speed_rpm,
            1000.0,
        )?;
        count("turbine.blades", self.blades.into(), 1, 20)?;
        positive(
            "turbine.rated_wind_speed_m_s",
            self.rated_wind_speed_m_s,
            100.0,
        )?;
        within("turbine.cut_in_m_s", self.cut_in_m_s, 0.0, 100.0)?;
        within("turbine.cut_out_m_s", self.cut_out_m_s, 0.0, 100.0)?;
        positive("turbine.rated_power_w", self.rated_power_w, 1e10)?;
        positive("turbine.mean_wind_m_s", self.mean_wind_m_s, 100.0)?;
        if !(self.cut_in_m_s < self.cut_out_m_s) {
            return Err("turbine: cut_in_m_s must be below cut_out_m_s".into());
        }
        if !(self.mean_wind_m_s >= self.cut_in_m_s && self.mean_wind_m_s <= self.cut_out_m_s) {
            return Err(format!(
                "turbine.mean_wind_m_s = {} is outside the operating range {}–{} m/s",
                short(self.mean_wind_m_s),
                short(self.cut_in_m_s),
                short(self.cut_out_m_s)
            ));
        }
        Ok(())
    }
}

impl GearConfig {
    /// Ranges of one gear (`key`: its key path; `has_mass`: mass and
    /// inertias are used).
    pub fn validate(&self, key: &str, has_mass: bool) -> Check {
        let k = |n: &str| format!("{key}.{n}");
        count(&k("teeth"), self.teeth.into(), 8, 2000)?;
        within(&k("profile_shift"), self.profile_shift, -3.0, 3.0)?;
        positive(&k("width_mm"), self.width_mm, 5000.0)?;
        if has_mass {
            positive(&k("mass_kg"), self.mass_kg, MAX_MASS)?;
            positive(&k("i_kgm2"), self.i_kgm2, MAX_MASS)?;
            positive(&k("j_kgm2"), self.j_kgm2, MAX_MASS)?;
        }
        Ok(())
    }
}

impl RigidConfig {
    /// Positive, bounded mass and inertias.
    pub fn validate(&self, key: &str) -> Check {
        positive(&format!("{key}.mass_kg"), self.mass_kg, MAX_MASS)?;
        positive(&format!("{key}.i_kgm2"), self.i_kgm2, MAX_MASS)?;
        positive(&format!("{key}.j_kgm2"), self.j_kgm2, MAX_MASS)
    }
}

impl StageConfig {
    /// Tooth form, gears, planet count and the stage's bodies; the gear
    /// geometry (coaxiality with the profile shifts, assembly condition,
    /// contact ratio) is checked when the train is solved.
    pub fn validate(&self) -> Check {
        let key = format!("stages.{}", self.name);
        if self.name.is_empty() || self.name.contains(['.', '*', ' ']) {
            return Err(format!(
                "{key}.name: a stage name must be non-empty without '.', '*' or spaces"
            ));
        }
        positive(
            &format!("{key}.normal_module_mm"),
            self.normal_module_mm,
            100.0,
        )?;
        within(
            &format!("{key}.pressure_angle_deg"),
            self.pressure_angle_deg,
            10.0,
            35.0,
        )?;
        if !(self.helix_deg >= 0.0 && self.helix_deg < 45.0) {
            return Err(format!(
                "{key}.helix_deg = {} must lie in [0, 45) degrees",
                short(self.helix_deg)
            ));
        }
        if (self.helix_deg > 0.0) == (self.hand == HandConfig::Spur) {
            return Err(format!(
                "{key}.hand: give `left` or `right` for a helical stage and `spur` (the default) for helix_deg = 0"
            ));
        }
        within(&format!("{key}.z_m"), self.z_m, -MAX_LENGTH_M, MAX_LENGTH_M)?;
        count(
            &format!("{key}.face_slices"),
            self.face_slices.into(),
            1,
            gear_mesh::slices::MAX_FACE_SLICES as u64,
        )?;
        if let Some(a) = self.centre_distance_mm {
            positive(&format!("{key}.centre_distance_mm"), a, 1e5)?;
        }
        within(
            &format!("{key}.placement_deg"),
            self.placement_deg,
            -360.0,
            360.0,
        )?;
        match self.kind {
            StageKind::Planetary => self.validate_planetary(&key),
            StageKind::Parallel => {
                for (n, g) in [("wheel", &self.wheel), ("pinion", &self.pinion)] {
                    if let Some(g) = g {
                        g.validate(&format!("{key}.{n}"), true)?;
                    }
                }
                Ok(())
            }
        }
    }

    fn validate_planetary(&self, key: &str) -> Check {
        if let Some(n) = self.planets {
            count(&format!("{key}.planets"), n.into(), 1, 12)?;
            if let Some(a) = &self.planet_angles_deg {
                if a.len() != n as usize {
                    return Err(format!(
                        "{key}.planet_angles_deg: {} angles for {n} planets",
                        a.len()
                    ));
                }
                for (i, v) in a.iter().enumerate() {
                    within(&format!("{key}.planet_angles_deg[{i}]"), *v, -720.0, 720.0)?;
                }
            }
        }
        for (n, g, m) in [
            ("sun", &self.sun, true),
            ("planet", &self.planet, true),
            ("ring", &self.ring, false),
        ] {
            if let Some(g) = g {
                g.validate(&format!("{key}.{n}"), m)?;
            }
        }
        if let Some(pb) = &self.planet_bearing {
            pb.validate(&format!("{key}.planet_bearing"))?;
        }
        if let Some(c) = &self.carrier {
            c.validate(self, key)?;
        }
        if let Some(r) = &self.ring_gear {
            r.validate(self, key)?;
        }
        Ok(())
    }
}

impl MaterialConfig {
    /// Positive modulus, Poisson's ratio in (−1, 0.5), density of a solid
    /// (10–1e5 kg/m³: a near-massless shaft gives modal coordinates so large
    /// that the integrator's divergence guard stops the run).
    pub fn validate(&self, what: &str) -> Check {
        positive(&format!("{what}.young_pa"), self.young_pa, 1e13)?;
        if !(self.poisson > -1.0 && self.poisson < 0.5) {
            return Err(format!(
                "{what}.poisson = {} must lie in (−1, 0.5)",
                short(self.poisson)
            ));
        }
        within(
            &format!("{what}.density_kg_m3"),
            self.density_kg_m3,
            10.0,
            1e5,
        )
    }
}

impl ShaftConfig {
    /// Finite start, 1–1000 segments of positive size, bore below the outer diameter.
    pub fn validate(&self) -> Check {
        let name = &self.name;
        within(
            &format!("shafts.{name}.start_z_m"),
            self.start_z_m,
            -MAX_LENGTH_M,
            MAX_LENGTH_M,
        )?;
        count(
            &format!("shafts.{name}.segments: number of segments"),
            self.segments.len() as u64,
            1,
            1000,
        )?;
        for (i, seg) in self.segments.iter().enumerate() {
            let k = |key: &str| format!("shafts.{name}.segments[{i}].{key}");
            within(
                &k("outer_diameter_m"),
                seg.outer_diameter_m,
                MIN_SHAFT_DIAMETER_M,
                20.0,
            )?;
            positive(&k("length_m"), seg.length_m, MAX_LENGTH_M)?;
            within(&k("inner_diameter_m"), seg.inner_diameter_m, 0.0, 20.0)?;
            if seg.inner_diameter_m >= seg.outer_diameter_m {
                return Err(format!(
                    "shafts.{name}.segments[{i}]: bore {} m ≥ outer diameter {} m",
                    short(seg.inner_diameter_m),
                    short(seg.outer_diameter_m)
                ));
            }
        }
        Ok(())
    }

    /// `z` within the shaft (1 nm tolerance).
    pub fn contains(&self, what: &str, z: f64) -> Check {
        let tol = 1e-9;
        if z >= self.start_z_m - tol && z <= self.end_z_m() + tol {
            Ok(())
        } else {
            Err(format!(
                "{what} at z = {} m is outside shaft {} ({} … {} m)",
                short(z),
                self.name,
                short(self.start_z_m),
                short(self.end_z_m())
            ))
        }
    }
}

/// Smallest beam element length accepted (m): shorter elements only make
/// the eigen problem ill-conditioned (a 1 mm element of a 0.5 m shaft
/// breaks the Sturm check).
pub const MIN_ELEMENT_M: f64 = 0.005;

impl ShaftDefaults {
    /// Element size and material.
    pub fn validate(&self) -> Check {
        within(
            "shaft_defaults.max_element_m",
            self.max_element_m,
            MIN_ELEMENT_M,
            10.0,
        )?;
        self.material.validate("shaft_defaults.material")
    }
}

/// Finite, non-negative and bounded diagonal stiffness and damping.
fn spring_ok(what: &str, k: &[f64; 6], c: &[f64; 6]) -> Check {
    for (i, v) in k.iter().enumerate() {
        within(&format!("{what}: stiffness[{i}]"), *v, 0.0, MAX_STIFFNESS)?;
    }
    for (i, v) in c.iter().enumerate() {
        within(&format!("{what}: damping[{i}]"), *v, 0.0, MAX_STIFFNESS)?;
    }
    Ok(())
}

/// Least radial stiffness of a planet bearing (N/m, entries 0 and 1) and
/// least tilting stiffness (N·m/rad, entries 3 and 4). The meshes hold a
/// planet only along their lines of action and, through the helix, about
/// one tilt axis: a radial or tilt entry of 0 or 10⁻⁹ left li2019's planets
/// floating (10⁹ m at step 0, stopped by the integrator's divergence
/// guard), while 10⁴ N/m and 10³ N·m/rad run. Real planet bearings are
/// 10⁸–10¹⁰ N/m and 10⁶–10⁹ N·m/rad; the axial entry (2) and the spin
/// entry (5) may be 0.
pub const MIN_PLANET_BEARING_STIFFNESS: [f64; 2] = [1e4, 1e3];

impl SpringConfig {
    /// The planet bearing: bounded values, radial and tilting stiffness at
    /// least [`MIN_PLANET_BEARING_STIFFNESS`] (else the planets float), the
    /// rating.
    pub fn validate(&self, what: &str) -> Check {
        spring_ok(what, &self.stiffness, &self.damping)?;
        if let Some(r) = &self.rating {
            r.validate(&format!("{what}.rating"))?;
        }
        for (i, least) in [0, 1, 3, 4].into_iter().zip([
            MIN_PLANET_BEARING_STIFFNESS[0],
            MIN_PLANET_BEARING_STIFFNESS[0],
            MIN_PLANET_BEARING_STIFFNESS[1],
            MIN_PLANET_BEARING_STIFFNESS[1],
        ]) {
            within(
                &format!("{what}.stiffness[{i}]"),
                self.stiffness[i],
                least,
                MAX_STIFFNESS,
            )
            .map_err(|m| format!("{m} (the meshes do not hold a planet radially or in tilt)"))?;
        }
        Ok(())
    }
}

impl BearingRatingConfig {
    /// C in (0, 1e6] kN, e in (0, 100], X and Y in [0, 10] with X + Y > 0.
    pub fn validate(&self, what: &str) -> Check {
        positive(&format!("{what}.c_kn"), self.c_kn, 1e6)?;
        if let Some(e) = self.e {
            positive(&format!("{what}.e"), e, 100.0)?;
        }
        for (key, xy) in [("xy_low", self.xy_low), ("xy_high", self.xy_high)] {
            within(&format!("{what}.{key}[0]"), xy[0], 0.0, 10.0)?;
            within(&format!("{what}.{key}[1]"), xy[1], 0.0, 10.0)?;
            if xy[0] + xy[1] <= 0.0 {
                return Err(format!("{what}.{key}: X + Y must be > 0"));
            }
        }
        Ok(())
    }
}

impl FatigueConfig {
    /// Stress numbers in (0, 5000] N/mm², factors in [0.5, 10], Y_F and
    /// Y_S in [1, 5] (wide bounds of method B's values), 2–10,000 bins.
    pub fn validate(&self) -> Check {
        positive("fatigue.sigma_h_lim_mpa", self.sigma_h_lim_mpa, 5000.0)?;
        positive("fatigue.sigma_f_lim_mpa", self.sigma_f_lim_mpa, 5000.0)?;
        for (n, v) in [
            ("application_factor", self.application_factor),
            ("dynamic_factor", self.dynamic_factor),
            ("face_load_factor", self.face_load_factor),
            ("transverse_load_factor", self.transverse_load_factor),
        ] {
            within(&format!("fatigue.{n}"), v, 0.5, 10.0)?;
        }
        within("fatigue.form_factor", self.form_factor, 1.0, 5.0)?;
        within(
            "fatigue.stress_correction_factor",
            self.stress_correction_factor,
            1.0,
            5.0,
        )?;
        count("fatigue.load_bins", self.load_bins as u64, 2, 10_000)
    }
}

impl BearingConfig {
    /// Values, the optional symmetric matrix, the rating, and the station
    /// on its shaft (a carrier bearing has no `z_m`).
    pub fn validate(&self, c: &ModelConfig) -> Check {
        let what = format!("bearings.{}", self.name);
        spring_ok(&what, &self.stiffness, &self.damping)?;
        if let Some(r) = &self.rating {
            r.validate(&format!("{what}.rating"))?;
        }
        if let Some(k) = &self.stiffness_matrix {
            for r in 0..6 {
                for col in 0..6 {
                    within(
                        &format!("{what}.stiffness_matrix[{r}][{col}]"),
                        k[r][col],
                        -MAX_STIFFNESS,
                        MAX_STIFFNESS,
                    )?;
                    if (k[r][col] - k[col][r]).abs() > 1e-9 * k[r][col].abs().max(1.0) {
                        return Err(format!("{what}.stiffness_matrix is not symmetric"));
                    }
                }
                if k[r][r] < 0.0 {
                    return Err(format!("{what}.stiffness_matrix has a negative diagonal"));
                }
            }
        }
        if let Some(sh) = c.shafts.iter().find(|s| s.name == self.at) {
            let z = self.z_m.ok_or_else(|| {
                format!(
                    "{what}.z_m: a bearing on shaft {} needs its station",
                    sh.name
                )
            })?;
            return sh.contains(&what, z);
        }
        let carrier = self.at.strip_suffix(".carrier").and_then(|st| {
            c.stages
                .iter()
                .find(|s| s.name == st && s.kind == StageKind::Planetary)
        });
        match (carrier, self.z_m) {
            (Some(_), None) => Ok(()),
            (Some(_), Some(_)) => Err(format!(
                "{what}.z_m: a carrier bearing sits on the carrier's downwind bore, give no z_m"
            )),
            (None, _) => Err(format!(
                "{what}.at: `{}` is neither a shaft nor a planetary stage's carrier",
                self.at
            )),
        }
    }
}

impl CarrierConfig {
    /// Exactly one of generated geometry, mesh and rigid body; a generated
    /// carrier's holes inside the plates and apart, room for the planets.
    pub fn validate(&self, stage: &StageConfig, key: &str) -> Check {
        let key = format!("{key}.carrier");
        self.material.validate(&format!("{key}.material"))?;
        let g = match (&self.generated, &self.mesh, &self.rigid) {
            (Some(g), None, None) => g,
            (None, Some(_), None) => return Ok(()),
            (None, None, Some(r)) => return r.validate(&format!("{key}.rigid")),
            _ => {
                return Err(format!(
                    "{key}: give exactly one of `generated`, `mesh` and `rigid`"
                ));
            }
        };
        let (np, pin_circle_m, planet_width_mm) = pin_circle(stage)?;
        let k = |n: &str| format!("{key}.generated.{n}");
        for (n, v) in [
            ("inner_radius_m", g.inner_radius_m),
            ("outer_radius_m", g.outer_radius_m),
            ("hole_radius_m", g.hole_radius_m),
            ("separation_m", g.separation_m),
            ("plate_thickness_m", g.plate_thickness_m),
            ("web_thickness_m", g.web_thickness_m),
        ] {
            positive(&k(n), v, 50.0)?;
        }
        // thinner than 1/1000 of the plate radius the shell stiffness
        // matrix loses positive definiteness in double precision
        // (conditioning ∝ (R/t)²)
        let t_min = MIN_SHELL_THICKNESS_RATIO * g.outer_radius_m;
        for (n, v) in [
            ("plate_thickness_m", g.plate_thickness_m),
            ("web_thickness_m", g.web_thickness_m),
        ] {
            within(&k(n), v, t_min, 50.0)?;
        }
        for (n, v) in [
            ("n_radial", g.n_radial),
            ("n_ring", g.n_ring),
            ("n_web", g.n_web),
        ] {
            count(&k(n), v as u64, 1, 200)?;
        }
        count(&k("n_circ"), g.n_circ as u64, 1, 2000)?;
        if g.n_circ as u64 % np != 0 {
            return Err(format!(
                "{} = {} must be a multiple of the {np} planets",
                k("n_circ"),
                g.n_circ
            ));
        }
        if !(g.inner_radius_m < pin_circle_m - g.hole_radius_m
            && g.outer_radius_m > pin_circle_m + g.hole_radius_m)
        {
            return Err(format!(
                "{}: the pin holes (radius {} m on the pin circle {} m) must lie \
                 between inner_radius_m = {} and outer_radius_m = {}",
                k("hole_radius_m"),
                short(g.hole_radius_m),
                short(pin_circle_m),
                short(g.inner_radius_m),
                short(g.outer_radius_m)
            ));
        }
        let gap = 2.0 * pin_circle_m * (std::f64::consts::PI / np as f64).sin();
        if !(2.0 * g.hole_radius_m < gap) {
            return Err(format!(
                "{} = {}: neighbouring pin holes overlap ({} m apart)",
                k("hole_radius_m"),
                short(g.hole_radius_m),
                short(gap)
            ));
        }
        if g.separation_m <= planet_width_mm * 1e-3 {
            return Err(format!(
                "{} = {} m leaves no room for the {} mm planet face",
                k("separation_m"),
                short(g.separation_m),
                short(planet_width_mm)
            ));
        }
        Ok(())
    }
}

impl RingConfig {
    /// Exactly one of generated geometry, mesh and rigid body; a generated
    /// rim outside the ring's pitch circle (outside the planets); contact
    /// windows apart.
    pub fn validate(&self, stage: &StageConfig, key: &str) -> Check {
        let key = format!("{key}.ring_gear");
        self.material.validate(&format!("{key}.material"))?;
        let planets = stage.planets.unwrap_or(1).max(1);
        match (&self.generated, &self.mesh, &self.rigid) {
            (None, None, Some(r)) => return r.validate(&format!("{key}.rigid")),
            (Some(r), None, None) => {
                let ring_pitch_radius_m = stage.ring.as_ref().map_or(0.0, |g| {
                    0.5 * g.teeth as f64 * stage.normal_module_mm * 1e-3
                        / stage.helix_deg.to_radians().cos()
                });
                positive(&format!("{key}.generated.radius_m"), r.radius_m, 50.0)?;
                within(
                    &format!("{key}.generated.thickness_m"),
                    r.thickness_m,
                    MIN_SHELL_THICKNESS_RATIO * r.radius_m,
                    r.radius_m,
                )?;
                count(&format!("{key}.generated.n_circ"), r.n_circ as u64, 1, 4000)?;
                count(
                    &format!("{key}.generated.n_axial"),
                    r.n_axial as u64,
                    1,
                    200,
                )?;
                if r.n_circ as u64 % u64::from(planets) != 0 {
                    return Err(format!(
                        "{key}.generated.n_circ = {} must be a multiple of the {planets} planets",
                        r.n_circ
                    ));
                }
                if !(r.radius_m > ring_pitch_radius_m) {
                    return Err(format!(
                        "{key}.generated.radius_m = {} m lies inside the ring's pitch circle \
                         ({} m), i.e. inside the planets",
                        short(r.radius_m),
                        short(ring_pitch_radius_m)
                    ));
                }
            }
            (None, Some(_), None) => {}
            _ => {
                return Err(format!(
                    "{key}: give exactly one of `generated`, `mesh` and `rigid`"
                ));
            }
        }
        positive(
            &format!("{key}.contact_half_angle_deg"),
            self.contact_half_angle_deg,
            180.0,
        )?;
        if self.contact_half_angle_deg * 2.0 >= 360.0 / f64::from(planets) {
            return Err(format!(
                "{key}.contact_half_angle_deg: the contact windows of neighbouring planets overlap"
            ));
        }
        Ok(())
    }
}

/// Planet count, pin-circle radius (m; the operating sun–planet centre
/// distance) and planet face width (mm) of a planetary stage.
fn pin_circle(stage: &StageConfig) -> Result<(u64, f64, f64), String> {
    let key = format!("stages.{}", stage.name);
    let np = u64::from(stage.planets.unwrap_or(0));
    let width = stage.planet.as_ref().map_or(0.0, |p| p.width_mm);
    let TrainStage::Planetary(p) = stage.to_params()? else {
        return Err(format!("{key}: not a planetary stage"));
    };
    let a = p.pairs().map_err(|e| format!("{key}: {e}"))?[0]
        .geometry
        .centre_distance_m;
    Ok((np.max(1), a, width))
}

impl RotorConfig {
    /// Non-negative, bounded.
    pub fn validate(&self) -> Check {
        within("rotor.z_m", self.z_m, -MAX_LENGTH_M, MAX_LENGTH_M)?;
        within("rotor.mass_kg", self.mass_kg, 0.0, MAX_MASS)?;
        within("rotor.inertia_kgm2", self.inertia_kgm2, 0.0, MAX_MASS)
    }
}

impl GeneratorConfig {
    /// Bounded values; a positive stiffness for the spring boundary.
    pub fn validate(&self) -> Check {
        within("generator.z_m", self.z_m, -MAX_LENGTH_M, MAX_LENGTH_M)?;
        within("generator.inertia_kgm2", self.inertia_kgm2, 0.0, MAX_MASS)?;
        if self.boundary == TorsionBoundary::Spring {
            within(
                "generator.torsional_stiffness_n_m_per_rad",
                self.torsional_stiffness_n_m_per_rad,
                MIN_GENERATOR_STIFFNESS,
                MAX_STIFFNESS,
            )
            .map_err(|m| {
                format!("{m} (for a generator that does not hold the shaft, boundary = \"free\")")
            })?;
        } else {
            within(
                "generator.torsional_stiffness_n_m_per_rad",
                self.torsional_stiffness_n_m_per_rad,
                0.0,
                MAX_STIFFNESS,
            )?;
        }
        let least = if self.boundary == TorsionBoundary::Slip {
            // a slip generator with no slope holds nothing
            f64::MIN_POSITIVE
        } else {
            0.0
        };
        within(
            "generator.torsional_damping_n_m_s_per_rad",
            self.torsional_damping_n_m_s_per_rad,
            least,
            MAX_STIFFNESS,
        )
        .map_err(|m| match self.boundary {
            TorsionBoundary::Slip => format!(
                "{m} (the slip generator's damper is the slope of its torque-speed curve, T_r / (s_r Ω_s))"
            ),
            _ => m,
        })
    }
}

impl DampingConfig {
    /// Ratios in [0, 1) (below critical), frequencies positive and ordered.
    pub fn validate(&self) -> Check {
        let ratio = |n: &str, v: f64| {
            if (0.0..1.0).contains(&v) {
                Ok(())
            } else {
                Err(format!(
                    "damping.{n} = {} must lie in [0, 1) (a ratio ≥ 1 is over-critical)",
                    short(v)
                ))
            }
        };
        match *self {
            DampingConfig::Rayleigh {
                f1_hz,
                zeta1,
                f2_hz,
                zeta2,
            } => {
                positive("damping.f1_hz", f1_hz, 1e6)?;
                positive("damping.f2_hz", f2_hz, 1e6)?;
                ratio("zeta1", zeta1)?;
                ratio("zeta2", zeta2)?;
                if !(f1_hz < f2_hz) {
                    return Err("damping: f1_hz must be below f2_hz".into());
                }
                newmark::Rayleigh::from_two_frequencies_hz(f1_hz, zeta1, f2_hz, zeta2)
                    .and_then(|r| r.validate())
                    .map_err(|e| format!("damping: {e}"))
            }
            DampingConfig::Modal { ratio: r } => ratio("ratio", r),
        }
    }
}

impl ReductionConfig {
    /// 1–2000 modes per level (the resource estimate bounds their cost).
    pub fn validate(&self) -> Check {
        count(
            "reduction.carrier_modes",
            self.carrier_modes as u64,
            1,
            2000,
        )?;
        count("reduction.ring_modes", self.ring_modes as u64, 1, 2000)?;
        count("reduction.system_modes", self.system_modes as u64, 1, 2000)
    }
}

impl ExcitationsConfig {
    /// Turbulence spectrum and ranges; platform amplitudes and frequencies;
    /// gravity in (0, 100] m/s².
    pub fn validate(&self) -> Check {
        let tu = &self.turbulence;
        if !["dryden", "von-karman", "kaimal"].contains(&tu.spectrum.as_str()) {
            return Err(format!(
                "excitations.turbulence.spectrum = \"{}\": expected \"dryden\", \"von-karman\" or \"kaimal\"",
                tu.spectrum
            ));
        }
        let k = |n: &str| format!("excitations.turbulence.{n}");
        if !(tu.intensity >= 0.0 && tu.intensity < 1.0) {
            return Err(format!(
                "{} = {} must lie in [0, 1)",
                k("intensity"),
                short(tu.intensity)
            ));
        }
        positive(&k("length_scale_m"), tu.length_scale_m, 1e5)?;
        positive(&k("f_min_hz"), tu.f_min_hz, 1e3)?;
        positive(&k("f_max_hz"), tu.f_max_hz, 1e3)?;
        if !(tu.f_max_hz > tu.f_min_hz) {
            return Err("excitations.turbulence: f_max_hz must exceed f_min_hz".into());
        }
        count(&k("harmonics"), tu.harmonics as u64, 2, 1_000_000)?;
        let p = &self.platform;
        let k = |n: &str| format!("excitations.platform.{n}");
        within(&k("pitch_deg"), p.pitch_deg, 0.0, 30.0)?;
        within(&k("surge_m"), p.surge_m, 0.0, 100.0)?;
        within(&k("heave_m"), p.heave_m, 0.0, 50.0)?;
        for (n, v) in [
            ("pitch_hz", p.pitch_hz),
            ("surge_hz", p.surge_hz),
            ("heave_hz", p.heave_hz),
        ] {
            positive(&k(n), v, 10.0)?;
        }
        if let Some(g) = &self.gravity {
            // up to 10 g: a shock load case, not a planet's gravity
            positive("excitations.gravity.g_m_s2", g.g_m_s2, 100.0)?;
        }
        Ok(())
    }
}

/// Smallest shaft outer diameter accepted (m): a beam's bending stiffness
/// falls as d⁴, so a thinner "shaft" in a drive train is a mechanism that
/// the reduction refuses later (found by the accepted-descriptions property
/// test: 1e-9 m passed the check and failed the reduction).
pub const MIN_SHAFT_DIAMETER_M: f64 = 1e-3;

/// Smallest and largest time step (s).
pub const DT_RANGE_S: (f64, f64) = (1e-8, 1e-2);
/// Longest simulated time (s); the resource estimate bounds it further.
pub const MAX_DURATION_S: f64 = 1e5;

impl SimulationConfig {
    /// Step and duration in range, transient shorter than the run.
    pub fn validate(&self) -> Check {
        within("simulation.dt_s", self.dt_s, DT_RANGE_S.0, DT_RANGE_S.1)?;
        positive("simulation.duration_s", self.duration_s, MAX_DURATION_S)?;
        within("simulation.skip_s", self.skip_s, 0.0, MAX_DURATION_S)?;
        if !(self.skip_s < self.duration_s) {
            return Err(format!(
                "simulation.skip_s = {} must be shorter than duration_s = {}",
                short(self.skip_s),
                short(self.duration_s)
            ));
        }
        if let Some(c) = self.modal_cutoff {
            positive(
                "simulation.modal_cutoff",
                c,
                crate::simulate::MAX_MODAL_CUTOFF,
            )?;
        }
        if let crate::config::IntegratorConfig::Hht(a) = self.integrator
            && !(-1.0 / 3.0..=0.0).contains(&a)
        {
            return Err(format!(
                "simulation.integrator: hht = {} must lie in [-1/3, 0]",
                short(a)
            ));
        }
        count(
            "simulation.output_every",
            self.output_every as u64,
            1,
            1_000_000,
        )
    }
}

impl CalibrationConfig {
    /// Every factor in [0.01, 100].
    pub fn validate(&self) -> Check {
        for (n, v) in self.as_pairs() {
            within(&format!("calibration.{n}"), v, 0.01, 100.0)?;
        }
        Ok(())
    }
}

/// Unique stage, shaft and bearing names; every station on its shaft
/// (rotor, generator, gears and rigid carriers at their stage plane, a
/// generated carrier's upwind bore); every bearing valid.
pub fn validate_stations(c: &ModelConfig) -> Check {
    count("number of [[stages]]", c.stages.len() as u64, 0, 20)?;
    count("number of [[shafts]]", c.shafts.len() as u64, 1, 100)?;
    unique("stages", c.stages.iter().map(|s| s.name.as_str()))?;
    unique("shafts", c.shafts.iter().map(|s| s.name.as_str()))?;
    unique("bearings", c.bearings.iter().map(|s| s.name.as_str()))?;
    for sh in &c.shafts {
        let mut at: Vec<(f64, &str)> = Vec::new();
        for m in &sh.carries {
            let Some(z) = station_z(c, m) else { continue };
            sh.contains(&format!("shafts.{}.carries: `{m}`", sh.name), z)?;
            let gear = !matches!(m.as_str(), "rotor" | "generator");
            if let Some((_, other)) = at.iter().find(|(z0, _)| gear && (z0 - z).abs() < 1e-9) {
                return Err(format!(
                    "shafts.{}: `{other}` and `{m}` sit at the same station z = {} m: two members on one node",
                    sh.name,
                    short(z)
                ));
            }
            if gear {
                at.push((z, m));
            }
        }
    }
    if c.bearings.is_empty() {
        return Err("bearings: no [[bearings]], the drive train would be free".into());
    }
    count("number of [[bearings]]", c.bearings.len() as u64, 1, 1000)?;
    for b in &c.bearings {
        b.validate(c)?;
    }
    Ok(())
}

fn unique<'a>(what: &str, names: impl Iterator<Item = &'a str>) -> Check {
    let mut seen = std::collections::HashSet::new();
    for n in names {
        if !seen.insert(n) {
            return Err(format!("{what}.{n}: the name `{n}` is used twice"));
        }
    }
    Ok(())
}

/// The axial station of a member on its shaft, where the description
/// alone fixes it (a user carrier mesh's bore is known only from the mesh).
fn station_z(c: &ModelConfig, member: &str) -> Option<f64> {
    match member {
        "rotor" => return Some(c.rotor.z_m),
        "generator" => return Some(c.generator.z_m),
        _ => {}
    }
    let (stage, m) = member.rsplit_once('.')?;
    let st = c.stages.iter().find(|s| s.name == stage)?;
    if m != "carrier" {
        return Some(st.z_m);
    }
    let cc = st.carrier.as_ref()?;
    match (&cc.generated, &cc.rigid) {
        (Some(g), _) => Some(st.z_m - 0.5 * g.separation_m),
        (None, Some(_)) => Some(st.z_m),
        _ => None,
    }
}
