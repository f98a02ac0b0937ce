//! `xbsc diffuse` end to end: the output keeps the fixed pixels and fills the others; bad input
//! is refused with exit 1 and a message that names the problem.

mod common;

use common::{stderr, xbsc_in as xbsc};
use std::path::PathBuf;
use xbsc_diffuse::Constraints;
use xbsc_render::Image;

/// A fresh directory for one test.
fn workspace(name: &str) -> PathBuf {
    common::fresh_directory("diffuse", name)
}

/// A 64 x 48 constraint image: a closed red/blue curve and a green corner pixel.
fn constraint_png() -> (Vec<u8>, Vec<u8>) {
    let mut constraints = Constraints::new(64, 48, 3).unwrap();
    let ring: Vec<(f64, f64)> = (0..24)
        .map(|k| {
            let angle = k as f64 / 24.0 * std::f64::consts::TAU;
            (32.0 + 15.0 * angle.cos(), 24.0 + 12.0 * angle.sin())
        })
        .collect();
    constraints.draw_polyline(
        &ring,
        &[Some([1.0, 0.0, 0.0, 1.0]); 24],
        &[Some([0.0, 0.0, 1.0, 1.0]); 24],
        true,
    );
    constraints.set_fixed(0, 0, &[0.0, 1.0, 0.0]);
    let rgba = constraints.to_rgba8();
    let png = Image::from_rgba(64, 48, rgba.clone())
        .unwrap()
        .encode_png()
        .unwrap();
    (png, rgba)
}

#[test]
fn diffuses_keeping_the_fixed_pixels_and_prints_stats() {
    let directory = workspace("ok");
    let (png, rgba) = constraint_png();
    std::fs::write(directory.join("in.png"), png).unwrap();
    let output = xbsc(
        &["diffuse", "in.png", "-o", "out.png", "--stats"],
        &directory,
    );
    assert!(output.status.success(), "{}", stderr(&output));
    let line = String::from_utf8(output.stdout).unwrap();
    assert_eq!(line.lines().count(), 1, "{line}");
    let stats: serde_json::Value = serde_json::from_str(line.trim()).unwrap();
    let fixed = rgba.chunks(4).filter(|p| p[3] == 255).count();
    assert_eq!(stats["width"], 64);
    assert_eq!(stats["height"], 48);
    assert_eq!(stats["fixed_pixels"], fixed);
    assert!(
        stats["ms"].as_f64().unwrap() >= 0.0 && stats["iterations"].as_u64().unwrap() >= 1,
        "{stats}"
    );

    let out = Image::decode_png(&std::fs::read(directory.join("out.png")).unwrap()).unwrap();
    assert_eq!((out.width(), out.height()), (64, 48));
    for (got, given) in out.pixels().chunks(4).zip(rgba.chunks(4)) {
        assert_eq!(got[3], 255, "opaque");
        if given[3] == 255 {
            assert_eq!(got, given, "fixed pixels are kept exactly");
        }
    }
    // With y down the ring's angle runs clockwise on screen, so its inside is on the right:
    // blue, closed off by the curve; outside, red dominates away from the green corner.
    assert_eq!(out.pixel(32, 24).unwrap(), [0, 0, 255, 255]);
    let corner = out.pixel(63, 47).unwrap();
    assert!(corner[0] > 200 && corner[2] < 30, "{corner:?}");
    let leftovers: Vec<_> = std::fs::read_dir(&directory)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(leftovers.len(), 2, "no temporary files left: {leftovers:?}");
}

#[test]
fn no_fixed_pixel_is_exit_1() {
    let directory = workspace("empty");
    std::fs::write(
        directory.join("in.png"),
        Image::from_rgba(8, 8, vec![0; 256])
            .unwrap()
            .encode_png()
            .unwrap(),
    )
    .unwrap();
    let output = xbsc(&["diffuse", "in.png", "-o", "out.png"], &directory);
    assert_eq!(output.status.code(), Some(1));
    assert!(
        stderr(&output).contains("no fixed pixel"),
        "{}",
        stderr(&output)
    );
    assert!(!directory.join("out.png").exists());
}

#[test]
fn files_that_are_not_8_bit_rgba_pngs_are_exit_1_saying_what_they_are() {
    let directory = workspace("bad");
    let (png, _) = constraint_png();
    // The IHDR's bit depth and colour type bytes, rewritten: the check reads them first.
    let mut rgb = png.clone();
    rgb[25] = 2;
    let mut sixteen = png.clone();
    sixteen[24] = 16;
    let cases: [(&str, Vec<u8>, &str); 5] = [
        ("text.png", b"hello, not a picture".to_vec(), "not a PNG"),
        ("rgb.png", rgb, "got 8-bit RGB"),
        ("deep.png", sixteen, "got 16-bit RGBA"),
        ("short.png", png[..20].to_vec(), "IHDR"),
        ("cut.png", png[..png.len() / 2].to_vec(), "cannot decode"),
    ];
    for (name, bytes, words) in cases {
        std::fs::write(directory.join(name), bytes).unwrap();
        let output = xbsc(&["diffuse", name, "-o", "out.png"], &directory);
        assert_eq!(output.status.code(), Some(1), "{name}");
        let message = stderr(&output);
        assert!(
            message.contains(words) && message.contains(name),
            "{name}: {message}"
        );
    }
    let output = xbsc(&["diffuse", "missing.png", "-o", "out.png"], &directory);
    assert_eq!(output.status.code(), Some(1));
    assert!(stderr(&output).contains("missing.png"));
    assert!(!directory.join("out.png").exists());
}

#[test]
fn any_thread_count_gives_the_same_file_and_zero_threads_is_refused() {
    let directory = workspace("threads");
    let (png, _) = constraint_png();
    std::fs::write(directory.join("in.png"), png).unwrap();
    let mut files = Vec::new();
    for threads in ["1", "2", "3"] {
        let out = format!("out-{threads}.png");
        let output = xbsc(
            &["diffuse", "in.png", "-o", &out, "--threads", threads],
            &directory,
        );
        assert!(output.status.success(), "{}", stderr(&output));
        files.push(std::fs::read(directory.join(&out)).unwrap());
    }
    assert!(files.windows(2).all(|pair| pair[0] == pair[1]));
    let output = xbsc(
        &["diffuse", "in.png", "-o", "zero.png", "--threads", "0"],
        &directory,
    );
    assert!(!output.status.success());
    assert!(stderr(&output).contains("--threads"), "{}", stderr(&output));
    assert!(!directory.join("zero.png").exists());
}
