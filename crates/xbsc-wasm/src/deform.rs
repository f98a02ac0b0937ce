//! Squash and stretch for the editor's deformation panel: one call per slider position, each
//! starting from the scene as it was when the slider was grabbed.

use serde::Deserialize;
use wasm_bindgen::prelude::*;
use xbsc::deform::{
    deform_scene, AnnealOptions, AreaKind, AreaMeasure, Axis, DeformOptions, Method,
    SceneConstraints, Selection, Squash, SquashMode,
};

use crate::{parse, side};

/// What the panel asks for (JSON, camelCase): see `DeformRequest` in `web/src/core/types.ts`.
#[derive(Deserialize)]
#[serde(rename_all = "camelCase", deny_unknown_fields)]
struct DeformRequest {
    stroke_ids: Vec<String>,
    /// < 1 squashes, > 1 stretches.
    factor: f64,
    /// The axis, degrees from +x toward +y (clockwise on a y-down screen).
    axis_degrees: f64,
    method: MethodName,
    iterations: usize,
    rate: f64,
    seed: u64,
    #[serde(default)]
    area: AreaName,
    /// "classic" (the default) or "skeleton".
    #[serde(default)]
    mode: ModeName,
    /// `[stroke id, point index, side]`, side 0 (side 1) or 1 (side 2).
    #[serde(default)]
    locked_radii: Vec<(String, usize, u32)>,
    /// `[stroke id, point index]`.
    #[serde(default)]
    fixed_points: Vec<(String, usize)>,
}

#[derive(Deserialize)]
#[serde(rename_all = "lowercase")]
enum MethodName {
    Exact,
    Annealing,
}

#[derive(Deserialize, Default)]
#[serde(rename_all = "lowercase")]
enum ModeName {
    #[default]
    Classic,
    Skeleton,
}

#[derive(Deserialize, Default)]
#[serde(rename_all = "lowercase")]
enum AreaName {
    #[default]
    Painted,
    Mesh,
}

/// Deform the selected strokes of `scene_json` as `request_json` says, each keeping its area,
/// markings following their parents.
///
/// Returns `{"scene": SCENE, "areas": [{"id", "before", "after"}, …]}` with the areas in px²
/// as the chosen measure gives them. Throws with the core's message when the request cannot be
/// met (unknown stroke, every radius locked, a factor that is not positive, …).
#[wasm_bindgen]
pub fn deform(scene_json: &str, request_json: &str) -> Result<String, JsError> {
    let scene = parse(scene_json)?;
    let request: DeformRequest = serde_json::from_str(request_json)
        .map_err(|e| JsError::new(&format!("deformation request: {e}")))?;
    let mut constraints = SceneConstraints::default();
    for (id, point, side_index) in &request.locked_radii {
        constraints.lock_radius(id, *point, side(*side_index)?);
    }
    for (id, point) in &request.fixed_points {
        constraints.fix_point(id, *point);
    }
    let method = match request.method {
        MethodName::Exact => Method::default(),
        MethodName::Annealing => Method::Anneal(
            AnnealOptions::DEFAULT
                .with_iterations(request.iterations)
                .with_rate(request.rate)
                .with_seed(request.seed),
        ),
    };
    let area = AreaMeasure::new(match request.area {
        AreaName::Painted => AreaKind::Painted,
        AreaName::Mesh => AreaKind::Mesh,
    });
    let squash = Squash::new(request.factor)
        .with_axis(Axis::Degrees(request.axis_degrees))
        .with_mode(match request.mode {
            ModeName::Classic => SquashMode::Classic,
            ModeName::Skeleton => SquashMode::Skeleton,
        });
    let deformed = deform_scene(
        &scene,
        &Selection::Strokes(request.stroke_ids),
        &constraints,
        &squash,
        &DeformOptions { method, area },
    )
    .map_err(|e| JsError::new(&e.to_string()))?;
    let areas: Vec<serde_json::Value> = deformed
        .reports
        .iter()
        .map(|r| serde_json::json!({ "id": r.stroke, "before": r.area_before, "after": r.area_after }))
        .collect();
    Ok(format!(
        "{{\"scene\":{},\"areas\":{}}}",
        deformed.scene.to_json_compact(),
        serde_json::Value::Array(areas)
    ))
}

/// Markings follow an edit of their parents (a drag of a parent's point or radius, a change
/// in its point window): each marking named in `ids_json` (a JSON array of stroke ids) is
/// bound to its parent in `before_json` and placed on its parent in `after_json`, as a
/// deformation places it (`xbsc::deform::follow_parents`). Returns the scene of `after_json`
/// with those markings moved.
#[wasm_bindgen(js_name = followParents)]
pub fn follow_parents(
    before_json: &str,
    after_json: &str,
    ids_json: &str,
) -> Result<String, JsError> {
    let before = parse(before_json)?;
    let after = parse(after_json)?;
    let ids: Vec<String> =
        serde_json::from_str(ids_json).map_err(|e| JsError::new(&format!("marking ids: {e}")))?;
    let names: Vec<&str> = ids.iter().map(String::as_str).collect();
    let followed = xbsc::deform::follow_parents(&before, &after, &names)
        .map_err(|e| JsError::new(&e.to_string()))?;
    Ok(followed.to_json_compact())
}
