//! Multi-point constraints from one 6-DOF reference node to a set of
//! component nodes, applied by transformation (no Lagrange multipliers, no
//! penalty): the component's free DOFs `u` are written as `u = G ũ` in new
//! coordinates `ũ`, and `K̃ = Gᵀ K G`, `M̃ = Gᵀ M G` (a congruence, so
//! symmetry and definiteness are kept and the constrained system is exact).
//!
//! New coordinates `ũ`: the component's free DOFs that survive, in
//! ascending order, followed by the six DOFs `ux uy uz θx θy θz` of each
//! constraint's reference node, in the order the constraints were given.
//! The reference nodes are new nodes (they need not exist in the mesh).
//!
//! # RBE2 (rigid spider)
//! Each dependent node `i` follows the reference node `r` rigidly (small
//! rotations): `u_i = u_r + θ_r × (x_i − x_r)`, and `θ_i = θ_r` when
//! [`Rbe2::rotations`] is set (shell and beam nodes have rotational
//! stiffness). The dependent DOFs are eliminated; the reference DOFs are new
//! coordinates that take all the stiffness and mass of the dependent nodes.
//!
//! # RBE3 (interpolation / load-distributing link), Nastran semantics
//! The reference node is *dependent*: it moves with the weighted
//! least-squares rigid fit of the translations of the independent nodes,
//! `min Σ w_i |u_i − (u_r + θ_r × d_i)|²`, `d_i = x_i − x_r`, i.e.
//! `[u_r; θ_r] = W u_ind`, `W = A⁻¹ Σ w_i B_iᵀ`, `B_i = [I, −[d_i]×]`,
//! `A = Σ w_i B_iᵀ B_i` (MSC Nastran QRG, RBE3 with independent components
//! 123 and dependent 123456). By virtual work a force/moment `F` on the
//! reference node is the nodal load `Wᵀ F = Σ w_i B_i A⁻¹ F` — statically
//! equivalent and distributed in proportion to the weights (for a load
//! through the weighted centroid, `f_i = w_i F / Σ w`). The link adds no
//! stiffness: a rigid motion of the independent nodes is reproduced
//! exactly, and their relative (elastic) motion is not restrained.
//!
//! To keep the reference node as a coordinate (so that it can be a
//! Craig–Bampton interface DOF), six independent translations `u_a` are
//! eliminated instead: with `W = [W_a, W_c]` and `W_a` invertible,
//! `u_a = W_a⁻¹ (ũ_r − W_c u_c)`. This is a one-to-one change of
//! variables of the unconstrained component; `u_a` is chosen by Gaussian
//! elimination with complete pivoting on the row-scaled `W` (well
//! conditioned `W_a`). The reference node's stiffness thus comes only
//! through the link.
//!
//! # Restrictions
//! A component node may belong to one constraint only, and the constrained
//! nodes' DOFs must be free (not fixed in the component's [`DofMap`]).

use fe_core::{CscMatrix, Dof, DofMap};

use crate::error::{CmsError, Result};
use crate::sparse_ops::congruence;

/// A rigid spider (RBE2-like) from a reference point to component nodes.
#[derive(Debug, Clone, PartialEq)]
pub struct Rbe2 {
    /// Reference node position (m), global axes.
    pub reference: [f64; 3],
    /// Dependent component nodes (indices into the component's node list).
    pub nodes: Vec<usize>,
    /// Also tie the dependent nodes' rotations to the reference rotation.
    pub rotations: bool,
}

/// An interpolation link (RBE3-like) from a reference point to component nodes.
#[derive(Debug, Clone, PartialEq)]
pub struct Rbe3 {
    /// Reference node position (m), global axes.
    pub reference: [f64; 3],
    /// Independent component nodes (their translations are averaged).
    pub nodes: Vec<usize>,
    /// Weights (–), one per node; `None`: all 1.
    pub weights: Option<Vec<f64>>,
}

/// A multi-point constraint.
#[derive(Debug, Clone, PartialEq)]
pub enum Mpc {
    /// Rigid spider.
    Rbe2(Rbe2),
    /// Interpolation link.
    Rbe3(Rbe3),
}

impl Mpc {
    fn kind(&self) -> &'static str {
        match self {
            Mpc::Rbe2(_) => "RBE2",
            Mpc::Rbe3(_) => "RBE3",
        }
    }
    fn nodes(&self) -> &[usize] {
        match self {
            Mpc::Rbe2(r) => &r.nodes,
            Mpc::Rbe3(r) => &r.nodes,
        }
    }
}

