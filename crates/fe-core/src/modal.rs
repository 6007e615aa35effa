//! Lowest eigenpairs of the generalized symmetric problem `K φ = ω² M φ`.
//!
//! # Method
//! * **Sparse path** (default for `n > DENSE_LIMIT`): `K − σM` is factored
//!   once by sparse Cholesky with a shift σ < 0 (so that free-free
//!   structures, whose `K` is singular, still factor), and a thick-restart
//!   Lanczos method with full re-orthogonalisation (twice, classical
//!   Gram–Schmidt in the M-inner product) runs on the M-self-adjoint operator
//!   `Op = (K − σM)⁻¹ M`, whose eigenvalues `θ = 1/(λ − σ)` are largest for
//!   the lowest `λ = ω²` (Wu & Simon, SIAM J. Matrix Anal. Appl. 22, 2000;
//!   Ericsson & Ruhe, Math. Comp. 35, 1980). Converged Ritz pairs are locked
//!   and deflated. Each restart also injects a fresh random vector, so that
//!   repeated eigenvalues (axisymmetric parts, the six rigid-body modes of a
//!   free body) are found: a single Krylov sequence holds only one vector
//!   per eigenspace.
//! * **Sturm check**: after convergence, the inertia of an LDLᵀ factorization
//!   of `K − bM`, with `b` just above the highest returned eigenvalue, counts
//!   the eigenvalues below `b` (Sylvester). If the solver holds fewer, it
//!   keeps iterating; if it cannot close the gap within the cap, it returns
//!   [`CoreError::MissedModes`].
//! * **Dense path** (small systems): Cholesky `M = L Lᵀ`, then the standard
//!   symmetric problem `L⁻¹ K L⁻ᵀ y = λ y` by faer's `self_adjoint_eigen`.
//!
//! Every loop has a cap; failure to converge is an error naming how many
//! pairs converged and the worst residual.
//!
//! # Cost
//! One symbolic + numeric Cholesky of `K − σM`, one LDLᵀ for the Sturm
//! check, and per Lanczos step one sparse solve (O(nnz(L))), one sparse
//! matrix-vector product and O(n · (m + locked)) orthogonalisation work,
//! with `m` the basis size (about `2·modes`). Memory: `3 · n · m` floats for
//! the basis, `M·`basis and `Op·`basis, plus the factor.

use faer::linalg::matmul::matmul;
use faer::{Accum, Mat, MatMut, MatRef, Par, Side};

use crate::linalg::{dot, norm};

use crate::error::{CoreError, Result};
use crate::linalg::SparseCholesky;
use crate::rng::SplitMix64;
use crate::sparse::CscMatrix;

/// Systems up to this size use the dense path by default.
pub const DENSE_LIMIT: usize = 400;

/// Restarts without progress on a Sturm-count gap before giving up on it.
const STURM_PATIENCE: usize = 8;

/// Largest system for which a persistent Sturm-count gap falls back to the
/// dense solver instead of returning [`CoreError::MissedModes`].
pub const DENSE_FALLBACK_LIMIT: usize = 3000;

/// Options of [`solve_modes`].
#[derive(Debug, Clone, PartialEq)]
pub struct ModalOptions {
    /// Number of lowest modes wanted.
    pub modes: usize,
    /// Shift σ (rad²/s²) of the factorization `K − σM`; must be negative.
    /// `None`: `−10⁻⁶ · mean(diag K)/mean(diag M)`, a scale-free value well
    /// below the first elastic eigenvalue of practical meshes.
    pub shift: Option<f64>,
    /// Relative residual tolerance of the Lanczos Ritz pairs,
    /// `‖Op u − θ u‖ ≤ tol · θ ‖u‖` (Euclidean norms).
    pub tol: f64,
    /// Cap on Lanczos restarts.
    pub max_restarts: usize,
    /// Run the Sturm-sequence check (one extra LDLᵀ factorization).
    pub sturm_check: bool,
    /// Force the dense (`Some(true)`) or sparse (`Some(false)`) path.
    pub dense: Option<bool>,
    /// Seed of the start vectors (results are deterministic for a seed).
    pub seed: u64,
    /// Block size of the Krylov expansion (1–16). The operator is applied
    /// to `p` vectors at once (one multi-RHS sparse solve, several times
    /// cheaper per vector than single solves), and a block of `p` start
    /// vectors finds eigenvalues of multiplicity up to `p` in one sweep;
    /// higher multiplicities are completed through the Sturm check.
    pub block: usize,
}

impl Default for ModalOptions {
    fn default() -> Self {
        ModalOptions {
            modes: 10,
            shift: None,
            tol: 1e-10,
            max_restarts: 200,
            sturm_check: true,
            dense: None,
            seed: 0x5eed_f1e7,
            block: 6,
        }
    }
}

impl ModalOptions {
    /// Options asking for `modes` modes, other fields default.
    pub fn with_modes(modes: usize) -> Self {
        ModalOptions {
            modes,
            ..Default::default()
        }
    }
}

/// Work counters of a modal solve.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ModalStats {
    /// Numeric factorizations (Cholesky and LDLᵀ).
    pub factorizations: usize,
    /// Applications of the operator (sparse solves).
    pub operator_applications: usize,
    /// Lanczos restarts.
    pub restarts: usize,
    /// Whether the dense path was used.
    pub dense: bool,
    /// Wall time of the factorization of `K − σM` (symbolic + numeric), s.
    pub factor_seconds: f64,
    /// Wall time of the Sturm-sequence factorizations, s.
    pub sturm_seconds: f64,
    /// Wall time of everything else (Lanczos iterations, refinement), s.
    pub iteration_seconds: f64,
}

/// Result of the Sturm-sequence check.
#[derive(Debug, Clone, PartialEq)]
pub struct SturmCheck {
    /// Bound `b` (rad²/s²) just above the highest returned eigenvalue.
    pub bound: f64,
    /// Eigenvalues below `b` according to the inertia of `K − bM`.
    pub count: usize,
}

