//! What each mode paints, checked against closed-form expectations on simple scenes.

mod common;

use common::{bar, leaf};
use xbsc_render::image::compare;
use xbsc_render::{render, render_rgba, DiffusionSession, Image, RenderMode, RenderOptions};

fn pixel(image: &Image, x: u32, y: u32) -> [u8; 4] {
    image.pixel(x, y).unwrap()
}

fn close(a: [u8; 4], b: [u8; 4], tolerance: u8) -> bool {
    a.iter().zip(b).all(|(&x, y)| x.abs_diff(y) <= tolerance)
}

#[test]
fn flat_fills_a_one_colour_stroke_with_its_colour() {
    let scene = bar("#cc3311", "#cc3311", "#ffffff", "strokes");
    let image = render_rgba(&scene, RenderMode::Flat, &RenderOptions::DEFAULT).unwrap();
    assert_eq!((image.width(), image.height()), (120, 80));
    for (x, y) in [(25, 30), (60, 40), (95, 50)] {
        assert_eq!(
            pixel(&image, x, y),
            [0xcc, 0x33, 0x11, 255],
            "inside at {x},{y}"
        );
    }
    for (x, y) in [(10, 40), (110, 40), (60, 20), (60, 60)] {
        assert_eq!(
            pixel(&image, x, y),
            [255, 255, 255, 255],
            "outside at {x},{y}"
        );
    }
}

#[test]
fn flat_covers_the_stroke_area() {
    // The bar covers 80 × 24 = 1920 px²; the anti-aliased coverage sums to that.
    let scene = bar("#000000", "#000000", "#ffffff", "strokes");
    let image = render_rgba(&scene, RenderMode::Flat, &RenderOptions::DEFAULT).unwrap();
    let covered: f64 = image
        .pixels()
        .chunks_exact(4)
        .map(|p| 1.0 - f64::from(p[0]) / 255.0)
        .sum();
    assert!((covered - 1920.0).abs() < 2.0, "covered {covered} px²");
}

#[test]
fn flat_blends_linearly_from_side_one_to_side_two() {
    // Side 1 (above) red, side 2 (below) blue, equal radii: the colour at height y is
    // red + (y − 28) / 24 × (blue − red) at pixel centres y + 0.5.
    let scene = bar("#ff0000", "#0000ff", "#ffffff", "strokes");
    let image = render_rgba(&scene, RenderMode::Flat, &RenderOptions::DEFAULT).unwrap();
    for y in 29..51u32 {
        let f = (f64::from(y) + 0.5 - 28.0) / 24.0;
        let expected = [
            (255.0 * (1.0 - f)).round() as u8,
            0,
            (255.0 * f).round() as u8,
            255,
        ];
        let got = pixel(&image, 60, y);
        assert!(
            close(got, expected, 2),
            "row {y}: {got:?}, expected {expected:?}"
        );
    }
}

#[test]
fn flat_draws_markings_over_their_parent() {
    let scene = leaf();
    let image = render_rgba(&scene, RenderMode::Flat, &RenderOptions::DEFAULT).unwrap();
    // A point on the vein's skeleton (the middle control point's neighbourhood) is pale.
    let p = pixel(&image, 75, 47);
    assert!(p[0] > 200 && p[1] > 200, "vein colour {p:?}");
}

#[test]
fn diffuse_of_a_one_colour_stroke_is_that_colour() {
    // A harmonic function with constant boundary values is that constant.
    let scene = bar("#3366cc", "#3366cc", "#000000", "strokes");
    let rendered = render(&scene, RenderMode::Diffuse, &RenderOptions::DEFAULT).unwrap();
    let image = &rendered.image;
    for (x, y) in [(25, 32), (60, 40), (95, 48)] {
        assert!(
            close(pixel(image, x, y), [0x33, 0x66, 0xcc, 255], 1),
            "inside at {x},{y}"
        );
    }
    assert_eq!(
        pixel(image, 5, 5),
        [0, 0, 0, 255],
        "outside is the background"
    );
    let report = rendered.diffusion.unwrap();
    assert!(report.fixed_pixels > 0);
    assert_eq!(report.constraints.width(), 120);
    assert!(report.stats.unwrap().converged);
}

