//! `xbsc.Scene`, `xbsc.Stroke` and `xbsc.validate`: the scene model with numpy arrays, read,
//! checked and written by the core (`xbsc::Scene`), never by code of its own.

use crate::arrays::{float_array, new_float_array, shape_text};
use crate::errors::{io_error, scene_error};
use numpy::ndarray::{Array2, Array3, ArrayD, Ix2, Ix3};
use numpy::IntoPyArray;
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyString};
use std::io::Write;
use std::path::{Path, PathBuf};
use xbsc::{
    Canvas, Cap, Caps, Color, ColorMode, ControlPoint, DiffusionExtent, OutlineMode, SceneError,
    SceneErrors,
};

/// One stroke: a B-spline skeleton whose control points carry two radii and two colours each.
///
/// The arrays are numpy arrays that may be edited in place (`stroke.points[1, 0] += 5`) or
/// replaced (`stroke.radii = new`, copied as float64); a scene written, rendered or measured
/// afterwards uses them. Index 0 of the second axis is side 1 (on the left when walking from
/// the first control point to the last, y pointing down), index 1 side 2.
#[pyclass(module = "xbsc", name = "Stroke")]
pub struct PyStroke {
    /// The stroke's id, unique in its scene.
    #[pyo3(get, set)]
    pub id: String,
    /// The B-spline degree, 1 to 5.
    #[pyo3(get, set)]
    pub degree: usize,
    /// The id of the stroke this one is a marking inside of, or None.
    #[pyo3(get, set)]
    pub parent: Option<String>,
    /// Hidden in the editor's stroke list, and not drawn by a render (`docs/FORMAT.md`).
    #[pyo3(get, set)]
    pub hidden: bool,
    /// Locked in the editor's stroke list against canvas edits.
    #[pyo3(get, set)]
    pub locked: bool,
    color_mode: ColorMode,
    outline_mode: OutlineMode,
    caps: Caps,
    points: Py<PyAny>,
    radii: Py<PyAny>,
    colors: Py<PyAny>,
    outer: Py<PyAny>,
}

const POINTS: &str = "(N, 2)";
const COLORS: &str = "(N, 2, 4)";

fn is_pairs(shape: &[usize]) -> bool {
    matches!(shape, [_, 2])
}

fn is_colors(shape: &[usize]) -> bool {
    matches!(shape, [_, 2, 4])
}

/// A float64 array of shape (N, 2) or (N, 2, 4) made from `value`, for a setter.
fn array_argument(value: &Bound<'_, PyAny>, name: &str, colors: bool) -> PyResult<Py<PyAny>> {
    let (expected, fits): (&str, fn(&[usize]) -> bool) = if colors {
        (COLORS, is_colors)
    } else {
        (POINTS, is_pairs)
    };
    let array = new_float_array(value, name, expected)?;
    let shape: Vec<usize> = array.getattr("shape")?.extract()?;
    crate::arrays::check_shape(&shape, name, expected, fits)?;
    Ok(array.unbind())
}

fn channel(value: u8) -> f64 {
    f64::from(value) / 255.0
}

fn rgba(color: Color) -> [f64; 4] {
    [color.r, color.g, color.b, color.a].map(channel)
}