/// Eigenpairs of `K φ = ω² M φ`, ascending, mass-normalised (`φᵀ M φ = 1`).
#[derive(Debug, Clone)]
pub struct ModalResult {
    /// Eigenvalues `λ = ω²` (rad²/s²), ascending.
    pub eigenvalues: Vec<f64>,
    /// Mode shapes, one `Vec` of length n per mode.
    pub modes: Vec<Vec<f64>>,
    /// Backward errors `‖Kφ − λMφ‖ / ((‖K‖ + |λ|‖M‖)‖φ‖)` per mode
    /// (∞-norms of the matrices, 2-norms of vectors; Higham & Higham, SIAM
    /// J. Matrix Anal. Appl. 20, 1998): the relative perturbation of K and M
    /// for which the pair is exact. Meaningful for rigid-body modes too.
    pub residuals: Vec<f64>,
    /// Largest `|φᵢᵀ M φⱼ − δᵢⱼ|`.
    pub orthogonality_error: f64,
    /// The Sturm check, when it was run.
    pub sturm: Option<SturmCheck>,
    /// Work counters.
    pub stats: ModalStats,
}

impl ModalResult {
    /// Natural frequencies (Hz): `sign(λ)·√|λ| / 2π`, so rigid-body modes
    /// show as values near zero (of either sign, at round-off level).
    pub fn frequencies_hz(&self) -> Vec<f64> {
        self.eigenvalues
            .iter()
            .map(|&l| l.signum() * l.abs().sqrt() / (2.0 * std::f64::consts::PI))
            .collect()
    }
}

/// Lowest `opts.modes` eigenpairs of `(K, M)`.
///
/// `K` symmetric positive semi-definite, `M` symmetric positive definite,
/// both full symmetric storage of the same dimension.
pub fn solve_modes(k: &CscMatrix, m: &CscMatrix, opts: &ModalOptions) -> Result<ModalResult> {
    let n = k.nrows();
    if n == 0 {
        return Err(CoreError::NoFreeDofs);
    }
    if k.ncols() != n || m.nrows() != n || m.ncols() != n {
        return Err(CoreError::Dimension {
            context: "solve_modes K and M",
            expected: n,
            got: m.nrows(),
        });
    }
    if opts.modes == 0 {
        return Err(CoreError::InvalidArgument(
            "modes must be at least 1".into(),
        ));
    }
    if let Some(i) = k
        .values()
        .iter()
        .chain(m.values())
        .position(|v| !v.is_finite())
    {
        return Err(CoreError::NonFinite {
            context: "K or M values",
            index: i,
        });
    }
    if let Some(i) = m.diag().iter().position(|&d| !(d > 0.0)) {
        return Err(CoreError::MasslessDof {
            dof: format!("free DOF {i}"),
            index: i,
            value: m.get(i, i),
        });
    }
    for (what, a) in [("K", k), ("M", m)] {
        let asym = a.asymmetry();
        if asym > 1e-10 {
            return Err(CoreError::InvalidArgument(format!(
                "{what} is not symmetric (relative asymmetry {asym:.2e})"
            )));
        }
    }
    let dense = opts
        .dense
        .unwrap_or(n <= DENSE_LIMIT || opts.modes * 3 >= n);
    let mut res = if dense {
        dense_modes(k, m, opts.modes.min(n), opts.shift)?
    } else {
        lanczos_modes(k, m, opts)?
    };
    finish(k, m, &mut res);
    Ok(res)
}

/// Rayleigh-quotient refinement, M-normalisation, residuals and
/// orthogonality. The Rayleigh quotient `φᵀKφ/φᵀMφ` has an error quadratic
/// in the eigenvector error, whereas `σ + 1/θ` (Lanczos) or the dense
/// eigenvalue carry absolute errors of order ε·λ_max: for rigid-body modes
/// (λ = 0) that difference is the one between 10⁻¹ Hz and 10⁻⁶ Hz.
fn finish(k: &CscMatrix, m: &CscMatrix, res: &mut ModalResult) {
    let n = k.nrows();
    let norm_inf = |a: &CscMatrix| -> f64 {
        let mut rows = vec![0.0f64; a.nrows()];
        for j in 0..a.ncols() {
            for p in a.col_ptr()[j]..a.col_ptr()[j + 1] {
                rows[a.row_idx()[p]] += a.values()[p].abs();
            }
        }
        rows.into_iter().fold(0.0, f64::max)
    };
    let (nk_inf, nm_inf) = (norm_inf(k), norm_inf(m));
    // one K and one M product per mode serve the Rayleigh quotient, the
    // normalisation, the backward error and the orthogonality check
    let nm = res.modes.len();
    let mut all: Vec<f64> = Vec::with_capacity(n * nm);
    for phi in &res.modes {
        all.extend_from_slice(phi);
    }
    let mut kall = vec![0.0; n * nm];
    let mut mall = vec![0.0; n * nm];
    k.matmat_symmetric(&all, nm, &mut kall);
    m.matmat_symmetric(&all, nm, &mut mall);
    let mut entries: Vec<(f64, Vec<f64>, Vec<f64>, f64)> = Vec::with_capacity(nm);
    for (i, (mut phi, lam0)) in std::mem::take(&mut res.modes)
        .into_iter()
        .zip(std::mem::take(&mut res.eigenvalues))
        .enumerate()
    {
        let mut kx = kall[i * n..(i + 1) * n].to_vec();
        let mut mx = mall[i * n..(i + 1) * n].to_vec();
        let mm = dot(&phi, &mx);
        let mut lam = lam0;
        if mm > 0.0 {
            lam = dot(&phi, &kx) / mm;
            let s = 1.0 / mm.sqrt();
            phi.iter_mut().for_each(|v| *v *= s);
            mx.iter_mut().for_each(|v| *v *= s);
            kx.iter_mut().for_each(|v| *v *= s);
        }
        let r: f64 = kx
            .iter()
            .zip(&mx)
            .map(|(a, b)| (a - lam * b).powi(2))
            .sum::<f64>()
            .sqrt();
        let scale = ((nk_inf + lam.abs() * nm_inf) * norm(&phi)).max(f64::MIN_POSITIVE);
        entries.push((lam, phi, mx, r / scale));
    }
    entries.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut worst = 0.0f64;
    for i in 0..entries.len() {
        for j in 0..=i {
            let d = dot(&entries[i].1, &entries[j].2) - if i == j { 1.0 } else { 0.0 };
            worst = worst.max(d.abs());
        }
    }
    res.orthogonality_error = worst;
    res.residuals.clear();
    for (lam, phi, _, r) in entries {
        res.eigenvalues.push(lam);
        res.modes.push(phi);
        res.residuals.push(r);
    }
}

