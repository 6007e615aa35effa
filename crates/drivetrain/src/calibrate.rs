//! Calibration of the parameters the paper does not state against its
//! Table 2 natural frequencies.
//!
//! Only the factors of `[calibration]` move (shaft diameters, bearing
//! stiffnesses of three groups, carrier and ring thickness, generator
//! torsional stiffness); every stated
//! value (gears, masses, inertias, mesh stiffness, turbine) stays fixed.
//! Objective: the largest relative error `max_i |f_i/f_i^paper − 1|` over
//! the first `n` modes paired by order, ties broken by the rms error.
//! Method: a compass (coordinate) search in the logarithm of the factors
//! with steps ×1.3, then ×1.14, ×1.07, … until the step is below ×1.01,
//! each factor kept within [1/3, 3]. Each evaluation builds the reduced
//! model and solves its eigenproblem (about 1 s); the search is
//! deterministic, so the same description and targets give the same
//! factors (`cargo xtask calibrate` writes them into the built-in file).
use crate::config::{CalibrationConfig, LoadedConfig};
use crate::error::DrivetrainError;
use crate::modal::modal;
use crate::model::Drivetrain;

/// Result of a calibration.
#[derive(Debug, Clone, PartialEq)]
pub struct Calibration {
    /// The factors found.
    pub factors: CalibrationConfig,
    /// Frequencies of the calibrated reduced model (Hz).
    pub frequencies_hz: Vec<f64>,
    /// Relative errors against the targets.
    pub errors: Vec<f64>,
    /// Model evaluations.
    pub evaluations: usize,
}

/// The first `targets.len()` natural frequencies of the reduced model of
/// `cfg` and their relative errors against `targets`.
pub fn frequencies_against(
    cfg: &LoadedConfig,
    targets: &[f64],
) -> Result<(Vec<f64>, Vec<f64>), DrivetrainError> {
    let dt = Drivetrain::build(cfg)?;
    let m = dt.reduced_model()?;
    let a = modal(&m, targets.len())?;
    let errors = a
        .frequencies_hz
        .iter()
        .zip(targets)
        .map(|(f, t)| f / t - 1.0)
        .collect();
    Ok((a.frequencies_hz, errors))
}

fn score(errors: &[f64]) -> (f64, f64) {
    let max = errors.iter().fold(0.0f64, |m, e| m.max(e.abs()));
    let rms = (errors.iter().map(|e| e * e).sum::<f64>() / errors.len().max(1) as f64).sqrt();
    (max, rms)
}

fn better(a: (f64, f64), b: (f64, f64)) -> bool {
    a.0 < b.0 - 1e-6 || ((a.0 - b.0).abs() <= 1e-6 && a.1 < b.1 - 1e-9)
}

/// Calibrate the factors of `cfg` against `targets` (Hz), starting from all
/// factors at 1 (so the result does not depend on an earlier calibration).
/// `log(msg)` receives one line per improvement.
pub fn calibrate(
    cfg: &LoadedConfig,
    targets: &[f64],
    log: &mut dyn FnMut(&str),
) -> Result<Calibration, DrivetrainError> {
    if targets.is_empty() {
        return Err(DrivetrainError::Config(
            "calibration: no target frequencies".into(),
        ));
    }
    let mut cur = cfg.clone();
    for i in 0..cur.model.calibration.as_pairs().len() {
        cur.model.calibration.set(i, 1.0);
    }
    let (mut freqs, mut errs) = frequencies_against(&cur, targets)?;
    let mut best = score(&errs);
    let mut evaluations = 1;
    log(&format!(
        "start: max error {:.2} %, rms {:.2} %",
        100.0 * best.0,
        100.0 * best.1
    ));
    let n_par = cur.model.calibration.as_pairs().len();
    let mut step = 1.3f64;
    while step > 1.01 {
        let mut improved = true;
        while improved {
            improved = false;
            for i in 0..n_par {
                for dir in [step, 1.0 / step] {
                    let mut trial = cur.clone();
                    let v = trial.model.calibration.as_pairs()[i].1 * dir;
                    if !(1.0 / 3.0..=3.0).contains(&v) {
                        continue;
                    }
                    trial.model.calibration.set(i, v);
                    let (f, e) = match frequencies_against(&trial, targets) {
                        Ok(x) => x,
                        Err(_) => continue,
                    };
                    evaluations += 1;
                    let s = score(&e);
                    if better(s, best) {
                        best = s;
                        cur = trial;
                        freqs = f;
                        errs = e;
                        improved = true;
                        log(&format!(
                            "{} = {:.4}: max error {:.2} %, rms {:.2} %",
                            cur.model.calibration.as_pairs()[i].0,
                            v,
                            100.0 * best.0,
                            100.0 * best.1
                        ));
                        break;
                    }
                }
            }
        }
        step = step.sqrt();
    }
    Ok(Calibration {
        factors: cur.model.calibration.clone(),
        frequencies_hz: freqs,
        errors: errs,
        evaluations,
    })
}

/// Rewrite the `[calibration]` values of a description's text in place
/// (comments and layout kept).
pub fn write_factors(text: &str, f: &CalibrationConfig) -> Result<String, DrivetrainError> {
    let mut out = String::with_capacity(text.len());
    let mut in_section = false;
    let mut seen = 0;
    for line in text.lines() {
        let t = line.trim_start();
        if t.starts_with('[') {
            in_section = t.starts_with("[calibration]");
        }
        let mut replaced = false;
        if in_section {
            for (name, v) in f.as_pairs() {
                if t.starts_with(name) && t[name.len()..].trim_start().starts_with('=') {
                    out.push_str(&format!("{name} = {v:.4}\n"));
                    replaced = true;
                    seen += 1;
                }
            }
        }
        if !replaced {
            out.push_str(line);
            out.push('\n');
        }
    }
    if seen != f.as_pairs().len() {
        return Err(DrivetrainError::Config(format!(
            "the description has {seen} of the {} calibration keys",
            f.as_pairs().len()
        )));
    }
    Ok(out)
}