fn mode_name<T: PartialEq + Copy>(value: T, names: &[(&'static str, T)]) -> &'static str {
    names
        .iter()
        .find(|(_, v)| *v == value)
        .map_or("", |(name, _)| name)
}

fn parse_name<T: Copy>(text: &str, names: &[(&str, T)], what: &str) -> PyResult<T> {
    names
        .iter()
        .find(|(name, _)| *name == text)
        .map(|(_, v)| *v)
        .ok_or_else(|| {
            let known: Vec<String> = names.iter().map(|(n, _)| format!("{n:?}")).collect();
            PyValueError::new_err(format!(
                "{what} must be one of {}, got {text:?}",
                known.join(", ")
            ))
        })
}

const COLOR_MODES: [(&str, ColorMode); 2] =
    [("linear", ColorMode::Linear), ("radial", ColorMode::Radial)];
const OUTLINE_MODES: [(&str, OutlineMode); 2] = [
    ("exact", OutlineMode::Exact),
    ("offset", OutlineMode::Offset),
];
const EXTENTS: [(&str, DiffusionExtent); 2] = [
    ("strokes", DiffusionExtent::Strokes),
    ("canvas", DiffusionExtent::Canvas),
];

/// A cap as the scene format writes it, as a dict.
fn cap_dict<'py>(py: Python<'py>, cap: &Cap) -> PyResult<Bound<'py, PyDict>> {
    let dict = PyDict::new(py);
    dict.set_item("shape", cap.shape_name())?;
    match cap {
        Cap::Point { length } => dict.set_item("length", *length)?,
        Cap::Custom { points } => dict.set_item("points", points.clone())?,
        Cap::Round | Cap::Flat => {}
    }
    Ok(dict)
}

/// The colour of channels `c` (0..1) as 8 bits a channel, rounded; `None` with an error pushed
/// when a channel is not a number from 0 to 1.
fn color_from(c: [f64; 4], path: &str, errors: &mut Vec<SceneError>) -> Option<Color> {
    if c.iter().all(|v| (0.0..=1.0).contains(v)) {
        let [r, g, b, a] = c.map(|v| (v * 255.0).round() as u8);
        Some(Color::rgba(r, g, b, a))
    } else {
        errors.push(SceneError::new(
            path,
            format!(
                "colour channels must be numbers from 0 to 1, got [{}, {}, {}, {}]",
                c[0], c[1], c[2], c[3]
            ),
        ));
        None
    }
}

impl PyStroke {
    pub fn from_core(py: Python<'_>, stroke: &xbsc::Stroke) -> PyStroke {
        let n = stroke.points.len();
        let pairs = |f: &dyn Fn(&ControlPoint) -> [f64; 2]| {
            Array2::from_shape_fn((n, 2), |(i, k)| f(&stroke.points[i])[k])
        };
        let points = pairs(&|p| [p.x, p.y]);
        let radii = pairs(&|p| p.r);
        let colors = Array3::from_shape_fn((n, 2, 4), |(i, side, k)| {
            rgba(stroke.points[i].color[side])[k]
        });
        let outer = Array3::from_shape_fn((n, 2, 4), |(i, side, k)| {
            stroke.points[i].outer[side].map_or(f64::NAN, |c| rgba(c)[k])
        });
        PyStroke {
            id: stroke.id.clone(),
            degree: stroke.degree,
            parent: stroke.parent.clone(),
            hidden: stroke.hidden,
            locked: stroke.locked,
            color_mode: stroke.color_mode,
            outline_mode: stroke.outline_mode,
            caps: stroke.caps.clone(),
            points: points.into_pyarray(py).into_any().unbind(),
            radii: radii.into_pyarray(py).into_any().unbind(),
            colors: colors.into_pyarray(py).into_any().unbind(),
            outer: outer.into_pyarray(py).into_any().unbind(),
        }
    }

    /// The core's stroke, with `path` (`strokes[2]`) naming it in errors. Arrays of the wrong
    /// shape raise; colours out of range are pushed to `errors` (the rest is the validator's).
    pub fn to_core(
        &self,
        py: Python<'_>,
        path: &str,
        errors: &mut Vec<SceneError>,
    ) -> PyResult<xbsc::Stroke> {
        let read = |array: &Py<PyAny>, field: &str, expected: &str, fits: fn(&[usize]) -> bool| {
            float_array(array.bind(py), &format!("{path}.{field}"), expected, fits)
        };
        let points = as2(read(&self.points, "points", POINTS, is_pairs)?);
        let n = points.nrows();
        let same_count = |field: &str, shape: &[usize]| -> PyResult<()> {
            if shape[0] == n {
                Ok(())
            } else {
                Err(PyValueError::new_err(format!(
                    "{path}.{field} must have one row per control point: shape {}, got {}",
                    if shape.len() == 2 {
                        format!("({n}, 2)")
                    } else {
                        format!("({n}, 2, 4)")
                    },
                    shape_text(shape)
                )))
            }
        };
        let radii = as2(read(&self.radii, "radii", POINTS, is_pairs)?);
        same_count("radii", radii.shape())?;
        let colors = as3(read(&self.colors, "colors", COLORS, is_colors)?);
        same_count("colors", colors.shape())?;
        let outer = as3(read(&self.outer, "outer", COLORS, is_colors)?);
        same_count("outer", outer.shape())?;
        let mut control_points = Vec::with_capacity(n);
        for i in 0..n {
            let point_path = format!("{path}.points[{i}]");
            let mut color = [Color::BLACK; 2];
            let mut outer_color = [None; 2];
            for side in 0..2 {
                let inner: [f64; 4] = std::array::from_fn(|k| colors[[i, side, k]]);
                if let Some(c) = color_from(inner, &format!("{point_path}.color[{side}]"), errors) {
                    color[side] = c;
                }
                let out: [f64; 4] = std::array::from_fn(|k| outer[[i, side, k]]);
                if !out.iter().all(|v| v.is_nan()) {
                    outer_color[side] =
                        color_from(out, &format!("{point_path}.outer[{side}]"), errors);
                }
            }
            control_points.push(ControlPoint {
                x: points[[i, 0]],
                y: points[[i, 1]],
                r: [radii[[i, 0]], radii[[i, 1]]],
                color,
                outer: outer_color,
            });
        }
        Ok(xbsc::Stroke {
            id: self.id.clone(),
            degree: self.degree,
            color_mode: self.color_mode,
            outline_mode: self.outline_mode,
            caps: self.caps.clone(),
            points: control_points,
            parent: self.parent.clone(),
            hidden: self.hidden,
            locked: self.locked,
        })
    }
}

fn as2(array: ArrayD<f64>) -> Array2<f64> {
    // The shape was checked to have two axes.
    array.into_dimensionality::<Ix2>().unwrap_or_default()
}

fn as3(array: ArrayD<f64>) -> Array3<f64> {
    array
        .into_dimensionality::<Ix3>()
        .unwrap_or_else(|_| Array3::zeros((0, 2, 4)))
}

#[pymethods]
impl PyStroke {
    /// A new stroke with round caps, linear colours and exact envelopes.
    ///
    /// `points` and `radii` are (N, 2), `colors` is (N, 2, 4) with channels from 0 to 1 (RGBA,
    /// straight alpha), `outer` the optional outer colours, (N, 2, 4) with NaN rows where a
    /// side has none. Nothing is checked until the stroke is used in a scene.
    #[new]
    #[pyo3(signature = (id, points, radii, colors, degree = 3, parent = None, outer = None))]
    #[allow(clippy::too_many_arguments)] // the Python signature
    fn new(
        py: Python<'_>,
        id: String,
        points: &Bound<'_, PyAny>,
        radii: &Bound<'_, PyAny>,
        colors: &Bound<'_, PyAny>,
        degree: usize,
        parent: Option<String>,
        outer: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<PyStroke> {
        let points = array_argument(points, "points", false)?;
        let n: usize = points.bind(py).getattr("shape")?.get_item(0)?.extract()?;
        let outer = match outer {
            Some(outer) => array_argument(outer, "outer", true)?,
            None => Array3::from_elem((n, 2, 4), f64::NAN)
                .into_pyarray(py)
                .into_any()
                .unbind(),
        };
        Ok(PyStroke {
            id,
            degree,
            parent,
            hidden: false,
            locked: false,
            color_mode: ColorMode::default(),
            outline_mode: OutlineMode::default(),
            caps: Caps::default(),
            points,
            radii: array_argument(radii, "radii", false)?,
            colors: array_argument(colors, "colors", true)?,
            outer,
        })
    }

    /// The control points' positions, an (N, 2) float64 array in canvas pixels.
    #[getter]
    fn points(&self, py: Python<'_>) -> Py<PyAny> {
        self.points.clone_ref(py)
    }

    #[setter]
    fn set_points(&mut self, value: &Bound<'_, PyAny>) -> PyResult<()> {
        self.points = array_argument(value, "points", false)?;
        Ok(())
    }

    /// The two radii of each control point (side 1, side 2), an (N, 2) float64 array.
    #[getter]
    fn radii(&self, py: Python<'_>) -> Py<PyAny> {
        self.radii.clone_ref(py)
    }

    #[setter]
    fn set_radii(&mut self, value: &Bound<'_, PyAny>) -> PyResult<()> {
        self.radii = array_argument(value, "radii", false)?;
        Ok(())
    }

    /// The two inner colours of each control point, an (N, 2, 4) float64 array of RGBA
    /// channels from 0 to 1 (written back to 8 bits a channel, rounded).
    #[getter]
    fn colors(&self, py: Python<'_>) -> Py<PyAny> {
        self.colors.clone_ref(py)
    }

    #[setter]
    fn set_colors(&mut self, value: &Bound<'_, PyAny>) -> PyResult<()> {
        self.colors = array_argument(value, "colors", true)?;
        Ok(())
    }

    /// The two outer colours of each control point, (N, 2, 4) like `colors`, NaN where a side
    /// has no outer colour.
    #[getter]
    fn outer(&self, py: Python<'_>) -> Py<PyAny> {
        self.outer.clone_ref(py)
    }

    #[setter]
    fn set_outer(&mut self, value: &Bound<'_, PyAny>) -> PyResult<()> {
        self.outer = array_argument(value, "outer", true)?;
        Ok(())
    }

    /// How colours spread across the stroke: "linear" or "radial".
    #[getter]
    fn color_mode(&self) -> &'static str {
        mode_name(self.color_mode, &COLOR_MODES)
    }

    #[setter]
    fn set_color_mode(&mut self, value: &str) -> PyResult<()> {
        self.color_mode = parse_name(value, &COLOR_MODES, "color_mode")?;
        Ok(())
    }

    /// How the envelopes are computed: "exact" (envelope of the disks) or "offset".
    #[getter]
    fn outline_mode(&self) -> &'static str {
        mode_name(self.outline_mode, &OUTLINE_MODES)
    }

    #[setter]
    fn set_outline_mode(&mut self, value: &str) -> PyResult<()> {
        self.outline_mode = parse_name(value, &OUTLINE_MODES, "outline_mode")?;
        Ok(())
    }

    /// The caps as the scene format writes them: `{"start": {"shape": "round"}, "end": ...}`
    /// (a copy; caps are edited in the scene file).
    #[getter]
    fn caps<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let dict = PyDict::new(py);
        dict.set_item("start", cap_dict(py, &self.caps.start)?)?;
        dict.set_item("end", cap_dict(py, &self.caps.end)?)?;
        Ok(dict)
    }

    fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
        let n: usize = self.points.bind(py).len()?;
        Ok(format!(
            "Stroke(id={:?}, degree={}, {} control points)",
            self.id, self.degree, n
        ))
    }
}

