//! Writing a scene as JSON, in the field order of `docs/FORMAT.md`, defaults left out.

use super::json::{write_compact, write_pretty, Json};
use super::{
    Canvas, Cap, Caps, Color, ColorMode, ControlPoint, DiffusionExtent, OutlineMode, Scene, Stroke,
    FORMAT_NAME, FORMAT_VERSION,
};
use std::borrow::Cow;

pub(super) fn write_scene(scene: &Scene) -> String {
    let mut text = String::new();
    write_pretty(&tree(scene), &mut text);
    text
}

/// The scene on one line, for programs (the editor's `JSON.parse`): the same fields as
/// [`write_scene`], without the work of laying out lines.
pub(super) fn write_scene_compact(scene: &Scene) -> String {
    let mut text = String::new();
    write_compact(&tree(scene), &mut text);
    text
}

fn tree(scene: &Scene) -> Json<'_> {
    let mut fields = vec![
        field("format", Json::String(FORMAT_NAME.into())),
        field("version", Json::Number(f64::from(FORMAT_VERSION))),
        field("canvas", canvas(&scene.canvas)),
        field(
            "strokes",
            Json::Array(scene.strokes.iter().map(stroke).collect()),
        ),
    ];
    if let Some(animation) = &scene.animation {
        fields.push(field(
            "animation",
            crate::animation::write::animation(animation),
        ));
    }
    Json::Object(fields)
}

/// One stroke as the scene writer writes it inside `strokes`, on its own.
pub(super) fn write_stroke(value: &Stroke) -> String {
    let mut text = String::new();
    write_pretty(&stroke(value), &mut text);
    text
}

fn field<'a>(name: &'static str, value: Json<'a>) -> (Cow<'a, str>, Json<'a>) {
    (Cow::Borrowed(name), value)
}

fn color(value: Color) -> Json<'static> {
    Json::String(value.to_hex().into())
}

fn canvas(canvas: &Canvas) -> Json<'_> {
    let mut fields = vec![
        field("width", Json::Number(canvas.width)),
        field("height", Json::Number(canvas.height)),
        field("background", color(canvas.background)),
    ];
    if canvas.diffusion == DiffusionExtent::Canvas {
        fields.push(field("diffusion", Json::String("canvas".into())));
    }
    Json::Object(fields)
}

fn stroke(stroke: &Stroke) -> Json<'_> {
    let mut fields = vec![field("id", Json::String(stroke.id.as_str().into()))];
    if let Some(parent) = &stroke.parent {
        fields.push(field("parent", Json::String(parent.as_str().into())));
    }
    // Written only when set, so a file without hidden or locked strokes stays as it was.
    if stroke.hidden {
        fields.push(field("hidden", Json::Bool(true)));
    }
    if stroke.locked {
        fields.push(field("locked", Json::Bool(true)));
    }
    // Written even at its default: the point count only makes sense next to it.
    fields.push(field("degree", Json::Number(stroke.degree as f64)));
    if stroke.color_mode == ColorMode::Radial {
        fields.push(field("colorMode", Json::String("radial".into())));
    }
    if stroke.outline_mode == OutlineMode::Offset {
        fields.push(field("outlineMode", Json::String("offset".into())));
    }
    if stroke.caps != Caps::default() {
        fields.push(field(
            "caps",
            Json::Object(vec![
                field("start", cap(&stroke.caps.start)),
                field("end", cap(&stroke.caps.end)),
            ]),
        ));
    }
    fields.push(field(
        "points",
        Json::Array(stroke.points.iter().map(point).collect()),
    ));
    Json::Object(fields)
}

fn cap(cap: &Cap) -> Json<'_> {
    let mut fields = vec![field("shape", Json::String(cap.shape_name().into()))];
    match cap {
        Cap::Round | Cap::Flat => {}
        Cap::Point { length } => {
            // Bitwise, so that a -0.0 or a NaN is written rather than taken for the default.
            if length.to_bits() != Cap::DEFAULT_POINT_LENGTH.to_bits() {
                fields.push(field("length", Json::Number(*length)));
            }
        }
        Cap::Custom { points } => {
            let points = points
                .iter()
                .map(|[u, v]| Json::Array(vec![Json::Number(*u), Json::Number(*v)]));
            fields.push(field("points", Json::Array(points.collect())));
        }
    }
    Json::Object(fields)
}

fn point(point: &ControlPoint) -> Json<'_> {
    let mut fields = vec![
        field("x", Json::Number(point.x)),
        field("y", Json::Number(point.y)),
        field(
            "r",
            Json::Array(vec![Json::Number(point.r[0]), Json::Number(point.r[1])]),
        ),
        field(
            "color",
            Json::Array(vec![color(point.color[0]), color(point.color[1])]),
        ),
    ];
    if point.outer != [None, None] {
        let outer = point.outer.map(|side| side.map_or(Json::Null, color));
        fields.push(field("outer", Json::Array(outer.to_vec())));
    }
    Json::Object(fields)
}
