//! `xbsc validate` and `xbsc geometry`, run as a user would: messages, exit codes, output.

mod common;

use common::{stderr, stdout, xbsc};
use serde_json::Value;
use std::path::{Path, PathBuf};

/// A scratch file with `text`, removed on drop.
struct Scratch(PathBuf);

impl Scratch {
    fn new(name: &str, text: &str) -> Scratch {
        let directory = std::env::temp_dir().join(format!("xbsc-cli-test-{}", std::process::id()));
        std::fs::create_dir_all(&directory).unwrap();
        let path = directory.join(name);
        std::fs::write(&path, text).unwrap();
        Scratch(path)
    }

    fn path(&self) -> &str {
        self.0.to_str().unwrap()
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_file(&self.0);
    }
}

fn example(name: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../examples")
        .join(name)
        .to_str()
        .unwrap()
        .to_owned()
}

/// A straight degree-1 stroke from (100, 100) to (300, 100), radius 10 on side 1 and 20 on
/// side 2, flat caps: a 200 x 30 rectangle, side 1 above (y down, walking toward +x).
const BAR: &str = r##"{
  "format": "xbsc", "version": 1,
  "canvas": { "width": 400, "height": 200 },
  "strokes": [
    { "id": "bar", "degree": 1,
      "caps": { "start": { "shape": "flat" }, "end": { "shape": "flat" } },
      "points": [
        { "x": 100, "y": 100, "r": [10, 20], "color": ["#ff0000", "#0000ff"] },
        { "x": 300, "y": 100, "r": [10, 20], "color": ["#ff0000", "#0000ff"] }
      ] },
    { "id": "mark", "parent": "bar", "degree": 1,
      "points": [
        { "x": 150, "y": 100, "r": [2, 2], "color": ["#000000", "#000000"] },
        { "x": 250, "y": 100, "r": [2, 2], "color": ["#000000", "#000000"] }
      ] }
  ]
}"##;

#[test]
fn validate_prints_a_summary_and_exits_zero() {
    let file = Scratch::new("bar.json", BAR);
    let output = xbsc(&["validate", file.path()]);
    assert!(output.status.success(), "{}", stderr(&output));
    let line = stdout(&output);
    assert_eq!(line.lines().count(), 1, "{line}");
    assert!(
        line.contains("valid: 2 strokes, 4 control points, 1 marking; canvas 400x200"),
        "{line}"
    );
    assert!(line.starts_with(file.path()), "{line}");
    assert!(stderr(&output).is_empty());
}

#[test]
fn validate_lists_every_error_on_stderr_and_exits_one() {
    let broken = BAR
        .replace("\"r\": [10, 20]", "\"r\": [-3, 20]")
        .replace("\"#0000ff\"", "\"blue\"")
        .replace("\"parent\": \"bar\"", "\"parent\": \"bat\"");
    let file = Scratch::new("broken.json", &broken);
    let output = xbsc(&["validate", file.path()]);
    assert_eq!(output.status.code(), Some(1));
    assert!(stdout(&output).is_empty());
    let errors = stderr(&output);
    let lines: Vec<&str> = errors.lines().collect();
    let expected = [
        "strokes[0].points[0].r[0]: radius must be a finite number from 0 to 100000, got -3",
        "strokes[0].points[1].r[0]: radius must be a finite number from 0 to 100000, got -3",
        "strokes[0].points[0].color[1]: expected a colour",
        "strokes[0].points[1].color[1]: expected a colour",
        "strokes[1].parent: parent \"bat\" is not the id of any stroke",
    ];
    assert_eq!(lines.len(), expected.len(), "{errors}");
    for fragment in expected {
        let wanted = format!("{}: {fragment}", file.path());
        assert!(
            lines.iter().any(|line| line.starts_with(&wanted)),
            "no line starting {wanted:?} in:\n{errors}"
        );
    }
}

#[test]
fn validate_reports_text_that_is_not_json_with_its_position() {
    let file = Scratch::new(
        "garbage.json",
        "{\n  \"format\": \"xbsc\"\n  \"version\": 1\n}",
    );
    let output = xbsc(&["validate", file.path()]);
    assert_eq!(output.status.code(), Some(1));
    let errors = stderr(&output);
    assert!(
        errors.contains("not valid JSON") && errors.contains("line 3 column 3"),
        "{errors}"
    );
}

#[test]
fn a_byte_order_mark_is_accepted() {
    let file = Scratch::new("bom.json", &format!("\u{feff}{BAR}"));
    let output = xbsc(&["validate", file.path()]);
    assert!(output.status.success(), "{}", stderr(&output));
    assert!(stdout(&output).contains("valid: 2 strokes"));
}