/// `B_i` (3×6 row-major) with `u_i = B_i [u_r; θ_r]`, `d = x_i − x_r`.
fn rigid_b(d: [f64; 3]) -> [[f64; 6]; 3] {
    // θ × d = [θy dz − θz dy, θz dx − θx dz, θx dy − θy dx]
    [
        [1.0, 0.0, 0.0, 0.0, d[2], -d[1]],
        [0.0, 1.0, 0.0, -d[2], 0.0, d[0]],
        [0.0, 0.0, 1.0, d[1], -d[0], 0.0],
    ]
}

/// Solve the small dense system `A X = B` (A n×n row-major, B n×k row-major)
/// by Gaussian elimination with partial pivoting; `None` when singular
/// (pivot below `tol` times the largest pivot candidate).
fn solve_dense(mut a: Vec<Vec<f64>>, mut b: Vec<Vec<f64>>, tol: f64) -> Option<Vec<Vec<f64>>> {
    let n = a.len();
    let scale = a
        .iter()
        .flat_map(|r| r.iter())
        .fold(0.0f64, |m, v| m.max(v.abs()));
    for c in 0..n {
        let p = (c..n).max_by(|&i, &j| a[i][c].abs().total_cmp(&a[j][c].abs()))?;
        if !(a[p][c].abs() > tol * scale) {
            return None;
        }
        a.swap(c, p);
        b.swap(c, p);
        for r in 0..n {
            if r != c {
                let f = a[r][c] / a[c][c];
                if f != 0.0 {
                    for q in c..n {
                        a[r][q] -= f * a[c][q];
                    }
                    for q in 0..b[r].len() {
                        b[r][q] -= f * b[c][q];
                    }
                }
            }
        }
    }
    for r in 0..n {
        let d = a[r][r];
        b[r].iter_mut().for_each(|v| *v /= d);
    }
    Some(b)
}

/// The RBE3 interpolation matrix `W` (6 × 3m, row-major) of nodes at
/// `coords` with `weights` about `reference`. Errors when the nodes do not
/// determine a rigid motion (fewer than 3 non-collinear nodes).
pub fn rbe3_weights(
    reference: [f64; 3],
    coords: &[[f64; 3]],
    weights: &[f64],
) -> std::result::Result<Vec<Vec<f64>>, String> {
    let m = coords.len();
    if m < 3 {
        return Err(format!("needs at least 3 non-collinear nodes, got {m}"));
    }
    let mut a = vec![vec![0.0; 6]; 6];
    let mut rhs = vec![vec![0.0; 3 * m]; 6];
    // scale lengths by the mean distance so A is well scaled
    for (i, (x, &w)) in coords.iter().zip(weights).enumerate() {
        let d = [
            x[0] - reference[0],
            x[1] - reference[1],
            x[2] - reference[2],
        ];
        let b = rigid_b(d);
        for p in 0..6 {
            for q in 0..6 {
                a[p][q] += w * (0..3).map(|r| b[r][p] * b[r][q]).sum::<f64>();
            }
            for r in 0..3 {
                rhs[p][3 * i + r] += w * b[r][p];
            }
        }
    }
    solve_dense(a, rhs, 1e-10).ok_or_else(|| {
        "the nodes do not determine a rigid motion (collinear or coincident?)".to_string()
    })
}

/// A component with multi-point constraints applied by transformation.
#[derive(Debug, Clone)]
pub struct ConstrainedComponent {
    /// Stiffness in the new coordinates, `Gᵀ K G`.
    pub k: CscMatrix,
    /// Mass in the new coordinates, `Gᵀ M G`.
    pub m: CscMatrix,
    /// `u = G ũ` (`n_free × n_new`).
    g: CscMatrix,
    /// New index of each original free DOF that stays a coordinate.
    new_of_free: Vec<usize>,
    /// New indices of the six DOFs of each constraint's reference node.
    reference_dofs: Vec<[usize; 6]>,
    dofs: DofMap,
}

const GONE: usize = usize::MAX;

/// A column of `G`: reference DOF `j` of constraint `c` (`Ref(c, j)`) or an
/// original free DOF that stays a coordinate (`Free(f)`).
enum Col {
    Ref(usize, usize),
    Free(usize),
}

