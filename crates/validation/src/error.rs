//! The errors of the validation runners.
use std::path::PathBuf;

/// A validation case that could not be run: the case folder, the runner
/// named in its `case.toml`, and what went wrong ([`ErrorKind`], also the
/// error's [`source`](std::error::Error::source)).
#[derive(Debug, thiserror::Error)]
#[error("case {}: runner `{runner}` failed", case.display())]
pub struct ValidationError {
    /// The case folder (`validation/cases/<case>`).
    pub case: PathBuf,
    /// The runner name (`<crate>/<name>`).
    pub runner: String,
    /// What went wrong (boxed: the error stays small on the `Ok` path).
    #[source]
    pub kind: Box<ErrorKind>,
}

/// What went wrong in a validation case.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ErrorKind {
    /// No runner of the registry has the case's runner name.
    #[error("no runner of this name")]
    UnknownRunner,
    /// A file of the case could not be read.
    #[error("cannot read {}", path.display())]
    Read {
        /// The file.
        path: PathBuf,
        /// The operating-system error.
        #[source]
        source: std::io::Error,
    },
    /// A file (or folder) for the report could not be written.
    #[error("cannot write {}", path.display())]
    Write {
        /// The file or folder.
        path: PathBuf,
        /// The operating-system error.
        #[source]
        source: std::io::Error,
    },
    /// A TOML file of the case is malformed.
    #[error("cannot parse {}", path.display())]
    Parse {
        /// The file.
        path: PathBuf,
        /// The parser's error.
        #[source]
        source: Box<toml::de::Error>,
    },
    /// A table of a TOML file does not have the fields a runner needs.
    #[error("{}: [{table}]", path.display())]
    Section {
        /// The file.
        path: PathBuf,
        /// The table.
        table: String,
        /// The deserializer's error.
        #[source]
        source: Box<toml::de::Error>,
    },
    /// A case input is missing or out of range (what and where).
    #[error("input: {0}")]
    Input(String),
    /// A computed result does not have the form the checks need (e.g. no
    /// spectral line, no rigid mode).
    #[error("result: {0}")]
    Result(String),
    /// An error of fe-core.
    #[error(transparent)]
    Core(#[from] fe_core::CoreError),
    /// An error of fe-beam.
    #[error(transparent)]
    Beam(#[from] fe_beam::BeamError),
    /// An error of fe-io.
    #[error(transparent)]
    Inp(#[from] fe_io::InpError),
    /// An error of fe-shell.
    #[error(transparent)]
    Shell(#[from] fe_shell::ShellError),
    /// An error of gear-mesh.
    #[error(transparent)]
    Gear(#[from] gear_mesh::GearError),
    /// An error of newmark.
    #[error(transparent)]
    Newmark(#[from] newmark::NewmarkError),
    /// An error of wind-loads.
    #[error(transparent)]
    Wind(#[from] wind_loads::WindError),
    /// An error of platform.
    #[error(transparent)]
    Platform(#[from] platform::PlatformError),
    /// An error of cms.
    #[error(transparent)]
    Cms(#[from] cms::CmsError),
    /// An error of drivetrain.
    #[error(transparent)]
    Drivetrain(#[from] drivetrain::DrivetrainError),
}

impl ErrorKind {
    /// [`ErrorKind::Input`] with `message`.
    pub(crate) fn input(message: impl Into<String>) -> Self {
        ErrorKind::Input(message.into())
    }

    /// [`ErrorKind::Result`] with `message`.
    pub(crate) fn result(message: impl Into<String>) -> Self {
        ErrorKind::Result(message.into())
    }
}

/// `error` and its sources, joined by `: ` (what `cargo xtask validate`
/// prints and writes into the report).
pub fn error_chain(error: &dyn std::error::Error) -> String {
    let mut s = error.to_string();
    let mut src = error.source();
    while let Some(e) = src {
        s.push_str(": ");
        s.push_str(&e.to_string());
        src = e.source();
    }
    s
}
