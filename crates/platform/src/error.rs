//! Error type of `platform`.

use thiserror::Error;

/// Every failure `platform` reports, with context (parameter, file:line,
/// channel, node, time).
#[derive(Debug, Error, Clone, PartialEq)]
#[non_exhaustive]
pub enum PlatformError {
    /// A parameter is out of its valid range.
    #[error("invalid parameter {name} = {value}: {reason}")]
    InvalidParameter {
        /// Parameter name (with unit).
        name: &'static str,
        /// Offending value.
        value: f64,
        /// Why it is invalid.
        reason: String,
    },
    /// A malformed input file (CSV or OpenFAST `.out`).
    #[error("{source_name}:{line}: {message}")]
    Parse {
        /// File name (or `"<string>"`).
        source_name: String,
        /// 1-based line number (0 when the whole file is concerned).
        line: usize,
        /// What is wrong.
        message: String,
    },
    /// A channel is missing from an OpenFAST output.
    #[error("{source_name}: no channel {channel:?} (available: {available})")]
    MissingChannel {
        /// File name.
        source_name: String,
        /// Requested channel.
        channel: String,
        /// Comma-separated list of channels present.
        available: String,
    },
    /// A unit that cannot be converted to SI.
    #[error(
        "{source_name}: channel {channel:?} has unit {unit:?}, which cannot be converted to SI"
    )]
    UnknownUnit {
        /// File name.
        source_name: String,
        /// Channel name.
        channel: String,
        /// Unit string as read.
        unit: String,
    },
    /// A time outside the span of a tabulated series.
    #[error("time {time} s is outside the series {what} [{start}, {end}] s")]
    TimeOutOfRange {
        /// Which series.
        what: String,
        /// Requested time (s).
        time: f64,
        /// First time (s).
        start: f64,
        /// Last time (s).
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
    /// Inconsistent model data for the base excitation (sizes, nodes).
    #[error("base excitation: {0}")]
    Model(String),
    /// An error from `fe-core`.
    #[error(transparent)]
    Core(#[from] fe_core::CoreError),
}

/// Result alias of this crate.
pub type Result<T, E = PlatformError> = std::result::Result<T, E>;

impl From<PlatformError> for fe_core::CoreError {
    fn from(e: PlatformError) -> Self {
        match e {
            PlatformError::Core(c) => c,
            other => fe_core::CoreError::InvalidArgument(other.to_string()),
        }
    }
}

/// Check that `value` is finite.
pub(crate) fn finite(name: &'static str, value: f64) -> Result<()> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(PlatformError::InvalidParameter {
            name,
            value,
            reason: "must be finite".into(),
        })
    }
}