/// A row of `G` for an eliminated free DOF: `(free dof, [(column, value)])`.
type Row = (usize, Vec<(Col, f64)>);

/// The rows of `G` that one constraint (index `ci`) contributes.
struct RowBuilder<'a> {
    ci: usize,
    kind: &'static str,
    dofs: &'a DofMap,
    eliminated: &'a mut [bool],
    rows: &'a mut Vec<Row>,
}

impl RowBuilder<'_> {
    fn err(&self, message: String) -> CmsError {
        CmsError::Constraint {
            index: self.ci,
            kind: self.kind,
            message,
        }
    }

    /// The free index of DOF `d` of `node` (an error when fixed or tied).
    fn free(&self, node: usize, d: usize) -> Result<usize> {
        self.dofs.free_index(node * 6 + d).ok_or_else(|| {
            self.err(format!(
                "{} is fixed or tied",
                fe_core::NodeDof::of_global(node * 6 + d)
            ))
        })
    }

    /// Eliminate free DOF `f`, written as `row`.
    fn eliminate(&mut self, f: usize, row: Vec<(Col, f64)>) {
        self.eliminated[f] = true;
        self.rows.push((f, row));
    }

    /// RBE2: each node follows the reference rigidly.
    fn rbe2(&mut self, r: &Rbe2, coords: &[[f64; 3]]) -> Result<()> {
        for &node in &r.nodes {
            let x = coords[node];
            let d = [
                x[0] - r.reference[0],
                x[1] - r.reference[1],
                x[2] - r.reference[2],
            ];
            let b = rigid_b(d);
            for t in 0..3 {
                let f = self.free(node, t)?;
                let row = (0..6)
                    .filter(|&j| b[t][j] != 0.0)
                    .map(|j| (Col::Ref(self.ci, j), b[t][j]))
                    .collect();
                self.eliminate(f, row);
            }
            if r.rotations {
                for t in 3..6 {
                    let f = self.free(node, t)?;
                    self.eliminate(f, vec![(Col::Ref(self.ci, t), 1.0)]);
                }
            }
        }
        Ok(())
    }

    /// The weights of an RBE3 (1 each when none are given), checked.
    fn rbe3_node_weights(&self, r: &Rbe3) -> Result<Vec<f64>> {
        match &r.weights {
            Some(w) => {
                if w.len() != r.nodes.len() {
                    return Err(self.err(format!(
                        "{} weights for {} nodes",
                        w.len(),
                        r.nodes.len()
                    )));
                }
                if let Some(v) = w.iter().find(|v| !(**v > 0.0) || !v.is_finite()) {
                    return Err(self.err(format!("weight {v} is not positive")));
                }
                Ok(w.clone())
            }
            None => Ok(vec![1.0; r.nodes.len()]),
        }
    }

    /// RBE3: the six reference DOFs replace six independent translations
    /// (the pivot columns of `W`), which are eliminated:
    /// `u_a = W_a⁻¹ (u_r − W_c u_c)`.
    fn rbe3(&mut self, r: &Rbe3, coords: &[[f64; 3]]) -> Result<()> {
        let w = self.rbe3_node_weights(r)?;
        let xs: Vec<[f64; 3]> = r.nodes.iter().map(|&i| coords[i]).collect();
        let wm = rbe3_weights(r.reference, &xs, &w).map_err(|m| self.err(m))?;
        let mut cols = Vec::with_capacity(3 * r.nodes.len());
        for &node in &r.nodes {
            for t in 0..3 {
                cols.push(self.free(node, t)?);
            }
        }
        let pivots = pivot_columns(&wm)
            .ok_or_else(|| self.err("rank-deficient interpolation (collinear nodes?)".into()))?;
        let wa: Vec<Vec<f64>> = wm
            .iter()
            .map(|row| pivots.iter().map(|&q| row[q]).collect())
            .collect();
        let ncol = cols.len();
        let rhs: Vec<Vec<f64>> = (0..6)
            .map(|p| {
                let mut v = vec![0.0; 6 + ncol];
                v[p] = 1.0;
                for q in 0..ncol {
                    if !pivots.contains(&q) {
                        v[6 + q] = -wm[p][q];
                    }
                }
                v
            })
            .collect();
        let rhs = solve_dense(wa, rhs, 1e-12)
            .ok_or_else(|| self.err("singular pivot block of the interpolation".into()))?;
        for (a, &q) in pivots.iter().enumerate() {
            let mut row: Vec<(Col, f64)> =
                (0..6).map(|j| (Col::Ref(self.ci, j), rhs[a][j])).collect();
            for q2 in 0..ncol {
                let v = rhs[a][6 + q2];
                if !pivots.contains(&q2) && v != 0.0 {
                    row.push((Col::Free(cols[q2]), v));
                }
            }
            self.eliminate(cols[q], row);
        }
        Ok(())
    }
}

