//! The JSON documents of the analyses: what `drivetrain modal --json`,
//! `gears --json` and `simulate --json` print, and what the Python package
//! returns. One builder each, so that the command line and Python agree
//! value for value.
use serde_json::{Value, json};

use crate::error::DrivetrainError;
use crate::modal::{ModalAnalysis, mac_pairing};
use crate::model::{Drivetrain, ModelKind};
use crate::output::Channel;
use crate::simulate::{SimOptions, SimResult};

type Res<T> = Result<T, DrivetrainError>;

fn to_value<T: serde::Serialize>(v: &T) -> Res<Value> {
    serde_json::to_value(v).map_err(|e| DrivetrainError::Model(format!("JSON summary: {e}")))
}

/// Optional overrides of a description's simulation defaults, as the
/// command line and the Python package take them. `None` keeps the
/// description's value.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct SimOverrides {
    /// Simulated time (s).
    pub duration_s: Option<f64>,
    /// Time step (s).
    pub dt_s: Option<f64>,
    /// Rotor speed (rpm).
    pub rpm: Option<f64>,
    /// Turbulence seed.
    pub seed: Option<u64>,
    /// Mean free wind speed (m/s).
    pub mean_wind_m_s: Option<f64>,
}

impl SimOverrides {
    /// Apply the overrides to `o`. A transient skip that would cover the
    /// whole run is cut to a fifth of it.
    pub fn apply(&self, o: &mut SimOptions) {
        if let Some(v) = self.duration_s {
            o.duration_s = v;
        }
        if let Some(v) = self.dt_s {
            o.dt_s = v;
        }
        if let Some(v) = self.rpm {
            o.rpm = v;
        }
        if let Some(v) = self.seed {
            o.seed = v;
        }
        if let Some(v) = self.mean_wind_m_s {
            o.mean_wind_m_s = v;
        }
        if o.skip_s >= o.duration_s {
            o.skip_s = 0.2 * o.duration_s;
        }
    }
}

/// The modal document: `{model, dofs, frequencies_hz}` of the first
/// analysis, and with a second one (the full model) also
/// `full: {dofs, frequencies_hz}` and the MAC pairing of the two.
pub fn modal_json(runs: &[&ModalAnalysis]) -> Res<Value> {
    let Some(first) = runs.first() else {
        return Err(DrivetrainError::Model(
            "no modal analysis to summarize".into(),
        ));
    };
    let mut out = json!({
        "model": first.kind.name(),
        "dofs": first.dofs,
        "frequencies_hz": first.frequencies_hz,
    });
    if let Some(full) = runs.get(1) {
        out["full"] = json!({"dofs": full.dofs, "frequencies_hz": full.frequencies_hz});
        out["mac_pairing"] = to_value(&mac_pairing(first, full)?)?;
    }
    Ok(out)
}

/// The gear-train document at rotor speed `rpm`: `{rpm, ratio,
/// speeds_rpm{member}, stages[...]}` (see [`gear_stages`]).
pub fn gears_json(dt: &Drivetrain, rpm: f64) -> Value {
    let gb = &dt.gearbox;
    let stages = gear_stages(dt, &gb.mesh_frequencies_hz(rpm));
    json!({"rpm": rpm, "ratio": gb.ratio(), "speeds_rpm": gb.member_speeds_rpm(rpm),
        "stages": stages})
}

/// The stages of the gear-train document: name, kind, speed ratio
/// output/input, mesh frequency (Hz) and every mesh with its contact and
/// overlap ratios and its mean, least and largest stiffness (N/m).
pub fn gear_stages(dt: &Drivetrain, fm: &[f64]) -> Vec<Value> {
    use gear_mesh::train::StageMeshes;
    let train = &dt.gearbox.train;
    let mut m0 = 0;
    let mut out = Vec::new();
    for (s, st) in dt.meshes.stages.iter().enumerate() {
        let (kind, pairs): (&str, Vec<&gear_mesh::StagePair>) = match st {
            StageMeshes::Planetary(p) => ("planetary", vec![&p.sun_planet, &p.planet_ring]),
            StageMeshes::Parallel(p) => ("parallel", vec![&p.pair]),
        };
        let n = st.elements().len();
        let meshes: Vec<Value> = (0..n)
            .map(|k| {
                let info = &dt.mesh_info[m0 + k];
                let pair = pairs[(k * pairs.len()) / n.max(1)].geometry();
                json!({"name": info.name, "contact_ratio": pair.contact_ratio,
                    "overlap_ratio": pair.overlap_ratio, "k_mean_n_per_m": info.mean_k,
                    "k_min_n_per_m": info.min_max_k.0, "k_max_n_per_m": info.min_max_k.1})
            })
            .collect();
        m0 += n;
        let input = train.stage_input[s];
        let v = &train.member_speed[s];
        let members = train.stages[s].members();
        let vin = members
            .iter()
            .position(|m| *m == input)
            .map_or(1.0, |k| v[k]);
        let vout = members
            .iter()
            .enumerate()
            .filter(|(_, m)| **m != input && !train.stages[s].is_held(**m))
            .map(|(k, _)| v[k].abs())
            .fold(0.0, f64::max);
        out.push(json!({"name": dt.config.stages[s].name, "kind": kind,
            "input": input.name(), "ratio": vout / vin.abs().max(1e-300),
            "mesh_frequency_hz": fm.get(s).copied().unwrap_or(f64::NAN), "meshes": meshes}));
    }
    out
}

/// The simulation summary: the run's options and sizes, wall times (s),
/// warnings, and per channel its statistics and largest spectral lines
/// (`sums`, from [`crate::output::summaries`]).
pub fn simulation_json(
    kind: ModelKind,
    o: &SimOptions,
    r: &SimResult,
    model_build_seconds: f64,
    sums: &[Channel],
) -> Res<Value> {
    let mut channels = serde_json::Map::new();
    for c in sums {
        let mut v = to_value(&c.summary)?;
        v["order_lines"] = to_value(&c.order_lines)?;
        if let Some((_, n)) = r.separation_events.iter().find(|(name, _)| *name == c.name) {
            v["separation_events"] = (*n).into();
        }
        if let Some(f) = r.face_load.iter().find(|f| f.channel == c.name) {
            v["face_slices"] = f.slices.into();
            v["face_load_factor"] = f.face_load_factor.into();
            v["max_face_load_factor"] = f.max_face_load_factor.into();
        }
        channels.insert(c.name.clone(), v);
    }
    let mut doc = json!({
        "model": kind.name(),
        "dofs": r.dofs,
        "excitation": o.excitation.label(),
        "tooth_contact": to_value(&o.tooth_contact)?,
        "rpm": o.rpm,
        "dt_s": o.dt_s,
        "duration_s": o.duration_s,
        "steps": r.steps,
        "output_interval_s": r.dt_out,
        "skipped_transient_s": o.skip_s,
        "mean_aero_torque_n_m": r.mean_torque_n_m,
        "wall_seconds": r.seconds,
        "model_build_seconds": model_build_seconds,
        "warnings": r.warnings,
        "channels": channels,
    });
    if let Some(of) = &r.openfast {
        doc["openfast"] = to_value(of)?;
    }
    if let Some(t) = &r.truncation {
        doc["modal_truncation"] = to_value(t)?;
    }
    Ok(doc)
}
