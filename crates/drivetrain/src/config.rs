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
    /// Gear stages, from the rotor to the generator.
    pub stages: Vec<StageConfig>,
    /// Beam discretisation and default shaft material.
    pub shaft_defaults: ShaftDefaults,
    /// Shafts and the members they carry.
    pub shafts: Vec<ShaftConfig>,
    /// Bearings from shaft stations to ground.
    pub bearings: Vec<BearingConfig>,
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
    /// Alternative output names of nodes (`gear4 = "stage3.pinion"`).
    #[serde(default, skip_serializing_if = "std::collections::BTreeMap::is_empty")]
    pub aliases: AliasesConfig,
    /// Gear rating settings of the fatigue outputs (ISO 6336); default
    /// case-carburized gears with every load factor 1.
    #[serde(default, skip_serializing_if = "FatigueConfig::is_default")]
    pub fatigue: FatigueConfig,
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
    /// The torque model every wind disturbance (turbulence, the platform's
    /// relative wind, heave through the shear profile, shear, shadow) acts
    /// through (docs/theory/wind-loads.md §7): `power-curve` (default, the
    /// fixed-speed rotor's quasi-steady torque `P(v)/ω`), `eq17` (the paper's
    /// Eq. 17 for every disturbance, `T₀ (v/V₀)²` about the run's mean wind)
    /// or `paper` (the paper's mix: the power curve, with Eq. 17's gain
    /// `2T/V` for shear and shadow only).
    #[serde(default)]
    pub torque_model: TorqueModelConfig,
}

/// The torque model of the wind disturbances.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum TorqueModelConfig {
    /// The power curve for every disturbance.
    #[default]
    PowerCurve,
    /// Eq. 17 (`T₀ (v/V₀)²`) for every disturbance.
    Eq17,
    /// The paper's mix: the power curve, Eq. 17's gain for shear and shadow.
    Paper,
}

impl TorqueModelConfig {
    /// Every model, in the order the docs list them.
    pub const ALL: [TorqueModelConfig; 3] = [
        TorqueModelConfig::PowerCurve,
        TorqueModelConfig::Eq17,
        TorqueModelConfig::Paper,
    ];

    /// The description's name (`power-curve`, `eq17`, `paper`).
    pub fn name(self) -> &'static str {
        match self {
            TorqueModelConfig::PowerCurve => "power-curve",
            TorqueModelConfig::Eq17 => "eq17",
            TorqueModelConfig::Paper => "paper",
        }
    }

    /// What the model does, in a few words (for reports).
    pub fn summary(self) -> &'static str {
        match self {
            TorqueModelConfig::PowerCurve => {
                "the fixed-speed rotor's power curve for every wind disturbance"
            }
            TorqueModelConfig::Eq17 => "Eq. 17 (T₀ (v/V₀)²) for every wind disturbance",
            TorqueModelConfig::Paper => {
                "the paper's mix: the power curve for turbulence and the platform's relative wind, Eq. 17's gain 2T₀/V for shear and shadow"
            }
        }
    }

    /// The wind-loads model for a run at the mean wind `mean_wind_m_s` (m/s).
    pub fn model(self, mean_wind_m_s: f64) -> wind_loads::TorqueModel {
        match self {
            TorqueModelConfig::PowerCurve => wind_loads::TorqueModel::PowerCurve,
            TorqueModelConfig::Eq17 => wind_loads::TorqueModel::Eq17 { mean_wind_m_s },
            TorqueModelConfig::Paper => wind_loads::TorqueModel::Paper,
        }
    }
}

/// Helix hand of the first gear of a stage (sun or wheel); the others follow.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum HandConfig {
    /// Left hand.
    Left,
    /// Right hand.
    Right,
    /// Spur gears (helix angle 0). Default.
    #[default]
    Spur,
}

/// Tooth and body data of one gear.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GearConfig {
    /// Number of teeth.
    pub teeth: u32,
    /// Profile-shift coefficient `x` (–), ISO 21771 sign (default 0).
    #[serde(default)]
    pub profile_shift: f64,
    /// Face width (mm).
    pub width_mm: f64,
    /// Mass (kg); not used for a ring (part of its shell or rigid body).
    #[serde(default)]
    pub mass_kg: f64,
    /// Diametral moment of inertia (kg·m²).
    #[serde(default)]
    pub i_kgm2: f64,
    /// Polar moment of inertia (kg·m²).
    #[serde(default)]
    pub j_kgm2: f64,
}

/// Kind of a stage.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum StageKind {
    /// Sun, planets on a carrier, ring; one member held.
    Planetary,
    /// Wheel and pinion on fixed axes.
    Parallel,
}

