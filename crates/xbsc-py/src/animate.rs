//! `xbsc.animate`: the frames of a scene's keyframed animation, as `xbsc animate` renders them.

use crate::errors::{animation_error, render_error};
use crate::render::{image_array, output_size};
use crate::scene::PyScene;
use numpy::PyArray3;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use xbsc::animation::{scene_at, Timeline};
use xbsc_render::{DiffusionSession, RenderMode, RenderOptions};

/// The frames of `xbsc.animate`: an iterator of `(time, image)`, one frame computed and
/// rendered at each step (the GIL released), the diffused frames warm-started from the
/// previous one as the CLI does.
#[pyclass(module = "xbsc", name = "AnimationFrames")]
pub struct AnimationFrames {
    scene: xbsc::Scene,
    times: Vec<f64>,
    next: usize,
    mode: RenderMode,
    options: RenderOptions,
    session: DiffusionSession,
}

#[pymethods]
impl AnimationFrames {
    fn __iter__(slf: PyRef<'_, Self>) -> PyRef<'_, Self> {
        slf
    }

    fn __next__<'py>(
        &mut self,
        py: Python<'py>,
    ) -> PyResult<Option<(f64, Bound<'py, PyArray3<u8>>)>> {
        let Some(&time) = self.times.get(self.next) else {
            return Ok(None);
        };
        self.next += 1;
        let (scene, mode, options) = (&self.scene, self.mode, &self.options);
        let session = &mut self.session;
        let image = py.detach(|| {
            let frame = scene_at(scene, time).map_err(|e| Err(e.to_string()))?;
            session
                .render_frame(&frame.scene, mode, options)
                .map_err(Ok)
        });
        match image {
            Ok(image) => Ok(Some((time, image_array(py, image)?))),
            Err(Ok(error)) => Err(render_error(py, &error)),
            Err(Err(message)) => Err(animation_error(py, message)),
        }
    }

    /// The frames not yet given.
    fn __len__(&self) -> usize {
        self.times.len() - self.next
    }
}

/// The frames of `scene`'s animation at `times` (seconds; default: every frame of the
/// animation, `Scene.frame_times`), as an iterator of `(time, image)`, each image the
/// (H, W, 4) uint8 pixels of `xbsc animate`'s PNG frame at that time: the same `mode`,
/// `width` and `scale` as `render` (default flat). Raises `ValueError` for a bad time or a
/// scene without an animation and no times, `SceneError` for a scene whose edits broke it,
/// and, while iterating, `AnimationError` for a frame that cannot be computed and
/// `RenderError` for one that cannot be rendered.
#[pyfunction]
#[pyo3(signature = (scene, times = None, mode = "flat", width = None, scale = None))]
pub fn animate(
    py: Python<'_>,
    scene: &PyScene,
    times: Option<Vec<f64>>,
    mode: &str,
    width: Option<i64>,
    scale: Option<f64>,
) -> PyResult<AnimationFrames> {
    let mode: RenderMode = mode.parse().map_err(|e| render_error(py, &e))?;
    let options = RenderOptions::DEFAULT.with_size(output_size(width, scale)?);
    options.check().map_err(|e| render_error(py, &e))?;
    let scene = scene.to_core(py)?;
    let times = match (times, &scene.animation) {
        (Some(times), _) => {
            if let Some((i, t)) = times.iter().enumerate().find(|(_, t)| !t.is_finite()) {
                return Err(PyValueError::new_err(format!(
                    "times[{i}] must be a finite number of seconds, got {t}"
                )));
            }
            times
        }
        (None, Some(animation)) => Timeline::of(animation).times().collect(),
        (None, None) => {
            return Err(PyValueError::new_err(
                "the scene has no animation: give times=[...] (every frame is then the scene itself), or load a scene with one (docs/FORMAT.md, \"Animation\")",
            ))
        }
    };
    Ok(AnimationFrames {
        scene,
        times,
        next: 0,
        mode,
        options,
        session: DiffusionSession::new(),
    })
}
