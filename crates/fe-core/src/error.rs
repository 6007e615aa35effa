//! Error type of `fe-core`.

use thiserror::Error;

/// Every failure `fe-core` reports. Payloads name the element, node, DOF or
/// iteration so that a user can find the cause.
#[derive(Debug, Error, Clone, PartialEq)]
#[non_exhaustive]
pub enum CoreError {
    /// An element reported a problem while computing its matrices.
    #[error("element {element}: {message}")]
    Element {
        /// Element id (user numbering when known, else the index).
        element: usize,
        /// What is wrong.
        message: String,
    },
    /// A node index is out of range of the DOF map.
    #[error("node index {node} is out of range (the model has {n_nodes} nodes)")]
    NodeOutOfRange {
        /// Offending node index.
        node: usize,
        /// Number of nodes in the map.
        n_nodes: usize,
    },
    /// A problem with one DOF of one node (`node 12 θz: …`).
    #[error("node {node} {dof}: {message}")]
    Dof {
        /// Node index.
        node: usize,
        /// The DOF.
        dof: crate::dof::Dof,
        /// What is wrong.
        message: String,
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
    /// A matrix that must be positive definite is not (Cholesky failed).
    #[error("{what} is not positive definite (Cholesky failed{detail})")]
    NotPositiveDefinite {
        /// Which matrix.
        what: &'static str,
        /// Additional detail, such as the shift used.
        detail: String,
    },
    /// A free DOF has no mass (a zero or negative mass diagonal); `dof` is
    /// `free DOF <index>` from the matrix-level solver and `node 12 θz`
    /// once a [`crate::DofMap`] names it ([`crate::DofMap::name_dofs`]).
    #[error(
        "{dof} has no mass (mass diagonal {value}): massless DOFs are not supported, give them inertia or condense them out"
    )]
    MasslessDof {
        /// The DOF, by name where known.
        dof: String,
        /// Its free index.
        index: usize,
        /// Its mass diagonal entry.
        value: f64,
    },
    /// The model has no free DOFs left after constraints.
    #[error("the model has no free degrees of freedom")]
    NoFreeDofs,
    /// An iterative method hit its iteration cap.
    #[error("{method} did not converge after {iterations} iterations: {detail}")]
    NotConverged {
        /// Name of the method.
        method: &'static str,
        /// Iterations performed.
        iterations: usize,
        /// What did not converge (e.g. how many of the wanted pairs, largest residual).
        detail: String,
    },
    /// The Sturm-sequence check found that the eigen solver missed modes.
    #[error(
        "Sturm check failed: {expected} eigenvalues lie below {bound_hz:.6} Hz but {found} were found"
    )]
    MissedModes {
        /// Count of eigenvalues below the bound, from the LDLᵀ inertia.
        expected: usize,
        /// Count the solver returned below the bound.
        found: usize,
        /// The frequency bound used for the count.
        bound_hz: f64,
    },
    /// A non-finite value was found.
    #[error("non-finite value in {context} at index {index}")]
    NonFinite {
        /// Where.
        context: &'static str,
        /// Index of the entry.
        index: usize,
    },
    /// Invalid argument (message says which and why).
    #[error("invalid argument: {0}")]
    InvalidArgument(String),
    /// An output folder cannot be written (policy of [`crate::output`]).
    #[error("{flag} {path}: {reason}")]
    Output {
        /// The command-line flag that named the folder (`--out`, `--vtk`).
        flag: String,
        /// The folder or file.
        path: std::path::PathBuf,
        /// What is wrong (with the operating-system message for I/O).
        reason: String,
    },
    /// An error from the linear-algebra backend.
    #[error("linear algebra backend: {0}")]
    Backend(String),
    /// A load (excitation) could not be evaluated at a time.
    #[error("load {name} at t = {time_s} s: {source}")]
    Load {
        /// Name of the load or excitation.
        name: String,
        /// Time (s).
        time_s: f64,
        /// What failed.
        #[source]
        source: Box<CoreError>,
    },
}

/// Result alias of this crate.
pub type Result<T, E = CoreError> = std::result::Result<T, E>;
