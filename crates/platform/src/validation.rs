//! Validation runners `platform/*` for `cargo xtask validate`.
//!
//! * `platform/relative-wind`: relative-wind amplitudes (Eq. 18) of the
//!   paper's pitch and surge motions and the heave base acceleration, with
//!   the motions and hub height read from the `paper_tables` file named in
//!   the case's `[input]` (relative to the case directory).

use std::collections::BTreeMap;
use std::path::Path;

use crate::base::BaseExcitation;
use crate::motion::{Harmonic, PlatformDof, PlatformMotion};
use crate::relative_wind::RelativeWind;

/// Run `runner` on the case in `case_dir`; `None` if the runner is not one
/// of this crate's (`platform/...`).
pub fn run(runner: &str, case_dir: &Path) -> Option<Result<BTreeMap<String, f64>, String>> {
    let name = runner.strip_prefix("platform/")?;
    Some(match name {
        "relative-wind" => relative_wind(case_dir),
        other => Err(format!("unknown runner platform/{other}")),
    })
}

fn read_toml(path: &Path) -> Result<toml::Table, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
    toml::from_str::<toml::Table>(&text).map_err(|e| format!("{}: {e}", path.display()))
}

fn num(t: &toml::Table, key: &str) -> Result<f64, String> {
    match t.get(key) {
        Some(toml::Value::Float(x)) => Ok(*x),
        Some(toml::Value::Integer(i)) => Ok(*i as f64),
        _ => Err(format!("no numeric key {key:?}")),
    }
}

fn table<'a>(t: &'a toml::Table, key: &str) -> Result<&'a toml::Table, String> {
    t.get(key)
        .and_then(|v| v.as_table())
        .ok_or_else(|| format!("no table [{key}]"))
}

/// The paper's harmonic motions from a `[platform_motions]` table:
/// `(pitch, surge, heave)`.
pub fn paper_motions(tables: &toml::Table) -> Result<(Harmonic, Harmonic, Harmonic), String> {
    let pm = table(tables, "platform_motions")?;
    let p = table(pm, "pitch")?;
    let s = table(pm, "surge")?;
    let h = table(pm, "heave")?;
    Ok((
        Harmonic::pitch_deg(num(p, "amplitude_deg")?, num(p, "frequency_hz")?),
        Harmonic::surge(num(s, "amplitude_m")?, num(s, "frequency_hz")?),
        Harmonic::heave(num(h, "amplitude_m")?, num(h, "frequency_hz")?),
    ))
}

/// Largest |value| of `f` over one period `1/f_hz`, sampled at 10 000 points.
fn amplitude(f_hz: f64, f: impl Fn(f64) -> Result<f64, String>) -> Result<f64, String> {
    let n = 10_000;
    let mut m = 0.0_f64;
    for i in 0..n {
        m = m.max(f(i as f64 / (n as f64 * f_hz))?.abs());
    }
    Ok(m)
}

fn relative_wind(case_dir: &Path) -> Result<BTreeMap<String, f64>, String> {
    let case = read_toml(&case_dir.join("case.toml"))?;
    let input = table(&case, "input")?;
    let rel = input
        .get("paper_tables")
        .and_then(|v| v.as_str())
        .ok_or("[input] has no string key \"paper_tables\"")?;
    let tables = read_toml(&case_dir.join(rel))?;
    let hub = num(table(&tables, "table3_turbine")?, "hub_height_m")?;
    let (pitch, surge, heave) = paper_motions(&tables)?;
    let mut out = BTreeMap::new();
    for (name, h) in [("pitch", pitch), ("surge", surge), ("heave", heave)] {
        let rw = RelativeWind::new(PlatformMotion::harmonic(h), hub).map_err(|e| e.to_string())?;
        let a = amplitude(h.frequency_hz, |t| {
            rw.disturbance(t).map_err(|e| e.to_string())
        })?;
        out.insert(format!("{name}_relative_wind_amplitude_m_s"), a);
    }
    // heave base acceleration of a unit point mass at the hub
    let b = BaseExcitation::from_mass_influence(
        (0..6)
            .map(|j| vec![if j == 1 { 1.0 } else { 0.0 }])
            .collect(),
        PlatformMotion::harmonic(heave),
    )
    .map_err(|e| e.to_string())?;
    let acc = amplitude(heave.frequency_hz, |t| {
        let s = b.motion().state(t).map_err(|e| e.to_string())?;
        Ok(s.acceleration[PlatformDof::Heave.model_index()])
    })?;
    out.insert("heave_base_acceleration_m_s2".into(), acc);
    Ok(out)
}