#[test]
fn a_file_in_another_format_is_named_with_what_the_subcommand_reads() {
    let xml = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../xbsc-render/tests/data/orzan/zephyr.xml")
        .to_str()
        .unwrap()
        .to_owned();
    let svg = Scratch::new(
        "picture.svg",
        r#"<?xml version="1.0"?><svg xmlns="http://www.w3.org/2000/svg"/>"#,
    );
    let png = Scratch::new("picture.json", "\u{89}PNG");
    std::fs::write(&png.0, b"\x89PNG\r\n\x1a\n\0\0\0\rIHDR").unwrap();
    for (args, reads, looks) in [
        (
            vec!["validate", xml.as_str()],
            "xbsc validate reads scene files (JSON)",
            "a diffusion-curve XML file",
        ),
        (
            vec!["geometry", xml.as_str()],
            "xbsc geometry reads scene files (JSON)",
            "a diffusion-curve XML file",
        ),
        (
            vec!["export", xml.as_str(), "-o", "-"],
            "xbsc export reads scene files (JSON) and SVGs",
            "a diffusion-curve XML file",
        ),
        (
            vec!["validate", svg.path()],
            "xbsc validate reads scene files (JSON)",
            "an SVG image",
        ),
        (
            vec!["validate", png.path()],
            "xbsc validate reads scene files (JSON)",
            "a PNG image",
        ),
    ] {
        let output = xbsc(&args);
        let errors = stderr(&output);
        assert_eq!(output.status.code(), Some(1), "{args:?}: {errors}");
        assert!(
            errors.contains(reads) && errors.contains(&format!("this file looks like {looks}")),
            "{args:?}: {errors}"
        );
        assert!(!errors.contains("not valid JSON"), "{args:?}: {errors}");
    }
}

#[test]
fn a_long_report_lists_the_first_errors_and_counts_the_rest() {
    // 1000 strokes that are numbers, and an unknown field with a name of a megabyte.
    let strokes = vec!["1"; 1000].join(",");
    let long_name = "k".repeat(1 << 20);
    let text = format!(
        r#"{{"format": "xbsc", "version": 1, "canvas": {{"width": 10, "height": 10, "{long_name}": 1}}, "strokes": [{strokes}]}}"#
    );
    let file = Scratch::new("many-errors.json", &text);
    let output = xbsc(&["validate", file.path()]);
    assert_eq!(output.status.code(), Some(1));
    let errors = stderr(&output);
    assert_eq!(
        errors.lines().count(),
        xbsc::scene::MAX_REPORTED_ERRORS + 1,
        "{errors}"
    );
    assert!(
        errors.trim_end().ends_with("and 901 more errors"),
        "{errors}"
    );
    assert!(
        errors.len() < 100_000,
        "the long name is echoed cut: {} bytes",
        errors.len()
    );
    assert!(
        errors.contains("kkkk…"),
        "{}",
        &errors[..errors.len().min(2000)]
    );
}

#[test]
fn a_missing_file_is_named() {
    for command in ["validate", "geometry"] {
        let output = xbsc(&[command, "no-such-scene.json"]);
        assert_eq!(output.status.code(), Some(1), "{command}");
        let errors = stderr(&output);
        assert!(
            errors.contains("no-such-scene.json") && errors.contains("cannot read"),
            "{command}: {errors}"
        );
    }
}

#[test]
fn every_example_validates() {
    let directory = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples");
    let mut count = 0;
    for entry in std::fs::read_dir(directory).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "json") {
            let output = xbsc(&["validate", path.to_str().unwrap()]);
            assert!(
                output.status.success(),
                "{}: {}",
                path.display(),
                stderr(&output)
            );
            count += 1;
        }
    }
    assert!(count > 0);
}

fn geometry(args: &[&str]) -> Value {
    let mut all = vec!["geometry"];
    all.extend_from_slice(args);
    let output = xbsc(&all);
    assert!(output.status.success(), "{}", stderr(&output));
    serde_json::from_str(&stdout(&output)).expect("geometry prints JSON")
}

fn pair(value: &Value) -> [f64; 2] {
    [value[0].as_f64().unwrap(), value[1].as_f64().unwrap()]
}

fn assert_near(a: [f64; 2], b: [f64; 2], what: &str) {
    assert!(
        (a[0] - b[0]).abs() < 1e-9 && (a[1] - b[1]).abs() < 1e-9,
        "{what}: {a:?} != {b:?}"
    );
}