#[test]
fn diffuse_blends_the_two_sides_without_a_seam() {
    let scene = bar("#ff0000", "#0000ff", "#ffffff", "strokes");
    let image = render_rgba(&scene, RenderMode::Diffuse, &RenderOptions::DEFAULT).unwrap();
    let column: Vec<[u8; 4]> = (30..51).map(|y| pixel(&image, 60, y)).collect();
    // Red falls and blue rises monotonically down the column, in small steps.
    for pair in column.windows(2) {
        assert!(
            pair[1][0] <= pair[0][0] && pair[1][2] >= pair[0][2],
            "not monotone: {column:?}"
        );
        assert!(pair[0][0] - pair[1][0] <= 24, "a jump: {column:?}");
    }
    // Halfway across, the two colours are mixed about evenly.
    let middle = pixel(&image, 60, 40);
    assert!(
        (middle[0] as i32 - middle[2] as i32).abs() < 40,
        "middle {middle:?}"
    );
}

#[test]
fn diffuse_over_the_canvas_spreads_colour_outside() {
    let scene = bar("#ff0000", "#ff0000", "#ffffff", "canvas");
    let image = render_rgba(&scene, RenderMode::Diffuse, &RenderOptions::DEFAULT).unwrap();
    // No outer colours, so nothing holds the outside back: it is red too.
    assert!(
        close(pixel(&image, 5, 5), [255, 0, 0, 255], 2),
        "{:?}",
        pixel(&image, 5, 5)
    );
    let strokes_only = render_rgba(
        &bar("#ff0000", "#ff0000", "#ffffff", "strokes"),
        RenderMode::Diffuse,
        &RenderOptions::DEFAULT,
    )
    .unwrap();
    assert_eq!(pixel(&strokes_only, 5, 5), [255, 255, 255, 255]);
}

#[test]
fn canvas_diffusion_edges_against_a_transparent_side_have_no_dark_fringe() {
    // A red disc whose outside is held transparent, over white: its anti-aliased edge mixes
    // red into white, so red stays full everywhere; mixing straight-alpha colours would pull
    // the transparent side's black into the edge.
    let text = r##"{
  "format": "xbsc", "version": 1,
  "canvas": { "width": 100, "height": 100, "background": "#ffffff", "diffusion": "canvas" },
  "strokes": [ {
    "id": "disc", "degree": 1,
    "caps": { "start": { "shape": "round" }, "end": { "shape": "round" } },
    "points": [
      { "x": 40, "y": 45, "r": [22, 22], "color": ["#ff0000", "#ff0000"], "outer": ["#00000000", "#00000000"] },
      { "x": 60, "y": 55, "r": [22, 22], "color": ["#ff0000", "#ff0000"], "outer": ["#00000000", "#00000000"] }
    ]
  } ]
}"##;
    let scene = xbsc::Scene::from_json_str(text).unwrap();
    let image = render_rgba(&scene, RenderMode::Diffuse, &RenderOptions::DEFAULT).unwrap();
    let (mut edge, mut darkest_red) = (0, 255);
    for p in image.pixels().chunks_exact(4) {
        darkest_red = darkest_red.min(p[0]);
        if (30..225).contains(&p[1]) {
            edge += 1;
        }
    }
    assert!(
        edge > 50,
        "{edge} edge pixels: the edge is not anti-aliased"
    );
    assert!(darkest_red >= 250, "a pixel has red {darkest_red}");
}

#[test]
fn diffuse_of_an_empty_scene_is_the_background() {
    let mut scene = bar("#ff0000", "#ff0000", "#102030", "strokes");
    scene.strokes.clear();
    let rendered = render(&scene, RenderMode::Diffuse, &RenderOptions::DEFAULT).unwrap();
    assert!(rendered
        .image
        .pixels()
        .chunks_exact(4)
        .all(|p| p == [0x10, 0x20, 0x30, 255]));
    assert_eq!(rendered.diffusion.unwrap().fixed_pixels, 0);
}

