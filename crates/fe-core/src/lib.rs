//! # fe-core
//!
//! The shared finite-element core of flexdrive. Every other crate of the
//! workspace builds on it:
//!
//! * [`dof`]: the six nodal DOFs `ux uy uz θx θy θz` and the free-DOF
//!   numbering [`DofMap`] (fixed DOFs removed);
//! * [`element`]: the [`Element`] trait (matrices into caller buffers, global
//!   axes, node-major local DOF order);
//! * [`assembly`]: sparse assembly whose pattern is built once and whose
//!   values are refilled without reallocating;
//! * [`sparse`]: the [`CscMatrix`] exchange format;
//! * [`linalg`]: sparse Cholesky with symbolic reuse, LDLᵀ inertia (Sturm
//!   count), static solve;
//! * [`modal`]: the lowest eigenpairs of `K φ = ω² M φ` by shift-invert
//!   thick-restart Lanczos, with residual, orthogonality and Sturm checks;
//! * [`lumped`]: lumped masses/disks and 6×6 spring-dampers;
//! * [`mesh`]: the neutral mesh that input readers produce;
//! * [`input`]: bounded reads of input files; [`output`]: atomic output
//!   files and the output-folder policy; [`npy`]: streaming `.npy` output;
//! * [`signal`]: amplitude spectra, spectral lines and channel summaries;
//!   [`order`]: order spectra by computed-order tracking (resampling at
//!   uniform shaft-angle increments);
//! * [`quadrature`]: Gauss–Legendre rules of any order;
//! * [`vec3`]: cross, dot and norm of `[f64; 3]`; [`rng`]: the portable
//!   SplitMix64 generator;
//! * `interop` (features `nalgebra`, `sprs`): zero- or single-copy
//!   conversions of [`CscMatrix`] and of mode shapes to nalgebra,
//!   nalgebra-sparse and sprs types;
//! * the traits that the leaf crates implement: [`Substructure`] (cms'
//!   Craig–Bampton components), [`Excitation`] (wind-loads' aerodynamic
//!   torque, platform's base excitation), [`Integrator`] and
//!   [`SecondOrderSystem`] (newmark's schemes and systems).
//!
//! Units are SI throughout (m, kg, s, N, rad).
#![cfg_attr(
    not(test),
    deny(clippy::unwrap_used, clippy::expect_used, clippy::panic)
)]

pub mod assembly;
pub mod dof;
pub mod element;
pub mod error;
pub mod excitation;
pub mod input;
pub mod integrator;
#[cfg(any(feature = "nalgebra", feature = "sprs"))]
pub mod interop;
pub mod linalg;
pub mod lumped;
pub mod mesh;
pub mod modal;
pub mod npy;
pub mod order;
pub mod output;
#[cfg(feature = "plot")]
pub mod plot;
pub mod quadrature;
pub mod rng;
pub mod signal;
pub mod sparse;
pub mod spline;
pub mod substructure;
#[cfg(feature = "test-support")]
pub mod test_support;
pub mod vec3;

pub use assembly::{Assembler, MatrixKind};
pub use dof::{DOF_PER_NODE, Dof, DofMap, DofTerms, NodeDof};
pub use element::Element;
pub use error::{CoreError, Result};
pub use excitation::{Excitation, ExcitationContext, ExcitationSum};
pub use integrator::{ImplicitCoefficients, Integrator, SecondOrderSystem};
pub use lumped::{LumpedMass, SpringDamper};
pub use mesh::Mesh;
pub use sparse::CscMatrix;
pub use substructure::Substructure;

/// The examples of the crate README, run as doctests (`cargo test --doc`).
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;