/// A scene: a canvas and its strokes, in drawing order.
///
/// Read with `Scene.load(path)` or `Scene.from_json(text)`, which raise `SceneError` with
/// every problem found; written with `save` and `to_json`. Every use (writing, rendering,
/// measuring, deforming) checks the scene as the scene format requires, so an edit that breaks
/// it raises `SceneError` naming the place.
#[pyclass(module = "xbsc", name = "Scene")]
pub struct PyScene {
    canvas: Canvas,
    strokes: Py<PyList>,
    /// Kept as read (format version 2), written back, and played by `xbsc.animate`.
    animation: Option<xbsc::animation::Animation>,
}

impl PyScene {
    pub fn from_core(py: Python<'_>, scene: &xbsc::Scene) -> PyResult<PyScene> {
        let strokes: Vec<Py<PyStroke>> = scene
            .strokes
            .iter()
            .map(|stroke| Py::new(py, PyStroke::from_core(py, stroke)))
            .collect::<PyResult<_>>()?;
        Ok(PyScene {
            canvas: scene.canvas.clone(),
            strokes: PyList::new(py, strokes)?.unbind(),
            animation: scene.animation.clone(),
        })
    }

    /// The core's scene, validated. Shape errors raise `ValueError`, a list entry that is not
    /// a `Stroke` `TypeError`, everything else that is wrong `SceneError`.
    pub fn to_core(&self, py: Python<'_>) -> PyResult<xbsc::Scene> {
        let list = self.strokes.bind(py);
        let mut errors = Vec::new();
        let mut strokes = Vec::with_capacity(list.len());
        for (i, item) in list.iter().enumerate() {
            let path = format!("strokes[{i}]");
            let stroke = item.cast::<PyStroke>().map_err(|_| {
                PyTypeError::new_err(format!(
                    "scene.{path} must be an xbsc.Stroke, got {}",
                    type_name(&item)
                ))
            })?;
            strokes.push(stroke.borrow().to_core(py, &path, &mut errors)?);
        }
        let scene = xbsc::Scene {
            canvas: self.canvas.clone(),
            strokes,
            animation: self.animation.clone(),
        };
        if let Err(found) = scene.validate() {
            errors.extend(found.into_vec());
        }
        match SceneErrors::from_vec(errors) {
            None => Ok(scene),
            Some(errors) => Err(scene_error(py, errors.to_string(), &errors)),
        }
    }
}

