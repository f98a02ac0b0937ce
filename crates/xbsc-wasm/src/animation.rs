//! Keyframed animation for the editor's timeline: the scene at a time, the frame times of a
//! sequence, and GIF and APNG export of rendered frames, all the CLI's own code (`xbsc animate`).

use wasm_bindgen::prelude::*;
use xbsc::animation::Timeline;
use xbsc_render::sequence::{encode_sequence, SequenceFormat, SequenceTiming};
use xbsc_render::Image;

use crate::parse;

/// The scene at `time` seconds (its property tracks, then its deformation tracks, applied;
/// `xbsc animate`'s frame at that time), as scene JSON without the animation. A scene without
/// an animation is the same at every time. Throws `at T s: path: message` when a track takes
/// a value out of range at that time, and the scene's errors when it is not valid.
#[wasm_bindgen(js_name = sceneAt)]
pub fn scene_at(scene_json: &str, time: f64) -> Result<String, JsError> {
    let scene = parse(scene_json)?;
    xbsc::animation::scene_at(&scene, time)
        .map(|frame| frame.scene.to_json_string())
        .map_err(|e| JsError::new(&e.to_string()))
}

/// The times of the frames `xbsc animate --from --to --fps` plays (`undefined`: the start, the
/// end, the animation's fps): a looping animation leaves out its end. Throws for a scene
/// without an animation, and for a time or fps out of range, naming it.
#[wasm_bindgen(js_name = frameTimes)]
pub fn frame_times(
    scene_json: &str,
    from: Option<f64>,
    to: Option<f64>,
    fps: Option<f64>,
) -> Result<Vec<f64>, JsError> {
    let scene = parse(scene_json)?;
    let animation = scene
        .animation
        .as_ref()
        .ok_or_else(|| JsError::new("the scene has no animation"))?;
    let timeline = Timeline::between(animation, from, to, fps).map_err(|e| JsError::new(&e))?;
    Ok(timeline.times().collect())
}

/// Rendered frames as an animated image: `format` `"gif"` (a palette a frame, at most 50 fps)
/// or `"apng"`; `pixels` the frames' RGBA8 pixels one after the other (what `render` returns
/// for each), `width × height × 4` bytes a frame; played at `fps`, looping forever or once.
/// The bytes of the file, as `xbsc animate -o OUT.gif|OUT.apng` writes it.
#[wasm_bindgen(js_name = encodeAnimation)]
pub fn encode_animation(
    format: &str,
    pixels: &[u8],
    width: u32,
    height: u32,
    fps: f64,
    looping: bool,
) -> Result<Vec<u8>, JsError> {
    encode(format, pixels, width, height, fps, looping).map_err(|e| JsError::new(&e))
}

fn encode(
    format: &str,
    pixels: &[u8],
    width: u32,
    height: u32,
    fps: f64,
    looping: bool,
) -> Result<Vec<u8>, String> {
    let format = match format {
        "gif" => SequenceFormat::Gif,
        "apng" | "png" => SequenceFormat::Apng,
        other => return Err(format!("format must be \"gif\" or \"apng\", not {other:?}")),
    };
    xbsc_render::image::check_size(width, height).map_err(|e| e.to_string())?;
    let frame_bytes = width as usize * height as usize * 4;
    if pixels.is_empty() || !pixels.len().is_multiple_of(frame_bytes) {
        return Err(format!(
            "{} bytes of pixels are not a whole number of {width}x{height} RGBA frames ({frame_bytes} bytes each)",
            pixels.len()
        ));
    }
    let frames = pixels
        .chunks_exact(frame_bytes)
        .map(|chunk| Image::from_rgba(width, height, chunk.to_vec()))
        .collect::<Result<Vec<_>, _>>()
        .map_err(|e| e.to_string())?;
    encode_sequence(format, &frames, SequenceTiming { fps, looping }).map_err(|e| e.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    const BOUNCE: &str = include_str!("../../../examples/vase-bounce.json");

    #[test]
    fn the_scene_at_a_time_is_the_cores() {
        let core = xbsc::Scene::from_json_str(BOUNCE).unwrap();
        let expected = xbsc::animation::scene_at(&core, 0.5).unwrap().scene;
        let json = scene_at(BOUNCE, 0.5).ok().unwrap();
        assert_eq!(xbsc::Scene::from_json_str(&json).unwrap(), expected);
        let times = frame_times(BOUNCE, None, None, None).ok().unwrap();
        assert_eq!(times.len(), 24);
        assert_eq!(times[3], 3.0 / 24.0);
        let part = frame_times(BOUNCE, Some(0.5), Some(1.0), Some(12.0))
            .ok()
            .unwrap();
        // From 0.5 s to the end at 12 fps; the end of the loop is its first frame again.
        let expected: Vec<f64> = (0..6).map(|k| 0.5 + k as f64 / 12.0).collect();
        assert_eq!(part, expected);
    }

    #[test]
    fn frames_encode_as_gif_and_apng() {
        let frame = |v: u8| {
            Image::filled(4, 3, [v, 100, 200, 255])
                .unwrap()
                .into_pixels()
        };
        let pixels: Vec<u8> = [10, 90, 170].into_iter().flat_map(frame).collect();
        let gif = encode("gif", &pixels, 4, 3, 10.0, true).unwrap();
        assert!(gif.starts_with(b"GIF89a"));
        let apng = encode("apng", &pixels, 4, 3, 10.0, false).unwrap();
        assert!(apng.starts_with(b"\x89PNG"));
        // The animation control chunk: 3 frames, played once.
        let actl = apng.windows(4).position(|w| w == b"acTL").unwrap();
        assert_eq!(&apng[actl + 4..actl + 12], &[0, 0, 0, 3, 0, 0, 0, 1]);
        assert!(encode("gif", &pixels[1..], 4, 3, 10.0, true)
            .unwrap_err()
            .contains("not a whole number of 4x3 RGBA frames"));
        assert!(encode("webm", &pixels, 4, 3, 10.0, true).is_err());
        assert!(encode("gif", &pixels, 4, 3, 60.0, true)
            .unwrap_err()
            .contains("at most 50 fps"));
    }
}
