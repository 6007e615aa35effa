//! Design outputs of a run: the fatigue of every gear mesh and the life of
//! every rated bearing, from the run's own mesh and bearing forces
//! (docs/theory/fatigue.md §6). Composition only: the counting, ISO 6336
//! and ISO 281 arithmetic is the `fatigue` crate's.
//!
//! Per mesh, over the samples after the skipped start-up transient:
//! * damage-equivalent loads of the mesh force (normal to the teeth, N) for
//!   the Wöhler exponents [`DEL_EXPONENTS`] and one equivalent cycle per
//!   second, from a rainflow count;
//! * the transverse tangential force at the reference circle
//!   `F_t = F_n cos β_b cos α_t` (N; a tensile mesh force, i.e. separated
//!   teeth, loads no flank: `F_t = 0`), its load duration and load cycle
//!   distributions, and the ISO 6336 pitting and bending damage of both
//!   gears by Palmgren–Miner with every sample as one load level: each
//!   tooth of gear i is loaded `f_mesh / z_i` times per second by this
//!   mesh.
//!
//! Per bearing with a `rating` (the `[[bearings]]` and the planet
//! bearings): the ISO 281 equivalent load of the force history (radial =
//! resultant of x and y, axial = z), its revolutions at the speed of the
//! shaft or carrier it supports (a planet bearing: the planet's speed
//! relative to the carrier), L10 and the run's damage.
//!
//! Cost: O(samples × (meshes + bearings)).
use std::collections::BTreeMap;

use fatigue::iso281::{Bearing, RollingElement};
use fatigue::iso6336::{GearPair, LoadFactors, Material, MeshRating, RootFactors};
use fatigue::spectrum::{Bins, LevelDistribution};
use fatigue::{DelAccumulator, RainflowCounter, RainflowOptions};
use serde::{Deserialize, Serialize};

use crate::config::{
    BearingRatingConfig, FatigueConfig, GearConfig, ModelConfig, RollingElementConfig, StageConfig,
};
use crate::error::DrivetrainError;
use crate::model::{BearingInfo, BearingSpeed, Drivetrain, MeshInfo, MeshPair};
use crate::simulate::{SimOptions, SimResult};

type Res<T> = Result<T, DrivetrainError>;

/// Wöhler exponents of the damage-equivalent loads and their output keys:
/// 3 (bearings, welded steel), 6.6 (gear tooth root, ISO 6336-6 for
/// case-carburized steel in the finite-life range), 10 (composites, gear flank).
pub const DEL_EXPONENTS: [(f64, &str); 3] = [(3.0, "m3"), (6.6, "m6.6"), (10.0, "m10")];

/// A load distribution table: time and load cycles of gear 1 per level of
/// the tangential force.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LoadTable {
    /// Level edges of F_t (N), `levels + 1` values.
    pub edges_n: Vec<f64>,
    /// Time at each level (s): the load duration distribution.
    pub time_s: Vec<f64>,
    /// Load cycles of a tooth of gear 1 at each level: the load cycle
    /// (revolution) distribution.
    pub cycles_gear1: Vec<f64>,
    /// Time above the last edge (s).
    pub time_above_s: f64,
}

/// Fatigue of one mesh over a run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MeshFatigue {
    /// Mesh name (`stage1.sun-planet1`, …).
    pub name: String,
    /// Members meshing, gear 1 first (`stage1.sun`, `stage1.planet1`).
    pub gears: [String; 2],
    /// Damage-equivalent mesh force (N) per exponent key, for one
    /// equivalent cycle per counted second.
    pub del_n: BTreeMap<String, f64>,
    /// Σ nᵢ Sᵢ^m of the rainflow cycles per exponent key (N^m), the
    /// quantity that adds over runs.
    pub del_sums: BTreeMap<String, f64>,
    /// Mean and largest transverse tangential force F_t (N).
    pub mean_tangential_force_n: f64,
    /// Largest F_t (N).
    pub max_tangential_force_n: f64,
    /// Contact stress σ_H of gear 1 and 2 at the largest F_t (N/mm²).
    pub max_contact_stress_mpa: [f64; 2],
    /// Root stress σ_F of gear 1 and 2 at the largest F_t (N/mm²).
    pub max_root_stress_mpa: [f64; 2],
    /// Load cycles of a tooth of gear 1 and 2 in the counted time.
    pub load_cycles: [f64; 2],
    /// ISO 6336-6 pitting (flank) damage of gear 1 and 2 in the counted time.
    pub pitting_damage: [f64; 2],
    /// ISO 6336-6 tooth-root bending damage of gear 1 and 2.
    pub bending_damage: [f64; 2],
    /// Samples in which the mesh force was tensile (teeth would separate).
    pub tensile_samples: usize,
    /// Load duration and cycle distributions of F_t.
    pub load_table: LoadTable,
}

