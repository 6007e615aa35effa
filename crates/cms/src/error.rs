//! Error type of the `cms` crate.

use thiserror::Error;

/// Every failure of the CMS crate, with the component, DOF or file offset
/// that caused it.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum CmsError {
    /// A failure in fe-core (factorization, eigen solver, dimensions).
    #[error("{context}: {source}")]
    Core {
        /// What was being done.
        context: String,
        /// The underlying error.
        #[source]
        source: fe_core::CoreError,
    },
    /// An invalid input (message names the DOF, node or option).
    #[error("invalid input: {0}")]
    Invalid(String),
    /// A DOF index outside the component.
    #[error("{what}: DOF {dof} is outside the component's {n} DOFs")]
    DofOutOfRange {
        /// Which list held it.
        what: &'static str,
        /// The offending index.
        dof: usize,
        /// Number of DOFs of the component.
        n: usize,
    },
    /// A multi-point constraint that cannot be applied.
    #[error("multi-point constraint {index} ({kind}): {message}")]
    Constraint {
        /// Index of the constraint in the list given.
        index: usize,
        /// `"RBE2"` or `"RBE3"`.
        kind: &'static str,
        /// What is wrong.
        message: String,
    },
    /// Reading or writing a reduced-component file failed.
    #[error("{path}: {message}")]
    File {
        /// File path.
        path: String,
        /// What is wrong (with byte offset for corrupt data).
        message: String,
    },
}

impl CmsError {
    /// Wrap an fe-core error with context.
    pub fn core(context: impl Into<String>) -> impl FnOnce(fe_core::CoreError) -> CmsError {
        let context = context.into();
        move |source| CmsError::Core { context, source }
    }
}

/// Result alias of this crate.
pub type Result<T, E = CmsError> = std::result::Result<T, E>;
