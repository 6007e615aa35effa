//! Shared helpers of the integration tests.
#![allow(dead_code)]
use cms::synthetic::{FrameProps, Lattice};
use fe_core::{CscMatrix, DofMap, Element};

/// A clamped (bottom layer) or free lattice with its K, M and DOF map.
pub fn lattice(n: [usize; 3], clamp: bool) -> (Lattice, DofMap, CscMatrix, CscMatrix) {
    let lat = Lattice::new(n, 0.1, &FrameProps::default()).unwrap();
    let mut dofs = DofMap::new(lat.coords.len());
    if clamp {
        for node in lat.layer(0) {
            dofs.fix_node(node).unwrap();
        }
    }
    dofs.renumber();
    let (k, m) = lat.assemble(&dofs).unwrap();
    (lat, dofs, k, m)
}

/// Free DOFs of the given nodes.
pub fn node_dofs(dofs: &DofMap, nodes: &[usize]) -> Vec<usize> {
    nodes
        .iter()
        .flat_map(|&n| (0..6).filter_map(move |d| dofs.free_index(n * 6 + d)))
        .collect()
}

/// Rigid-body field `[u; θ]` of translation `t` and rotation `r` about the origin.
pub fn rigid(x: [f64; 3], t: [f64; 3], r: [f64; 3]) -> [f64; 6] {
    [
        t[0] + r[1] * x[2] - r[2] * x[1],
        t[1] + r[2] * x[0] - r[0] * x[2],
        t[2] + r[0] * x[1] - r[1] * x[0],
        r[0],
        r[1],
        r[2],
    ]
}

/// A one-node point element: diagonal spring to ground and diagonal mass.
pub struct Point {
    pub node: [usize; 1],
    pub k: [f64; 6],
    pub m: [f64; 6],
}

impl Element for Point {
    fn nodes(&self) -> &[usize] {
        &self.node
    }
    fn stiffness(&self, out: &mut [f64]) -> fe_core::Result<()> {
        out.fill(0.0);
        for i in 0..6 {
            out[i * 6 + i] = self.k[i];
        }
        Ok(())
    }
    fn mass(&self, out: &mut [f64]) -> fe_core::Result<()> {
        out.fill(0.0);
        for i in 0..6 {
            out[i * 6 + i] = self.m[i];
        }
        Ok(())
    }
    fn type_name(&self) -> &'static str {
        "point"
    }
}

/// Explicit dense `Tᵀ A T` of a Craig–Bampton reduction (small models only).
pub fn explicit_projection(cb: &cms::CraigBampton, a: &CscMatrix) -> Vec<f64> {
    use fe_core::Substructure;
    let n = a.nrows();
    let nr = cb.n_reduced();
    let (nb, ni) = (cb.boundary().len(), cb.interior().len());
    let nk = nr - nb;
    let mut t = vec![0.0; n * nr];
    for (c, &b) in cb.boundary().iter().enumerate() {
        t[c * n + b] = 1.0;
        for (r, &i) in cb.interior().iter().enumerate() {
            t[c * n + i] = cb.constraint_modes()[c * ni + r];
        }
    }
    for c in 0..nk {
        for (r, &i) in cb.interior().iter().enumerate() {
            t[(nb + c) * n + i] = cb.normal_modes()[c * ni + r];
        }
    }
    let mut at = vec![0.0; n * nr];
    for c in 0..nr {
        a.matvec(&t[c * n..(c + 1) * n], &mut at[c * n..(c + 1) * n]);
    }
    let mut out = vec![0.0; nr * nr];
    for j in 0..nr {
        for i in 0..nr {
            out[j * nr + i] = (0..n).map(|p| t[i * n + p] * at[j * n + p]).sum();
        }
    }
    out
}
