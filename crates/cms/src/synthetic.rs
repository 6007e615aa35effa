//! Synthetic test structures: a 3-D frame lattice of 6-DOF nodes connected
//! by Euler–Bernoulli frame elements (Przemieniecki, *Theory of Matrix
//! Structural Analysis*, 1968, §5.6 stiffness) with a diagonal lumped mass.
//!
//! `cms` may depend on fe-core only, so its tests, validation runners and
//! benchmark build components from this element; the shell and Timoshenko
//! components of flexdrive are reduced through the same API in
//! `drivetrain`. The element's local DOF order is node-major
//! `[u v w θx θy θz]` per node, global axes.

use fe_core::{Assembler, CscMatrix, DofMap, Element, MatrixKind};

use crate::error::{CmsError, Result};

/// A two-node 3-D frame element with a solid circular section.
#[derive(Debug, Clone)]
pub struct FrameElement {
    nodes: [usize; 2],
    /// 12×12 global stiffness, column-major.
    k: Vec<f64>,
    /// diagonal lumped mass (12).
    m: [f64; 12],
}

/// Material and section of [`FrameElement`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrameProps {
    /// Young's modulus (Pa).
    pub e: f64,
    /// Shear modulus (Pa).
    pub g: f64,
    /// Density (kg/m³).
    pub rho: f64,
    /// Section radius (m).
    pub radius: f64,
}

impl Default for FrameProps {
    /// Steel, 10 mm radius.
    fn default() -> Self {
        FrameProps {
            e: 210e9,
            g: 80.8e9,
            rho: 7850.0,
            radius: 0.01,
        }
    }
}

impl FrameProps {
    /// Check that every field is positive and finite.
    pub fn validate(&self) -> Result<()> {
        for (n, v) in [
            ("e", self.e),
            ("g", self.g),
            ("rho", self.rho),
            ("radius", self.radius),
        ] {
            if !(v > 0.0) || !v.is_finite() {
                return Err(CmsError::Invalid(format!(
                    "frame property {n} = {v} must be positive"
                )));
            }
        }
        Ok(())
    }
}

