//! numpy arrays in: conversion to float64 and shape checks whose errors name the argument and
//! the shape expected.

use numpy::ndarray::ArrayD;
use numpy::{PyArrayDyn, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;

/// A shape as Python writes it: `(3,)`, `(4, 2)`.
pub fn shape_text(shape: &[usize]) -> String {
    match shape {
        [one] => format!("({one},)"),
        _ => {
            let parts: Vec<String> = shape.iter().map(|n| n.to_string()).collect();
            format!("({})", parts.join(", "))
        }
    }
}

/// `numpy.array(value, dtype=float64)`: a new float64 array, never a view of `value`.
/// A `TypeError` naming `name` and the `expected` shape when `value` holds no numbers.
pub fn new_float_array<'py>(
    value: &Bound<'py, PyAny>,
    name: &str,
    expected: &str,
) -> PyResult<Bound<'py, PyAny>> {
    let py = value.py();
    let numpy = py.import("numpy")?;
    numpy
        .call_method1("array", (value, numpy.getattr("float64")?))
        .map_err(|error| {
            PyTypeError::new_err(format!(
                "{name} must be an array of numbers of shape {expected}: {error}"
            ))
        })
}

/// `value` as an owned float64 array whose shape `fits` accepts; `expected` describes it.
pub fn float_array(
    value: &Bound<'_, PyAny>,
    name: &str,
    expected: &str,
    fits: impl Fn(&[usize]) -> bool,
) -> PyResult<ArrayD<f64>> {
    let converted = new_float_array(value, name, expected)?;
    let array = converted
        .cast::<PyArrayDyn<f64>>()
        .map_err(|_| PyTypeError::new_err(format!("{name} must be a float64 array")))?;
    check_shape(array.shape(), name, expected, fits)?;
    Ok(array.to_owned_array())
}

/// A `ValueError` naming `name`, the `expected` shape and the one found, unless `fits(shape)`.
pub fn check_shape(
    shape: &[usize],
    name: &str,
    expected: &str,
    fits: impl Fn(&[usize]) -> bool,
) -> PyResult<()> {
    if fits(shape) {
        Ok(())
    } else {
        Err(PyValueError::new_err(format!(
            "{name} must have shape {expected}, got {}",
            shape_text(shape)
        )))
    }
}
