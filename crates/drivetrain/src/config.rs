//! The model description: a TOML file read with serde, unknown keys refused.
//!
//! The built-in description of the paper's 1.5 MW drive train
//! ([`PAPER_1P5MW_TOML`], printed by `drivetrain config --print-default`) is
//! the reference for every key: each value the paper does not state is an
//! explicit, commented assumption there. [`ModelConfig::validate`] checks
//! the physics-level consistency (positive stiffnesses, stations on their
//! shafts, the planetary assembly condition, …) before anything is computed.
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::error::DrivetrainError;

/// The built-in description (Li et al. 2019 drive train), with comments.
pub const PAPER_1P5MW_TOML: &str = include_str!("../data/paper_1p5mw.toml");

/// A whole model description.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModelConfig {
    /// Turbine (paper Table 3).
    pub turbine: TurbineConfig,
    /// Gears (paper Table 1) and their placement.
    pub gears: GearsConfig,
    /// Shafts.
    pub shafts: ShaftsConfig,
    /// Bearings from shaft stations to ground.
    pub bearings: Vec<BearingConfig>,
    /// Planet bearings (pin to planet).
    pub planet_bearing: SpringConfig,
    /// Planet carrier (shell).
    pub carrier: CarrierConfig,
    /// Ring gear (shell).
    pub ring_gear: RingConfig,
    /// Rotor lumped at the rotor node.
    pub rotor: RotorConfig,
    /// Generator.
    pub generator: GeneratorConfig,
    /// Damping.
    pub damping: DampingConfig,
    /// Craig–Bampton settings.
    pub reduction: ReductionConfig,
    /// Excitation parameters.
    pub excitations: ExcitationsConfig,
    /// Simulation defaults.
    pub simulation: SimulationConfig,
    /// Calibration factors of unstated parameters.
    pub calibration: CalibrationConfig,
}

/// Turbine data (paper Table 3) and the mean wind.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TurbineConfig {
    /// Blade radius R (m).
    pub blade_radius_m: f64,
    /// Hub height H (m).
    pub hub_height_m: f64,
    /// Tower radius a (m).
    pub tower_radius_m: f64,
    /// Overhang x (m), rotor plane to tower axis.
    pub overhang_m: f64,
    /// Power-law shear exponent α (–).
    pub wind_shear_exponent: f64,
    /// Rated rotor speed (rpm).
    pub rated_rotor_speed_rpm: f64,
    /// Number of blades.
    pub blades: u32,
    /// Rated wind speed (m/s).
    pub rated_wind_speed_m_s: f64,
    /// Cut-in wind speed (m/s).
    pub cut_in_m_s: f64,
    /// Cut-out wind speed (m/s).
    pub cut_out_m_s: f64,
    /// Rated power (W).
    pub rated_power_w: f64,
    /// Mean free wind speed of simulations (m/s).
    pub mean_wind_m_s: f64,
}

/// Helix hand.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum HandConfig {
    /// Left hand.
    Left,
    /// Right hand.
    Right,
}

/// One gear.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GearConfig {
    /// Number of teeth.
    pub teeth: u32,
    /// Normal module (mm).
    pub module_mm: f64,
    /// Face width (mm).
    pub width_mm: f64,
    /// Helix angle (degrees).
    pub helix_deg: f64,
    /// Helix hand.
    pub hand: HandConfig,
    /// Mass (kg); not used for the ring (part of the ring shell).
    #[serde(default)]
    pub mass_kg: f64,
    /// Diametral moment of inertia (kg·m²).
    #[serde(default)]
    pub i_kgm2: f64,
    /// Polar moment of inertia (kg·m²).
    #[serde(default)]
    pub j_kgm2: f64,
}

