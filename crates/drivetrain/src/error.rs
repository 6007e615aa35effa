//! Errors of the `drivetrain` crate.
use thiserror::Error;

/// Everything that can go wrong while building or analysing a model.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum DrivetrainError {
    /// Input file problem (already carries `file:line`).
    #[error(transparent)]
    Input(#[from] fe_io::InpError),
    /// Beam element problem.
    #[error(transparent)]
    Beam(#[from] fe_beam::BeamError),
    /// Shell element problem.
    #[error(transparent)]
    Shell(#[from] fe_shell::ShellError),
    /// Core (assembly, solver) problem.
    #[error(transparent)]
    Core(#[from] fe_core::CoreError),
    /// An invalid model description (carries `file:line` where known).
    #[error("{0}")]
    Config(String),
    /// A model-level problem.
    #[error("{0}")]
    Model(String),
}
