//! The sliced mesh: one mesh as `N` springs along the face width
//! (docs/theory/gear-mesh.md §14).
//!
//! A single spring at mid-face has no tilting stiffness: a relative tilt of
//! the two gears about the line normal to the contact line loads it not at
//! all. Slicing puts `N` springs at axial offsets `s_i` from the mid-plane,
//! each with the share `w_i` of the mesh stiffness, along
//! `α(s) = α + s γ` with the tilt vector
//! `γ = [0; a × n; 0; −a × n]` (`a` the gear axis, `n` the contact normal;
//! the ring block of a translational ring pitch node stays 0). The offsets
//! and shares are the `N`-point Gauss–Legendre rule over the face width
//! `b`, so that for a uniform mesh
//! * the total stiffness is unchanged: `Σ w_i = 1`;
//! * the slices add no coupling of translation and tilt: `Σ w_i s_i = 0`;
//! * the tilting stiffness is the distributed one, `k Σ w_i s_i² = k b²/12`,
//!   for every `N ≥ 2` (equal-width slices at their centres give
//!   `k b²/12 · (1 − 1/N²)`, 4 % short at `N = 5`).
//!
//! `N = 1` is the mid-face spring: `s = 0`, `w = 1`, the element's own `α`.

use fe_core::element::Element;
use fe_core::vec3::{cross, norm, scale};

use crate::alpha::MeshKind;
use crate::element::{MeshElement, outer_product};
use crate::error::{GearError, Result};
use crate::stiffness::{MeshStiffness, StiffnessModel};

/// Most slices of one mesh.
pub const MAX_FACE_SLICES: usize = 64;

/// One slice of a mesh along its face width.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FaceSlice {
    /// Axial offset of the slice's contact point from the mid-plane (m),
    /// along the gear axis.
    pub offset_m: f64,
    /// The slice's share of the mesh stiffness (–); the shares sum to 1.
    pub weight: f64,
}

/// The `count` slices of a face `face_width_m` wide (m): the Gauss–Legendre
/// points and weights mapped to `[−b/2, b/2]`, ascending. `context` names
/// the mesh in errors.
///
/// Errors: `count` outside `1..=`[`MAX_FACE_SLICES`], a face width that is
/// not finite and positive.
pub fn face_slices(count: usize, face_width_m: f64, context: &str) -> Result<Vec<FaceSlice>> {
    if count == 0 || count > MAX_FACE_SLICES {
        return Err(GearError::InvalidParameter {
            context: context.to_string(),
            name: "face_slices",
            value: count as f64,
            reason: "a mesh has 1 to 64 face slices",
        });
    }
    if !(face_width_m.is_finite() && face_width_m > 0.0) {
        return Err(GearError::InvalidParameter {
            context: context.to_string(),
            name: "face_width_m",
            value: face_width_m,
            reason: "the face width must be finite and > 0",
        });
    }
    let (x, w) =
        fe_core::quadrature::gauss_legendre(count).map_err(|e| GearError::InvalidParameter {
            context: format!("{context}: {e}"),
            name: "face_slices",
            value: count as f64,
            reason: "no quadrature rule",
        })?;
    Ok(x.iter()
        .zip(&w)
        .map(|(x, w)| FaceSlice {
            offset_m: 0.5 * face_width_m * x,
            weight: 0.5 * w,
        })
        .collect())
}

impl<S: MeshStiffness> MeshElement<S> {
    /// The tilt vector `γ = ∂α/∂s` (12 entries, local DOF order; m⁰ in the
    /// translational entries, which are 0, and dimensionless rotational
    /// entries): `α(s) = α + s γ` for a contact point moved by `s` along the
    /// gear axis (docs/theory/gear-mesh.md §14).
    pub fn tilt_vector(&self) -> [f64; 12] {
        let l = self.layout();
        let a = scale(l.axis, 1.0 / norm(l.axis));
        let t = cross(a, self.vector().normal);
        let j = match self.kind() {
            MeshKind::InternalPitchNode => [0.0; 3],
            _ => t,
        };
        [
            0.0, 0.0, 0.0, t[0], t[1], t[2], 0.0, 0.0, 0.0, -j[0], -j[1], -j[2],
        ]
    }

    /// `α(s) = α + s γ`: the coupling vector of a contact point `offset_m`
    /// (m) from the mid-plane along the gear axis.
    pub fn alpha_at(&self, offset_m: f64) -> [f64; 12] {
        let g = self.tilt_vector();
        let a = self.alpha();
        std::array::from_fn(|k| a[k] + offset_m * g[k])
    }
}

