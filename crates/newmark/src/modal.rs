//! [`ModalSystem`]: the modal (diagonalised) form for reduced models.
//!
//! The mass-normalised modes of `K₀ φ = ω² M φ` (dense generalized
//! eigenproblem, reduced by the Cholesky factor of M: `A = L⁻¹ K₀ L⁻ᵀ`,
//! `Φ = L⁻ᵀ Q`) diagonalise `M` and `K₀`; with modal damping (`2ζ_iω_i`, or
//! Rayleigh `a + bω_i²`, which is exact for `C = aM + bK₀`) the constant part
//! is diagonal. The rank-one terms become dense modal directions
//! `β_m = Φᵀ α_m`, and a step costs O(r·m) for r modes and m terms. Loads are
//! given in physical coordinates and projected, `Φᵀ F`, over the non-zero
//! entries of `F` only. Keeping `r < n` modes truncates the model.

use std::ops::Deref;

use faer::linalg::triangular_solve::{
    solve_lower_triangular_in_place, solve_upper_triangular_in_place,
};
use faer::{Mat, Par, Side};
use fe_core::CoreError;
use fe_core::Result as CoreResult;
use fe_core::integrator::{ImplicitCoefficients, SecondOrderSystem};

use crate::contact::ContactLaw;
use crate::damping::Rayleigh;
use crate::error::{NewmarkError, Result, check_len};
use crate::lowrank::{DiagonalBase, LowRankSystem, RankOneTerm};
use crate::util::{LoadFn, TimeFn, check_dense};

/// Damping of a [`ModalSystem`].
#[derive(Debug, Clone, PartialEq)]
pub enum ModalDamping {
    /// Undamped.
    None,
    /// One damping ratio (dimensionless) per kept mode, lowest first.
    Ratios(Vec<f64>),
    /// The same ratio for every mode.
    Uniform(f64),
    /// Rayleigh `C = a M + b K₀`: modal coefficient `a + b ω_i²`.
    Rayleigh(Rayleigh),
}

/// Mass-normalised modes of `(K, M)`: `Φᵀ M Φ = I`, `Φᵀ K Φ = diag(λ)`.
#[derive(Debug, Clone)]
pub struct Modes {
    /// Eigenvalues `λ_i = ω_i²` (rad²/s²), ascending.
    pub lambda: Vec<f64>,
    /// Mode shapes, `n × r`, column i for `λ_i`.
    pub phi: Mat<f64>,
}

/// The lowest `r` (all when `None`) mass-normalised modes of dense symmetric
/// `K` (N/m) and positive definite `M` (kg).
pub fn dense_modes(m: &Mat<f64>, k: &Mat<f64>, r: Option<usize>) -> Result<Modes> {
    let n = m.nrows();
    check_dense("dense_modes M", m, n)?;
    check_dense("dense_modes K", k, n)?;
    let r = r.unwrap_or(n);
    if r == 0 || r > n {
        return Err(NewmarkError::InvalidParameter {
            name: "n_modes",
            value: r as f64,
            reason: format!("must be in 1..={n}"),
        });
    }
    let llt = m
        .llt(Side::Lower)
        .map_err(|e| CoreError::NotPositiveDefinite {
            what: "mass matrix (modal reduction)",
            detail: format!(": {e:?}"),
        })?;
    let l = llt.L();
    let mut x = k.clone();
    solve_lower_triangular_in_place(l, x.as_mut(), Par::Seq); // L⁻¹ K
    let mut a = x.transpose().to_owned(); // K L⁻ᵀ
    solve_lower_triangular_in_place(l, a.as_mut(), Par::Seq); // L⁻¹ K L⁻ᵀ
    let a = Mat::from_fn(n, n, |i, j| 0.5 * (a[(i, j)] + a[(j, i)]));
    let evd = a
        .self_adjoint_eigen(Side::Lower)
        .map_err(|e| CoreError::Backend(format!("dense symmetric eigen: {e:?}")))?;
    let s = evd.S();
    let lambda: Vec<f64> = (0..r).map(|i| s[i]).collect();
    let mut phi = evd.U().subcols(0, r).to_owned();
    solve_upper_triangular_in_place(l.transpose(), phi.as_mut(), Par::Seq);
    Ok(Modes { lambda, phi })
}

