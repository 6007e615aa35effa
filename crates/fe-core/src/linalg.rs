//! Sparse symmetric factorizations on top of faer: Cholesky with the
//! symbolic analysis done once and numeric refactorization reused, LDLᵀ
//! inertia (Sturm count), and the static solve `K u = f`.
//!
//! All solves are sequential (`Par::Seq`): on two cores faer's parallel
//! sparse solves were measured 5–15× slower than sequential ones.
//!
//! Cost: AMD ordering and symbolic analysis once, O(nnz(L)) memory; numeric
//! factorization O(Σ_j c_j²) with c_j the column counts of L; each solve
//! O(nnz(L)) per right-hand side.

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::cholesky::ldlt::factor::LdltRegularization;
use faer::linalg::cholesky::llt::factor::LltRegularization;
use faer::sparse::linalg::cholesky::{
    CholeskySymbolicParams, LdltRef, LltRef, SymbolicCholesky, SymbolicCholeskyRaw,
    SymmetricOrdering, factorize_symbolic_cholesky,
};
use faer::{Conj, MatMut, Par, Side};

use crate::error::{CoreError, Result};
use crate::sparse::CscMatrix;

/// A reusable sparse Cholesky factorization `A = L Lᵀ` of a symmetric
/// positive definite matrix (only the lower triangle is read).
#[derive(Debug)]
pub struct SparseCholesky {
    symbolic: SymbolicCholesky<usize>,
    values: Vec<f64>,
    col_ptr: Vec<usize>,
    row_idx: Vec<usize>,
    factorizations: usize,
}

impl SparseCholesky {
    /// Symbolic analysis (AMD ordering) of `a`'s pattern; no numeric work.
    pub fn analyze(a: &CscMatrix) -> Result<Self> {
        if a.nrows() != a.ncols() {
            return Err(CoreError::Dimension {
                context: "SparseCholesky: square matrix",
                expected: a.nrows(),
                got: a.ncols(),
            });
        }
        if a.nrows() == 0 {
            return Err(CoreError::NoFreeDofs);
        }
        let symbolic = factorize_symbolic_cholesky(
            a.as_faer().symbolic(),
            Side::Lower,
            SymmetricOrdering::Amd,
            CholeskySymbolicParams::default(),
        )
        .map_err(|e| CoreError::Backend(format!("symbolic Cholesky: {e:?}")))?;
        let values = vec![0.0; symbolic.len_val()];
        Ok(SparseCholesky {
            symbolic,
            values,
            col_ptr: a.col_ptr().to_vec(),
            row_idx: a.row_idx().to_vec(),
            factorizations: 0,
        })
    }

    /// Analyze and factor in one call.
    pub fn new(a: &CscMatrix, what: &'static str) -> Result<Self> {
        let mut f = Self::analyze(a)?;
        f.factor(a, what)?;
        Ok(f)
    }

    /// Dimension.
    pub fn n(&self) -> usize {
        self.symbolic.nrows()
    }

    /// Stored entries of L.
    pub fn nnz_l(&self) -> usize {
        self.values.len()
    }

    /// How many numeric factorizations this object has performed.
    pub fn factorizations(&self) -> usize {
        self.factorizations
    }

    fn check_pattern(&self, a: &CscMatrix) -> Result<()> {
        if a.col_ptr() != self.col_ptr.as_slice() || a.row_idx() != self.row_idx.as_slice() {
            return Err(CoreError::InvalidArgument(
                "matrix pattern differs from the analysed one".into(),
            ));
        }
        Ok(())
    }

    /// Numeric LLᵀ factorization of `a`, which must have the analysed pattern.
    /// `what` names the matrix in the error when it is not positive definite.
    pub fn factor(&mut self, a: &CscMatrix, what: &'static str) -> Result<()> {
        self.check_pattern(a)?;
        let par = Par::Seq;
        let req = self
            .symbolic
            .factorize_numeric_llt_scratch::<f64>(par, Default::default());
        let mut mem = MemBuffer::try_new(req)
            .map_err(|_| CoreError::Backend("out of memory for Cholesky workspace".into()))?;
        self.symbolic
            .factorize_numeric_llt::<f64>(
                &mut self.values,
                a.as_faer(),
                Side::Lower,
                LltRegularization::default(),
                par,
                MemStack::new(&mut mem),
                Default::default(),
            )
            .map_err(|e| CoreError::NotPositiveDefinite {
                what,
                detail: format!(": {e:?}"),
            })?;
        self.factorizations += 1;
        Ok(())
    }

