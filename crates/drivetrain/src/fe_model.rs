//! Finite-element models built from a neutral [`Mesh`] (an `.inp` file):
//! beams (B31, B32) from `fe-beam`, shells (S8, S8R) from `fe-shell`,
//! boundary conditions from `*BOUNDARY`.
//!
//! Nodes that no element references carry no stiffness or mass; their six
//! DOFs are constrained (and reported in [`FeModel::orphan_nodes`]) so
//! that the matrices stay non-singular.
use std::path::Path;

use fe_core::mesh::Mesh;
use fe_core::modal::{ModalOptions, ModalResult, solve_modes};
use fe_core::{Assembler, CscMatrix, DofMap, Element, MatrixKind};

use crate::error::DrivetrainError;

/// An assembled-ready FE model.
pub struct FeModel {
    /// The mesh it came from.
    pub mesh: Mesh,
    /// Free-DOF numbering (boundary conditions and orphan nodes removed).
    pub dofs: DofMap,
    /// Elements (beams, shells).
    pub elements: Vec<Box<dyn Element>>,
    /// User ids of nodes no element references (their DOFs are held).
    pub orphan_nodes: Vec<u64>,
    /// Warnings from reading the input.
    pub warnings: Vec<String>,
}

impl std::fmt::Debug for FeModel {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("FeModel")
            .field("nodes", &self.mesh.nodes.len())
            .field("elements", &self.elements.len())
            .field("free_dofs", &self.dofs.n_free())
            .finish()
    }
}

impl FeModel {
    /// Read an `.inp` file and build the model.
    pub fn from_inp(path: &Path) -> Result<Self, DrivetrainError> {
        let read = fe_io::read_inp(path)?;
        let warnings = read.warnings.iter().map(|w| w.to_string()).collect();
        let mut model = Self::from_mesh(read.mesh)?;
        model.warnings = warnings;
        Ok(model)
    }

    /// Build beam and shell elements and the DOF map of a mesh.
    pub fn from_mesh(mesh: Mesh) -> Result<Self, DrivetrainError> {
        let mut elements: Vec<Box<dyn Element>> = Vec::new();
        for b in fe_beam::beams_from_mesh(&mesh)?.beams {
            elements.push(Box::new(b));
        }
        if mesh.blocks.iter().any(|b| !b.kind.is_beam()) {
            for s in fe_shell::elements_from_mesh(&mesh, fe_shell::BlockSelection::AllShells)? {
                elements.push(Box::new(s));
            }
        }
        if elements.is_empty() {
            return Err(DrivetrainError::Model("the mesh has no elements".into()));
        }
        let n = mesh.nodes.len();
        let mut used = vec![false; n];
        for e in &elements {
            for &i in e.nodes() {
                if let Some(u) = used.get_mut(i) {
                    *u = true;
                }
            }
        }
        let mut dofs = DofMap::new(n);
        let mut orphan_nodes = Vec::new();
        for (i, u) in used.iter().enumerate() {
            if !u {
                dofs.fix_node(i)?;
                orphan_nodes.push(mesh.nodes[i].id);
            }
        }
        for bc in &mesh.boundary {
            let i = mesh.node_index(bc.node).ok_or_else(|| {
                DrivetrainError::Model(format!(
                    "{}: boundary condition on missing node {}",
                    bc.loc, bc.node
                ))
            })?;
            for &d in &bc.dofs {
                dofs.fix(i, d)?;
            }
        }
        dofs.renumber();
        if dofs.n_free() == 0 {
            return Err(DrivetrainError::Core(fe_core::CoreError::NoFreeDofs));
        }
        Ok(FeModel {
            mesh,
            dofs,
            elements,
            orphan_nodes,
            warnings: Vec::new(),
        })
    }

    /// Element references for assembly.
    pub fn element_refs(&self) -> Vec<&dyn Element> {
        self.elements.iter().map(|e| e.as_ref()).collect()
    }

    /// Assemble stiffness and mass on the free DOFs.
    pub fn assemble(&self) -> Result<(CscMatrix, CscMatrix), DrivetrainError> {
        let elems = self.element_refs();
        let asm = Assembler::new(&self.dofs, &elems)?;
        let k = asm.assemble(&elems, MatrixKind::Stiffness)?;
        let m = asm.assemble(&elems, MatrixKind::Mass)?;
        Ok((k, m))
    }

    /// The lowest `modes` eigenpairs.
    pub fn modal(&self, modes: usize) -> Result<ModalResult, DrivetrainError> {
        let (k, m) = self.assemble()?;
        Ok(solve_modes(&k, &m, &ModalOptions::with_modes(modes))
            .map_err(|e| self.dofs.name_dofs(e))?)
    }
}
