//! Resource estimates and limits, checked before anything is computed.
//!
//! From the validated description (and the node counts of user meshes) the
//! model size is estimated without building it ([`ModelSize`]); from it and
//! the command's options, the peak memory and the wall time
//! ([`Estimate`]). A run whose memory estimate exceeds the limit is refused
//! with the estimate in the message; a long time estimate is warned about
//! on stderr. The limit is [`DEFAULT_MAX_MEMORY_BYTES`] or the environment
//! variable [`MAX_MEMORY_ENV`] (bytes, or with a suffix `K`, `M`, `G`).
//!
//! The coefficients were calibrated against the built-in model in release
//! mode (peak RSS from `/usr/bin/time -v`, wall time on one core of the
//! development machine); the estimate is meant to be within a factor of 3
//! of the real cost for models of that kind. Cost of the estimate itself:
//! arithmetic on the description, plus reading user meshes.
use crate::config::{LoadedConfig, ModelConfig};
use crate::error::DrivetrainError;
use crate::model::ModelKind;
use crate::simulate::SimOptions;

type Res<T> = Result<T, DrivetrainError>;

/// Default memory limit: 2 GiB.
pub const DEFAULT_MAX_MEMORY_BYTES: f64 = 2.0 * 1024.0 * 1024.0 * 1024.0;
/// Environment variable that sets the memory limit.
pub const MAX_MEMORY_ENV: &str = "FLEXDRIVE_MAX_MEMORY";
/// A time estimate above this (s) is warned about.
pub const WARN_SECONDS: f64 = 120.0;

// Calibration (release build, built-in model, loaded 2-core machine):
// reduced model 216 coordinates, full model 10,044 DOFs;
// `modal` reduced 269 MB / 9.5 s, full 355 MB / 3.7 s; `simulate` reduced
// 5 s 288 MB / 11 s, 100 s 427 MB / 37 s (1.1e-5 s per step); full 0.1 s
// 425 MB / 44 s (2.1e-2 s per step).

/// Resident memory of the tool with a small model loaded (bytes).
const BASE_BYTES: f64 = 60e6;
/// Bytes per shell DOF while the components are reduced (factors,
/// constraint and fixed-interface modes).
const BYTES_PER_SHELL_DOF: f64 = 15e3;
/// Bytes per DOF of the full model (sparse matrices and their factor).
const BYTES_PER_FULL_DOF: f64 = 28e3;
/// Bytes per DOF and mode of a modal solve (Lanczos basis, modes).
const BYTES_PER_DOF_MODE: f64 = 40.0;
/// Seconds per shell DOF of the component reductions (per 100 modes kept, plus one).
const SECONDS_PER_SHELL_DOF: f64 = 2.5e-4;
/// Seconds per DOF of assembling and factoring the full model (per 50 modes, plus one).
const SECONDS_PER_FULL_DOF: f64 = 1.5e-4;
/// Seconds per step and squared reduced coordinate of a reduced simulation.
const SECONDS_PER_STEP_COORD2: f64 = 2.6e-10;
/// Seconds per step and DOF of a full simulation (two sparse triangular solves).
const SECONDS_PER_STEP_FULL_DOF: f64 = 1.7e-6;
/// Bytes per recorded sample and channel (the record and its summaries).
const BYTES_PER_SAMPLE: f64 = 16.0;
/// Bytes per CSV number (shortest round-trip form and separator).
const CSV_BYTES_PER_NUMBER: f64 = 22.0;

/// The size of a model, estimated from its description.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ModelSize {
    /// DOFs of the beam, gear and bearing nodes.
    pub beam_dofs: f64,
    /// DOFs of the carrier and ring shells.
    pub shell_dofs: f64,
    /// Coordinates of the reduced model.
    pub reduced_coords: f64,
    /// Recorded channels of a simulation.
    pub channels: f64,
}

