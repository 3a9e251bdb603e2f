//! Python values to Rust ones and back, through numpy: anything numpy reads
//! as numbers (lists, tuples, arrays of any numeric dtype) is accepted, and
//! a wrong shape is an error that names the argument.

use numpy::{
    PyArray1, PyArray2, PyArrayDyn, PyArrayMethods, PyReadonlyArray2, PyUntypedArrayMethods,
};
use planner::Point;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

/// `numpy.ascontiguousarray(value, dtype=float64)`: the same array when it
/// already is one (no copy), else a converted copy.
pub(crate) fn float_array<'py>(value: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    if let Ok(a) = value.cast::<PyArrayDyn<f64>>()
        && a.is_c_contiguous()
    {
        return Ok(a.clone());
    }
    let numpy = value.py().import("numpy")?;
    let converted = numpy.call_method1("ascontiguousarray", (value, "float64"))?;
    Ok(converted.cast_into::<PyArrayDyn<f64>>()?)
}

fn shape_error(what: &str, expected: &str, shape: &[usize]) -> PyErr {
    PyValueError::new_err(format!(
        "{what} must be {expected}, found an array of shape {shape:?}"
    ))
}

/// A point `(x, y)`.
pub(crate) fn point(value: &Bound<'_, PyAny>, what: &str) -> PyResult<Point> {
    let a = float_array(value)?;
    let v = a.readonly();
    match v.as_slice() {
        Ok(&[x, y]) if a.ndim() == 1 => Ok(Point::new(x, y)),
        _ => Err(shape_error(what, "a point (x, y)", a.shape())),
    }
}

/// A vector of numbers (a 1-D array).
pub(crate) fn vector(value: &Bound<'_, PyAny>, what: &str) -> PyResult<Vec<f64>> {
    let a = float_array(value)?;
    if a.ndim() != 1 {
        return Err(shape_error(what, "a sequence of numbers", a.shape()));
    }
    Ok(a.readonly().as_slice()?.to_vec())
}

/// A list of points, (k, 2).
pub(crate) fn points(value: &Bound<'_, PyAny>, what: &str) -> PyResult<Vec<Point>> {
    let a = float_array(value)?;
    if a.ndim() != 2 || a.shape()[1] != 2 {
        return Err(shape_error(what, "a list of points (x, y)", a.shape()));
    }
    let v = a.readonly();
    Ok(v.as_slice()?
        .chunks_exact(2)
        .map(|p| Point::new(p[0], p[1]))
        .collect())
}

/// A batch of configurations: (M, n) as it is, or one configuration (n,)
/// as (1, n); `true` when it was one.
pub(crate) fn configurations<'py>(
    value: &Bound<'py, PyAny>,
    dof: usize,
    what: &str,
) -> PyResult<(PyReadonlyArray2<'py, f64>, bool)> {
    let a = float_array(value)?;
    let single = a.ndim() == 1;
    let shape = a.shape().to_vec();
    let fits = match shape.as_slice() {
        [n] | [_, n] => *n == dof,
        _ => false,
    };
    if !fits {
        return Err(crate::errors::ConfigurationError::new_err(format!(
            "{what} must be an (M, {dof}) array of configurations (or one of {dof} angles) for this {dof}-link arm, found an array of shape {shape:?}"
        )));
    }
    let two: Bound<'py, PyArray2<f64>> = if single {
        a.reshape([1, dof])?
    } else {
        a.into_any().cast_into::<PyArray2<f64>>()?
    };
    Ok((two.readonly(), single))
}

/// Rows of equal length as an (N, n) array (N = 0 gives (0, n)).
pub(crate) fn matrix<'py>(
    py: Python<'py>,
    rows: &[Vec<f64>],
    n: usize,
) -> Bound<'py, PyArray2<f64>> {
    let flat: Vec<f64> = rows.iter().flatten().copied().collect();
    PyArray1::from_vec(py, flat)
        .reshape([rows.len(), n])
        .expect("rows of n values reshape to (N, n)")
}

/// Points as an (N, 2) array.
pub(crate) fn point_matrix<'py>(py: Python<'py>, pts: &[Point]) -> Bound<'py, PyArray2<f64>> {
    let rows: Vec<Vec<f64>> = pts.iter().map(|p| vec![p.x, p.y]).collect();
    matrix(py, &rows, 2)
}
