//! Keyframed animation for the editor's timeline: the scene at a time (the core's
//! `xbsc::animation::scene_at`, the same function `xbsc animate` renders) and the times of the
//! frames a sequence has, and the export of the whole animation as a GIF or an APNG.

use wasm_bindgen::prelude::*;
use xbsc::animation::{scene_at, Timeline};
use xbsc_render::sequence::{SequenceEncoder, SequenceFormat, SequenceTiming, MAX_SEQUENCE_PIXELS};
use xbsc_render::{DiffusionSession, RenderMode, RenderOptions, Viewport};

use crate::parse;
use crate::render::render_error;

/// The scene at `time` seconds, without its animation (scene file JSON): property tracks
/// applied, then deformation tracks with the area kept. A scene without an animation comes back
/// as it is. Throws with the core's message, which names the time and the field.
#[wasm_bindgen(js_name = sceneAt)]
pub fn scene_at_time(scene_json: &str, time: f64) -> Result<String, JsError> {
    let scene = parse(scene_json)?;
    let frame = scene_at(&scene, time).map_err(|e| JsError::new(&e.to_string()))?;
    Ok(frame.scene.to_json_compact())
}

/// The squash-and-stretch factor of each deformation track at `time`, in the order of those
/// tracks in the file (what the editor's squash slider shows for a keyed selection).
#[wasm_bindgen(js_name = factorsAt)]
pub fn factors_at(scene_json: &str, time: f64) -> Result<Vec<f64>, JsError> {
    let scene = parse(scene_json)?;
    let frame = scene_at(&scene, time).map_err(|e| JsError::new(&e.to_string()))?;
    Ok(frame.factors)
}

/// The times of the scene's frames, in seconds (`docs/FORMAT.md`, "Frames"): `duration · fps`
/// of them for a loop, one more otherwise. Empty for a scene without an animation.
#[wasm_bindgen(js_name = frameTimes)]
pub fn frame_times(scene_json: &str) -> Result<Vec<f64>, JsError> {
    let scene = parse(scene_json)?;
    Ok(match &scene.animation {
        Some(animation) => Timeline::of(animation).times().collect(),
        None => Vec::new(),
    })
}

/// Every frame of the scene's animation rendered in `mode` (`"outline"`, `"flat"` or
/// `"diffuse"`) at one pixel per canvas pixel, encoded as `format` (`"gif"` or `"apng"`): the
/// frames, encoders and limits of `xbsc animate`. The diffused frames warm-start each solve
/// from the previous frame's picture. Throws, before rendering anything, for a scene without an
/// animation, a frame the core cannot compute, or a sequence over
/// [`MAX_SEQUENCE_PIXELS`] pixels.
#[wasm_bindgen(js_name = exportAnimation)]
pub fn export_animation(scene_json: &str, format: &str, mode: &str) -> Result<Vec<u8>, JsError> {
    let scene = parse(scene_json)?;
    let format = match format {
        "gif" => SequenceFormat::Gif,
        "apng" => SequenceFormat::Apng,
        other => {
            return Err(JsError::new(&format!(
                "unknown animated image format \"{other}\"; expected gif or apng"
            )))
        }
    };
    let mode = mode.parse::<RenderMode>().map_err(render_error)?;
    let animation = scene
        .animation
        .as_ref()
        .ok_or_else(|| JsError::new("the scene has no animation: add a key first"))?;
    let timeline = Timeline::of(animation);
    let options = RenderOptions::DEFAULT;
    let viewport = Viewport::new(scene.canvas.width, scene.canvas.height, options.size)
        .map_err(render_error)?;
    let total = u64::from(viewport.width) * u64::from(viewport.height) * timeline.count as u64;
    if total > MAX_SEQUENCE_PIXELS {
        return Err(JsError::new(&format!(
            "{} frames of {}x{} pixels are {total} pixels, more than the {MAX_SEQUENCE_PIXELS} (2^30) an animated image may have: use fewer frames or a smaller canvas",
            timeline.count, viewport.width, viewport.height
        )));
    }
    // Every frame's scene first, so that a frame the core refuses stops the export at once.
    let frames = timeline
        .times()
        .enumerate()
        .map(|(k, t)| {
            scene_at(&scene, t)
                .map(|frame| frame.scene)
                .map_err(|e| JsError::new(&format!("frame {k} {e}")))
        })
        .collect::<Result<Vec<_>, _>>()?;
    let timing = SequenceTiming {
        fps: timeline.fps,
        looping: animation.looping,
    };
    let count = u32::try_from(frames.len())
        .map_err(|_| JsError::new(&format!("{} frames are too many", frames.len())))?;
    let mut bytes = Vec::new();
    let mut encoder = SequenceEncoder::new(
        &mut bytes,
        format,
        viewport.width,
        viewport.height,
        count,
        timing,
    )
    .map_err(render_error)?;
    let mut session = DiffusionSession::new();
    for (k, frame) in frames.iter().enumerate() {
        let image = session
            .render_frame(frame, mode, &options)
            .map_err(|e| JsError::new(&format!("frame {k}: {e}")))?;
        encoder.push(&image).map_err(render_error)?;
    }
    encoder.finish().map_err(render_error)?;
    Ok(bytes)
}
