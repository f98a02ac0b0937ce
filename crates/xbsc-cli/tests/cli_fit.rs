//! `xbsc fit` run as a user would: samples in, a valid scene out, stats printed, bad samples
//! and options refused with exit 1 and the place named.

mod common;

use common::{fresh_directory, stderr, stdout, xbsc};
use serde_json::{json, Value};
use std::path::PathBuf;

const EYE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/eye.json");

struct Scratch(PathBuf);

impl Scratch {
    fn new(test: &str) -> Scratch {
        Scratch(fresh_directory("fit", test))
    }

    fn path(&self, name: &str) -> String {
        self.0.join(name).to_str().unwrap().to_owned()
    }

    fn write(&self, name: &str, value: &Value) -> String {
        let path = self.path(name);
        std::fs::write(&path, value.to_string()).unwrap();
        path
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// A pen stroke: a half sine wave, pressure rising then falling, tilted to one side.
fn pen_samples(count: usize) -> Value {
    let samples: Vec<Value> = (0..count)
        .map(|i| {
            let f = i as f64 / (count - 1) as f64;
            json!({
                "x": 40.0 + 300.0 * f,
                "y": 120.0 - 60.0 * (std::f64::consts::PI * f).sin(),
                "pressure": 0.2 + 0.8 * (std::f64::consts::PI * f).sin(),
                "tiltX": 0, "tiltY": -35,
                "time": i as f64 * 4.0,
            })
        })
        .collect();
    json!({ "samples": samples })
}

fn read_scene(path: &str) -> xbsc::Scene {
    xbsc::Scene::from_json_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

#[test]
fn fit_writes_a_new_scene_just_large_enough_and_prints_stats() {
    let scratch = Scratch::new("new");
    let samples = scratch.write("samples.json", &pen_samples(200));
    let out = scratch.path("out.json");
    let run = xbsc(&[
        "fit",
        &samples,
        "-o",
        &out,
        "--width",
        "2:16",
        "--color",
        "#ff0000,#0000ff",
        "--stats",
    ]);
    assert!(run.status.success(), "{}", stderr(&run));
    let stats: Value = serde_json::from_str(stdout(&run).trim()).unwrap();
    assert_eq!(stats["samples"], 200);
    let count = stats["control_points"].as_u64().unwrap();
    assert!((4..=20).contains(&count), "{stats}");
    assert!(stats["max_error_px"].as_f64().unwrap() <= 1.0);
    assert!(stats["rms_error_px"].as_f64().unwrap() <= stats["max_error_px"].as_f64().unwrap());
    assert!(stats["ms"].as_f64().unwrap() >= 0.0);
    let scene = read_scene(&out);
    assert_eq!(scene.strokes.len(), 1);
    let stroke = &scene.strokes[0];
    assert_eq!(stroke.id, "freehand");
    assert_eq!(stroke.points.len() as u64, count);
    assert_eq!(
        stroke.points[0].color,
        [xbsc::Color::rgb(255, 0, 0), xbsc::Color::rgb(0, 0, 255)]
    );
    // Leaning up (tiltY < 0) on a stroke drawn left to right widens side 1, the upper side.
    let middle = &stroke.points[stroke.points.len() / 2];
    assert!(middle.r[0] > 1.5 * middle.r[1], "{:?}", middle.r);
    // The canvas reaches just past the stroke: x up to 340 plus the end radius, y to 120 plus.
    assert!(
        (341.0..=352.0).contains(&scene.canvas.width),
        "{}",
        scene.canvas.width
    );
    assert!(
        (121.0..=132.0).contains(&scene.canvas.height),
        "{}",
        scene.canvas.height
    );
}

#[test]
fn fit_appends_to_a_scene_with_a_free_id() {
    let scratch = Scratch::new("append");
    let samples = scratch.write("samples.json", &pen_samples(50));
    let out = scratch.path("out.json");
    let run = xbsc(&["fit", &samples, "-o", &out, "--scene", EYE]);
    assert!(run.status.success(), "{}", stderr(&run));
    let (before, after) = (read_scene(EYE), read_scene(&out));
    assert_eq!(after.strokes.len(), before.strokes.len() + 1);
    assert_eq!(after.strokes[..before.strokes.len()], before.strokes[..]);
    assert_eq!(after.canvas, before.canvas);
    // Again onto the result: the next free id.
    let again = scratch.path("again.json");
    let run = xbsc(&["fit", &samples, "-o", &again, "--scene", &out]);
    assert!(run.status.success(), "{}", stderr(&run));
    assert_eq!(read_scene(&again).strokes.last().unwrap().id, "freehand-2");
    let run = xbsc(&[
        "fit", &samples, "-o", &again, "--scene", &out, "--id", "freehand",
    ]);
    assert_eq!(run.status.code(), Some(1));
    assert!(
        stderr(&run).contains("already has a stroke with id \"freehand\""),
        "{}",
        stderr(&run)
    );
}

#[test]
fn a_tap_is_a_dot_and_mouse_samples_taper() {
    let scratch = Scratch::new("tap");
    let tap = scratch.write("tap.json", &json!({"samples": [{"x": 30, "y": 40}]}));
    let out = scratch.path("out.json");
    let run = xbsc(&["fit", &tap, "-o", &out]);
    assert!(run.status.success(), "{}", stderr(&run));
    assert!(stdout(&run).contains("(a dot)"), "{}", stdout(&run));
    let dot = &read_scene(&out).strokes[0];
    // Speed mode (no pressure), standing still: the full width 8.
    assert!(
        dot.points.iter().all(|p| p.r == [4.0, 4.0]),
        "{:?}",
        dot.points
    );

    let line: Vec<Value> = (0..100)
        .map(|i| json!({"x": 10 + i * 2, "y": 50}))
        .collect();
    let mouse = scratch.write("mouse.json", &json!({ "samples": line }));
    let run = xbsc(&[
        "fit",
        &mouse,
        "-o",
        &out,
        "--pressure",
        "none",
        "--taper",
        "40",
    ]);
    assert!(run.status.success(), "{}", stderr(&run));
    let stroke = &read_scene(&out).strokes[0];
    let (first, last) = (&stroke.points[0], stroke.points.last().unwrap());
    assert!(first.r[0] <= 1.0 && last.r[0] <= 1.0, "{:?}", stroke.points);
}

/// Runs `xbsc fit` on `samples` with `extra` options, expecting exit 1 and no output file; its
/// message, the samples path shown as SAMPLES.
fn refused(samples: &Value, extra: &[&str]) -> String {
    // A folder per call: the tests run in parallel.
    static CALLS: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    let call = CALLS.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let scratch = Scratch::new(&format!("refused-{call}"));
    let path = scratch.write("samples.json", samples);
    let out = scratch.path("out.json");
    let mut args = vec!["fit", path.as_str(), "-o", out.as_str()];
    args.extend(extra);
    let run = xbsc(&args);
    assert_eq!(run.status.code(), Some(1), "{}", stdout(&run));
    assert!(!std::path::Path::new(&out).exists(), "a file was written");
    stderr(&run).replace(&path, "SAMPLES")
}

#[test]
fn bad_samples_are_refused_with_their_place() {
    let ok = json!({"x": 1, "y": 2});
    let cases = [
        (
            json!({"samples": [ok, ok, ok, {"y": 2}]}),
            "SAMPLES: samples[3].x: missing required field `x`",
        ),
        (
            json!({"samples": [ok, {"x": 1, "y": 2, "pressure": 1.5}]}),
            "SAMPLES: samples[1].pressure: pressure must be a number from 0 to 1, got 1.5",
        ),
        (
            json!({"samples": [{"x": 1, "y": 2, "presure": 0.5}]}),
            "SAMPLES: samples[0].presure: unknown field `presure` in a sample (did you mean `pressure`?)",
        ),
        (json!({"samples": []}), "SAMPLES: samples: no samples"),
        (json!({"samples": [{"x": null, "y": 2}]}), "SAMPLES: samples[0].x: expected a number, got null"),
    ];
    for (samples, expected) in cases {
        let message = refused(&samples, &[]);
        assert!(message.starts_with(expected), "{message}");
    }
    // NaN cannot be written in JSON; a huge number is refused like a NaN would be.
    let scratch = Scratch::new("nan");
    let path = scratch.path("nan.json");
    std::fs::write(&path, r#"{"samples": [{"x": NaN, "y": 1}]}"#).unwrap();
    let run = xbsc(&["fit", &path, "-o", &scratch.path("o.json")]);
    assert_eq!(run.status.code(), Some(1));
    assert!(stderr(&run).contains("not valid JSON"), "{}", stderr(&run));
    let message = refused(&json!({"samples": [{"x": 1e300, "y": 1}]}), &[]);
    assert!(
        message.contains("samples[0].x: coordinate must be a finite number"),
        "{message}"
    );
}

#[test]
fn bad_options_are_refused_by_name() {
    let samples = pen_samples(20);
    for (args, expected) in [
        (vec!["--tolerance", "0"], "--tolerance: must be"),
        (vec!["--width", "9:3"], "--width: must be MIN:MAX"),
        (vec!["--width", "thin"], "--width takes MIN:MAX"),
        (vec!["--gamma", "-1"], "--gamma: must be"),
        (
            vec!["--degree", "7"],
            "--degree: must be a whole number from 1 to 5",
        ),
        (vec!["--taper", "-2"], "--taper: must be"),
        (vec!["--color", "black"], "--color takes"),
    ] {
        let message = refused(&samples, &args);
        assert!(message.starts_with(expected), "{args:?}: {message}");
    }
}
