//! Degrees of freedom and their numbering.
//!
//! Every node of a flexdrive model carries six DOFs in global axes, in the
//! order `ux uy uz θx θy θz` (translations in m, rotations in rad). A
//! [`DofMap`] numbers the unconstrained ("free") DOFs consecutively; the
//! assembled matrices are expressed in that free numbering.
//!
//! Constraints handled before assembly:
//! * fixed DOFs ([`DofMap::fix`], [`DofMap::fix_everywhere`], and
//!   [`DofMap::make_planar`] for planar models in the xy plane);
//! * offset rigid links ([`DofMap::add_rigid_link`], RBE2-like): a
//!   dependent node follows a master node rigidly (small rotations),
//!   `u_s = u_m + θ_m × (x_s − x_m)`, `θ_s = θ_m`. The dependent DOFs are no
//!   coordinates; [`crate::Assembler`] assembles `Tᵀ K_e T` directly
//!   (exact, no penalty), and master DOFs may be fixed (their terms drop);
//!   `docs/theory/planetary-stage.md` §7.
//!
//! Errors that concern one DOF name it as `node 12 θz` ([`NodeDof`]).

use std::collections::BTreeMap;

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

    /// Short name (`ux`, `uy`, `uz`, `theta_x`, `theta_y`, `theta_z`), for
    /// channel and file names.
    pub fn name(self) -> &'static str {
        ["ux", "uy", "uz", "theta_x", "theta_y", "theta_z"][self.index()]
    }

    /// Symbol for messages (`ux`, `uy`, `uz`, `θx`, `θy`, `θz`); also the
    /// [`std::fmt::Display`] form.
    pub fn symbol(self) -> &'static str {
        ["ux", "uy", "uz", "θx", "θy", "θz"][self.index()]
    }
}

impl std::fmt::Display for Dof {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.symbol())
    }
}

/// One DOF of one node, displayed as `node 12 θz` (node index as used by
/// the model and the [`DofMap`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct NodeDof {
    /// Node index.
    pub node: usize,
    /// DOF of that node.
    pub dof: Dof,
}

impl NodeDof {
    /// The node DOF of a global DOF index `6·node + dof`.
    pub fn of_global(global: usize) -> NodeDof {
        NodeDof {
            node: global / DOF_PER_NODE,
            dof: Dof::ALL[global % DOF_PER_NODE],
        }
    }

    /// Global DOF index `6·node + dof`.
    pub fn global(self) -> usize {
        global_dof(self.node, self.dof)
    }
}

impl std::fmt::Display for NodeDof {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "node {} {}", self.node, self.dof)
    }
}

