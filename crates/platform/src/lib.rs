//! # platform
//!
//! Floating-platform excitation of a wind-turbine drive train (work in progress).
#![cfg_attr(
    not(test),
    deny(clippy::unwrap_used, clippy::expect_used, clippy::panic)
)]
