//! # fe-io
//!
//! Input and output of flexdrive models:
//!
//! * [`read_inp`] / [`parse_inp`]: a reader for the subset of the
//!   Abaqus/CalculiX `.inp` format flexdrive's users have (`*NODE`,
//!   `*ELEMENT` of types B31, B32, S8, S8R, `*NSET`/`*ELSET` with lists and
//!   `GENERATE`, `*MATERIAL`/`*ELASTIC`/`*DENSITY`, `*BEAM SECTION`
//!   (CIRC, PIPE, RECT and the orientation line), `*BEAM GENERAL SECTION`,
//!   `*SHELL SECTION`, `*BOUNDARY`, `*STEP`/`*FREQUENCY`/`*STATIC`,
//!   `*INCLUDE`) into fe-core's neutral [`Mesh`], with checks that name the
//!   file and line of every problem;
//! * [`read_msh`] / [`parse_msh`]: Gmsh MSH 4.1 ASCII meshes (8-node
//!   quadrangles as S8 shells, lines as beams, physical groups as named sets),
//!   with [`assign_shell_section`] for the section an MSH file cannot carry;
//! * [`write_inp`]: the writer whose output the reader reads back to the same
//!   mesh (see [`canonicalize`]);
//! * [`write_vtu`]: VTK `.vtu` export of a mesh with nodal vector fields
//!   (mode shapes, displacements) for ParaView.
//!
//! Goals: never panic on any input (fuzzed), one-line errors
//! `file:line: message`, linear-time parsing (a 100k-node file in well under
//! a second in release). Non-goals: the full Abaqus language (parts,
//! assemblies, instances, `*PARAMETER`, loads, output requests are skipped
//! with a warning or rejected), solid elements, element-geometry checks that
//! need element math (negative Jacobians belong to the element crates).
//!
//! References: Abaqus Keywords Reference Guide (keyword syntax, `*BEAM
//! SECTION` data lines, B32/S8 node order); CalculiX CrunchiX User's Manual
//! §6–7 (input deck format, 132-character lines); VTK File Formats (XML
//! `UnstructuredGrid`, cell types 3, 21, 23).
//!
//! ```
//! let text = "*NODE\n1, 0, 0, 0\n2, 1, 0, 0\n*ELEMENT, TYPE=B31, ELSET=SHAFT\n1, 1, 2\n\
//!             *MATERIAL, NAME=STEEL\n*ELASTIC\n210e9, 0.3\n*DENSITY\n7850\n\
//!             *BEAM SECTION, ELSET=SHAFT, MATERIAL=STEEL, SECTION=CIRC\n0.05\n0, 1, 0\n";
//! let r = fe_io::parse_inp(text, "shaft.inp").unwrap();
//! assert_eq!(r.mesh.nodes.len(), 2);
//! assert!(fe_io::parse_inp("*NODE\n1, 0, nan, 0\n", "bad.inp")
//!     .unwrap_err()
//!     .to_string()
//!     .starts_with("bad.inp:2:"));
//! ```
#![cfg_attr(
    not(test),
    deny(clippy::unwrap_used, clippy::expect_used, clippy::panic)
)]

mod check;
mod error;
mod msh;
mod reader;
mod vtu;
mod writer;

use std::io::Write as _;
use std::path::Path;

pub use check::{COINCIDENT_TOL, PARALLEL_TOL};
pub use error::{InpError, Warning};
pub use fe_core::mesh::{Mesh, SourceLoc};
pub use msh::{assign_shell_section, assign_shell_section_to, parse_msh, read_msh};
pub use reader::{
    DEFAULT_GENERAL_SHEAR_COEFFICIENT, MAX_INCLUDE_DEPTH, MAX_SET_WORK, ReadResult, parse_inp,
    parse_inp_bytes, read_inp,
};
pub use vtu::{NodalField, vtk_cell_type, vtu_string, write_vtu};
pub use writer::{canonicalize, inp_string, strip_locations, write_inp};

/// Write `bytes` to `path` atomically: a temporary file beside it, then a
/// rename (readers never see a half-written file).
pub(crate) fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), InpError> {
    let name = path.display().to_string();
    let io = |source| InpError::Io {
        loc: SourceLoc {
            file: name.clone(),
            line: 0,
        },
        action: "write",
        path: name.clone(),
        source,
    };
    let mut tmp = path.as_os_str().to_owned();
    tmp.push(format!(".tmp{}", std::process::id()));
    let tmp = std::path::PathBuf::from(tmp);
    let r = (|| {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
        std::fs::rename(&tmp, path)
    })();
    if r.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    r.map_err(io)
}

/// The examples of the crate README, run as doctests (`cargo test --doc`).
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;