/// How one global DOF enters the free coordinates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum DofTerms<'a> {
    /// A free coordinate (its free index).
    Free(usize),
    /// Fixed at zero.
    Fixed,
    /// Dependent on free coordinates: `u = Σ w_k q_k` over `(free index, w)`.
    Dependent(&'a [(usize, f64)]),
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
    /// dependent global DOF -> terms `(master global DOF, weight)`.
    links: BTreeMap<usize, Vec<(usize, f64)>>,
    /// master node of each dependent node.
    master_of: BTreeMap<usize, usize>,
    /// dependent global DOF -> terms over free indices (after `renumber`).
    resolved: BTreeMap<usize, Vec<(usize, f64)>>,
    /// a fixed dependent DOF whose master terms are not all fixed.
    conflict: Option<(NodeDof, NodeDof)>,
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
            links: BTreeMap::new(),
            master_of: BTreeMap::new(),
            resolved: BTreeMap::new(),
            conflict: None,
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

    /// Fix the DOFs `dofs` of every node. Call [`DofMap::renumber`] afterwards.
    pub fn fix_everywhere(&mut self, dofs: &[Dof]) {
        for node in 0..self.n_nodes {
            for &d in dofs {
                self.fixed[global_dof(node, d)] = true;
            }
        }
    }

    /// Planar model in the xy plane: fix `uz`, `θx`, `θy` of every node, so
    /// each node keeps `ux uy θz`. Call [`DofMap::renumber`] afterwards.
    pub fn make_planar(&mut self) {
        self.fix_everywhere(&[Dof::Uz, Dof::Rx, Dof::Ry]);
    }

    /// Tie all six DOFs of node `slave` rigidly to node `master`, offset
    /// `offset_m = x_slave − x_master` (m): `u_s = u_m + θ_m × d`,
    /// `θ_s = θ_m` (small rotations). Call [`DofMap::renumber`] afterwards.
    ///
    /// Errors: nodes out of range or equal, a slave already tied, chains
    /// (a master that is a slave, or a slave that is a master), a
    /// non-finite offset.
    pub fn add_rigid_link(
        &mut self,
        master: usize,
        slave: usize,
        offset_m: [f64; 3],
    ) -> Result<()> {
        self.link(master, slave, offset_m, true)
    }

    /// As [`DofMap::add_rigid_link`] for the three translations only (the
    /// slave's rotations stay free), as RBE2 on solid nodes.
    pub fn add_rigid_translation_link(
        &mut self,
        master: usize,
        slave: usize,
        offset_m: [f64; 3],
    ) -> Result<()> {
        self.link(master, slave, offset_m, false)
    }

    fn link(&mut self, master: usize, slave: usize, d: [f64; 3], rotations: bool) -> Result<()> {
        for node in [master, slave] {
            if node >= self.n_nodes {
                return Err(CoreError::NodeOutOfRange {
                    node,
                    n_nodes: self.n_nodes,
                });
            }
        }
        let err = |message: String| {
            Err(CoreError::InvalidArgument(format!(
                "rigid link node {master} → node {slave}: {message}"
            )))
        };
        if master == slave {
            return err("a node cannot be tied to itself".into());
        }
        if d.iter().any(|v| !v.is_finite()) {
            return err(format!("offset {d:?} m is not finite"));
        }
        if let Some(m) = self.master_of.get(&slave) {
            return err(format!("node {slave} is already tied to node {m}"));
        }
        if self.master_of.contains_key(&master) || self.master_of.values().any(|&m| m == slave) {
            return err(
                "chained rigid links are not supported: tie every node to the root master".into(),
            );
        }
        self.master_of.insert(slave, master);
        let m = |dof: Dof| global_dof(master, dof);
        let rows: [(Dof, Vec<(usize, f64)>); 3] = [
            (
                Dof::Ux,
                vec![(m(Dof::Ux), 1.0), (m(Dof::Ry), d[2]), (m(Dof::Rz), -d[1])],
            ),
            (
                Dof::Uy,
                vec![(m(Dof::Uy), 1.0), (m(Dof::Rz), d[0]), (m(Dof::Rx), -d[2])],
            ),
            (
                Dof::Uz,
                vec![(m(Dof::Uz), 1.0), (m(Dof::Rx), d[1]), (m(Dof::Ry), -d[0])],
            ),
        ];
        for (dof, mut terms) in rows {
            terms.retain(|&(_, w)| w != 0.0);
            self.links.insert(global_dof(slave, dof), terms);
        }
        if rotations {
            for dof in [Dof::Rx, Dof::Ry, Dof::Rz] {
                self.links
                    .insert(global_dof(slave, dof), vec![(m(dof), 1.0)]);
            }
        }
        Ok(())
    }

    /// Recompute the free numbering after constraints changed: free DOFs are
    /// neither fixed nor tied; the terms of tied DOFs drop fixed master DOFs.
    pub fn renumber(&mut self) {
        self.global_of_free.clear();
        for (g, &fx) in self.fixed.iter().enumerate() {
            if fx || self.links.contains_key(&g) {
                self.free_of_global[g] = CONSTRAINED;
            } else {
                self.free_of_global[g] = self.global_of_free.len();
                self.global_of_free.push(g);
            }
        }
        self.resolved.clear();
        self.conflict = None;
        for (&g, terms) in &self.links {
            let free: Vec<(usize, f64)> = terms
                .iter()
                .filter_map(|&(mg, w)| self.free_index(mg).map(|i| (i, w)))
                .collect();
            if self.fixed[g] {
                // a fixed tied DOF is consistent only if its masters are fixed too
                if let (Some(&(i, _)), None) = (free.first(), self.conflict) {
                    let master = NodeDof::of_global(self.global_of_free[i]);
                    self.conflict = Some((NodeDof::of_global(g), master));
                }
                continue;
            }
            self.resolved.insert(g, free);
        }
    }

    /// Check the constraints after [`DofMap::renumber`]: a DOF that is fixed
    /// and tied by a rigid link to a free master DOF is an error naming both
    /// (`node 5 uz`). [`crate::Assembler::new`] calls it.
    pub fn check(&self) -> Result<()> {
        match self.conflict {
            None => Ok(()),
            Some((slave, master)) => Err(CoreError::Dof {
                node: slave.node,
                dof: slave.dof,
                message: format!(
                    "is fixed but a rigid link makes it follow {master}, which is free; \
                     fix {master} too or do not fix the tied node"
                ),
            }),
        }
    }

    /// How global DOF `global` enters the free coordinates.
    pub fn dof_terms(&self, global: usize) -> DofTerms<'_> {
        if let Some(i) = self.free_index(global) {
            return DofTerms::Free(i);
        }
        match self.resolved.get(&global) {
            Some(t) => DofTerms::Dependent(t),
            None => DofTerms::Fixed,
        }
    }

    /// Node and DOF of a free index (for messages: `node 12 θz`).
    pub fn describe_free(&self, free: usize) -> Option<NodeDof> {
        self.global_of_free
            .get(free)
            .map(|&g| NodeDof::of_global(g))
    }

    /// `e` with the free DOF it names by index named by node and DOF
    /// (`node 12 θz`), for errors of the matrix-level solvers
    /// ([`CoreError::MasslessDof`]); other errors unchanged.
    pub fn name_dofs(&self, e: CoreError) -> CoreError {
        match e {
            CoreError::MasslessDof { index, value, .. } => CoreError::MasslessDof {
                dof: self
                    .describe_free(index)
                    .map_or(format!("free DOF {index}"), |d| d.to_string()),
                index,
                value,
            },
            other => other,
        }
    }

    /// Number of DOFs tied by rigid links.
    pub fn n_tied(&self) -> usize {
        self.links.len()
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

    /// Expand a free-numbered vector to the global numbering (fixed DOFs = 0,
    /// tied DOFs from their masters).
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
        for (&g, terms) in &self.resolved {
            out[g] = terms.iter().map(|&(i, w)| w * free[i]).sum();
        }
        Ok(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_massless_dof_is_named_by_node_and_dof() {
        let mut m = DofMap::new(2);
        m.fix_node(0).unwrap();
        m.renumber();
        // free DOF 5 is node 1 θz
        let mut mass = vec![1.0; 6];
        mass[5] = 0.0;
        let (k, mm) = (
            crate::CscMatrix::diagonal(&[1.0; 6]),
            crate::CscMatrix::diagonal(&mass),
        );
        let e = crate::modal::solve_modes(&k, &mm, &crate::modal::ModalOptions::with_modes(2))
            .unwrap_err();
        assert!(e.to_string().starts_with("free DOF 5 has no mass"), "{e}");
        let named = m.name_dofs(e).to_string();
        assert!(named.starts_with("node 1 θz has no mass"), "{named}");
    }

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
    fn rigid_link_terms_planar_and_conflicts() {
        let mut m = DofMap::new(3);
        m.add_rigid_link(0, 1, [0.0, 2.0, 0.0]).unwrap();
        m.make_planar();
        m.renumber();
        m.check().unwrap();
        // planar: 3 DOFs on nodes 0 and 2, node 1 tied
        assert_eq!(m.n_free(), 6);
        assert_eq!(m.n_tied(), 6);
        let q0 = |d| m.free(0, d).unwrap();
        // ux_1 = ux_0 − 2 θz_0, uy_1 = uy_0, θz_1 = θz_0
        match m.dof_terms(global_dof(1, Dof::Ux)) {
            DofTerms::Dependent(t) => assert_eq!(t, &[(q0(Dof::Ux), 1.0), (q0(Dof::Rz), -2.0)]),
            other => panic!("{other:?}"),
        }
        let x = m.expand(&[1.0, 2.0, 0.5, 0.0, 0.0, 0.0]).unwrap();
        assert_eq!(&x[6..12], &[0.0, 2.0, 0.0, 0.0, 0.0, 0.5]);
        assert_eq!(m.describe_free(5).unwrap().to_string(), "node 2 θz");
        // a fixed tied DOF whose master is free is refused, naming both
        let mut m = DofMap::new(2);
        m.add_rigid_link(0, 1, [1.0, 0.0, 0.0]).unwrap();
        m.fix(1, Dof::Uy).unwrap();
        m.renumber();
        let e = m.check().unwrap_err().to_string();
        assert!(
            e.starts_with("node 1 uy: is fixed") && e.contains("node 0 uy"),
            "{e}"
        );
        // chains and double ties
        let mut m = DofMap::new(3);
        m.add_rigid_link(0, 1, [1.0, 0.0, 0.0]).unwrap();
        assert!(m.add_rigid_link(1, 2, [1.0, 0.0, 0.0]).is_err());
        assert!(m.add_rigid_link(2, 1, [1.0, 0.0, 0.0]).is_err());
        assert!(m.add_rigid_link(2, 0, [1.0, 0.0, 0.0]).is_err());
        assert!(m.add_rigid_link(0, 0, [1.0, 0.0, 0.0]).is_err());
        assert!(m.add_rigid_link(0, 2, [f64::NAN, 0.0, 0.0]).is_err());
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