impl FrameElement {
    /// Element between nodes `nodes` at positions `x` (m).
    pub fn new(nodes: [usize; 2], x: [[f64; 3]; 2], p: &FrameProps) -> Result<Self> {
        p.validate()?;
        let d = [x[1][0] - x[0][0], x[1][1] - x[0][1], x[1][2] - x[0][2]];
        let l = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
        if !(l > 0.0) {
            return Err(CmsError::Invalid(format!(
                "frame element {nodes:?} has zero length"
            )));
        }
        let e1 = [d[0] / l, d[1] / l, d[2] / l];
        let a = if e1[2].abs() < 0.9 {
            [0.0, 0.0, 1.0]
        } else {
            [1.0, 0.0, 0.0]
        };
        let mut e2 = [
            a[1] * e1[2] - a[2] * e1[1],
            a[2] * e1[0] - a[0] * e1[2],
            a[0] * e1[1] - a[1] * e1[0],
        ];
        let n2 = (e2[0] * e2[0] + e2[1] * e2[1] + e2[2] * e2[2]).sqrt();
        e2.iter_mut().for_each(|v| *v /= n2);
        let e3 = [
            e1[1] * e2[2] - e1[2] * e2[1],
            e1[2] * e2[0] - e1[0] * e2[2],
            e1[0] * e2[1] - e1[1] * e2[0],
        ];
        let r = p.radius;
        let area = std::f64::consts::PI * r * r;
        let i = std::f64::consts::PI * r.powi(4) / 4.0;
        let j = 2.0 * i;
        let (ea, gj, ei) = (p.e * area / l, p.g * j / l, p.e * i);
        let mut kl = [[0.0f64; 12]; 12];
        let mut set = |a: usize, b: usize, v: f64| {
            kl[a][b] = v;
            kl[b][a] = v;
        };
        set(0, 0, ea);
        set(6, 6, ea);
        set(0, 6, -ea);
        set(3, 3, gj);
        set(9, 9, gj);
        set(3, 9, -gj);
        let (c12, c6, c4, c2) = (
            12.0 * ei / l.powi(3),
            6.0 * ei / (l * l),
            4.0 * ei / l,
            2.0 * ei / l,
        );
        // x-y plane: v (1, 7), θz (5, 11)
        set(1, 1, c12);
        set(1, 5, c6);
        set(1, 7, -c12);
        set(1, 11, c6);
        set(5, 5, c4);
        set(5, 7, -c6);
        set(5, 11, c2);
        set(7, 7, c12);
        set(7, 11, -c6);
        set(11, 11, c4);
        // x-z plane: w (2, 8), θy (4, 10)
        set(2, 2, c12);
        set(2, 4, -c6);
        set(2, 8, -c12);
        set(2, 10, -c6);
        set(4, 4, c4);
        set(4, 8, c6);
        set(4, 10, c2);
        set(8, 8, c12);
        set(8, 10, c6);
        set(10, 10, c4);
        // T: local = R global per 3-block, R rows e1, e2, e3
        let rot = [e1, e2, e3];
        let t = |a: usize, b: usize| -> f64 {
            if a / 3 != b / 3 {
                0.0
            } else {
                rot[a % 3][b % 3]
            }
        };
        let mut k = vec![0.0; 144];
        for gi in 0..12 {
            for gj2 in 0..12 {
                let mut s = 0.0;
                for a in 0..12 {
                    let ta = t(a, gi);
                    if ta == 0.0 {
                        continue;
                    }
                    for b in 0..12 {
                        s += ta * kl[a][b] * t(b, gj2);
                    }
                }
                k[gj2 * 12 + gi] = s;
            }
        }
        let mt = p.rho * area * l / 2.0;
        let mr = mt * (l * l / 12.0 + r * r / 2.0);
        let mut m = [0.0; 12];
        for n in 0..2 {
            for q in 0..3 {
                m[6 * n + q] = mt;
                m[6 * n + 3 + q] = mr;
            }
        }
        Ok(FrameElement { nodes, k, m })
    }
}

impl Element for FrameElement {
    fn nodes(&self) -> &[usize] {
        &self.nodes
    }
    fn stiffness(&self, out: &mut [f64]) -> fe_core::Result<()> {
        out.copy_from_slice(&self.k);
        Ok(())
    }
    fn mass(&self, out: &mut [f64]) -> fe_core::Result<()> {
        out.fill(0.0);
        for q in 0..12 {
            out[q * 12 + q] = self.m[q];
        }
        Ok(())
    }
    fn type_name(&self) -> &'static str {
        "frame"
    }
}

/// A rectangular frame lattice of `nx × ny × nz` nodes with spacing `h` (m).
#[derive(Debug, Clone)]
pub struct Lattice {
    /// Node counts along x, y, z.
    pub n: [usize; 3],
    /// Spacing (m).
    pub h: f64,
    /// Node positions (m), index `ix + nx (iy + ny iz)`.
    pub coords: Vec<[f64; 3]>,
    /// Elements along the grid edges.
    pub elements: Vec<FrameElement>,
}

