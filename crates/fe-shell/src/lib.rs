//! # fe-shell
//!
//! The eight-node degenerated (Ahmad-type) shell element of flexdrive, with
//! six DOF per node (`ux uy uz θx θy θz`, global axes), and structured mesh
//! generators for thin-walled gearbox parts.
//!
//! * [`element`]: [`ShellElement`], MITC assumed covariant strains
//!   (membrane and transverse shear; locking-free, exactly six zero-energy
//!   modes), Hughes–Brezzi-type drilling penalty, consistent mass with
//!   rotary inertia, constant or per-node thickness, isotropic material.
//!   Local DOF order: node-major `ux uy uz θx θy θz` in global axes, Abaqus
//!   S8 node order.
//! * [`from_mesh`]: [`elements_from_mesh`] turns the S8/S8R blocks of a
//!   [`fe_core::Mesh`] into elements (averaged nodal directors, separate
//!   directors across folds, thickness/material from `*SHELL SECTION`).
//! * [`generators`]: rectangle, annulus with optional pin holes, cylinder
//!   segment, full cylinder, two-plate carrier with radial webs or posts,
//!   mapped surface.
//! * [`model`]: constraints from node sets, parallel element matrices,
//!   assembly and modal analysis with timings.
//! * [`ccx`]: the minimal CalculiX deck writer and `.dat` parser of the
//!   cross-checks; [`problems`]: the literature benchmarks (Scordelis–Lo,
//!   pinched cylinder and hemisphere, twisted beam, Leissa plate) and the
//!   CalculiX cross-check models.
//!
//! Non-goals: nonlinearity, composites, stress recovery, rigid links (the
//! model builder's job).
//!
//! References: docs/theory/shells.md; Ahmad, Irons & Zienkiewicz (1970);
//! Bathe & Dvorkin (1986); Bucalem & Bathe (1993); MacNeal & Harder (1985);
//! Belytschko et al. (1985); Leissa (1969).
//!
//! ```
//! use fe_shell::generators::{cylinder, ShellProps};
//! let mesh = cylinder(0.75, 0.3, 16, 2, &ShellProps { thickness: 0.04, ..Default::default() })?;
//! let run = fe_shell::model::modal_analysis(&mesh, &["CLAMPED"], 4, Default::default(), 1)?;
//! assert_eq!(run.frequencies_hz.len(), 4);
//! # Ok::<(), fe_shell::ShellError>(())
//! ```
#![cfg_attr(
    not(test),
    deny(clippy::unwrap_used, clippy::expect_used, clippy::panic)
)]

pub mod ccx;
pub mod element;
pub mod error;
pub mod from_mesh;
pub mod generators;
pub mod model;
pub mod problems;
pub mod shape;

pub use element::{Formulation, ShellElement, ShellMaterial, ShellOptions, Thickness};
pub use error::{Result, ShellError};
pub use from_mesh::{BlockSelection, elements_from_mesh, elements_from_mesh_with};

/// The examples of the crate README, run as doctests (`cargo test --doc`).
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;