/// Modal form of `M ü + C u̇ + (K₀ + Σ k_m(t) α_m α_mᵀ) u = F(t)`: a
/// The modal damping coefficients `c_i` (`q̈ + c_i q̇ + λ_i q = …`, 1/s) of
/// `damping` for `modes`: `2ζ_iω_i` with `ω_i = √max(λ_i, 0)`, or Rayleigh
/// `a + b max(λ_i, 0)` (a rigid-body mode with `λ ≈ 0` gets `a`).
pub fn modal_damping(modes: &Modes, damping: &ModalDamping) -> Result<Vec<f64>> {
    let r = modes.lambda.len();
    let omega: Vec<f64> = modes.lambda.iter().map(|l| l.max(0.0).sqrt()).collect();
    let c: Vec<f64> = match damping {
        ModalDamping::None => vec![0.0; r],
        ModalDamping::Uniform(z) => omega.iter().map(|w| 2.0 * z * w).collect(),
        ModalDamping::Ratios(z) => {
            check_len("ModalDamping::Ratios", r, z.len())?;
            z.iter().zip(&omega).map(|(z, w)| 2.0 * z * w).collect()
        }
        ModalDamping::Rayleigh(ray) => {
            ray.validate()?;
            modes
                .lambda
                .iter()
                .map(|&l| ray.modal_coefficient(l.max(0.0)))
                .collect()
        }
    };
    if let Some(i) = c.iter().position(|v| !(*v >= 0.0 && v.is_finite())) {
        return Err(NewmarkError::InvalidParameter {
            name: "modal damping",
            value: c[i],
            reason: format!("mode {i}: damping must be finite and ≥ 0"),
        });
    }
    Ok(c)
}

/// `Φᵀ w` of a sparse physical vector `w` (index, value): its modal
/// coordinates' load direction (O(nnz · r)).
pub fn project(modes: &Modes, w: &[(usize, f64)]) -> Vec<f64> {
    (0..modes.phi.ncols())
        .map(|j| w.iter().map(|&(i, a)| modes.phi[(i, j)] * a).sum())
        .collect()
}

/// Relative singular-value threshold below which a static-correction
/// direction adds nothing new (the directions are scaled to unit length
/// first, so this is a relative linear dependence of about 1e-10).
const RESIDUAL_RANK_TOLERANCE: f64 = 1e-10;

impl Modes {
    /// Number of modes with `λ_i < lambda_cut` (rad²/s²).
    pub fn count_below(&self, lambda_cut: f64) -> usize {
        self.lambda.iter().take_while(|&&l| l < lambda_cut).count()
    }

