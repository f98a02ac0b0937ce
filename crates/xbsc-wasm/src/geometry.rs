//! Stroke geometry for the editor's construction view: skeleton, envelopes, caps, areas, and
//! which stroke's painted region holds a point.

use std::cell::OnceCell;
use wasm_bindgen::prelude::*;
use xbsc::{OutlinePart, Side, StrokeGeometry};

use crate::{end, envelope_polyline, flatten, geometry_options, parse, side};

/// The geometry of every stroke of a scene, in scene order. Free it once read.
#[wasm_bindgen]
pub struct SceneGeometry {
    ids: Vec<String>,
    strokes: Vec<StrokeGeometry>,
    /// `packed` and `packedOffsets`, made on the first call of either.
    packed: OnceCell<(Vec<f64>, Vec<u32>)>,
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
        packed: OnceCell::new(),
    })
}

/// The skeleton `c(t)` at the tessellation's stations, from the first control point's end.
fn skeleton_points(g: &StrokeGeometry) -> Vec<f64> {
    flatten(g.tessellation.stations.iter().map(|s| s.point))
}

/// A side's envelope from the start of the skeleton to its end.
fn envelope_points(g: &StrokeGeometry, side: Side) -> Vec<f64> {
    let mut points = envelope_polyline(g, side);
    if side == Side::Two {
        // The outline walks envelope 2 from the end back to the start.
        let pairs: Vec<[f64; 2]> = points.chunks_exact(2).rev().map(|c| [c[0], c[1]]).collect();
        points = pairs.concat();
    }
    points
}

/// A cap in outline order, including the two envelope end points it joins.
fn cap_points(g: &StrokeGeometry, end: xbsc::End) -> Vec<f64> {
    flatten(g.outline.part(OutlinePart::Cap(end)))
}

fn cap_frame_numbers(g: &StrokeGeometry, end: xbsc::End) -> [f64; 8] {
    let f = g.tessellation.caps[usize::from(end == xbsc::End::End)]
        .curve
        .frame();
    frame_numbers(&f)
}

/// The polylines each stroke has, in the order [`SceneGeometry::packed`] gives them.
const POLYLINES_PER_STROKE: usize = 5;

