//! `xbsc render` and `xbsc export` end to end: files written, bad input refused with exit 1 and
//! a message that names the problem.

mod common;

use common::{stderr, xbsc_in as xbsc};
use std::path::{Path, PathBuf};

fn workspace(name: &str) -> PathBuf {
    common::line_scene_folder("render", name)
}

fn png_size(path: &Path) -> (u32, u32) {
    let bytes = std::fs::read(path).unwrap();
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");
    let be = |i: usize| u32::from_be_bytes([bytes[i], bytes[i + 1], bytes[i + 2], bytes[i + 3]]);
    (be(16), be(20))
}

#[test]
fn renders_every_mode_at_any_size() {
    let dir = workspace("modes");
    for mode in ["outline", "flat", "diffuse"] {
        let out = format!("{mode}.png");
        let output = xbsc(
            &[
                "render",
                "scene.json",
                "-o",
                &out,
                "--mode",
                mode,
                "--scale",
                "2",
            ],
            &dir,
        );
        assert!(output.status.success(), "{mode}: {}", stderr(&output));
        assert_eq!(png_size(&dir.join(&out)), (120, 80));
    }
    let output = xbsc(
        &["render", "scene.json", "-o", "w.png", "--width", "30"],
        &dir,
    );
    assert!(output.status.success(), "{}", stderr(&output));
    assert_eq!(png_size(&dir.join("w.png")), (30, 20));
    let leftovers: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".tmp"))
        .collect();
    assert!(leftovers.is_empty(), "temporary files left: {leftovers:?}");
}

#[test]
fn stats_and_constraints() {
    let dir = workspace("stats");
    let output = xbsc(
        &[
            "render",
            "scene.json",
            "-o",
            "d.png",
            "--stats",
            "--constraints",
            "c.png",
        ],
        &dir,
    );
    assert!(output.status.success(), "{}", stderr(&output));
    let line = String::from_utf8(output.stdout.clone()).unwrap();
    let stats: serde_json::Value = serde_json::from_str(line.trim()).unwrap();
    assert_eq!(stats["width"], 60);
    assert_eq!(stats["height"], 40);
    assert_eq!(stats["mode"], "diffuse");
    assert!(stats["fixed_pixels"].as_u64().unwrap() > 0);
    assert!(stats["solver_ms"].as_f64().unwrap() >= 0.0);
    assert!(stats["iterations"].as_u64().unwrap() > 0);
    assert_eq!(stats["converged"], true);
    assert!(stats["residual"].as_f64().unwrap() < 1e-4);
    assert!(!stderr(&output).contains("warning"), "{}", stderr(&output));
    assert_eq!(png_size(&dir.join("c.png")), (60, 40));
}

#[test]
fn an_unconverged_solve_is_a_warning_and_in_the_stats() {
    let dir = workspace("unconverged");
    let args = [
        "render",
        "scene.json",
        "-o",
        "d.png",
        "--stats",
        "--width",
        "600",
    ];
    let output = xbsc(&[&args[..], &["--max-iterations", "1"]].concat(), &dir);
    assert!(output.status.success(), "{}", stderr(&output));
    let stats: serde_json::Value =
        serde_json::from_str(String::from_utf8_lossy(&output.stdout).trim()).unwrap();
    assert_eq!(stats["converged"], false, "{stats}");
    assert_eq!(stats["iterations"], 1);
    let message = stderr(&output);
    assert!(
        message.contains("warning: the diffusion solver stopped after 1 iterations"),
        "{message}"
    );
    let output = xbsc(&[&args[..], &["--max-iterations", "0"]].concat(), &dir);
    assert!(!output.status.success());
    assert!(stderr(&output).contains("--max-iterations must be at least 1"));
}

#[test]
fn export_round_trips_through_render() {
    let dir = workspace("export");
    let output = xbsc(&["export", "scene.json", "-o", "scene.svg"], &dir);
    assert!(output.status.success(), "{}", stderr(&output));
    for (input, out) in [
        ("scene.json", "from-json.png"),
        ("scene.svg", "from-svg.png"),
    ] {
        let output = xbsc(&["render", input, "-o", out, "--mode", "flat"], &dir);
        assert!(output.status.success(), "{input}: {}", stderr(&output));
    }
    assert_eq!(
        std::fs::read(dir.join("from-json.png")).unwrap(),
        std::fs::read(dir.join("from-svg.png")).unwrap()
    );
}

fn assert_fails(dir: &Path, args: &[&str], expected: &str) {
    let output = xbsc(args, dir);
    assert_eq!(output.status.code(), Some(1), "{args:?} should fail");
    let message = stderr(&output);
    assert!(
        message.contains(expected),
        "{args:?}: {message:?} should mention {expected:?}"
    );
}