/// Dense path in shift-invert form: `K − σM = L Lᵀ` (σ < 0), then the
/// standard symmetric problem `L⁻¹ M L⁻ᵀ y = θ y` with `θ = 1/(λ − σ)`,
/// `φ = L⁻ᵀ y`; the wanted lowest λ are the largest θ, which a symmetric
/// eigensolver resolves to relative accuracy ε, so low and rigid-body
/// modes stay accurate even when `λ_max/λ_min` is 10¹⁵ (the direct
/// `M = LLᵀ` reduction loses them to ε·λ_max).
pub fn dense_modes(
    k: &CscMatrix,
    m: &CscMatrix,
    modes: usize,
    shift: Option<f64>,
) -> Result<ModalResult> {
    let n = k.nrows();
    let sigma = shift.unwrap_or_else(|| default_shift(k, m));
    if sigma >= 0.0 || !sigma.is_finite() {
        return Err(CoreError::InvalidArgument(format!(
            "the shift must be negative and finite, got {sigma}"
        )));
    }
    let a = Mat::<f64>::from_fn(n, n, |i, j| k.get(i, j) - sigma * m.get(i, j));
    let md = Mat::<f64>::from_fn(n, n, |i, j| m.get(i, j));
    let llt = a
        .llt(Side::Lower)
        .map_err(|e| CoreError::NotPositiveDefinite {
            what: "K − σM (is M positive definite? are there mechanisms?)",
            detail: format!(": {e:?}"),
        })?;
    let l = llt.L();
    // B = L⁻¹ M L⁻ᵀ: solve L X = M, then L B = Xᵀ (B symmetric).
    let mut x = md;
    l.solve_lower_triangular_in_place(x.as_mut());
    let mut b = x.transpose().to_owned();
    l.solve_lower_triangular_in_place(b.as_mut());
    let b = Mat::<f64>::from_fn(n, n, |i, j| 0.5 * (b[(i, j)] + b[(j, i)]));
    let evd = b
        .self_adjoint_eigen(Side::Lower)
        .map_err(|e| CoreError::NotConverged {
            method: "dense symmetric eigensolver",
            iterations: 0,
            detail: format!("{e:?}"),
        })?;
    let s = evd.S().column_vector();
    let u = evd.U();
    let want = modes.min(n);
    // largest θ first
    let mut y = Mat::<f64>::from_fn(n, want, |i, j| u[(i, n - 1 - j)]);
    l.transpose().solve_upper_triangular_in_place(y.as_mut());
    let eigenvalues = (0..want).map(|j| sigma + 1.0 / s[n - 1 - j]).collect();
    let modes_v = (0..want)
        .map(|j| (0..n).map(|i| y[(i, j)]).collect())
        .collect();
    Ok(ModalResult {
        eigenvalues,
        modes: modes_v,
        residuals: Vec::new(),
        orthogonality_error: 0.0,
        sturm: None,
        stats: ModalStats {
            dense: true,
            factorizations: 1,
            ..Default::default()
        },
    })
}

/// Column blocks stored contiguously (column-major `n × cols`), so that
/// projections and restarts are BLAS-2/3 products (faer `matmul`).
struct Cols {
    n: usize,
    data: Vec<f64>,
}

impl Cols {
    fn new(n: usize, cap: usize) -> Self {
        Cols {
            n,
            data: Vec::with_capacity(n * cap),
        }
    }
    fn len(&self) -> usize {
        self.data.len() / self.n.max(1)
    }
    fn col(&self, j: usize) -> &[f64] {
        &self.data[j * self.n..(j + 1) * self.n]
    }
    fn push(&mut self, x: &[f64]) {
        self.data.extend_from_slice(x);
    }
    fn mat(&self) -> MatRef<'_, f64> {
        MatRef::from_column_major_slice(&self.data, self.n, self.len())
    }
    /// `c = selfᵀ x`
    fn t_mul(&self, x: &[f64]) -> Vec<f64> {
        let mut c = vec![0.0; self.len()];
        if !c.is_empty() {
            let xm = MatRef::from_column_major_slice(x, self.n, 1);
            let cm = MatMut::from_column_major_slice_mut(&mut c, self.len(), 1);
            matmul(
                cm,
                Accum::Replace,
                self.mat().transpose(),
                xm,
                1.0,
                Par::Seq,
            );
        }
        c
    }
    /// `x −= self · c`
    fn sub_mul(&self, c: &[f64], x: &mut [f64]) {
        if c.is_empty() {
            return;
        }
        let cm = MatRef::from_column_major_slice(c, self.len(), 1);
        let xm = MatMut::from_column_major_slice_mut(x, self.n, 1);
        matmul(xm, Accum::Add, self.mat(), cm, -1.0, Par::Seq);
    }
    /// `self · Y` as a new block (Y is `len × k`).
    fn times(&self, y: MatRef<'_, f64>) -> Cols {
        let k = y.ncols();
        let mut out = vec![0.0; self.n * k];
        if k > 0 && self.len() > 0 {
            let om = MatMut::from_column_major_slice_mut(&mut out, self.n, k);
            matmul(om, Accum::Replace, self.mat(), y, 1.0, Par::Seq);
        }
        Cols {
            n: self.n,
            data: out,
        }
    }
}