/// Six pivot columns of the 6 × 3m RBE3 matrix `wm` by complete pivoting
/// on its row-scaled copy, in pivot order; `None` when it is rank-deficient.
fn pivot_columns(wm: &[Vec<f64>]) -> Option<Vec<usize>> {
    let mut s: Vec<Vec<f64>> = wm
        .iter()
        .map(|row| {
            let mx = row.iter().fold(0.0f64, |a, v| a.max(v.abs()));
            row.iter().map(|v| v / mx.max(f64::MIN_POSITIVE)).collect()
        })
        .collect();
    let mut used_row = [false; 6];
    let mut pivots = Vec::with_capacity(6);
    for _ in 0..6 {
        let mut best = (0usize, 0usize, 0.0f64);
        for (p, row) in s.iter().enumerate() {
            if used_row[p] {
                continue;
            }
            for (q, v) in row.iter().enumerate() {
                if v.abs() > best.2 && !pivots.contains(&q) {
                    best = (p, q, v.abs());
                }
            }
        }
        if !(best.2 > 1e-10) {
            return None;
        }
        let (p, q, _) = best;
        used_row[p] = true;
        pivots.push(q);
        let pr = s[p].clone();
        for (r2, row) in s.iter_mut().enumerate() {
            if r2 != p && !used_row[r2] {
                let f = row[q] / pr[q];
                row.iter_mut().zip(&pr).for_each(|(a, b)| *a -= f * b);
            }
        }
    }
    Some(pivots)
}

/// Check that `K`, `M` and `coords` fit the DOF map.
fn check_sizes(k: &CscMatrix, m: &CscMatrix, dofs: &DofMap, coords: &[[f64; 3]]) -> Result<()> {
    let n = dofs.n_free();
    if k.nrows() != n || m.nrows() != n || k.ncols() != n || m.ncols() != n {
        return Err(CmsError::Invalid(format!(
            "K ({}×{}) and M ({}×{}) do not match the DOF map's {n} free DOFs",
            k.nrows(),
            k.ncols(),
            m.nrows(),
            m.ncols()
        )));
    }
    if coords.len() != dofs.n_nodes() {
        return Err(CmsError::Invalid(format!(
            "{} node positions for a DOF map of {} nodes",
            coords.len(),
            dofs.n_nodes()
        )));
    }
    Ok(())
}

/// Record `mpc` (index `ci`) as the owner of its nodes: an error for an
/// empty constraint, a node outside the component or one already owned.
fn claim_nodes(ci: usize, mpc: &Mpc, n_nodes: usize, owner: &mut [usize]) -> Result<()> {
    let err = |message: String| CmsError::Constraint {
        index: ci,
        kind: mpc.kind(),
        message,
    };
    if mpc.nodes().is_empty() {
        return Err(err("no nodes".into()));
    }
    for &node in mpc.nodes() {
        if node >= n_nodes {
            return Err(err(format!(
                "node {node} outside the component's {n_nodes} nodes"
            )));
        }
        if owner[node] != usize::MAX {
            return Err(err(format!(
                "node {node} already belongs to constraint {}",
                owner[node]
            )));
        }
        owner[node] = ci;
    }
    Ok(())
}