/// The gear train.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GearsConfig {
    /// Number of planets (equally spaced, planet 1 on +x).
    pub planets: u32,
    /// Sun.
    pub sun: GearConfig,
    /// Planet (all identical).
    pub planet: GearConfig,
    /// Ring (internal).
    pub ring: GearConfig,
    /// Gear 1 (sun shaft).
    pub gear1: GearConfig,
    /// Gear 2.
    pub gear2: GearConfig,
    /// Gear 3 (gear-2 shaft).
    pub gear3: GearConfig,
    /// Gear 4 (generator shaft).
    pub gear4: GearConfig,
    /// Axial position of the gear 1–2 plane (m).
    pub gear1_axial_m: f64,
    /// Direction from gear 1 to gear 2 (degrees from +x about +z).
    pub direction_12_deg: f64,
    /// Axial position of the gear 3–4 plane (m).
    pub gear3_axial_m: f64,
    /// Direction from gear 3 to gear 4 (degrees from +x about +z).
    pub direction_34_deg: f64,
}

/// Isotropic material.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MaterialConfig {
    /// Young's modulus (Pa).
    pub young_pa: f64,
    /// Poisson's ratio (–).
    pub poisson: f64,
    /// Density (kg/m³).
    pub density_kg_m3: f64,
}

/// A shaft segment.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SegmentConfig {
    /// Outer diameter (m).
    pub outer_diameter_m: f64,
    /// Bore diameter (m), 0 for a solid shaft.
    #[serde(default)]
    pub inner_diameter_m: f64,
    /// Length (m).
    pub length_m: f64,
}

/// One shaft along z.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ShaftConfig {
    /// Axial start (m).
    pub start_z_m: f64,
    /// Consecutive segments.
    pub segments: Vec<SegmentConfig>,
}

impl ShaftConfig {
    /// Axial end (m).
    pub fn end_z_m(&self) -> f64 {
        self.start_z_m + self.segments.iter().map(|s| s.length_m).sum::<f64>()
    }
}

/// The four shafts.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ShaftsConfig {
    /// Longest beam element (m).
    pub max_element_m: f64,
    /// Shaft material.
    pub material: MaterialConfig,
    /// Main shaft (rotor node to carrier bore A).
    pub main: ShaftConfig,
    /// Sun shaft (sun and gear 1).
    pub sun: ShaftConfig,
    /// Intermediate shaft (gears 2 and 3).
    pub intermediate: ShaftConfig,
    /// High-speed shaft (gear 4 and generator).
    pub hss: ShaftConfig,
}

/// Which shaft a station is on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize, PartialOrd, Ord)]
#[serde(rename_all = "lowercase")]
pub enum ShaftName {
    /// Main shaft.
    Main,
    /// The carrier's downwind bore (BORE_B).
    Carrier,
    /// Sun shaft.
    Sun,
    /// Intermediate shaft.
    Intermediate,
    /// High-speed shaft.
    Hss,
}

impl ShaftName {
    /// Lower-case name.
    pub fn name(self) -> &'static str {
        match self {
            ShaftName::Main => "main",
            ShaftName::Carrier => "carrier",
            ShaftName::Sun => "sun",
            ShaftName::Intermediate => "intermediate",
            ShaftName::Hss => "hss",
        }
    }
}

/// A bearing from a shaft station to ground.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BearingConfig {
    /// Name (used in messages and outputs).
    pub name: String,
    /// Shaft.
    pub shaft: ShaftName,
    /// Axial station (m).
    pub z_m: f64,
    /// Diagonal stiffness `[kx, ky, kz, kθx, kθy, kθz]` (N/m, N·m/rad).
    pub stiffness: [f64; 6],
    /// Diagonal damping (N·s/m, N·m·s/rad).
    #[serde(default)]
    pub damping: [f64; 6],
    /// Optional full 6×6 stiffness (overrides `stiffness`), symmetric.
    #[serde(default)]
    pub stiffness_matrix: Option<[[f64; 6]; 6]>,
}

/// A diagonal spring-damper.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpringConfig {
    /// Diagonal stiffness `[kx, ky, kz, kθx, kθy, kθz]` (N/m, N·m/rad).
    pub stiffness: [f64; 6],
    /// Diagonal damping.
    #[serde(default)]
    pub damping: [f64; 6],
}

/// Generated carrier geometry.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CarrierGeometry {
    /// Bore radius (m).
    pub inner_radius_m: f64,
    /// Plate outer radius (m).
    pub outer_radius_m: f64,
    /// Pin hole radius (m).
    pub hole_radius_m: f64,
    /// Distance between the plates' mid-surfaces (m).
    pub separation_m: f64,
    /// Plate thickness (m).
    pub plate_thickness_m: f64,
    /// Web thickness (m).
    pub web_thickness_m: f64,
    /// Elements around (a multiple of the planet count).
    pub n_circ: usize,
    /// Elements across the plate width.
    pub n_radial: usize,
    /// Elements from a hole edge outwards.
    pub n_ring: usize,
    /// Elements along the web height.
    pub n_web: usize,
}

