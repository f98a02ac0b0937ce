//! The checks on a model that JSON cannot express by itself: ranges, point counts, ids and
//! parents. Run by the reader on every file, and by [`Scene::validate`] on models built in code.

use super::error::echo;
use super::read::too_many;
use super::{
    minimum_points, Canvas, Cap, ControlPoint, Scene, SceneError, Stroke, MAX_CANVAS_SIZE,
    MAX_CAP_COORDINATE, MAX_CAP_LENGTH, MAX_CAP_POINTS, MAX_COORDINATE, MAX_DEGREE,
    MAX_POINTS_PER_STROKE, MAX_RADIUS, MAX_STROKES, MIN_DEGREE,
};
use std::collections::HashMap;
use std::fmt::Display;

/// Every error in the scene, in document order.
pub(super) fn validate_scene(scene: &Scene) -> Vec<SceneError> {
    let mut errors = Vec::new();
    check_canvas(&scene.canvas, &mut errors);
    if scene.strokes.len() > MAX_STROKES {
        errors.push(SceneError::new(
            "strokes",
            too_many(scene.strokes.len(), "strokes", "a scene", MAX_STROKES),
        ));
    }
    for (i, stroke) in scene.strokes.iter().enumerate() {
        // Paths written out only for an error (`format_args!` is lazy): most strokes have none.
        check_stroke(stroke, &format_args!("strokes[{i}]"), &mut errors);
    }
    check_ids_and_parents(&scene.strokes, &mut errors);
    if let Some(animation) = &scene.animation {
        crate::animation::validate::check_animation(animation, scene, &mut errors);
    }
    errors.sort_by_key(|error| document_order(&error.path));
    errors
}

/// Where a path lies in the document, for sorting errors (stably) into document order by group:
/// the top and the canvas first, then each stroke, then the animation.
pub(super) fn document_order(path: &str) -> (u8, usize) {
    if path == "animation" || path.starts_with("animation.") || path.starts_with("animation[") {
        (2, 0)
    } else {
        stroke_index(path).map_or((0, 0), |i| (1, i))
    }
}

/// The `i` of a path under `strokes[i]`, `None` for the rest of the document.
pub(super) fn stroke_index(path: &str) -> Option<usize> {
    let rest = path.strip_prefix("strokes[")?;
    rest[..rest.find(']')?].parse().ok()
}

/// A number for a message: plain when of moderate size, in exponent form otherwise, so that
/// `1e300` does not print as three hundred digits.
pub(crate) fn show(value: f64) -> String {
    let magnitude = value.abs();
    if value.is_finite() && magnitude != 0.0 && !(1e-4..1e7).contains(&magnitude) {
        format!("{value:e}")
    } else {
        format!("{value}")
    }
}

fn check_canvas(canvas: &Canvas, errors: &mut Vec<SceneError>) {
    for (name, value) in [("width", canvas.width), ("height", canvas.height)] {
        if !(value.fract() == 0.0 && (1.0..=MAX_CANVAS_SIZE).contains(&value)) {
            errors.push(SceneError::new(
                format!("canvas.{name}"),
                format!("canvas {name} must be a whole number of pixels from 1 to {MAX_CANVAS_SIZE}, got {}", show(value)),
            ));
        }
    }
}

pub(crate) fn check_stroke(
    stroke: &Stroke,
    path: &(impl Display + ?Sized),
    errors: &mut Vec<SceneError>,
) {
    if stroke.id.is_empty() {
        errors.push(SceneError::new(
            format!("{path}.id"),
            "id must not be empty",
        ));
    }
    let degree_ok = (MIN_DEGREE..=MAX_DEGREE).contains(&stroke.degree);
    if !degree_ok {
        errors.push(SceneError::new(
            format!("{path}.degree"),
            format!(
                "degree must be a whole number from {MIN_DEGREE} to {MAX_DEGREE}, got {}",
                stroke.degree
            ),
        ));
    }
    // A clamped B-spline of degree p needs p + 1 control points; meaningless for a bad degree.
    if degree_ok && stroke.points.len() < minimum_points(stroke.degree) {
        errors.push(SceneError::new(
            format!("{path}.points"),
            format!(
                "a stroke of degree {} needs at least {} control points, got {}",
                stroke.degree,
                minimum_points(stroke.degree),
                stroke.points.len()
            ),
        ));
    }
    if stroke.points.len() > MAX_POINTS_PER_STROKE {
        errors.push(SceneError::new(
            format!("{path}.points"),
            too_many(
                stroke.points.len(),
                "control points",
                "a stroke",
                MAX_POINTS_PER_STROKE,
            ),
        ));
    }
    check_cap(
        &stroke.caps.start,
        &format_args!("{path}.caps.start"),
        errors,
    );
    check_cap(&stroke.caps.end, &format_args!("{path}.caps.end"), errors);
    for (i, point) in stroke.points.iter().enumerate() {
        check_point(point, &format_args!("{path}.points[{i}]"), errors);
    }
}

fn check_point(point: &ControlPoint, path: &(impl Display + ?Sized), errors: &mut Vec<SceneError>) {
    for (name, value) in [("x", point.x), ("y", point.y)] {
        if !(value.is_finite() && value.abs() <= MAX_COORDINATE) {
            errors.push(SceneError::new(
                format!("{path}.{name}"),
                format!(
                    "coordinate must be a finite number with |{name}| <= {}, got {}",
                    show(MAX_COORDINATE),
                    show(value)
                ),
            ));
        }
    }
    for (side, radius) in point.r.iter().enumerate() {
        if !(radius.is_finite() && (0.0..=MAX_RADIUS).contains(radius)) {
            errors.push(SceneError::new(
                format!("{path}.r[{side}]"),
                format!(
                    "radius must be a finite number from 0 to {}, got {}",
                    show(MAX_RADIUS),
                    show(*radius)
                ),
            ));
        }
    }
}