    /// Modal truncation with static correction: the lowest `keep` modes plus
    /// residual ("static-correction") modes that carry the quasi-static
    /// response of the dropped modes to every direction in `loads` (physical
    /// load vectors and rank-one directions `α_m`, length n each).
    ///
    /// From the complete set (`self` must hold all n modes), the residual
    /// flexibility of load `f` is `ψ = Σ_{i ≥ keep} φ_i φ_iᵀ f / λ_i`
    /// (because `K⁻¹ = Φ Λ⁻¹ Φᵀ`). Their span, orthonormalised in the
    /// dropped modes' coordinates (thin SVD of the unit-scaled columns
    /// `Λ_d⁻¹ Φ_dᵀ F`, directions below a relative singular value of 1e-10
    /// dropped), is re-diagonalised: `Qᵀ Λ_d Q = V Σ Vᵀ`, residual modes
    /// `Φ_d Q V` with eigenvalues `Σ`. The result is again mass-normalised
    /// and `K`-diagonal, so every modal form uses it unchanged; Rayleigh
    /// damping stays exact in it (docs/theory/time-integration.md §12).
    /// A static load in the span of `loads` gives exactly the full model's
    /// deflection, `K⁻¹ f`; the dynamics above the cut-off are the residual
    /// modes' (higher than every kept mode).
    ///
    /// Cost: O(n·d·p) for d dropped modes and p directions, plus an SVD of
    /// d × p and an eigen-solve of p × p.
    ///
    /// # Errors
    /// [`NewmarkError::InvalidParameter`] if the set is not complete, `keep`
    /// is 0 or above n, a load has the wrong length or is not finite, or a
    /// dropped mode has `λ ≤ 0` (rigid-body modes must be kept).
    pub fn truncated(&self, keep: usize, loads: &[Vec<f64>]) -> Result<Modes> {
        let n = self.phi.nrows();
        let bad = |name, value: f64, reason: String| NewmarkError::InvalidParameter {
            name,
            value,
            reason,
        };
        if self.phi.ncols() != n || self.lambda.len() != n {
            return Err(bad(
                "modes",
                self.phi.ncols() as f64,
                format!("truncation with static correction needs all {n} modes"),
            ));
        }
        if keep == 0 || keep > n {
            return Err(bad("keep", keep as f64, format!("must be in 1..={n}")));
        }
        if keep == n {
            return Ok(self.clone());
        }
        if let Some(i) = (keep..n).find(|&i| !(self.lambda[i] > 0.0)) {
            return Err(bad(
                "keep",
                keep as f64,
                format!(
                    "dropped mode {i} has λ = {} ≤ 0 (keep rigid-body modes)",
                    self.lambda[i]
                ),
            ));
        }
        let y = self.dropped_flexibility(keep, loads)?;
        let q = orthonormal_columns(&y)?;
        let d = n - keep;
        let lambda_d = &self.lambda[keep..];
        let kq = Mat::from_fn(d, q.ncols(), |i, j| lambda_d[i] * q[(i, j)]);
        let ksub = q.transpose() * &kq;
        let ksub = Mat::from_fn(ksub.nrows(), ksub.ncols(), |i, j| {
            0.5 * (ksub[(i, j)] + ksub[(j, i)])
        });
        let evd = ksub
            .self_adjoint_eigen(Side::Lower)
            .map_err(|e| CoreError::Backend(format!("residual modes eigen: {e:?}")))?;
        let residual = self.phi.subcols(keep, d) * (&q * evd.U());
        let p = q.ncols();
        let mut phi = Mat::zeros(n, keep + p);
        phi.subcols_mut(0, keep)
            .copy_from(self.phi.subcols(0, keep));
        phi.subcols_mut(keep, p).copy_from(&residual);
        let mut lambda = self.lambda[..keep].to_vec();
        lambda.extend((0..p).map(|i| evd.S()[i]));
        Ok(Modes { lambda, phi })
    }

    /// `Λ_d⁻¹ Φ_dᵀ f` of every load (columns scaled to unit length, zero
    /// columns left out): the dropped modes' static response, d × p.
    fn dropped_flexibility(&self, keep: usize, loads: &[Vec<f64>]) -> Result<Mat<f64>> {
        let n = self.phi.nrows();
        let d = n - keep;
        let mut cols: Vec<Vec<f64>> = Vec::with_capacity(loads.len());
        for (j, f) in loads.iter().enumerate() {
            check_len("truncation load", n, f.len())?;
            if let Some(i) = f.iter().position(|v| !v.is_finite()) {
                return Err(NewmarkError::InvalidParameter {
                    name: "truncation load",
                    value: f[i],
                    reason: format!("load {j}, entry {i} is not finite"),
                });
            }
            let nz: Vec<(usize, f64)> = f
                .iter()
                .enumerate()
                .filter(|(_, v)| **v != 0.0)
                .map(|(i, v)| (i, *v))
                .collect();
            let col: Vec<f64> = (keep..n)
                .map(|i| {
                    nz.iter().map(|&(k, v)| self.phi[(k, i)] * v).sum::<f64>() / self.lambda[i]
                })
                .collect();
            let norm = col.iter().map(|v| v * v).sum::<f64>().sqrt();
            if norm > 0.0 {
                cols.push(col.iter().map(|v| v / norm).collect());
            }
        }
        Ok(Mat::from_fn(d, cols.len(), |i, j| cols[j][i]))
    }
}

