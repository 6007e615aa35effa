//! `flexdrive._native.Model`: a loaded description with its drive train
//! and linear models built once, on first use, and the analyses of the
//! command line on it (the same checks first, the same JSON documents).
use std::path::PathBuf;
use std::sync::OnceLock;

use drivetrain::config::LoadedConfig;
use drivetrain::model::cache::ReductionCache;
use drivetrain::model::{Drivetrain, LinearModel, ModelKind};
use drivetrain::simulate::{ExcitationSet, SimOptions};
use drivetrain::summary::SimOverrides;
use numpy::{PyArray1, PyArray2};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use crate::{json_text, progress_bar, py_err, to_py};

/// A drive-train model loaded from a built-in name or a TOML description.
#[pyclass(frozen, module = "flexdrive._native")]
pub struct Model {
    cfg: LoadedConfig,
    /// Where the reduced model's reductions are cached.
    cache: ReductionCache,
    drivetrain: OnceLock<Drivetrain>,
    /// The reduced and the full linear model.
    linear: [OnceLock<LinearModel>; 2],
}

/// `model="reduced"|"full"`.
fn model_kind(name: &str) -> PyResult<ModelKind> {
    match name {
        "reduced" => Ok(ModelKind::Reduced),
        "full" => Ok(ModelKind::Full),
        _ => Err(py_err(format!(
            "model = `{name}`: expected \"reduced\" or \"full\""
        ))),
    }
}

/// The names of the built-in descriptions.
#[pyfunction]
pub fn builtin_models() -> Vec<&'static str> {
    drivetrain::config::BUILTINS.iter().map(|b| b.0).collect()
}

impl Model {
    /// The drive train, built on first use.
    fn drivetrain(&self) -> Result<&Drivetrain, drivetrain::DrivetrainError> {
        if let Some(dt) = self.drivetrain.get() {
            return Ok(dt);
        }
        let dt = Drivetrain::build(&self.cfg)?.with_cache(self.cache.clone());
        Ok(self.drivetrain.get_or_init(|| dt))
    }

    /// The linear model `kind` (Craig–Bampton reduced or full), built on
    /// first use.
    fn linear(&self, kind: ModelKind) -> Result<&LinearModel, drivetrain::DrivetrainError> {
        let slot = &self.linear[usize::from(kind == ModelKind::Full)];
        if let Some(m) = slot.get() {
            return Ok(m);
        }
        let m = self.drivetrain()?.model(kind)?;
        // as the command line: unusable cache entries (rebuilt) on stderr
        for p in &m.cache.problems {
            eprintln!("warning: {p}");
        }
        Ok(slot.get_or_init(|| m))
    }
}

#[pymethods]
impl Model {
    /// Load a built-in description by name (`builtin_models()`) or a TOML
    /// description file, validated as by the command line. `cache`: keep
    /// the Craig–Bampton reductions in `cache_dir` (default: the command
    /// line's folder, `~/.cache/flexdrive/reductions`).
    #[staticmethod]
    #[pyo3(signature = (source, cache = true, cache_dir = None))]
    fn load(
        py: Python<'_>,
        source: PathBuf,
        cache: bool,
        cache_dir: Option<PathBuf>,
    ) -> PyResult<Self> {
        let cfg = py
            .detach(|| LoadedConfig::load(Some(&source)))
            .map_err(to_py)?;
        let cache = match cache_dir.or_else(ReductionCache::default_dir) {
            Some(d) if cache => ReductionCache::Dir(d),
            _ => ReductionCache::Off,
        };
        Ok(Model {
            cfg,
            cache,
            drivetrain: OnceLock::new(),
            linear: [OnceLock::new(), OnceLock::new()],
        })
    }

    /// Where the description came from (`<built-in NAME>` or the path).
    #[getter]
    fn source(&self) -> &str {
        &self.cfg.source
    }

    /// The rated rotor speed of the description (rpm).
    #[getter]
    fn rated_rpm(&self) -> f64 {
        self.cfg.model.turbine.rated_rotor_speed_rpm
    }

    /// The description as TOML (without comments).
    fn to_toml(&self) -> PyResult<String> {
        self.cfg.model.to_toml().map_err(to_py)
    }