/// The held (fixed) member of a planetary stage.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum HeldConfig {
    /// Ring held (a simple planetary stage). Default.
    #[default]
    Ring,
    /// Carrier held (a star stage).
    Carrier,
    /// Sun held.
    Sun,
}

/// Rigid-body data of a carrier or ring (at the stage centre).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RigidConfig {
    /// Mass (kg).
    pub mass_kg: f64,
    /// Diametral moment of inertia (kg·m²).
    pub i_kgm2: f64,
    /// Polar moment of inertia (kg·m²).
    pub j_kgm2: f64,
}

/// One gear stage (`[[stages]]`). Planetary stages use `planets`,
/// `planet_angles_deg`, `held`, `sun`, `planet`, `ring`, `carrier`,
/// `ring_gear` and `planet_bearing`; parallel stages `wheel`, `pinion` and
/// `placement_deg`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StageConfig {
    /// Name (`stage1`, …); members are `<name>.sun`, `<name>.carrier`,
    /// `<name>.ring`, `<name>.wheel`, `<name>.pinion`.
    pub name: String,
    /// `planetary` or `parallel`.
    pub kind: StageKind,
    /// Normal module (mm).
    pub normal_module_mm: f64,
    /// Normal pressure angle (degrees), default 20.
    #[serde(default = "default_pressure_angle")]
    pub pressure_angle_deg: f64,
    /// Reference helix angle (degrees), default 0 (spur).
    #[serde(default)]
    pub helix_deg: f64,
    /// Hand of the sun or wheel; `spur` (default) for helix 0.
    #[serde(default)]
    pub hand: HandConfig,
    /// Axial position of the stage's mid-plane (m).
    pub z_m: f64,
    /// Operating centre distance (mm); default: the zero-backlash distance
    /// of the (sun–planet or wheel–pinion) profile shifts.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub centre_distance_mm: Option<f64>,
    /// Number of planets (planetary).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub planets: Option<u32>,
    /// Planet angles (degrees about +z from +x); default equal spacing.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub planet_angles_deg: Option<Vec<f64>>,
    /// Held member (planetary), default `ring`.
    #[serde(default)]
    pub held: HeldConfig,
    /// Sun (planetary).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sun: Option<GearConfig>,
    /// Planet, all identical (planetary).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub planet: Option<GearConfig>,
    /// Ring, internal teeth (planetary).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ring: Option<GearConfig>,
    /// Carrier body (planetary).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub carrier: Option<CarrierConfig>,
    /// Ring body (planetary).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ring_gear: Option<RingConfig>,
    /// Planet bearings, pin to planet (planetary), in each planet's frame:
    /// x radial (outwards), y tangential, z axial.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub planet_bearing: Option<SpringConfig>,
    /// Wheel, the larger gear (parallel).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub wheel: Option<GearConfig>,
    /// Pinion (parallel).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pinion: Option<GearConfig>,
    /// Direction of the pinion centre seen from the wheel centre (degrees
    /// about +z from +x; parallel).
    #[serde(default)]
    pub placement_deg: f64,
    /// Springs along the face width of every mesh of the stage
    /// (docs/theory/gear-mesh.md §14): 1 (default) is one spring at
    /// mid-face, as in the paper; N ≥ 2 adds the tilting stiffness
    /// `k b²/12` of the distributed contact, gives each slice a force
    /// channel and the mesh its face load factor `K_Hβ`, and lets a
    /// one-sided contact open slice by slice. At most 64.
    #[serde(default = "one_slice", skip_serializing_if = "is_one_slice")]
    pub face_slices: u32,
}

fn default_pressure_angle() -> f64 {
    20.0
}

fn one_slice() -> u32 {
    1
}

fn is_one_slice(n: &u32) -> bool {
    *n == 1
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

impl MaterialConfig {
    /// Structural steel: 210 GPa, 0.3, 7850 kg/m³.
    pub fn steel() -> Self {
        MaterialConfig {
            young_pa: 2.1e11,
            poisson: 0.3,
            density_kg_m3: 7850.0,
        }
    }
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

/// One shaft along z (`[[shafts]]`): Timoshenko beams on the axis of the
/// members it carries.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ShaftConfig {
    /// Name (bearings name it in `at`).
    pub name: String,
    /// Members it carries: `rotor`, `generator`, `<stage>.sun`,
    /// `<stage>.carrier`, `<stage>.ring`, `<stage>.wheel`, `<stage>.pinion`.
    pub carries: Vec<String>,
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

/// Beam discretisation and the default shaft material.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ShaftDefaults {
    /// Longest beam element (m).
    pub max_element_m: f64,
    /// Shaft material.
    pub material: MaterialConfig,
}

/// Which calibration factor scales a bearing's stiffness.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum BearingGroup {
    /// `calibration.main_bearing_scale`.
    MainBearing,
    /// `calibration.shaft_bearing_scale`. Default.
    #[default]
    ShaftBearing,
}

