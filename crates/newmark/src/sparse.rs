//! [`SparseSystem`]: sparse `M`, `C`, `K(t)` ([`CscMatrix`]) solved with
//! [`SparseCholesky`]: the pattern of `c_m M + c_c C + c_k K` is analysed
//! once (AMD ordering) and the numeric factorization is redone only when the
//! coefficients change or `K(t)` is re-evaluated.

use fe_core::integrator::{ImplicitCoefficients, SecondOrderSystem};
use fe_core::linalg::SparseCholesky;
use fe_core::{CoreError, CscMatrix, Result as CoreResult};

use crate::dense::SolveStats;
use crate::error::{Result, core_len};
use crate::util::TimeFn;

/// The effective matrix `c_m M + c_c C + c_k K` on the union pattern of the
/// three, with index maps for refilling and a symbolic factorization done once.
pub(crate) struct SparseEffective {
    s: CscMatrix,
    map_m: Vec<usize>,
    map_c: Vec<usize>,
    map_k: Vec<usize>,
    chol: SparseCholesky,
    pub(crate) key: Option<ImplicitCoefficients>,
}

fn position_map(s: &CscMatrix, a: &CscMatrix) -> CoreResult<Vec<usize>> {
    let mut map = Vec::with_capacity(a.nnz());
    for j in 0..a.ncols() {
        let (s0, s1) = (s.col_ptr()[j], s.col_ptr()[j + 1]);
        let rows = &s.row_idx()[s0..s1];
        for k in a.col_ptr()[j]..a.col_ptr()[j + 1] {
            let r = a.row_idx()[k];
            let p = rows.binary_search(&r).map_err(|_| {
                CoreError::InvalidArgument(format!(
                    "entry ({r}, {j}) missing from the union pattern"
                ))
            })?;
            map.push(s0 + p);
        }
    }
    Ok(map)
}

impl SparseEffective {
    pub(crate) fn new(m: &CscMatrix, c: &CscMatrix, k: &CscMatrix) -> CoreResult<Self> {
        let n = m.nrows();
        for (what, a) in [("sparse M", m), ("sparse C", c), ("sparse K", k)] {
            if a.nrows() != n || a.ncols() != n {
                return Err(CoreError::Dimension {
                    context: what,
                    expected: n,
                    got: if a.nrows() != n { a.nrows() } else { a.ncols() },
                });
            }
            if let Some(i) = a.values().iter().position(|v| !v.is_finite()) {
                return Err(CoreError::NonFinite {
                    context: what,
                    index: i,
                });
            }
        }
        let s = m.lin_comb(1.0, c, 1.0)?.lin_comb(1.0, k, 1.0)?;
        let map_m = position_map(&s, m)?;
        let map_c = position_map(&s, c)?;
        let map_k = position_map(&s, k)?;
        let chol = SparseCholesky::analyze(&s)?;
        Ok(SparseEffective {
            s,
            map_m,
            map_c,
            map_k,
            chol,
            key: None,
        })
    }

    pub(crate) fn refactor(
        &mut self,
        co: ImplicitCoefficients,
        m: &CscMatrix,
        c: &CscMatrix,
        k: &CscMatrix,
        what: &'static str,
    ) -> CoreResult<()> {
        let vals = self.s.values_mut();
        vals.fill(0.0);
        for (p, v) in self.map_m.iter().zip(m.values()) {
            vals[*p] += co.c_m * v;
        }
        if co.c_c != 0.0 {
            for (p, v) in self.map_c.iter().zip(c.values()) {
                vals[*p] += co.c_c * v;
            }
        }
        if co.c_k != 0.0 {
            for (p, v) in self.map_k.iter().zip(k.values()) {
                vals[*p] += co.c_k * v;
            }
        }
        self.key = None;
        self.chol.factor(&self.s, what)?;
        self.key = Some(co);
        Ok(())
    }

    pub(crate) fn solve(&self, x: &mut [f64]) -> CoreResult<()> {
        self.chol.solve_vec(x)
    }

    pub(crate) fn factorizations(&self) -> usize {
        self.chol.factorizations()
    }
}

