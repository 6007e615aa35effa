//! `flexdrive._native.rainflow`: the `fatigue` crate's streaming rainflow
//! count of a numpy series, with damage-equivalent loads and the optional
//! range–mean matrix, as `drivetrain rainflow` reports them.
use fatigue::{Cycle, DelAccumulator, Method, RainflowCounter, RainflowOptions, RangeMeanMatrix};
use numpy::{PyArray1, PyArrayMethods, PyReadonlyArray1};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::{py_err, to_py};

/// `method="three-point"|"four-point"`.
fn method(name: &str) -> PyResult<Method> {
    match name {
        "three-point" => Ok(Method::ThreePoint),
        "four-point" => Ok(Method::FourPoint),
        _ => Err(py_err(format!(
            "method = `{name}`: expected \"three-point\" or \"four-point\""
        ))),
    }
}

/// The `n × n` range–mean matrix of `cycles` into `d`: `matrix` (counts,
/// ranges along the rows), `range_edges` and `mean_edges` (n + 1 each).
fn matrix_into(d: &Bound<'_, PyDict>, cycles: &[Cycle], n: usize) -> PyResult<()> {
    let py = d.py();
    let m = RangeMeanMatrix::from_cycles(cycles, n, n).map_err(to_py)?;
    let (r, c) = (m.range_bins().len(), m.mean_bins().len());
    let counts: Vec<f64> = (0..r * c).map(|k| m.count(k / c, k % c)).collect();
    let counts = PyArray1::from_vec(py, counts).reshape([r, c])?;
    d.set_item("matrix", counts)?;
    d.set_item(
        "range_edges",
        PyArray1::from_vec(py, m.range_bins().edges()),
    )?;
    d.set_item("mean_edges", PyArray1::from_vec(py, m.mean_bins().edges()))?;
    Ok(())
}

/// Rainflow count of `series` (ASTM E1049-85; the residue as half cycles
/// of count 0.5): a dict with `range`, `mean`, `count` (arrays, one entry
/// per cycle), `total_count`, with `n_eq` also `del` (one damage-equivalent
/// load per Wöhler exponent of `exponents`, load units) and with `bins` the
/// range–mean matrix (`matrix`, `range_edges`, `mean_edges`).
#[pyfunction]
#[pyo3(signature = (series, method = "three-point", gate = 0.0, n_eq = None,
    exponents = vec![3.0, 6.6, 10.0], bins = None))]
pub fn rainflow<'py>(
    py: Python<'py>,
    series: PyReadonlyArray1<'py, f64>,
    method: &str,
    gate: f64,
    n_eq: Option<f64>,
    exponents: Vec<f64>,
    bins: Option<usize>,
) -> PyResult<Bound<'py, PyDict>> {
    let options = RainflowOptions {
        method: self::method(method)?,
        gate,
    };
    if bins == Some(0) {
        return Err(py_err("bins = 0: expected a whole number ≥ 1"));
    }
    let x = series.as_slice().map_err(|e| py_err(e.to_string()))?;
    let sink = (Vec::new(), DelAccumulator::new(&exponents).map_err(to_py)?);
    let mut counter = RainflowCounter::new(sink, options).map_err(to_py)?;
    counter.push_slice(x).map_err(to_py)?;
    let (cycles, del) = counter.finish();
    let d = PyDict::new(py);
    let col = |f: fn(&Cycle) -> f64| PyArray1::from_iter(py, cycles.iter().map(f));
    d.set_item("range", col(|c| c.range))?;
    d.set_item("mean", col(|c| c.mean))?;
    d.set_item("count", col(|c| c.count))?;
    d.set_item("total_count", del.count())?;
    if let Some(n) = n_eq {
        let dels = del.del(n).map_err(to_py)?;
        let pairs: Vec<(f64, f64)> = exponents.iter().copied().zip(dels).collect();
        d.set_item("del", pairs)?;
    }
    if let Some(n) = bins {
        matrix_into(&d, &cycles, n)?;
    }
    Ok(d)
}