#[test]
fn geometry_of_a_straight_bar_matches_the_rectangle() {
    let file = Scratch::new("bar-geometry.json", BAR);
    let output = geometry(&[file.path(), "--samples", "5"]);
    let strokes = output["strokes"].as_array().unwrap();
    assert_eq!(strokes.len(), 2);
    let bar = &strokes[0];
    assert_eq!(bar["id"], "bar");
    assert_eq!(bar["degree"], 1);
    let knots: Vec<f64> = bar["knots"]
        .as_array()
        .unwrap()
        .iter()
        .map(|k| k.as_f64().unwrap())
        .collect();
    assert_eq!(knots, [0.0, 0.0, 1.0, 1.0]);
    let samples = bar["samples"].as_array().unwrap();
    assert_eq!(samples.len(), 5);
    for (i, sample) in samples.iter().enumerate() {
        let t = i as f64 / 4.0;
        assert_eq!(sample["t"].as_f64().unwrap(), t);
        let x = 100.0 + 200.0 * t;
        assert_near(pair(&sample["skeleton"]), [x, 100.0], "skeleton");
        // Side 1 is on the left walking toward +x on screen: up, at y = 100 - r1.
        assert_near(pair(&sample["left"]), [x, 90.0], "left");
        assert_near(pair(&sample["right"]), [x, 120.0], "right");
    }
    let area = &bar["area"];
    for kind in ["mesh", "region"] {
        let value = area[kind].as_f64().unwrap();
        assert!((value - 200.0 * 30.0).abs() < 1e-6, "{kind} area {value}");
    }
    // The outline is the rectangle's boundary: every vertex on it.
    for vertex in bar["outline"].as_array().unwrap() {
        let [x, y] = pair(vertex);
        let on_edge = ((x - 100.0).abs() < 1e-9 || (x - 300.0).abs() < 1e-9)
            && (90.0..=120.0).contains(&y)
            || ((y - 90.0).abs() < 1e-9 || (y - 120.0).abs() < 1e-9)
                && (100.0..=300.0).contains(&x);
        assert!(on_edge, "outline vertex ({x}, {y}) is off the rectangle");
    }
}

#[test]
fn geometry_of_round_caps_adds_two_half_disks_within_the_tolerance() {
    // The marking: length 100, radius 2 both sides, round caps: 100 * 4 + pi * 4.
    let file = Scratch::new("bar-round.json", BAR);
    let output = geometry(&[file.path(), "--samples", "2", "--tolerance", "0.001"]);
    let mark = &output["strokes"][1];
    assert_eq!(mark["samples"].as_array().unwrap().len(), 2);
    let exact = 400.0 + std::f64::consts::PI * 4.0;
    for kind in ["mesh", "region"] {
        let value = mark["area"][kind].as_f64().unwrap();
        // A polygon inscribed within 0.001 px of a radius-2 arc loses at most about
        // 2 * (perimeter of the caps) * 0.001.
        assert!(
            value < exact && exact - value < 0.03,
            "{kind} area {value}, exact {exact}"
        );
    }
}

#[test]
fn geometry_samples_start_and_end_at_the_clamped_end_points() {
    let output = geometry(&[&example("fig03-four-points.json"), "--samples", "7"]);
    let stroke = &output["strokes"][0];
    let samples = stroke["samples"].as_array().unwrap();
    assert_eq!(samples.len(), 7);
    assert_eq!(samples[0]["t"].as_f64().unwrap(), 0.0);
    assert_eq!(samples[6]["t"].as_f64().unwrap(), 1.0);
    let scene = xbsc::Scene::from_json_str(
        &std::fs::read_to_string(example("fig03-four-points.json")).unwrap(),
    )
    .unwrap();
    let points = &scene.strokes[0].points;
    let first = &points[0];
    let last = &points[points.len() - 1];
    assert_near(
        pair(&samples[0]["skeleton"]),
        [first.x, first.y],
        "first sample",
    );
    assert_near(
        pair(&samples[6]["skeleton"]),
        [last.x, last.y],
        "last sample",
    );
    // An envelope point lies at its side's radius from the skeleton (exact and offset modes).
    for (sample, radius) in [(&samples[0], first.r), (&samples[6], last.r)] {
        let c = pair(&sample["skeleton"]);
        for (key, r) in [("left", radius[0]), ("right", radius[1])] {
            let e = pair(&sample[key]);
            let distance = (e[0] - c[0]).hypot(e[1] - c[1]);
            assert!(
                (distance - r).abs() < 1e-9,
                "{key}: distance {distance}, radius {r}"
            );
        }
    }
}

#[test]
fn geometry_rejects_bad_options() {
    let path = example("fig03-four-points.json");
    for (flag, value, message) in [
        ("--samples", "1", "--samples must be from 2"),
        ("--samples", "0", "--samples must be from 2"),
        ("--tolerance", "0", "--tolerance must be"),
        ("--tolerance", "NaN", "--tolerance must be"),
        ("--tolerance", "-1", "--tolerance must be"),
    ] {
        let option = format!("{flag}={value}");
        let output = xbsc(&["geometry", &path, &option]);
        assert_eq!(output.status.code(), Some(1), "{flag} {value}");
        assert!(
            stderr(&output).contains(message),
            "{flag} {value}: {}",
            stderr(&output)
        );
        assert!(stdout(&output).is_empty());
    }
}

#[test]
fn geometry_of_an_invalid_scene_prints_its_errors() {
    let file = Scratch::new(
        "bad-geometry.json",
        &BAR.replace(
            "\"degree\": 1,\n      \"caps\"",
            "\"degree\": 9,\n      \"caps\"",
        ),
    );
    let output = xbsc(&["geometry", file.path()]);
    assert_eq!(output.status.code(), Some(1));
    assert!(
        stderr(&output)
            .contains("strokes[0].degree: degree must be a whole number from 1 to 5, got 9"),
        "{}",
        stderr(&output)
    );
    assert!(stdout(&output).is_empty());
}