fn type_name(value: &Bound<'_, PyAny>) -> String {
    value
        .get_type()
        .name()
        .map_or_else(|_| "an object".to_owned(), |n| n.to_string())
}

/// The text of a scene file; the error names the file as the command-line program does.
pub fn read_text(path: &Path) -> PyResult<String> {
    std::fs::read_to_string(path).map_err(|e| io_error("read", &path.display().to_string(), &e))
}

/// Writes `bytes` to `path` as the command-line program writes its outputs (`xbsc-cli`'s
/// `output.rs`): a symbolic link is followed (the file it points to is replaced, the link
/// stays); a FIFO, character device or socket is written directly; anything else is replaced
/// atomically through a temporary file with a random name, created exclusively in the same
/// folder (`tempfile`), flushed, then renamed over the target, so that no reader ever sees half
/// a file and no planted link is followed.
fn write_atomically(path: &Path, bytes: &[u8]) -> PyResult<()> {
    use std::os::unix::fs::FileTypeExt;
    let shown = path.display().to_string();
    let fail = |what: &str, e: std::io::Error| io_error("write", &format!("{shown}: {what}"), &e);
    let is_link = std::fs::symlink_metadata(path).is_ok_and(|m| m.file_type().is_symlink());
    let target = if is_link {
        std::fs::canonicalize(path).map_err(|e| fail("cannot resolve the link", e))?
    } else {
        path.to_path_buf()
    };
    if let Ok(metadata) = std::fs::metadata(&target) {
        let kind = metadata.file_type();
        if kind.is_dir() {
            return Err(PyValueError::new_err(format!(
                "cannot write {shown}: it is a directory; save takes a file name"
            )));
        }
        if kind.is_fifo() || kind.is_char_device() || kind.is_socket() {
            let mut stream = std::fs::OpenOptions::new()
                .write(true)
                .open(&target)
                .map_err(|e| fail("cannot open", e))?;
            return stream.write_all(bytes).map_err(|e| fail("writing", e));
        }
    }
    let directory = match target.parent() {
        Some(parent) if !parent.as_os_str().is_empty() => parent.to_path_buf(),
        _ => PathBuf::from("."),
    };
    if !directory.is_dir() {
        return Err(pyo3::exceptions::PyFileNotFoundError::new_err(format!(
            "cannot write {shown}: the folder {} does not exist",
            directory.display()
        )));
    }
    let mut file = tempfile::NamedTempFile::new_in(&directory)
        .map_err(|e| fail("cannot create a temporary file", e))?;
    file.write_all(bytes).map_err(|e| fail("writing", e))?;
    file.as_file().sync_all().map_err(|e| fail("flushing", e))?;
    // On failure the temporary file is removed when `PersistError` drops it.
    file.persist(&target)
        .map(drop)
        .map_err(|e| fail("renaming the temporary file", e.error))
}

