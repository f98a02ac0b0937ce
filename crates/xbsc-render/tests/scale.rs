//! The same look at any resolution: a render at twice the size, halved, matches the render at
//! the size itself.

mod common;

use xbsc_render::image::compare;
use xbsc_render::{render_rgba, RenderMode, RenderOptions};

fn check(mode: RenderMode, min_psnr_db: f64) {
    let scene = common::leaf();
    let single = render_rgba(&scene, mode, &RenderOptions::DEFAULT).unwrap();
    let double = render_rgba(&scene, mode, &RenderOptions::DEFAULT.with_scale(2.0)).unwrap();
    assert_eq!(
        (double.width(), double.height()),
        (2 * single.width(), 2 * single.height())
    );
    let halved = double.downsample_2x().unwrap();
    let difference = compare(&single, &halved).unwrap();
    assert!(difference.psnr_db >= min_psnr_db, "{mode}: {difference:?}");
}

#[test]
fn flat_looks_the_same_at_twice_the_size() {
    check(RenderMode::Flat, 45.0);
}

#[test]
fn outline_looks_the_same_at_twice_the_size() {
    check(RenderMode::Outline, 32.0);
}

#[test]
fn diffuse_looks_the_same_at_twice_the_size() {
    check(RenderMode::Diffuse, 40.0);
}

/// A slanted stroke with outer colours, diffused over the whole canvas: its outline is a jump
/// in the solution, which the render anti-aliases by the outline's coverage.
fn slanted_canvas_stroke() -> xbsc::Scene {
    let text = r##"{
  "format": "xbsc", "version": 1,
  "canvas": { "width": 160, "height": 120, "background": "#000000", "diffusion": "canvas" },
  "strokes": [ {
    "id": "slant", "degree": 1,
    "caps": { "start": { "shape": "round" }, "end": { "shape": "round" } },
    "points": [
      { "x": 25, "y": 95, "r": [14, 14], "color": ["#e03020", "#f0d040"], "outer": ["#2040c0", "#20a0c0"] },
      { "x": 135, "y": 25, "r": [14, 14], "color": ["#e03020", "#f0d040"], "outer": ["#2040c0", "#20a0c0"] }
    ]
  } ]
}"##;
    xbsc::Scene::from_json_str(text).unwrap()
}

#[test]
fn canvas_diffusion_edges_look_the_same_at_twice_the_size() {
    let scene = slanted_canvas_stroke();
    let single = render_rgba(&scene, RenderMode::Diffuse, &RenderOptions::DEFAULT).unwrap();
    let double = render_rgba(
        &scene,
        RenderMode::Diffuse,
        &RenderOptions::DEFAULT.with_scale(2.0),
    )
    .unwrap();
    let difference = compare(&single, &double.downsample_2x().unwrap()).unwrap();
    // 35 dB with the stair-stepped edges of the plain solution.
    assert!(difference.psnr_db >= 42.0, "{difference:?}");
}