/// An orthonormal basis of the column space of `y` (left singular vectors
/// above [`RESIDUAL_RANK_TOLERANCE`] of the largest singular value).
fn orthonormal_columns(y: &Mat<f64>) -> Result<Mat<f64>> {
    if y.ncols() == 0 {
        return Ok(Mat::zeros(y.nrows(), 0));
    }
    let svd = y
        .thin_svd()
        .map_err(|e| CoreError::Backend(format!("residual directions SVD: {e:?}")))?;
    let s = svd.S();
    let smax = (0..y.ncols().min(y.nrows()))
        .map(|i| s[i])
        .fold(0.0, f64::max);
    let rank = (0..y.ncols().min(y.nrows()))
        .filter(|&i| s[i] > RESIDUAL_RANK_TOLERANCE * smax)
        .count();
    Ok(svd.U().subcols(0, rank).to_owned())
}

/// [`LowRankSystem`] over a [`DiagonalBase`] in modal coordinates `q`
/// (`u = Φ q`, unit modal masses), plus the transforms. The state the
/// integrator advances is `q`; use [`ModalSystem::to_modal`] for initial
/// conditions and [`ModalSystem::to_physical`] for outputs.
pub struct ModalSystem {
    inner: LowRankSystem<DiagonalBase>,
    modes: Modes,
    m_phys: Mat<f64>,
}

impl std::fmt::Debug for ModalSystem {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ModalSystem")
            .field("n_physical", &self.modes.phi.nrows())
            .field("n_modes", &self.modes.phi.ncols())
            .field("inner", &self.inner)
            .finish()
    }
}

impl ModalSystem {
    /// Build from dense `M` (kg), `K₀` (N/m), the number of modes to keep,
    /// the damping, rank-one terms in physical DOFs, the stiffness
    /// coefficient callback `k_m(t)` (N/m) and the physical load callback.
    pub fn new(
        m: &Mat<f64>,
        k0: &Mat<f64>,
        n_modes: Option<usize>,
        damping: ModalDamping,
        terms: &[RankOneTerm],
        stiffness: TimeFn,
        load: TimeFn,
    ) -> Result<Self> {
        let modes = dense_modes(m, k0, n_modes)?;
        Self::from_modes(m.clone(), modes, damping, terms, stiffness, load)
    }

    /// Build from precomputed mass-normalised modes (`m` is the physical mass
    /// matrix, used only by [`ModalSystem::to_modal`]); `load` fills the
    /// physical load, projected `Φᵀ F` over its non-zero entries each call.
    pub fn from_modes(
        m: Mat<f64>,
        modes: Modes,
        damping: ModalDamping,
        terms: &[RankOneTerm],
        stiffness: TimeFn,
        load: TimeFn,
    ) -> Result<Self> {
        let n = modes.phi.nrows();
        let r = modes.phi.ncols();
        // Φᵀ stored r × n column-major: column i is row i of Φ
        let phit: Vec<f64> = (0..n)
            .flat_map(|i| (0..r).map(move |j| (i, j)))
            .map(|(i, j)| modes.phi[(i, j)])
            .collect();
        let mut user_load = load;
        let mut fphys = vec![0.0; n];
        let modal_load: LoadFn = Box::new(move |t, fq| {
            fphys.fill(0.0);
            user_load(t, &mut fphys);
            for (i, &fi) in fphys.iter().enumerate() {
                if fi != 0.0 {
                    for (q, p) in fq.iter_mut().zip(&phit[i * r..(i + 1) * r]) {
                        *q += fi * p;
                    }
                }
            }
            Ok(())
        });
        Self::with_modal_load(m, modes, damping, terms, stiffness, modal_load)
    }

    /// As [`ModalSystem::from_modes`] with a fallible load given directly in
    /// modal coordinates (`Φᵀ F`, e.g. fixed load directions projected once
    /// with [`project`]): cheaper when the physical load is dense, and its
    /// errors end the step ([`LowRankSystem::with_load`]).
    pub fn with_modal_load(
        m: Mat<f64>,
        modes: Modes,
        damping: ModalDamping,
        terms: &[RankOneTerm],
        stiffness: TimeFn,
        load: LoadFn,
    ) -> Result<Self> {
        let n = modes.phi.nrows();
        let r = modes.phi.ncols();
        check_len("ModalSystem modes", r, modes.lambda.len())?;
        check_dense("ModalSystem M", &m, n)?;
        let c = modal_damping(&modes, &damping)?;
        let base = DiagonalBase::new(modes.lambda.clone(), c)?;
        // modal directions β = Φᵀ α
        let mut modal_terms = Vec::with_capacity(terms.len());
        for t in terms {
            let d = t.to_dense(n);
            let beta: Vec<f64> = (0..r)
                .map(|j| (0..n).map(|i| modes.phi[(i, j)] * d[i]).sum())
                .collect();
            modal_terms.push(RankOneTerm::dense(beta)?);
        }
        let inner = LowRankSystem::with_load(base, modal_terms, stiffness, load)?;
        Ok(ModalSystem {
            inner,
            modes,
            m_phys: m,
        })
    }