    /// Solve `A X = B` in place for a column-major block `b` of `n × k`.
    pub fn solve_in_place(&self, b: MatMut<'_, f64>) {
        let par = Par::Seq;
        let req = self.symbolic.solve_in_place_scratch::<f64>(b.ncols(), par);
        let mut mem = MemBuffer::new(req);
        LltRef::<usize, f64>::new(&self.symbolic, &self.values).solve_in_place_with_conj(
            Conj::No,
            b,
            par,
            MemStack::new(&mut mem),
        );
    }

    /// Solve `A x = b` in place for one vector.
    pub fn solve_vec(&self, b: &mut [f64]) -> Result<()> {
        if b.len() != self.n() {
            return Err(CoreError::Dimension {
                context: "SparseCholesky::solve_vec",
                expected: self.n(),
                got: b.len(),
            });
        }
        let n = b.len();
        let m = faer::MatMut::from_column_major_slice_mut(b, n, 1);
        self.solve_in_place(m);
        Ok(())
    }
}

/// Inertia of a symmetric matrix from an LDLᵀ factorization: the number of
/// negative pivots equals the number of negative eigenvalues (Sylvester's law
/// of inertia). Applied to `K − σM` this is the Sturm count: the number of
/// eigenvalues ω² of `(K, M)` below σ.
///
/// The factorization is unpivoted (the fill-reducing AMD order only), as in
/// the Sturm checks of production eigensolvers; a zero pivot (σ exactly on an
/// eigenvalue) is reported as an error so the caller can perturb σ.
pub fn negative_eigenvalue_count(a: &CscMatrix) -> Result<usize> {
    let symbolic = factorize_symbolic_cholesky(
        a.as_faer().symbolic(),
        Side::Lower,
        SymmetricOrdering::Amd,
        CholeskySymbolicParams::default(),
    )
    .map_err(|e| CoreError::Backend(format!("symbolic LDLT: {e:?}")))?;
    inertia_with(&symbolic, a)
}

/// Number of negative pivots of an unpivoted LDLᵀ of `a` using an existing
/// symbolic analysis of the same pattern.
fn inertia_with(symbolic: &SymbolicCholesky<usize>, a: &CscMatrix) -> Result<usize> {
    let mut values = vec![0.0; symbolic.len_val()];
    let par = Par::Seq;
    let req = symbolic.factorize_numeric_ldlt_scratch::<f64>(par, Default::default());
    let mut mem = MemBuffer::try_new(req)
        .map_err(|_| CoreError::Backend("out of memory for LDLT workspace".into()))?;
    symbolic
        .factorize_numeric_ldlt::<f64>(
            &mut values,
            a.as_faer(),
            Side::Lower,
            LdltRegularization {
                dynamic_regularization_signs: None,
                dynamic_regularization_delta: 0.0,
                dynamic_regularization_epsilon: 0.0,
            },
            par,
            MemStack::new(&mut mem),
            Default::default(),
        )
        .map_err(|e| CoreError::Backend(format!("LDLT for the Sturm count: {e:?}")))?;
    let ldlt = LdltRef::<usize, f64>::new(symbolic, &values);
    let mut neg = 0usize;
    match ldlt.symbolic().raw() {
        SymbolicCholeskyRaw::Simplicial(s) => {
            let cp = s.col_ptr();
            for j in 0..s.nrows() {
                if values[cp[j]] < 0.0 {
                    neg += 1;
                }
            }
        }
        SymbolicCholeskyRaw::Supernodal(s) => {
            let sn =
                faer::sparse::linalg::cholesky::supernodal::SupernodalLdltRef::<usize, f64>::new(
                    s, &values,
                );
            for k in 0..s.n_supernodes() {
                let node = sn.supernode(k);
                let v = node.val();
                for i in 0..v.ncols() {
                    if v[(i, i)] < 0.0 {
                        neg += 1;
                    }
                }
            }
        }
    }
    Ok(neg)
}

impl SparseCholesky {
    /// Sturm count of `(K, M)` below `bound` reusing this factorization's
    /// symbolic analysis (AMD order and elimination tree) for the LDLᵀ of
    /// `K − bound·M`, which must have the analysed pattern (it does when
    /// this object factors `K − σM` built by the same `lin_comb`). Moves
    /// the bound by a relative 10⁻⁹ on an exactly zero pivot, as
    /// [`sturm_count`] does.
    pub fn sturm_count_same_pattern(
        &self,
        k: &CscMatrix,
        m: &CscMatrix,
        bound: f64,
    ) -> Result<usize> {
        let mut b = bound;
        let mut last = None;
        for _ in 0..4 {
            let a = k.lin_comb(1.0, m, -b)?;
            self.check_pattern(&a)?;
            match inertia_with(&self.symbolic, &a) {
                Ok(c) => return Ok(c),
                Err(e) => last = Some(e),
            }
            b += 1e-9 * b.abs().max(f64::MIN_POSITIVE);
        }
        Err(last.unwrap_or(CoreError::Backend("Sturm count failed".into())))
    }
}