/// A bearing from a shaft station (or a carrier's bore) to ground.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BearingConfig {
    /// Name (used in messages and outputs).
    pub name: String,
    /// A shaft name, or `<stage>.carrier` (a shell carrier's downwind bore
    /// `BORE_B`, a rigid carrier's centre).
    pub at: String,
    /// Axial station on the shaft (m); not used on a carrier.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub z_m: Option<f64>,
    /// Diagonal stiffness `[kx, ky, kz, kθx, kθy, kθz]` (N/m, N·m/rad).
    pub stiffness: [f64; 6],
    /// Diagonal damping (N·s/m, N·m·s/rad).
    #[serde(default)]
    pub damping: [f64; 6],
    /// Optional full 6×6 stiffness (overrides `stiffness`), symmetric.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stiffness_matrix: Option<[[f64; 6]; 6]>,
    /// Calibration factor of its stiffness (default `shaft_bearing`).
    #[serde(default)]
    pub calibration: BearingGroup,
    /// Catalogue rating for the ISO 281 life (none: no life is computed).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rating: Option<BearingRatingConfig>,
}

/// Rolling element type of a rated bearing.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum RollingElementConfig {
    /// Ball bearing (life exponent 3).
    Ball,
    /// Roller bearing (life exponent 10/3).
    Roller,
}

/// A bearing's catalogue data for ISO 281 (docs/theory/fatigue.md §5).
/// The radial force is the resultant of the bearing force's x and y
/// components, the axial force its z component.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BearingRatingConfig {
    /// `ball` or `roller`.
    pub element: RollingElementConfig,
    /// Basic dynamic load rating C (kN).
    pub c_kn: f64,
    /// Limit e of `F_a/F_r` between the two `(X, Y)` pairs (–); default:
    /// none (the bearing is rated for radial load only, `P = F_r`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub e: Option<f64>,
    /// `(X, Y)` for `F_a/F_r ≤ e` (–), default `[1, 0]`.
    #[serde(default = "default_xy_low")]
    pub xy_low: [f64; 2],
    /// `(X, Y)` for `F_a/F_r > e` (–), default `[1, 0]`.
    #[serde(default = "default_xy_low")]
    pub xy_high: [f64; 2],
}

fn default_xy_low() -> [f64; 2] {
    [1.0, 0.0]
}

/// Gear rating settings (ISO 6336-1/-2/-3/-6; docs/theory/fatigue.md §4)
/// used for every mesh. The load factors default to 1 because the
/// simulated mesh force already holds the dynamic and load-sharing effects
/// the factors stand for (K_A, K_v, K_γ); K_Hβ stays 1 until meshes carry
/// a face load distribution.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FatigueConfig {
    /// Allowable contact stress number σ_Hlim (N/mm²), default 1500
    /// (case-carburized, ISO 6336-5 quality MQ).
    pub sigma_h_lim_mpa: f64,
    /// Nominal bending stress number σ_Flim (N/mm²), default 500
    /// (case-carburized, MQ; σ_FE = 1000 N/mm²).
    pub sigma_f_lim_mpa: f64,
    /// Application factor K_A (–).
    pub application_factor: f64,
    /// Dynamic factor K_v (–).
    pub dynamic_factor: f64,
    /// Face load factors K_Hβ = K_Fβ (–).
    pub face_load_factor: f64,
    /// Transverse load factors K_Hα = K_Fα (–).
    pub transverse_load_factor: f64,
    /// Tooth form factor Y_F of every gear, ISO 6336-3 method B (–),
    /// default 1.5 (docs/theory/fatigue.md §6).
    pub form_factor: f64,
    /// Stress correction factor Y_S of every gear, method B (–), default 2.1.
    pub stress_correction_factor: f64,
    /// Load levels of the load duration and revolution tables.
    pub load_bins: usize,
}

impl Default for FatigueConfig {
    fn default() -> Self {
        FatigueConfig {
            sigma_h_lim_mpa: 1500.0,
            sigma_f_lim_mpa: 500.0,
            application_factor: 1.0,
            dynamic_factor: 1.0,
            face_load_factor: 1.0,
            transverse_load_factor: 1.0,
            form_factor: 1.5,
            stress_correction_factor: 2.1,
            load_bins: 50,
        }
    }
}

impl FatigueConfig {
    /// Whether every setting is the default (then it is not serialized,
    /// so descriptions without `[fatigue]` keep their fingerprints).
    pub fn is_default(&self) -> bool {
        *self == FatigueConfig::default()
    }
}