fn check_cap(cap: &Cap, path: &(impl Display + ?Sized), errors: &mut Vec<SceneError>) {
    match cap {
        Cap::Round | Cap::Flat => {}
        Cap::Point { length } => {
            if !(length.is_finite() && *length > 0.0 && *length <= MAX_CAP_LENGTH) {
                errors.push(SceneError::new(
                    format!("{path}.length"),
                    format!(
                        "length must be a number above 0 and at most {MAX_CAP_LENGTH} (end radii), got {} \
                         (use shape \"flat\" for no tip)",
                        show(*length)
                    ),
                ));
            }
        }
        Cap::Custom { points } => {
            if points.is_empty() {
                errors.push(SceneError::new(
                    format!("{path}.points"),
                    "a custom cap needs at least 1 point (use shape \"flat\" for a straight end)",
                ));
            } else if points.len() > MAX_CAP_POINTS {
                errors.push(SceneError::new(
                    format!("{path}.points"),
                    format!(
                        "a custom cap may have at most {MAX_CAP_POINTS} points, got {}",
                        points.len()
                    ),
                ));
            }
            for (i, point) in points.iter().enumerate() {
                for (axis, value) in point.iter().enumerate() {
                    if !(value.is_finite() && value.abs() <= MAX_CAP_COORDINATE) {
                        let name = ["u", "v"][axis];
                        errors.push(SceneError::new(
                            format!("{path}.points[{i}][{axis}]"),
                            format!(
                                "{name} must be a finite number with |{name}| <= {MAX_CAP_COORDINATE} (end radii), got {}",
                                show(*value)
                            ),
                        ));
                    }
                }
            }
        }
    }
}

/// Ids unique; each parent the id of another stroke; no chain of parents that comes back to
/// where it started.
fn check_ids_and_parents(strokes: &[Stroke], errors: &mut Vec<SceneError>) {
    let mut first_with_id: HashMap<&str, usize> = HashMap::new();
    for (i, stroke) in strokes.iter().enumerate() {
        if stroke.id.is_empty() {
            continue; // reported by check_stroke
        }
        if let Some(&first) = first_with_id.get(stroke.id.as_str()) {
            errors.push(SceneError::new(
                format!("strokes[{i}].id"),
                format!(
                    "duplicate id \"{}\" (already the id of strokes[{first}])",
                    echo(&stroke.id)
                ),
            ));
        } else {
            first_with_id.insert(&stroke.id, i);
        }
    }

    let mut parent_of: Vec<Option<usize>> = vec![None; strokes.len()];
    for (i, stroke) in strokes.iter().enumerate() {
        let Some(parent) = &stroke.parent else {
            continue;
        };
        match first_with_id.get(parent.as_str()) {
            Some(&p) if p == i => errors.push(SceneError::new(
                format!("strokes[{i}].parent"),
                format!(
                    "stroke \"{}\" cannot be a marking inside itself",
                    echo(parent)
                ),
            )),
            Some(&p) => parent_of[i] = Some(p),
            None => errors.push(SceneError::new(
                format!("strokes[{i}].parent"),
                format!("parent \"{}\" is not the id of any stroke", echo(parent)),
            )),
        }
    }

    // Each stroke has at most one parent, so following parents from any stroke either ends or
    // runs into a cycle; colour the strokes as they are walked to find each cycle once.
    #[derive(Clone, Copy, PartialEq)]
    enum Visit {
        New,
        OnWalk,
        Done,
    }
    let mut visit = vec![Visit::New; strokes.len()];
    for start in 0..strokes.len() {
        let mut walk = Vec::new();
        let mut current = Some(start);
        while let Some(i) = current {
            match visit[i] {
                Visit::Done => break,
                Visit::OnWalk => {
                    let cycle = &walk[walk.iter().position(|&j| j == i).unwrap_or(0)..];
                    report_cycle(strokes, cycle, errors);
                    break;
                }
                Visit::New => {
                    visit[i] = Visit::OnWalk;
                    walk.push(i);
                    current = parent_of[i];
                }
            }
        }
        for i in walk {
            visit[i] = Visit::Done;
        }
    }
}

/// Reports a cycle of parents at its first stroke in document order, listing it from there.
fn report_cycle(strokes: &[Stroke], cycle: &[usize], errors: &mut Vec<SceneError>) {
    let Some(offset) = cycle
        .iter()
        .enumerate()
        .min_by_key(|(_, &i)| i)
        .map(|(k, _)| k)
    else {
        return;
    };
    let ordered: Vec<usize> = cycle[offset..]
        .iter()
        .chain(&cycle[..offset])
        .copied()
        .collect();
    /// The most strokes of a cycle named in its message.
    const MAX_NAMED: usize = 10;
    let name = |i: usize| format!("\"{}\"", echo(&strokes[i].id));
    let mut names: Vec<String> = ordered.iter().take(MAX_NAMED).map(|&i| name(i)).collect();
    if ordered.len() > MAX_NAMED {
        names.push(format!("… ({} strokes in all)", ordered.len()));
    }
    names.push(name(ordered[0]));
    errors.push(SceneError::new(
        format!("strokes[{}].parent", ordered[0]),
        format!(
            "parents form a cycle: {} (each stroke is a marking inside the next)",
            names.join(" -> ")
        ),
    ));
}