/// Sparse `M ü + C u̇ + K(t) u = F(t)` for full FE models: `M` (kg), `C`
/// (N·s/m), `K` (N/m) symmetric [`CscMatrix`]es in full storage, `M + c K`
/// positive definite. Constant `K` with a constant step: one factorization
/// for the whole run, then two sparse triangular solves (O(nnz(L))) per step.
pub struct SparseSystem {
    n: usize,
    m: CscMatrix,
    c: CscMatrix,
    k: CscMatrix,
    k_fn: Option<TimeFn>,
    k_time: Option<f64>,
    load: TimeFn,
    eff: SparseEffective,
    f: Vec<f64>,
    solves: usize,
}

impl std::fmt::Debug for SparseSystem {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("SparseSystem")
            .field("n", &self.n)
            .field("time_varying_k", &self.k_fn.is_some())
            .field("stats", &self.stats())
            .finish()
    }
}

impl SparseSystem {
    /// Constant `K`; `load(t, f)` adds `F(t)` (N) into a zeroed `f`.
    pub fn new(m: CscMatrix, c: CscMatrix, k: CscMatrix, load: TimeFn) -> Result<Self> {
        let eff = SparseEffective::new(&m, &c, &k)?;
        let n = m.nrows();
        Ok(SparseSystem {
            n,
            m,
            c,
            k,
            k_fn: None,
            k_time: None,
            load,
            eff,
            f: vec![0.0; n],
            solves: 0,
        })
    }

    /// Time-varying `K(t)` on the fixed pattern of `k_pattern`:
    /// `k_fn(t, values)` writes the stored values (zeroed before the call,
    /// same order as `k_pattern.values()`) at every new evaluation time, and
    /// the effective matrix is refactored numerically (symbolic reuse).
    pub fn time_varying(
        m: CscMatrix,
        c: CscMatrix,
        k_pattern: CscMatrix,
        k_fn: TimeFn,
        load: TimeFn,
    ) -> Result<Self> {
        let mut s = Self::new(m, c, k_pattern, load)?;
        s.k_fn = Some(k_fn);
        Ok(s)
    }

    /// Work counters.
    pub fn stats(&self) -> SolveStats {
        SolveStats {
            factorizations: self.eff.factorizations(),
            solves: self.solves,
        }
    }

    fn update_k(&mut self, t: f64) {
        if let Some(kf) = self.k_fn.as_mut() {
            if self.k_time != Some(t) {
                let v = self.k.values_mut();
                v.fill(0.0);
                kf(t, v);
                self.k_time = Some(t);
                self.eff.key = None;
            }
        }
    }
}

impl SecondOrderSystem for SparseSystem {
    fn n(&self) -> usize {
        self.n
    }

    fn implicit_solve(
        &mut self,
        t: f64,
        co: ImplicitCoefficients,
        u_pred: &[f64],
        v_pred: &[f64],
        x: &mut [f64],
    ) -> CoreResult<()> {
        core_len("SparseSystem::implicit_solve u", self.n, u_pred.len())?;
        core_len("SparseSystem::implicit_solve v", self.n, v_pred.len())?;
        core_len("SparseSystem::implicit_solve x", self.n, x.len())?;
        self.update_k(t);
        if self.eff.key != Some(co) {
            self.eff.refactor(
                co,
                &self.m,
                &self.c,
                &self.k,
                "SparseSystem effective matrix c_m M + c_c C + c_k K(t)",
            )?;
        }
        self.f.fill(0.0);
        (self.load)(t, &mut self.f);
        x.copy_from_slice(&self.f);
        self.c.matvec_add(-1.0, v_pred, x);
        self.k.matvec_add(-1.0, u_pred, x);
        self.eff.solve(x)?;
        self.solves += 1;
        Ok(())
    }

    fn residual(
        &mut self,
        t: f64,
        u: &[f64],
        v: &[f64],
        a: &[f64],
        r: &mut [f64],
    ) -> CoreResult<()> {
        core_len("SparseSystem::residual", self.n, r.len())?;
        self.update_k(t);
        self.f.fill(0.0);
        (self.load)(t, &mut self.f);
        r.copy_from_slice(&self.f);
        self.m.matvec_add(-1.0, a, r);
        self.c.matvec_add(-1.0, v, r);
        self.k.matvec_add(-1.0, u, r);
        Ok(())
    }
}
