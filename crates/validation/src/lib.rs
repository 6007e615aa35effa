//! # flexdrive-validation
//!
//! The validation suite of flexdrive, run by `cargo xtask validate`: the
//! case files `validation/cases/<case>/case.toml` ([`case`]), the runners
//! that compute each case's quantities from the workspace's crates, and the
//! registry [`RUNNERS`] through which a case's `runner = "<crate>/<name>"`
//! is dispatched ([`run`]).
//!
//! A runner is a plain function of a [`CaseContext`] (the case folder, the
//! runner name and the settings of the run, such as the folder for the
//! report's plots) returning the computed [`Quantities`] or a typed
//! [`ValidationError`]; there is no global state. The crate is not
//! published: the leaf crates and `drivetrain` keep their public problem
//! builders, and only this crate (used by xtask and its own tests) reads
//! case files.
#![cfg_attr(
    not(test),
    deny(clippy::unwrap_used, clippy::expect_used, clippy::panic)
)]

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

pub mod case;
mod error;
mod input;
mod runners;

pub use error::{ErrorKind, ValidationError, error_chain};

/// The quantities a runner computed, by the names the case's `[[check]]`s
/// refer to (units in the name, e.g. `f1_hz`).
pub type Quantities = BTreeMap<String, f64>;

/// What a runner is given: the case and the settings of the run.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct CaseContext {
    /// The case folder (holds `case.toml` and the case's other files).
    pub case_dir: PathBuf,
    /// The runner name of the case (`<crate>/<name>`).
    pub runner: String,
    /// Where runners write the plots of the report (`None`: no plots).
    pub plot_dir: Option<PathBuf>,
}

impl CaseContext {
    /// The context of the case in `case_dir` run by `runner`, without plots.
    pub fn new(case_dir: impl Into<PathBuf>, runner: impl Into<String>) -> Self {
        CaseContext {
            case_dir: case_dir.into(),
            runner: runner.into(),
            plot_dir: None,
        }
    }

    /// The same context with the report plots written into `dir`.
    pub fn with_plot_dir(mut self, dir: impl Into<PathBuf>) -> Self {
        self.plot_dir = Some(dir.into());
        self
    }

    /// `kind` as the [`ValidationError`] of this case.
    pub fn error(&self, kind: ErrorKind) -> ValidationError {
        ValidationError {
            case: self.case_dir.clone(),
            runner: self.runner.clone(),
            kind: Box::new(kind),
        }
    }

    /// A runner's result with its error tagged by this case.
    pub(crate) fn tag<T>(&self, r: Result<T, ErrorKind>) -> Result<T, ValidationError> {
        r.map_err(|k| self.error(k))
    }

    /// The file `name` of the case folder.
    pub(crate) fn file(&self, name: impl AsRef<Path>) -> PathBuf {
        self.case_dir.join(name)
    }
}

/// A validation runner: its name (`<crate>/<name>`, as in `case.toml`) and
/// the function that computes a case's quantities.
#[derive(Debug, Clone, Copy)]
pub struct Runner {
    /// The runner name.
    pub name: &'static str,
    /// Compute the case's quantities.
    pub run: fn(&CaseContext) -> Result<Quantities, ValidationError>,
}

/// Every runner of the suite.
pub const RUNNERS: &[Runner] = runners::ALL;

/// The runner named `name`, if any.
pub fn find(name: &str) -> Option<&'static Runner> {
    RUNNERS.iter().find(|r| r.name == name)
}

/// Run the case of `ctx` with the runner named `ctx.runner`
/// ([`ErrorKind::UnknownRunner`] when there is none).
pub fn run(ctx: &CaseContext) -> Result<Quantities, ValidationError> {
    match find(&ctx.runner) {
        Some(r) => (r.run)(ctx),
        None => Err(ctx.error(ErrorKind::UnknownRunner)),
    }
}

/// Run every case under `cases_dir` whose runner starts with `prefix/` and
/// return a description of each failed check or failed runner (empty: all
/// passed). Errors when no case matched, so that a test over a renamed
/// folder cannot pass vacuously, or when a `case.toml` cannot be read.
pub fn check_all(cases_dir: &Path, prefix: &str) -> Result<Vec<String>, ErrorKind> {
    let mut failures = Vec::new();
    let mut matched = 0usize;
    for dir in case::case_dirs(cases_dir, None)? {
        let c = case::load(&dir)?;
        if !c.runner.starts_with(&format!("{prefix}/")) {
            continue;
        }
        matched += 1;
        match run(&CaseContext::new(&dir, c.runner.as_str())) {
            Err(e) => failures.push(error_chain(&e)),
            Ok(values) => {
                for o in case::evaluate(&c, &values) {
                    if !o.pass {
                        failures.push(format!(
                            "{}: {} = {:?}, reference {} ± {}{} (error {:.3e})",
                            dir.display(),
                            o.check.quantity,
                            o.computed,
                            o.check.reference,
                            o.check.tolerance,
                            if o.check.relative { " (rel)" } else { "" },
                            o.error
                        ));
                    }
                }
            }
        }
    }
    if matched == 0 {
        return Err(ErrorKind::input(format!(
            "no validation case with runner prefix {prefix}/ in {}",
            cases_dir.display()
        )));
    }
    Ok(failures)
}