#[pymethods]
impl PyScene {
    /// A new scene: a canvas of `width` x `height` pixels, its `background` as `#rrggbb` or
    /// `#rrggbbaa`, `diffusion` "strokes" or "canvas", and a list of strokes.
    #[new]
    #[pyo3(signature = (width, height, strokes = None, background = "#ffffff", diffusion = "strokes"))]
    fn new(
        py: Python<'_>,
        width: f64,
        height: f64,
        strokes: Option<&Bound<'_, PyAny>>,
        background: &str,
        diffusion: &str,
    ) -> PyResult<PyScene> {
        let list = match strokes {
            Some(strokes) => PyList::new(py, strokes.try_iter()?.collect::<PyResult<Vec<_>>>()?)?,
            None => PyList::empty(py),
        };
        Ok(PyScene {
            canvas: Canvas {
                width,
                height,
                background: parse_color(background)?,
                diffusion: parse_name(diffusion, &EXTENTS, "diffusion")?,
            },
            strokes: list.unbind(),
            animation: None,
        })
    }

    /// Reads and checks a scene file. Raises `SceneError` with every problem found, its text
    /// the one `xbsc validate` prints (`FILE: path: message`, one a line), or `OSError` when
    /// the file cannot be read.
    #[staticmethod]
    fn load(py: Python<'_>, path: PathBuf) -> PyResult<PyScene> {
        let text = read_text(&path)?;
        match xbsc::Scene::from_json_str(&text) {
            Ok(scene) => PyScene::from_core(py, &scene),
            Err(errors) => Err(scene_error(
                py,
                errors.in_file(&path.display().to_string()),
                &errors,
            )),
        }
    }