/// Life of one rated bearing over a run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BearingFatigue {
    /// Bearing name.
    pub name: String,
    /// Speed of the shaft or carrier it supports (rpm, magnitude).
    pub speed_rpm: f64,
    /// ISO 281 equivalent load of the history P_eq (N).
    pub equivalent_load_n: f64,
    /// Revolutions in the counted time.
    pub revolutions: f64,
    /// Basic rating life L10 at P_eq (10⁶ revolutions).
    pub l10_mrev: f64,
    /// L10 in hours at `speed_rpm`.
    pub l10_h: f64,
    /// Damage of the counted time, revolutions / (10⁶ L10).
    pub damage: f64,
    /// Basic dynamic load rating C (N).
    pub rating_c_n: f64,
    /// Life exponent p (3 ball, 10/3 roller).
    pub life_exponent: f64,
    /// Largest radial force (N).
    pub max_radial_n: f64,
    /// Largest axial force magnitude (N).
    pub max_axial_n: f64,
}

/// The design outputs of one run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunFatigue {
    /// Time counted (the run after the skipped transient, s).
    pub counted_s: f64,
    /// Rotor speed (rpm).
    pub rpm: f64,
    /// Every mesh, in model order.
    pub meshes: Vec<MeshFatigue>,
    /// Every bearing with a rating, in description order.
    pub bearings: Vec<BearingFatigue>,
    /// Bearings without a rating (no life computed).
    pub unrated_bearings: Vec<String>,
}

/// Evaluate the design outputs of a finished run (see the module docs).
pub fn evaluate(dt: &Drivetrain, r: &SimResult, o: &SimOptions) -> Res<RunFatigue> {
    let k0 = r.first_after(o.skip_s).min(r.times.len().saturating_sub(1));
    let counted_s = r.dt_out * (r.times.len() - k0) as f64;
    let f_mesh = dt.gearbox.mesh_frequencies_hz(o.rpm);
    let rated_torque = rated_torque_n_m(&dt.config);
    let mut meshes = Vec::with_capacity(dt.mesh_info.len());
    for info in &dt.mesh_info {
        let name = format!("mesh.{}.force", info.name);
        let series = channel(r, &name)?;
        // load levels up to twice the mean force scaled to the rated torque
        // (the model is linear in the torque), so that the runs of one
        // model at any wind share their levels
        let mean = mean_of(&series[k0..]).max(0.0);
        let top = 2.0 * mean * rated_torque / r.mean_torque_n_m.abs().max(1e-12);
        let fm = f_mesh.get(info.stage).copied().unwrap_or(0.0);
        meshes.push(mesh_fatigue(
            &dt.config,
            info,
            &series[k0..],
            r.dt_out,
            fm,
            top,
        )?);
    }
    let speeds = dt.gearbox.member_speeds_rpm(o.rpm);
    let mut bearings = Vec::new();
    let mut unrated = Vec::new();
    for b in &dt.bearings {
        match &b.rating {
            Some(rating) => {
                let rpm = bearing_speed_rpm(dt, b, &speeds, o.rpm, &f_mesh);
                bearings.push(bearing_fatigue(r, b, rating, rpm, k0)?);
            }
            None => unrated.push(b.name.clone()),
        }
    }
    Ok(RunFatigue {
        counted_s,
        rpm: o.rpm,
        meshes,
        bearings,
        unrated_bearings: unrated,
    })
}

/// Rated torque of the rotor `P_rated / Ω_rated` (N·m).
fn rated_torque_n_m(c: &ModelConfig) -> f64 {
    c.turbine.rated_power_w / (c.turbine.rated_rotor_speed_rpm * std::f64::consts::PI / 30.0)
}

