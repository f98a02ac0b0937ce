//! `xbsc.render`: the pictures of `xbsc render`, as (H, W, 4) uint8 arrays.

use crate::errors::render_error;
use crate::scene::{read_text, PyScene};
use numpy::ndarray::Array3;
use numpy::{IntoPyArray, PyArray3};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyString;
use std::path::PathBuf;
use xbsc_render::{orzan, Image, OutputSize, RenderError, RenderMode, RenderOptions, Viewport};

/// `width` or `scale` (at most one) as the renderer's output size.
pub(crate) fn output_size(width: Option<i64>, scale: Option<f64>) -> PyResult<OutputSize> {
    Ok(match (width, scale) {
        (Some(_), Some(_)) => {
            return Err(PyValueError::new_err(
                "give width or scale, not both (the height follows the canvas's aspect ratio)",
            ))
        }
        (Some(width), None) => OutputSize::Width(u32::try_from(width).map_err(|_| {
            PyValueError::new_err(format!(
                "width must be a whole number of pixels from 1 to {}, got {width}",
                u32::MAX
            ))
        })?),
        (None, Some(scale)) => OutputSize::Scale(scale),
        (None, None) => OutputSize::Scale(1.0),
    })
}

/// An image as an (H, W, 4) uint8 array.
pub(crate) fn image_array(py: Python<'_>, image: Image) -> PyResult<Bound<'_, PyArray3<u8>>> {
    let (width, height) = (image.width() as usize, image.height() as usize);
    let pixels = Array3::from_shape_vec((height, width, 4), image.into_pixels())
        .map_err(|e| PyValueError::new_err(format!("internal error: image size: {e}")))?;
    Ok(pixels.into_pyarray(py))
}

/// Renders `scene` to an (H, W, 4) uint8 array of RGBA pixels (straight alpha, top row first),
/// the pixels of the PNG that `xbsc render` writes for the same options.
///
/// `mode` is "outline" (the construction view), "flat" or "diffuse". The size is the canvas's
/// times `scale` (default 1), or `width` pixels wide with the canvas's aspect ratio; give one
/// of the two at most. Raises `RenderError` with the renderer's message (a size too large, a
/// stroke whose geometry fails, ...). The GIL is released while rendering.
#[pyfunction]
#[pyo3(signature = (scene, mode = "diffuse", width = None, scale = None))]
pub fn render<'py>(
    py: Python<'py>,
    scene: &PyScene,
    mode: &str,
    width: Option<i64>,
    scale: Option<f64>,
) -> PyResult<Bound<'py, PyArray3<u8>>> {
    let mode: RenderMode = mode.parse().map_err(|e| render_error(py, &e))?;
    let options = RenderOptions::DEFAULT.with_size(output_size(width, scale)?);
    let scene = scene.to_core(py)?;
    let image = py
        .detach(|| xbsc_render::render_rgba(&scene, mode, &options))
        .map_err(|e| render_error(py, &e))?;
    image_array(py, image)
}

/// Renders a diffusion-curve XML file (Orzan et al. 2008) with the same solver, as
/// `xbsc render FILE.xml` does: an opaque (H, W, 4) uint8 array, the pixels of its PNG.
///
/// `xml_or_path` is the file's path (`str` or `os.PathLike`) or its text (a `str` whose first
/// character other than white space is `<`). The size is the file's image size times `scale`
/// (default 1), or `width` pixels wide. Raises `RenderError` with the CLI's message, `OSError`
/// when the file cannot be read. The GIL is released while rendering.
#[pyfunction]
#[pyo3(signature = (xml_or_path, width = None, scale = None))]
pub fn render_diffusion_curves<'py>(
    py: Python<'py>,
    xml_or_path: &Bound<'py, PyAny>,
    width: Option<i64>,
    scale: Option<f64>,
) -> PyResult<Bound<'py, PyArray3<u8>>> {
    let size = output_size(width, scale)?;
    let given = match xml_or_path.cast::<PyString>() {
        Ok(text) => Some(text.extract::<String>()?),
        Err(_) => None,
    };
    let xml = match given {
        Some(text) if text.trim_start().starts_with('<') => text,
        _ => {
            let path: PathBuf = xml_or_path.extract().map_err(|_| {
                PyTypeError::new_err(
                    "render_diffusion_curves takes a path or the XML text of a diffusion-curve file",
                )
            })?;
            read_text(&path)?
        }
    };
    let solve = RenderOptions::DEFAULT.solve;
    let image = py
        .detach(|| -> Result<Image, RenderError> {
            let curves = orzan::parse(&xml)?;
            // Checks the size before anything is allocated.
            let viewport = Viewport::new(curves.image_width, curves.image_height, size)?;
            Ok(curves.render(viewport.width, &solve)?.0)
        })
        .map_err(|e| render_error(py, &e))?;
    image_array(py, image)
}
