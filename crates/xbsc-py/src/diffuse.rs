//! `xbsc.diffuse`: the diffusion solver alone (what `xbsc diffuse` runs), on numpy arrays.

use crate::arrays::{check_shape, float_array, shape_text};
use crate::errors::diffuse_error;
use numpy::ndarray::Array3;
use numpy::{IntoPyArray, PyArrayDyn, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::time::Instant;
use xbsc_diffuse::{solve_owned, Constraints, SolveOptions};

const RGBA: &str = "(H, W, 4)";

fn dtype_name(array: &Bound<'_, PyAny>) -> PyResult<String> {
    array.getattr("dtype")?.getattr("name")?.extract()
}

fn side(value: usize, name: &str) -> PyResult<u32> {
    u32::try_from(value)
        .map_err(|_| PyValueError::new_err(format!("{name} has {value} pixels a side, too many")))
}

/// The constraints from a uint8 (H, W, 4) image: alpha 255 fixed, others free.
fn from_rgba8(py: Python<'_>, image: &Bound<'_, PyAny>) -> PyResult<Constraints> {
    let array = image
        .cast::<PyArrayDyn<u8>>()
        .map_err(|_| PyTypeError::new_err("constraints must be a uint8 array"))?;
    check_shape(array.shape(), "constraints", RGBA, |s| {
        matches!(s, [_, _, 4])
    })?;
    let (height, width) = (array.shape()[0], array.shape()[1]);
    let bytes: Vec<u8> = array.to_owned_array().iter().copied().collect();
    Constraints::from_rgba8(
        side(width, "constraints")?,
        side(height, "constraints")?,
        &bytes,
    )
    .map_err(|e| diffuse_error(py, e.to_string()))
}

/// The constraints from float values (H, W, C), C 3 or 4, and a bool mask (H, W) of the
/// fixed pixels.
fn from_values(
    py: Python<'_>,
    values: &Bound<'_, PyAny>,
    mask: &Bound<'_, PyAny>,
) -> PyResult<Constraints> {
    let values = float_array(values, "constraints", "(H, W, 3) or (H, W, 4)", |s| {
        matches!(s, [_, _, 3 | 4])
    })?;
    let shape = values.shape().to_vec();
    let (height, width, channels) = (shape[0], shape[1], shape[2]);
    let mask = py.import("numpy")?.call_method1("asarray", (mask,))?;
    let kind = dtype_name(&mask)?;
    if kind != "bool" {
        return Err(PyTypeError::new_err(format!(
            "mask must be a bool array of shape ({height}, {width}) (True = fixed), got dtype {kind}"
        )));
    }
    let mask = mask
        .cast::<PyArrayDyn<bool>>()
        .map_err(|_| PyTypeError::new_err("mask must be a bool array"))?;
    if mask.shape() != [height, width] {
        return Err(PyValueError::new_err(format!(
            "mask must have the shape of the constraints' first two axes, ({height}, {width}), got {}",
            shape_text(mask.shape())
        )));
    }
    let mask = mask.to_owned_array();
    let mut constraints = Constraints::new(
        side(width, "constraints")?,
        side(height, "constraints")?,
        channels,
    )
    .map_err(|e| diffuse_error(py, e.to_string()))?;
    let mut value = vec![0.0f32; channels];
    for y in 0..height {
        for x in 0..width {
            if mask[[y, x]] {
                for (c, slot) in value.iter_mut().enumerate() {
                    *slot = values[[y, x, c]] as f32;
                }
                constraints.set_fixed(x as u32, y as u32, &value);
            }
        }
    }
    Ok(constraints)
}

/// Solves the Laplace equation with fixed pixels (zero flux through the border), per channel:
/// the solver of `xbsc diffuse` and of the diffuse renders.
///
/// `constraints` is either an (H, W, 4) uint8 image, where alpha 255 marks a fixed pixel at
/// its RGB colour (the image `xbsc diffuse` reads; the solution then has 3 channels), or an
/// (H, W, C) float array of values, C 3 or 4, with `mask`, an (H, W) bool array that is True
/// at the fixed pixels. `tolerance` is the relative residual at which the solver stops
/// (default 3e-5, the solver's, as for `xbsc diffuse`).
///
/// Returns `(solution, stats)`: the float32 (H, W, C) solution, fixed pixels exactly at their
/// values, and a dict `width`, `height`, `fixed_pixels`, `free_pixels`, `iterations`,
/// `residual`, `converged`, `levels`, `ms`. Raises `DiffuseError` with the solver's message
/// (no fixed pixel, a value that is not finite, a grid too large, ...). The GIL is released
/// while solving.
#[pyfunction]
#[pyo3(signature = (constraints, mask = None, tolerance = None))]
pub fn diffuse<'py>(
    py: Python<'py>,
    constraints: &Bound<'py, PyAny>,
    mask: Option<&Bound<'py, PyAny>>,
    tolerance: Option<f32>,
) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyDict>)> {
    let problem = match mask {
        None => {
            let image = py
                .import("numpy")?
                .call_method1("asarray", (constraints,))?;
            let kind = dtype_name(&image)?;
            if kind != "uint8" {
                return Err(PyTypeError::new_err(format!(
                    "constraints without a mask must be a uint8 (H, W, 4) image (alpha 255 = fixed), got dtype {kind}; for float values give mask, an (H, W) bool array of the fixed pixels"
                )));
            }
            from_rgba8(py, &image)?
        }
        Some(mask) => from_values(py, constraints, mask)?,
    };
    let options = match tolerance {
        Some(tolerance) => SolveOptions::DEFAULT.with_tolerance(tolerance),
        None => SolveOptions::DEFAULT,
    };
    let (solution, ms) = py.detach(|| {
        let start = Instant::now();
        let solution = solve_owned(problem, &options, None);
        (solution, start.elapsed().as_secs_f64() * 1e3)
    });
    let solution = solution.map_err(|e| diffuse_error(py, e.to_string()))?;
    let (width, height, channels) = (
        solution.width as usize,
        solution.height as usize,
        solution.channels,
    );
    let stats = solution.stats;
    let values = Array3::from_shape_vec((height, width, channels), solution.values)
        .map_err(|e| PyValueError::new_err(format!("internal error: solution size: {e}")))?;
    let dict = PyDict::new(py);
    dict.set_item("width", width)?;
    dict.set_item("height", height)?;
    dict.set_item("fixed_pixels", stats.fixed_pixels)?;
    dict.set_item("free_pixels", stats.free_pixels)?;
    dict.set_item("iterations", stats.iterations)?;
    dict.set_item("residual", stats.residual)?;
    dict.set_item("converged", stats.converged)?;
    dict.set_item("levels", stats.levels)?;
    dict.set_item("ms", ms)?;
    Ok((values.into_pyarray(py).into_any(), dict))
}
