//! Error type of `wind-loads`.

use thiserror::Error;

/// Every failure `wind-loads` reports, with the context needed to find the
/// cause (parameter name, time, file and line).
#[derive(Debug, Error, Clone, PartialEq)]
#[non_exhaustive]
pub enum WindError {
    /// A parameter is out of its physical range.
    #[error("invalid parameter {name} = {value}: {reason}")]
    InvalidParameter {
        /// Parameter name (with unit).
        name: &'static str,
        /// Offending value.
        value: f64,
        /// Why it is invalid.
        reason: String,
    },
    /// A wind speed is zero, negative or not finite.
    #[error("wind speed {value} m/s at t = {time} s is not positive{origin}")]
    NonPositiveWind {
        /// Wind speed (m/s).
        value: f64,
        /// Time (s), NaN when not applicable.
        time: f64,
        /// Where the value came from (e.g. ` (wind.csv:12)`), may be empty.
        origin: String,
    },
    /// A wind speed lies outside the cut-in / cut-out range and the turbine
    /// is configured to reject it ([`crate::OutsideRange::Error`]).
    #[error(
        "wind speed {value} m/s at t = {time} s is outside the operating range [{cut_in}, {cut_out}] m/s{origin}"
    )]
    OutsideOperatingRange {
        /// Wind speed (m/s).
        value: f64,
        /// Cut-in wind speed (m/s).
        cut_in: f64,
        /// Cut-out wind speed (m/s).
        cut_out: f64,
        /// Time (s), NaN when not applicable.
        time: f64,
        /// Where the value came from, may be empty.
        origin: String,
    },
    /// A malformed CSV input.
    #[error("{source_name}:{line}: {message}")]
    Csv {
        /// File name (or `"<string>"`).
        source_name: String,
        /// 1-based line number.
        line: usize,
        /// What is wrong.
        message: String,
    },
    /// A time outside the span of a tabulated series.
    #[error("time {time} s is outside the wind series [{start}, {end}] s")]
    TimeOutOfRange {
        /// Requested time (s).
        time: f64,
        /// First time of the series (s).
        start: f64,
        /// Last time of the series (s).
        end: f64,
    },
    /// Reading a file failed.
    #[error("cannot read {path}: {message}")]
    Io {
        /// File path.
        path: String,
        /// The operating-system message.
        message: String,
    },
    /// A malformed input table (e.g. `paper_tables.toml`).
    #[error("input table: {0}")]
    Table(String),
    /// An error from `fe-core`.
    #[error(transparent)]
    Core(#[from] fe_core::CoreError),
}

/// Result alias of this crate.
pub type Result<T, E = WindError> = std::result::Result<T, E>;

impl From<WindError> for fe_core::CoreError {
    fn from(e: WindError) -> Self {
        match e {
            WindError::Core(c) => c,
            other => fe_core::CoreError::InvalidArgument(other.to_string()),
        }
    }
}

/// Check that `value` is finite and > 0.
pub(crate) fn positive(name: &'static str, value: f64) -> Result<()> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(WindError::InvalidParameter {
            name,
            value,
            reason: "must be finite and > 0".into(),
        })
    }
}

/// Check that `value` is finite.
pub(crate) fn finite(name: &'static str, value: f64) -> Result<()> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(WindError::InvalidParameter {
            name,
            value,
            reason: "must be finite".into(),
        })
    }
}
