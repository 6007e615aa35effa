//! Errors of `fe-beam`.
use thiserror::Error;

/// What can go wrong when building beam-type elements.
#[derive(Debug, Error, Clone, PartialEq)]
#[non_exhaustive]
pub enum BeamError {
    /// The two end nodes coincide.
    #[error("element {element}: zero length (coincident end nodes)")]
    ZeroLength {
        /// Element id.
        element: u64,
    },
    /// The orientation vector is parallel to the beam axis.
    #[error("element {element}: orientation vector {orientation:?} is parallel to the beam axis")]
    OrientationParallel {
        /// Element id.
        element: u64,
        /// The vector given.
        orientation: [f64; 3],
    },
    /// Non-physical section property.
    #[error("invalid beam section: {0}")]
    InvalidSection(String),
    /// Non-physical material property.
    #[error("invalid material: {0}")]
    InvalidMaterial(String),
    /// A mesh-level problem (missing section, material or node), with the source location.
    #[error("{location}: {message}")]
    Mesh {
        /// `file:line` of the offending item.
        location: String,
        /// What is wrong.
        message: String,
    },
    /// An error of fe-core (DOF map, assembly, eigensolver).
    #[error(transparent)]
    Core(#[from] fe_core::CoreError),
}