impl Lattice {
    /// Build the lattice.
    pub fn new(n: [usize; 3], h: f64, props: &FrameProps) -> Result<Self> {
        if n.iter().any(|&c| c < 2) || !(h > 0.0) {
            return Err(CmsError::Invalid(format!(
                "lattice {n:?} with spacing {h}: need ≥ 2 nodes per axis, h > 0"
            )));
        }
        let id = |i: usize, j: usize, k: usize| i + n[0] * (j + n[1] * k);
        let mut coords = Vec::with_capacity(n[0] * n[1] * n[2]);
        for k in 0..n[2] {
            for j in 0..n[1] {
                for i in 0..n[0] {
                    coords.push([i as f64 * h, j as f64 * h, k as f64 * h]);
                }
            }
        }
        let mut elements = Vec::new();
        for k in 0..n[2] {
            for j in 0..n[1] {
                for i in 0..n[0] {
                    let a = id(i, j, k);
                    let mut nb = Vec::new();
                    if i + 1 < n[0] {
                        nb.push(id(i + 1, j, k));
                    }
                    if j + 1 < n[1] {
                        nb.push(id(i, j + 1, k));
                    }
                    if k + 1 < n[2] {
                        nb.push(id(i, j, k + 1));
                    }
                    for b in nb {
                        elements.push(FrameElement::new([a, b], [coords[a], coords[b]], props)?);
                    }
                }
            }
        }
        Ok(Lattice {
            n,
            h,
            coords,
            elements,
        })
    }

    /// A tube (a stand-in for a rim or a shaft sleeve) of `n_circ × n_axial`
    /// nodes on a cylinder of radius `radius` (m) with axial spacing `h` (m),
    /// circumferential and axial frame members. Node `(i, 0, k)` is node `i`
    /// of ring `k` (`n = [n_circ, 1, n_axial]`; [`Lattice::layer`] gives a ring).
    pub fn tube(
        n_circ: usize,
        n_axial: usize,
        radius: f64,
        h: f64,
        props: &FrameProps,
    ) -> Result<Self> {
        if n_circ < 3 || n_axial < 2 || !(radius > 0.0) || !(h > 0.0) {
            return Err(CmsError::Invalid(format!(
                "tube {n_circ}×{n_axial}, radius {radius}, spacing {h}: need n_circ ≥ 3, n_axial ≥ 2, positive sizes"
            )));
        }
        let n = [n_circ, 1, n_axial];
        let mut coords = Vec::with_capacity(n_circ * n_axial);
        for k in 0..n_axial {
            for i in 0..n_circ {
                let a = 2.0 * std::f64::consts::PI * i as f64 / n_circ as f64;
                coords.push([radius * a.cos(), radius * a.sin(), k as f64 * h]);
            }
        }
        let mut elements = Vec::new();
        for k in 0..n_axial {
            for i in 0..n_circ {
                let a = i + n_circ * k;
                let b = (i + 1) % n_circ + n_circ * k;
                elements.push(FrameElement::new([a, b], [coords[a], coords[b]], props)?);
                if k + 1 < n_axial {
                    let c = a + n_circ;
                    elements.push(FrameElement::new([a, c], [coords[a], coords[c]], props)?);
                }
            }
        }
        Ok(Lattice {
            n,
            h,
            coords,
            elements,
        })
    }

    /// Node index of grid point `(i, j, k)`.
    pub fn node(&self, i: usize, j: usize, k: usize) -> usize {
        i + self.n[0] * (j + self.n[1] * k)
    }

    /// Nodes of the layer `k` (z = k h).
    pub fn layer(&self, k: usize) -> Vec<usize> {
        (0..self.n[1])
            .flat_map(|j| (0..self.n[0]).map(move |i| (i, j)))
            .map(|(i, j)| self.node(i, j, k))
            .collect()
    }

    /// Assemble K and M on the free DOFs of `dofs`.
    pub fn assemble(&self, dofs: &DofMap) -> Result<(CscMatrix, CscMatrix)> {
        let refs: Vec<&dyn Element> = self.elements.iter().map(|e| e as &dyn Element).collect();
        let asm = Assembler::new(dofs, &refs).map_err(CmsError::core("lattice assembly"))?;
        let k = asm
            .assemble(&refs, MatrixKind::Stiffness)
            .map_err(CmsError::core("lattice stiffness"))?;
        let m = asm
            .assemble(&refs, MatrixKind::Mass)
            .map_err(CmsError::core("lattice mass"))?;
        Ok((k, m))
    }
}