/// The Lanczos basis: V (M-orthonormal), MV and W = Op V.
struct Basis {
    v: Cols,
    mv: Cols,
    w: Cols,
}

impl Basis {
    /// Empty basis of vectors of length `n`, room for `cap` columns.
    fn new(n: usize, cap: usize) -> Self {
        Basis {
            v: Cols::new(n, cap),
            mv: Cols::new(n, cap),
            w: Cols::new(n, cap),
        }
    }
}

struct Locked {
    x: Cols,
    mx: Cols,
    theta: Vec<f64>,
}

struct Op<'a> {
    m: &'a CscMatrix,
    chol: SparseCholesky,
    applications: usize,
}

impl Op<'_> {
    /// Overwrite the `k` columns of `block` (`n × k`, column-major, holding
    /// `M x` for each vector x) by `(K − σM)⁻¹ M x` in one multi-RHS solve.
    fn solve_block(&mut self, block: &mut [f64], k: usize) -> Result<()> {
        let n = self.m.nrows();
        if block.len() != n * k {
            return Err(CoreError::Dimension {
                context: "Lanczos block solve",
                expected: n * k,
                got: block.len(),
            });
        }
        self.chol
            .solve_in_place(MatMut::from_column_major_slice_mut(block, n, k));
        self.applications += k;
        Ok(())
    }
}

/// Modified Gram–Schmidt of `x` against the M-orthonormal block `xs`
/// (column-major, with its M-products `mxs`), twice; `mx` (= M x) is
/// updated by the same combinations, so no sparse product is needed.
fn mgs_against(x: &mut [f64], mx: &mut [f64], xs: &[f64], mxs: &[f64]) {
    let n = x.len();
    for _ in 0..2 {
        for (xa, ma) in xs.chunks_exact(n).zip(mxs.chunks_exact(n)) {
            let c = dot(ma, x);
            for i in 0..n {
                x[i] -= c * xa[i];
                mx[i] -= c * ma[i];
            }
        }
    }
}

/// `X −= V (MVᵀ X)` for a block `X` of `k` columns (column-major, length
/// `n·k`): one pass of block classical Gram–Schmidt in the M-inner product.
fn block_project_out(mv: &Cols, v: &Cols, xb: &mut [f64], k: usize) {
    let m = v.len();
    if m == 0 || k == 0 {
        return;
    }
    let n = v.n;
    let mut c = vec![0.0; m * k];
    {
        let xm = MatRef::from_column_major_slice(xb, n, k);
        let cm = MatMut::from_column_major_slice_mut(&mut c, m, k);
        matmul(cm, Accum::Replace, mv.mat().transpose(), xm, 1.0, Par::Seq);
    }
    let cm = MatRef::from_column_major_slice(&c, m, k);
    let xm = MatMut::from_column_major_slice_mut(xb, n, k);
    matmul(xm, Accum::Add, v.mat(), cm, -1.0, Par::Seq);
}

/// M-orthogonalise `x` against the locked vectors and the basis (classical
/// Gram–Schmidt, applied twice: "twice is enough", Giraud et al. 2005).
/// Returns the M-norm of the result and its M-product.
fn orthogonalize(x: &mut [f64], m: &CscMatrix, locked: &Locked, basis: &Basis) -> (f64, Vec<f64>) {
    for _ in 0..2 {
        let cl = locked.mx.t_mul(x);
        locked.x.sub_mul(&cl, x);
        let cb = basis.mv.t_mul(x);
        basis.v.sub_mul(&cb, x);
    }
    let mut mx = vec![0.0; x.len()];
    m.matvec_symmetric(x, &mut mx);
    let nrm = dot(x, &mx).max(0.0).sqrt();
    (nrm, mx)
}

fn default_shift(k: &CscMatrix, m: &CscMatrix) -> f64 {
    let dk: f64 = k.diag().iter().map(|v| v.abs()).sum();
    let dm: f64 = m.diag().iter().map(|v| v.abs()).sum();
    if dm > 0.0 && dk > 0.0 {
        -1e-6 * dk / dm
    } else {
        -1.0
    }
}

/// Thick-restart block Lanczos as a state with one function per phase, each
/// with its own scratch: [`Lanczos::expand`] grows the M-orthonormal basis
/// by blocks of `p` operator applications, [`Lanczos::rayleigh_ritz`] solves
/// the projected problem, [`Lanczos::lock`] locks the converged Ritz pairs,
/// [`Lanczos::count_check`] compares the locked count with the Sturm count
/// and [`Lanczos::restart`] keeps the best unconverged Ritz vectors.
struct Lanczos<'a> {
    k: &'a CscMatrix,
    m: &'a CscMatrix,
    opts: &'a ModalOptions,
    n: usize,
    /// Shift σ of `Op = (K − σM)⁻¹ M` (rad²/s²).
    sigma: f64,
    /// Pairs wanted.
    nev: usize,
    /// Block size.
    p: usize,
    /// Pairs to converge: `nev` plus a few guard pairs, so that a cluster
    /// straddling the cut is resolved before the Sturm check.
    target: usize,
    /// Basis size at which the iteration restarts.
    ncv: usize,
    op: Op<'a>,
    rng: SplitMix64,
    locked: Locked,
    basis: Basis,
    /// Projected matrix `T = Vᵀ M W`, square, row-major.
    t: Vec<Vec<f64>>,
    /// Candidates to expand with before the block-Krylov continuation.
    pending: Vec<Vec<f64>>,
    restarts: usize,
    factorizations: usize,
    sturm: Option<SturmCheck>,
    worst_residual: f64,
    sturm_missing: usize,
    /// (pairs found below the Sturm bound, restart) when a mismatch was
    /// first seen.
    mismatch: Option<(usize, usize)>,
    t_start: std::time::Instant,
    factor_seconds: f64,
    sturm_seconds: f64,
}

