//! `xbsc.geometry`: what `xbsc geometry` prints, as numpy arrays, plus the mesh's triangles.

use crate::scene::PyScene;
use numpy::ndarray::{Array1, Array2, Array3};
use numpy::IntoPyArray;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use xbsc::geometry::{DEFAULT_SAMPLES, MAX_SAMPLES};
use xbsc::kurbo::Point;
use xbsc::tessellation::MIN_TOLERANCE;
use xbsc::{GeometryOptions, StrokeGeometry};

/// One stroke's numbers, gathered without the GIL.
struct Measured {
    id: String,
    degree: usize,
    knots: Vec<f64>,
    t: Vec<f64>,
    skeleton: Vec<Point>,
    left: Vec<Point>,
    right: Vec<Point>,
    outline: Vec<Point>,
    triangles: Vec<[Point; 3]>,
    mesh_area: f64,
    region_area: f64,
}

fn measure(stroke: &xbsc::Stroke, options: &GeometryOptions, samples: usize) -> Measured {
    let geometry = StrokeGeometry::new(stroke, options);
    let (mut t, mut skeleton, mut left, mut right) =
        (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    for sample in geometry.samples(samples) {
        t.push(sample.t);
        skeleton.push(sample.skeleton);
        left.push(sample.left);
        right.push(sample.right);
    }
    Measured {
        id: stroke.id.clone(),
        degree: geometry.skeleton.degree(),
        knots: geometry.skeleton.knots().to_vec(),
        t,
        skeleton,
        left,
        right,
        outline: geometry.outline.points().collect(),
        triangles: geometry.mesh_triangles().collect(),
        mesh_area: geometry.mesh_area(),
        region_area: geometry.painted_area(),
    }
}

fn points_array(py: Python<'_>, points: &[Point]) -> Py<PyAny> {
    Array2::from_shape_fn((points.len(), 2), |(i, k)| {
        if k == 0 {
            points[i].x
        } else {
            points[i].y
        }
    })
    .into_pyarray(py)
    .into_any()
    .unbind()
}

/// The geometry of every stroke of `scene`, the numbers of `xbsc geometry`.
///
/// A list with a dict per stroke, in drawing order: `id`, `degree`, `knots` (K,), `t` (M,) the
/// sample parameters, `skeleton`, `left` (side 1's envelope) and `right` (side 2's) as (M, 2)
/// arrays at those parameters, `outline` (P, 2) the closed outline polyline (interior on the
/// right when walked in order on a y-down screen), `mesh_triangles` (T, 3, 2) the paper's
/// triangle mesh, and `area`: `{"mesh": the triangle sum, "region": the painted area}` in
/// square pixels. `samples` (default 11) is M, from 2 to 1,000,000; `tolerance` (default 0.1)
/// the largest distance in pixels between the outline and the exact curve.
#[pyfunction]
#[pyo3(signature = (scene, samples = None, tolerance = None))]
pub fn geometry<'py>(
    py: Python<'py>,
    scene: &PyScene,
    samples: Option<i64>,
    tolerance: Option<f64>,
) -> PyResult<Vec<Bound<'py, PyDict>>> {
    let samples = samples.unwrap_or(DEFAULT_SAMPLES as i64);
    if !(2..=MAX_SAMPLES as i64).contains(&samples) {
        return Err(PyValueError::new_err(format!(
            "samples must be from 2 to {MAX_SAMPLES} (the first and last are always included), got {samples}"
        )));
    }
    let tolerance = tolerance.unwrap_or(GeometryOptions::DEFAULT.tolerance);
    if !(tolerance.is_finite() && tolerance >= MIN_TOLERANCE) {
        return Err(PyValueError::new_err(format!(
            "tolerance must be a number of pixels of at least {MIN_TOLERANCE}, got {tolerance}"
        )));
    }
    let scene = scene.to_core(py)?;
    let options = GeometryOptions::tolerance(tolerance);
    let measured: Vec<Measured> = py.detach(|| {
        scene
            .strokes
            .iter()
            .map(|stroke| measure(stroke, &options, samples as usize))
            .collect()
    });
    measured
        .into_iter()
        .map(|m| {
            let dict = PyDict::new(py);
            dict.set_item("id", m.id)?;
            dict.set_item("degree", m.degree)?;
            dict.set_item("knots", Array1::from(m.knots).into_pyarray(py))?;
            dict.set_item("t", Array1::from(m.t).into_pyarray(py))?;
            dict.set_item("skeleton", points_array(py, &m.skeleton))?;
            dict.set_item("left", points_array(py, &m.left))?;
            dict.set_item("right", points_array(py, &m.right))?;
            dict.set_item("outline", points_array(py, &m.outline))?;
            let triangles = Array3::from_shape_fn((m.triangles.len(), 3, 2), |(i, c, k)| {
                let p = m.triangles[i][c];
                if k == 0 {
                    p.x
                } else {
                    p.y
                }
            });
            dict.set_item("mesh_triangles", triangles.into_pyarray(py))?;
            let area = PyDict::new(py);
            area.set_item("mesh", m.mesh_area)?;
            area.set_item("region", m.region_area)?;
            dict.set_item("area", area)?;
            Ok(dict)
        })
        .collect()
}
