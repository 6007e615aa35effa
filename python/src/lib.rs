//! # flexdrive-python
//!
//! The native module `flexdrive._native` of the Python package `flexdrive`
//! (pyo3, numpy arrays through rust-numpy). It is a thin layer over the
//! `drivetrain` and `fatigue` crates: every check and every number comes
//! from them, and the JSON documents are the ones the `drivetrain` command
//! line prints ([`drivetrain::summary`]). The Python package
//! (`python/flexdrive/__init__.py`) wraps these functions into its public
//! classes.
//!
//! Errors become `flexdrive.FlexdriveError` (a `ValueError`) with the whole
//! chain of Rust messages; long computations release the GIL.
#![deny(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod model;
mod rainflow;

use pyo3::prelude::*;

pyo3::create_exception!(
    flexdrive,
    FlexdriveError,
    pyo3::exceptions::PyValueError,
    "An invalid model description, option or input series, or a failed \
     analysis. The message is the whole chain of causes (descriptions give \
     file:line:col)."
);

/// The message of `e` and of every cause below it, joined by `: ` as the
/// command line prints them (a cause already quoted by its parent's
/// message is not repeated).
pub(crate) fn message_chain(e: &dyn std::error::Error) -> String {
    let mut msg = e.to_string();
    let mut cause = e.source();
    while let Some(c) = cause {
        let text = c.to_string();
        if !msg.contains(&text) {
            msg.push_str(": ");
            msg.push_str(&text);
        }
        cause = c.source();
    }
    msg
}

/// A Rust error as a [`FlexdriveError`].
pub(crate) fn to_py(e: impl std::error::Error) -> PyErr {
    FlexdriveError::new_err(message_chain(&e))
}

/// A plain message as a [`FlexdriveError`].
pub(crate) fn py_err(msg: impl Into<String>) -> PyErr {
    FlexdriveError::new_err(msg.into())
}

/// A JSON document as text (parsed by the Python layer with `json.loads`,
/// which reads back every number exactly).
pub(crate) fn json_text(v: &impl serde::Serialize) -> PyResult<String> {
    serde_json::to_string(v).map_err(to_py)
}

/// A progress bar on stderr like the command line's (hidden unless `show`;
/// indicatif also hides it when stderr is not a terminal).
pub(crate) fn progress_bar(show: bool, message: String) -> indicatif::ProgressBar {
    if !show {
        return indicatif::ProgressBar::hidden();
    }
    let b = indicatif::ProgressBar::new(1000);
    b.set_style(
        indicatif::ProgressStyle::with_template("{msg} [{bar:40}] {percent}% eta {eta}")
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    b.set_message(message);
    b
}

/// The module `flexdrive._native`.
#[pymodule(name = "_native")]
fn flexdrive_native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("FlexdriveError", m.py().get_type::<FlexdriveError>())?;
    m.add_class::<model::Model>()?;
    m.add_function(wrap_pyfunction!(rainflow::rainflow, m)?)?;
    m.add_function(wrap_pyfunction!(model::builtin_models, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
