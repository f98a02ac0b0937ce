//! A stroke larger than the canvas: its envelopes lie outside the picture, so the diffusion is
//! solved on a domain grown to cover them, and the picture shows the stroke's colours.

use xbsc::Scene;
use xbsc_render::{render, render_rgba, RenderMode, RenderOptions};

fn scene(radius: f64, colours: [&str; 2]) -> Scene {
    let point = |x: f64, y: f64| {
        format!(
            r#"{{"x":{x},"y":{y},"r":[{radius},{radius}],"color":["{}","{}"]}}"#,
            colours[0], colours[1]
        )
    };
    let text = format!(
        r##"{{"format":"xbsc","version":1,"canvas":{{"width":100,"height":80,"background":"#ffffff"}},
        "strokes":[{{"id":"s","degree":3,"points":[{},{},{},{}]}}]}}"##,
        point(20.0, 50.0),
        point(40.0, 20.0),
        point(60.0, 60.0),
        point(80.0, 30.0)
    );
    Scene::from_json_str(&text).unwrap()
}

#[test]
fn a_stroke_larger_than_the_canvas_shows_its_inner_colours() {
    // Radius 100 on a 100 x 80 canvas: both envelopes and both caps are outside it.
    let scene = scene(100.0, ["#d02020", "#d02020"]);
    let rendered = render(&scene, RenderMode::Diffuse, &RenderOptions::DEFAULT).unwrap();
    let report = rendered.diffusion.unwrap();
    assert!(report.fixed_pixels > 0);
    // What was solved is larger than the picture.
    assert!(report.constraints.width() > 100 && report.constraints.height() > 80);
    let image = rendered.image;
    assert_eq!((image.width(), image.height()), (100, 80));
    for pixel in image.pixels().chunks_exact(4) {
        for (value, expected) in pixel.iter().zip([0xd0u8, 0x20, 0x20, 0xff]) {
            assert!(value.abs_diff(expected) <= 2, "{pixel:?}");
        }
    }
}

#[test]
fn a_stroke_larger_than_the_canvas_blends_its_two_sides_as_flat_mode_does() {
    // Side 1 (up, for a stroke drawn left to right) blue, side 2 red: the top of the picture
    // is bluer than the bottom, as in the flat render.
    let scene = scene(100.0, ["#2040e0", "#e04020"]);
    let options = RenderOptions::DEFAULT;
    for mode in [RenderMode::Diffuse, RenderMode::Flat] {
        let image = render_rgba(&scene, mode, &options).unwrap();
        let top = image.pixel(50, 2).unwrap();
        let bottom = image.pixel(50, 77).unwrap();
        assert!(
            top[2] > bottom[2] + 10 && bottom[0] > top[0] + 10,
            "{mode:?}: {top:?} {bottom:?}"
        );
        assert!(image
            .pixels()
            .chunks_exact(4)
            .all(|p| p != [255, 255, 255, 255]));
    }
}

#[test]
fn a_stroke_wholly_outside_the_canvas_grows_nothing() {
    let mut scene = scene(5.0, ["#d02020", "#2020d0"]);
    for point in &mut scene.strokes[0].points {
        point.x += 500.0;
    }
    let report = render(&scene, RenderMode::Diffuse, &RenderOptions::DEFAULT)
        .unwrap()
        .diffusion
        .unwrap();
    assert_eq!(report.fixed_pixels, 0);
    assert_eq!(
        (report.constraints.width(), report.constraints.height()),
        (100, 80)
    );
}

#[test]
fn a_stroke_inside_the_canvas_solves_on_the_canvas_alone() {
    let scene = scene(5.0, ["#d02020", "#2020d0"]);
    let report = render(&scene, RenderMode::Diffuse, &RenderOptions::DEFAULT)
        .unwrap()
        .diffusion
        .unwrap();
    assert_eq!(
        (report.constraints.width(), report.constraints.height()),
        (100, 80)
    );
}
