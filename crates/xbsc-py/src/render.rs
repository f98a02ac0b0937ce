//! `xbsc.render`: the pictures of `xbsc render`, as (H, W, 4) uint8 arrays.

use crate::errors::render_error;
use crate::scene::PyScene;
use numpy::ndarray::Array3;
use numpy::{IntoPyArray, PyArray3};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use xbsc_render::{OutputSize, RenderMode, RenderOptions};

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
    let size = match (width, scale) {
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
    };
    let options = RenderOptions::DEFAULT.with_size(size);
    let scene = scene.to_core(py)?;
    let image = py
        .detach(|| xbsc_render::render_rgba(&scene, mode, &options))
        .map_err(|e| render_error(py, &e))?;
    let (width, height) = (image.width() as usize, image.height() as usize);
    let pixels = Array3::from_shape_vec((height, width, 4), image.into_pixels())
        .map_err(|e| PyValueError::new_err(format!("internal error: image size: {e}")))?;
    Ok(pixels.into_pyarray(py))
}
