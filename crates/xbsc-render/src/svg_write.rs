//! SVG export: each stroke as a filled outline with its flat colours as a gradient, the diffused
//! image clipped to the strokes, and the scene itself in `<metadata>`.
//!
//! The document, in painting order:
//!
//! 1. `<metadata>` holding `<scene xmlns="urn:x-xbsc:scene">`, the scene JSON
//!    ([`xbsc::Scene::to_json_string`]) as escaped text, which [`crate::scene_from_svg`] reads
//!    back to an equal scene;
//! 2. a `<rect>` of the canvas background;
//! 3. `<g id="flat">`: each stroke in drawing order as a `<path>` of its painted region (SVG
//!    path data from kurbo, non-zero fill rule), filled with a `linearGradient` **along the
//!    stroke**. SVG gradients run along a straight line, so the gradient runs along the chord
//!    from the skeleton's first point to its last; its stops are the skeleton colours
//!    ([`xbsc::Skeleton::color_at`] with `across = 0`) at evenly spread parameters, placed at
//!    the projection of the skeleton point onto the chord (kept increasing, as SVG requires).
//!    The variation across the stroke (side 1 to side 2) is not shown by this layer; the
//!    diffused image above shows it. A stroke whose ends meet gets its mid colour, flat;
//! 4. `<g id="diffused">`: the diffuse render as a PNG data URI, clipped to the union of the
//!    strokes (unclipped when the canvas's `diffusion` is `canvas`).
//!
//! Coordinates are canvas pixels (`viewBox="0 0 width height"`).

use crate::diffuse::render_once;
use crate::layers::{geometry_options, stroke_layers};
use crate::svg_read::{escape_xml, escape_xml_text, SCENE_ELEMENT, SCENE_NAMESPACE};
use crate::{Image, RenderError, RenderOptions, Viewport};
use base64::Engine;
use kurbo::simplify::{simplify_bezpath, SimplifyOptions};
use std::fmt::Write;
use xbsc::{DiffusionExtent, Rgba, Scene, StrokeGeometry};

/// How many gradient stops a stroke's flat fill gets.
const GRADIENT_STOPS: usize = 17;

/// The SVG of `scene`, its diffused image rendered at `options.size`.
pub fn export_svg(scene: &Scene, options: &RenderOptions) -> Result<String, RenderError> {
    let (diffused, _) = render_once(scene, options)?;
    export_svg_with_image(scene, options, &diffused)
}

