//! Error type of the `newmark` crate.

use fe_core::CoreError;
use thiserror::Error;

/// Every failure `newmark` reports. Payloads name the parameter, DOF, step
/// and time so that a user can find the cause.
#[derive(Debug, Error, Clone, PartialEq)]
#[non_exhaustive]
pub enum NewmarkError {
    /// A parameter is outside its admissible range.
    #[error("invalid parameter {name} = {value}: {reason}")]
    InvalidParameter {
        /// Parameter name (e.g. `"dt"`, `"hht alpha"`).
        name: &'static str,
        /// The offending value.
        value: f64,
        /// What the admissible range is.
        reason: String,
    },
    /// Dimensions of two operands do not agree.
    #[error("dimension mismatch in {context}: expected {expected}, got {got}")]
    Dimension {
        /// Where the mismatch was found.
        context: &'static str,
        /// Expected size.
        expected: usize,
        /// Actual size.
        got: usize,
    },
    /// A state entry became NaN or infinite.
    #[error("non-finite {quantity} at DOF {dof}, step {step}, t = {time} s")]
    NonFinite {
        /// `"displacement"`, `"velocity"` or `"acceleration"`.
        quantity: &'static str,
        /// Index of the first offending DOF (system numbering).
        dof: usize,
        /// Step number (1 = first step after the initial state).
        step: usize,
        /// Time (s) of the state in which the value appeared.
        time: f64,
    },
    /// A displacement exceeded the divergence limit.
    #[error(
        "diverged: |u[{dof}]| = {value:e} exceeds the limit {limit:e} at step {step}, t = {time} s"
    )]
    Diverged {
        /// Index of the DOF with the largest displacement magnitude.
        dof: usize,
        /// Its value (system units).
        value: f64,
        /// The configured limit.
        limit: f64,
        /// Step number.
        step: usize,
        /// Time (s).
        time: f64,
    },
    /// A system or integrator failed inside a step.
    #[error("step {step} at t = {time} s: {source}")]
    Step {
        /// Step number.
        step: usize,
        /// Start time of the step (s).
        time: f64,
        /// The underlying error.
        #[source]
        source: CoreError,
    },
    /// An error from fe-core (factorizations, dimensions, ...).
    #[error(transparent)]
    Core(#[from] CoreError),
}

/// Result alias of this crate.
pub type Result<T, E = NewmarkError> = std::result::Result<T, E>;

pub(crate) fn check_len(context: &'static str, expected: usize, got: usize) -> Result<()> {
    if expected != got {
        return Err(NewmarkError::Dimension {
            context,
            expected,
            got,
        });
    }
    Ok(())
}

pub(crate) fn core_len(context: &'static str, expected: usize, got: usize) -> fe_core::Result<()> {
    if expected != got {
        return Err(CoreError::Dimension {
            context,
            expected,
            got,
        });
    }
    Ok(())
}
