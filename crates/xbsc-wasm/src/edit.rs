//! Point edits for the editor: inserting a control point where the user Alt-clicks a skeleton.

use kurbo::Point;
use wasm_bindgen::prelude::*;
use xbsc::{insert_point as insert_into, Feature, FeatureSamples, Skeleton};

use crate::parse;

/// Insert a control point into the stroke, among `ids_json` (a JSON array of stroke ids),
/// whose skeleton passes nearest `(x, y)`, at the skeleton parameter there, if that skeleton
/// is within `max_distance` px (`xbsc::insert_point`: the new stroke is the least-squares fit
/// of the old one, ends kept).
///
/// Returns `{"id", "index", "t", "scene"}` (`index`: the inserted point's) or `undefined`
/// when no listed skeleton is that near.
#[wasm_bindgen(js_name = insertPoint)]
pub fn insert_point(
    scene_json: &str,
    ids_json: &str,
    x: f64,
    y: f64,
    max_distance: f64,
) -> Result<Option<String>, JsError> {
    let mut scene = parse(scene_json)?;
    let ids: Vec<String> =
        serde_json::from_str(ids_json).map_err(|e| JsError::new(&format!("stroke ids: {e}")))?;
    let target = Point::new(x, y);
    let mut best: Option<(usize, f64, f64)> = None;
    for (index, stroke) in scene.strokes.iter().enumerate() {
        if !ids.contains(&stroke.id) {
            continue;
        }
        let skeleton = Skeleton::new(stroke);
        let closest = FeatureSamples::new(&skeleton, stroke.outline_mode)
            .closest_point_on(Feature::Skeleton, target);
        if closest.distance <= max_distance && best.is_none_or(|(_, _, d)| closest.distance < d) {
            best = Some((index, closest.t, closest.distance));
        }
    }
    let Some((index, t, _)) = best else {
        return Ok(None);
    };
    let (stroke, inserted) = insert_into(&scene.strokes[index], t);
    let id = stroke.id.clone();
    scene.strokes[index] = stroke;
    scene
        .validate()
        .map_err(|errors| JsError::new(&errors.to_string()))?;
    Ok(Some(format!(
        "{{\"id\":{},\"index\":{inserted},\"t\":{t},\"scene\":{}}}",
        serde_json::Value::String(id),
        scene.to_json_compact()
    )))
}