    /// Reads and checks a scene from its JSON text. Raises `SceneError` with every problem
    /// found (`path: message`, one a line).
    #[staticmethod]
    fn from_json(py: Python<'_>, text: &str) -> PyResult<PyScene> {
        match xbsc::Scene::from_json_str(text) {
            Ok(scene) => PyScene::from_core(py, &scene),
            Err(errors) => Err(scene_error(py, errors.to_string(), &errors)),
        }
    }

    /// The scene as the JSON text of a scene file (the format `xbsc` writes).
    fn to_json(&self, py: Python<'_>) -> PyResult<String> {
        Ok(self.to_core(py)?.to_json_string())
    }

    /// Writes the scene file at `path`, atomically (a temporary file, then a rename).
    fn save(&self, py: Python<'_>, path: PathBuf) -> PyResult<()> {
        let text = self.to_core(py)?.to_json_string();
        write_atomically(&path, text.as_bytes())
    }

    /// The strokes, a list of `Stroke` in drawing order; edit it in place.
    #[getter]
    fn strokes(&self, py: Python<'_>) -> Py<PyList> {
        self.strokes.clone_ref(py)
    }

    #[setter]
    fn set_strokes(&mut self, py: Python<'_>, value: &Bound<'_, PyAny>) -> PyResult<()> {
        let items = value.try_iter()?.collect::<PyResult<Vec<_>>>()?;
        self.strokes = PyList::new(py, items)?.unbind();
        Ok(())
    }

    /// The times of the frames of the scene's animation, seconds (`xbsc animate`'s frames:
    /// a looping animation of D s at F fps has D·F, at k / F; otherwise one more, the last at
    /// D); empty for a scene without an animation.
    #[getter]
    fn frame_times(&self) -> Vec<f64> {
        self.animation
            .as_ref()
            .map(|animation| xbsc::animation::Timeline::of(animation).times().collect())
            .unwrap_or_default()
    }

    /// The scene at `time` seconds: its animation's property tracks, then its deformation
    /// tracks, applied (`xbsc animate`'s frame at that time), as a scene without an animation.
    /// A scene without one is the same at every time. Raises `AnimationError` naming the time
    /// and the field when a track takes a value out of range there.
    fn at(&self, py: Python<'_>, time: f64) -> PyResult<PyScene> {
        let scene = self.to_core(py)?;
        let frame = py
            .detach(|| xbsc::animation::scene_at(&scene, time))
            .map_err(|e| crate::errors::animation_error(py, e.to_string()))?;
        PyScene::from_core(py, &frame.scene)
    }