impl ModelSize {
    /// Estimate the size of `cfg`'s model (user meshes are read, bounded).
    pub fn of(cfg: &LoadedConfig) -> Res<Self> {
        let c = &cfg.model;
        let mut gear_nodes = 0.0; // nodes of a stage (gears, ring pitch, pins, bores)
        let mut output_gears = 0.0; // nodes whose six DOFs are channels
        let mut meshes = 0.0;
        let mut shell_nodes = 0.0;
        for st in &c.stages {
            let np = f64::from(st.planets.unwrap_or(0));
            let rigid_ring = st.ring_gear.as_ref().is_some_and(|r| r.rigid.is_some());
            if st.planets.is_some() {
                gear_nodes += 3.0 * np + 3.0;
                output_gears += 1.0 + np + if rigid_ring { 1.0 } else { 0.0 };
                meshes += 2.0 * np;
            } else {
                gear_nodes += 2.0;
                output_gears += 2.0;
                meshes += 1.0;
            }
            if let Some(cc) = &st.carrier {
                shell_nodes += match (&cc.generated, &cc.mesh) {
                    (Some(g), _) => {
                        let n = g.n_circ as f64;
                        3.0 * n * (2.0 * (g.n_radial + 2 * g.n_ring) as f64 + g.n_web as f64)
                    }
                    (None, Some(p)) => mesh_nodes(cfg, p)?,
                    _ => 0.0,
                };
            }
            if let Some(rg) = &st.ring_gear {
                shell_nodes += match (&rg.generated, &rg.mesh) {
                    (Some(r), _) => r.n_circ as f64 * (3.0 * r.n_axial as f64 + 1.0),
                    (None, Some(p)) => mesh_nodes(cfg, p)?,
                    _ => 0.0,
                };
            }
        }
        let mut beam_nodes = gear_nodes + 2.0 + c.bearings.len() as f64;
        for s in &c.shafts {
            for seg in &s.segments {
                beam_nodes += (seg.length_m / c.shaft_defaults.max_element_m).ceil() + 1.0;
            }
        }
        let r = &c.reduction;
        Ok(ModelSize {
            beam_dofs: 6.0 * beam_nodes,
            shell_dofs: 6.0 * shell_nodes,
            reduced_coords: r.system_modes as f64
                + 6.0 * (gear_nodes + 2.0 + c.bearings.len() as f64),
            channels: 6.0 * output_gears + meshes,
        })
    }

    /// DOFs of the full model.
    pub fn full_dofs(&self) -> f64 {
        self.beam_dofs + self.shell_dofs
    }
}

fn mesh_nodes(cfg: &LoadedConfig, p: &std::path::Path) -> Res<f64> {
    let m = crate::model::read_mesh_file(cfg, p, "mesh")?;
    Ok(m.nodes.len() as f64)
}

/// Estimated peak memory and wall time of a command.
#[derive(Debug, Clone, PartialEq)]
pub struct Estimate {
    /// What is estimated (for messages).
    pub what: String,
    /// Peak resident memory (bytes).
    pub memory_bytes: f64,
    /// Wall time (s).
    pub seconds: f64,
    /// Bytes written to disk.
    pub disk_bytes: f64,
}

impl Estimate {
    /// Building the model of `kind`: the reduced model reduces the shell
    /// components (Craig–Bampton); the full model is assembled and factored.
    pub fn build(size: &ModelSize, c: &ModelConfig, kind: ModelKind) -> Self {
        let r = &c.reduction;
        let modes = (r.carrier_modes + r.ring_modes + r.system_modes) as f64;
        let n = size.full_dofs();
        let (memory_bytes, seconds) = match kind {
            ModelKind::Reduced => (
                BASE_BYTES + BYTES_PER_SHELL_DOF * size.shell_dofs + BYTES_PER_DOF_MODE * n * modes,
                SECONDS_PER_SHELL_DOF * size.shell_dofs * (1.0 + modes / 100.0),
            ),
            ModelKind::Full => (
                BASE_BYTES + BYTES_PER_FULL_DOF * n,
                SECONDS_PER_FULL_DOF * n,
            ),
        };
        Estimate {
            what: format!("building the {} model", kind.name()),
            memory_bytes,
            seconds,
            disk_bytes: 0.0,
        }
    }

