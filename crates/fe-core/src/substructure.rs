//! The [`Substructure`] trait: a reduced component (e.g. Craig–Bampton).
//!
//! Sketch from the foundation issue; the CMS issue finishes it.

use crate::error::Result;
use crate::sparse::CscMatrix;

/// A component reduced to a few generalized coordinates, some of which are
/// physical interface DOFs kept for connection.
pub trait Substructure: Send + Sync {
    /// Global DOF indices (6·node + dof in the component's own node
    /// numbering) of the interface DOFs kept physical, in reduced order.
    fn interface_dofs(&self) -> &[usize];

    /// Number of reduced coordinates (interface DOFs + modal coordinates).
    fn n_reduced(&self) -> usize;

    /// Reduced stiffness (symmetric, `n_reduced²`).
    fn reduced_stiffness(&self) -> &CscMatrix;

    /// Reduced mass (symmetric positive definite, `n_reduced²`).
    fn reduced_mass(&self) -> &CscMatrix;

    /// Recover the component's full free-DOF displacement from reduced coordinates.
    fn recover(&self, reduced: &[f64]) -> Result<Vec<f64>>;
}
