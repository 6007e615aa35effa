//! A reusable example problem (docs, tests, benchmarks): a parametrically
//! excited chain with rank-one "mesh" terms, in every system form.
//!
//! `n` DOFs grouped in 6-DOF "nodes" along a chain; `m` rank-one terms each
//! coupling two neighbouring nodes with 12 non-zeros (like a gear mesh
//! between two 6-DOF gear nodes); mesh stiffness
//! `k_j(t) = k̄_j (1 + ε cos(Ω_j t + φ_j))`, lumped mass, Rayleigh damping
//! (2 % at the lowest mode, 3 % at ten times its frequency). Nothing here is
//! gear physics: it is a generic test problem of the right shape.

use faer::Mat;
use fe_core::CscMatrix;

use crate::damping::Rayleigh;
use crate::dense::DenseSystem;
use crate::error::Result;
use crate::lowrank::{DenseBase, LowRankSystem, RankOneTerm, SparseBase, assemble_dense_stiffness};
use crate::modal::{ModalDamping, ModalSystem, dense_modes};
use crate::util::TimeFn;

/// The example problem's data.
#[derive(Debug, Clone)]
pub struct ChainProblem {
    /// Lumped mass (kg), dense `n × n`.
    pub m: Mat<f64>,
    /// Rayleigh damping (N·s/m), dense.
    pub c: Mat<f64>,
    /// Constant stiffness incl. mean mesh stiffness (N/m), dense.
    pub k0: Mat<f64>,
    /// Rank-one directions (12 non-zeros each).
    pub terms: Vec<RankOneTerm>,
    /// Mean mesh stiffness k̄_j (N/m).
    pub k_mean: Vec<f64>,
    /// Mesh circular frequencies Ω_j (rad/s).
    pub omega_mesh: Vec<f64>,
    /// Relative stiffness variation ε.
    pub epsilon: f64,
    /// Rayleigh coefficients used for `c`.
    pub rayleigh: Rayleigh,
}

impl ChainProblem {
    /// Build the problem with `n` DOFs (≥ 12, rounded down to whole 6-DOF
    /// nodes is not required) and `m` rank-one terms.
    pub fn new(n: usize, m: usize) -> Result<Self> {
        let n = n.max(12);
        let mut mass = Mat::zeros(n, n);
        for i in 0..n {
            mass[(i, i)] = 10.0 * (1.0 + 0.3 * ((i % 6) as f64));
        }
        // chain springs between DOF i and i+6 (same DOF of the next node),
        // grounded at the first node, plus weak coupling i, i+1
        let mut k = Mat::zeros(n, n);
        let add = |a: usize, b: usize, s: f64, k: &mut Mat<f64>| {
            k[(a, a)] += s;
            k[(b, b)] += s;
            k[(a, b)] -= s;
            k[(b, a)] -= s;
        };
        for i in 0..6.min(n) {
            k[(i, i)] += 1e7;
        }
        for i in 0..n {
            if i + 6 < n {
                add(i, i + 6, 1e7 * (1.0 + 0.01 * i as f64), &mut k);
            }
            if i + 1 < n {
                add(i, i + 1, 1e5, &mut k);
            }
        }
        let nodes = n / 6;
        let mut terms = Vec::with_capacity(m);
        let mut k_mean = Vec::with_capacity(m);
        let mut omega_mesh = Vec::with_capacity(m);
        for j in 0..m {
            let a = (j * 5) % (nodes.saturating_sub(1)).max(1);
            let b = a + 1;
            let mut idx = Vec::with_capacity(12);
            let mut val = Vec::with_capacity(12);
            for d in 0..6 {
                let w = 0.2 + 0.15 * d as f64 + 0.01 * j as f64;
                idx.push(6 * a + d);
                val.push(w);
                idx.push(6 * b + d);
                val.push(-w * (1.0 - 0.05 * d as f64));
            }
            terms.push(RankOneTerm::sparse(idx, val)?);
            k_mean.push(5e6 * (1.0 + 0.1 * j as f64));
            omega_mesh.push(2.0 * std::f64::consts::PI * (300.0 + 40.0 * j as f64));
        }
        let mut k0 = k.clone();
        assemble_dense_stiffness(&k, &terms, &k_mean, k0.as_mut());
        let modes = dense_modes(&mass, &k0, Some(1))?;
        let w1 = modes.lambda[0].max(1e-12).sqrt();
        let rayleigh = Rayleigh::from_two_frequencies(w1, 0.02, 10.0 * w1, 0.03)?;
        let c = rayleigh.dense(&mass, &k0)?;
        Ok(ChainProblem {
            m: mass,
            c,
            k0,
            terms,
            k_mean,
            omega_mesh,
            epsilon: 0.3,
            rayleigh,
        })
    }

