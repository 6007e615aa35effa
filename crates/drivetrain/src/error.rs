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
    /// A platform-motion or OpenFAST-file problem (reading or writing).
    #[error(transparent)]
    Platform(#[from] platform::PlatformError),
    /// Core (assembly, solver) problem.
    #[error(transparent)]
    Core(#[from] fe_core::CoreError),
    /// The time integration failed (a load that cannot be evaluated, a
    /// singular system, divergence), with the step and time.
    #[error("time integration: {0}")]
    Simulation(#[source] newmark::NewmarkError),
    /// A gear-train problem of a stage or pair (geometry, kinematics).
    #[error("{context}: {source}")]
    Gear {
        /// Where (the stage's key, e.g. `stages.stage1`).
        context: String,
        /// The gear-mesh error.
        #[source]
        source: gear_mesh::GearError,
    },
    /// A Craig–Bampton reduction or assembly problem of a component.
    #[error("{context}: {source}")]
    Reduction {
        /// Which component or level (e.g. `stages.stage1.carrier reduction`).
        context: String,
        /// The cms error.
        #[source]
        source: cms::CmsError,
    },
    /// An invalid model description (carries `file:line` where known).
    #[error("{0}")]
    Config(String),
    /// A model-level problem.
    #[error("{0}")]
    Model(String),
}