    /// The stroke with this id, or None.
    fn stroke(&self, py: Python<'_>, id: &str) -> Option<Py<PyStroke>> {
        self.strokes.bind(py).iter().find_map(|item| {
            let stroke = item.cast::<PyStroke>().ok()?;
            (stroke.borrow().id == id).then(|| stroke.clone().unbind())
        })
    }

    /// The canvas width in pixels.
    #[getter]
    fn width(&self) -> f64 {
        self.canvas.width
    }

    #[setter]
    fn set_width(&mut self, value: f64) {
        self.canvas.width = value;
    }

    /// The canvas height in pixels.
    #[getter]
    fn height(&self) -> f64 {
        self.canvas.height
    }

    #[setter]
    fn set_height(&mut self, value: f64) {
        self.canvas.height = value;
    }

    /// The canvas background, `#rrggbb` (or `#rrggbbaa` when not opaque).
    #[getter]
    fn background(&self) -> String {
        self.canvas.background.to_hex()
    }

    #[setter]
    fn set_background(&mut self, value: &str) -> PyResult<()> {
        self.canvas.background = parse_color(value)?;
        Ok(())
    }

    /// Where a diffused render shows the diffused colours: "strokes" or "canvas".
    #[getter]
    fn diffusion(&self) -> &'static str {
        mode_name(self.canvas.diffusion, &EXTENTS)
    }

    #[setter]
    fn set_diffusion(&mut self, value: &str) -> PyResult<()> {
        self.canvas.diffusion = parse_name(value, &EXTENTS, "diffusion")?;
        Ok(())
    }

    fn __repr__(&self, py: Python<'_>) -> String {
        let animated = match &self.animation {
            Some(animation) => format!(
                ", animated {} s at {} fps",
                animation.duration, animation.fps
            ),
            None => String::new(),
        };
        format!(
            "Scene({}x{}, {} strokes{animated})",
            self.canvas.width,
            self.canvas.height,
            self.strokes.bind(py).len()
        )
    }
}

fn parse_color(text: &str) -> PyResult<Color> {
    Color::from_hex(text).ok_or_else(|| {
        PyValueError::new_err(format!(
            "a colour must be #rrggbb or #rrggbbaa (hex digits), got {text:?}"
        ))
    })
}

/// Checks a scene and returns its errors as `(path, message)` pairs, empty when it is valid.
///
/// `text_or_path` is a `Scene`, a path (`str` or `os.PathLike`), or the JSON text of a scene:
/// a `str` whose first character other than white space is `{` is read as text. A file that
/// cannot be read raises `OSError`.
#[pyfunction]
pub fn validate(
    py: Python<'_>,
    text_or_path: &Bound<'_, PyAny>,
) -> PyResult<Vec<(String, String)>> {
    let pairs = |errors: SceneErrors| -> Vec<(String, String)> {
        errors
            .into_vec()
            .into_iter()
            .map(|e| (e.path, e.message))
            .collect()
    };
    if let Ok(scene) = text_or_path.cast::<PyScene>() {
        return match scene.borrow().to_core(py) {
            Ok(_) => Ok(Vec::new()),
            Err(error) => match error.value(py).getattr("errors") {
                Ok(errors) if error.is_instance_of::<PyValueError>(py) => errors.extract(),
                _ => Err(error),
            },
        };
    }
    let given = match text_or_path.cast::<PyString>() {
        Ok(text) => Some(text.extract::<String>()?),
        Err(_) => None,
    };
    let text = match given {
        Some(text) if text.trim_start().starts_with('{') => text,
        _ => {
            let path: PathBuf = text_or_path.extract().map_err(|_| {
                PyTypeError::new_err(format!(
                    "validate takes a Scene, a path or the JSON text of a scene, got {}",
                    type_name(text_or_path)
                ))
            })?;
            read_text(&path)?
        }
    };
    Ok(match xbsc::Scene::from_json_str(&text) {
        Ok(_) => Vec::new(),
        Err(errors) => pairs(errors),
    })
}
