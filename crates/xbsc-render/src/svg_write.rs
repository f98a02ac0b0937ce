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

use crate::diffuse::DiffusionSession;
use crate::layers::{geometry_options, stroke_layers};
use crate::svg_read::{escape_xml, escape_xml_text, SCENE_ELEMENT, SCENE_NAMESPACE};
use crate::{Image, RenderError, RenderOptions, Viewport};
use base64::Engine;
use std::fmt::Write;
use xbsc::{DiffusionExtent, Rgba, Scene, StrokeGeometry};

/// How many gradient stops a stroke's flat fill gets.
const GRADIENT_STOPS: usize = 17;

/// The SVG of `scene`, its diffused image rendered at `options.size`.
pub fn export_svg(scene: &Scene, options: &RenderOptions) -> Result<String, RenderError> {
    let (diffused, _) = DiffusionSession::single().render(scene, options)?;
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
    let layers = stroke_layers(scene, &geometry_options(&viewport, options.tolerance));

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

    let _ = writeln!(svg, "<defs>");
    for (index, (stroke, geometry)) in layers.iter().enumerate() {
        write_gradient(&mut svg, index, geometry, stroke.color_mode);
    }
    let _ = writeln!(svg, r#"<clipPath id="strokes">"#);
    for (_, geometry) in &layers {
        let _ = writeln!(
            svg,
            r#"<path d="{}" clip-rule="nonzero"/>"#,
            geometry.region_svg_path()
        );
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
    for (index, (stroke, geometry)) in layers.iter().enumerate() {
        let _ = writeln!(
            svg,
            r#"<path data-stroke-id="{}" d="{}" fill="url(#flat-{index})" fill-rule="nonzero"/>"#,
            escape_xml(&stroke.id),
            geometry.region_svg_path()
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

/// The `linearGradient` `flat-{index}` along the chord of the stroke's skeleton.
fn write_gradient(
    svg: &mut String,
    index: usize,
    geometry: &StrokeGeometry,
    mode: xbsc::ColorMode,
) {
    let skeleton = &geometry.skeleton;
    let (start, end) = (skeleton.point(0.0), skeleton.point(1.0));
    let chord = end - start;
    let length_squared = chord.hypot2();
    let tiny = (1e-9 * (1.0 + skeleton.extent())).powi(2);
    let _ = write!(
        svg,
        r#"<linearGradient id="flat-{index}" gradientUnits="userSpaceOnUse" x1="{}" y1="{}" x2="{}" y2="{}">"#,
        start.x, start.y, end.x, end.y
    );
    if length_squared <= tiny {
        let color = skeleton.color_at(0.5, 0.0, mode);
        write_stop(svg, 0.0, &color);
    } else {
        let mut offset = 0.0f64;
        for k in 0..GRADIENT_STOPS {
            let t = k as f64 / (GRADIENT_STOPS - 1) as f64;
            let along = (skeleton.point(t) - start).dot(chord) / length_squared;
            offset = along.clamp(offset, 1.0);
            write_stop(svg, offset, &skeleton.color_at(t, 0.0, mode));
        }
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
}