/// Ritz pairs of one Rayleigh–Ritz step: the candidates (positive θ,
/// descending, i.e. lowest λ first) with their vectors `U`, `M U`, `Op U`.
struct Ritz {
    theta: Vec<f64>,
    uu: Cols,
    mu: Cols,
    wu: Cols,
    /// Unconverged Ritz vectors to keep at the restart.
    n_keep: usize,
    /// Pairs still wanted before this step's locking.
    still_wanted: usize,
    /// Largest θ seen (locked or candidate), ≈ ‖Op‖.
    theta_max: f64,
}

/// What the lock step leaves for the restart.
struct Unlocked {
    /// Candidates (indices into [`Ritz::theta`]) kept in the basis.
    kept: Vec<usize>,
    /// Residuals of the best unconverged pairs (they continue the Krylov
    /// sequence).
    residual_dirs: Vec<Vec<f64>>,
    /// Whether the step locked at least one pair.
    newly_locked: bool,
}

/// Outcome of the count check after a lock step.
enum Count {
    /// All wanted pairs are locked (and the Sturm count agrees).
    Done,
    /// Continue, adding this many random start vectors at the restart.
    Continue { extra_random: usize },
    /// A persistent Sturm-count gap ended in the dense fallback.
    Exit(ModalResult),
}

impl<'a> Lanczos<'a> {
    /// Factor `K − σM` and set up an empty basis.
    fn new(k: &'a CscMatrix, m: &'a CscMatrix, opts: &'a ModalOptions) -> Result<Self> {
        let n = k.nrows();
        let sigma = opts.shift.unwrap_or_else(|| default_shift(k, m));
        if sigma >= 0.0 || !sigma.is_finite() {
            return Err(CoreError::InvalidArgument(format!(
                "the shift must be negative and finite, got {sigma}"
            )));
        }
        let nev = opts.modes.min(n);
        let p = opts.block.clamp(1, 16);
        let target = (nev + nev.div_ceil(4).max(2)).min(n);
        let ncv = (2 * target + p).max(target + 20).min(n);

        let t_start = std::time::Instant::now();
        let shifted = k.lin_comb(1.0, m, -sigma)?;
        let chol = SparseCholesky::new(
            &shifted,
            "K − σM (is M positive definite? are there mechanisms?)",
        )?;
        let factor_seconds = t_start.elapsed().as_secs_f64();
        Ok(Lanczos {
            k,
            m,
            opts,
            n,
            sigma,
            nev,
            p,
            target,
            ncv,
            op: Op {
                m,
                chol,
                applications: 0,
            },
            rng: SplitMix64::new(opts.seed),
            locked: Locked {
                x: Cols::new(n, target + 8),
                mx: Cols::new(n, target + 8),
                theta: Vec::new(),
            },
            basis: Basis::new(n, ncv),
            t: Vec::new(),
            pending: Vec::new(),
            restarts: 0,
            factorizations: 1,
            sturm: None,
            worst_residual: f64::INFINITY,
            sturm_missing: 0,
            mismatch: None,
            t_start,
            factor_seconds,
            sturm_seconds: 0.0,
        })
    }

    /// Run the phases until the wanted pairs are locked and counted.
    fn run(mut self) -> Result<ModalResult> {
        loop {
            self.expand()?;
            if self.basis.v.len() == 0 {
                break;
            }
            let ritz = self.rayleigh_ritz()?;
            let unlocked = self.lock(&ritz);
            let extra_random = match self.count_check(unlocked.newly_locked)? {
                Count::Done => break,
                Count::Exit(result) => return Ok(result),
                Count::Continue { extra_random } => extra_random,
            };
            self.check_restart_cap()?;
            self.restart(&ritz, unlocked, extra_random);
            if self.locked.theta.len() >= self.n {
                break;
            }
        }
        self.into_result()
    }

    // ---- expand ------------------------------------------------------------

    /// Expand the basis (block Krylov of block size p, with full
    /// re-orthogonalisation) up to `ncv` vectors.
    fn expand(&mut self) -> Result<()> {
        let cap = self.ncv.min(self.n - self.locked.theta.len());
        while self.basis.v.len() < cap {
            let nb = self.p.min(cap - self.basis.v.len());
            if self.expand_block(nb)? < nb {
                break;
            }
        }
        Ok(())
    }

    /// Gather a block of up to `nb` new M-orthonormal vectors, then apply
    /// the operator to the whole block with one multi-RHS solve (a block
    /// solve costs far less per vector than single solves) and extend `T`.
    /// Returns how many vectors were added.
    fn expand_block(&mut self, nb: usize) -> Result<usize> {
        let n = self.n;
        let j0 = self.basis.v.len();
        let mut xb = self.gather_block(j0, nb);
        let (mxb, added) = self.orthonormalize_block(&mut xb, nb);
        for b in 0..added {
            self.basis.v.push(&xb[b * n..(b + 1) * n]);
            self.basis.mv.push(&mxb[b * n..(b + 1) * n]);
        }
        if added == 0 {
            return Ok(0);
        }
        let mut w_block = self.basis.mv.data[j0 * n..(j0 + added) * n].to_vec();
        self.op.solve_block(&mut w_block, added)?;
        for b in 0..added {
            self.basis.w.push(&w_block[b * n..(b + 1) * n]);
        }
        self.extend_projection(j0, added);
        Ok(added)
    }