/// A mesh element cut into face slices: `K = k(τ) Σ w_i α_i α_iᵀ`,
/// `C = c_m Σ w_i α_i α_iᵀ`, with the element's contact state (one state
/// for the whole mesh; an integrator that separates slices one by one uses
/// [`SlicedMesh::slice_alphas`] as rank-one terms).
///
/// Local DOF order: that of [`MeshElement`] (12 DOFs, node i then node j,
/// `ux uy uz θx θy θz`).
#[derive(Debug, Clone)]
pub struct SlicedMesh<S: MeshStiffness = StiffnessModel> {
    element: MeshElement<S>,
    slices: Vec<FaceSlice>,
    alphas: Vec<[f64; 12]>,
}

impl<S: MeshStiffness> SlicedMesh<S> {
    /// `element` cut into `count` slices over the face width `face_width_m`
    /// (m). Errors: as [`face_slices`].
    pub fn new(element: MeshElement<S>, count: usize, face_width_m: f64) -> Result<Self> {
        let slices = face_slices(count, face_width_m, &format!("mesh {}", element.id()))?;
        let alphas = if count == 1 {
            vec![*element.alpha()]
        } else {
            slices
                .iter()
                .map(|s| element.alpha_at(s.offset_m))
                .collect()
        };
        Ok(SlicedMesh {
            element,
            slices,
            alphas,
        })
    }

    /// The slices (offsets ascending).
    pub fn slices(&self) -> &[FaceSlice] {
        &self.slices
    }

    /// Per slice its share `w_i` (–) and coupling vector `α_i` (12 entries).
    pub fn slice_alphas(&self) -> impl Iterator<Item = (f64, &[f64; 12])> {
        self.slices.iter().map(|s| s.weight).zip(&self.alphas)
    }

    /// The mesh element.
    pub fn element(&self) -> &MeshElement<S> {
        &self.element
    }

    /// `s Σ w_i α_i α_iᵀ` into the column-major 12 × 12 buffer `out`.
    fn sum_into(&self, s: f64, out: &mut [f64]) -> fe_core::Result<()> {
        if out.len() != 144 {
            return Err(fe_core::CoreError::Element {
                element: self.element.id(),
                message: GearError::Buffer {
                    mesh: self.element.id(),
                    what: "matrix",
                    expected: 144,
                    got: out.len(),
                }
                .to_string(),
            });
        }
        let mut term = [0.0; 144];
        out.fill(0.0);
        for (w, a) in self.slice_alphas() {
            outer_product(s * w, a, &mut term);
            for (o, t) in out.iter_mut().zip(&term) {
                *o += t;
            }
        }
        Ok(())
    }
}

impl<S: MeshStiffness> Element for SlicedMesh<S> {
    fn nodes(&self) -> &[usize] {
        self.element.nodes()
    }

    /// `k(τ) Σ w_i α_i α_iᵀ` at the element's position and contact state.
    fn stiffness(&self, out: &mut [f64]) -> fe_core::Result<()> {
        self.sum_into(self.element.current_k(), out)
    }

    /// `c_m Σ w_i α_i α_iᵀ` when mesh damping is set (zero while separated).
    fn damping(&self, out: &mut [f64]) -> fe_core::Result<bool> {
        match self.element.damping_coefficient() {
            Some(c) => {
                let c = if self.element.is_engaged() { c } else { 0.0 };
                self.sum_into(c, out)?;
                Ok(true)
            }
            None => Ok(false),
        }
    }

    fn type_name(&self) -> &'static str {
        "sliced-helical-mesh"
    }
}

/// The face load factor `K_Hβ` (–) of slice forces `forces` (N, one per
/// slice of `slices`): the largest line load `F_i / (w_i b)` over the mean
/// line load `Σ F_i / b`, sampled at the slices' Gauss points (the
/// outermost at `±0.453 b` for 5 slices, `±0.487 b` for 10). `None` when
/// the total force is not positive or the lengths differ.
pub fn face_load_factor(slices: &[FaceSlice], forces: &[f64]) -> Option<f64> {
    if slices.len() != forces.len() {
        return None;
    }
    let total: f64 = forces.iter().sum();
    if !(total > 0.0) {
        return None;
    }
    let peak = slices
        .iter()
        .zip(forces)
        .map(|(s, f)| f / s.weight)
        .fold(f64::NEG_INFINITY, f64::max);
    Some(peak / total)
}