/// The planet carrier.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CarrierConfig {
    /// Generated geometry (exclusive with `mesh`).
    #[serde(default)]
    pub generated: Option<CarrierGeometry>,
    /// A user mesh (`.inp`, relative to the description file).
    #[serde(default)]
    pub mesh: Option<PathBuf>,
    /// Material of a generated carrier.
    pub material: MaterialConfig,
}

/// Generated ring geometry.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RingGeometry {
    /// Mid-surface radius (m).
    pub radius_m: f64,
    /// Rim thickness (m).
    pub thickness_m: f64,
    /// Elements around (a multiple of the planet count).
    pub n_circ: usize,
    /// Elements along the face width.
    pub n_axial: usize,
}

/// The ring gear.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RingConfig {
    /// Generated geometry (exclusive with `mesh`).
    #[serde(default)]
    pub generated: Option<RingGeometry>,
    /// A user mesh (`.inp`).
    #[serde(default)]
    pub mesh: Option<PathBuf>,
    /// Material of a generated ring.
    pub material: MaterialConfig,
    /// Rim nodes within this angle of a pitch node are tied to it (degrees).
    pub contact_half_angle_deg: f64,
}

/// Rotor lumped at the rotor node.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RotorConfig {
    /// Mass (kg).
    pub mass_kg: f64,
    /// Polar inertia (kg·m²).
    pub inertia_kgm2: f64,
}

/// Generator.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GeneratorConfig {
    /// Axial station on the high-speed shaft (m).
    pub z_m: f64,
    /// Generator rotor polar inertia (kg·m²).
    pub inertia_kgm2: f64,
    /// Torsional stiffness to ground (N·m/rad).
    pub torsional_stiffness_n_m_per_rad: f64,
    /// Torsional damping to ground (N·m·s/rad).
    pub torsional_damping_n_m_s_per_rad: f64,
}

/// Damping model.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "lowercase", deny_unknown_fields)]
pub enum DampingConfig {
    /// Rayleigh `C = aM + bK̄` from two frequencies and ratios.
    Rayleigh {
        /// First frequency (Hz).
        f1_hz: f64,
        /// Ratio at f1 (–).
        zeta1: f64,
        /// Second frequency (Hz).
        f2_hz: f64,
        /// Ratio at f2 (–).
        zeta2: f64,
    },
    /// One modal ratio for every mode.
    Modal {
        /// Ratio (–).
        ratio: f64,
    },
}

/// Craig–Bampton settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ReductionConfig {
    /// Fixed-interface modes of the carrier.
    pub carrier_modes: usize,
    /// Fixed-interface modes of the ring.
    pub ring_modes: usize,
    /// Fixed-interface modes of the assembled system.
    pub system_modes: usize,
}

/// Turbulence parameters.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TurbulenceConfig {
    /// "dryden", "von-karman" or "kaimal".
    pub spectrum: String,
    /// Turbulence intensity σ_u/V₀ (–).
    pub intensity: f64,
    /// Integral length scale (m).
    pub length_scale_m: f64,
    /// Lowest harmonic (Hz).
    pub f_min_hz: f64,
    /// Highest harmonic (Hz).
    pub f_max_hz: f64,
    /// Number of harmonics.
    pub harmonics: usize,
    /// Random seed of the phases.
    pub seed: u64,
}

/// Platform motion amplitudes and frequencies.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlatformConfig {
    /// Pitch amplitude (degrees).
    pub pitch_deg: f64,
    /// Pitch frequency (Hz).
    pub pitch_hz: f64,
    /// Surge amplitude (m).
    pub surge_m: f64,
    /// Surge frequency (Hz).
    pub surge_hz: f64,
    /// Heave amplitude (m).
    pub heave_m: f64,
    /// Heave frequency (Hz).
    pub heave_hz: f64,
}