    /// Candidates: pending directions, else the block-Krylov continuation
    /// `W[:, j − p]`, else random (column-major `n × nb`).
    fn gather_block(&mut self, j0: usize, nb: usize) -> Vec<f64> {
        let (n, p) = (self.n, self.p);
        let mut xb: Vec<f64> = Vec::with_capacity(n * nb);
        for b in 0..nb {
            match self.pending.pop() {
                Some(x) => xb.extend_from_slice(&x),
                None if j0 + b >= p => xb.extend_from_slice(self.basis.w.col(j0 + b - p)),
                None => xb.extend(random_vector(&mut self.rng, n)),
            }
        }
        xb
    }

    /// M-orthonormalise the block `xb` against the locked vectors, the basis
    /// and itself; a candidate that lies in the current space is replaced
    /// by a random vector. Returns `M xb` and how many leading columns are
    /// valid.
    fn orthonormalize_block(&mut self, xb: &mut [f64], nb: usize) -> (Vec<f64>, usize) {
        let n = self.n;
        let norms0: Vec<f64> = (0..nb).map(|b| norm(&xb[b * n..(b + 1) * n])).collect();
        // block classical Gram–Schmidt against locked vectors and basis,
        // twice, as BLAS-3 products
        for _ in 0..2 {
            block_project_out(&self.locked.mx, &self.locked.x, xb, nb);
            block_project_out(&self.basis.mv, &self.basis.v, xb, nb);
        }
        let mut mxb = vec![0.0; n * nb];
        self.m.matmat_symmetric(xb, nb, &mut mxb);
        // within the block: modified Gram–Schmidt in the M-inner product,
        // twice, keeping M·x consistent without further sparse products
        let mut added = 0usize;
        for b in 0..nb {
            let (head, tail) = xb.split_at_mut(b * n);
            let (mhead, mtail) = mxb.split_at_mut(b * n);
            let x = &mut tail[..n];
            let mx = &mut mtail[..n];
            mgs_against(x, mx, &head[..added * n], &mhead[..added * n]);
            let mut nrm = dot(x, mx).max(0.0).sqrt();
            if !(norm(x) > 1e-10 * norms0[b].max(f64::MIN_POSITIVE)) || !(nrm > 0.0) {
                // the candidate lies in the current space: take a random one
                let mut r = random_vector(&mut self.rng, n);
                let (_, mut mr) = orthogonalize(&mut r, self.m, &self.locked, &self.basis);
                mgs_against(&mut r, &mut mr, &head[..added * n], &mhead[..added * n]);
                nrm = dot(&r, &mr).max(0.0).sqrt();
                if !(nrm > 0.0) {
                    break;
                }
                x.copy_from_slice(&r);
                mx.copy_from_slice(&mr);
            }
            for (xi, mi) in x.iter_mut().zip(mx.iter_mut()) {
                *xi /= nrm;
                *mi /= nrm;
            }
            added += 1;
        }
        (mxb, added)
    }

    /// New columns `j0..j0+added` of `T = Vᵀ M W` (and their mirror for the
    /// old rows; `T` is symmetrised before use) in one BLAS-3 product
    /// `MVᵀ · W[:, j0..j0+added]`.
    fn extend_projection(&mut self, j0: usize, added: usize) {
        let n = self.n;
        let mtot = j0 + added;
        for row in self.t.iter_mut() {
            row.resize(mtot, 0.0);
        }
        self.t.resize(mtot, vec![0.0; mtot]);
        let wnew =
            MatRef::from_column_major_slice(&self.basis.w.data[j0 * n..(j0 + added) * n], n, added);
        let mut cblk = Mat::<f64>::zeros(mtot, added);
        matmul(
            cblk.as_mut(),
            Accum::Replace,
            self.basis.mv.mat().transpose(),
            wnew,
            1.0,
            Par::Seq,
        );
        for b in 0..added {
            for i in 0..mtot {
                let v = cblk[(i, b)];
                // column j0+b exactly; its mirror for the old rows (the
                // new-new block gets both triangles from its columns)
                self.t[i][j0 + b] = v;
                if i < j0 {
                    self.t[j0 + b][i] = v;
                }
            }
        }
    }

    // ---- Rayleigh–Ritz -----------------------------------------------------

    /// Eigenpairs of the symmetrised `T` and the Ritz vectors of the
    /// candidates, in three BLAS-3 products.
    fn rayleigh_ritz(&self) -> Result<Ritz> {
        let mb = self.basis.v.len();
        let t = &self.t;
        let tm = Mat::<f64>::from_fn(mb, mb, |i, j| 0.5 * (t[i][j] + t[j][i]));
        let evd = tm
            .self_adjoint_eigen(Side::Lower)
            .map_err(|e| CoreError::NotConverged {
                method: "projected eigenproblem in Lanczos",
                iterations: self.restarts,
                detail: format!("{e:?}"),
            })?;
        let s = evd.S().column_vector();
        let u = evd.U();
        let still_wanted = self.target.saturating_sub(self.locked.theta.len());
        let n_keep = (still_wanted + (mb.saturating_sub(still_wanted)) / 2).clamp(1, mb.max(1));
        // candidates: descending θ (lowest λ first), positive θ only
        let cand: Vec<usize> = (0..mb)
            .rev()
            .filter(|&i| s[i] > 0.0)
            .take(n_keep + self.p)
            .collect();
        let y = Mat::<f64>::from_fn(mb, cand.len(), |i, c| u[(i, cand[c])]);
        let theta: Vec<f64> = cand.iter().map(|&i| s[i]).collect();
        let theta_max = self
            .locked
            .theta
            .iter()
            .copied()
            .chain(theta.first().copied())
            .fold(0.0f64, f64::max);
        Ok(Ritz {
            uu: self.basis.v.times(y.as_ref()),
            mu: self.basis.mv.times(y.as_ref()),
            wu: self.basis.w.times(y.as_ref()),
            theta,
            n_keep,
            still_wanted,
            theta_max,
        })
    }

