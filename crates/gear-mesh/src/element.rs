//! The helical mesh element: `K = k(τ) α αᵀ`, optional mesh damping
//! `C = c_m α αᵀ`, optional static transmission error load, optional tooth
//! separation (physics.md §1.1, paper Eq. 7).
//!
//! # Local DOF order
//! Two nodes, node-major, global axes: `[u_x, u_y, u_z, θ_x, θ_y, θ_z]` of
//! node i (gear i at its centre), then the same for node j (gear j at its
//! centre, or the ring pitch node at the pitch point for
//! [`MeshKind::InternalPitchNode`]). 12 DOFs.
//!
//! # State
//! The element holds the current mesh position `τ` (mesh cycles), set by the
//! integrator through [`MeshElement::set_position`] (e.g. from
//! [`crate::phasing::PlanetaryPhasing`] and integrated angles), and the contact
//! state for tooth separation ([`MeshElement::update_contact`]). Its
//! [`Element::stiffness`] is `k(τ) α αᵀ` at that state, and
//! [`Element::is_time_varying`] is `true`. For rank-one (Woodbury) updates use
//! [`MeshElement::alpha`] and [`MeshElement::k_at`] directly.
//!
//! # Sign conventions
//! Mesh deflection (approach, compression positive) `δ = αᵀ q + e(τ)`; mesh
//! force `F = k δ + c_m δ̇` (along the unit normal `n`, force of i on j); the
//! generalized force on the element DOFs is `−F α`. With a static
//! transmission error `e`, the load `−k e α` appears on the right-hand side
//! ([`MeshElement::add_transmission_error_load`]).
//!
//! # Tooth separation (beyond the paper)
//! With [`ToothContact::Separation`], the mesh carries no force when it opens
//! (`δ ≤ 0`): `F = k max(δ, 0)`. This is a one-sided contact on the loaded
//! flank; back-flank contact across the backlash is not modelled (a second
//! element with the opposite [`crate::alpha::Flank`] and a gap would be needed).
//! It is nonlinear: an integrator must call [`MeshElement::update_contact`]
//! with the current displacements (and iterate if it wants the contact state
//! consistent within a step).

use fe_core::element::Element;
use fe_core::error::CoreError;

use crate::alpha::{MeshKind, MeshLayout, MeshVector, mesh_vector};
use crate::error::{GearError, Result};
use crate::stiffness::{MeshStiffness, StiffnessModel};

/// Tooth-contact law.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ToothContact {
    /// Linear spring (the paper): force also when the mesh opens. Default.
    #[default]
    Linear,
    /// Zero force when the mesh deflection opens (`δ ≤ 0`).
    Separation,
}

/// Static transmission error `e(τ)` (m) as a function of mesh position.
#[derive(Debug, Clone, PartialEq)]
pub enum TransmissionError {
    /// Constant (m).
    Constant(f64),
    /// Harmonic series `e = Σ_h a_h cos(2π h τ + φ_h)`: `(harmonic h ≥ 1, amplitude m, phase rad)`.
    Harmonics(Vec<(u32, f64, f64)>),
}

impl TransmissionError {
    /// `e(τ)` (m).
    pub fn at(&self, position: f64) -> f64 {
        match self {
            TransmissionError::Constant(e) => *e,
            TransmissionError::Harmonics(h) => h
                .iter()
                .map(|&(n, a, p)| a * (std::f64::consts::TAU * n as f64 * position + p).cos())
                .sum(),
        }
    }
}

/// A helical gear mesh between two 6-DOF nodes. Generic over the stiffness
/// model (default: the [`StiffnessModel`] enum).
#[derive(Debug, Clone)]
pub struct MeshElement<S: MeshStiffness = StiffnessModel> {
    id: usize,
    nodes: [usize; 2],
    kind: MeshKind,
    vector: MeshVector,
    stiffness: S,
    position: f64,
    damping: Option<f64>,
    transmission_error: Option<TransmissionError>,
    contact: ToothContact,
    engaged: bool,
}

impl<S: MeshStiffness> MeshElement<S> {
    /// A mesh element with id `id` (used in messages), node indices
    /// `[node_i, node_j]`, geometry `layout` and stiffness model `stiffness`.
    /// Mesh position 0, no damping, no transmission error, linear contact.
    pub fn new(id: usize, nodes: [usize; 2], layout: &MeshLayout, stiffness: S) -> Result<Self> {
        if nodes[0] == nodes[1] {
            return Err(GearError::Layout {
                mesh: id,
                reason: format!("both nodes are {}", nodes[0]),
            });
        }
        let vector = mesh_vector(layout, id)?;
        Ok(MeshElement {
            id,
            nodes,
            kind: layout.kind,
            vector,
            stiffness,
            position: 0.0,
            damping: None,
            transmission_error: None,
            contact: ToothContact::Linear,
            engaged: true,
        })
    }

    /// With mesh damping `c_m` (N·s/m, ≥ 0): `C = c_m α αᵀ`.
    pub fn with_damping(mut self, c_m: f64) -> Result<Self> {
        if !(c_m.is_finite() && c_m >= 0.0) {
            return Err(GearError::InvalidParameter {
                context: format!("mesh {}", self.id),
                name: "c_m",
                value: c_m,
                reason: "mesh damping must be finite and ≥ 0",
            });
        }
        self.damping = Some(c_m);
        Ok(self)
    }

