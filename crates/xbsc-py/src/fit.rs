//! `xbsc.fit`: pen, touch or mouse samples fitted into one stroke, by the core's freehand
//! fitter (`xbsc::fit`), as `xbsc fit` fits them.

use crate::arrays::float_array;
use crate::errors::{fit_error, scene_error};
use crate::scene::PyStroke;
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyString;
use xbsc::fit::{
    fit_stroke, samples_from_flat, FitError, FitOptions, PressureMode, FLAT_SAMPLE_LEN,
};
use xbsc::Color;

/// What the columns of `samples` are, in order.
const COLUMNS: &str = "(N, 2) to (N, 6): x, y[, pressure, tiltX, tiltY, time]";

/// `color`: one colour for both sides or a pair, each `"#rrggbb"` or `"#rrggbbaa"`.
fn colors(value: &Bound<'_, PyAny>) -> PyResult<[Color; 2]> {
    let bad = || {
        PyValueError::new_err(format!(
            "color takes \"#rrggbb\" (or \"#rrggbbaa\") or a pair of them, got {}",
            value
                .repr()
                .map_or_else(|_| "?".to_owned(), |r| r.to_string())
        ))
    };
    let parse = |text: String| Color::from_hex(text.trim()).ok_or_else(bad);
    if let Ok(text) = value.cast::<PyString>() {
        let color = parse(text.extract()?)?;
        return Ok([color, color]);
    }
    let (one, two): (String, String) = value.extract().map_err(|_| bad())?;
    Ok([parse(one)?, parse(two)?])
}

/// Fits `samples`, an (N, 2..6) array of `x, y, pressure, tiltX, tiltY, time` (canvas pixels,
/// 0..1, degrees as in a PointerEvent, milliseconds; NaN where a sample has no value), into one
/// XBSC stroke with as few control points as `tolerance` allows, and returns it as a `Stroke`.
/// The options mean what `xbsc fit`'s do (docs/FORMAT.md, "Samples files"); `pressure=None`
/// takes the pen's pressure when every sample has one, and speed otherwise. Bad samples raise
/// `SceneError` naming them (`samples[3].x: ...`), bad options `ValueError`. Releases the GIL.
#[pyfunction]
#[pyo3(signature = (
    samples, tolerance = None, degree = None, width = None, gamma = None, pressure = None,
    taper = None, color = None, id = None
))]
#[pyo3(
    text_signature = "(samples, tolerance=1.0, degree=3, width=(1.0, 8.0), gamma=1.0, pressure=None, taper=None, color='#000000', id='freehand')"
)]
#[allow(clippy::too_many_arguments)]
pub fn fit(
    py: Python<'_>,
    samples: &Bound<'_, PyAny>,
    tolerance: Option<f64>,
    degree: Option<usize>,
    width: Option<(f64, f64)>,
    gamma: Option<f64>,
    pressure: Option<&str>,
    taper: Option<f64>,
    color: Option<&Bound<'_, PyAny>>,
    id: Option<String>,
) -> PyResult<PyStroke> {
    let array = float_array(samples, "samples", COLUMNS, |shape| {
        shape.len() == 2 && (2..=FLAT_SAMPLE_LEN).contains(&shape[1])
    })?;
    let columns = array.shape()[1];
    // The flat layout of the core's entry: six numbers a sample, NaN for "not given".
    let mut flat = vec![f64::NAN; array.shape()[0] * FLAT_SAMPLE_LEN];
    for (row, sample) in array
        .rows()
        .into_iter()
        .zip(flat.chunks_exact_mut(FLAT_SAMPLE_LEN))
    {
        sample[..columns].copy_from_slice(&row.to_vec());
    }
    let samples =
        samples_from_flat(&flat).map_err(|errors| scene_error(py, errors.to_string(), &errors))?;
    let mut options = FitOptions::DEFAULT;
    if let Some(tolerance) = tolerance {
        options.tolerance = tolerance;
    }
    if let Some(degree) = degree {
        options.degree = degree;
    }
    if let Some((min, max)) = width {
        options.width = [min, max];
    }
    if let Some(gamma) = gamma {
        options.gamma = gamma;
    }
    options.pressure = match pressure {
        None => PressureMode::for_samples(&samples),
        Some("pen") => PressureMode::Pen,
        Some("speed") => PressureMode::Speed,
        Some("none") => PressureMode::Constant,
        Some(other) => {
            return Err(PyValueError::new_err(format!(
                "pressure takes \"pen\", \"speed\" or \"none\", got {other:?}"
            )))
        }
    };
    options.taper = taper;
    if let Some(color) = color {
        options.colors = colors(color)?;
    }
    let fitted = py
        .detach(|| fit_stroke(&samples, &options))
        .map_err(|error| match error {
            FitError::Samples(errors) => scene_error(py, errors.to_string(), &errors),
            FitError::Option { option, message } => {
                PyValueError::new_err(format!("{option}: {message}"))
            }
            other => fit_error(py, other.to_string()),
        })?;
    let mut stroke = fitted.stroke;
    if let Some(id) = id {
        if id.is_empty() {
            return Err(PyTypeError::new_err("id must be a non-empty string"));
        }
        stroke.id = id;
    }
    Ok(PyStroke::from_core(py, &stroke))
}
