//! # cms — Craig–Bampton component mode synthesis for flexdrive
//!
//! Condenses flexible components (carrier, ring gear, shafts) to a few
//! hundred coordinates while keeping the gear, bearing and torque nodes
//! physical (docs/theory/craig-bampton.md; Craig & Bampton, AIAA J. 6(7):1313, 1968).
//!
//! * [`craig_bampton`]: reduction of a sparse component `(K, M, boundary
//!   DOFs)` — static constraint modes from one sparse Cholesky of `K_ii`
//!   with a block right-hand side, fixed-interface modes from fe-core's
//!   modal solver by count or cut-off, reduced matrices, recovery; Guyan as
//!   the zero-mode case. Implements fe-core's [`fe_core::Substructure`].
//! * [`mpc`]: RBE2 (rigid spider) and RBE3 (interpolation link) from one
//!   6-DOF reference node to a set of component nodes, applied by
//!   transformation so the reference node becomes a coordinate.
//! * [`system`]: assembly of reduced substructures, beams and point elements
//!   into one reduced system with a DOF map; parallel reduction.
//! * [`io`]: a versioned, checksummed binary file format for reduced
//!   components.
//! * [`verify`]: full-versus-reduced checks (frequencies, static, recovery).
//! * [`synthetic`]: a 3-D frame lattice used by tests, validation and the
//!   benchmark (cms depends on fe-core only).
//!
//! # Example
//! ```no_run
//! use cms::synthetic::{FrameProps, Lattice};
//! use cms::{CbOptions, ConstrainedComponent, CraigBampton, Mpc, Rbe3};
//! use fe_core::{DofMap, Substructure};
//!
//! # fn main() -> Result<(), Box<dyn std::error::Error>> {
//! // a component: K, M on the free DOFs of a DofMap, with node positions
//! let lat = Lattice::new([4, 4, 8], 0.1, &FrameProps::default())?;
//! let mut dofs = DofMap::new(lat.coords.len());
//! for n in lat.layer(0) {
//!     dofs.fix_node(n)?;
//! }
//! dofs.renumber();
//! let (k, m) = lat.assemble(&dofs)?;
//! // tie the top face to one 6-DOF reference node (a bearing seat)
//! let link = Mpc::Rbe3(Rbe3 { reference: [0.15, 0.15, 0.8], nodes: lat.layer(7), weights: None });
//! let cc = ConstrainedComponent::new(&k, &m, &dofs, &lat.coords, &[link])?;
//! let boundary = cc.reference_dofs(0).ok_or("no reference")?;
//! // Craig–Bampton with 30 fixed-interface modes, save for reuse
//! let cb = CraigBampton::reduce(&cc.k, &cc.m, &boundary, &CbOptions::with_modes(30))?;
//! assert_eq!(cb.n_reduced(), 36);
//! cms::save(&cb, &cms::ComponentMeta::default(), std::path::Path::new("top.fdxcms"))?;
//! // full displacements from reduced coordinates
//! let x = vec![0.0; cb.n_reduced()];
//! let u = cc.expand(&cb.recover(&x)?)?;
//! # let _ = u;
//! # Ok(())
//! # }
//! ```
//!
//! Non-goals: nonlinear or geometric-stiffness reduction, free-interface
//! (Rubin/MacNeal) methods, residual flexibility, automatic interface
//! detection.
//!
//! Units: SI (m, kg, s, N, rad).
#![cfg_attr(
    not(test),
    deny(clippy::unwrap_used, clippy::expect_used, clippy::panic)
)]

pub mod craig_bampton;
pub mod error;
pub mod io;
pub mod mpc;
pub mod sparse_ops;
pub mod synthetic;
pub mod system;
pub mod verify;

pub use craig_bampton::{CbOptions, CraigBampton, ModeSelection, ReductionStats};
pub use error::{CmsError, Result};
pub use io::{ComponentMeta, load, save};
pub use mpc::{ConstrainedComponent, Mpc, Rbe2, Rbe3};
pub use system::{Part, ReducedSystem, ReductionJob, reduce_all};

/// The examples of the crate README, run as doctests (`cargo test --doc`).
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;