#[test]
fn bad_input_is_refused_with_a_clear_message() {
    let dir = workspace("bad");
    assert_fails(
        &dir,
        &["render", "scene.json", "-o", "x.png", "--scale", "0"],
        "scale",
    );
    assert_fails(
        &dir,
        &["render", "scene.json", "-o", "x.png", "--width", "0"],
        "width",
    );
    assert_fails(
        &dir,
        &["render", "scene.json", "-o", "x.png", "--scale", "1000"],
        "at most 16384",
    );
    assert_fails(
        &dir,
        &["render", "scene.json", "-o", "x.png", "--width", "200000"],
        "at most 16384",
    );
    assert_fails(
        &dir,
        &["render", "scene.json", "-o", "x.png", "--mode", "sketch"],
        "unknown mode",
    );
    assert_fails(
        &dir,
        &["render", "missing.json", "-o", "x.png"],
        "cannot read missing.json",
    );
    std::fs::write(
        dir.join("foreign.svg"),
        r#"<svg xmlns="http://www.w3.org/2000/svg"/>"#,
    )
    .unwrap();
    assert_fails(
        &dir,
        &["render", "foreign.svg", "-o", "x.png"],
        "no XBSC scene",
    );
    std::fs::write(dir.join("broken.svg"), "<svg").unwrap();
    assert_fails(
        &dir,
        &["render", "broken.svg", "-o", "x.png"],
        "not well-formed XML",
    );
    std::fs::write(dir.join("bad.json"), "{").unwrap();
    assert_fails(&dir, &["render", "bad.json", "-o", "x.png"], "bad.json");
    assert_fails(
        &dir,
        &["render", "scene.json", "-o", "no-such-dir/x.png"],
        "the folder no-such-dir does not exist",
    );
    assert_fails(
        &dir,
        &[
            "render",
            "scene.json",
            "-o",
            "x.png",
            "--mode",
            "flat",
            "--constraints",
            "c.png",
        ],
        "--constraints",
    );
    for command in ["render", "export"] {
        let output = if command == "render" {
            "x.png"
        } else {
            "x.svg"
        };
        assert_fails(
            &dir,
            &[command, "scene.json", "-o", output, "--max-memory", "1M"],
            "more than the 1 MiB allowed by --max-memory; give --max-memory 65M",
        );
    }
    assert_fails(
        &dir,
        &["export", "missing.json", "-o", "x.svg"],
        "cannot read missing.json",
    );
    assert_fails(
        &dir,
        &["export", "scene.json", "-o", "x.svg", "--scale", "0"],
        "scale",
    );
    assert!(
        !dir.join("x.png").exists() && !dir.join("x.svg").exists(),
        "nothing written on failure"
    );
}

#[test]
fn renders_diffusion_curve_files() {
    let dir = workspace("xml");
    let xml =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../xbsc-render/tests/data/orzan/lady_bug.xml");
    let xml = xml.to_str().unwrap();
    let output = xbsc(
        &[
            "render",
            xml,
            "-o",
            "lady.png",
            "--width",
            "64",
            "--stats",
            "--constraints",
            "c.png",
        ],
        &dir,
    );
    assert!(output.status.success(), "{}", stderr(&output));
    assert_eq!(png_size(&dir.join("lady.png")), (64, 64));
    assert_eq!(png_size(&dir.join("c.png")), (64, 64));
    let stats: serde_json::Value = serde_json::from_slice(&output.stdout).unwrap();
    assert!(stats["fixed_pixels"].as_u64().unwrap() > 0);
    assert_fails(
        &dir,
        &["render", xml, "-o", "x.png", "--mode", "flat"],
        "only in diffuse mode",
    );
    std::fs::write(dir.join("bad.xml"), "<curve_set>").unwrap();
    assert_fails(&dir, &["render", "bad.xml", "-o", "x.png"], "bad.xml");
}

#[test]
fn the_memory_estimate_counts_the_domain_grown_beyond_the_canvas() {
    // fig03 with every radius 1000: the envelopes lie outside the 700 x 400 canvas, and the
    // solve covers a domain up to 16 times the picture. 200 MiB is enough for the picture's
    // own solve (about 90 MiB) but not for that domain's.
    let dir = workspace("grown-domain");
    let example =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/fig03-four-points.json");
    let mut scene: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(example).unwrap()).unwrap();
    for point in scene["strokes"][0]["points"].as_array_mut().unwrap() {
        point["r"] = serde_json::json!([1000, 1000]);
    }
    std::fs::write(dir.join("big.json"), scene.to_string()).unwrap();
    let args = ["render", "big.json", "-o", "big.png", "--threads", "1"];
    let mut limited = args.to_vec();
    limited.extend(["--max-memory", "200M"]);
    assert_fails(&dir, &limited, "diffuse render, solved on a");
    assert_fails(
        &dir,
        &limited,
        "pixel domain solved), more than the 200 MiB allowed",
    );
    assert!(!dir.join("big.png").exists());
    let output = xbsc(&args, &dir);
    assert!(output.status.success(), "{}", stderr(&output));
    // export and animate solve the same grown domain, and count it the same way.
    let limits = ["--max-memory", "200M"];
    for args in [
        vec!["export", "big.json", "-o", "big.svg"],
        vec![
            "animate",
            "big.json",
            "-o",
            "frames",
            "--mode",
            "diffuse",
            "--squash-to",
            "0.9",
            "--frames",
            "2",
            "--all",
        ],
    ] {
        let mut limited = args.clone();
        limited.extend(limits);
        assert_fails(&dir, &limited, "diffuse render, solved on a");
        assert_fails(
            &dir,
            &limited,
            "pixel domain solved), more than the 200 MiB allowed",
        );
    }
    assert!(!dir.join("big.svg").exists() && !dir.join("frames").exists());
}