fn channel<'a>(r: &'a SimResult, name: &str) -> Res<&'a [f64]> {
    r.channel(name)
        .ok_or_else(|| DrivetrainError::Model(format!("fatigue: the run has no channel {name}")))
}

fn mean_of(x: &[f64]) -> f64 {
    x.iter().sum::<f64>() / x.len().max(1) as f64
}

fn gear_err(mesh: &str) -> impl Fn(fatigue::FatigueError) -> DrivetrainError + '_ {
    move |e| DrivetrainError::Model(format!("fatigue of mesh {mesh}: {e}"))
}

/// The ISO 6336 rating of a mesh from its stage's data and `[fatigue]`.
pub fn mesh_rating(c: &ModelConfig, info: &MeshInfo) -> Res<MeshRating> {
    let sc = &c.stages[info.stage];
    let missing = |what: &str| {
        DrivetrainError::Config(format!(
            "stages.{}: no {what} for mesh {}",
            sc.name, info.name
        ))
    };
    let gear = |g: &Option<GearConfig>, what: &str| g.clone().ok_or_else(|| missing(what));
    let (g1, g2, internal) = match info.pair {
        MeshPair::SunPlanet => (gear(&sc.sun, "sun")?, gear(&sc.planet, "planet")?, false),
        MeshPair::PlanetRing => (gear(&sc.planet, "planet")?, gear(&sc.ring, "ring")?, true),
        MeshPair::WheelPinion => (
            gear(&sc.wheel, "wheel")?,
            gear(&sc.pinion, "pinion")?,
            false,
        ),
    };
    let pair = gear_pair(sc, &g1, &g2, internal);
    let f = &c.fatigue;
    let mut rating = MeshRating::new(
        pair,
        [RootFactors::new(f.form_factor, f.stress_correction_factor); 2],
    );
    rating.materials = [material(f); 2];
    rating.load = load_factors(f);
    Ok(rating)
}

fn gear_pair(sc: &StageConfig, g1: &GearConfig, g2: &GearConfig, internal: bool) -> GearPair {
    let sign = if internal { -1.0 } else { 1.0 };
    let mut pair = GearPair::new(
        f64::from(g1.teeth),
        sign * f64::from(g2.teeth),
        sc.normal_module_mm,
        sc.pressure_angle_deg.to_radians(),
        sc.helix_deg.abs().to_radians(),
        g1.width_mm.min(g2.width_mm),
    );
    pair.profile_shift = [g1.profile_shift, g2.profile_shift];
    pair.center_distance = sc.centre_distance_mm.map(|a| sign * a);
    pair
}

fn material(f: &FatigueConfig) -> Material {
    let mut m = Material::case_carburized();
    m.sigma_h_lim = f.sigma_h_lim_mpa;
    m.sigma_f_lim = f.sigma_f_lim_mpa;
    m
}

fn load_factors(f: &FatigueConfig) -> LoadFactors {
    LoadFactors {
        k_a: f.application_factor,
        k_gamma: 1.0,
        k_v: f.dynamic_factor,
        k_h_beta: f.face_load_factor,
        k_h_alpha: f.transverse_load_factor,
        k_f_beta: f.face_load_factor,
        k_f_alpha: f.transverse_load_factor,
    }
}