/// A diagonal spring-damper (the planet bearing, in the planet's frame).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpringConfig {
    /// Diagonal stiffness `[kx, ky, kz, kθx, kθy, kθz]` (N/m, N·m/rad).
    pub stiffness: [f64; 6],
    /// Diagonal damping.
    #[serde(default)]
    pub damping: [f64; 6],
    /// Catalogue rating for the ISO 281 life of every planet's bearing
    /// (none: no life is computed); it turns at the planet's speed relative
    /// to the carrier.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rating: Option<BearingRatingConfig>,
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
    /// Posts instead of the radial webs (docs/theory/shells.md §9): walls
    /// facing radially that carry the torque in their plane; absent: flat
    /// radial webs of `web_thickness_m`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub posts: Option<PostsConfig>,
}

/// Carrier posts (`carrier.generated.posts`), one between each pair of
/// adjacent pin holes.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PostsConfig {
    /// Radius of the posts' mid-surface (m).
    pub mid_radius_m: f64,
    /// Radial depth of a post (m): the wall's shell thickness.
    pub depth_m: f64,
    /// Half the angle a post spans about the bisector of two holes (degrees).
    pub half_angle_deg: f64,
    /// Elements across a post's width (default 2).
    #[serde(default = "two")]
    pub n_width: usize,
    /// `rigid-footprint` (default: the plate under a post is rigid, as under
    /// a solid post; 8.7 % stiffer in torsion than a CalculiX solid of the
    /// 1.5 MW carrier) or `line` (the wall joined along one line, 25 % too
    /// soft).
    #[serde(default)]
    pub joint: PostJointConfig,
}

/// How a post is joined to the plates.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum PostJointConfig {
    /// The plate under the post is rigid.
    #[default]
    RigidFootprint,
    /// The wall's end lines merge with the plate; nothing else.
    Line,
}

fn two() -> usize {
    2
}

/// A shell section of a user mesh: the elements of an element set (an
/// `*ELSET` of an `.inp` file, a physical surface of a Gmsh `.msh` file)
/// get this thickness and the component's material.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ShellSectionConfig {
    /// The element set.
    pub set: String,
    /// Shell thickness (m).
    pub thickness_m: f64,
}

/// Refuse `shell_sections` of a component that has no user mesh (they
/// would be ignored).
fn only_with_mesh(
    what: &str,
    sections: &[ShellSectionConfig],
    mesh: &Option<PathBuf>,
) -> Result<(), DrivetrainError> {
    if !sections.is_empty() && mesh.is_none() {
        return Err(DrivetrainError::Config(format!(
            "{what}.shell_sections: only for a user mesh (`mesh = \"file\"`)"
        )));
    }
    Ok(())
}

/// A planet carrier: generated shells, a user mesh or a rigid body (exactly one).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CarrierConfig {
    /// Generated shell geometry.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub generated: Option<CarrierGeometry>,
    /// A user shell mesh (`.inp` or `.msh`, relative to the description
    /// file) with node sets `BORE_A`, `BORE_B`, `PIN1..n`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mesh: Option<PathBuf>,
    /// Shell sections of the user mesh, of `material`; given, they replace
    /// the file's shell sections (a Gmsh `.msh` file has none, so it needs
    /// them).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub shell_sections: Vec<ShellSectionConfig>,
    /// A rigid carrier at the stage centre; the pins are rigidly tied to it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rigid: Option<RigidConfig>,
    /// Material of the shells (default steel).
    #[serde(default = "MaterialConfig::steel")]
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

/// A ring gear body: generated shells, a user mesh or a rigid body (exactly one).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RingConfig {
    /// Generated cylindrical shell (clamped at its upwind edge when held).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub generated: Option<RingGeometry>,
    /// A user shell mesh with the node set `FIXED` (clamped).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mesh: Option<PathBuf>,
    /// Shell sections of the user mesh, as for the carrier.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub shell_sections: Vec<ShellSectionConfig>,
    /// A rigid ring at the stage centre (held: fixed; else on its shaft).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rigid: Option<RigidConfig>,
    /// Material of the shells (default steel).
    #[serde(default = "MaterialConfig::steel")]
    pub material: MaterialConfig,
    /// Rim nodes within this angle of a pitch node are tied to it (degrees).
    #[serde(default = "default_contact_half_angle")]
    pub contact_half_angle_deg: f64,
}

fn default_contact_half_angle() -> f64 {
    8.0
}

/// Rotor lumped at the rotor node.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RotorConfig {
    /// Axial station of the rotor node on its shaft (m).
    pub z_m: f64,
    /// Mass (kg).
    pub mass_kg: f64,
    /// Polar inertia (kg·m²).
    pub inertia_kgm2: f64,
}