/// Sturm count of the pencil `(K, M)`: the number of eigenvalues `λ` of
/// `K φ = λ M φ` below `bound`, from the inertia of `K − bound·M`.
///
/// An exactly zero pivot (a singular leading minor of the unpivoted
/// factorization) is avoided by moving the bound by a relative 10⁻⁹ and
/// trying again (at most three times).
pub fn sturm_count(k: &CscMatrix, m: &CscMatrix, bound: f64) -> Result<usize> {
    let mut b = bound;
    let mut last = None;
    for _ in 0..4 {
        let a = k.lin_comb(1.0, m, -b)?;
        match negative_eigenvalue_count(&a) {
            Ok(c) => return Ok(c),
            Err(e) => last = Some(e),
        }
        b += 1e-9 * b.abs().max(f64::MIN_POSITIVE);
    }
    Err(last.unwrap_or(CoreError::Backend("Sturm count failed".into())))
}

/// Static linear solve `K u = f` on the free DOFs (K symmetric positive
/// definite, i.e. enough DOFs constrained to remove rigid-body motion).
pub fn static_solve(k: &CscMatrix, f: &[f64]) -> Result<Vec<f64>> {
    if f.len() != k.nrows() {
        return Err(CoreError::Dimension {
            context: "static_solve load vector",
            expected: k.nrows(),
            got: f.len(),
        });
    }
    if let Some(i) = f.iter().position(|v| !v.is_finite()) {
        return Err(CoreError::NonFinite {
            context: "static_solve load vector",
            index: i,
        });
    }
    let chol = SparseCholesky::new(k, "the stiffness matrix (is the model constrained?)")?;
    let mut u = f.to_vec();
    chol.solve_vec(&mut u)?;
    Ok(u)
}

/// Dot product of two slices of equal length (extra elements of the longer
/// one are ignored), with four partial sums so that it vectorises and
/// drifts less than a single running sum. O(n).
#[inline]
pub fn dot(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len().min(b.len());
    let (a, b) = (&a[..n], &b[..n]);
    let mut s = [0.0f64; 4];
    let ca = a.chunks_exact(4);
    let cb = b.chunks_exact(4);
    let (ra, rb) = (ca.remainder(), cb.remainder());
    for (x, y) in ca.zip(cb) {
        s[0] += x[0] * y[0];
        s[1] += x[1] * y[1];
        s[2] += x[2] * y[2];
        s[3] += x[3] * y[3];
    }
    let mut t = (s[0] + s[1]) + (s[2] + s[3]);
    for (x, y) in ra.iter().zip(rb) {
        t += x * y;
    }
    t
}

/// Euclidean norm of a slice, `√(a·a)` by [`dot`]. O(n).
#[inline]
pub fn norm(a: &[f64]) -> f64 {
    dot(a, a).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn laplacian(n: usize, shift: f64) -> CscMatrix {
        let mut t = Vec::new();
        for i in 0..n {
            t.push((i, i, 2.0 - shift));
            if i + 1 < n {
                t.push((i, i + 1, -1.0));
                t.push((i + 1, i, -1.0));
            }
        }
        CscMatrix::from_triplets(n, n, &t).unwrap()
    }

    #[test]
    fn cholesky_solves() {
        let a = laplacian(50, 0.0);
        let x: Vec<f64> = (0..50).map(|i| (i as f64).sin()).collect();
        let mut b = vec![0.0; 50];
        a.matvec(&x, &mut b);
        let u = static_solve(&a, &b).unwrap();
        for (p, q) in u.iter().zip(&x) {
            assert!((p - q).abs() < 1e-10);
        }
    }

    #[test]
    fn not_positive_definite_is_error() {
        let a = laplacian(10, 3.0);
        assert!(matches!(
            SparseCholesky::new(&a, "A"),
            Err(CoreError::NotPositiveDefinite { .. })
        ));
    }

    #[test]
    fn sturm_count_matches_analytic() {
        // eigenvalues of the 1-D Laplacian: 2 - 2cos(kπ/(n+1))
        for n in [10usize, 200, 3000] {
            for shift in [0.3, 1.0001, 2.5] {
                let a = laplacian(n, shift);
                let expected = (1..=n)
                    .filter(|&k| {
                        2.0 - 2.0 * (k as f64 * std::f64::consts::PI / (n as f64 + 1.0)).cos()
                            < shift
                    })
                    .count();
                assert_eq!(
                    negative_eigenvalue_count(&a).unwrap(),
                    expected,
                    "n={n} shift={shift}"
                );
            }
        }
    }
}
