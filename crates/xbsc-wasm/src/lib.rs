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

mod animate;
mod deform;
mod edit;
mod fit;
mod geometry;
mod render;

pub use animate::{export_animation, factors_at, frame_times, scene_at_time};
pub use deform::{deform, follow_parents};
pub use edit::insert_point;
pub use fit::{fit_stroke, preview_stroke};
pub use geometry::{
    cap_frame_coordinates, cap_frame_point, scene_geometry, stroke_at, SceneGeometry, StrokeIndex,
};
pub use render::{export_png, export_svg, render, scene_from_svg, DiffusionSession};

/// Parse and validate a scene file; return it as the core writes it (canonical JSON), on one
/// line: it is for `JSON.parse`, and laying out the lines of ten thousand strokes costs time.
///
/// Throws with every error found, one per line, each naming its place.
#[wasm_bindgen(js_name = normalizeScene)]
pub fn normalize_scene(json: &str) -> Result<String, JsError> {
    Ok(parse(json)?.to_json_compact())
}

/// Parse and validate a scene; return the text of its file, pretty-printed as `xbsc` writes
/// it (the editor's Save).
#[wasm_bindgen(js_name = sceneText)]
pub fn scene_text(json: &str) -> Result<String, JsError> {
    Ok(parse(json)?.to_json_string())
}