    /// Number of DOFs.
    pub fn n(&self) -> usize {
        self.m.nrows()
    }

    /// Stiffness increments `k_j(t) − k̄_j` (N/m) as a callback.
    pub fn increment_fn(&self) -> TimeFn {
        let (km, w, e) = (self.k_mean.clone(), self.omega_mesh.clone(), self.epsilon);
        Box::new(move |t, kv| {
            for j in 0..kv.len() {
                kv[j] = km[j] * e * (w[j] * t + 0.37 * j as f64).cos();
            }
        })
    }

    /// A torque-like load on the last DOF (N): `1e3 (1 + 0.1 sin(50 t))`.
    pub fn load_fn(&self) -> TimeFn {
        let n = self.n();
        Box::new(move |t, f| f[n - 1] = 1e3 * (1.0 + 0.1 * (50.0 * t).sin()))
    }

    /// Dense refactoring path: `K(t)` assembled and `S(t)` factored each step.
    pub fn dense_refactoring(&self) -> Result<DenseSystem> {
        let (k0, terms, km, w, e) = (
            self.k0.clone(),
            self.terms.clone(),
            self.k_mean.clone(),
            self.omega_mesh.clone(),
            self.epsilon,
        );
        let mut dk = vec![0.0; terms.len()];
        DenseSystem::time_varying(
            self.m.clone(),
            self.c.clone(),
            Box::new(move |t, kmat| {
                for j in 0..dk.len() {
                    dk[j] = km[j] * e * (w[j] * t + 0.37 * j as f64).cos();
                }
                assemble_dense_stiffness(&k0, &terms, &dk, kmat);
            }),
            self.load_fn(),
        )
    }

    /// Low-rank path over a dense constant part.
    pub fn low_rank_dense(&self) -> Result<LowRankSystem<DenseBase>> {
        LowRankSystem::new(
            DenseBase::new(self.m.clone(), self.c.clone(), self.k0.clone())?,
            self.terms.clone(),
            self.increment_fn(),
            self.load_fn(),
        )
    }

    /// Low-rank path over a sparse constant part.
    pub fn low_rank_sparse(&self) -> Result<LowRankSystem<SparseBase>> {
        let to_csc = |a: &Mat<f64>| {
            let n = a.nrows();
            let d: Vec<f64> = (0..n * n).map(|p| a[(p % n, p / n)]).collect();
            CscMatrix::from_dense(n, n, &d)
        };
        LowRankSystem::new(
            SparseBase::new(to_csc(&self.m)?, to_csc(&self.c)?, to_csc(&self.k0)?)?,
            self.terms.clone(),
            self.increment_fn(),
            self.load_fn(),
        )
    }

    /// Modal path with all (or the lowest `r`) modes and the same Rayleigh damping.
    pub fn modal(&self, r: Option<usize>) -> Result<ModalSystem> {
        ModalSystem::new(
            &self.m,
            &self.k0,
            r,
            ModalDamping::Rayleigh(self.rayleigh),
            &self.terms,
            self.increment_fn(),
            self.load_fn(),
        )
    }
}

/// A 2-D 5-point Laplacian-like SPD stiffness on an `nx × ny` grid (N/m,
/// `k` per spring, every boundary node grounded) with lumped mass `mass`
/// (kg) per node and stiffness-proportional damping `b K` (s): a stand-in
/// for a large sparse FE model.
pub fn grid_2d(
    nx: usize,
    ny: usize,
    k: f64,
    mass: f64,
    b: f64,
) -> Result<(CscMatrix, CscMatrix, CscMatrix)> {
    let n = nx * ny;
    let id = |i: usize, j: usize| j * nx + i;
    let mut t = Vec::with_capacity(5 * n);
    for j in 0..ny {
        for i in 0..nx {
            let p = id(i, j);
            let mut diag = 0.0;
            for (di, dj) in [(1i64, 0i64), (-1, 0), (0, 1), (0, -1)] {
                let (a, c) = (i as i64 + di, j as i64 + dj);
                diag += k;
                if a >= 0 && c >= 0 && (a as usize) < nx && (c as usize) < ny {
                    t.push((p, id(a as usize, c as usize), -k));
                }
            }
            t.push((p, p, diag));
        }
    }
    let kk = CscMatrix::from_triplets(n, n, &t)?;
    let mm = CscMatrix::diagonal(&vec![mass; n]);
    let cc = kk.lin_comb(b, &mm, 0.0)?;
    Ok((mm, cc, kk))
}