/// Excitation parameters.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ExcitationsConfig {
    /// Wind turbulence.
    pub turbulence: TurbulenceConfig,
    /// Platform motions.
    pub platform: PlatformConfig,
}

/// Simulation defaults.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SimulationConfig {
    /// Time step (s).
    pub dt_s: f64,
    /// Duration (s).
    pub duration_s: f64,
    /// Start-up transient skipped in amplitudes (s).
    pub skip_s: f64,
    /// Output every n-th step.
    pub output_every: usize,
}

/// Calibration factors (1 = as written).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CalibrationConfig {
    /// Scale on every shaft diameter.
    pub shaft_diameter_scale: f64,
    /// Scale on the main-shaft and carrier bearings' stiffness.
    pub main_bearing_scale: f64,
    /// Scale on the gear-shaft bearings' stiffness.
    pub shaft_bearing_scale: f64,
    /// Scale on the planet bearings' stiffness.
    pub planet_bearing_scale: f64,
    /// Scale on the carrier plate and web thickness.
    pub carrier_thickness_scale: f64,
    /// Scale on the ring rim thickness.
    pub ring_thickness_scale: f64,
    /// Scale on the generator's torsional stiffness.
    pub generator_stiffness_scale: f64,
}

impl CalibrationConfig {
    /// The factors as `(name, value)` pairs, in declaration order.
    pub fn as_pairs(&self) -> [(&'static str, f64); 7] {
        [
            ("shaft_diameter_scale", self.shaft_diameter_scale),
            ("main_bearing_scale", self.main_bearing_scale),
            ("shaft_bearing_scale", self.shaft_bearing_scale),
            ("planet_bearing_scale", self.planet_bearing_scale),
            ("carrier_thickness_scale", self.carrier_thickness_scale),
            ("ring_thickness_scale", self.ring_thickness_scale),
            ("generator_stiffness_scale", self.generator_stiffness_scale),
        ]
    }

    /// Set factor `i` of [`CalibrationConfig::as_pairs`].
    pub fn set(&mut self, i: usize, v: f64) {
        match i {
            0 => self.shaft_diameter_scale = v,
            1 => self.main_bearing_scale = v,
            2 => self.shaft_bearing_scale = v,
            3 => self.planet_bearing_scale = v,
            4 => self.carrier_thickness_scale = v,
            5 => self.ring_thickness_scale = v,
            _ => self.generator_stiffness_scale = v,
        }
    }
}

/// A description together with the folder relative paths are resolved in.
#[derive(Debug, Clone, PartialEq)]
pub struct LoadedConfig {
    /// The description.
    pub model: ModelConfig,
    /// Where it came from (`<built-in>` or the file path).
    pub source: String,
    /// Folder for relative mesh paths.
    pub base_dir: PathBuf,
}

impl LoadedConfig {
    /// The built-in description.
    pub fn builtin() -> Result<Self, DrivetrainError> {
        let model = ModelConfig::parse(PAPER_1P5MW_TOML, "<built-in paper_1p5mw.toml>")?;
        Ok(LoadedConfig {
            model,
            source: "<built-in paper_1p5mw.toml>".into(),
            base_dir: PathBuf::from("."),
        })
    }

    /// Read a description file, or the built-in one for `None`.
    pub fn load(path: Option<&Path>) -> Result<Self, DrivetrainError> {
        let Some(path) = path else {
            return Self::builtin();
        };
        let text = std::fs::read_to_string(path).map_err(|e| {
            DrivetrainError::Config(format!("{}: cannot read: {e}", path.display()))
        })?;
        let source = path.display().to_string();
        let model = ModelConfig::parse(&text, &source)?;
        let base_dir = path
            .parent()
            .map(Path::to_path_buf)
            .unwrap_or_else(|| PathBuf::from("."));
        Ok(LoadedConfig {
            model,
            source,
            base_dir,
        })
    }

