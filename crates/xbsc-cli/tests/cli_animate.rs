//! `xbsc animate` on keyframed scenes, run as a user would: PNG frames (and their scenes), APNG,
//! GIF and SVG decoded and compared with `xbsc render` of the scene at the same time; bad
//! requests refused before anything is written.

mod common;

use common::{fresh_directory, stderr, stdout, xbsc};
use serde_json::Value;
use std::path::{Path, PathBuf};
use xbsc_render::Image;

const BOUNCE: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../examples/vase-bounce.json"
);
const VASE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/vase.json");

struct Scratch(PathBuf);

impl Scratch {
    fn new(test: &str) -> Scratch {
        Scratch(fresh_directory("animate", test))
    }

    fn path(&self, name: &str) -> String {
        self.0.join(name).to_str().unwrap().to_owned()
    }

    fn names(&self) -> Vec<String> {
        let mut names: Vec<String> = std::fs::read_dir(&self.0)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        names
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

fn succeeds(args: &[&str]) -> String {
    let run = xbsc(args);
    assert!(run.status.success(), "{args:?}: {}", stderr(&run));
    stdout(&run)
}

fn refused(args: &[&str], fragment: &str) -> String {
    let run = xbsc(args);
    assert_eq!(
        run.status.code(),
        Some(1),
        "{args:?} succeeded: {}",
        stdout(&run)
    );
    let message = stderr(&run);
    assert!(message.starts_with("xbsc animate: "), "{message}");
    assert!(
        message.contains(fragment),
        "expected {fragment:?} in {message}"
    );
    message
}

/// The mean absolute difference of two images' channels, and the fraction of channels that
/// differ by more than 16 levels.
fn difference(a: &Image, b: &Image) -> (f64, f64) {
    assert_eq!((a.width(), a.height()), (b.width(), b.height()));
    let mut far = 0usize;
    let mut sum = 0u64;
    for (x, y) in a.pixels().iter().zip(b.pixels()) {
        let d = x.abs_diff(*y);
        far += usize::from(d > 16);
        sum += u64::from(d);
    }
    let n = a.pixels().len() as f64;
    (sum as f64 / n, far as f64 / n)
}

/// `xbsc render` of the scene file `scene` at `width`, flat.
fn render(scratch: &Scratch, scene: &str, width: &str) -> Image {
    let out = scratch.path("render.png");
    succeeds(&[
        "render", scene, "-o", &out, "--mode", "flat", "--width", width,
    ]);
    Image::decode_png(&std::fs::read(&out).unwrap()).unwrap()
}

#[test]
fn a_folder_holds_every_frame_and_its_scene_and_a_frame_alone_is_the_same() {
    let scratch = Scratch::new("folder");
    let folder = scratch.path("frames");
    let printed = succeeds(&[
        "animate", BOUNCE, "-o", &folder, "--width", "140", "--scenes", "--stats",
    ]);
    let lines: Vec<Value> = printed
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(lines.len(), 24, "1 s at 24 fps, looping");
    for (k, line) in lines.iter().enumerate() {
        assert_eq!(line["frame"], k);
        assert_eq!(line["time"].as_f64().unwrap(), k as f64 / 24.0);
        assert!(line["ms"].as_f64().unwrap() > 0.0);
        assert!(line["relative_error"].as_f64().unwrap() <= 1e-9, "{line}");
        assert_eq!(line["factors"].as_array().unwrap().len(), 2);
    }
    // Half way the vase is squashed on the ground: 0.72 at 0.5 s.
    assert!((lines[12]["factors"][0].as_f64().unwrap() - 0.72).abs() < 1e-12);
    let frame = |k: usize, ext: &str| Path::new(&folder).join(format!("frame-{k:04}.{ext}"));
    for k in 0..24 {
        let scene = std::fs::read_to_string(frame(k, "json")).unwrap();
        let parsed = xbsc::Scene::from_json_str(&scene).unwrap();
        assert!(parsed.animation.is_none());
        assert!(scene.contains("\"version\": 2"));
    }
    // The PNG of frame 12 is `xbsc render` of its scene.
    let rendered = render(&scratch, frame(12, "json").to_str().unwrap(), "140");
    let png = Image::decode_png(&std::fs::read(frame(12, "png")).unwrap()).unwrap();
    assert_eq!(png, rendered);
    // Frame 17 alone (from its time to its time) is frame 17 of the sequence.
    let alone = scratch.path("alone");
    let t = format!("{}", 17.0 / 24.0);
    succeeds(&[
        "animate", BOUNCE, "-o", &alone, "--width", "140", "--from", &t, "--to", &t,
    ]);
    assert_eq!(
        std::fs::read(Path::new(&alone).join("frame-0000.png")).unwrap(),
        std::fs::read(frame(17, "png")).unwrap()
    );
    assert!(!Path::new(&alone).join("frame-0001.png").exists());
}

#[test]
fn an_apng_has_every_frame_at_the_animation_fps_and_each_is_the_render_at_its_time() {
    let scratch = Scratch::new("apng");
    let out = scratch.path("bounce.apng");
    let scenes = scratch.path("scenes");
    succeeds(&["animate", BOUNCE, "-o", &out, "--width", "120"]);
    succeeds(&[
        "animate", BOUNCE, "-o", &scenes, "--width", "120", "--scenes",
    ]);
    let bytes = std::fs::read(&out).unwrap();
    let decoder = png::Decoder::new(std::io::Cursor::new(&bytes));
    let mut reader = decoder.read_info().unwrap();
    let control = reader.info().animation_control.unwrap();
    assert_eq!(control.num_frames, 24);
    assert_eq!(control.num_plays, 0, "loops forever");
    assert_eq!((reader.info().width, reader.info().height), (120, 120));
    let mut buffer = vec![0; reader.output_buffer_size().unwrap()];
    for k in 0..24 {
        reader.next_frame(&mut buffer).unwrap();
        let fc = reader.info().frame_control.unwrap();
        assert_eq!((fc.delay_num, fc.delay_den), (1, 24), "frame {k}");
        assert_eq!((fc.width, fc.height), (120, 120));
        if k == 5 || k == 12 {
            let frame = Image::from_rgba(120, 120, buffer.clone()).unwrap();
            let scene = Path::new(&scenes).join(format!("frame-{k:04}.json"));
            assert_eq!(
                frame,
                render(&scratch, scene.to_str().unwrap(), "120"),
                "frame {k}"
            );
        }
    }
    // A --to before the end plays once, ending on that frame.
    let once = scratch.path("once.png");
    succeeds(&[
        "animate", BOUNCE, "-o", &once, "--width", "60", "--to", "0.5", "--fps", "12",
    ]);
    let bytes = std::fs::read(&once).unwrap();
    let reader = png::Decoder::new(std::io::Cursor::new(&bytes))
        .read_info()
        .unwrap();
    let control = reader.info().animation_control.unwrap();
    assert_eq!((control.num_frames, control.num_plays), (7, 1));
}

#[test]
fn a_gif_has_every_frame_with_centisecond_delays_close_to_the_png_frames() {
    let scratch = Scratch::new("gif");
    let out = scratch.path("bounce.gif");
    let frames = scratch.path("frames");
    succeeds(&[
        "animate", BOUNCE, "-o", &out, "--width", "150", "--mode", "diffuse",
    ]);
    succeeds(&[
        "animate", BOUNCE, "-o", &frames, "--width", "150", "--mode", "diffuse",
    ]);
    let bytes = std::fs::read(&out).unwrap();
    let mut options = gif::DecodeOptions::new();
    options.set_color_output(gif::ColorOutput::RGBA);
    let mut decoder = options.read_info(std::io::Cursor::new(&bytes)).unwrap();
    assert_eq!((decoder.width(), decoder.height()), (150, 150));
    assert_eq!(decoder.repeat(), gif::Repeat::Infinite);
    let mut delays = Vec::new();
    let mut k = 0;
    while let Some(frame) = decoder.read_next_frame().unwrap() {
        delays.push(frame.delay);
        assert_eq!((frame.width, frame.height), (150, 150));
        let gif_frame = Image::from_rgba(150, 150, frame.buffer.to_vec()).unwrap();
        let png = Path::new(&frames).join(format!("frame-{k:04}.png"));
        let png = Image::decode_png(&std::fs::read(png).unwrap()).unwrap();
        let (mean, far) = difference(&gif_frame, &png);
        // 256 colours a frame from NeuQuant: within a level on average, and hardly a channel
        // (an antialiased edge's rare mix) more than 16 levels off.
        assert!(
            mean < 1.0 && far < 1e-3,
            "frame {k}: mean {mean}, {far} beyond 16 levels"
        );
        k += 1;
    }
    assert_eq!(k, 24);
    // 1 s in whole centiseconds: 4 or 5 each, 100 in all.
    assert!(delays.iter().all(|&d| d == 4 || d == 5), "{delays:?}");
    assert_eq!(delays.iter().map(|&d| u32::from(d)).sum::<u32>(), 100);
}

#[test]
fn an_svg_animates_each_outline_and_keeps_the_animated_scene() {
    let scratch = Scratch::new("svg");
    let out = scratch.path("bounce.svg");
    succeeds(&["animate", BOUNCE, "-o", &out]);
    let svg = std::fs::read_to_string(&out).unwrap();
    let animates = svg
        .matches(r#"<animate attributeName="d" dur="1s" calcMode="discrete""#)
        .count();
    // The ground stands still: one animated path for each of the other 6 strokes.
    assert_eq!(animates, 6);
    assert_eq!(svg.matches("<linearGradient id=\"flat-").count(), 7);
    assert!(
        svg.contains(r#"<animate attributeName="y1" dur="1s""#),
        "the gradients move too"
    );
    assert!(
        !svg.contains(r#"attributeName="fill""#),
        "Chromium cannot animate fill between gradients"
    );
    let first = svg.split(r#"attributeName="d""#).nth(1).unwrap();
    let values = first
        .split("values=\"")
        .nth(1)
        .unwrap()
        .split('"')
        .next()
        .unwrap();
    assert_eq!(values.split(';').count(), 24);
    let scene = xbsc_render::scene_from_svg(&svg).unwrap();
    let original = xbsc::Scene::from_json_str(&std::fs::read_to_string(BOUNCE).unwrap()).unwrap();
    assert_eq!(scene, original);
}

#[test]
fn validate_summarises_the_animation() {
    let line = succeeds(&["validate", BOUNCE]);
    assert!(
        line.trim_end()
            .ends_with("canvas 700x700; animated: 1 s, 24 frames at 24 fps, looping, 12 tracks"),
        "{line}"
    );
    assert!(!succeeds(&["validate", VASE]).contains("animated"));
}

#[test]
fn bad_requests_are_refused_before_anything_is_written() {
    let scratch = Scratch::new("errors");
    let folder = scratch.path("frames");
    refused(
        &[
            "animate", BOUNCE, "-o", &folder, "--width", "4000", "--fps", "240",
        ],
        "240 frames of 4000x4000 pixels are 3840000000 pixels, more than the 1073741824 (2^30)",
    );
    refused(
        &["animate", BOUNCE, "-o", &scratch.path("a.mp4")],
        "not .mp4",
    );
    refused(
        &["animate", BOUNCE, "-o", &scratch.path("a.gif"), "--scenes"],
        "--scenes",
    );
    refused(
        &[
            "animate",
            BOUNCE,
            "-o",
            &scratch.path("a.svg"),
            "--mode",
            "flat",
        ],
        "--mode does not apply to an SVG animation",
    );
    refused(
        &[
            "animate",
            BOUNCE,
            "-o",
            &scratch.path("a.gif"),
            "--fps",
            "60",
        ],
        "a GIF plays at most 50 fps",
    );
    refused(
        &["animate", BOUNCE, "-o", &folder, "--from", "-1"],
        "--from: the start time",
    );
    refused(
        &["animate", BOUNCE, "-o", &folder, "--to", "3"],
        "--to: the end time must be from 0",
    );
    refused(
        &["animate", BOUNCE, "-o", &folder, "--all"],
        "--all belongs to --squash-to",
    );
    refused(
        &[
            "animate",
            BOUNCE,
            "-o",
            &folder,
            "--squash-to",
            "0.5",
            "--all",
        ],
        "has an animation of its own",
    );
    refused(&["animate", VASE, "-o", &folder], "has no animation");
    refused(
        &["animate", VASE, "-o", &folder, "--squash-to", "0.5"],
        "--stroke ID (repeatable) or --all",
    );
    refused(
        &[
            "animate",
            VASE,
            "-o",
            &folder,
            "--squash-to",
            "0.5",
            "--stroke",
            "jug",
        ],
        "no stroke has the id \"jug\"",
    );
    refused(
        &[
            "animate",
            VASE,
            "-o",
            &folder,
            "--squash-to",
            "0.001",
            "--all",
        ],
        "a squash/stretch factor must be a number above 0 and at most 100",
    );
    refused(&["animate", BOUNCE, "-o", "-"], "not - (stdout)");
    // An overshoot that takes a radius out of range at some frame stops the run before the
    // first frame is written.
    let mut document: Value =
        serde_json::from_str(&std::fs::read_to_string(BOUNCE).unwrap()).unwrap();
    document["animation"]["tracks"]
        .as_array_mut()
        .unwrap()
        .push(serde_json::json!({ "stroke": "ground", "point": 0, "property": "r1",
            "keys": [{ "time": 0, "value": 0, "easing": [0.5, -3, 0.7, 1] }, { "time": 1, "value": 4 }] }));
    let bad = scratch.path("overshoot.json");
    std::fs::write(&bad, document.to_string()).unwrap();
    let message = refused(&["animate", &bad, "-o", &folder], "frame 1 at 0.041");
    assert!(
        message.contains("strokes[0].points[0].r[0]: the property tracks take it out of range"),
        "{message}"
    );
    assert_eq!(scratch.names(), ["overshoot.json"], "nothing written");
}