/// Fatigue of one mesh from its force samples `f_n` (N) spaced `dt` s,
/// mesh frequency `f_mesh` (Hz), load levels up to `top` (N of F_n).
fn mesh_fatigue(
    c: &ModelConfig,
    info: &MeshInfo,
    f_n: &[f64],
    dt: f64,
    f_mesh: f64,
    top: f64,
) -> Res<MeshFatigue> {
    let err = gear_err(&info.name);
    let rating = mesh_rating(c, info)?;
    let g = rating.pair.geometry().map_err(&err)?;
    let to_ft = g.base_helix_angle.cos() * g.transverse_pressure_angle.cos();
    let z = [rating.pair.z1, rating.pair.z2.abs()];
    let cycles_per_sample = dt * f_mesh / z[0];
    let f_t: Vec<f64> = f_n.iter().map(|&f| f.max(0.0) * to_ft).collect();
    let spectrum: Vec<(f64, f64)> = f_t.iter().map(|&f| (f, cycles_per_sample)).collect();
    let damage = rating.damage(&spectrum, z[0] / z[1]).map_err(&err)?;
    let max_ft = f_t.iter().copied().fold(0.0, f64::max);
    let stresses = rating.stresses(max_ft).map_err(&err)?;
    let (del_n, del_sums) = dels(f_n, dt).map_err(&err)?;
    let load_cycles = [
        cycles_per_sample * f_t.len() as f64,
        cycles_per_sample * f_t.len() as f64 * z[0] / z[1],
    ];
    Ok(MeshFatigue {
        name: info.name.clone(),
        gears: info.gears.clone(),
        del_n,
        del_sums,
        mean_tangential_force_n: mean_of(&f_t),
        max_tangential_force_n: max_ft,
        max_contact_stress_mpa: stresses.sigma_h,
        max_root_stress_mpa: stresses.sigma_f,
        load_cycles,
        pitting_damage: damage.pitting,
        bending_damage: damage.bending,
        tensile_samples: f_n.iter().filter(|&&f| f < 0.0).count(),
        load_table: load_table(
            &f_t,
            dt,
            cycles_per_sample,
            top * to_ft,
            c.fatigue.load_bins,
        )
        .map_err(&err)?,
    })
}

/// DELs for one equivalent cycle per second and the sums Σ n S^m.
fn dels(x: &[f64], dt: f64) -> fatigue::Result<(BTreeMap<String, f64>, BTreeMap<String, f64>)> {
    let acc = DelAccumulator::new(&DEL_EXPONENTS.map(|(m, _)| m))?;
    let mut counter = RainflowCounter::new(acc, RainflowOptions::default())?;
    counter.push_slice(x)?;
    let acc = counter.finish();
    let n_eq = (dt * x.len() as f64).max(dt);
    let d = acc.del(n_eq)?;
    let mut del = BTreeMap::new();
    let mut sums = BTreeMap::new();
    for (k, (_, key)) in DEL_EXPONENTS.iter().enumerate() {
        del.insert((*key).to_string(), d[k]);
        sums.insert((*key).to_string(), acc.sums()[k]);
    }
    Ok((del, sums))
}

/// Load duration and cycle distributions of F_t over `n` levels in
/// `[0, top]` (N).
fn load_table(
    f_t: &[f64],
    dt: f64,
    cycles_per_sample: f64,
    top: f64,
    n: usize,
) -> fatigue::Result<LoadTable> {
    let bins = Bins::new(0.0, if top > 0.0 { top } else { 1.0 }, n)?;
    let mut time = LevelDistribution::new(bins);
    let mut cycles = LevelDistribution::new(bins);
    for &f in f_t {
        time.add(f, dt);
        cycles.add(f, cycles_per_sample);
    }
    Ok(LoadTable {
        edges_n: bins.edges(),
        time_s: time.weights().to_vec(),
        cycles_gear1: cycles.weights().to_vec(),
        time_above_s: time.above(),
    })
}

/// Speed (rpm, magnitude) of a bearing: its shaft's, the carrier's of
/// `<stage>.carrier`, or a planet's relative to its carrier,
/// `60 f_mesh / z_planet`.
fn bearing_speed_rpm(
    dt: &Drivetrain,
    b: &BearingInfo,
    member_rpm: &BTreeMap<String, f64>,
    rotor_rpm: f64,
    f_mesh: &[f64],
) -> f64 {
    match &b.speed {
        BearingSpeed::Body(at) => match dt.config.shafts.iter().position(|s| s.name == *at) {
            Some(i) => (dt.gearbox.train.body_speed[i] * rotor_rpm).abs(),
            None => member_rpm.get(at).copied().unwrap_or(0.0).abs(),
        },
        BearingSpeed::PlanetRelative {
            stage,
            planet_teeth,
        } => 60.0 * f_mesh.get(*stage).copied().unwrap_or(0.0) / f64::from((*planet_teeth).max(1)),
    }
}

fn bearing(rating: &BearingRatingConfig) -> Bearing {
    let element = match rating.element {
        RollingElementConfig::Ball => RollingElement::Ball,
        RollingElementConfig::Roller => RollingElement::Roller,
    };
    let mut b = Bearing::radial_only(element, rating.c_kn * 1e3);
    if let Some(e) = rating.e {
        b.e = e;
        b.xy_low = (rating.xy_low[0], rating.xy_low[1]);
        b.xy_high = (rating.xy_high[0], rating.xy_high[1]);
    }
    b
}