    // ---- lock --------------------------------------------------------------

    /// Lock the converged candidates; keep the best unconverged ones and
    /// the residuals of the first `p` of those for the restart.
    fn lock(&mut self, ritz: &Ritz) -> Unlocked {
        let p = self.p;
        let mut kept: Vec<usize> = Vec::new();
        let mut residual_dirs: Vec<Vec<f64>> = Vec::new();
        let mut unconverged_seen = 0usize;
        self.worst_residual = 0.0;
        let mut r = vec![0.0; self.n];
        let locked_before = self.locked.theta.len();
        for (c, &theta) in ritz.theta.iter().enumerate() {
            let lockable = c < ritz.still_wanted + p && unconverged_seen <= p;
            let mut converged = false;
            if lockable || residual_dirs.len() < p {
                let rel = ritz_residual(ritz, c, &mut r);
                if c < ritz.still_wanted {
                    self.worst_residual = self.worst_residual.max(rel);
                }
                // round-off floor: Op u is computed to about ε‖Op‖‖u‖, and
                // ‖Op‖ ≈ θ_max, so pairs with θ ≪ θ_max cannot reach a
                // residual below ~ε·θ_max/θ; demanding more stalls the
                // iteration (seen on lattice components). The Rayleigh-quotient
                // refinement in `finish` keeps the eigenvalue error quadratic
                // in this residual.
                let floor = 1e4 * f64::EPSILON * ritz.theta_max / theta;
                converged = lockable && rel <= self.opts.tol.max(floor);
                if !converged {
                    unconverged_seen += 1;
                    if residual_dirs.len() < p {
                        residual_dirs.push(r.clone());
                    }
                }
            }
            if converged {
                self.locked.x.push(ritz.uu.col(c));
                self.locked.mx.push(ritz.mu.col(c));
                self.locked.theta.push(theta);
            } else if kept.len() < ritz.n_keep {
                kept.push(c);
            }
        }
        Unlocked {
            kept,
            residual_dirs,
            newly_locked: self.locked.theta.len() > locked_before,
        }
    }

    // ---- count check -------------------------------------------------------

    /// Once the wanted count is locked: the Sturm check (one LDLᵀ), run
    /// when the count is first reached and again only after further pairs
    /// were locked; in between, the search continues within the same
    /// patience as after a failed check.
    fn count_check(&mut self, newly_locked: bool) -> Result<Count> {
        if self.locked.theta.len() < self.nev {
            return Ok(Count::Continue { extra_random: 0 });
        }
        if newly_locked || self.sturm.is_none() {
            return self.sturm_check();
        }
        // no new pair since the last (failed) check: keep searching
        let extra_random = self.sturm_missing.max(self.p).min(8);
        if let (Some((ours, since)), Some(sc)) = (self.mismatch, self.sturm.as_ref())
            && (self.restarts >= since + STURM_PATIENCE || self.restarts >= self.opts.max_restarts)
        {
            let sc = sc.clone();
            return Ok(Count::Exit(self.gap_exit(&sc, ours)?));
        }
        Ok(Count::Continue { extra_random })
    }

    /// Sturm check on the `nev` lowest locked eigenvalues.
    fn sturm_check(&mut self) -> Result<Count> {
        let sigma = self.sigma;
        let mut lams: Vec<f64> = self
            .locked
            .theta
            .iter()
            .map(|th| sigma + 1.0 / th)
            .collect();
        lams.sort_by(f64::total_cmp);
        if !self.opts.sturm_check {
            return Ok(Count::Done);
        }
        let top = lams[self.nev - 1];
        let bound = top + (1e-5 * top.abs()).max(1e-3 * sigma.abs());
        self.factorizations += 1;
        let t_sturm = std::time::Instant::now();
        let count = self
            .op
            .chol
            .sturm_count_same_pattern(self.k, self.m, bound)?;
        self.sturm_seconds += t_sturm.elapsed().as_secs_f64();
        let ours = lams.iter().filter(|&&l| l < bound).count();
        self.sturm = Some(SturmCheck { bound, count });
        if count == ours {
            return Ok(Count::Done);
        }
        if count < ours {
            return Err(CoreError::InvalidArgument(format!(
                "Sturm count {count} below {bound:.6e} rad²/s² is smaller than the {ours} \
                 eigenvalues found: K or M is not symmetric positive (semi-)definite"
            )));
        }
        // a persistent gap: the block Krylov space keeps missing a copy
        // of a repeated eigenvalue. Small systems fall back to the dense
        // solver (exact inertia by construction); large ones report it.
        if self.mismatch.is_none_or(|(o, _)| o != ours) {
            self.mismatch = Some((ours, self.restarts));
        }
        let stuck = self
            .mismatch
            .is_some_and(|(_, since)| self.restarts >= since + STURM_PATIENCE);
        if stuck || self.restarts >= self.opts.max_restarts {
            return Ok(Count::Exit(
                self.gap_exit(&SturmCheck { bound, count }, ours)?,
            ));
        }
        // modes are missing (repeated eigenvalues whose further copies
        // the block Krylov space lacks): widen the search with a whole
        // block of random vectors (one per missing mode was too few: a
        // copy of a double eigenvalue of a frame stayed hidden)
        self.sturm_missing = count - ours;
        Ok(Count::Continue {
            extra_random: self.sturm_missing.max(self.p).min(8),
        })
    }

    /// [`sturm_gap_exit`] with this run's work counters.
    fn gap_exit(&self, sc: &SturmCheck, found: usize) -> Result<ModalResult> {
        let work = (self.factorizations, self.op.applications, self.restarts);
        sturm_gap_exit(self.k, self.m, self.nev, self.sigma, sc, found, work)
    }

    // ---- restart -----------------------------------------------------------