/// The torsional boundary condition of the drive train.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum TorsionBoundary {
    /// A torsional spring (and damper) from the generator node to ground:
    /// the electromagnetic stiffness of a fixed-speed generator. Default.
    #[default]
    Spring,
    /// The generator node's rotation held (an ideal speed controller).
    Locked,
    /// No torsional support: applied torques only (a rigid-body mode at 0 Hz).
    /// A time run holds the rotor's mean torque by the generator's constant
    /// counter-torque.
    Free,
    /// A fixed-speed induction generator: the slip-torque characteristic
    /// `T = T_r + c (Ω − Ω_s)` about the operating point, i.e. the constant
    /// counter-torque `T_r` of the rotor's mean torque and a torsional
    /// damper `c = torsional_damping_n_m_s_per_rad` (the slope of the
    /// torque–speed curve, `T_r / (s_r Ω_s)` for rated slip `s_r`) to
    /// ground; no synchronizing stiffness (docs/theory/drivetrain.md §13).
    Slip,
}

/// Generator.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GeneratorConfig {
    /// Axial station on its shaft (m).
    pub z_m: f64,
    /// Generator rotor polar inertia (kg·m²).
    pub inertia_kgm2: f64,
    /// Torsional boundary condition (default `spring`).
    #[serde(default)]
    pub boundary: TorsionBoundary,
    /// Torsional stiffness to ground (N·m/rad), for `boundary = "spring"`.
    pub torsional_stiffness_n_m_per_rad: f64,
    /// Torsional damping to ground (N·m·s/rad); for `boundary = "slip"`
    /// the slope of the slip-torque characteristic (> 0).
    pub torsional_damping_n_m_s_per_rad: f64,
}

/// Output names: `alias = "canonical node name"` (e.g. `gear4 =
/// "stage3.pinion"`); an aliased node's channels carry the alias.
pub type AliasesConfig = std::collections::BTreeMap<String, String>;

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
    /// Gravity as a static load and, under platform rotation, a base load
    /// (`[excitations.gravity]`, docs/theory/platform.md §3); absent: no
    /// gravity, as in the paper.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gravity: Option<GravityConfig>,
}

/// Gravity (`[excitations.gravity]`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GravityConfig {
    /// Gravitational acceleration (m/s²), default 9.80665.
    #[serde(default = "standard_gravity")]
    pub g_m_s2: f64,
    /// Include the static weight (default `true`); `false` keeps only its
    /// change of direction under platform rotation.
    #[serde(default = "yes")]
    pub include_static: bool,
}

fn standard_gravity() -> f64 {
    9.80665
}

fn yes() -> bool {
    true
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
    /// Modal truncation of reduced-model runs: the system modes below this
    /// multiple of the run's highest mesh frequency are kept, with
    /// static-correction modes for the dropped ones (dimensionless; absent:
    /// every mode is kept).
    #[serde(default)]
    pub modal_cutoff: Option<f64>,
    /// Time-integration scheme (docs/theory/time-integration.md §1–2):
    /// `"average-acceleration"` (default: Newmark γ = ½, β = ¼, no numerical
    /// dissipation) or `{ hht = α }` (HHT-α, α ∈ [−1/3, 0], dissipating
    /// modes with ω Δt ≫ 1).
    #[serde(default, skip_serializing_if = "IntegratorConfig::is_default")]
    pub integrator: IntegratorConfig,
}

/// Time-integration scheme of the simulations.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum IntegratorConfig {
    /// Newmark average acceleration (trapezoidal rule).
    #[default]
    AverageAcceleration,
    /// HHT-α with this α (dimensionless, in [−1/3, 0]).
    Hht(f64),
}

impl IntegratorConfig {
    /// Whether this is the default scheme (average acceleration).
    pub fn is_default(&self) -> bool {
        *self == IntegratorConfig::AverageAcceleration
    }

    /// The newmark crate's scheme.
    pub fn scheme(self) -> newmark::Scheme {
        match self {
            IntegratorConfig::AverageAcceleration => newmark::Scheme::AverageAcceleration,
            IntegratorConfig::Hht(alpha) => newmark::Scheme::Hht { alpha },
        }
    }

    /// A short label (`newmark`, `hht-0.05`).
    pub fn label(self) -> String {
        match self {
            IntegratorConfig::AverageAcceleration => "newmark".into(),
            IntegratorConfig::Hht(a) => format!("hht{a}"),
        }
    }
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
    /// Where it came from (`<built-in NAME>` or the file path).
    pub source: String,
    /// Folder for relative mesh paths.
    pub base_dir: PathBuf,
}