fn bearing_fatigue(
    r: &SimResult,
    b: &BearingInfo,
    rating: &BearingRatingConfig,
    rpm: f64,
    k0: usize,
) -> Res<BearingFatigue> {
    let radial = &channel(r, &format!("bearing.{}.force_radial", b.name))?[k0..];
    let axial = &channel(r, &format!("bearing.{}.force_z", b.name))?[k0..];
    let rev = rpm / 60.0 * r.dt_out;
    let revolutions = vec![rev; radial.len()];
    let brg = bearing(rating);
    let life = brg
        .history_life(radial, axial, &revolutions)
        .map_err(|e| DrivetrainError::Model(format!("life of bearing {}: {e}", b.name)))?;
    Ok(BearingFatigue {
        name: b.name.clone(),
        speed_rpm: rpm,
        equivalent_load_n: life.equivalent_load,
        revolutions: life.revolutions,
        l10_mrev: life.l10,
        l10_h: life.l10 * 1e6 / (60.0 * rpm.max(1e-12)),
        damage: life.damage,
        rating_c_n: brg.c,
        life_exponent: brg.element.exponent(),
        max_radial_n: radial.iter().copied().fold(0.0, f64::max),
        max_axial_n: axial.iter().fold(0.0, |a, &x| a.max(x.abs())),
    })
}

/// `fatigue_loads.csv`: one row per mesh and load level (edges in N, time
/// in s, load cycles of a tooth of gear 1).
pub fn load_tables_csv(f: &RunFatigue) -> String {
    let mut s = String::from("mesh,ft_lo_n,ft_hi_n,time_s,cycles_gear1\n");
    for m in &f.meshes {
        let t = &m.load_table;
        for i in 0..t.time_s.len() {
            s.push_str(&format!(
                "{},{},{},{},{}\n",
                m.name,
                t.edges_n[i],
                t.edges_n[i + 1],
                t.time_s[i],
                t.cycles_gear1[i]
            ));
        }
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::LoadedConfig;

    #[test]
    fn a_constant_force_gives_the_ratings_own_damage_and_no_cycles() {
        let cfg = LoadedConfig::builtin().unwrap();
        let dt = Drivetrain::build(&cfg).unwrap();
        let info = &dt.mesh_info[0];
        let f_n = vec![3.0e5; 1000];
        let (dt_s, f_mesh) = (1e-3, 165.63);
        let m = mesh_fatigue(&dt.config, info, &f_n, dt_s, f_mesh, 6e5).unwrap();
        let rating = mesh_rating(&dt.config, info).unwrap();
        let g = rating.pair.geometry().unwrap();
        let f_t = 3.0e5 * g.base_helix_angle.cos() * g.transverse_pressure_angle.cos();
        assert!((m.mean_tangential_force_n / f_t - 1.0).abs() < 1e-12);
        let z1 = rating.pair.z1;
        let cycles = 1.0 * f_mesh / z1;
        assert!((m.load_cycles[0] / cycles - 1.0).abs() < 1e-12);
        let d = rating
            .damage(&[(f_t, cycles)], z1 / rating.pair.z2.abs())
            .unwrap();
        assert!((m.pitting_damage[0] / d.pitting[0] - 1.0).abs() < 1e-9);
        assert!((m.bending_damage[1] / d.bending[1] - 1.0).abs() < 1e-9);
        assert_eq!(m.del_n["m3"], 0.0, "a constant force has no cycles");
        let t = &m.load_table;
        assert!((t.time_s.iter().sum::<f64>() - 1.0).abs() < 1e-12);
    }

    #[test]
    fn a_tensile_force_loads_no_flank() {
        let cfg = LoadedConfig::builtin().unwrap();
        let dt = Drivetrain::build(&cfg).unwrap();
        let f_n = vec![-1.0e5; 100];
        let m = mesh_fatigue(&dt.config, &dt.mesh_info[0], &f_n, 1e-3, 165.0, 1e5).unwrap();
        assert_eq!(m.pitting_damage, [0.0, 0.0]);
        assert_eq!(m.tensile_samples, 100);
    }
}
