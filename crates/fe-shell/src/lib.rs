//! # fe-shell
//!
//! The eight-node degenerated (Ahmad-type) shell element of flexdrive, with
//! six DOF per node (`ux uy uz θx θy θz`, global axes), and structured mesh
//! generators for thin-walled gearbox parts.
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
pub mod shape;
pub mod validation;

pub use element::{Formulation, ShellElement, ShellMaterial, ShellOptions, Thickness};
pub use error::{Result, ShellError};
pub use from_mesh::{BlockSelection, elements_from_mesh, elements_from_mesh_with};
