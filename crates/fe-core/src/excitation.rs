//! The [`Excitation`] trait: time-dependent generalized loads.
//!
//! Sketch from the foundation issue; the wind and platform issue finishes it.

use crate::error::Result;

/// What an excitation may look at when it evaluates its load.
#[derive(Debug, Clone, Copy)]
pub struct ExcitationContext<'a> {
    /// Time (s).
    pub time: f64,
    /// Rotor azimuth (rad), when the model tracks one.
    pub azimuth: f64,
    /// Current displacement state (free numbering), when available.
    pub displacement: Option<&'a [f64]>,
    /// Current velocity state (free numbering), when available.
    pub velocity: Option<&'a [f64]>,
}

/// A source of generalized forces. Sources compose by addition.
pub trait Excitation: Send + Sync {
    /// Add this source's generalized forces at `ctx` into `load`
    /// (free-DOF numbering of the system it was built for; N and N·m).
    fn add_load(&self, ctx: &ExcitationContext<'_>, load: &mut [f64]) -> Result<()>;

    /// Short name used in outputs (e.g. `"tower_shadow"`).
    fn name(&self) -> &str;
}
