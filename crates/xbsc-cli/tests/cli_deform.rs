//! `xbsc deform` and `xbsc animate` run as a user would: files written, stats printed, bad
//! requests refused with exit 1 and a message naming what is wrong.

mod common;

use common::{fresh_directory, stderr, stdout, xbsc};
use serde_json::Value;
use std::path::{Path, PathBuf};

const VASE: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../xbsc/tests/deform_vase.json"
);

/// A scratch directory for one test, removed on drop.
struct Scratch(PathBuf);

impl Scratch {
    fn new(test: &str) -> Scratch {
        Scratch(fresh_directory("deform", test))
    }

    fn path(&self, name: &str) -> String {
        self.0.join(name).to_str().unwrap().to_owned()
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

fn scene(path: &str) -> xbsc::Scene {
    xbsc::Scene::from_json_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

#[test]
fn deform_writes_a_valid_scene_and_one_stats_line_per_stroke() {
    let scratch = Scratch::new("stats");
    let out = scratch.path("squashed.json");
    let run = xbsc(&[
        "deform", VASE, "-o", &out, "--all", "--squash", "0.6", "--stats",
    ]);
    assert!(run.status.success(), "{}", stderr(&run));
    let lines: Vec<Value> = stdout(&run)
        .lines()
        .map(|line| serde_json::from_str(line).unwrap())
        .collect();
    assert_eq!(lines.len(), 1);
    let stats = &lines[0];
    assert_eq!(stats["stroke"], "vase");
    for key in [
        "area_before",
        "area_after",
        "relative_error",
        "iterations",
        "ms",
    ] {
        assert!(stats[key].is_number(), "{key} missing in {stats}");
    }
    assert!(stats["relative_error"].as_f64().unwrap() <= 1e-9);
    let (before, after) = (scene(VASE), scene(&out));
    assert_ne!(before.stroke("vase"), after.stroke("vase"));
    assert_ne!(
        before.stroke("band"),
        after.stroke("band"),
        "the marking did not follow"
    );
    let area = |s: &xbsc::Scene| {
        xbsc::painted_area(
            s.stroke("vase").unwrap(),
            xbsc::GeometryOptions::DEFAULT.tolerance,
        )
    };
    assert!((area(&after) / area(&before) - 1.0).abs() <= 1e-9);
}

#[test]
fn anneal_with_the_same_seed_writes_the_same_file() {
    let scratch = Scratch::new("seed");
    let (a, b) = (scratch.path("a.json"), scratch.path("b.json"));
    for out in [&a, &b] {
        let args = [
            "deform",
            VASE,
            "-o",
            out,
            "--stroke",
            "vase",
            "--stretch",
            "1.4",
            "--method",
            "anneal",
            "--iterations",
            "150",
            "--rate",
            "0.03",
            "--seed",
            "9",
            "--lock",
            "vase:2:1",
            "--fix",
            "vase:0",
            "--area",
            "mesh",
            "--axis",
            "80",
        ];
        let run = xbsc(&args);
        assert!(run.status.success(), "{}", stderr(&run));
    }
    assert_eq!(std::fs::read(&a).unwrap(), std::fs::read(&b).unwrap());
    let (before, after) = (scene(VASE), scene(&a));
    let (v0, v1) = (
        before.stroke("vase").unwrap(),
        after.stroke("vase").unwrap(),
    );
    // SIDE 1 is r[0].
    assert_eq!(v0.points[2].r[0].to_bits(), v1.points[2].r[0].to_bits());
    assert_ne!(v0.points[2].r[1], v1.points[2].r[1]);
    assert_eq!(
        (v0.points[0].x.to_bits(), v0.points[0].y.to_bits()),
        (v1.points[0].x.to_bits(), v1.points[0].y.to_bits())
    );
}

#[test]
fn bad_requests_exit_1_with_a_clear_message_and_write_nothing() {
    let scratch = Scratch::new("errors");
    let out = scratch.path("never.json");
    let cases: &[(&[&str], &str)] = &[
        (
            &["--stroke", "jug", "--squash", "0.5"],
            "no stroke with id \"jug\"",
        ),
        (
            &["--all", "--squash", "0.5", "--lock", "vase:9:1"],
            "control point 9 does not exist",
        ),
        (
            &["--all", "--squash", "0.5", "--fix", "vase:12"],
            "control point 12 does not exist",
        ),
        (
            &["--all", "--squash", "0.5", "--lock", "vase:1:3"],
            "SIDE must be 1 or 2",
        ),
        (
            &["--all", "--squash", "0.5", "--lock", "band:1:1"],
            "\"band\"",
        ),
        (&["--all", "--squash", "1.5"], "--squash takes a factor"),
        (&["--all", "--stretch", "0"], "--stretch takes"),
        (&["--all", "--squash", "0.5", "--axis", "z"], "--axis"),
        (&["--all", "--squash", "0.5", "--pivot", "1"], "--pivot"),
        (
            &["--all", "--squash", "0.5", "--seed", "3"],
            "--seed applies to --method anneal",
        ),
        (
            &[
                "--all", "--squash", "0.5", "--method", "anneal", "--rate", "-1",
            ],
            "rate",
        ),
        (
            &[
                "--all",
                "--squash",
                "0.5",
                "--method",
                "anneal",
                "--iterations",
                "0",
            ],
            "iterations",
        ),
    ];
    for (extra, expected) in cases {
        let mut args = vec!["deform", VASE, "-o", &out];
        args.extend_from_slice(extra);
        let run = xbsc(&args);
        assert_eq!(run.status.code(), Some(1), "{args:?}: {}", stderr(&run));
        assert!(
            stderr(&run).contains(expected),
            "{args:?}: expected {expected:?} in {}",
            stderr(&run)
        );
        assert!(!Path::new(&out).exists(), "{args:?} wrote a file");
    }
}

#[test]
fn an_impossible_target_exits_1_and_names_the_stroke() {
    let scratch = Scratch::new("impossible");
    let out = scratch.path("never.json");
    let mut args = vec![
        "deform".to_owned(),
        VASE.to_owned(),
        "-o".into(),
        out.clone(),
        "--all".into(),
        "--squash".into(),
        "0.6".into(),
    ];
    for point in 0..7 {
        for side in 1..=2 {
            args.push("--lock".into());
            args.push(format!("vase:{point}:{side}"));
        }
    }
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    let run = xbsc(&args);
    assert_eq!(run.status.code(), Some(1));
    assert!(
        stderr(&run).contains("stroke \"vase\": cannot restore the area"),
        "{}",
        stderr(&run)
    );
    assert!(
        stderr(&run).contains("every radius is locked"),
        "{}",
        stderr(&run)
    );
    assert!(!Path::new(&out).exists());
}

/// The classic squash divides the radii by the stretch across the axis: past the format's
/// limit the error names the stroke, the point and the side.
#[test]
fn a_squash_that_would_stretch_a_radius_past_the_limit_names_the_point() {
    let scratch = Scratch::new("radius-limit");
    let out = scratch.path("never.json");
    let run = xbsc(&["deform", VASE, "-o", &out, "--all", "--squash", "1e-9"]);
    assert_eq!(run.status.code(), Some(1));
    let errors = stderr(&run);
    assert!(
        errors.contains("stroke \"vase\", control point ")
            && errors.contains("radius on side ")
            && errors.contains("beyond the format's limit of 100000 "),
        "{errors}"
    );
    assert!(!Path::new(&out).exists());
}

/// A stroke id is the file's text: a message quotes it cut, however long it is.
#[test]
fn an_error_about_a_stroke_with_a_huge_id_quotes_the_id_cut() {
    let scratch = Scratch::new("huge-id");
    let example = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../examples/fig03-four-points.json"
    );
    let mut scene: Value =
        serde_json::from_str(&std::fs::read_to_string(example).unwrap()).unwrap();
    scene["strokes"][0]["id"] = Value::String("v".repeat(1 << 20));
    let input = scratch.path("huge-id.json");
    std::fs::write(&input, scene.to_string()).unwrap();
    let out = scratch.path("never.json");
    // A squash this strong moves the points past the format's coordinate limit.
    let run = xbsc(&["deform", &input, "-o", &out, "--all", "--squash", "1e-9"]);
    assert_eq!(run.status.code(), Some(1));
    let errors = stderr(&run);
    assert!(errors.len() < 1000, "{} bytes of errors", errors.len());
    assert!(
        errors.contains("stroke \"vvvv") && errors.contains("…\", control point 0"),
        "{errors}"
    );
    assert!(!Path::new(&out).exists());
}

#[test]
fn a_missing_scene_file_is_named() {
    let run = xbsc(&[
        "deform",
        "no-such-vase.json",
        "-o",
        "x.json",
        "--all",
        "--squash",
        "0.5",
    ]);
    assert_eq!(run.status.code(), Some(1));
    assert!(
        stderr(&run).contains("no-such-vase.json"),
        "{}",
        stderr(&run)
    );
}

#[test]
fn animate_writes_every_frame_with_the_area_held() {
    let scratch = Scratch::new("animate");
    let directory = scratch.path("frames");
    let run = xbsc(&[
        "animate",
        VASE,
        "--squash-to",
        "0.7",
        "--frames",
        "4",
        "-o",
        &directory,
        "--all",
        "--width",
        "140",
        "--stats",
    ]);
    assert!(run.status.success(), "{}", stderr(&run));
    let lines: Vec<Value> = stdout(&run)
        .lines()
        .map(|line| serde_json::from_str(line).unwrap())
        .collect();
    assert_eq!(lines.len(), 4);
    let factors: Vec<f64> = lines
        .iter()
        .map(|line| line["factors"][0].as_f64().unwrap())
        .collect();
    assert!(
        (factors[1] - 0.7).abs() < 1e-12 && (factors[3] - 1.0 / 0.7).abs() < 1e-12,
        "{factors:?}"
    );
    for (k, line) in lines.iter().enumerate() {
        assert!(line["relative_error"].as_f64().unwrap() <= 1e-9, "{line}");
        let bytes = std::fs::read(Path::new(&directory).join(format!("frame-{k:04}.png"))).unwrap();
        let image = xbsc_render::Image::decode_png(&bytes).unwrap();
        assert_eq!(image.width(), 140);
    }
    // Frame 1 is squashed, frame 3 stretched: different pictures.
    let frame =
        |k: usize| std::fs::read(Path::new(&directory).join(format!("frame-{k:04}.png"))).unwrap();
    assert_ne!(frame(1), frame(3));
}

#[test]
fn animate_refuses_bad_cycles() {
    let scratch = Scratch::new("animate-errors");
    let directory = scratch.path("frames");
    for (extra, expected) in [
        (["--squash-to", "1.5", "--frames", "4"], "--squash-to"),
        (["--squash-to", "0.5", "--frames", "1"], "--frames"),
    ] {
        let mut args = vec!["animate", VASE, "-o", &directory, "--all"];
        args.extend_from_slice(&extra);
        let run = xbsc(&args);
        assert_eq!(run.status.code(), Some(1), "{args:?}");
        assert!(stderr(&run).contains(expected), "{}", stderr(&run));
    }
    let run = xbsc(&[
        "animate",
        VASE,
        "-o",
        &directory,
        "--stroke",
        "jug",
        "--squash-to",
        "0.5",
    ]);
    assert_eq!(run.status.code(), Some(1));
    assert!(stderr(&run).contains("\"jug\""), "{}", stderr(&run));
}

/// A stroke with a stationary end (its last two control points equal, radii from 0 to 90 px),
/// whose end envelope used to jump with the radii so that the exact method missed its
/// tolerance: it now converges, and the warning on stderr appears exactly when the error is
/// above the tolerance.
#[test]
fn exact_deform_of_a_stationary_end_converges_and_warns_only_on_a_miss() {
    let scratch = Scratch::new("jump");
    let out = scratch.path("stretched.json");
    let input = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/deform_jump.json");
    let run = xbsc(&[
        "deform",
        input,
        "-o",
        &out,
        "--all",
        "--stretch",
        "1.3",
        "--stats",
    ]);
    assert!(run.status.success(), "{}", stderr(&run));
    let line: Value = serde_json::from_str(stdout(&run).trim()).unwrap();
    let error = line["relative_error"].as_f64().unwrap();
    assert!(error <= 1e-9, "relative error {error}");
    assert!(!stderr(&run).contains("warning"), "{}", stderr(&run));
}

#[test]
fn mode_classic_is_the_default_and_skeleton_is_the_papers_deformation() {
    let scratch = Scratch::new("modes");
    let run_with = |name: &str, extra: &[&str]| {
        let out = scratch.path(name);
        let mut args = vec![
            "deform", VASE, "-o", &out, "--all", "--squash", "0.6", "--axis", "x",
        ];
        args.extend_from_slice(extra);
        let run = xbsc(&args);
        assert!(run.status.success(), "{}", stderr(&run));
        scene(&out)
    };
    let height = |s: &xbsc::Scene| {
        let ys: Vec<f64> = s
            .stroke("vase")
            .unwrap()
            .points
            .iter()
            .map(|p| p.y)
            .collect();
        ys.iter().cloned().fold(f64::NEG_INFINITY, f64::max)
            - ys.iter().cloned().fold(f64::INFINITY, f64::min)
    };
    let before = scene(VASE);
    let default = run_with("default.json", &[]);
    let classic = run_with("classic.json", &["--mode", "classic"]);
    let skeleton = run_with("skeleton.json", &["--mode", "skeleton"]);
    assert_eq!(default, classic);
    assert!((height(&classic) / height(&before) - 1.0 / 0.6).abs() < 1e-9);
    assert_eq!(height(&skeleton), height(&before));
    let bad = xbsc(&[
        "deform",
        VASE,
        "-o",
        &scratch.path("bad.json"),
        "--all",
        "--squash",
        "0.6",
        "--mode",
        "wobbly",
    ]);
    assert_eq!(bad.status.code(), Some(2), "{}", stderr(&bad));
    assert!(stderr(&bad).contains("--mode"), "{}", stderr(&bad));
}

/// A degree-1 star of `n` points, each segment nearly a diameter of the circle: its control
/// polygon crosses itself about `n² / 2` times.
fn star_scene(n: usize) -> String {
    let points: Vec<String> = (0..n)
        .map(|i| {
            let a = i as f64 * std::f64::consts::PI * (1.0 - 1.0 / n as f64);
            format!(
                r##"{{"x":{},"y":{},"r":[2,2],"color":["#ff0000","#0000ff"]}}"##,
                500.0 + 450.0 * a.cos(),
                500.0 + 450.0 * a.sin()
            )
        })
        .collect();
    format!(
        r#"{{"format":"xbsc","version":1,"canvas":{{"width":1000,"height":1000}},"strokes":[{{"id":"star","degree":1,"points":[{}]}}]}}"#,
        points.join(",")
    )
}

#[test]
fn a_deformation_too_large_for_the_memory_is_refused_before_the_work_with_the_figure() {
    let scratch = Scratch::new("memory");
    let input = scratch.path("star.json");
    std::fs::write(&input, star_scene(3000)).unwrap();
    let out = scratch.path("out.json");
    let frames = scratch.path("frames");
    let crossings = xbsc::region::control_polygon_crossings(&scene(&input).strokes[0]);
    assert!(crossings > 4_000_000, "{crossings}");
    for args in [
        vec!["deform", &input, "-o", &out, "--all", "--squash", "0.7"],
        vec![
            "animate",
            &input,
            "-o",
            &frames,
            "--all",
            "--squash-to",
            "0.7",
        ],
    ] {
        let mut args = args.clone();
        args.extend(["--max-memory", "1G"]);
        let run = xbsc(&args);
        assert_eq!(run.status.code(), Some(1), "{args:?}");
        let message = stderr(&run);
        if args[0] == "animate" {
            assert!(message.starts_with("xbsc animate: "), "{message}");
        }
        assert!(
            message.contains("the deformation needs about 4.8 GiB"),
            "{message}"
        );
        assert!(
            message.contains(&format!(
                "stroke \"star\" whose control polygon crosses itself {crossings} times"
            )),
            "{message}"
        );
        assert!(message.contains("--max-memory 5G"), "{message}");
        assert!(!Path::new(&out).exists() && !Path::new(&frames).exists());
    }
    // The mesh area needs no union: only the points count, and it fits.
    let run = xbsc(&[
        "deform",
        &input,
        "-o",
        &out,
        "--all",
        "--squash",
        "0.7",
        "--area",
        "mesh",
        "--max-memory",
        "1G",
    ]);
    assert!(run.status.success(), "{}", stderr(&run));
}

#[test]
fn geometry_and_render_of_a_self_crossing_stroke_are_refused_before_the_work_with_the_figure() {
    // The same star as above: 4.5 GB for the painted-region union in geometry and render too,
    // where before only deform and animate estimated it.
    let scratch = Scratch::new("memory-render");
    let input = scratch.path("star.json");
    std::fs::write(&input, star_scene(3000)).unwrap();
    let png = scratch.path("star.png");
    let crossings = xbsc::region::control_polygon_crossings(&scene(&input).strokes[0]);
    for (args, what) in [
        (vec!["geometry", &input], "the geometry needs about 4."),
        (
            vec!["render", &input, "-o", &png, "--mode", "flat"],
            "a 1000x1000 flat render needs about 4.",
        ),
        (
            vec!["render", &input, "-o", &png],
            "a 1000x1000 diffuse render needs about 4.",
        ),
    ] {
        let mut args = args.clone();
        args.extend(["--max-memory", "1G"]);
        let run = xbsc(&args);
        assert_eq!(run.status.code(), Some(1), "{args:?}");
        let message = stderr(&run);
        assert!(
            message.starts_with(&format!("xbsc {}: ", args[0])),
            "{message}"
        );
        assert!(message.contains(what), "{message}");
        assert!(
            message.contains(&format!(
                "stroke \"star\" whose control polygon crosses itself {crossings} times, at 1100 bytes a crossing"
            )),
            "{message}"
        );
        assert!(message.contains("--max-memory 5G"), "{message}");
        assert!(stdout(&run).is_empty() && !Path::new(&png).exists());
    }
    // The outline view computes no region, so the crossings do not count.
    let run = xbsc(&[
        "render",
        &input,
        "-o",
        &png,
        "--mode",
        "outline",
        "--max-memory",
        "1G",
    ]);
    assert!(run.status.success(), "{}", stderr(&run));
}
