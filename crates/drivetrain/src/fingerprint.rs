//! Fingerprints of runs: what produced a result, stored with it so that a
//! resumed sweep reuses only matching results and `merge` refuses to join
//! different runs.
//!
//! The fingerprint is the SHA-256 of a [`RunKey`]: the parsed, validated
//! description serialized to JSON (so comments, key order and number
//! spelling of the TOML file do not matter), the excitations, duration,
//! skipped transient, time step, output interval, turbulence seed, mean
//! wind and [`FORMAT_VERSION`]. The fields are stored beside the hash so that a
//! mismatch can be explained field by field. Cost: one serialization and
//! hash of the description (microseconds).
use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};

use crate::config::ModelConfig;
use crate::error::DrivetrainError;
use crate::simulate::SimOptions;

/// Version of the result format and of the fingerprint's contents; a
/// change invalidates every stored result.
pub const FORMAT_VERSION: u32 = 1;

/// What a simulation result depends on besides the rotor speed.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunKey {
    /// [`FORMAT_VERSION`] of the writer.
    pub format_version: u32,
    /// SHA-256 (hex) of the normalized description.
    pub description_sha256: String,
    /// Excitations (canonical label, e.g. `tvms,ts`).
    pub excitation: String,
    /// Simulated time (s).
    pub duration_s: f64,
    /// Skipped start-up transient (s).
    pub skip_s: f64,
    /// Time step (s).
    pub dt_s: f64,
    /// Output every n-th step.
    pub output_every: usize,
    /// Turbulence seed.
    pub seed: u64,
    /// Mean free wind speed (m/s).
    pub mean_wind_m_s: f64,
}

fn sha256_hex(bytes: &[u8]) -> String {
    Sha256::digest(bytes)
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

/// SHA-256 (hex) of the JSON of `v`: the fingerprint of anything a stored
/// result depends on (a [`RunKey`], or a key with more, such as a lifetime
/// case's set).
pub fn fingerprint_of(v: &impl Serialize) -> Result<String, DrivetrainError> {
    Ok(sha256_hex(json(v)?.as_bytes()))
}

fn json(v: &impl Serialize) -> Result<String, DrivetrainError> {
    serde_json::to_string(v).map_err(|e| DrivetrainError::Model(format!("fingerprint: {e}")))
}

impl RunKey {
    /// The key of runs of `model` with the options `o` (the speed aside).
    pub fn new(model: &ModelConfig, o: &SimOptions) -> Result<Self, DrivetrainError> {
        Ok(RunKey {
            format_version: FORMAT_VERSION,
            description_sha256: sha256_hex(json(model)?.as_bytes()),
            excitation: o.excitation.label(),
            duration_s: o.duration_s,
            skip_s: o.skip_s,
            dt_s: o.dt_s,
            output_every: o.output_every,
            seed: o.seed,
            mean_wind_m_s: o.mean_wind_m_s,
        })
    }

    /// The fingerprint: SHA-256 (hex) of the key's JSON.
    pub fn fingerprint(&self) -> Result<String, DrivetrainError> {
        fingerprint_of(self)
    }

    /// The fields in which `other` differs, as `name: ours vs theirs`.
    pub fn differences(&self, other: &RunKey) -> Vec<String> {
        let mut d = Vec::new();
        let mut f = |name: &str, a: String, b: String| {
            if a != b {
                d.push(format!("{name}: {a} vs {b}"));
            }
        };
        f(
            "format_version",
            self.format_version.to_string(),
            other.format_version.to_string(),
        );
        f(
            "description",
            self.description_sha256.chars().take(12).collect(),
            other.description_sha256.chars().take(12).collect(),
        );
        f(
            "excitation",
            self.excitation.clone(),
            other.excitation.clone(),
        );
        f(
            "duration_s",
            self.duration_s.to_string(),
            other.duration_s.to_string(),
        );
        f("skip_s", self.skip_s.to_string(), other.skip_s.to_string());
        f("dt_s", self.dt_s.to_string(), other.dt_s.to_string());
        f(
            "output_every",
            self.output_every.to_string(),
            other.output_every.to_string(),
        );
        f("seed", self.seed.to_string(), other.seed.to_string());
        f(
            "mean_wind_m_s",
            self.mean_wind_m_s.to_string(),
            other.mean_wind_m_s.to_string(),
        );
        d
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::LoadedConfig;
    use crate::simulate::ExcitationSet;

    #[test]
    fn fingerprint_follows_every_field() {
        let c = LoadedConfig::builtin().unwrap().model;
        let o = SimOptions::from_config(&c, ExcitationSet::ALL);
        let a = RunKey::new(&c, &o).unwrap();
        assert_eq!(
            a.fingerprint().unwrap(),
            RunKey::new(&c, &o).unwrap().fingerprint().unwrap()
        );
        let mut o2 = o.clone();
        o2.duration_s += 1.0;
        let b = RunKey::new(&c, &o2).unwrap();
        assert_ne!(a.fingerprint().unwrap(), b.fingerprint().unwrap());
        assert_eq!(a.differences(&b).len(), 1);
        assert!(a.differences(&b)[0].starts_with("duration_s"));
        let mut c2 = c.clone();
        c2.turbine.blades = 2;
        let d = RunKey::new(&c2, &o).unwrap();
        assert!(a.differences(&d)[0].starts_with("description"));
    }
}
