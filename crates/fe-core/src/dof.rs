//! Degrees of freedom and their numbering.
//!
//! Every node of a flexdrive model carries six DOFs in global axes, in the
//! order `ux uy uz θx θy θz` (translations in m, rotations in rad). A
//! [`DofMap`] numbers the unconstrained ("free") DOFs consecutively; the
//! assembled matrices are expressed in that free numbering.

use crate::error::{CoreError, Result};

/// Number of DOFs carried by every node.
pub const DOF_PER_NODE: usize = 6;

/// One of the six nodal DOFs, in the fixed order used everywhere.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
#[repr(u8)]
pub enum Dof {
    /// Translation along global x (m).
    Ux = 0,
    /// Translation along global y (m).
    Uy = 1,
    /// Translation along global z (m).
    Uz = 2,
    /// Rotation about global x (rad).
    Rx = 3,
    /// Rotation about global y (rad).
    Ry = 4,
    /// Rotation about global z (rad).
    Rz = 5,
}

impl Dof {
    /// All six DOFs in order.
    pub const ALL: [Dof; 6] = [Dof::Ux, Dof::Uy, Dof::Uz, Dof::Rx, Dof::Ry, Dof::Rz];

    /// Index 0..6 of this DOF within a node.
    #[inline]
    pub fn index(self) -> usize {
        self as usize
    }

    /// DOF from its index 0..6 (`None` otherwise).
    pub fn from_index(i: usize) -> Option<Dof> {
        Dof::ALL.get(i).copied()
    }

    /// DOF from the Abaqus/CalculiX numbering 1..=6 (`None` otherwise).
    pub fn from_abaqus(i: usize) -> Option<Dof> {
        i.checked_sub(1).and_then(Dof::from_index)
    }

    /// Short name (`ux`, `uy`, `uz`, `theta_x`, `theta_y`, `theta_z`).
    pub fn name(self) -> &'static str {
        ["ux", "uy", "uz", "theta_x", "theta_y", "theta_z"][self.index()]
    }
}

/// Global (unconstrained) DOF index of a node's DOF: `6·node + dof`.
#[inline]
pub fn global_dof(node: usize, dof: Dof) -> usize {
    node * DOF_PER_NODE + dof.index()
}

/// Numbering of the free DOFs of a model with `n_nodes` nodes.
///
/// Build it with [`DofMap::new`], mark constrained DOFs with
/// [`DofMap::fix`], and call [`DofMap::renumber`] (done automatically by the
/// accessors when needed is *not* assumed: call it once after the last
/// `fix`). Free DOFs are numbered in increasing global order, so the
/// numbering is deterministic.
#[derive(Debug, Clone, PartialEq)]
pub struct DofMap {
    n_nodes: usize,
    fixed: Vec<bool>,
    /// global DOF -> free index, `usize::MAX` when constrained.
    free_of_global: Vec<usize>,
    /// free index -> global DOF.
    global_of_free: Vec<usize>,
}

const CONSTRAINED: usize = usize::MAX;

impl DofMap {
    /// A map with every DOF of `n_nodes` nodes free.
    pub fn new(n_nodes: usize) -> Self {
        let n = n_nodes * DOF_PER_NODE;
        DofMap {
            n_nodes,
            fixed: vec![false; n],
            free_of_global: (0..n).collect(),
            global_of_free: (0..n).collect(),
        }
    }

    /// Number of nodes.
    pub fn n_nodes(&self) -> usize {
        self.n_nodes
    }

    /// Number of global (unconstrained-numbering) DOFs, `6·n_nodes`.
    pub fn n_global(&self) -> usize {
        self.fixed.len()
    }

    /// Number of free DOFs.
    pub fn n_free(&self) -> usize {
        self.global_of_free.len()
    }

    /// Constrain one DOF of a node to zero. Call [`DofMap::renumber`] afterwards.
    pub fn fix(&mut self, node: usize, dof: Dof) -> Result<()> {
        if node >= self.n_nodes {
            return Err(CoreError::NodeOutOfRange {
                node,
                n_nodes: self.n_nodes,
            });
        }
        self.fixed[global_dof(node, dof)] = true;
        Ok(())
    }

    /// Constrain all six DOFs of a node.
    pub fn fix_node(&mut self, node: usize) -> Result<()> {
        for d in Dof::ALL {
            self.fix(node, d)?;
        }
        Ok(())
    }

    /// Whether a global DOF is constrained.
    pub fn is_fixed(&self, global: usize) -> bool {
        self.fixed.get(global).copied().unwrap_or(false)
    }

    /// Recompute the free numbering after constraints changed.
    pub fn renumber(&mut self) {
        self.global_of_free.clear();
        for (g, &fx) in self.fixed.iter().enumerate() {
            if fx {
                self.free_of_global[g] = CONSTRAINED;
            } else {
                self.free_of_global[g] = self.global_of_free.len();
                self.global_of_free.push(g);
            }
        }
    }

    /// Free index of a global DOF, `None` if constrained or out of range.
    #[inline]
    pub fn free_index(&self, global: usize) -> Option<usize> {
        match self.free_of_global.get(global) {
            Some(&i) if i != CONSTRAINED => Some(i),
            _ => None,
        }
    }

    /// Free index of `(node, dof)`.
    #[inline]
    pub fn free(&self, node: usize, dof: Dof) -> Option<usize> {
        self.free_index(global_dof(node, dof))
    }

    /// Global DOF of a free index.
    #[inline]
    pub fn global_of_free(&self, free: usize) -> usize {
        self.global_of_free[free]
    }

    /// All free DOFs as global indices, ascending.
    pub fn free_dofs(&self) -> &[usize] {
        &self.global_of_free
    }

    /// Expand a free-numbered vector to the global numbering (constrained DOFs = 0).
    pub fn expand(&self, free: &[f64]) -> Result<Vec<f64>> {
        if free.len() != self.n_free() {
            return Err(CoreError::Dimension {
                context: "DofMap::expand",
                expected: self.n_free(),
                got: free.len(),
            });
        }
        let mut out = vec![0.0; self.n_global()];
        for (i, &g) in self.global_of_free.iter().enumerate() {
            out[g] = free[i];
        }
        Ok(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbering_skips_fixed() {
        let mut m = DofMap::new(2);
        m.fix(0, Dof::Uy).unwrap();
        m.fix_node(1).unwrap();
        m.renumber();
        assert_eq!(m.n_free(), 5);
        assert_eq!(m.free(0, Dof::Ux), Some(0));
        assert_eq!(m.free(0, Dof::Uy), None);
        assert_eq!(m.free(0, Dof::Uz), Some(1));
        assert_eq!(m.free(1, Dof::Ux), None);
        assert_eq!(m.global_of_free(4), 5);
        let e = m.expand(&[1.0, 2.0, 3.0, 4.0, 5.0]).unwrap();
        assert_eq!(e[..6], [1.0, 0.0, 2.0, 3.0, 4.0, 5.0]);
    }

    #[test]
    fn out_of_range_is_error() {
        let mut m = DofMap::new(1);
        assert!(matches!(
            m.fix(3, Dof::Ux),
            Err(CoreError::NodeOutOfRange { node: 3, .. })
        ));
        assert_eq!(Dof::from_abaqus(6), Some(Dof::Rz));
        assert_eq!(Dof::from_abaqus(0), None);
    }
}
