//! Stroke geometry for the editor's construction view: skeleton, envelopes, caps, areas, and
//! which stroke's painted region holds a point.

use kurbo::Shape;
use wasm_bindgen::prelude::*;
use xbsc::{OutlinePart, Side, StrokeGeometry};

use crate::{end, envelope_polyline, flatten, geometry_options, parse, side};

/// The geometry of every stroke of a scene, in scene order. Free it once read.
#[wasm_bindgen]
pub struct SceneGeometry {
    ids: Vec<String>,
    strokes: Vec<StrokeGeometry>,
}

/// Compute the geometry of every stroke of `scene_json`, polylines within `tolerance` px of the
/// curves.
#[wasm_bindgen(js_name = sceneGeometry)]
pub fn scene_geometry(scene_json: &str, tolerance: f64) -> Result<SceneGeometry, JsError> {
    let scene = parse(scene_json)?;
    let options = geometry_options(tolerance)?;
    Ok(SceneGeometry {
        ids: scene.strokes.iter().map(|s| s.id.clone()).collect(),
        strokes: scene
            .strokes
            .iter()
            .map(|s| StrokeGeometry::new(s, &options))
            .collect(),
    })
}

impl SceneGeometry {
    fn get(&self, index: usize) -> Result<&StrokeGeometry, JsError> {
        self.strokes.get(index).ok_or_else(|| {
            JsError::new(&format!(
                "stroke index {index} is out of range: the scene has {} strokes",
                self.strokes.len()
            ))
        })
    }
}

#[wasm_bindgen]
impl SceneGeometry {
    /// How many strokes.
    pub fn count(&self) -> usize {
        self.strokes.len()
    }

    /// The id of stroke `index`.
    pub fn id(&self, index: usize) -> Result<String, JsError> {
        self.get(index)?;
        Ok(self.ids[index].clone())
    }

    /// The skeleton `c(t)` at the tessellation's stations, from the first control point's end.
    pub fn skeleton(&self, index: usize) -> Result<Vec<f64>, JsError> {
        Ok(flatten(
            self.get(index)?
                .tessellation
                .stations
                .iter()
                .map(|s| s.point),
        ))
    }

    /// The envelope of side 1 (`side` 0, on the left walking from start to end, y down) or of
    /// side 2 (`side` 1), from the start of the skeleton to its end.
    pub fn envelope(&self, index: usize, side_index: u32) -> Result<Vec<f64>, JsError> {
        let g = self.get(index)?;
        let side = side(side_index)?;
        let mut points = envelope_polyline(g, side);
        if side == Side::Two {
            // The outline walks envelope 2 from the end back to the start.
            let pairs: Vec<[f64; 2]> = points.chunks_exact(2).rev().map(|c| [c[0], c[1]]).collect();
            points = pairs.concat();
        }
        Ok(points)
    }

    /// The start cap (`end` 0) or the end cap (`end` 1), in outline order, including the two
    /// envelope end points it joins.
    pub fn cap(&self, index: usize, end_index: u32) -> Result<Vec<f64>, JsError> {
        Ok(flatten(
            self.get(index)?
                .outline
                .part(OutlinePart::Cap(end(end_index)?)),
        ))
    }

    /// The paper's triangle-sum area of the stroke, caps included, px².
    #[wasm_bindgen(js_name = meshArea)]
    pub fn mesh_area(&self, index: usize) -> Result<f64, JsError> {
        Ok(self.get(index)?.mesh_area())
    }

    /// The area of the painted region (the union of the mesh's triangles), px².
    #[wasm_bindgen(js_name = paintedArea)]
    pub fn painted_area(&self, index: usize) -> Result<f64, JsError> {
        Ok(self.get(index)?.painted_area())
    }
}

/// The id of the innermost stroke (smallest painted area) whose painted region holds `(x, y)`,
/// or `undefined` when none does. Used to bind a new stroke drawn inside another as its marking.
#[wasm_bindgen(js_name = strokeAt)]
pub fn stroke_at(
    scene_json: &str,
    x: f64,
    y: f64,
    tolerance: f64,
) -> Result<Option<String>, JsError> {
    let scene = parse(scene_json)?;
    let options = geometry_options(tolerance)?;
    let point = kurbo::Point::new(x, y);
    let mut best: Option<(f64, &str)> = None;
    for stroke in &scene.strokes {
        let g = StrokeGeometry::new(stroke, &options);
        let region = g.region();
        // Non-zero rule over all contours: outer boundaries count +1, holes -1.
        let winding: i32 = region
            .contours
            .iter()
            .map(|contour| {
                let mut path = kurbo::BezPath::new();
                let mut points = contour.iter();
                if let Some(&first) = points.next() {
                    path.move_to(first);
                    points.for_each(|&p| path.line_to(p));
                    path.close_path();
                }
                path.winding(point)
            })
            .sum();
        if winding != 0 && best.is_none_or(|(area, _)| region.area < area) {
            best = Some((region.area, &stroke.id));
        }
    }
    Ok(best.map(|(_, id)| id.to_string()))
}