    /// Resolve a path of the description.
    pub fn resolve(&self, p: &Path) -> PathBuf {
        if p.is_absolute() {
            p.to_path_buf()
        } else {
            self.base_dir.join(p)
        }
    }
}

fn line_col(text: &str, offset: usize) -> (usize, usize) {
    let before = &text[..offset.min(text.len())];
    let line = before.matches('\n').count() + 1;
    let col = before.len() - before.rfind('\n').map_or(0, |i| i + 1) + 1;
    (line, col)
}

impl ModelConfig {
    /// Parse and validate TOML text; errors name `source:line:column`.
    pub fn parse(text: &str, source: &str) -> Result<Self, DrivetrainError> {
        let model: ModelConfig = toml::from_str(text).map_err(|e| {
            let at = e
                .span()
                .map(|s| {
                    let (l, c) = line_col(text, s.start);
                    format!(":{l}:{c}")
                })
                .unwrap_or_default();
            DrivetrainError::Config(format!("{source}{at}: {}", e.message()))
        })?;
        model
            .validate()
            .map_err(|m| DrivetrainError::Config(format!("{source}: {m}")))?;
        Ok(model)
    }

    /// Serialize back to TOML (without the comments of the built-in file).
    pub fn to_toml(&self) -> Result<String, DrivetrainError> {
        toml::to_string(self).map_err(|e| DrivetrainError::Config(e.to_string()))
    }