/// The format's rules the editor needs, from the core's own constants (`docs/FORMAT.md`), so
/// that the editor does not restate them: degree range and default, the fewest control points
/// per degree (`minimumPoints[d]` for degree `d`), coordinate, radius, cap-length and custom
/// cap coordinate bounds,
/// the default caps, colour and outline modes, and a pointed cap's default length.
#[wasm_bindgen(js_name = formatRules)]
pub fn format_rules() -> String {
    use xbsc::scene::{
        minimum_points, DEFAULT_DEGREE, MAX_CANVAS_SIZE, MAX_CAP_COORDINATE, MAX_CAP_LENGTH,
        MAX_COORDINATE, MAX_DEGREE, MAX_RADIUS, MIN_DEGREE,
    };
    let caps = xbsc::Caps::default();
    let color_mode = match xbsc::ColorMode::default() {
        xbsc::ColorMode::Linear => "linear",
        xbsc::ColorMode::Radial => "radial",
    };
    let outline_mode = match xbsc::OutlineMode::default() {
        xbsc::OutlineMode::Exact => "exact",
        xbsc::OutlineMode::Offset => "offset",
    };
    serde_json::json!({
        "minDegree": MIN_DEGREE,
        "maxDegree": MAX_DEGREE,
        "defaultDegree": DEFAULT_DEGREE,
        "minimumPoints": (0..=MAX_DEGREE).map(minimum_points).collect::<Vec<_>>(),
        "maxCoordinate": MAX_COORDINATE,
        "maxRadius": MAX_RADIUS,
        "maxCanvasSize": MAX_CANVAS_SIZE,
        "maxCapLength": MAX_CAP_LENGTH,
        "maxCapCoordinate": MAX_CAP_COORDINATE,
        "pointCapLength": xbsc::Cap::DEFAULT_POINT_LENGTH,
        "defaultCaps": { "start": caps.start.shape_name(), "end": caps.end.shape_name() },
        "defaultColorMode": color_mode,
        "defaultOutlineMode": outline_mode,
    })
    .to_string()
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

/// Success paths only: building a `JsError` needs a JavaScript host, so the error paths are
/// tested from JavaScript (`web/test/core.test.ts`) against the built module.
#[cfg(test)]
mod tests {
    use super::*;

    /// A straight stroke along y = 200 from x = 100 to 500, radii 15, round caps.
    const STRAIGHT: &str = r##"{"format":"xbsc","version":1,
        "canvas":{"width":700,"height":400,"background":"#ffffff"},
        "strokes":[{"id":"bar","degree":3,"points":[
          {"x":100,"y":200,"r":[15,15],"color":["#ff0000","#0000ff"]},
          {"x":233.33333333333334,"y":200,"r":[15,15],"color":["#ff0000","#0000ff"]},
          {"x":366.6666666666667,"y":200,"r":[15,15],"color":["#ff0000","#0000ff"]},
          {"x":500,"y":200,"r":[15,15],"color":["#ff0000","#0000ff"]}]}]}"##;

    /// The largest difference of a channel between two RGBA8 pictures of one size.
    fn largest_difference(a: &[u8], b: &[u8]) -> u8 {
        assert_eq!(a.len(), b.len());
        a.iter()
            .zip(b)
            .map(|(x, y)| x.abs_diff(*y))
            .max()
            .unwrap_or(0)
    }

    #[test]
    fn the_diffusion_sessions_picture_is_of_its_last_step_through_updates() {
        let mut session = render::DiffusionSession::new(STRAIGHT, 0.5).ok().unwrap();
        assert_eq!((session.width(), session.height()), (350, 200));
        // The background alone before the first step.
        let blank = session.pixels().ok().unwrap().0;
        assert!(blank.chunks(4).all(|p| p == [255, 255, 255, 255]));
        let solve = |session: &mut render::DiffusionSession| {
            let mut steps = 0;
            while !session.step(1).ok().unwrap() {
                steps += 1;
                assert!(steps < 20, "the session does not converge");
            }
            session.pixels().ok().unwrap().0
        };
        let straight = solve(&mut session);
        let once = render::render(STRAIGHT, "diffuse", 0.5).ok().unwrap().0;
        // Both within 0.5/255 of the exact solution.
        assert!(largest_difference(&straight, &once) <= 1);
        // The same scene again: the same picture.
        session.update(STRAIGHT).ok().unwrap();
        assert_eq!(solve(&mut session), straight);
        // Another scene: its picture, not the last one.
        let moved = STRAIGHT.replace(r#""y":200,"r":[15,15]"#, r#""y":260,"r":[15,15]"#);
        session.update(&moved).ok().unwrap();
        let after = solve(&mut session);
        assert!(largest_difference(&after, &straight) > 100);
        let moved_once = render::render(&moved, "diffuse", 0.5).ok().unwrap().0;
        assert!(largest_difference(&after, &moved_once) <= 1);
        // And back.
        session.update(STRAIGHT).ok().unwrap();
        assert!(largest_difference(&solve(&mut session), &once) <= 1);
    }

    #[test]
    fn normalize_is_idempotent() {
        let once = normalize_scene(STRAIGHT).ok().unwrap();
        assert_eq!(normalize_scene(&once).ok().unwrap(), once);
    }

    #[test]
    fn envelopes_run_start_to_end_with_side_one_above_on_screen() {
        let g = scene_geometry(STRAIGHT, 0.25).ok().unwrap();
        assert_eq!(g.count(), 1);
        for (side, y) in [(0, 185.0), (1, 215.0)] {
            let e = g.envelope(0, side).ok().unwrap();
            assert!((e[0] - 100.0).abs() < 1e-9 && (e[e.len() - 2] - 500.0).abs() < 1e-9);
            assert!(
                e.chunks_exact(2).all(|p| (p[1] - y).abs() < 1e-6),
                "side {side}"
            );
        }
        let exact = 2.0 * 15.0 * 400.0 + std::f64::consts::PI * 15.0 * 15.0;
        assert!((g.mesh_area(0).ok().unwrap() - exact).abs() / exact < 1e-3);
    }

    #[test]
    fn the_packed_lines_are_each_strokes_lines_in_order() {
        // Two strokes: the straight bar and the same bar shifted, with a pointed end cap.
        let mut scene = Scene::from_json_str(STRAIGHT).unwrap();
        let mut second = scene.strokes[0].clone();
        second.id = "second".into();
        second.caps.end = xbsc::Cap::Point { length: 2.0 };
        for p in &mut second.points {
            p.y += 50.0;
        }
        scene.strokes.push(second);
        let g = scene_geometry(&scene.to_json_string(), 0.25).ok().unwrap();
        let (lines, at, frames) = (g.packed(), g.packed_offsets(), g.packed_frames());
        assert_eq!(at.len(), 5 * 2 + 1);
        assert_eq!(*at.last().unwrap() as usize, lines.len());
        assert_eq!(frames.len(), 17 * 2);
        for i in 0..2 {
            let line =
                |k: usize| lines[at[5 * i + k] as usize..at[5 * i + k + 1] as usize].to_vec();
            assert_eq!(line(0), g.skeleton(i).ok().unwrap());
            assert_eq!(line(1), g.envelope(i, 0).ok().unwrap());
            assert_eq!(line(2), g.envelope(i, 1).ok().unwrap());
            assert_eq!(line(3), g.cap(i, 0).ok().unwrap());
            assert_eq!(line(4), g.cap(i, 1).ok().unwrap());
            let f = &frames[17 * i..17 * (i + 1)];
            assert_eq!(f[..8], g.cap_frame(i, 0).ok().unwrap()[..]);
            assert_eq!(f[8..16], g.cap_frame(i, 1).ok().unwrap()[..]);
            assert_eq!(f[16], g.mesh_area(i).ok().unwrap());
        }
        assert_ne!(g.cap(0, 1).ok().unwrap(), g.cap(1, 1).ok().unwrap());
    }

    #[test]
    fn stroke_at_is_inside_only() {
        assert_eq!(
            stroke_at(STRAIGHT, 300.0, 205.0, 0.25)
                .ok()
                .unwrap()
                .as_deref(),
            Some("bar")
        );
        assert_eq!(stroke_at(STRAIGHT, 300.0, 230.0, 0.25).ok().unwrap(), None);
    }

    #[test]
    fn stroke_at_picks_the_topmost_in_paint_order_not_the_smallest() {
        // "bar" (radius 15) drawn over a wider stroke and under a thinner one; then the thinner
        // one moved before it in the file, so that "bar" is on top of both.
        let mut scene: serde_json::Value = serde_json::from_str(STRAIGHT).unwrap();
        let bar = scene["strokes"][0].clone();
        let with_radius = |id: &str, r: f64| {
            let mut s = bar.clone();
            s["id"] = id.into();
            for p in s["points"].as_array_mut().unwrap() {
                p["r"] = serde_json::json!([r, r]);
            }
            s
        };
        scene["strokes"] =
            serde_json::json!([with_radius("wide", 40.0), bar, with_radius("thin", 5.0)]);
        let at = |scene: &serde_json::Value, y: f64| {
            stroke_at(&scene.to_string(), 300.0, y, 0.25).ok().unwrap()
        };
        assert_eq!(at(&scene, 200.0).as_deref(), Some("thin"));
        assert_eq!(at(&scene, 210.0).as_deref(), Some("bar"));
        assert_eq!(at(&scene, 230.0).as_deref(), Some("wide"));
        scene["strokes"].as_array_mut().unwrap().swap(1, 2);
        assert_eq!(at(&scene, 200.0).as_deref(), Some("bar"));
        // A marking is painted after its parent wherever it is in the file.
        scene["strokes"][0]["parent"] = "thin".into();
        assert_eq!(at(&scene, 230.0).as_deref(), Some("wide"));
        assert_eq!(at(&scene, 200.0).as_deref(), Some("bar"));
        scene["strokes"][1]["parent"] = "wide".into();
        scene["strokes"][0]["parent"] = serde_json::Value::Null;
        // File order wide, thin (marking of wide), bar: paint order is the same; then bar hidden.
        scene["strokes"][2]["hidden"] = true.into();
        assert_eq!(at(&scene, 200.0).as_deref(), Some("thin"));
    }

    #[test]
    fn the_stroke_index_follows_edits_and_finds_bands() {
        let mut index = StrokeIndex::new(STRAIGHT, 0.25).ok().unwrap();
        assert_eq!(index.strokes_within(0.0, 0.0, 700.0, 400.0), ["bar"]);
        assert!(index.strokes_within(0.0, 0.0, 300.0, 400.0).is_empty());
        let b = index.bounds();
        assert!(
            (b[0] - 85.0).abs() < 0.5 && (b[1] - 185.0).abs() < 0.5 && (b[2] - 515.0).abs() < 0.5
        );
        let moved = STRAIGHT.replace("\"y\":200", "\"y\":100");
        assert_eq!(index.update(&moved).ok().unwrap(), 1);
        assert_eq!(index.stroke_at(300.0, 100.0).as_deref(), Some("bar"));
        assert_eq!(index.stroke_at(300.0, 200.0), None);
        assert_eq!(index.update(&moved).ok().unwrap(), 0);
        // Only the changed stroke crosses: back to y = 200.
        assert_eq!(index.replace(STRAIGHT).ok().unwrap(), 1);
        assert_eq!(index.stroke_at(300.0, 200.0).as_deref(), Some("bar"));
        assert_eq!(index.stroke_at(300.0, 100.0), None);
        assert_eq!(index.bounds()[1].round(), 185.0);
    }

    /// A straight stroke `id` along y = `y` as JSON.
    fn bar(id: &str, y: f64) -> String {
        let points: Vec<String> = [100.0, 233.0, 366.0, 500.0]
            .iter()
            .map(|x| format!(r##"{{"x":{x},"y":{y},"r":[15,15],"color":["#ff0000","#0000ff"]}}"##))
            .collect();
        format!(
            r#"{{"id":"{id}","degree":3,"points":[{}]}}"#,
            points.join(",")
        )
    }

    fn scene_of(strokes: &[String]) -> String {
        format!(
            r##"{{"format":"xbsc","version":1,"canvas":{{"width":700,"height":400,"background":"#ffffff"}},"strokes":[{}]}}"##,
            strokes.join(",")
        )
    }

    /// An edit that removes, adds and replaces strokes: the index answers for the scene after,
    /// the added strokes' parents in the paint order, and builds only what changed.
    #[test]
    fn the_stroke_index_follows_strokes_added_removed_and_replaced() {
        let scene = scene_of(&[bar("a", 100.0), bar("b", 200.0), bar("c", 300.0)]);
        let mut index = StrokeIndex::new(&scene, 0.25).ok().unwrap();
        assert_eq!(index.stroke_at(300.0, 200.0).as_deref(), Some("b"));
        // b goes; d comes first and e (a marking of c, at y = 350) second; c moves to y = 350.
        let changed = scene_of(&[bar("d", 200.0), bar("e", 350.0), bar("c", 350.0)]);
        let built = index
            .edit(
                vec!["b".into()],
                &changed,
                vec![0, 1, 3],
                vec!["".into(), "c".into(), "".into()],
            )
            .ok()
            .unwrap();
        assert_eq!(built, 3);
        assert_eq!(index.stroke_at(300.0, 200.0).as_deref(), Some("d"));
        assert_eq!(index.stroke_at(300.0, 100.0).as_deref(), Some("a"));
        assert_eq!(index.stroke_at(300.0, 300.0), None);
        // e is before c in the file, but a marking is painted over its parent.
        assert_eq!(index.stroke_at(300.0, 350.0).as_deref(), Some("e"));
        assert_eq!(
            index.strokes_within(0.0, 0.0, 700.0, 400.0),
            ["d", "e", "a", "c"]
        );
        assert_eq!(index.bounds().len(), 16);
        // Undone: d and e go, b comes back at place 1, c back to y = 300.
        let back = scene_of(&[bar("b", 200.0), bar("c", 300.0)]);
        let built = index
            .edit(
                vec!["d".into(), "e".into()],
                &back,
                vec![1, 2],
                vec!["".into(), "".into()],
            )
            .ok()
            .unwrap();
        assert_eq!(built, 2);
        assert_eq!(
            index.strokes_within(0.0, 0.0, 700.0, 400.0),
            ["a", "b", "c"]
        );
        assert_eq!(index.stroke_at(300.0, 300.0).as_deref(), Some("c"));
        assert_eq!(index.stroke_at(300.0, 350.0), None);
    }

    #[test]
    fn format_rules_are_the_cores_constants() {
        let rules: serde_json::Value = serde_json::from_str(&format_rules()).unwrap();
        assert_eq!(rules["pointCapLength"], 1.0);
        assert_eq!(rules["minimumPoints"][3], 4);
        assert_eq!(rules["defaultCaps"]["start"], "round");
    }

    #[test]
    fn insert_point_adds_one_point_on_the_skeleton_or_nothing_far_from_it() {
        let out = edit::insert_point(STRAIGHT, r#"["bar"]"#, 300.0, 201.0, 3.0)
            .ok()
            .unwrap()
            .unwrap();
        let out: serde_json::Value = serde_json::from_str(&out).unwrap();
        assert_eq!(out["id"], "bar");
        let points = out["scene"]["strokes"][0]["points"].as_array().unwrap();
        assert_eq!(points.len(), 5);
        let index = out["index"].as_u64().unwrap() as usize;
        assert!((points[index]["y"].as_f64().unwrap() - 200.0).abs() < 1e-9);
        let far = edit::insert_point(STRAIGHT, r#"["bar"]"#, 300.0, 260.0, 3.0);
        assert!(far.ok().unwrap().is_none());
        let unlisted = edit::insert_point(STRAIGHT, "[]", 300.0, 200.0, 3.0);
        assert!(unlisted.ok().unwrap().is_none());
    }

    #[test]
    fn the_editors_deform_request_keeps_the_area() {
        let request = r#"{"strokeIds":["bar"],"factor":0.6,"axisDegrees":0,"method":"exact",
            "iterations":200,"rate":0.02,"lockedRadii":[["bar",1,0]],"fixedPoints":[],"seed":2}"#;
        let out: serde_json::Value =
            serde_json::from_str(&deform(STRAIGHT, request).ok().unwrap()).unwrap();
        let area = &out["areas"][0];
        let (before, after) = (
            area["before"].as_f64().unwrap(),
            area["after"].as_f64().unwrap(),
        );
        assert!((after - before).abs() / before < 1e-6);
        assert_eq!(out["scene"]["strokes"][0]["points"][1]["r"][0], 15.0);
        // The scene in the answer is a valid scene file.
        assert!(normalize_scene(&out["scene"].to_string()).is_ok());
    }

    #[test]
    fn the_pen_tools_fit_gives_a_stroke_that_joins_a_scene() {
        let nan = f64::NAN;
        let samples: Vec<f64> = (0..50)
            .flat_map(|i| {
                let x = 100.0 + 6.0 * f64::from(i);
                [x, 200.0 + 0.1 * x, 0.6, 0.0, -30.0, 8.0 * f64::from(i)]
            })
            .chain([400.0, 241.0, nan, nan, nan, nan])
            .collect();
        let request = r##"{"tolerance":1,"degree":3,"width":[2,20],"gamma":1,"pressure":"pen",
            "taper":null,"colors":["#ff0000","#0000ff"],"id":"ink"}"##;
        let out: serde_json::Value =
            serde_json::from_str(&fit::fit_stroke_json(&samples, request).unwrap()).unwrap();
        assert_eq!(out["stroke"]["id"], "ink");
        assert_eq!(out["stats"]["samples"], 51);
        assert!(out["stats"]["maxErrorPx"].as_f64().unwrap() <= 1.0);
        let mut scene: serde_json::Value = serde_json::from_str(STRAIGHT).unwrap();
        scene["strokes"]
            .as_array_mut()
            .unwrap()
            .push(out["stroke"].clone());
        assert!(normalize_scene(&scene.to_string()).is_ok());
        let preview: serde_json::Value =
            serde_json::from_str(&fit::preview_stroke_json(&samples, request).unwrap()).unwrap();
        assert_eq!(preview["degree"], 1);
        let error = fit::fit_stroke_json(&samples[..5], request).unwrap_err();
        assert!(error.contains("expected 6 numbers a sample"), "{error}");
        let error = fit::fit_stroke_json(&[nan; 6], request).unwrap_err();
        assert!(error.starts_with("samples[0].x: "), "{error}");
    }
}
