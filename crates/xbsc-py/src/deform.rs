//! `xbsc.deform`: squash and stretch with each stroke's area kept, as `xbsc deform` does it.

use crate::errors::deform_error;
use crate::scene::PyScene;
use pyo3::exceptions::{PyRuntimeWarning, PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyString};
use std::ffi::CString;
use std::time::Instant;
use xbsc::deform::{
    AnnealOptions, AreaKind, AreaMeasure, Axis, DeformOptions, DeformPlan, ExactOptions, Method,
    Point, SceneConstraints, Selection, Squash, StatValue, StrokeReport,
};
use xbsc::Side;

/// The squash factor from `squash` or `stretch`, checked as `xbsc deform` checks them.
fn factor(squash: Option<f64>, stretch: Option<f64>) -> PyResult<f64> {
    match (squash, stretch) {
        (Some(f), None) if f.is_finite() && f > 0.0 && f <= 1.0 => Ok(f),
        (Some(f), None) => Err(PyValueError::new_err(format!(
            "squash takes a factor with 0 < F <= 1 (use stretch for factors above 1), got {f}"
        ))),
        (None, Some(f)) if f.is_finite() && f >= 1.0 => Ok(f),
        (None, Some(f)) => Err(PyValueError::new_err(format!(
            "stretch takes a finite factor F >= 1 (use squash for factors below 1), got {f}"
        ))),
        _ => Err(PyValueError::new_err("give one of squash=F or stretch=F")),
    }
}

/// "x", "y", or an angle in degrees from +x toward +y (a number or its text).
fn axis(value: &Bound<'_, PyAny>) -> PyResult<Axis> {
    let bad = || {
        PyValueError::new_err(format!(
            "axis takes \"x\", \"y\" or an angle in degrees, got {}",
            value
                .repr()
                .map_or_else(|_| "?".to_owned(), |r| r.to_string())
        ))
    };
    let degrees = if let Ok(text) = value.cast::<PyString>() {
        match text
            .extract::<String>()?
            .trim()
            .to_ascii_lowercase()
            .as_str()
        {
            "x" => return Ok(Axis::X),
            "y" => return Ok(Axis::Y),
            other => other.parse::<f64>().map_err(|_| bad())?,
        }
    } else {
        value.extract::<f64>().map_err(|_| bad())?
    };
    if degrees.is_finite() {
        Ok(Axis::Degrees(degrees))
    } else {
        Err(bad())
    }
}

fn side(value: i64, lock: &str) -> PyResult<Side> {
    match value {
        1 => Ok(Side::One),
        2 => Ok(Side::Two),
        _ => Err(PyValueError::new_err(format!(
            "{lock}: the side must be 1 or 2, got {value}"
        ))),
    }
}

fn index(value: i64, what: &str) -> PyResult<usize> {
    usize::try_from(value).map_err(|_| {
        PyValueError::new_err(format!(
            "{what}: the control point index must be a whole number from 0, got {value}"
        ))
    })
}

/// A report as the dict of one `xbsc deform --stats` line.
fn stats_dict<'py>(
    py: Python<'py>,
    report: &StrokeReport,
    ms: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let dict = PyDict::new(py);
    for (name, value) in report.stats() {
        match value {
            StatValue::Text(text) => dict.set_item(name, text)?,
            StatValue::Number(number) => dict.set_item(name, number)?,
            StatValue::Count(count) => dict.set_item(name, count)?,
        }
    }
    dict.set_item("ms", ms)?;
    Ok(dict)
}