    /// Check the description; the message names the key.
    pub fn validate(&self) -> Result<(), String> {
        let pos = |name: &str, v: f64| -> Result<(), String> {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(format!("{name} must be finite and > 0, got {v}"))
            }
        };
        let nonneg = |name: &str, v: f64| -> Result<(), String> {
            if v.is_finite() && v >= 0.0 {
                Ok(())
            } else {
                Err(format!("{name} must be finite and ≥ 0, got {v}"))
            }
        };
        let t = &self.turbine;
        for (n, v) in [
            ("turbine.blade_radius_m", t.blade_radius_m),
            ("turbine.hub_height_m", t.hub_height_m),
            ("turbine.tower_radius_m", t.tower_radius_m),
            ("turbine.overhang_m", t.overhang_m),
            ("turbine.rated_rotor_speed_rpm", t.rated_rotor_speed_rpm),
            ("turbine.rated_wind_speed_m_s", t.rated_wind_speed_m_s),
            ("turbine.rated_power_w", t.rated_power_w),
            ("turbine.mean_wind_m_s", t.mean_wind_m_s),
        ] {
            pos(n, v)?;
        }
        if !(t.cut_in_m_s < t.cut_out_m_s) {
            return Err("turbine: cut_in_m_s must be below cut_out_m_s".into());
        }
        if !(t.mean_wind_m_s >= t.cut_in_m_s && t.mean_wind_m_s <= t.cut_out_m_s) {
            return Err(format!(
                "turbine.mean_wind_m_s = {} is outside the operating range {}–{} m/s",
                t.mean_wind_m_s, t.cut_in_m_s, t.cut_out_m_s
            ));
        }
        let g = &self.gears;
        if g.planets < 2 {
            return Err(format!("gears.planets must be ≥ 2, got {}", g.planets));
        }
        for (n, gc, has_mass) in [
            ("sun", &g.sun, true),
            ("planet", &g.planet, true),
            ("ring", &g.ring, false),
            ("gear1", &g.gear1, true),
            ("gear2", &g.gear2, true),
            ("gear3", &g.gear3, true),
            ("gear4", &g.gear4, true),
        ] {
            pos(&format!("gears.{n}.module_mm"), gc.module_mm)?;
            pos(&format!("gears.{n}.width_mm"), gc.width_mm)?;
            nonneg(&format!("gears.{n}.helix_deg"), gc.helix_deg)?;
            if gc.helix_deg >= 45.0 {
                return Err(format!("gears.{n}.helix_deg must be below 45°"));
            }
            if has_mass {
                pos(&format!("gears.{n}.mass_kg"), gc.mass_kg)?;
                pos(&format!("gears.{n}.i_kgm2"), gc.i_kgm2)?;
                pos(&format!("gears.{n}.j_kgm2"), gc.j_kgm2)?;
            }
        }
        let (zs, zp, zr, np) = (g.sun.teeth, g.planet.teeth, g.ring.teeth, g.planets);
        if zr != zs + 2 * zp {
            return Err(format!(
                "gears: the planetary stage is not coaxial: ring teeth {zr} ≠ sun {zs} + 2 × planet {zp}"
            ));
        }
        if (zs + zr) % np != 0 {
            return Err(format!(
                "gears: planetary assembly condition violated: (sun + ring teeth) = {} is not \
                 divisible by the {np} equally spaced planets",
                zs + zr
            ));
        }
        let sh = &self.shafts;
        pos("shafts.max_element_m", sh.max_element_m)?;
        material_ok("shafts.material", &sh.material)?;
        for (n, s) in [
            ("main", &sh.main),
            ("sun", &sh.sun),
            ("intermediate", &sh.intermediate),
            ("hss", &sh.hss),
        ] {
            if s.segments.is_empty() {
                return Err(format!("shafts.{n}: no segments"));
            }
            for (i, seg) in s.segments.iter().enumerate() {
                pos(
                    &format!("shafts.{n}.segments[{i}].outer_diameter_m"),
                    seg.outer_diameter_m,
                )?;
                pos(&format!("shafts.{n}.segments[{i}].length_m"), seg.length_m)?;
                nonneg(
                    &format!("shafts.{n}.segments[{i}].inner_diameter_m"),
                    seg.inner_diameter_m,
                )?;
                if seg.inner_diameter_m >= seg.outer_diameter_m {
                    return Err(format!(
                        "shafts.{n}.segments[{i}]: bore {} m ≥ outer diameter {} m",
                        seg.inner_diameter_m, seg.outer_diameter_m
                    ));
                }
            }
        }
        let on = |what: &str, s: &ShaftConfig, name: &str, z: f64| -> Result<(), String> {
            let tol = 1e-9;
            if z < s.start_z_m - tol || z > s.end_z_m() + tol {
                Err(format!(
                    "{what} at z = {z} m is outside shaft {name} ({} … {} m)",
                    s.start_z_m,
                    s.end_z_m()
                ))
            } else {
                Ok(())
            }
        };
        on("gears.gear1_axial_m", &sh.sun, "sun", g.gear1_axial_m)?;
        on(
            "gears.gear1_axial_m (gear 2)",
            &sh.intermediate,
            "intermediate",
            g.gear1_axial_m,
        )?;
        on(
            "gears.gear3_axial_m",
            &sh.intermediate,
            "intermediate",
            g.gear3_axial_m,
        )?;
        on(
            "gears.gear3_axial_m (gear 4)",
            &sh.hss,
            "hss",
            g.gear3_axial_m,
        )?;
        on("generator.z_m", &sh.hss, "hss", self.generator.z_m)?;
        if sh.sun.start_z_m.abs() > 1e-9 {
            return Err(format!(
                "shafts.sun.start_z_m must be 0 (the sun sits in the planetary plane z = 0), got {}",
                sh.sun.start_z_m
            ));
        }
        if self.bearings.is_empty() {
            return Err("no [[bearings]]: the drive train would be free".into());
        }
        let mut names = std::collections::HashSet::new();
        for (i, b) in self.bearings.iter().enumerate() {
            let what = format!("bearings[{i}] ({})", b.name);
            if !names.insert(b.name.clone()) {
                return Err(format!("{what}: duplicate bearing name"));
            }
            spring_ok(&what, &b.stiffness, &b.damping)?;
            if let Some(k) = &b.stiffness_matrix {
                for r in 0..6 {
                    for c in 0..6 {
                        if !k[r][c].is_finite()
                            || (k[r][c] - k[c][r]).abs() > 1e-9 * k[r][c].abs().max(1.0)
                        {
                            return Err(format!(
                                "{what}: stiffness_matrix is not symmetric and finite"
                            ));
                        }
                    }
                    if k[r][r] < 0.0 {
                        return Err(format!("{what}: stiffness_matrix has a negative diagonal"));
                    }
                }
            }
            match b.shaft {
                ShaftName::Main => on(&what, &sh.main, "main", b.z_m)?,
                ShaftName::Sun => on(&what, &sh.sun, "sun", b.z_m)?,
                ShaftName::Intermediate => on(&what, &sh.intermediate, "intermediate", b.z_m)?,
                ShaftName::Hss => on(&what, &sh.hss, "hss", b.z_m)?,
                ShaftName::Carrier => {}
            }
        }
        spring_ok(
            "planet_bearing",
            &self.planet_bearing.stiffness,
            &self.planet_bearing.damping,
        )?;
        match (&self.carrier.generated, &self.carrier.mesh) {
            (Some(c), None) => {
                for (n, v) in [
                    ("inner_radius_m", c.inner_radius_m),
                    ("outer_radius_m", c.outer_radius_m),
                    ("hole_radius_m", c.hole_radius_m),
                    ("separation_m", c.separation_m),
                    ("plate_thickness_m", c.plate_thickness_m),
                    ("web_thickness_m", c.web_thickness_m),
                ] {
                    pos(&format!("carrier.generated.{n}"), v)?;
                }
                if c.n_circ % g.planets as usize != 0 {
                    return Err(format!(
                        "carrier.generated.n_circ = {} must be a multiple of the {} planets",
                        c.n_circ, g.planets
                    ));
                }
                if c.separation_m <= g.planet.width_mm * 1e-3 {
                    return Err(format!(
                        "carrier.generated.separation_m = {} m leaves no room for the {} mm planet face",
                        c.separation_m, g.planet.width_mm
                    ));
                }
            }
            (None, Some(_)) => {}
            _ => return Err("[carrier]: give exactly one of `generated` and `mesh`".into()),
        }
        material_ok("carrier.material", &self.carrier.material)?;
        match (&self.ring_gear.generated, &self.ring_gear.mesh) {
            (Some(r), None) => {
                pos("ring_gear.generated.radius_m", r.radius_m)?;
                pos("ring_gear.generated.thickness_m", r.thickness_m)?;
                if r.n_circ % g.planets as usize != 0 {
                    return Err(format!(
                        "ring_gear.generated.n_circ = {} must be a multiple of the {} planets",
                        r.n_circ, g.planets
                    ));
                }
            }
            (None, Some(_)) => {}
            _ => return Err("[ring_gear]: give exactly one of `generated` and `mesh`".into()),
        }
        material_ok("ring_gear.material", &self.ring_gear.material)?;
        pos(
            "ring_gear.contact_half_angle_deg",
            self.ring_gear.contact_half_angle_deg,
        )?;
        if self.ring_gear.contact_half_angle_deg * 2.0 >= 360.0 / g.planets as f64 {
            return Err("ring_gear.contact_half_angle_deg: the contact windows of neighbouring planets overlap".into());
        }
        nonneg("rotor.mass_kg", self.rotor.mass_kg)?;
        nonneg("rotor.inertia_kgm2", self.rotor.inertia_kgm2)?;
        nonneg("generator.inertia_kgm2", self.generator.inertia_kgm2)?;
        pos(
            "generator.torsional_stiffness_n_m_per_rad",
            self.generator.torsional_stiffness_n_m_per_rad,
        )?;
        nonneg(
            "generator.torsional_damping_n_m_s_per_rad",
            self.generator.torsional_damping_n_m_s_per_rad,
        )?;
        match &self.damping {
            DampingConfig::Rayleigh {
                f1_hz,
                zeta1,
                f2_hz,
                zeta2,
            } => {
                pos("damping.f1_hz", *f1_hz)?;
                pos("damping.f2_hz", *f2_hz)?;
                nonneg("damping.zeta1", *zeta1)?;
                nonneg("damping.zeta2", *zeta2)?;
                if !(f1_hz < f2_hz) {
                    return Err("damping: f1_hz must be below f2_hz".into());
                }
            }
            DampingConfig::Modal { ratio } => nonneg("damping.ratio", *ratio)?,
        }
        let r = &self.reduction;
        if r.system_modes == 0 {
            return Err("reduction.system_modes must be ≥ 1".into());
        }
        let tu = &self.excitations.turbulence;
        if !["dryden", "von-karman", "kaimal"].contains(&tu.spectrum.as_str()) {
            return Err(format!(
                "excitations.turbulence.spectrum = \"{}\": expected \"dryden\", \"von-karman\" or \"kaimal\"",
                tu.spectrum
            ));
        }
        nonneg("excitations.turbulence.intensity", tu.intensity)?;
        pos("excitations.turbulence.length_scale_m", tu.length_scale_m)?;
        pos("excitations.turbulence.f_min_hz", tu.f_min_hz)?;
        if !(tu.f_max_hz > tu.f_min_hz) {
            return Err("excitations.turbulence: f_max_hz must exceed f_min_hz".into());
        }
        if tu.harmonics == 0 {
            return Err("excitations.turbulence.harmonics must be ≥ 1".into());
        }
        let p = &self.excitations.platform;
        for (n, v) in [
            ("pitch_deg", p.pitch_deg),
            ("surge_m", p.surge_m),
            ("heave_m", p.heave_m),
        ] {
            nonneg(&format!("excitations.platform.{n}"), v)?;
        }
        for (n, v) in [
            ("pitch_hz", p.pitch_hz),
            ("surge_hz", p.surge_hz),
            ("heave_hz", p.heave_hz),
        ] {
            pos(&format!("excitations.platform.{n}"), v)?;
        }
        let s = &self.simulation;
        pos("simulation.dt_s", s.dt_s)?;
        pos("simulation.duration_s", s.duration_s)?;
        nonneg("simulation.skip_s", s.skip_s)?;
        if s.output_every == 0 {
            return Err("simulation.output_every must be ≥ 1".into());
        }
        for (n, v) in self.calibration.as_pairs() {
            pos(&format!("calibration.{n}"), v)?;
        }
        Ok(())
    }
}