    /// The lowest `n` modes of model `model`: a dict with `frequencies`
    /// (Hz), `shapes` (n × kept DOFs), `shape_dofs` (6·node + direction of
    /// each column), `dofs` and `summary` (the JSON document as text).
    #[pyo3(signature = (n = 12, model = "reduced"))]
    fn modal<'py>(&self, py: Python<'py>, n: i64, model: &str) -> PyResult<Bound<'py, PyDict>> {
        if !(1..=100_000).contains(&n) {
            return Err(py_err(format!("n = {n}: outside 1 … 100000")));
        }
        let (n, kind) = (n as usize, model_kind(model)?);
        let (a, index) = py
            .detach(|| {
                drivetrain::api::check_modal(&self.cfg, &[kind], n)?;
                let lm = self.linear(kind)?;
                let a = drivetrain::api::modal(lm, n, "n =")?;
                let index: Vec<usize> = lm.index.keys().copied().collect();
                Ok::<_, drivetrain::DrivetrainError>((a, index))
            })
            .map_err(to_py)?;
        let summary = drivetrain::summary::modal_json(&[&a]).map_err(to_py)?;
        let d = PyDict::new(py);
        d.set_item("model", kind.name())?;
        d.set_item("dofs", a.dofs)?;
        d.set_item("frequencies", PyArray1::from_slice(py, &a.frequencies_hz))?;
        let shapes = PyArray2::from_vec2(py, &a.shapes).map_err(|e| py_err(e.to_string()))?;
        d.set_item("shapes", shapes)?;
        d.set_item("shape_dofs", PyArray1::from_vec(py, index))?;
        d.set_item("summary", json_text(&summary)?)?;
        Ok(d)
    }

    /// The gear-train document at rotor speed `rpm` (default: rated), as
    /// JSON text.
    #[pyo3(signature = (rpm = None))]
    fn gears(&self, py: Python<'_>, rpm: Option<f64>) -> PyResult<String> {
        let rpm = rpm.unwrap_or(self.cfg.model.turbine.rated_rotor_speed_rpm);
        drivetrain::checks::positive("rpm", rpm, 1000.0).map_err(py_err)?;
        let dt = py.detach(|| self.drivetrain()).map_err(to_py)?;
        json_text(&drivetrain::summary::gears_json(dt, rpm))
    }

    /// Simulate under `excitation` (`all` or names joined by commas): a
    /// dict with `time` (s), `names`, `channels` (one array per name) and
    /// `summary` (the JSON document as text).
    /// `None` keeps the description's duration (s), time step (s), rotor
    /// speed (rpm), turbulence seed and mean wind speed (m/s).
    /// `openfast` (a `.out`/`.outb` path) drives the run by an OpenFAST
    /// output from file time `start` (s) to its end or for `duration`;
    /// `excitation` then defaults to `tvms` (the only one allowed).
    /// `tooth_contact`: `linear`, `separation` or `backlash:<m>`.
    /// `modal_cutoff`: keep the reduced model's system modes below this
    /// multiple of the highest mesh frequency (with static-correction modes
    /// for the dropped ones), `"none"` for every mode; `None` keeps the
    /// description's `simulation.modal_cutoff`.
    #[pyo3(signature = (excitation = None, duration = None, dt = None, rpm = None,
        seed = None, wind = None, model = "reduced", progress = false, openfast = None,
        start = 0.0, tooth_contact = "linear", modal_cutoff = None))]
    #[allow(clippy::too_many_arguments)]
    fn simulate<'py>(
        &self,
        py: Python<'py>,
        excitation: Option<&str>,
        duration: Option<f64>,
        dt: Option<f64>,
        rpm: Option<f64>,
        seed: Option<i128>,
        wind: Option<f64>,
        model: &str,
        progress: bool,
        openfast: Option<PathBuf>,
        start: f64,
        tooth_contact: &str,
        modal_cutoff: Option<Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let kind = model_kind(model)?;
        let default = if openfast.is_some() { "tvms" } else { "all" };
        let set = ExcitationSet::parse(excitation.unwrap_or(default)).map_err(to_py)?;
        let seed = seed
            .map(|s| {
                u64::try_from(s).map_err(|_| py_err(format!("seed = {s}: outside 0 … 2^64 − 1")))
            })
            .transpose()?;
        let given = SimOverrides {
            duration_s: duration,
            dt_s: dt,
            rpm,
            seed,
            mean_wind_m_s: wind,
        };
        let mut o = match &openfast {
            None => {
                let mut o = SimOptions::from_config(&self.cfg.model, set);
                given.apply(&mut o);
                o
            }
            Some(f) => py
                .detach(|| {
                    drivetrain::api::openfast_options(
                        &self.cfg,
                        set,
                        f,
                        (start, duration),
                        dt,
                        &given,
                    )
                })
                .map_err(to_py)?,
        };
        o.tooth_contact =
            drivetrain::simulate::ToothContact::parse(tooth_contact).map_err(to_py)?;
        if let Some(c) = modal_cutoff {
            o.modal_cutoff = match c.extract::<f64>() {
                Ok(v) => Some(v),
                Err(_) => {
                    let text: String = c.extract().map_err(|_| {
                        py_err("modal_cutoff: give a number or \"none\"".to_string())
                    })?;
                    drivetrain::simulate::parse_modal_cutoff(&text).map_err(to_py)?
                }
            };
        }
        let run = py
            .detach(|| {
                drivetrain::api::check_simulation(&self.cfg, kind, &o)?;
                let dt = self.drivetrain()?;
                let lm = self.linear(kind)?;
                let bar = progress_bar(
                    progress,
                    format!("simulating {} s ({})", o.duration_s, kind.name()),
                );
                let run = drivetrain::api::simulate(dt, lm, &o, &mut |f| {
                    bar.set_position((f * 1000.0) as u64)
                });
                bar.finish_and_clear();
                run
            })
            .map_err(to_py)?;
        let summary = json_text(&run.summary)?;
        let r = run.result;
        let d = PyDict::new(py);
        d.set_item("time", PyArray1::from_vec(py, r.times))?;
        d.set_item("names", PyList::new(py, &r.names)?)?;
        let channels: Vec<_> = r
            .channels
            .into_iter()
            .map(|c| PyArray1::from_vec(py, c))
            .collect();
        d.set_item("channels", PyList::new(py, channels)?)?;
        d.set_item("summary", summary)?;
        Ok(d)
    }

    /// Sweep the rotor speeds `rpm` (`start:end:step`) of the reduced
    /// model into the folder `folder` (its `speeds/` files); the results of
    /// every speed as JSON text (a list, ascending speeds).
    #[pyo3(signature = (rpm, excitation, duration, skip, dt, jobs, folder, progress = false))]
    fn sweep(
        &self,
        py: Python<'_>,
        rpm: &str,
        excitation: &str,
        duration: f64,
        skip: f64,
        dt: Option<f64>,
        jobs: Option<usize>,
        folder: PathBuf,
        progress: bool,
    ) -> PyResult<String> {
        let range = drivetrain::studies::RpmRange::parse(rpm, 0.25).map_err(to_py)?;
        let set = ExcitationSet::parse(excitation).map_err(to_py)?;
        if jobs == Some(0) {
            return Err(py_err("jobs = 0: expected a whole number ≥ 1"));
        }
        let mut o = SimOptions::from_config(&self.cfg.model, set);
        o.duration_s = duration;
        o.skip_s = skip;
        if let Some(v) = dt {
            o.dt_s = v;
        }
        let results = py
            .detach(|| self.run_sweep(&o, &range.speeds(), jobs, &folder, progress))
            .map_err(to_py)?;
        json_text(&results)
    }
}

impl Model {
    /// The checks of `sweep` then the sweep itself, as `drivetrain sweep`
    /// runs them (one shard, nothing to resume in a fresh folder).
    fn run_sweep(
        &self,
        o: &SimOptions,
        speeds: &[f64],
        jobs: Option<usize>,
        folder: &std::path::Path,
        progress: bool,
    ) -> Result<Vec<drivetrain::studies::SpeedResult>, drivetrain::DrivetrainError> {
        use drivetrain::studies::{collect, sweep};
        let jobs = drivetrain::limits::jobs(jobs, speeds.len());
        drivetrain::api::check_sweep(&self.cfg, o, speeds, speeds.len(), jobs)?;
        let key = drivetrain::fingerprint::RunKey::new(&self.cfg.model, o)?;
        let dt = self.drivetrain()?;
        let lm = self.linear(ModelKind::Reduced)?;
        let bar = progress_bar(progress, format!("sweeping {} speeds", speeds.len()));
        let res = sweep(dt, lm, o, &key, speeds, folder, jobs, (0, 1), false, &|f| {
            bar.set_position((f * 1000.0) as u64)
        });
        bar.finish_and_clear();
        res?;
        collect(&[folder.to_path_buf()])
    }
}