impl SceneGeometry {
    fn packed_lines(&self) -> &(Vec<f64>, Vec<u32>) {
        self.packed.get_or_init(|| {
            let mut numbers = Vec::new();
            let mut offsets = Vec::with_capacity(POLYLINES_PER_STROKE * self.strokes.len() + 1);
            offsets.push(0);
            for g in &self.strokes {
                for line in polylines(g) {
                    numbers.extend_from_slice(&line);
                    offsets.push(numbers.len() as u32);
                }
            }
            (numbers, offsets)
        })
    }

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
        Ok(skeleton_points(self.get(index)?))
    }

    /// The envelope of side 1 (`side` 0, on the left walking from start to end, y down) or of
    /// side 2 (`side` 1), from the start of the skeleton to its end.
    pub fn envelope(&self, index: usize, side_index: u32) -> Result<Vec<f64>, JsError> {
        Ok(envelope_points(self.get(index)?, side(side_index)?))
    }

    /// The start cap (`end` 0) or the end cap (`end` 1), in outline order, including the two
    /// envelope end points it joins.
    pub fn cap(&self, index: usize, end_index: u32) -> Result<Vec<f64>, JsError> {
        Ok(cap_points(self.get(index)?, end(end_index)?))
    }

    /// The local frame of the start cap (`end` 0) or the end cap (`end` 1), in which a custom
    /// cap's points are given: `[cx, cy, Ux, Uy, Vx, Vy, r1, r2]` (see [`xbsc::CapFrame`]).
    #[wasm_bindgen(js_name = capFrame)]
    pub fn cap_frame(&self, index: usize, end_index: u32) -> Result<Vec<f64>, JsError> {
        Ok(cap_frame_numbers(self.get(index)?, end(end_index)?).to_vec())
    }

    /// Every stroke's polylines in one array, so that a scene of thousands of strokes crosses
    /// in one copy instead of one call per line: for each stroke in scene order its skeleton,
    /// envelope 1, envelope 2, start cap and end cap, as [`SceneGeometry::skeleton`],
    /// [`SceneGeometry::envelope`] and [`SceneGeometry::cap`] give them. Polyline `k` of stroke
    /// `i` is `packed[offsets[5 i + k] .. offsets[5 i + k + 1]]` (see `packedOffsets`).
    pub fn packed(&self) -> Vec<f64> {
        self.packed_lines().0.clone()
    }

    /// Where each polyline of [`SceneGeometry::packed`] starts, and where the last one ends: `5
    /// count + 1` indices into it.
    #[wasm_bindgen(js_name = packedOffsets)]
    pub fn packed_offsets(&self) -> Vec<u32> {
        self.packed_lines().1.clone()
    }

    /// Every stroke's two cap frames (as `capFrame` gives them, start then end), 16 numbers a
    /// stroke, and its mesh area after them: 17 numbers a stroke.
    #[wasm_bindgen(js_name = packedFrames)]
    pub fn packed_frames(&self) -> Vec<f64> {
        let mut out = Vec::with_capacity(17 * self.strokes.len());
        for g in &self.strokes {
            out.extend_from_slice(&cap_frame_numbers(g, xbsc::End::Start));
            out.extend_from_slice(&cap_frame_numbers(g, xbsc::End::End));
            out.push(g.mesh_area());
        }
        out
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

/// A stroke's polylines in the order of [`SceneGeometry::packed`].
fn polylines(g: &StrokeGeometry) -> [Vec<f64>; POLYLINES_PER_STROKE] {
    [
        skeleton_points(g),
        envelope_points(g, Side::One),
        envelope_points(g, Side::Two),
        cap_points(g, xbsc::End::Start),
        cap_points(g, xbsc::End::End),
    ]
}

fn frame_numbers(f: &xbsc::CapFrame) -> [f64; 8] {
    [
        f.center.x,
        f.center.y,
        f.outward.x,
        f.outward.y,
        f.toward_side_one.x,
        f.toward_side_one.y,
        f.radius[0],
        f.radius[1],
    ]
}

fn frame_of(numbers: &[f64]) -> Result<xbsc::CapFrame, JsError> {
    match *numbers {
        [cx, cy, ux, uy, vx, vy, r1, r2] => Ok(xbsc::CapFrame {
            center: kurbo::Point::new(cx, cy),
            outward: kurbo::Vec2::new(ux, uy),
            toward_side_one: kurbo::Vec2::new(vx, vy),
            radius: [r1, r2],
        }),
        _ => Err(JsError::new(&format!(
            "a cap frame is 8 numbers [cx, cy, Ux, Uy, Vx, Vy, r1, r2], not {}",
            numbers.len()
        ))),
    }
}

/// The canvas point `[x, y]` of a custom cap's point `(u, v)` in the cap frame `frame` (as
/// `SceneGeometry.capFrame` gives it).
#[wasm_bindgen(js_name = capFramePoint)]
pub fn cap_frame_point(frame: &[f64], u: f64, v: f64) -> Result<Vec<f64>, JsError> {
    let p = frame_of(frame)?.point(u, v);
    Ok(vec![p.x, p.y])
}

/// The frame coordinates `[u, v]` of canvas point `(x, y)` in the cap frame `frame`, or
/// `undefined` where the frame cannot measure it (an end radius of zero).
#[wasm_bindgen(js_name = capFrameCoordinates)]
pub fn cap_frame_coordinates(frame: &[f64], x: f64, y: f64) -> Result<Option<Vec<f64>>, JsError> {
    Ok(frame_of(frame)?
        .coordinates(kurbo::Point::new(x, y))
        .map(|c| c.to_vec()))
}

/// The strokes of a scene behind the core's spatial index ([`xbsc::HitIndex`]): which stroke
/// is under the pointer, which lie in a rubber band, and each one's painted bounding box. The
/// editor keeps one and calls `update` with each new scene; only changed strokes are rebuilt.
/// Free it once done.
#[wasm_bindgen]
pub struct StrokeIndex {
    index: xbsc::HitIndex,
    /// The scene last given, for the paint order after a `replace`.
    scene: xbsc::Scene,
    ids: Vec<String>,
    /// Each stroke's place in the paint order (a marking after its parent).
    rank: Vec<usize>,
    /// The strokes of a scene given in slices (`append`), until `adopt` follows it.
    pending: Vec<xbsc::Stroke>,
}

/// Where a stroke of the scene after an [`StrokeIndex::edit`] comes from.
#[derive(Clone, Copy, PartialEq)]
enum Source {
    /// The stroke at this index before the edit.
    Kept(usize),
    /// The edit's changed stroke at this index, new to the scene.
    Inserted(usize),
}

impl StrokeIndex {
    fn follow(&mut self, scene: xbsc::Scene) -> usize {
        let built = self.index.update(&scene);
        self.name(&scene);
        self.scene = scene;
        built
    }

    /// Ids and paint ranks of `scene`'s strokes.
    fn name(&mut self, scene: &xbsc::Scene) {
        self.ids = scene.strokes.iter().map(|s| s.id.clone()).collect();
        self.rank = paint_ranks(scene);
    }

    /// The paint ranks of the scene followed.
    fn rank_strokes(&mut self) {
        self.rank = paint_ranks(&self.scene);
    }

    /// The topmost stroke in paint order whose painted region holds `(x, y)`.
    fn topmost_at(&self, x: f64, y: f64) -> Option<&str> {
        self.index
            .strokes_at(kurbo::Point::new(x, y))
            .into_iter()
            .max_by_key(|&i| self.rank.get(i).copied().unwrap_or(i))
            .map(|i| self.ids[i].as_str())
    }
}

#[wasm_bindgen]
impl StrokeIndex {
    /// The index of `scene_json`'s strokes, regions within `tolerance` px.
    #[wasm_bindgen(constructor)]
    pub fn new(scene_json: &str, tolerance: f64) -> Result<StrokeIndex, JsError> {
        let scene = parse(scene_json)?;
        let mut index = StrokeIndex {
            index: xbsc::HitIndex::new(&scene, geometry_options(tolerance)?),
            scene: xbsc::Scene {
                canvas: scene.canvas.clone(),
                strokes: Vec::new(),
                animation: None,
            },
            ids: Vec::new(),
            rank: Vec::new(),
            pending: Vec::new(),
        };
        index.name(&scene);
        index.scene = scene;
        Ok(index)
    }

    /// Follow a new version of the scene; returns how many strokes were rebuilt.
    pub fn update(&mut self, scene_json: &str) -> Result<usize, JsError> {
        Ok(self.follow(parse(scene_json)?))
    }

    /// Follow an edit that removed strokes, added strokes and replaced some, keeping the others
    /// in their order (a stroke drawn, strokes deleted or pasted, an undo of those: the
    /// editor's `strokeDiff`), at a cost of the strokes it changed, not of the scene:
    /// `removed` the ids of the strokes gone; `changed_json` a scene holding the added strokes
    /// and the new versions of the replaced ones, in the scene's order after the edit and
    /// without their `parent`s (a parent may be elsewhere); `places` each one's index in the
    /// scene after; `parents` each one's parent id (`""` for none). A changed stroke whose id
    /// the index holds (and `removed` does not name) replaces it; the others are added.
    /// Returns how many strokes were built. An id the index does not hold, an id added twice,
    /// places out of order or beyond the scene, or a replaced stroke that moved, is an error
    /// that changes nothing.
    pub fn edit(
        &mut self,
        removed: Vec<String>,
        changed_json: &str,
        places: Vec<u32>,
        parents: Vec<String>,
    ) -> Result<usize, JsError> {
        let changed = parse(changed_json)?;
        let count = changed.strokes.len();
        if places.len() != count || parents.len() != count {
            return Err(JsError::new(&format!(
                "{} places and {} parents for the {count} strokes changed",
                places.len(),
                parents.len()
            )));
        }
        let held: std::collections::HashMap<&str, usize> = self
            .ids
            .iter()
            .enumerate()
            .map(|(i, id)| (id.as_str(), i))
            .collect();
        let mut gone = vec![false; self.ids.len()];
        let mut removed_at = Vec::with_capacity(removed.len());
        for (k, id) in removed.iter().enumerate() {
            let Some(&i) = held.get(id.as_str()) else {
                return Err(JsError::new(&format!(
                    "removed[{k}]: the index holds no stroke \"{}\"",
                    xbsc::scene::echo(id)
                )));
            };
            if !std::mem::replace(&mut gone[i], true) {
                removed_at.push(i);
            }
        }
        // Each changed stroke: the kept one it replaces, or none (added).
        let replacing: Vec<Option<usize>> = changed
            .strokes
            .iter()
            .map(|s| held.get(s.id.as_str()).copied().filter(|&i| !gone[i]))
            .collect();
        let after =
            self.ids.len() - removed_at.len() + replacing.iter().filter(|r| r.is_none()).count();
        let mut source = Vec::with_capacity(after);
        let mut kept = (0..self.ids.len()).filter(|&i| !gone[i]);
        let mut next = 0;
        for (k, (&place, replaced)) in places.iter().zip(&replacing).enumerate() {
            let place = place as usize;
            if place < next || place >= after {
                return Err(JsError::new(&format!(
                    "places[{k}]: {place} is not after the place before it, or not within the {after} strokes of the scene after the edit"
                )));
            }
            while source.len() < place {
                source.push(Source::Kept(kept.next().ok_or_else(|| {
                    JsError::new(&format!(
                        "places[{k}]: {place} leaves too few strokes before it"
                    ))
                })?));
            }
            match replaced {
                Some(i) => {
                    let at = kept.next();
                    if at != Some(*i) {
                        return Err(JsError::new(&format!(
                            "strokes[{k}]: \"{}\" is not at place {place} after the edit: the kept strokes moved",
                            xbsc::scene::echo(&changed.strokes[k].id)
                        )));
                    }
                    source.push(Source::Kept(*i));
                }
                None => source.push(Source::Inserted(k)),
            }
            next = place + 1;
        }
        source.extend(kept.map(Source::Kept));
        if source.len() != after {
            return Err(JsError::new(&format!(
                "the edit leaves {} strokes where its places give {after}",
                source.len()
            )));
        }
        let mut strokes: Vec<Option<xbsc::Stroke>> =
            changed.strokes.into_iter().map(Some).collect();
        for (stroke, parent) in strokes.iter_mut().flatten().zip(parents) {
            stroke.parent = (!parent.is_empty()).then_some(parent);
        }
        // Checked: now the index, then the scene and the ids, follow.
        // The changed strokes that replace kept ones (`true`) or are added: index and place.
        let changes = |replacements: bool| {
            places
                .iter()
                .zip(&replacing)
                .enumerate()
                .filter(move |(_, (_, r))| r.is_some() == replacements)
                .map(|(k, (&place, _))| (k, place as usize))
        };
        let inserted: Vec<(usize, xbsc::Stroke)> = changes(false)
            .map(|(k, place)| (place, strokes[k].clone().expect("each changed stroke once")))
            .collect();
        let mut built = self
            .index
            .splice(&removed_at, inserted)
            .map_err(|e| JsError::new(&e.to_string()))?;
        let replacements: Vec<(usize, xbsc::Stroke)> = changes(true)
            .map(|(k, place)| (place, strokes[k].take().expect("each changed stroke once")))
            .collect();
        built += self.index.replace(&replacements);
        let mut before: Vec<Option<(String, xbsc::Stroke)>> = std::mem::take(&mut self.ids)
            .into_iter()
            .zip(std::mem::take(&mut self.scene.strokes))
            .map(Some)
            .collect();
        let mut replacements = replacements.into_iter().peekable();
        for (place, from) in source.into_iter().enumerate() {
            let (id, mut stroke) = match from {
                Source::Kept(i) => before[i].take().expect("each kept stroke once"),
                Source::Inserted(k) => {
                    let stroke = strokes[k].take().expect("each changed stroke once");
                    (stroke.id.clone(), stroke)
                }
            };
            if let Some((_, new)) = replacements.next_if(|(p, _)| *p == place) {
                stroke = new;
            }
            self.ids.push(id);
            self.scene.strokes.push(stroke);
        }
        self.scene.canvas = changed.canvas;
        self.rank_strokes();
        Ok(built)
    }

    /// The next strokes of a scene to follow, given a slice at a time so that no one call
    /// holds the page for long (reading ten thousand strokes takes the core some hundred ms):
    /// `slice_json` is a scene holding them, without their `parent`s (a parent may be in another
    /// slice; `adopt` gives them). Queries answer for the scene followed before until `adopt`.
    /// Returns how many strokes are waiting.
    pub fn append(&mut self, slice_json: &str) -> Result<usize, JsError> {
        let slice = parse(slice_json)?;
        // The canvas plays no part in the queries; kept for the scene `adopt` makes.
        self.scene.canvas = slice.canvas;
        self.pending.extend(slice.strokes);
        Ok(self.pending.len())
    }

    /// Follow the scene of the strokes given by `append`, each with its parent (`parents`: one
    /// id a stroke, `""` for none); returns how many strokes were rebuilt. An error when the
    /// counts differ.
    pub fn adopt(&mut self, parents: Vec<String>) -> Result<usize, JsError> {
        if parents.len() != self.pending.len() {
            let (given, waiting) = (parents.len(), self.pending.len());
            self.pending.clear();
            return Err(JsError::new(&format!(
                "{given} parents for the {waiting} strokes appended"
            )));
        }
        let mut strokes = std::mem::take(&mut self.pending);
        for (stroke, parent) in strokes.iter_mut().zip(parents) {
            stroke.parent = (!parent.is_empty()).then_some(parent);
        }
        let scene = xbsc::Scene {
            canvas: self.scene.canvas.clone(),
            strokes,
            animation: None,
        };
        Ok(self.follow(scene))
    }

    /// Follow an edit that replaced some strokes and kept the others, their order and every
    /// stroke's `parent`: `changed_json` is a scene holding only the new versions of the replaced
    /// strokes (each named by its id, without its `parent`, which the index keeps). Cheaper than
    /// `update` by the size of the rest of the scene. Returns how many strokes were rebuilt; an
    /// id the index does not hold is an error.
    pub fn replace(&mut self, changed_json: &str) -> Result<usize, JsError> {
        let changed = parse(changed_json)?;
        let place: std::collections::HashMap<&str, usize> = self
            .ids
            .iter()
            .enumerate()
            .map(|(i, id)| (id.as_str(), i))
            .collect();
        let mut changes = Vec::with_capacity(changed.strokes.len());
        for (k, mut stroke) in changed.strokes.into_iter().enumerate() {
            let Some(&i) = place.get(stroke.id.as_str()) else {
                return Err(JsError::new(&format!(
                    "strokes[{k}].id: the index holds no stroke \"{}\"",
                    xbsc::scene::echo(&stroke.id)
                )));
            };
            stroke.parent = self.scene.strokes[i].parent.clone();
            changes.push((i, stroke));
        }
        let built = self.index.replace(&changes);
        for (i, stroke) in changes {
            self.scene.strokes[i] = stroke;
        }
        self.scene.canvas = changed.canvas;
        // The ids are the same; the parents too, so the ranks are.
        Ok(built)
    }

    /// The id of the topmost stroke (last in paint order) whose painted body is under
    /// `(x, y)`, or `undefined`.
    #[wasm_bindgen(js_name = strokeAt)]
    pub fn stroke_at(&self, x: f64, y: f64) -> Option<String> {
        self.topmost_at(x, y).map(str::to_owned)
    }

    /// The ids of the strokes whose painted bounding box lies wholly inside the band, in scene
    /// order.
    #[wasm_bindgen(js_name = strokesWithin)]
    pub fn strokes_within(&self, min_x: f64, min_y: f64, max_x: f64, max_y: f64) -> Vec<String> {
        self.index
            .strokes_within(kurbo::Rect::new(min_x, min_y, max_x, max_y))
            .into_iter()
            .map(|i| self.ids[i].clone())
            .collect()
    }

    /// Every stroke's painted bounding box as `[minX, minY, maxX, maxY]` in scene order; NaN
    /// for a stroke that paints nothing or is hidden.
    pub fn bounds(&self) -> Vec<f64> {
        (0..self.ids.len())
            .flat_map(|i| match self.index.bounds(i) {
                Some(b) => [b.x0, b.y0, b.x1, b.y1],
                None => [f64::NAN; 4],
            })
            .collect()
    }
}

/// Each stroke's place in the paint order (a marking after its parent); empty when no stroke
/// has a parent, the paint order being the file's then (ten thousand strokes' order is not
/// worked out again after an edit of one).
fn paint_ranks(scene: &xbsc::Scene) -> Vec<usize> {
    if scene.strokes.iter().all(|s| s.parent.is_none()) {
        return Vec::new();
    }
    let mut rank = vec![0; scene.strokes.len()];
    for (place, i) in xbsc_render::layers::drawing_order(scene)
        .into_iter()
        .enumerate()
    {
        rank[i] = place;
    }
    rank
}

/// The id of the topmost stroke in paint order (file order, a marking after its parent) whose
/// painted region holds `(x, y)`, or `undefined` when none does. Through the same index as
/// [`StrokeIndex`], built for this one call.
#[wasm_bindgen(js_name = strokeAt)]
pub fn stroke_at(
    scene_json: &str,
    x: f64,
    y: f64,
    tolerance: f64,
) -> Result<Option<String>, JsError> {
    Ok(StrokeIndex::new(scene_json, tolerance)?.stroke_at(x, y))
}
