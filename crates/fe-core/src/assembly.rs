//! Sparse assembly: the pattern is built once from the connectivity, values
//! are refilled as often as needed without reallocating.
//!
//! Cost: building the pattern is O(Σ_e (6 n_e)² log) once; each refill is one
//! element-matrix evaluation per element plus O(Σ_e (6 n_e)²) scatter adds.

use crate::dof::{DOF_PER_NODE, DofMap};
use crate::element::Element;
use crate::error::{CoreError, Result};
use crate::sparse::CscMatrix;

/// Which element matrix to assemble.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MatrixKind {
    /// Stiffness K.
    Stiffness,
    /// Mass M.
    Mass,
    /// Viscous damping C (elements without damping add nothing).
    Damping,
}

const SKIP: usize = usize::MAX;

/// The assembly plan of a set of elements over a [`DofMap`]'s free DOFs.
///
/// Matrices it produces are `n_free × n_free`, full symmetric storage, and
/// all share one pattern (so `K − σM` is an elementwise combination).
#[derive(Debug, Clone)]
pub struct Assembler {
    n: usize,
    col_ptr: Vec<usize>,
    row_idx: Vec<usize>,
    /// per element: for each local entry (column-major), the position in the
    /// value array, or `SKIP` when a row or column is constrained.
    scatter: Vec<Vec<usize>>,
    sizes: Vec<usize>,
}

impl Assembler {
    /// Build the pattern of `elements` over the free DOFs of `dofs`.
    ///
    /// Errors when an element names a node outside the map.
    pub fn new(dofs: &DofMap, elements: &[&dyn Element]) -> Result<Self> {
        let n = dofs.n_free();
        let n_nodes = dofs.n_nodes();
        // free indices of each element's local DOFs
        let mut locals: Vec<Vec<usize>> = Vec::with_capacity(elements.len());
        for e in elements {
            let mut l = Vec::with_capacity(e.n_dofs());
            for &node in e.nodes() {
                if node >= n_nodes {
                    return Err(CoreError::NodeOutOfRange { node, n_nodes });
                }
                for d in 0..DOF_PER_NODE {
                    l.push(dofs.free_index(node * DOF_PER_NODE + d).unwrap_or(SKIP));
                }
            }
            if l.len() != e.n_dofs() {
                return Err(CoreError::Dimension {
                    context: "element n_dofs vs nodes",
                    expected: l.len(),
                    got: e.n_dofs(),
                });
            }
            locals.push(l);
        }
        // column lists
        let mut cols: Vec<Vec<usize>> = vec![Vec::new(); n];
        for l in &locals {
            for &c in l.iter().filter(|&&c| c != SKIP) {
                cols[c].extend(l.iter().copied().filter(|&r| r != SKIP));
            }
        }
        let mut col_ptr = Vec::with_capacity(n + 1);
        col_ptr.push(0);
        let mut row_idx = Vec::new();
        for c in cols.iter_mut() {
            c.sort_unstable();
            c.dedup();
            row_idx.extend_from_slice(c);
            col_ptr.push(row_idx.len());
            *c = Vec::new();
        }
        let mut scatter = Vec::with_capacity(elements.len());
        let mut sizes = Vec::with_capacity(elements.len());
        for l in &locals {
            let m = l.len();
            let mut s = vec![SKIP; m * m];
            for (jl, &c) in l.iter().enumerate() {
                if c == SKIP {
                    continue;
                }
                let rows = &row_idx[col_ptr[c]..col_ptr[c + 1]];
                for (il, &r) in l.iter().enumerate() {
                    if r == SKIP {
                        continue;
                    }
                    if let Ok(k) = rows.binary_search(&r) {
                        s[jl * m + il] = col_ptr[c] + k;
                    }
                }
            }
            scatter.push(s);
            sizes.push(m);
        }
        Ok(Assembler {
            n,
            col_ptr,
            row_idx,
            scatter,
            sizes,
        })
    }

    /// Matrix dimension (free DOFs).
    pub fn n(&self) -> usize {
        self.n
    }

    /// Stored entries of every matrix this plan assembles.
    pub fn nnz(&self) -> usize {
        self.row_idx.len()
    }

    /// Number of elements in the plan.
    pub fn n_elements(&self) -> usize {
        self.scatter.len()
    }

    /// A zero matrix with the plan's pattern.
    pub fn zero_matrix(&self) -> CscMatrix {
        // the pattern was built sorted and unique: from_parts cannot fail,
        // but keep the checked path rather than an unchecked constructor.
        CscMatrix::from_parts(
            self.n,
            self.n,
            self.col_ptr.clone(),
            self.row_idx.clone(),
            vec![0.0; self.row_idx.len()],
        )
        .unwrap_or_else(|_| CscMatrix::diagonal(&[]))
    }

    /// Assemble a new matrix of `kind`. `elements` must be the slice the plan was built from.
    pub fn assemble(&self, elements: &[&dyn Element], kind: MatrixKind) -> Result<CscMatrix> {
        let mut m = self.zero_matrix();
        self.refill(elements, kind, &mut m)?;
        Ok(m)
    }

    /// Refill the values of `out` (which must have this plan's pattern).
    pub fn refill(
        &self,
        elements: &[&dyn Element],
        kind: MatrixKind,
        out: &mut CscMatrix,
    ) -> Result<()> {
        if elements.len() != self.scatter.len() {
            return Err(CoreError::Dimension {
                context: "Assembler::refill elements",
                expected: self.scatter.len(),
                got: elements.len(),
            });
        }
        if out.nnz() != self.nnz() || out.ncols() != self.n {
            return Err(CoreError::Dimension {
                context: "Assembler::refill pattern",
                expected: self.nnz(),
                got: out.nnz(),
            });
        }
        let vals = out.values_mut();
        vals.fill(0.0);
        let mut buf = Vec::new();
        for (ie, e) in elements.iter().enumerate() {
            let m = self.sizes[ie];
            buf.clear();
            buf.resize(m * m, 0.0);
            let present = match kind {
                MatrixKind::Stiffness => {
                    e.stiffness(&mut buf)?;
                    true
                }
                MatrixKind::Mass => {
                    e.mass(&mut buf)?;
                    true
                }
                MatrixKind::Damping => e.damping(&mut buf)?,
            };
            if present {
                self.scatter_add(ie, &buf, 1.0, vals)?;
            }
        }
        Ok(())
    }

    /// Add `scale ·` an element-local matrix (column-major, of element `ie`)
    /// into a value array with this plan's pattern. Use it to update only
    /// the time-varying elements.
    pub fn scatter_add(
        &self,
        ie: usize,
        local: &[f64],
        scale: f64,
        values: &mut [f64],
    ) -> Result<()> {
        let s = self.scatter.get(ie).ok_or(CoreError::Dimension {
            context: "Assembler::scatter_add element index",
            expected: self.scatter.len(),
            got: ie,
        })?;
        if local.len() != s.len() {
            return Err(CoreError::Dimension {
                context: "Assembler::scatter_add local matrix",
                expected: s.len(),
                got: local.len(),
            });
        }
        for (k, &pos) in s.iter().enumerate() {
            if pos != SKIP {
                let v = local[k];
                if !v.is_finite() {
                    return Err(CoreError::Element {
                        element: ie,
                        message: format!("non-finite matrix entry {v} at local index {k}"),
                    });
                }
                values[pos] += scale * v;
            }
        }
        Ok(())
    }
}
