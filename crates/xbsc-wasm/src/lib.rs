//! The thin wasm-bindgen facade over the XBSC core that the editor (`web/`) calls.
//!
//! Everything geometric is the core's: this crate only converts. The scene crosses as JSON text
//! in the scene file format (`docs/FORMAT.md`); bulk results cross as typed arrays
//! (`Float64Array` for polylines as `[x0, y0, x1, y1, …]` in canvas pixels, `Uint8ClampedArray`
//! for RGBA pixels). A failure crosses as a JavaScript exception whose message is the core's
//! text, the same the CLI prints (`strokes[2].points[1].r[0]: …`).
//!
//! Objects that must be freed (`.free()` in JavaScript) once done with: [`SceneGeometry`] and
//! [`DiffusionSession`]. Everything else returns plain values that JavaScript owns.

use wasm_bindgen::prelude::*;
use xbsc::{End, GeometryOptions, OutlinePart, Scene, Side, StrokeGeometry};

mod deform;
mod geometry;
mod render;

pub use deform::deform;
pub use geometry::{scene_geometry, stroke_at, SceneGeometry};
pub use render::{export_png, export_svg, render, DiffusionSession};

/// Parse and validate a scene file; return it as the core writes it (canonical JSON).
///
/// Throws with every error found, one per line, each naming its place.
#[wasm_bindgen(js_name = normalizeScene)]
pub fn normalize_scene(json: &str) -> Result<String, JsError> {
    Ok(parse(json)?.to_json_string())
}

pub(crate) fn parse(json: &str) -> Result<Scene, JsError> {
    Scene::from_json_str(json).map_err(|errors| JsError::new(&errors.to_string()))
}

/// Geometry options from a tolerance in pixels, refusing what the core could not use.
pub(crate) fn geometry_options(tolerance: f64) -> Result<GeometryOptions, JsError> {
    if tolerance.is_finite() && tolerance > 0.0 {
        Ok(GeometryOptions::DEFAULT.with_tolerance(tolerance))
    } else {
        Err(JsError::new(&format!(
            "tolerance must be a positive number of pixels, not {tolerance}"
        )))
    }
}

pub(crate) fn flatten(points: impl IntoIterator<Item = kurbo::Point>) -> Vec<f64> {
    points.into_iter().flat_map(|p| [p.x, p.y]).collect()
}

pub(crate) fn side(index: u32) -> Result<Side, JsError> {
    match index {
        0 => Ok(Side::One),
        1 => Ok(Side::Two),
        _ => Err(JsError::new(&format!(
            "side must be 0 (side 1) or 1 (side 2), not {index}"
        ))),
    }
}

pub(crate) fn end(index: u32) -> Result<End, JsError> {
    match index {
        0 => Ok(End::Start),
        1 => Ok(End::End),
        _ => Err(JsError::new(&format!(
            "end must be 0 (start) or 1 (end), not {index}"
        ))),
    }
}

pub(crate) fn envelope_polyline(g: &StrokeGeometry, side: Side) -> Vec<f64> {
    flatten(g.outline.part(OutlinePart::Envelope(side)))
}