/// The built-in descriptions: name, file name, one-line summary, text.
pub const BUILTINS: [(&str, &str, &str, &str); 3] = [
    (
        "li2019-1p5mw",
        "paper_1p5mw.toml",
        "1.5 MW floating-turbine drive train of Li et al. (2019): one helical planetary and two parallel stages (default)",
        PAPER_1P5MW_TOML,
    ),
    (
        "nrel-5mw",
        "nrel_5mw.toml",
        "NREL 5 MW reference gearbox (Nejad et al. 2016): two spur planetary stages and a helical parallel stage",
        NREL_5MW_TOML,
    ),
    (
        "grc-750kw",
        "grc_750kw.toml",
        "NREL Gearbox Reliability Collaborative 750 kW gearbox: one planetary and two parallel stages",
        GRC_750KW_TOML,
    ),
];

/// The NREL 5 MW reference gearbox description.
pub const NREL_5MW_TOML: &str = include_str!("../data/nrel_5mw.toml");
/// The NREL GRC 750 kW gearbox description.
pub const GRC_750KW_TOML: &str = include_str!("../data/grc_750kw.toml");

/// The text of a built-in description by name.
pub fn builtin_text(name: &str) -> Option<&'static str> {
    BUILTINS.iter().find(|b| b.0 == name).map(|b| b.3)
}

impl LoadedConfig {
    /// The default built-in description (`li2019-1p5mw`).
    pub fn builtin() -> Result<Self, DrivetrainError> {
        Self::named(BUILTINS[0].0)
    }

    /// A built-in description by name ([`BUILTINS`]).
    pub fn named(name: &str) -> Result<Self, DrivetrainError> {
        let text = builtin_text(name).ok_or_else(|| {
            let names: Vec<&str> = BUILTINS.iter().map(|b| b.0).collect();
            DrivetrainError::Config(format!(
                "`{name}` is neither a built-in model ({}) nor a file",
                names.join(", ")
            ))
        })?;
        let source = format!("<built-in {name}>");
        let model = ModelConfig::parse(text, &source)?;
        Ok(LoadedConfig {
            model,
            source,
            base_dir: PathBuf::from("."),
        })
    }

    /// Read a description: `None` is the default built-in, a built-in's
    /// name selects it, anything else is a file path.
    pub fn load(path: Option<&Path>) -> Result<Self, DrivetrainError> {
        let Some(path) = path else {
            return Self::builtin();
        };
        if let Some(name) = path.to_str().filter(|n| builtin_text(n).is_some()) {
            if !path.exists() {
                return Self::named(name);
            }
        }
        if !path.exists() && path.extension().is_none() && path.components().count() == 1 {
            return Self::named(&path.display().to_string());
        }
        let text = fe_core::input::read_text_bounded(path).map_err(|e| {
            DrivetrainError::Config(format!("{}: cannot read: {e}", path.display()))
        })?;
        let source = path.display().to_string();
        let model = ModelConfig::parse(&text, &source)?;
        let base_dir = path
            .parent()
            .map(Path::to_path_buf)
            .unwrap_or_else(|| PathBuf::from("."));
        let c = LoadedConfig {
            model,
            source,
            base_dir,
        };
        c.validate_all().map_err(|e| match e {
            DrivetrainError::Config(m) => DrivetrainError::Config(locate_message(&text, &m)),
            e => e,
        })?;
        Ok(c)
    }

    /// The validation pass of every command (and of `config --config`):
    /// the description's own checks ([`ModelConfig::validate`], run by
    /// [`LoadedConfig::load`]), the gear train, its user meshes
    /// ([`LoadedConfig::check_meshes`]) and the memory estimate of building
    /// the model and of its default simulation against the limit of
    /// [`crate::limits`].
    pub fn validate_all(&self) -> Result<(), DrivetrainError> {
        use crate::limits::{Estimate, ModelSize};
        self.model
            .validate()
            .map_err(|m| DrivetrainError::Config(format!("{}: {m}", self.source)))?;
        self.check_meshes()?;
        let size = ModelSize::of(self)?;
        let o = crate::simulate::SimOptions::from_config(
            &self.model,
            crate::simulate::ExcitationSet::ALL,
        );
        Estimate::simulate(&size, &self.model, crate::model::ModelKind::Reduced, &o)
            .within_limit()
            .map_err(|e| {
                DrivetrainError::Config(format!("{}: the default simulation: {e}", self.source))
            })
    }

    /// Make every carrier and ring shell mesh (generated, or the user's
    /// `.inp`/`.msh` by a bounded read), check its node sets (`BORE_A`,
    /// `BORE_B`, `PIN1..n`; `FIXED` for a user ring) and build its shell
    /// elements (positive Jacobian at every integration point, no
    /// self-crossing element). Cost: one mesh generation or read and one
    /// element construction per shell component, no assembly.
    pub fn check_meshes(&self) -> Result<(), DrivetrainError> {
        for st in &self.model.stages {
            self.check_stage_meshes(st).map_err(|e| match e {
                DrivetrainError::Config(m) if !m.starts_with(&self.source) => {
                    DrivetrainError::Config(format!("{}: {m}", self.source))
                }
                e => e,
            })?;
        }
        Ok(())
    }

