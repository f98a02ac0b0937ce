//! The package's exceptions. The classes are defined in Python (`xbsc/_errors.py`, so that
//! `SceneError` can subclass both `XbscError` and `ValueError`); this module raises them with
//! the core's messages, the same text the command-line program prints.

use pyo3::exceptions::{PyFileNotFoundError, PyOSError, PyPermissionError};
use pyo3::prelude::*;
use pyo3::types::PyList;

/// An exception of class `name` from `xbsc._errors`, built with `args`.
fn raise<'py, A>(py: Python<'py>, name: &str, args: A) -> PyErr
where
    A: pyo3::call::PyCallArgs<'py>,
{
    let built = py
        .import("xbsc._errors")
        .and_then(|module| module.getattr(name))
        .and_then(|class| class.call1(args));
    match built {
        Ok(exception) => PyErr::from_value(exception),
        Err(error) => error,
    }
}

/// `xbsc.SceneError(text, errors)`: `errors` the `(path, message)` pairs, `text` the message.
pub fn scene_error(py: Python<'_>, text: String, errors: &xbsc::SceneErrors) -> PyErr {
    let pairs: Vec<(String, String)> = errors
        .errors()
        .iter()
        .map(|e| (e.path.clone(), e.message.clone()))
        .collect();
    match PyList::new(py, pairs) {
        Ok(list) => raise(py, "SceneError", (text, list)),
        Err(error) => error,
    }
}

/// `xbsc.RenderError` with the renderer's message.
pub fn render_error(py: Python<'_>, error: &xbsc_render::RenderError) -> PyErr {
    raise(py, "RenderError", (error.to_string(),))
}

/// `xbsc.DiffuseError` with this message.
pub fn diffuse_error(py: Python<'_>, message: String) -> PyErr {
    raise(py, "DiffuseError", (message,))
}

/// `xbsc.DeformError` with this message.
pub fn deform_error(py: Python<'_>, message: String) -> PyErr {
    raise(py, "DeformError", (message,))
}

/// `xbsc.AnimationError` with this message.
pub fn animation_error(py: Python<'_>, message: String) -> PyErr {
    raise(py, "AnimationError", (message,))
}

/// `xbsc.FitError` with this message.
pub fn fit_error(py: Python<'_>, message: String) -> PyErr {
    raise(py, "FitError", (message,))
}

/// The `OSError` subclass Python would raise for `error` (`FileNotFoundError`, ...), with the
/// command-line program's text: `cannot read FILE: REASON`.
pub fn io_error(verb: &str, path: &str, error: &std::io::Error) -> PyErr {
    let text = format!("cannot {verb} {path}: {error}");
    match error.kind() {
        std::io::ErrorKind::NotFound => PyFileNotFoundError::new_err(text),
        std::io::ErrorKind::PermissionDenied => PyPermissionError::new_err(text),
        _ => PyOSError::new_err(text),
    }
}