/// The SVG of `scene` with an already rendered diffused image (any size; it is stretched over
/// the canvas), for a caller that holds one, such as the editor's live view.
pub fn export_svg_with_image(
    scene: &Scene,
    options: &RenderOptions,
    diffused: &Image,
) -> Result<String, RenderError> {
    options.check()?;
    let viewport = Viewport::new(scene.canvas.width, scene.canvas.height, options.size)?;
    let (width, height) = (scene.canvas.width, scene.canvas.height);
    let geometry = geometry_options(&viewport, options.tolerance);
    let layers = stroke_layers(scene, &geometry);
    // Each region once, as curves within the flattening tolerance of its polygons.
    let paths: Vec<String> = layers
        .iter()
        .map(|(_, g)| path_data(&region_curves(g, geometry.tolerance)))
        .collect();

    let mut svg = svg_start(width, height, scene);

    let _ = writeln!(svg, "<defs>");
    for (index, (stroke, geometry)) in layers.iter().enumerate() {
        write_gradient(
            &mut svg,
            &format!("flat-{index}"),
            geometry,
            stroke.color_mode,
        );
    }
    let _ = writeln!(svg, r#"<clipPath id="strokes">"#);
    for path in &paths {
        let _ = writeln!(svg, r#"<path d="{path}" clip-rule="nonzero"/>"#);
    }
    let _ = writeln!(svg, "</clipPath>");
    let _ = writeln!(svg, "</defs>");

    let _ = writeln!(
        svg,
        r#"<rect id="background" width="{width}" height="{height}" fill="{}"{}/>"#,
        hex_rgb(&unit(scene.canvas.background)),
        opacity_attribute("fill-opacity", f64::from(scene.canvas.background.a) / 255.0)
    );
    let _ = writeln!(svg, r#"<g id="flat">"#);
    for (index, ((stroke, _), path)) in layers.iter().zip(&paths).enumerate() {
        let _ = writeln!(
            svg,
            r#"<path data-stroke-id="{}" d="{path}" fill="url(#flat-{index})" fill-rule="nonzero"/>"#,
            escape_xml(&stroke.id),
        );
    }
    let _ = writeln!(svg, "</g>");
    let png = base64::engine::general_purpose::STANDARD.encode(diffused.encode_png()?);
    let clip = match scene.canvas.diffusion {
        DiffusionExtent::Strokes => r#" clip-path="url(#strokes)""#,
        DiffusionExtent::Canvas => "",
    };
    let _ = writeln!(
        svg,
        r#"<g id="diffused"{clip}><image width="{width}" height="{height}" preserveAspectRatio="none" href="data:image/png;base64,{png}"/></g>"#
    );
    let _ = writeln!(svg, "</svg>");
    Ok(svg)
}

/// An SVG animation of the filled outlines of `frames` (the scenes of one sequence, each with
/// the same strokes in the same order), played by the browser itself with SMIL: each stroke is
/// one `<path>` whose `d` is `<animate>`d with `calcMode="discrete"`, one value a frame, each
/// shown for `1 / fps` s (`keyTimes` at `k / n`), repeating forever when `timing.looping`,
/// else holding the last frame. Path data cannot be interpolated between frames (their
/// outlines have different numbers of segments), so the picture steps from frame to frame as
/// the raster formats do. Each stroke's fill is one gradient along the stroke, as
/// [`export_svg`]'s flat layer (`flat-{stroke}`), whose end points and stops (offset, colour,
/// opacity) are animated the same way: Chromium cannot animate `fill` from one gradient to
/// another. Only what changes is animated. The diffused layer is left out. `source`, the animated scene, goes into `<metadata>`, so that
/// [`crate::scene_from_svg`] gives the animation back.
pub fn export_animated_svg(
    source: &Scene,
    frames: &[Scene],
    timing: crate::sequence::SequenceTiming,
    options: &RenderOptions,
) -> Result<String, RenderError> {
    options.check()?;
    let first = frames
        .first()
        .ok_or_else(|| RenderError::Size("an SVG animation needs at least 1 frame".into()))?;
    if !(timing.fps.is_finite() && timing.fps > 0.0) {
        return Err(RenderError::Size(format!(
            "the frame rate must be a number above 0, got {}",
            timing.fps
        )));
    }
    let (width, height) = (first.canvas.width, first.canvas.height);
    let viewport = Viewport::new(width, height, options.size)?;
    let geometry = geometry_options(&viewport, options.tolerance);
    let count = frames.len();
    // paths[frame][stroke], gradients[frame][stroke]
    let mut paths: Vec<Vec<String>> = Vec::with_capacity(count);
    let mut gradients: Vec<Vec<Gradient>> = Vec::with_capacity(count);
    let mut ids: Vec<String> = Vec::new();
    for (k, frame) in frames.iter().enumerate() {
        let layers = stroke_layers(frame, &geometry);
        let frame_ids: Vec<&str> = layers
            .iter()
            .map(|(stroke, _)| stroke.id.as_str())
            .collect();
        if k == 0 {
            ids = frame_ids.iter().map(|id| id.to_string()).collect();
        } else if frame_ids != ids {
            return Err(RenderError::Size(format!(
                "frame {k} of the SVG animation has other strokes than frame 0"
            )));
        }
        paths.push(
            layers
                .iter()
                .map(|(_, g)| path_data(&region_curves(g, geometry.tolerance)))
                .collect(),
        );
        gradients.push(
            layers
                .iter()
                .map(|(stroke, g)| gradient(g, stroke.color_mode))
                .collect(),
        );
    }
    let duration = count as f64 / timing.fps;
    let key_times: Vec<String> = (0..count)
        .map(|k| format!("{:.6}", k as f64 / count as f64))
        .collect();
    let key_times = key_times.join(";");
    let repeat = if timing.looping {
        r#" repeatCount="indefinite""#
    } else {
        r#" fill="freeze""#
    };
    let mut svg = svg_start(width, height, source);
    // `fill` cannot be animated between paint servers in every browser (Chromium paints
    // black), so each stroke has one gradient whose coordinates and stops are animated.
    let animate = |svg: &mut String, attribute: &str, values: Vec<String>| {
        if values.iter().all(|v| *v == values[0]) {
            return;
        }
        let _ = write!(
            svg,
            r#"<animate attributeName="{attribute}" dur="{duration}s" calcMode="discrete" keyTimes="{key_times}" values="{}"{repeat}/>"#,
            values.join(";")
        );
    };
    let _ = writeln!(svg, "<defs>");
    for index in 0..ids.len() {
        let first = &gradients[0][index];
        let _ = write!(
            svg,
            r#"<linearGradient id="flat-{index}" gradientUnits="userSpaceOnUse" x1="{}" y1="{}" x2="{}" y2="{}">"#,
            first.start.x, first.start.y, first.end.x, first.end.y
        );
        let coordinate = |pick: fn(&Gradient) -> f64| -> Vec<String> {
            gradients
                .iter()
                .map(|row| trim(pick(&row[index])))
                .collect()
        };
        animate(&mut svg, "x1", coordinate(|g| g.start.x));
        animate(&mut svg, "y1", coordinate(|g| g.start.y));
        animate(&mut svg, "x2", coordinate(|g| g.end.x));
        animate(&mut svg, "y2", coordinate(|g| g.end.y));
        // A stroke whose ends meet has one stop: repeat its last for the same count in every
        // frame, which paints the same.
        let stops = gradients
            .iter()
            .map(|row| row[index].stops.len())
            .max()
            .unwrap_or(1);
        let stop = |row: &[Gradient], j: usize| {
            let list = &row[index].stops;
            list[j.min(list.len() - 1)]
        };
        for j in 0..stops {
            let (offset, color) = stop(&gradients[0], j);
            let _ = write!(
                svg,
                r#"<stop offset="{offset:.6}" stop-color="{}" stop-opacity="{:.4}">"#,
                hex_rgb(&color),
                color[3]
            );
            let pick = |f: &dyn Fn(f64, &Rgba) -> String| -> Vec<String> {
                gradients
                    .iter()
                    .map(|row| {
                        let (offset, color) = stop(row, j);
                        f(offset, &color)
                    })
                    .collect()
            };
            animate(
                &mut svg,
                "offset",
                pick(&|offset, _| format!("{offset:.6}")),
            );
            animate(&mut svg, "stop-color", pick(&|_, color| hex_rgb(color)));
            animate(
                &mut svg,
                "stop-opacity",
                pick(&|_, color| format!("{:.4}", color[3])),
            );
            let _ = write!(svg, "</stop>");
        }
        let _ = writeln!(svg, "</linearGradient>");
    }
    let _ = writeln!(svg, "</defs>");
    let _ = writeln!(
        svg,
        r#"<rect id="background" width="{width}" height="{height}" fill="{}"{}/>"#,
        hex_rgb(&unit(first.canvas.background)),
        opacity_attribute("fill-opacity", f64::from(first.canvas.background.a) / 255.0)
    );
    let _ = writeln!(svg, r#"<g id="flat">"#);
    for (index, id) in ids.iter().enumerate() {
        let _ = write!(
            svg,
            r#"<path data-stroke-id="{}" d="{}" fill="url(#flat-{index})" fill-rule="nonzero">"#,
            escape_xml(id),
            paths[0][index]
        );
        animate(
            &mut svg,
            "d",
            paths.iter().map(|row| row[index].clone()).collect(),
        );
        let _ = writeln!(svg, "</path>");
    }
    let _ = writeln!(svg, "</g>");
    let _ = writeln!(svg, "</svg>");
    Ok(svg)
}

/// The smallest turn of a region's polygon that the SVG keeps as a corner (a flat cap's, a
/// point cap's tip); smaller turns are the flattening of a smooth curve (at 0.1 px, a 20 px
/// radius turns about 11° a segment).
const CORNER_DEGREES: f64 = 25.0;

/// The painted region of `geometry` as cubic Béziers: kurbo's `simplify_bezpath` fits curves
/// to the region's polygons within `accuracy` px, keeping the area, instead of the polygons'
/// hundreds of segments; corners as [`CORNER_DEGREES`] says. A contour the fit cannot shorten
/// (it subdivides some polygons into more pieces than they have) stays a polygon.
/// The XML declaration, the `<svg>` element of the canvas's size and the metadata carrying
/// `scene`, so that the file opens again as that scene.
fn svg_start(width: f64, height: f64, scene: &Scene) -> String {
    let mut svg = String::new();
    // `write!` to a String cannot fail.
    let _ = writeln!(svg, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
    let _ = writeln!(
        svg,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" viewBox="0 0 {width} {height}">"#
    );
    let _ = writeln!(
        svg,
        r#"<metadata><{SCENE_ELEMENT} xmlns="{SCENE_NAMESPACE}">{}</{SCENE_ELEMENT}></metadata>"#,
        escape_xml_text(&scene.to_json_string())
    );
    svg
}

fn region_curves(geometry: &StrokeGeometry, accuracy: f64) -> kurbo::BezPath {
    let options = SimplifyOptions::default().angle_thresh(CORNER_DEGREES.to_radians().tan());
    let mut out = kurbo::BezPath::new();
    let polygon = geometry.region_path();
    // One closed subpath per contour: fit each on its own.
    let mut contour = kurbo::BezPath::new();
    let flush = |contour: &mut kurbo::BezPath, out: &mut kurbo::BezPath| {
        if contour.elements().is_empty() {
            return;
        }
        let fitted = simplify_bezpath(contour.iter(), accuracy, &options);
        let best = if fitted.segments().count() < contour.segments().count() {
            fitted
        } else {
            std::mem::take(contour)
        };
        out.extend(best.iter());
        contour.truncate(0);
    };
    for element in polygon.iter() {
        if matches!(element, kurbo::PathEl::MoveTo(_)) {
            flush(&mut contour, &mut out);
        }
        contour.push(element);
    }
    flush(&mut contour, &mut out);
    out
}

/// SVG path data with coordinates to 1/1000 px (far below the flattening tolerance), so that a
/// coordinate takes a few characters rather than seventeen digits.
fn path_data(path: &kurbo::BezPath) -> String {
    let mut d = String::new();
    let put = |d: &mut String, command: char, points: &[kurbo::Point]| {
        d.push(command);
        for (i, p) in points.iter().enumerate() {
            if i > 0 {
                d.push(' ');
            }
            let _ = write!(d, "{},{}", trim(p.x), trim(p.y));
        }
    };
    for element in path.iter() {
        match element {
            kurbo::PathEl::MoveTo(p) => put(&mut d, 'M', &[p]),
            kurbo::PathEl::LineTo(p) => put(&mut d, 'L', &[p]),
            kurbo::PathEl::QuadTo(a, p) => put(&mut d, 'Q', &[a, p]),
            kurbo::PathEl::CurveTo(a, b, p) => put(&mut d, 'C', &[a, b, p]),
            kurbo::PathEl::ClosePath => d.push('Z'),
        }
    }
    d
}

/// `value` to three decimals without trailing zeros (`-0` as `0`).
fn trim(value: f64) -> String {
    let text = format!("{value:.3}");
    let text = text.trim_end_matches('0').trim_end_matches('.');
    if text == "-0" || text.is_empty() {
        "0".to_owned()
    } else {
        text.to_owned()
    }
}

/// A stroke's flat fill as an SVG gradient: along the chord of its skeleton, from `start` to
/// `end`, with its stops (offset, colour); a single stop, the mid colour, for a stroke whose
/// ends meet.
struct Gradient {
    start: kurbo::Point,
    end: kurbo::Point,
    stops: Vec<(f64, Rgba)>,
}

fn gradient(geometry: &StrokeGeometry, mode: xbsc::ColorMode) -> Gradient {
    let skeleton = &geometry.skeleton;
    let (start, end) = (skeleton.point(0.0), skeleton.point(1.0));
    let chord = end - start;
    let length_squared = chord.hypot2();
    let tiny = (1e-9 * (1.0 + skeleton.extent())).powi(2);
    let stops = if length_squared <= tiny {
        vec![(0.0, skeleton.color_at(0.5, 0.0, mode))]
    } else {
        let mut offset = 0.0f64;
        (0..GRADIENT_STOPS)
            .map(|k| {
                let t = k as f64 / (GRADIENT_STOPS - 1) as f64;
                let along = (skeleton.point(t) - start).dot(chord) / length_squared;
                offset = along.clamp(offset, 1.0);
                (offset, skeleton.color_at(t, 0.0, mode))
            })
            .collect()
    };
    Gradient { start, end, stops }
}

/// The `linearGradient` `id` along the chord of the stroke's skeleton.
fn write_gradient(svg: &mut String, id: &str, geometry: &StrokeGeometry, mode: xbsc::ColorMode) {
    let Gradient { start, end, stops } = gradient(geometry, mode);
    let _ = write!(
        svg,
        r#"<linearGradient id="{id}" gradientUnits="userSpaceOnUse" x1="{}" y1="{}" x2="{}" y2="{}">"#,
        start.x, start.y, end.x, end.y
    );
    for (offset, color) in &stops {
        write_stop(svg, *offset, color);
    }
    let _ = writeln!(svg, "</linearGradient>");
}

fn write_stop(svg: &mut String, offset: f64, color: &Rgba) {
    let _ = write!(
        svg,
        r#"<stop offset="{offset:.6}" stop-color="{}"{}/>"#,
        hex_rgb(color),
        opacity_attribute("stop-opacity", color[3])
    );
}

/// ` name="value"` unless the value is 1, the SVG default.
fn opacity_attribute(name: &str, value: f64) -> String {
    if value >= 1.0 {
        String::new()
    } else {
        format!(r#" {name}="{value:.4}""#)
    }
}

fn unit(color: xbsc::Color) -> Rgba {
    [color.r, color.g, color.b, color.a].map(|c| f64::from(c) / 255.0)
}

/// `#rrggbb` of a colour's first three channels in `0..=1`.
fn hex_rgb(color: &Rgba) -> String {
    let byte = |v: f64| (v * 255.0).round().clamp(0.0, 255.0) as u8;
    format!(
        "#{:02x}{:02x}{:02x}",
        byte(color[0]),
        byte(color[1]),
        byte(color[2])
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hex_and_opacity() {
        assert_eq!(hex_rgb(&[1.0, 0.0, 0.5, 1.0]), "#ff0080");
        assert_eq!(opacity_attribute("stop-opacity", 1.0), "");
        assert_eq!(
            opacity_attribute("stop-opacity", 0.5),
            r#" stop-opacity="0.5000""#
        );
    }

    #[test]
    fn path_data_is_short_and_reads_back() {
        assert_eq!(trim(100.0), "100");
        assert_eq!(trim(-0.0001), "0");
        assert_eq!(trim(12.3456), "12.346");
        let mut path = kurbo::BezPath::new();
        path.move_to((1.0, 2.5));
        path.curve_to((3.0, 4.0), (5.1234, 6.0), (7.0, -8.0));
        path.close_path();
        let d = path_data(&path);
        assert_eq!(d, "M1,2.5C3,4 5.123,6 7,-8Z");
        assert_eq!(kurbo::BezPath::from_svg(&d).unwrap().elements().len(), 3);
    }

    #[test]
    fn regions_are_written_as_a_few_curves_that_keep_the_area() {
        let scene = Scene::from_json_str(include_str!("../../../examples/apple.json")).unwrap();
        let options = xbsc::GeometryOptions::DEFAULT;
        let mut total = (0, 0);
        for stroke in &scene.strokes {
            let g = StrokeGeometry::new(stroke, &options);
            let polygon = g.region_path();
            let curves = region_curves(&g, options.tolerance);
            let area = |p: &kurbo::BezPath| kurbo::Shape::area(p).abs();
            let (a, b) = (area(&polygon), area(&curves));
            assert!((a - b).abs() <= 1e-3 * a, "{}: {a} vs {b}", stroke.id);
            let (n, m) = (curves.segments().count(), polygon.segments().count());
            assert!(n <= m, "{}: {n} curves for {m} segments", stroke.id);
            total = (total.0 + n, total.1 + m);
        }
        // Over the apple, at least 30 % fewer pieces than the polygons have segments.
        assert!(10 * total.0 <= 7 * total.1, "{total:?}");
    }
}