    fn check_stage_meshes(&self, st: &StageConfig) -> Result<(), DrivetrainError> {
        use crate::model::{carrier_mesh, read_user_mesh, ring_mesh, set_nodes};
        let key = format!("stages.{}", st.name);
        let cal = &self.model.calibration;
        let planets = st.planets.unwrap_or(0);
        if let Some(c) = &st.carrier {
            let what = format!("{key}.carrier");
            only_with_mesh(&what, &c.shell_sections, &c.mesh)?;
            let mesh = match (&c.generated, &c.mesh) {
                (Some(g), _) => {
                    let gear_mesh::train::TrainStage::Planetary(p) =
                        st.to_params().map_err(DrivetrainError::Config)?
                    else {
                        return Ok(());
                    };
                    let a = p
                        .pairs()
                        .map_err(|e| DrivetrainError::Config(format!("{key}: {e}")))?[0]
                        .geometry
                        .centre_distance_m;
                    Some(carrier_mesh(
                        g,
                        &c.material,
                        cal,
                        planets as usize,
                        a,
                        st.z_m,
                    )?)
                }
                (None, Some(p)) => Some(read_user_mesh(
                    self,
                    p,
                    &c.shell_sections,
                    &c.material,
                    &format!("{what}.mesh"),
                )?),
                _ => None,
            };
            if let Some(mesh) = mesh {
                let mut sets = vec!["BORE_A".to_string(), "BORE_B".to_string()];
                sets.extend((1..=planets).map(|k| format!("PIN{k}")));
                for s in &sets {
                    set_nodes(&mesh, s, &what)?;
                }
                crate::FeModel::from_mesh(mesh)
                    .map_err(|e| DrivetrainError::Config(format!("{what}: {e}")))?;
            }
        }
        if let Some(r) = &st.ring_gear {
            let what = format!("{key}.ring_gear");
            only_with_mesh(&what, &r.shell_sections, &r.mesh)?;
            let width = st.ring.as_ref().map_or(0.0, |g| g.width_mm * 1e-3);
            let mesh = match (&r.generated, &r.mesh) {
                (Some(g), _) => Some((ring_mesh(g, &r.material, cal, width, st.z_m)?, "END0")),
                (None, Some(p)) => {
                    let m = read_user_mesh(
                        self,
                        p,
                        &r.shell_sections,
                        &r.material,
                        &format!("{what}.mesh"),
                    )?;
                    Some((m, "FIXED"))
                }
                _ => None,
            };
            if let Some((mesh, fixed)) = mesh {
                set_nodes(&mesh, fixed, &what)?;
                crate::FeModel::from_mesh(mesh)
                    .map_err(|e| DrivetrainError::Config(format!("{what}: {e}")))?;
            }
        }
        Ok(())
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

/// The span of a key path (`stages.stage2.planets`, `shafts.main.carries`,
/// `bearings.main-front.z_m`, `turbine.hub_height_m`) in the TOML text:
/// array-of-table entries are found by their `name`. The deepest key found
/// is returned (`stages.stage2` when `planets` is absent).
fn key_span(text: &str, path: &str) -> Option<std::ops::Range<usize>> {
    use toml::de::{DeTable, DeValue};
    let doc = DeTable::parse(text).ok()?;
    let mut table = doc.get_ref();
    let mut best = None;
    let mut parts = path.split('.').peekable();
    while let Some(key) = parts.next() {
        let key = key.split('[').next().unwrap_or(key);
        let Some((k, v)) = table.get_key_value(key) else {
            return best;
        };
        best = Some(k.span());
        match v.get_ref() {
            DeValue::Table(t) => table = t,
            DeValue::Array(items) => {
                let Some(name) = parts.next() else {
                    return best;
                };
                let entry = items.iter().find_map(|it| match it.get_ref() {
                    DeValue::Table(t)
                        if t.get("name").and_then(|n| n.get_ref().as_str()) == Some(name) =>
                    {
                        Some((it.span(), t))
                    }
                    _ => None,
                });
                let Some((span, t)) = entry else { return best };
                best = t
                    .get_key_value("name")
                    .map(|(_, v)| v.span())
                    .or(Some(span));
                table = t;
            }
            _ => return best,
        }
    }
    best
}

/// Prefix a validation message with `line:col` of the key it starts with
/// (`source: key…` → `source:line:col: key…`).
pub fn locate_message(text: &str, message: &str) -> String {
    let (source, rest) = match message.split_once(": ") {
        Some((s, r)) if !s.contains(' ') || s.starts_with('<') => (s, r),
        _ => return message.to_string(),
    };
    let key: String = rest
        .chars()
        .take_while(|c| !matches!(c, ' ' | ':' | '='))
        .collect();
    let key = key.trim_end_matches(['.', ',']);
    match key_span(text, key) {
        Some(span) => {
            let (l, c) = line_col(text, span.start);
            format!("{source}:{l}:{c}: {rest}")
        }
        None => message.to_string(),
    }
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
        model.validate().map_err(|m| {
            DrivetrainError::Config(locate_message(text, &format!("{source}: {m}")))
        })?;
        Ok(model)
    }

    /// Serialize back to TOML (without the comments of the built-in file).
    pub fn to_toml(&self) -> Result<String, DrivetrainError> {
        toml::to_string(self).map_err(|e| DrivetrainError::Config(e.to_string()))
    }

    /// Check the description section by section (see [`crate::checks`]):
    /// ranges, physical consistency, the gear train (every member on one
    /// shaft, coaxiality, assembly condition), and the description's
    /// default run options at its rated speed. The message starts with the
    /// key path and names the value.
    pub fn validate(&self) -> Result<(), String> {
        self.turbine.validate()?;
        for st in &self.stages {
            st.validate()?;
        }
        self.shaft_defaults.validate()?;
        for sh in &self.shafts {
            sh.validate()?;
        }
        crate::checks::validate_stations(self)?;
        self.rotor.validate()?;
        self.generator.validate()?;
        self.damping.validate()?;
        self.reduction.validate()?;
        self.excitations.validate()?;
        self.simulation.validate()?;
        self.calibration.validate()?;
        self.fatigue.validate()?;
        let gb = crate::topology::Gearbox::of(self)?;
        let o = crate::simulate::SimOptions::from_config(self, crate::simulate::ExcitationSet::ALL);
        o.validate_with(&gb).map_err(|e| format!("simulation: {e}"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn builtin_parses_and_validates() {
        let c = LoadedConfig::builtin().unwrap();
        assert_eq!(c.model.stages[0].planets, Some(3));
        assert_eq!(c.model.stages[0].ring.as_ref().map(|r| r.teeth), Some(123));
        for (name, ..) in BUILTINS {
            let c = LoadedConfig::named(name).unwrap();
            assert_eq!(c.source, format!("<built-in {name}>"));
        }
        assert!(LoadedConfig::named("nope").is_err());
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
    fn hht_integrator_is_read_and_its_alpha_checked() {
        let with = |line: &str| {
            PAPER_1P5MW_TOML.replace("output_every = 10", &format!("output_every = 10\n{line}"))
        };
        let c = ModelConfig::parse(&with("integrator = { hht = -0.05 }"), "x.toml").unwrap();
        assert_eq!(c.simulation.integrator, IntegratorConfig::Hht(-0.05));
        assert_eq!(
            c.simulation.integrator.scheme(),
            newmark::Scheme::Hht { alpha: -0.05 }
        );
        let d =
            ModelConfig::parse(&with("integrator = \"average-acceleration\""), "x.toml").unwrap();
        assert!(d.simulation.integrator.is_default());
        let e = ModelConfig::parse(&with("integrator = { hht = -0.5 }"), "x.toml")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("simulation.integrator") && e.contains("-0.5"),
            "{e}"
        );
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
        // located at the stage's name line
        let line = text.lines().position(|l| l == "name = \"stage1\"").unwrap() + 1;
        assert!(e.starts_with(&format!("x.toml:{line}:")), "{e}");
    }

    #[test]
    fn semantic_errors_carry_the_line_of_their_key() {
        let text = PAPER_1P5MW_TOML.replace("hub_height_m = 80.0", "hub_height_m = 8.0");
        let e = ModelConfig::parse(&text, "x.toml").unwrap_err().to_string();
        let line = text
            .lines()
            .position(|l| l.starts_with("hub_height_m"))
            .unwrap()
            + 1;
        assert!(e.starts_with(&format!("x.toml:{line}:")), "{e}");
        let text = PAPER_1P5MW_TOML.replace(
            "\"stage2.pinion\", \"stage3.wheel\"",
            "\"stage2.pinion\", \"stage3.wheel\", \"stage9.sun\"",
        );
        let e = ModelConfig::parse(&text, "x.toml").unwrap_err().to_string();
        let line = text.lines().position(|l| l.contains("stage9.sun")).unwrap() + 1;
        assert!(
            e.starts_with(&format!("x.toml:{line}:")) && e.contains("stage9"),
            "{e}"
        );
    }

    #[test]
    fn round_trip_through_toml() {
        let c = LoadedConfig::builtin().unwrap().model;
        let s = c.to_toml().unwrap();
        let d = ModelConfig::parse(&s, "rt").unwrap();
        assert_eq!(c, d);
    }
}
