//! # wind-loads
//!
//! External aerodynamic excitation of a wind-turbine drive train, after
//! Li et al. (2019), *Flexible dynamic modeling and analysis of drive train
//! for offshore floating wind turbine*, Renewable Energy,
//! doi:10.1016/j.renene.2019.06.116, §3.2.2 (Eqs. 14–17), with the
//! reconstruction and sources in docs/theory/wind-loads.md.
//!
//! **Goals**
//! * [`turbulence`]: turbulent hub wind by harmonic superposition (Eq. 14)
//!   with Dryden, von Kármán and Kaimal spectra, IEC 61400-1 NTM defaults,
//!   phases from a portable seeded generator ([`rng::SplitMix64`]);
//! * [`series`]: the [`WindSpeed`] time-function trait, constant, harmonic
//!   and closure winds, and user CSV wind series with line-numbered errors;
//! * [`rotor`]: Dolan–Lehn equivalent wind speed for wind shear and tower
//!   shadow of a B-bladed rotor (Eqs. 15–16), closed forms and quadratures;
//! * [`turbine`]: the fixed-speed turbine, power models (Heier C_p surrogate,
//!   tabulated curve), cut-in / cut-out; the paper's Table 3 turbine as
//!   [`Turbine::paper_1p5mw`];
//! * [`torque`]: the aerodynamic torque of Eq. 17 with any combination of
//!   turbulence, shear, shadow and additive wind disturbances (the platform's
//!   relative wind, Eq. 18), as an [`fe_core::Excitation`];
//! * [`azimuth`]: rotor azimuth integrated from a rotor-speed history.
//!
//! **Non-goals**: blade-element momentum, dynamic stall, variable-speed or
//! pitch control, rotor-speed dynamics (the rotor speed is constant; a
//! composing crate may supply the azimuth through the excitation context),
//! 3-D turbulence boxes. This crate knows nothing of platforms: the
//! composition with platform motion is done by `drivetrain` through
//! [`AeroTorque::with_disturbance`].
//!
//! **References**: Dolan & Lehn (2006) IEEE Trans. Energy Convers.
//! 21:717–724; Shinozuka & Deodatis (1991) Appl. Mech. Rev. 44:191–204;
//! IEC 61400-1; Heier, *Grid Integration of Wind Energy Conversion Systems*;
//! Steele, Lea & Flood (2014) SplitMix.
//!
//! ```
//! use wind_loads::{AeroTorque, Turbine, Turbulence, TurbulenceParams};
//! # fn main() -> wind_loads::Result<()> {
//! let torque = AeroTorque::new(Turbine::paper_1p5mw())?
//!     .with_wind(Turbulence::new(TurbulenceParams::default())?)
//!     .with_shear(true)
//!     .with_shadow(true);
//! let t = torque.torque(12.5, None)?; // N·m at t = 12.5 s, azimuth from 17.2 rpm
//! assert!(t > 5e5 && t < 9e5);
//! # Ok(()) }
//! ```
#![cfg_attr(
    not(test),
    deny(clippy::unwrap_used, clippy::expect_used, clippy::panic)
)]

pub mod azimuth;
pub mod error;
/// The portable SplitMix64 generator of the turbulence phases (one home:
/// [`fe_core::rng`]).
pub use fe_core::rng;
pub mod rotor;
pub mod series;
pub mod torque;
pub mod turbine;
pub mod turbulence;

pub use azimuth::AzimuthTable;
pub use error::{Result, WindError};
pub use rotor::RotorGeometry;
pub use series::{ConstantWind, FnWind, HarmonicWind, WindSeries, WindSpeed};
pub use torque::{AeroTorque, AeroTorqueLoad, AzimuthSource, TorqueComponents, TorqueModel};
pub use turbine::{HeierCp, OutsideRange, PowerCurve, PowerModel, Turbine};
pub use turbulence::{AmplitudeRule, IecClass, Spectrum, Turbulence, TurbulenceParams};

/// The examples of the crate README, run as doctests (`cargo test --doc`).
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;
