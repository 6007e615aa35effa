//! Error type of `fe-shell`.

use thiserror::Error;

/// Every failure `fe-shell` reports. Element errors name the element: its
/// user id and source location when it comes from a [`fe_core::Mesh`],
/// otherwise its node indices.
#[derive(Debug, Error, Clone, PartialEq)]
#[non_exhaustive]
pub enum ShellError {
    /// Zero, negative or non-finite shell thickness.
    #[error("{element}: thickness {thickness} m at local node {node} must be positive and finite")]
    BadThickness {
        /// Which element.
        element: String,
        /// Local node (1-based, Abaqus order).
        node: usize,
        /// The offending value (m).
        thickness: f64,
    },
    /// Material constants out of range.
    #[error("{element}: invalid material: {message}")]
    BadMaterial {
        /// Which element (or material name).
        element: String,
        /// What is wrong.
        message: String,
    },
    /// The director (shell normal) at a node cannot be computed or is not a
    /// usable unit vector (degenerate element edges, zero vector, NaN).
    #[error("{element}: director undefined at local node {node} ({message})")]
    DirectorUndefined {
        /// Which element.
        element: String,
        /// Local node (1-based, Abaqus order).
        node: usize,
        /// Detail.
        message: String,
    },
    /// A Jacobian determinant at an integration or tying point is not
    /// positive: the element is inverted, folded or too warped.
    #[error(
        "{element}: Jacobian determinant {det:.4e} ≤ 0 at (ξ, η, ζ) = ({xi:.4}, {eta:.4}, {zeta:.4}): inverted or warped element"
    )]
    NegativeJacobian {
        /// Which element.
        element: String,
        /// Natural coordinate ξ of the point.
        xi: f64,
        /// Natural coordinate η of the point.
        eta: f64,
        /// Natural coordinate ζ (thickness) of the point.
        zeta: f64,
        /// The determinant (m³).
        det: f64,
    },
    /// The mid-surface folds over itself (a self-crossing, "bow-tie"
    /// element): the mid-surface normals at two of its integration, tying or
    /// centre points make an angle of 90° or more, or one vanishes.
    #[error(
        "{element}: self-crossing (bow-tie) element: the mid-surface normal at (ξ, η) = ({xi:.4}, {eta:.4}) \
         opposes the normal at another integration point; check the node order (corners 1-4 around the \
         element, then the mid-side nodes 5-8)"
    )]
    SelfCrossing {
        /// Which element.
        element: String,
        /// Natural coordinate ξ of the point.
        xi: f64,
        /// Natural coordinate η of the point.
        eta: f64,
    },
    /// A coordinate is not finite.
    #[error("{element}: non-finite coordinate at local node {node}")]
    NonFiniteCoordinate {
        /// Which element.
        element: String,
        /// Local node (1-based).
        node: usize,
    },
    /// Mesh-level problem (missing section, material, node, wrong block type…).
    #[error("mesh: {0}")]
    Mesh(String),
    /// Invalid generator or option parameter.
    #[error("invalid parameter {name} = {value}: {reason}")]
    InvalidParameter {
        /// Parameter name.
        name: &'static str,
        /// Value given.
        value: f64,
        /// Why it is invalid.
        reason: &'static str,
    },
    /// An error from fe-core (assembly, solver).
    #[error(transparent)]
    Core(#[from] fe_core::CoreError),
    /// A reference problem ([`crate::problems`]) or a CalculiX result could
    /// not be set up or read.
    #[error("validation: {0}")]
    Validation(String),
}

impl ShellError {
    /// Replace the element description of an element error (used by
    /// [`crate::elements_from_mesh`] to name the user's element id and line).
    pub fn with_element(self, desc: &str) -> ShellError {
        match self {
            ShellError::BadThickness {
                node, thickness, ..
            } => ShellError::BadThickness {
                element: desc.to_string(),
                node,
                thickness,
            },
            ShellError::BadMaterial { message, .. } => ShellError::BadMaterial {
                element: desc.to_string(),
                message,
            },
            ShellError::DirectorUndefined { node, message, .. } => ShellError::DirectorUndefined {
                element: desc.to_string(),
                node,
                message,
            },
            ShellError::NegativeJacobian {
                xi, eta, zeta, det, ..
            } => ShellError::NegativeJacobian {
                element: desc.to_string(),
                xi,
                eta,
                zeta,
                det,
            },
            ShellError::SelfCrossing { xi, eta, .. } => ShellError::SelfCrossing {
                element: desc.to_string(),
                xi,
                eta,
            },
            ShellError::NonFiniteCoordinate { node, .. } => ShellError::NonFiniteCoordinate {
                element: desc.to_string(),
                node,
            },
            other => other,
        }
    }
}

/// Result alias of this crate.
pub type Result<T, E = ShellError> = std::result::Result<T, E>;