    /// A modal solve for `modes` modes of the `kind` model (building included).
    pub fn modal(size: &ModelSize, c: &ModelConfig, kind: ModelKind, modes: usize) -> Self {
        let mut e = Self::build(size, c, kind);
        let m = modes as f64;
        let (bytes, secs) = match kind {
            ModelKind::Reduced => {
                let n = size.reduced_coords;
                (8.0 * n * n * 4.0, 1e-9 * n * n * n)
            }
            ModelKind::Full => {
                let n = size.full_dofs();
                (
                    BYTES_PER_DOF_MODE * n * 3.0 * m,
                    SECONDS_PER_FULL_DOF * n * 3.0 * m / 50.0,
                )
            }
        };
        e.what = format!("a modal solve of {} modes ({} model)", modes, kind.name());
        e.memory_bytes += bytes;
        e.seconds += secs;
        e
    }

    /// A modal solve of an `.inp` model with `dofs` free DOFs.
    pub fn fe_modal(dofs: usize, modes: usize) -> Self {
        let (n, m) = (dofs as f64, modes as f64);
        Estimate {
            what: format!("a modal solve of {modes} modes of {dofs} DOFs"),
            memory_bytes: BASE_BYTES + BYTES_PER_FULL_DOF * n + BYTES_PER_DOF_MODE * n * 3.0 * m,
            seconds: SECONDS_PER_FULL_DOF * n * (1.0 + 3.0 * m / 50.0),
            disk_bytes: 8.0 * n * m,
        }
    }

    /// A simulation with options `o` (building included): the time steps,
    /// the recorded channels (steps / output_every × channels) and the CSV
    /// files.
    pub fn simulate(size: &ModelSize, c: &ModelConfig, kind: ModelKind, o: &SimOptions) -> Self {
        let mut e = Self::build(size, c, kind);
        let steps = (o.duration_s / o.dt_s).ceil();
        let samples = steps / o.output_every as f64 + 1.0;
        let (bytes, per_step) = match kind {
            ModelKind::Reduced => {
                let n = size.reduced_coords;
                (8.0 * n * n * 6.0, SECONDS_PER_STEP_COORD2 * n * n)
            }
            ModelKind::Full => (0.0, SECONDS_PER_STEP_FULL_DOF * size.full_dofs()),
        };
        let harmonics = c.excitations.turbulence.harmonics as f64;
        e.what = format!(
            "a {} s simulation ({} model, {} steps, {} samples of {} channels)",
            o.duration_s,
            kind.name(),
            steps,
            samples,
            size.channels
        );
        // the rotor torque sampled on its grid for the whole run (simulate.rs)
        let torque_grid = 8.0 * (o.duration_s / crate::simulate::TORQUE_STEP_S + 2.0);
        e.memory_bytes += bytes
            + BYTES_PER_SAMPLE * samples * (size.channels + 1.0)
            + 48.0 * harmonics
            + torque_grid;
        e.seconds += steps * (per_step + 1e-9 * harmonics);
        e.disk_bytes = CSV_BYTES_PER_NUMBER * samples * (size.channels + 1.0) * 1.5;
        e
    }

    /// `k` simulations of which `parallel` run at once (sweeps,
    /// excitation studies): memory of the model once plus `parallel`
    /// records, time of `k / parallel` runs.
    pub fn parallel(single: &Estimate, build: &Estimate, k: usize, parallel: usize) -> Self {
        let p = parallel.clamp(1, k.max(1)) as f64;
        let run_bytes = (single.memory_bytes - build.memory_bytes).max(0.0);
        let run_secs = (single.seconds - build.seconds).max(0.0);
        Estimate {
            what: format!("{k} × {} on {p} thread(s)", single.what),
            memory_bytes: build.memory_bytes + p * run_bytes,
            seconds: build.seconds + (k as f64 / p).ceil() * run_secs,
            disk_bytes: single.disk_bytes * k as f64,
        }
    }

    /// Refuse above the memory limit; warn on stderr above [`WARN_SECONDS`].
    pub fn check(&self) -> Res<()> {
        self.within_limit()?;
        self.warn_if_long();
        Ok(())
    }