#[test]
fn outline_draws_the_skeleton_in_white_on_dark() {
    let scene = bar("#ff0000", "#0000ff", "#ffffff", "strokes");
    let image = render_rgba(&scene, RenderMode::Outline, &RenderOptions::DEFAULT).unwrap();
    let on_skeleton = pixel(&image, 60, 40);
    assert!(
        on_skeleton.iter().all(|&c| c > 200),
        "skeleton {on_skeleton:?}"
    );
    assert_eq!(pixel(&image, 60, 70), xbsc_render::outline_view::BACKGROUND);
    // Side 1's envelope (y = 28, above) is green, side 2's (y = 52, below) purple.
    let side_one = pixel(&image, 60, 28);
    let side_two = pixel(&image, 60, 52);
    assert!(
        side_one[1] > side_one[0] && side_one[1] > side_one[2],
        "side 1 {side_one:?}"
    );
    assert!(
        side_two[2] > side_two[1] && side_two[0] > side_two[1],
        "side 2 {side_two:?}"
    );
}

#[test]
fn a_session_warm_starts_from_its_previous_solution() {
    let scene = leaf();
    let options = RenderOptions::DEFAULT;
    let mut session = DiffusionSession::new();
    let (cold, cold_report) = session.render(&scene, &options).unwrap();
    let (warm, warm_report) = session.render(&scene, &options).unwrap();
    let (cold_stats, warm_stats) = (cold_report.stats.unwrap(), warm_report.stats.unwrap());
    assert!(
        warm_stats.iterations < cold_stats.iterations,
        "warm {warm_stats:?} cold {cold_stats:?}"
    );
    assert!(compare(&cold, &warm).unwrap().max_error <= 2);
    // A different size starts over, and still solves.
    let (half, _) = session.render(&scene, &options.with_scale(0.5)).unwrap();
    assert_eq!((half.width(), half.height()), (80, 60));
}

#[test]
fn sizes_follow_scale_and_width() {
    let scene = leaf();
    let image = render_rgba(
        &scene,
        RenderMode::Flat,
        &RenderOptions::DEFAULT.with_width(400),
    )
    .unwrap();
    assert_eq!((image.width(), image.height()), (400, 300));
    let image = render_rgba(
        &scene,
        RenderMode::Outline,
        &RenderOptions::DEFAULT.with_scale(0.25),
    )
    .unwrap();
    assert_eq!((image.width(), image.height()), (40, 30));
}

#[test]
fn zero_and_huge_sizes_fail_before_allocating() {
    let scene = leaf();
    for mode in RenderMode::ALL {
        for options in [
            RenderOptions::DEFAULT.with_scale(0.0),
            RenderOptions::DEFAULT.with_width(0),
            RenderOptions::DEFAULT.with_scale(1e9),
            RenderOptions::DEFAULT.with_width(100_000),
            RenderOptions::DEFAULT.with_scale(60.0),
        ] {
            let error = render(&scene, mode, &options).unwrap_err();
            assert!(
                matches!(error, xbsc_render::RenderError::Size(_)),
                "{mode}: {error}"
            );
        }
    }
}

#[test]
fn diffuse_strokes_cover_the_curves_below_them() {
    // A blue bar drawn across a red one: inside the blue bar, even on the red bar's envelopes,
    // only the blue bar's own curves count, so it is uniformly blue.
    let mut scene = bar("#ff0000", "#ff0000", "#ffffff", "strokes");
    let mut cross = scene.strokes[0].clone();
    cross.id = "cross".into();
    for (point, (x, y)) in cross.points.iter_mut().zip([(60.0, 10.0), (60.0, 70.0)]) {
        point.x = x;
        point.y = y;
        point.color = [xbsc::Color::rgb(0, 0, 255); 2];
    }
    scene.strokes.push(cross);
    let image = render_rgba(&scene, RenderMode::Diffuse, &RenderOptions::DEFAULT).unwrap();
    // (60, 28) and (60, 52) lie on the red bar's envelopes, inside the blue bar.
    for y in [15, 28, 40, 52, 65] {
        assert!(
            close(pixel(&image, 60, y), [0, 0, 255, 255], 2),
            "at 60,{y}: {:?}",
            pixel(&image, 60, y)
        );
    }
    // The red bar, bounded by its red envelopes and the blue bar's blue curves, is red far from
    // the crossing, with blue spreading into it near the crossing.
    let far = pixel(&image, 22, 40);
    let near = pixel(&image, 45, 40);
    assert!(far[0] > 200 && far[2] < 60, "far {far:?}");
    assert!(near[2] > far[2], "near {near:?} far {far:?}");
}
