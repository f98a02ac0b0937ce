//! The Python package `xbsc`: the XBSC core with numpy arrays in and out.
//!
//! A thin layer: every computation is the core's (`xbsc`, `xbsc-render`, `xbsc-diffuse`), so
//! the numbers, pictures and error messages are those of the `xbsc` command-line program. The
//! long calls release the GIL. Built by maturin from the `pyproject.toml` at the repository
//! root; the Python side (exception classes, stubs) lives in `python/xbsc/`. See
//! `docs/PYTHON.md`.

mod animate;
mod arrays;
mod deform;
mod diffuse;
mod errors;
mod fit;
mod geometry;
mod render;
mod scene;

use pyo3::prelude::*;

/// The compiled part of the package; import `xbsc`, which re-exports it.
#[pymodule]
fn _xbsc(module: &Bound<'_, PyModule>) -> PyResult<()> {
    module.add_class::<scene::PyScene>()?;
    module.add_class::<scene::PyStroke>()?;
    module.add_function(wrap_pyfunction!(scene::validate, module)?)?;
    module.add_function(wrap_pyfunction!(geometry::geometry, module)?)?;
    module.add_function(wrap_pyfunction!(render::render, module)?)?;
    module.add_function(wrap_pyfunction!(render::render_diffusion_curves, module)?)?;
    module.add_function(wrap_pyfunction!(diffuse::diffuse, module)?)?;
    module.add_function(wrap_pyfunction!(deform::deform, module)?)?;
    module.add_function(wrap_pyfunction!(fit::fit, module)?)?;
    module.add_class::<animate::AnimationFrames>()?;
    module.add_function(wrap_pyfunction!(animate::animate, module)?)?;
    module.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
