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