    /// With a static transmission error.
    pub fn with_transmission_error(mut self, e: TransmissionError) -> Self {
        self.transmission_error = Some(e);
        self
    }

    /// With a tooth-contact law.
    pub fn with_contact(mut self, contact: ToothContact) -> Self {
        self.contact = contact;
        self
    }

    /// Element id.
    pub fn id(&self) -> usize {
        self.id
    }

    /// Kind of mesh.
    pub fn kind(&self) -> MeshKind {
        self.kind
    }

    /// The coupling vector `α` (12 entries, local DOF order).
    #[inline]
    pub fn alpha(&self) -> &[f64; 12] {
        &self.vector.alpha
    }

    /// `α` and the geometry behind it (pitch point, normal, line of action).
    pub fn vector(&self) -> &MeshVector {
        &self.vector
    }

    /// The stiffness model.
    pub fn stiffness_model(&self) -> &S {
        &self.stiffness
    }

    /// `k(τ)` (N/m) at any mesh position `τ` (cycles), ignoring the contact state.
    #[inline]
    pub fn k_at(&self, position: f64) -> f64 {
        self.stiffness.k(position)
    }

    /// Set the current mesh position `τ` (cycles).
    #[inline]
    pub fn set_position(&mut self, position: f64) {
        self.position = position;
    }

    /// Current mesh position (cycles).
    pub fn position(&self) -> f64 {
        self.position
    }

    /// Current stiffness (N/m): `k(τ)`, or 0 when the teeth are separated.
    #[inline]
    pub fn current_k(&self) -> f64 {
        if self.engaged {
            self.stiffness.k(self.position)
        } else {
            0.0
        }
    }

    /// Mesh damping `c_m` (N·s/m), if any.
    pub fn damping_coefficient(&self) -> Option<f64> {
        self.damping
    }

    /// Transmission error at the current position (m; 0 when none).
    pub fn transmission_error(&self) -> f64 {
        self.transmission_error
            .as_ref()
            .map_or(0.0, |e| e.at(self.position))
    }

    /// Mesh deflection `δ = αᵀ q + e` (m) for element displacements `q`
    /// (12 entries, local order).
    #[inline]
    pub fn deflection(&self, q: &[f64; 12]) -> f64 {
        let mut d = 0.0;
        for k in 0..12 {
            d += self.vector.alpha[k] * q[k];
        }
        d + self.transmission_error()
    }

    /// Mesh force `F` (N, compression positive) for displacements `q`:
    /// `k δ`, or `k max(δ, 0)` with [`ToothContact::Separation`].
    pub fn force(&self, q: &[f64; 12]) -> f64 {
        let d = self.deflection(q);
        let k = self.stiffness.k(self.position);
        match self.contact {
            ToothContact::Linear => k * d,
            ToothContact::Separation => k * d.max(0.0),
        }
    }

    /// Update the contact state from displacements `q` (only acts with
    /// [`ToothContact::Separation`]); returns whether the teeth are engaged.
    pub fn update_contact(&mut self, q: &[f64; 12]) -> bool {
        self.engaged = match self.contact {
            ToothContact::Linear => true,
            ToothContact::Separation => self.deflection(q) > 0.0,
        };
        self.engaged
    }

    /// Whether the teeth are currently engaged.
    pub fn is_engaged(&self) -> bool {
        self.engaged
    }

    /// Add the static-transmission-error load `−k e α` (N, N·m) into the
    /// 12-entry element load vector `load`.
    pub fn add_transmission_error_load(&self, load: &mut [f64; 12]) {
        let e = self.transmission_error();
        if e == 0.0 {
            return;
        }
        let f = -self.current_k() * e;
        for k in 0..12 {
            load[k] += f * self.vector.alpha[k];
        }
    }

    /// Write `s α αᵀ` (column-major 12×12) into `out`.
    fn outer_into(&self, s: f64, out: &mut [f64]) -> std::result::Result<(), CoreError> {
        if out.len() != 144 {
            return Err(CoreError::Element {
                element: self.id,
                message: GearError::Buffer {
                    mesh: self.id,
                    what: "matrix",
                    expected: 144,
                    got: out.len(),
                }
                .to_string(),
            });
        }
        outer_product(s, &self.vector.alpha, out);
        Ok(())
    }
}

/// Write `s α αᵀ` into a column-major 12×12 buffer `out` (144 entries).
#[inline]
pub fn outer_product(s: f64, alpha: &[f64; 12], out: &mut [f64]) {
    for j in 0..12 {
        let sj = s * alpha[j];
        let col = &mut out[12 * j..12 * j + 12];
        for i in 0..12 {
            col[i] = alpha[i] * sj;
        }
    }
}

impl<S: MeshStiffness> Element for MeshElement<S> {
    fn nodes(&self) -> &[usize] {
        &self.nodes
    }

    /// `k(τ) α αᵀ` at the current position and contact state.
    fn stiffness(&self, out: &mut [f64]) -> fe_core::Result<()> {
        self.outer_into(self.current_k(), out)
    }

    /// `c_m α αᵀ` when mesh damping is set (zero while separated).
    fn damping(&self, out: &mut [f64]) -> fe_core::Result<bool> {
        match self.damping {
            Some(c) => {
                let c = if self.engaged { c } else { 0.0 };
                self.outer_into(c, out)?;
                Ok(true)
            }
            None => Ok(false),
        }
    }

    fn is_time_varying(&self) -> bool {
        true
    }

    fn type_name(&self) -> &'static str {
        "helical-mesh"
    }
}
