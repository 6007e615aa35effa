//! Error type of `gear-mesh`.

use thiserror::Error;

/// Every failure `gear-mesh` reports. Payloads name the gear, pair, mesh or
/// parameter so that a user can find the cause.
#[derive(Debug, Error, Clone, PartialEq)]
#[non_exhaustive]
pub enum GearError {
    /// A scalar parameter is out of its admissible range.
    #[error("{context}: parameter `{name}` = {value} is invalid: {reason}")]
    InvalidParameter {
        /// Where (gear, pair or model name).
        context: String,
        /// Parameter name (field name of the parameter struct).
        name: &'static str,
        /// Offending value (SI units of that field).
        value: f64,
        /// Why it is rejected.
        reason: &'static str,
    },
    /// The two gears of a pair do not fit together (module, pressure angle,
    /// helix angle or hand).
    #[error("pair {pair}: gears do not mate: {reason}")]
    Mismatch {
        /// Pair name.
        pair: String,
        /// What differs.
        reason: String,
    },
    /// The geometry of a pair is impossible (interference, tip inside the
    /// base circle, contact ratio below one, internal gear too small, ...).
    #[error("pair {pair}: {reason}")]
    Geometry {
        /// Pair name.
        pair: String,
        /// What is wrong, with the numbers.
        reason: String,
    },
    /// A planetary stage violates an assembly or kinematic condition.
    #[error("planetary stage: {reason}")]
    Planetary {
        /// What is wrong, with the numbers.
        reason: String,
    },
    /// A stage (planetary or parallel) cannot be built as described.
    #[error("stage {stage}: {reason}")]
    Stage {
        /// Stage name.
        stage: String,
        /// What is wrong, with the numbers.
        reason: String,
    },
    /// A user stiffness table is malformed.
    #[error("stiffness table, entry {index}: {reason}")]
    Table {
        /// Index of the offending entry.
        index: usize,
        /// What is wrong.
        reason: String,
    },
    /// The mesh layout (centres, radii, axis) of a mesh element is inconsistent.
    #[error("mesh {mesh}: layout: {reason}")]
    Layout {
        /// Mesh element id.
        mesh: usize,
        /// What is wrong, with the numbers.
        reason: String,
    },
    /// A caller buffer has the wrong length.
    #[error("mesh {mesh}: buffer `{what}` has {got} entries, expected {expected}")]
    Buffer {
        /// Mesh element id.
        mesh: usize,
        /// Which buffer.
        what: &'static str,
        /// Expected length.
        expected: usize,
        /// Actual length.
        got: usize,
    },
}

/// Result alias of this crate.
pub type Result<T, E = GearError> = std::result::Result<T, E>;

/// Check that `value` is finite and strictly positive.
pub(crate) fn positive(context: &str, name: &'static str, value: f64) -> Result<()> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(GearError::InvalidParameter {
            context: context.to_string(),
            name,
            value,
            reason: "must be finite and > 0",
        })
    }
}

/// Check that `value` is finite.
pub(crate) fn finite(context: &str, name: &'static str, value: f64) -> Result<()> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(GearError::InvalidParameter {
            context: context.to_string(),
            name,
            value,
            reason: "must be finite",
        })
    }
}

/// Check that `lo <= value <= hi` (finite).
pub(crate) fn in_range(
    context: &str,
    name: &'static str,
    value: f64,
    lo: f64,
    hi: f64,
    reason: &'static str,
) -> Result<()> {
    if value.is_finite() && value >= lo && value <= hi {
        Ok(())
    } else {
        Err(GearError::InvalidParameter {
            context: context.to_string(),
            name,
            value,
            reason,
        })
    }
}
