//! # fe-beam
//!
//! Shaft-line elements for flexdrive, usable on their own with `fe-core`:
//!
//! * [`TimoshenkoBeam`]: the 3-D two-node Timoshenko beam (shear
//!   deformation and rotary inertia; 12×12 stiffness and consistent mass,
//!   docs/theory/beams.md, after Przemieniecki, *Theory of Matrix Structural
//!   Analysis*, 1968, and Friedman & Kosmatka, Comput. Struct. 47, 1993);
//! * [`BeamSection`]: solid circle, pipe, rectangle and general sections,
//!   with Cowper's (1966) shear coefficients;
//! * [`LumpedMass`]: a rigid disk or lumped mass with a 3×3 inertia tensor
//!   at a node (gears, hubs, generator rotor);
//! * [`SpringDamper`]: a linear 6×6 spring-damper between two nodes or from
//!   a node to ground (bearings, couplings, supports);
//! * [`beams_from_mesh`]: the B31/B32 blocks of a neutral `fe_core::Mesh`
//!   as beam elements.
//!
//! Non-goals: geometric nonlinearity, gyroscopic terms (left to the rotor
//! model), warping torsion, tapered elements (use several elements).
//!
//! Every element implements [`fe_core::Element`] with the node-major local
//! DOF order `[ux1 uy1 uz1 θx1 θy1 θz1, ux2 …]` in global axes, SI units.
#![cfg_attr(
    not(test),
    deny(clippy::unwrap_used, clippy::expect_used, clippy::panic)
)]

mod beam;
mod error;
mod lumped;
mod mesh;
pub mod problems;
mod section;

pub use beam::{BeamMaterial, TimoshenkoBeam};
pub use error::BeamError;
pub use lumped::{LumpedMass, SpringDamper};
pub use mesh::{BeamModel, beams_from_mesh};
pub use section::BeamSection;

/// The examples of the crate README, run as doctests (`cargo test --doc`).
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;