    /// One-sided contact laws per term, as [`LowRankSystem::with_contact`]:
    /// the deflection is `δ_m = β_mᵀq = α_mᵀΦq` (m) with the modal direction
    /// `β_m = Φᵀα_m`, so the laws are the physical ones (`k_in_base` the
    /// share of the term's stiffness in `K₀`, N/m). The counters and states
    /// are read through `Deref` ([`LowRankSystem::separation_events`], ...).
    pub fn with_contact(self, laws: Vec<Option<ContactLaw>>) -> Result<Self> {
        let ModalSystem {
            inner,
            modes,
            m_phys,
        } = self;
        Ok(ModalSystem {
            inner: inner.with_contact(laws)?,
            modes,
            m_phys,
        })
    }

    /// Set the contact states from modal coordinates `q` without counting
    /// events ([`LowRankSystem::init_contact`]).
    pub fn init_contact(&mut self, q: &[f64]) -> Result<()> {
        self.inner.init_contact(q)
    }

    /// Number of physical DOFs.
    pub fn n_physical(&self) -> usize {
        self.modes.phi.nrows()
    }

    /// The modes.
    pub fn modes(&self) -> &Modes {
        &self.modes
    }

    /// Circular natural frequencies `ω_i` (rad/s) of `K₀`.
    pub fn omega(&self) -> Vec<f64> {
        self.modes
            .lambda
            .iter()
            .map(|l| l.max(0.0).sqrt())
            .collect()
    }

    /// Modal coordinates of a physical vector: `q = Φᵀ M u` (exact for a
    /// `u` in the span of the kept modes; the M-orthogonal projection otherwise).
    pub fn to_modal(&self, u: &[f64], q: &mut [f64]) -> Result<()> {
        let n = self.n_physical();
        check_len("ModalSystem::to_modal u", n, u.len())?;
        check_len("ModalSystem::to_modal q", self.modes.phi.ncols(), q.len())?;
        let mut mu = vec![0.0; n];
        crate::util::gemv(self.m_phys.as_ref(), u, &mut mu, 1.0, false);
        crate::util::gemv(self.modes.phi.transpose(), &mu, q, 1.0, false);
        Ok(())
    }

    /// Physical vector of modal coordinates: `u = Φ q`.
    pub fn to_physical(&self, q: &[f64], u: &mut [f64]) -> Result<()> {
        check_len(
            "ModalSystem::to_physical q",
            self.modes.phi.ncols(),
            q.len(),
        )?;
        check_len("ModalSystem::to_physical u", self.n_physical(), u.len())?;
        crate::util::gemv(self.modes.phi.as_ref(), q, u, 1.0, false);
        Ok(())
    }
}

impl Deref for ModalSystem {
    type Target = LowRankSystem<DiagonalBase>;
    fn deref(&self) -> &Self::Target {
        &self.inner
    }
}

impl SecondOrderSystem for ModalSystem {
    fn n(&self) -> usize {
        self.inner.n()
    }
    fn implicit_solve(
        &mut self,
        t: f64,
        co: ImplicitCoefficients,
        u_pred: &[f64],
        v_pred: &[f64],
        x: &mut [f64],
    ) -> CoreResult<()> {
        self.inner.implicit_solve(t, co, u_pred, v_pred, x)
    }
    fn residual(
        &mut self,
        t: f64,
        u: &[f64],
        v: &[f64],
        a: &[f64],
        r: &mut [f64],
    ) -> CoreResult<()> {
        self.inner.residual(t, u, v, a, r)
    }
}