fn material_ok(what: &str, m: &MaterialConfig) -> Result<(), String> {
    if !(m.young_pa > 0.0 && m.young_pa.is_finite()) {
        return Err(format!("{what}.young_pa must be > 0"));
    }
    if !(m.poisson > -1.0 && m.poisson < 0.5) {
        return Err(format!("{what}.poisson must lie in (−1, 0.5)"));
    }
    if !(m.density_kg_m3 > 0.0 && m.density_kg_m3.is_finite()) {
        return Err(format!("{what}.density_kg_m3 must be > 0"));
    }
    Ok(())
}

fn spring_ok(what: &str, k: &[f64; 6], c: &[f64; 6]) -> Result<(), String> {
    for (i, v) in k.iter().enumerate() {
        if !(v.is_finite() && *v >= 0.0) {
            return Err(format!(
                "{what}: stiffness[{i}] = {v} must be finite and ≥ 0 (a negative stiffness makes the model unstable)"
            ));
        }
    }
    for (i, v) in c.iter().enumerate() {
        if !(v.is_finite() && *v >= 0.0) {
            return Err(format!("{what}: damping[{i}] = {v} must be finite and ≥ 0"));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn builtin_parses_and_validates() {
        let c = LoadedConfig::builtin().unwrap();
        assert_eq!(c.model.gears.planets, 3);
        assert_eq!(c.model.gears.ring.teeth, 123);
    }

    #[test]
    fn unknown_key_is_refused_with_its_line() {
        let text = PAPER_1P5MW_TOML.replace("blades = 3", "blades = 3\nbladez = 4");
        let e = ModelConfig::parse(&text, "x.toml").unwrap_err().to_string();
        let line = text.lines().position(|l| l.starts_with("bladez")).unwrap() + 1;
        assert!(e.contains(&format!("x.toml:{line}:")), "{e}");
        assert!(e.contains("bladez"), "{e}");
    }

    #[test]
    fn negative_stiffness_is_refused() {
        let text = PAPER_1P5MW_TOML.replacen("stiffness = [5.0e9,", "stiffness = [-5.0e9,", 1);
        let e = ModelConfig::parse(&text, "x.toml").unwrap_err().to_string();
        assert!(
            e.contains("main-front") && e.contains("stiffness[0]"),
            "{e}"
        );
    }

    #[test]
    fn assembly_condition_is_checked() {
        let text = PAPER_1P5MW_TOML.replace("planets = 3 ", "planets = 4 ");
        let e = ModelConfig::parse(&text, "x.toml").unwrap_err().to_string();
        assert!(e.contains("assembly condition"), "{e}");
    }

    #[test]
    fn round_trip_through_toml() {
        let c = LoadedConfig::builtin().unwrap().model;
        let s = c.to_toml().unwrap();
        let d = ModelConfig::parse(&s, "rt").unwrap();
        assert_eq!(c, d);
    }
}