    /// Refuse above the memory limit (the message has the estimate and how
    /// to raise the limit).
    pub fn within_limit(&self) -> Res<()> {
        let limit = max_memory_bytes()?;
        if !(self.memory_bytes <= limit) {
            return Err(DrivetrainError::Config(format!(
                "{} needs about {} of memory, more than the limit of {} (set {MAX_MEMORY_ENV}, \
                 e.g. {MAX_MEMORY_ENV}=8G, to raise it; estimated time {})",
                self.what,
                bytes(self.memory_bytes),
                bytes(limit),
                seconds(self.seconds)
            )));
        }
        Ok(())
    }

    /// A warning on stderr when the time estimate exceeds [`WARN_SECONDS`].
    pub fn warn_if_long(&self) {
        if self.seconds > WARN_SECONDS {
            eprintln!(
                "warning: {} will take about {} and {} of memory{}",
                self.what,
                seconds(self.seconds),
                bytes(self.memory_bytes),
                if self.disk_bytes > 1e8 {
                    format!(", and write about {}", bytes(self.disk_bytes))
                } else {
                    String::new()
                }
            );
        }
    }
}

/// The memory limit (bytes): [`MAX_MEMORY_ENV`] or the default.
pub fn max_memory_bytes() -> Res<f64> {
    let Ok(v) = std::env::var(MAX_MEMORY_ENV) else {
        return Ok(DEFAULT_MAX_MEMORY_BYTES);
    };
    let t = v.trim();
    let (num, mul) = match t.char_indices().last() {
        Some((i, 'K' | 'k')) => (&t[..i], 1024.0),
        Some((i, 'M' | 'm')) => (&t[..i], 1024.0 * 1024.0),
        Some((i, 'G' | 'g')) => (&t[..i], 1024.0 * 1024.0 * 1024.0),
        _ => (t, 1.0),
    };
    match num.trim().parse::<f64>() {
        Ok(x) if x > 0.0 && x.is_finite() => Ok(x * mul),
        _ => Err(DrivetrainError::Config(format!(
            "{MAX_MEMORY_ENV} = `{v}`: expected a positive size such as 4G, 512M or 3000000000"
        ))),
    }
}

/// A byte count in short form (`1.2 GB`).
pub fn bytes(b: f64) -> String {
    if b >= 1e9 {
        format!("{:.1} GB", b / 1e9)
    } else {
        format!("{:.0} MB", (b / 1e6).max(1.0))
    }
}

/// A duration in short form (`45 s`, `12 min`, `3.5 h`).
pub fn seconds(s: f64) -> String {
    if s < 120.0 {
        format!("{:.0} s", s.max(1.0))
    } else if s < 7200.0 {
        format!("{:.0} min", s / 60.0)
    } else {
        format!("{:.1} h", s / 3600.0)
    }
}

/// The number of threads to use for `work` independent tasks: `requested`
/// (default: all) capped at the work and the machine's threads.
pub fn jobs(requested: Option<usize>, work: usize) -> usize {
    let machine = std::thread::available_parallelism().map_or(1, |n| n.get());
    requested
        .unwrap_or(machine)
        .min(machine)
        .min(work.max(1))
        .max(1)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::simulate::ExcitationSet;

    #[test]
    fn long_runs_are_refused_with_the_estimate() {
        let cfg = LoadedConfig::builtin().unwrap();
        let size = ModelSize::of(&cfg).unwrap();
        let mut o = SimOptions::from_config(&cfg.model, ExcitationSet::ALL);
        o.duration_s = 90000.0;
        let e = Estimate::simulate(&size, &cfg.model, ModelKind::Reduced, &o);
        let m = e.check().unwrap_err().to_string();
        assert!(m.contains("GB") && m.contains(MAX_MEMORY_ENV), "{m}");
        o.duration_s = 5.0;
        assert!(
            Estimate::simulate(&size, &cfg.model, ModelKind::Reduced, &o)
                .check()
                .is_ok()
        );
        assert_eq!(jobs(Some(100_000), 1), 1);
    }
}
