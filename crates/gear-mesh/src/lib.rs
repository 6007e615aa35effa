//! # gear-mesh
//!
//! Helical gear meshes for flexible drive-train models: 6-DOF gears coupled
//! along the line of action, external and internal (ring–planet) meshes,
//! ISO 6336-1 time-varying mesh stiffness from the contact-line length, and
//! planetary mesh phasing. It reproduces the gear-mesh model of Li et al.
//! (2019) and makes it reusable for any gearbox.
//!
//! ## What is here
//! * [`geometry`]: involute helical gear and pair geometry (module, pressure
//!   and helix angles, hand, profile shift, radii, centre distance, `ε_α`,
//!   `ε_β`), validated with clear errors;
//! * [`kinematics`]: planetary (any member fixed) and parallel stages, member
//!   speeds, ratios, mesh and planet-pass frequencies;
//! * [`iso`]: ISO 6336-1 Method B single stiffness `c′` and `c_γα`, all
//!   correction factors documented;
//! * [`stiffness`]: the [`MeshStiffness`] trait and its models — `k(τ) = c′ L(τ)`
//!   with the helical contact-line length, constant, user table;
//! * [`phasing`]: mesh position from integrated angles, planetary mesh phases;
//! * [`alpha`]: the 12-entry coupling vector `α` (exact base-helix normal by
//!   default, or the paper's reference-helix form), plus the paper's scalar form;
//! * [`element`]: [`MeshElement`], `K = k(τ) α αᵀ`, implementing
//!   [`fe_core::Element`] (time-varying), with optional mesh damping, static
//!   transmission error and tooth separation;
//! * [`slices`]: [`SlicedMesh`], a mesh as `N` springs along the face width
//!   (Gauss–Legendre offsets and shares: unchanged total stiffness, tilting
//!   stiffness `k b²/12`) and the face load factor `K_Hβ` of its slice forces;
//! * [`stage`]: planetary (any member held, any planet angles, profile
//!   shifts or operating centre distance) and parallel stage builders that
//!   create the mesh elements with consistent hands, flanks, phasing and
//!   positions, and refuse non-coaxial or non-assemblable stages
//!   (`docs/theory/planetary-stage.md`);
//! * [`LumpedMesh`]: a mesh from a pressure angle, base radii and a
//!   line-of-action angle, for lumped models from the literature (example
//!   `planetary_lumped`);
//! * [`paper`]: the paper's 1.5 MW gearbox as a built-in sample (built with
//!   the stage builders);
//!
//! ## Non-goals
//! Tooth-contact analysis (loaded TE, micro-geometry, the elastic coupling
//! of neighbouring face slices), gyroscopic effects, the travelling ring contact of
//! orbiting planets (frozen carrier angle, as in the paper), bearings and
//! shafts (other crates).
//!
//! ## Conventions
//! SI units (m, rad, N, N/m); ISO 6336 intermediate values keep the
//! standard's units (mm·µm/N, N/(mm·µm)) and say so. Node DOFs
//! `ux uy uz θx θy θz` in global axes; gear axes along a common unit axis
//! (`+z` in the paper). Mesh position `τ` in mesh cycles, period 1.
//!
//! ## References
//! * `docs/theory/gear-mesh.md` of this repository (derivations, sources and
//!   checks); `validation/tools/gear_train_reference.py` (reference numbers).
//! * Li Z., Wen B., Wei K., Yang W., Peng Z., Zhang W. (2019) Flexible
//!   dynamic modeling and analysis of drive train for offshore floating wind
//!   turbine. Renewable Energy. doi:10.1016/j.renene.2019.06.116.
//! * ISO 6336-1:2006 (and :2019), Method B tooth stiffness; ISO 21771:2007.
//! * Parker R.G., Lin J. (2004) Mesh phasing relationships in planetary and
//!   epicyclic gears. J. Mech. Des. 126:365–370.
//! * Kahraman A. (1994) Planetary gear train dynamics. J. Mech. Des. 116:713–720.
//! * Velex P. (2012) On the modelling of spur and helical gear dynamic behaviour.
//!
//! ## Example
//! ```
//! use gear_mesh::paper::{paper_gearbox, PaperLayout};
//! use gear_mesh::MeshStiffness;
//! let g = paper_gearbox();
//! let pairs = g.pairs().unwrap();
//! let k = &pairs[0].stiffness; // sun–planet, k(τ) = c′ L(τ)
//! assert!((k.mean() / 6.38e9 - 1.0).abs() < 0.05);
//! let mut meshes = g.meshes(&PaperLayout::default()).unwrap();
//! meshes.set_positions(0.1, 0.1 * (1.0 + 123.0 / 27.0), 0.0, 0.0);
//! let alpha = meshes.elements[0].alpha();      // 12 entries
//! let k_now = meshes.elements[0].current_k();  // N/m
//! assert!(alpha.len() == 12 && k_now > 0.0);
//! ```
#![cfg_attr(
    not(test),
    deny(clippy::unwrap_used, clippy::expect_used, clippy::panic)
)]

pub mod alpha;
pub mod element;
pub mod error;
pub mod geometry;
pub mod iso;
pub mod kinematics;
pub mod paper;
pub mod phasing;
pub mod slices;
pub mod stage;
pub mod stiffness;
pub mod train;

pub use alpha::{
    Flank, HelixProjection, LumpedMesh, MeshKind, MeshLayout, MeshVector, mesh_vector,
};
pub use element::{MeshElement, ToothContact, TransmissionError};
pub use error::{GearError, Result};
pub use geometry::{GearKind, GearPair, GearParams, Hand, ModuleBasis, PairGeometry, PairKind};
pub use iso::{IsoOptions, IsoStiffness, iso_stiffness};
pub use kinematics::{GearTrain, Member, ParallelStage, PlanetarySpeeds, PlanetaryStage};
pub use phasing::{Driver, MeshPhase, PlanetaryPhasing, pitch_point_progress};
pub use slices::{FaceSlice, SlicedMesh, face_load_factor, face_slices};
pub use stage::{
    GearSpec, ParallelMember, ParallelMesh, ParallelParams, PlanetaryMeshes, PlanetaryNodes,
    PlanetaryParams, RingModel, Rotation, StagePair, StiffnessChoice, ToothForm,
};
pub use stiffness::{
    ConstantStiffness, ContactLineLength, ContactLineStiffness, MeshStiffness, StiffnessModel,
    TableStiffness,
};

/// The examples of the crate README, run as doctests (`cargo test --doc`).
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;