/// Squashes or stretches strokes of `scene`, each keeping its area; markings follow their
/// parents. The options are those of `xbsc deform`.
///
/// `strokes`: the ids to deform (a str or a list; they share one pivot), or None for every
/// stroke that is not a marking (`--all`). One of `squash` (0 < F <= 1) or `stretch` (F >= 1).
/// `axis`: "x", "y" or an angle in degrees from +x toward +y. `pivot`: `(x, y)`, by default
/// the centre of the deformed strokes' control points. `method`: "exact" or "anneal" (with
/// `iterations`, `rate`, `seed`). `lock`: `(id, index, side)` radii kept, side 1 or 2; `fix`:
/// `(id, index)` control points kept in place. `area`: "region" (painted) or "mesh" (the
/// paper's triangle sum). `tolerance`: the area's flattening tolerance in pixels.
///
/// Returns `(new_scene, stats)`, `stats` a dict per deformed stroke with the keys of
/// `xbsc deform --stats`: `stroke`, `area_before`, `area_after`, `relative_error`,
/// `iterations`, `ms` (and `accepted` for annealing). Raises `DeformError` with the core's
/// message (an unknown stroke, every radius locked, ...), `ValueError` for a bad option. An
/// exact solve that ends outside its tolerance warns (RuntimeWarning), as the CLI does. The
/// GIL is released while solving.
#[pyfunction]
#[pyo3(signature = (
    scene, strokes = None, squash = None, stretch = None, axis = None, pivot = None,
    method = "exact", lock = Vec::new(), fix = Vec::new(), iterations = None, rate = None,
    seed = None, area = "region", tolerance = None
))]
#[pyo3(
    text_signature = "(scene, strokes=None, squash=None, stretch=None, axis='y', pivot=None, method='exact', lock=(), fix=(), iterations=None, rate=None, seed=None, area='region', tolerance=None)"
)]
#[allow(clippy::too_many_arguments)]
pub fn deform<'py>(
    py: Python<'py>,
    scene: &PyScene,
    strokes: Option<&Bound<'py, PyAny>>,
    squash: Option<f64>,
    stretch: Option<f64>,
    axis: Option<&Bound<'py, PyAny>>,
    pivot: Option<(f64, f64)>,
    method: &str,
    lock: Vec<(String, i64, i64)>,
    fix: Vec<(String, i64)>,
    iterations: Option<usize>,
    rate: Option<f64>,
    seed: Option<u64>,
    area: &str,
    tolerance: Option<f64>,
) -> PyResult<(PyScene, Vec<Bound<'py, PyDict>>)> {
    let factor = factor(squash, stretch)?;
    let method = match method {
        "exact" => {
            for (given, name) in [
                (iterations.is_some(), "iterations"),
                (rate.is_some(), "rate"),
                (seed.is_some(), "seed"),
            ] {
                if given {
                    return Err(PyValueError::new_err(format!(
                        "{name} applies to method=\"anneal\" only"
                    )));
                }
            }
            Method::Exact(ExactOptions::DEFAULT)
        }
        "anneal" => {
            let defaults = AnnealOptions::DEFAULT;
            Method::Anneal(AnnealOptions {
                iterations: iterations.unwrap_or(defaults.iterations),
                rate: rate.unwrap_or(defaults.rate),
                seed: seed.unwrap_or(defaults.seed),
            })
        }
        other => {
            return Err(PyValueError::new_err(format!(
                "method must be \"exact\" or \"anneal\", got {other:?}"
            )))
        }
    };
    let kind = match area {
        "region" => AreaKind::Painted,
        "mesh" => AreaKind::Mesh,
        other => {
            return Err(PyValueError::new_err(format!(
                "area must be \"region\" or \"mesh\", got {other:?}"
            )))
        }
    };
    let tolerance = tolerance.unwrap_or(xbsc::GeometryOptions::DEFAULT.tolerance);
    let options = DeformOptions {
        method,
        area: AreaMeasure::new(kind).with_tolerance(tolerance),
    };
    options
        .check()
        .map_err(|e| deform_error(py, e.to_string()))?;
    let mut squash = Squash::new(factor);
    if let Some(value) = axis {
        squash = squash.with_axis(self::axis(value)?);
    }
    if let Some((x, y)) = pivot {
        if !(x.is_finite() && y.is_finite()) {
            return Err(PyValueError::new_err(format!(
                "pivot takes (x, y), finite numbers, got ({x}, {y})"
            )));
        }
        squash = squash.with_pivot(Point::new(x, y));
    }
    squash
        .check()
        .map_err(|e| deform_error(py, e.to_string()))?;
    let mut constraints = SceneConstraints::default();
    for (id, point, side_number) in &lock {
        let what = format!("lock ({id:?}, {point}, {side_number})");
        constraints.lock_radius(id, index(*point, &what)?, side(*side_number, &what)?);
    }
    for (id, point) in &fix {
        constraints.fix_point(id, index(*point, &format!("fix ({id:?}, {point})"))?);
    }
    let selection = match strokes {
        None => Selection::All,
        Some(value) => {
            if let Ok(id) = value.extract::<String>() {
                Selection::Strokes(vec![id])
            } else {
                Selection::Strokes(value.extract::<Vec<String>>().map_err(|_| {
                    PyTypeError::new_err("strokes must be None, a stroke id or a list of ids")
                })?)
            }
        }
    };
    let scene = scene.to_core(py)?;
    let solved = py.detach(|| -> Result<_, String> {
        let plan = DeformPlan::new(&scene, &selection, &constraints).map_err(|e| e.to_string())?;
        let mut deformed = plan.scene().clone();
        let mut reports = Vec::new();
        for k in 0..plan.solved_ids().len() {
            let start = Instant::now();
            let report = plan
                .deform_stroke(&mut deformed, k, &squash, &options)
                .map_err(|e| e.to_string())?;
            reports.push((report, start.elapsed().as_secs_f64() * 1e3));
        }
        plan.follow_markings(&mut deformed)
            .map_err(|e| e.to_string())?;
        Ok((deformed, reports))
    });
    let (deformed, reports) = solved.map_err(|message| deform_error(py, message))?;
    let tolerance = ExactOptions::DEFAULT.relative_tolerance;
    let mut stats = Vec::with_capacity(reports.len());
    for (report, ms) in &reports {
        if let Some(warning) = report.shortfall(tolerance) {
            let message = CString::new(warning).unwrap_or_default();
            PyErr::warn(py, &py.get_type::<PyRuntimeWarning>(), &message, 1)?;
        }
        stats.push(stats_dict(py, report, *ms)?);
    }
    Ok((PyScene::from_core(py, &deformed)?, stats))
}
