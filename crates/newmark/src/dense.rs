//! [`DenseSystem`]: dense `M`, `C`, `K(t)` with a Cholesky factorization of
//! the effective matrix, refactored only when the coefficients change or
//! `K(t)` is re-evaluated (the "dense refactoring path").

use faer::linalg::solvers::{Llt, Solve};
use faer::{Mat, MatMut, Side};
use fe_core::integrator::{ImplicitCoefficients, SecondOrderSystem};
use fe_core::{CoreError, Result as CoreResult};

use crate::error::{Result, core_len};
use crate::util::{TimeFn, check_dense, gemv};

/// Callback that overwrites the dense stiffness `K(t)` (N/m, column-major
/// `n × n`) at time `t` (s).
pub type DenseStiffnessFn = Box<dyn FnMut(f64, MatMut<'_, f64>) + Send>;

/// Work counters of a system (russell practice: tests assert them).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct SolveStats {
    /// Numeric factorizations of an effective (or mass) matrix.
    pub factorizations: usize,
    /// Implicit solves performed.
    pub solves: usize,
}

/// Dense `M ü + C u̇ + K(t) u = F(t)` for reduced models of up to a few
/// hundred DOFs. `M` (kg), `C` (N·s/m) and `K` (N/m) are symmetric, `M`
/// positive definite. Each implicit solve with new coefficients or a new
/// `K(t)` factors `c_m M + c_c C + c_k K(t)` (O(n³/3)); with constant `K` and
/// a constant step the factorization is reused (two triangular solves, O(n²)).
pub struct DenseSystem {
    n: usize,
    m: Mat<f64>,
    c: Mat<f64>,
    k: Mat<f64>,
    k_fn: Option<DenseStiffnessFn>,
    k_time: Option<f64>,
    load: TimeFn,
    factor: Option<(ImplicitCoefficients, Llt<f64>)>,
    f: Vec<f64>,
    stats: SolveStats,
}

impl std::fmt::Debug for DenseSystem {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("DenseSystem")
            .field("n", &self.n)
            .field("time_varying_k", &self.k_fn.is_some())
            .field("stats", &self.stats)
            .finish()
    }
}

impl DenseSystem {
    /// A system with constant `K`; `load(t, f)` adds `F(t)` (N) into a zeroed `f`.
    pub fn new(m: Mat<f64>, c: Mat<f64>, k: Mat<f64>, load: TimeFn) -> Result<Self> {
        let n = m.nrows();
        check_dense("DenseSystem M", &m, n)?;
        check_dense("DenseSystem C", &c, n)?;
        check_dense("DenseSystem K", &k, n)?;
        Ok(DenseSystem {
            n,
            m,
            c,
            k,
            k_fn: None,
            k_time: None,
            load,
            factor: None,
            f: vec![0.0; n],
            stats: SolveStats::default(),
        })
    }

    /// A system whose stiffness `K(t)` is written by `k_fn(t, K)` at every
    /// new evaluation time (then the effective matrix is refactored).
    pub fn time_varying(
        m: Mat<f64>,
        c: Mat<f64>,
        k_fn: DenseStiffnessFn,
        load: TimeFn,
    ) -> Result<Self> {
        let n = m.nrows();
        let mut s = Self::new(m, c, Mat::zeros(n, n), load)?;
        s.k_fn = Some(k_fn);
        Ok(s)
    }

    /// Work counters.
    pub fn stats(&self) -> SolveStats {
        self.stats
    }

    fn update_k(&mut self, t: f64) {
        if let Some(kf) = self.k_fn.as_mut() {
            if self.k_time != Some(t) {
                kf(t, self.k.as_mut());
                self.k_time = Some(t);
                self.factor = None;
            }
        }
    }

    fn eval_load(&mut self, t: f64) {
        self.f.fill(0.0);
        (self.load)(t, &mut self.f);
    }
}

impl SecondOrderSystem for DenseSystem {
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
        core_len("DenseSystem::implicit_solve u", self.n, u_pred.len())?;
        core_len("DenseSystem::implicit_solve v", self.n, v_pred.len())?;
        core_len("DenseSystem::implicit_solve x", self.n, x.len())?;
        self.update_k(t);
        if self.factor.as_ref().map(|f| f.0) != Some(co) {
            let s = Mat::from_fn(self.n, self.n, |i, j| {
                co.c_m * self.m[(i, j)] + co.c_c * self.c[(i, j)] + co.c_k * self.k[(i, j)]
            });
            let llt = s
                .llt(Side::Lower)
                .map_err(|e| CoreError::NotPositiveDefinite {
                    what: "DenseSystem effective matrix c_m M + c_c C + c_k K(t)",
                    detail: format!(": {e:?} at t = {t} s"),
                })?;
            self.factor = Some((co, llt));
            self.stats.factorizations += 1;
        }
        self.eval_load(t);
        x.copy_from_slice(&self.f);
        gemv(self.c.as_ref(), v_pred, x, -1.0, true);
        gemv(self.k.as_ref(), u_pred, x, -1.0, true);
        if let Some((_, llt)) = self.factor.as_ref() {
            let n = self.n;
            llt.solve_in_place(MatMut::from_column_major_slice_mut(x, n, 1));
        }
        self.stats.solves += 1;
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
        core_len("DenseSystem::residual", self.n, r.len())?;
        self.update_k(t);
        self.eval_load(t);
        r.copy_from_slice(&self.f);
        gemv(self.m.as_ref(), a, r, -1.0, true);
        gemv(self.c.as_ref(), v, r, -1.0, true);
        gemv(self.k.as_ref(), u, r, -1.0, true);
        Ok(())
    }
}