/// `G` (`n × n_new`) from the eliminated DOFs and their rows, with the new
/// index of each kept free DOF and the new indices of the reference DOFs of
/// `n_mpcs` constraints.
fn transformation(
    eliminated: &[bool],
    rows: &[Row],
    n_mpcs: usize,
) -> Result<(CscMatrix, Vec<usize>, Vec<[usize; 6]>)> {
    let n = eliminated.len();
    let mut new_of_free = vec![GONE; n];
    let mut nn = 0usize;
    for f in 0..n {
        if !eliminated[f] {
            new_of_free[f] = nn;
            nn += 1;
        }
    }
    let reference_dofs: Vec<[usize; 6]> = (0..n_mpcs)
        .map(|c| std::array::from_fn(|j| nn + 6 * c + j))
        .collect();
    let n_new = nn + 6 * n_mpcs;
    let mut t: Vec<(usize, usize, f64)> = Vec::with_capacity(n + rows.len() * 8);
    for f in 0..n {
        if new_of_free[f] != GONE {
            t.push((f, new_of_free[f], 1.0));
        }
    }
    for (f, row) in rows {
        for (c, v) in row {
            let col = match *c {
                Col::Ref(ci, j) => reference_dofs[ci][j],
                Col::Free(g) => new_of_free[g],
            };
            if col == GONE {
                return Err(CmsError::Invalid(format!(
                    "free DOF {f} depends on an eliminated DOF"
                )));
            }
            t.push((*f, col, *v));
        }
    }
    let g = CscMatrix::from_triplets(n, n_new, &t)
        .map_err(CmsError::core("MPC transformation matrix"))?;
    Ok((g, new_of_free, reference_dofs))
}

impl ConstrainedComponent {
    /// Apply `mpcs` to the component `(k, m)` assembled on the free DOFs of
    /// `dofs`, with node positions `coords` (m).
    pub fn new(
        k: &CscMatrix,
        m: &CscMatrix,
        dofs: &DofMap,
        coords: &[[f64; 3]],
        mpcs: &[Mpc],
    ) -> Result<Self> {
        check_sizes(k, m, dofs, coords)?;
        let mut owner = vec![usize::MAX; dofs.n_nodes()];
        let mut eliminated = vec![false; dofs.n_free()];
        let mut rows: Vec<Row> = Vec::new();
        for (ci, mpc) in mpcs.iter().enumerate() {
            claim_nodes(ci, mpc, dofs.n_nodes(), &mut owner)?;
            let mut b = RowBuilder {
                ci,
                kind: mpc.kind(),
                dofs,
                eliminated: &mut eliminated,
                rows: &mut rows,
            };
            match mpc {
                Mpc::Rbe2(r) => b.rbe2(r, coords)?,
                Mpc::Rbe3(r) => b.rbe3(r, coords)?,
            }
        }
        let (g, new_of_free, reference_dofs) = transformation(&eliminated, &rows, mpcs.len())?;
        let kt = congruence(k, &g)?;
        let mt = congruence(m, &g)?;
        Ok(ConstrainedComponent {
            k: kt,
            m: mt,
            g,
            new_of_free,
            reference_dofs,
            dofs: dofs.clone(),
        })
    }

    /// Number of new coordinates.
    pub fn n(&self) -> usize {
        self.g.ncols()
    }

    /// New-coordinate indices of the reference node of constraint `c`.
    pub fn reference_dofs(&self, c: usize) -> Option<[usize; 6]> {
        self.reference_dofs.get(c).copied()
    }

    /// New-coordinate index of DOF `d` of component node `node`, if it is
    /// free and not eliminated by a constraint.
    pub fn dof(&self, node: usize, d: Dof) -> Option<usize> {
        let f = self.dofs.free(node, d)?;
        match self.new_of_free[f] {
            GONE => None,
            i => Some(i),
        }
    }

    /// The transformation `G` (`n_free × n_new`).
    pub fn transformation(&self) -> &CscMatrix {
        &self.g
    }

    /// The component's free-DOF vector `u = G ũ` from new coordinates.
    pub fn expand(&self, new: &[f64]) -> Result<Vec<f64>> {
        if new.len() != self.n() {
            return Err(CmsError::Invalid(format!(
                "{} new coordinates given, the constrained component has {}",
                new.len(),
                self.n()
            )));
        }
        let mut u = vec![0.0; self.g.nrows()];
        self.g.matvec(new, &mut u);
        Ok(u)
    }

    /// Loads in new coordinates from a load on the original free DOFs: `Gᵀ f`.
    pub fn reduce_load(&self, f: &[f64]) -> Result<Vec<f64>> {
        if f.len() != self.g.nrows() {
            return Err(CmsError::Invalid(format!(
                "load of length {} for {} free DOFs",
                f.len(),
                self.g.nrows()
            )));
        }
        let gt = self.g.transpose();
        let mut out = vec![0.0; self.n()];
        gt.matvec(f, &mut out);
        Ok(out)
    }
}
