//! The [`SecondOrderSystem`] and [`Integrator`] traits for
//! `M ü + C u̇ + K(t) u = F(t)`.
//!
//! Sketch from the foundation issue; the newmark issue finishes it. The
//! integrator reaches the system only through [`SecondOrderSystem`], so it
//! never assembles matrices itself (the MFEM `ImplicitSolve` pattern).

use crate::error::Result;

/// A second-order system an implicit integrator can advance.
pub trait SecondOrderSystem {
    /// Number of unknowns.
    fn n(&self) -> usize;

    /// Solve for the acceleration `a` at time `t` from
    /// `(c_m M + c_c C + c_k K(t)) a = F(t) − C v_pred − K(t) u_pred`,
    /// where the integrator supplies the coefficients and predictors.
    fn implicit_solve(
        &mut self,
        t: f64,
        coeffs: ImplicitCoefficients,
        u_pred: &[f64],
        v_pred: &[f64],
        a: &mut [f64],
    ) -> Result<()>;
}

/// Coefficients of the effective matrix `c_m M + c_c C + c_k K`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ImplicitCoefficients {
    /// Coefficient of M.
    pub c_m: f64,
    /// Coefficient of C.
    pub c_c: f64,
    /// Coefficient of K.
    pub c_k: f64,
}

/// A time integrator.
pub trait Integrator {
    /// Advance the state `(u, v, a)` by one step `dt` from time `t`.
    fn step(
        &mut self,
        system: &mut dyn SecondOrderSystem,
        t: f64,
        dt: f64,
        u: &mut [f64],
        v: &mut [f64],
        a: &mut [f64],
    ) -> Result<()>;
}