    /// Error once the restart cap is reached.
    fn check_restart_cap(&self) -> Result<()> {
        if self.restarts >= self.opts.max_restarts {
            return Err(CoreError::NotConverged {
                method: "thick-restart Lanczos",
                iterations: self.restarts,
                detail: format!(
                    "{} of {} wanted pairs converged; worst relative residual {:.3e} (tol {:.1e})",
                    self.locked.theta.len().min(self.nev),
                    self.nev,
                    self.worst_residual,
                    self.opts.tol
                ),
            });
        }
        Ok(())
    }

    /// Thick restart: keep the best unconverged Ritz vectors (their `T` is
    /// rebuilt from `MUᵀ W U`); the block residual directions, then
    /// `extra_random` random vectors, continue the Krylov sequence.
    fn restart(&mut self, ritz: &Ritz, unlocked: Unlocked, extra_random: usize) {
        self.restarts += 1;
        self.basis = Basis::new(self.n, self.ncv);
        for &c in &unlocked.kept {
            self.basis.v.push(ritz.uu.col(c));
            self.basis.mv.push(ritz.mu.col(c));
            self.basis.w.push(ritz.wu.col(c));
        }
        let kb = self.basis.v.len();
        let mut tk = Mat::<f64>::zeros(kb, kb);
        if kb > 0 {
            matmul(
                tk.as_mut(),
                Accum::Replace,
                self.basis.mv.mat().transpose(),
                self.basis.w.mat(),
                1.0,
                Par::Seq,
            );
        }
        self.t = (0..kb)
            .map(|i| (0..kb).map(|j| tk[(i, j)]).collect())
            .collect();
        self.pending.clear();
        for _ in 0..extra_random {
            self.pending.push(random_vector(&mut self.rng, self.n));
        }
        // pop order: residuals first (best Ritz vector's first), then randoms
        let mut residual_dirs = unlocked.residual_dirs;
        residual_dirs.reverse();
        self.pending.extend(residual_dirs);
    }

    // ---- result ------------------------------------------------------------

    /// The `nev` lowest locked pairs, ascending, with the work counters.
    fn into_result(self) -> Result<ModalResult> {
        let nev = self.nev;
        if self.locked.theta.len() < nev {
            return Err(CoreError::NotConverged {
                method: "thick-restart Lanczos",
                iterations: self.restarts,
                detail: format!(
                    "{} of {nev} wanted pairs converged; worst relative residual {:.3e}",
                    self.locked.theta.len(),
                    self.worst_residual
                ),
            });
        }
        let mut pairs: Vec<(f64, Vec<f64>)> = self
            .locked
            .theta
            .iter()
            .enumerate()
            .map(|(i, th)| (self.sigma + 1.0 / th, self.locked.x.col(i).to_vec()))
            .collect();
        pairs.sort_by(|a, b| a.0.total_cmp(&b.0));
        pairs.truncate(nev);
        let (eigenvalues, modes): (Vec<f64>, Vec<Vec<f64>>) = pairs.into_iter().unzip();
        let elapsed = self.t_start.elapsed().as_secs_f64();
        Ok(ModalResult {
            eigenvalues,
            modes,
            residuals: Vec::new(),
            orthogonality_error: 0.0,
            sturm: self.sturm,
            stats: ModalStats {
                factorizations: self.factorizations,
                operator_applications: self.op.applications,
                restarts: self.restarts,
                dense: false,
                factor_seconds: self.factor_seconds,
                sturm_seconds: self.sturm_seconds,
                iteration_seconds: (elapsed - self.factor_seconds - self.sturm_seconds).max(0.0),
            },
        })
    }
}

/// Relative residual `‖Op u − θu‖ / (θ‖u‖)` of candidate `c` in the
/// Euclidean norm (no extra M product per candidate; the M-norm backward
/// error of the result is computed in `finish`); `r` receives `Op u − θu`.
fn ritz_residual(ritz: &Ritz, c: usize, r: &mut [f64]) -> f64 {
    let theta = ritz.theta[c];
    for ((ri, wi), ui) in r.iter_mut().zip(ritz.wu.col(c)).zip(ritz.uu.col(c)) {
        *ri = wi - theta * ui;
    }
    norm(r) / (theta * norm(ritz.uu.col(c)).max(f64::MIN_POSITIVE))
}

/// Lowest pairs by thick-restart block Lanczos (see the module docs).
fn lanczos_modes(k: &CscMatrix, m: &CscMatrix, opts: &ModalOptions) -> Result<ModalResult> {
    Lanczos::new(k, m, opts)?.run()
}

/// End of a persistent Sturm-count gap: the dense solver for systems up to
/// [`DENSE_FALLBACK_LIMIT`] (exact inertia by construction), otherwise
/// [`CoreError::MissedModes`]. `work` = (factorizations, operator
/// applications, restarts) spent by the Lanczos attempt.
fn sturm_gap_exit(
    k: &CscMatrix,
    m: &CscMatrix,
    nev: usize,
    sigma: f64,
    sc: &SturmCheck,
    found: usize,
    work: (usize, usize, usize),
) -> Result<ModalResult> {
    if k.nrows() <= DENSE_FALLBACK_LIMIT {
        let mut d = dense_modes(k, m, nev, Some(sigma))?;
        d.stats.factorizations += work.0;
        d.stats.operator_applications = work.1;
        d.stats.restarts = work.2;
        return Ok(d);
    }
    Err(CoreError::MissedModes {
        expected: sc.count,
        found,
        bound_hz: sc.bound.max(0.0).sqrt() / (2.0 * std::f64::consts::PI),
    })
}

/// Start vector with components uniform in `[−½, ½)`.
fn random_vector(rng: &mut SplitMix64, n: usize) -> Vec<f64> {
    (0..n).map(|_| rng.next_f64() - 0.5).collect()
}
