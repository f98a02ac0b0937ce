//! The checks on an animation that JSON cannot express by itself: ranges, the whole number of
//! frames, key order and times, and the strokes and points the tracks name. Run by the reader
//! and by [`crate::Scene::validate`].

use std::collections::{HashMap, HashSet};

use super::model::{
    Animation, CapEnd, DeformTrack, Key, PointField, Property, PropertyKeys, PropertyTrack, Track,
};
use super::timing::whole_frames;
use super::{MAX_DURATION, MAX_FPS, MAX_KEYS_PER_TRACK, MAX_TRACKS, SEED_LIMIT};
use crate::deform::anneal::MAX_ITERATIONS;
use crate::deform::{Axis, Method};
use crate::scene::read::too_many;
use crate::scene::validate::show;
use crate::scene::{Cap, Scene, SceneError, Stroke, MAX_CAP_LENGTH, MAX_COORDINATE, MAX_RADIUS};

/// Every error in `animation` of `scene`, paths under `animation`.
pub(crate) fn check_animation(animation: &Animation, scene: &Scene, errors: &mut Vec<SceneError>) {
    let path = "animation";
    let mut timing_ok = true;
    for (name, value, limit, unit) in [
        ("fps", animation.fps, MAX_FPS, "frames per second"),
        ("duration", animation.duration, MAX_DURATION, "seconds"),
    ] {
        if !(value.is_finite() && value > 0.0 && value <= limit) {
            timing_ok = false;
            errors.push(SceneError::new(
                format!("{path}.{name}"),
                format!(
                    "{name} must be a number above 0 and at most {limit} ({unit}), got {}",
                    show(value)
                ),
            ));
        }
    }
    if timing_ok && whole_frames(animation.duration, animation.fps).is_none() {
        errors.push(SceneError::new(
            format!("{path}.duration"),
            format!(
                "a duration of {} s at {} fps is {} frames; the duration must be a whole number of frames",
                show(animation.duration),
                show(animation.fps),
                show((animation.duration * animation.fps * 1e6).round() / 1e6)
            ),
        ));
    }
    if animation.tracks.len() > MAX_TRACKS {
        errors.push(SceneError::new(
            format!("{path}.tracks"),
            too_many(animation.tracks.len(), "tracks", "an animation", MAX_TRACKS),
        ));
    }
    let duration = timing_ok.then_some(animation.duration);
    // One look-up table for every track: linear in tracks plus strokes, not their product.
    let mut strokes: Strokes = HashMap::with_capacity(scene.strokes.len());
    for stroke in &scene.strokes {
        strokes.entry(stroke.id.as_str()).or_insert(stroke);
    }
    for (i, track) in animation.tracks.iter().enumerate() {
        let path = format!("{path}.tracks[{i}]");
        match track {
            Track::Deform(track) => check_deform_track(track, &strokes, &path, duration, errors),
            Track::Property(track) => {
                check_property_track(track, &strokes, &path, duration, errors)
            }
        }
    }
}

/// The scene's strokes by id (the first of each id).
type Strokes<'a> = HashMap<&'a str, &'a Stroke>;

fn no_stroke(id: &str) -> String {
    format!("no stroke has the id \"{}\"", crate::scene::error::echo(id))
}

fn check_point_index(stroke: &Stroke, index: usize, path: String, errors: &mut Vec<SceneError>) {
    if index >= stroke.points.len() {
        errors.push(SceneError::new(
            path,
            format!(
                "stroke \"{}\" has {} control points (0 to {}), got point {index}",
                crate::scene::error::echo(&stroke.id),
                stroke.points.len(),
                stroke.points.len().saturating_sub(1)
            ),
        ));
    }
}

fn check_deform_track(
    track: &DeformTrack,
    scene: &Strokes<'_>,
    path: &str,
    duration: Option<f64>,
    errors: &mut Vec<SceneError>,
) {
    if track.strokes.is_empty() {
        errors.push(SceneError::new(
            format!("{path}.strokes"),
            "a deformation track needs at least 1 stroke",
        ));
    }
    let mut seen = HashSet::new();
    for (j, id) in track.strokes.iter().enumerate() {
        if !scene.contains_key(id.as_str()) {
            errors.push(SceneError::new(
                format!("{path}.strokes[{j}]"),
                no_stroke(id),
            ));
        } else if !seen.insert(id.as_str()) {
            errors.push(SceneError::new(
                format!("{path}.strokes[{j}]"),
                format!(
                    "stroke \"{}\" is listed more than once",
                    crate::scene::error::echo(id)
                ),
            ));
        }
    }
    if let Axis::Degrees(degrees) = track.axis {
        if !(degrees.is_finite() && degrees.abs() <= 360.0) {
            errors.push(SceneError::new(
                format!("{path}.axis"),
                format!(
                    "an axis angle must be from -360 to 360 degrees, got {}",
                    show(degrees)
                ),
            ));
        }
    }
    if let Some(pivot) = track.pivot {
        for (k, value) in [pivot.x, pivot.y].into_iter().enumerate() {
            if !(value.is_finite() && value.abs() <= MAX_COORDINATE) {
                errors.push(SceneError::new(
                    format!("{path}.pivot[{k}]"),
                    format!(
                        "a pivot coordinate must be a finite number with |value| <= {}, got {}",
                        show(MAX_COORDINATE),
                        show(value)
                    ),
                ));
            }
        }
    }
    if let Method::Anneal(options) = track.method {
        if !(1..=MAX_ITERATIONS).contains(&options.iterations) {
            errors.push(SceneError::new(
                format!("{path}.iterations"),
                format!(
                    "iterations must be from 1 to {MAX_ITERATIONS}, got {}",
                    options.iterations
                ),
            ));
        }
        // The reader refuses such a seed; a model built in code must not hold one that its
        // file would lose (found by the `animation` fuzz target: crash-a2ff0fdd).
        if options.seed >= SEED_LIMIT {
            errors.push(SceneError::new(
                format!("{path}.seed"),
                format!(
                    "seed must be a whole number from 0 to 2^53, got {}",
                    options.seed
                ),
            ));
        }
        if !(options.rate > 0.0 && options.rate < 1.0) {
            errors.push(SceneError::new(
                format!("{path}.rate"),
                format!(
                    "rate must be a fraction with 0 < rate < 1, got {}",
                    show(options.rate)
                ),
            ));
        }
    }
    // Locks and fixes name strokes of this track (a constraint on a stroke the track does not
    // solve would do nothing, silently).
    let in_track = |id: &str, what: &str, at: String, errors: &mut Vec<SceneError>| match scene
        .get(id)
        .copied()
    {
        None => {
            errors.push(SceneError::new(at, no_stroke(id)));
            None
        }
        Some(_) if !track.strokes.iter().any(|s| s == id) => {
            errors.push(SceneError::new(
                at,
                format!(
                    "{what} stroke \"{}\", which this track does not deform (its strokes: {})",
                    crate::scene::error::echo(id),
                    track.strokes.join(", ")
                ),
            ));
            None
        }
        stroke => stroke,
    };
    for (j, lock) in track.locks.iter().enumerate() {
        let at = format!("{path}.lock[{j}]");
        if let Some(stroke) = in_track(&lock.stroke, "a lock names", format!("{at}.stroke"), errors)
        {
            check_point_index(stroke, lock.point, format!("{at}.point"), errors);
        }
    }
    for (j, fix) in track.fixes.iter().enumerate() {
        let at = format!("{path}.fix[{j}]");
        if let Some(stroke) = in_track(&fix.stroke, "a fix names", format!("{at}.stroke"), errors) {
            check_point_index(stroke, fix.point, format!("{at}.point"), errors);
        }
    }
    check_keys(&track.keys, path, duration, errors, |value| {
        (value.is_finite() && value > 0.0 && value <= MAX_FACTOR).then_some(()).ok_or_else(|| {
            format!(
                "a squash/stretch factor must be a number above 0 and at most {MAX_FACTOR} (below 1 squashes, above 1 stretches), got {}",
                show(value)
            )
        })
    });
}

/// The largest squash-and-stretch factor a key may give (and the reciprocal of the deepest
/// squash): a hundredfold stretch is far past any cartoon, and keeps the points in range.
pub const MAX_FACTOR: f64 = 100.0;

fn check_property_track(
    track: &PropertyTrack,
    scene: &Strokes<'_>,
    path: &str,
    duration: Option<f64>,
    errors: &mut Vec<SceneError>,
) {
    let stroke = scene.get(track.stroke.as_str()).copied();
    if stroke.is_none() {
        errors.push(SceneError::new(
            format!("{path}.stroke"),
            no_stroke(&track.stroke),
        ));
    }
    match (track.property, stroke) {
        (Property::Point { index, .. }, Some(stroke)) => {
            check_point_index(stroke, index, format!("{path}.point"), errors)
        }
        (Property::CapLength(end), Some(stroke)) => {
            let (cap, which) = match end {
                CapEnd::Start => (&stroke.caps.start, "start"),
                CapEnd::End => (&stroke.caps.end, "end"),
            };
            if !matches!(cap, Cap::Point { .. }) {
                errors.push(SceneError::new(
                    format!("{path}.property"),
                    format!(
                        "{} animates a pointed cap's length, and the {which} cap of stroke \"{}\" is \"{}\"",
                        end.name(),
                        crate::scene::error::echo(&stroke.id),
                        cap.shape_name()
                    ),
                ));
            }
        }
        (_, None) => {}
    }
    match &track.keys {
        PropertyKeys::Color(keys) => check_keys(keys, path, duration, errors, |_| Ok(())),
        PropertyKeys::Number(keys) => {
            let property = track.property;
            check_keys(keys, path, duration, errors, |value| {
                number_in_range(property, value)
            })
        }
    }
}

/// Whether `value` is one the property may take, as the scene format says of the field.
fn number_in_range(property: Property, value: f64) -> Result<(), String> {
    let (ok, expected) = match property {
        Property::Point {
            field: PointField::X | PointField::Y,
            ..
        } => (
            value.is_finite() && value.abs() <= MAX_COORDINATE,
            format!(
                "a finite coordinate with |value| <= {}",
                show(MAX_COORDINATE)
            ),
        ),
        Property::Point { .. } => (
            value.is_finite() && (0.0..=MAX_RADIUS).contains(&value),
            format!("a radius from 0 to {}", show(MAX_RADIUS)),
        ),
        Property::CapLength(_) => (
            value.is_finite() && value > 0.0 && value <= MAX_CAP_LENGTH,
            format!("a cap length above 0 and at most {MAX_CAP_LENGTH} (end radii)"),
        ),
    };
    if ok {
        Ok(())
    } else {
        Err(format!(
            "{} takes {expected}, got {}",
            property.name(),
            show(value)
        ))
    }
}

fn check_keys<T>(
    keys: &[Key<T>],
    path: &str,
    duration: Option<f64>,
    errors: &mut Vec<SceneError>,
    value_ok: impl Fn(T) -> Result<(), String>,
) where
    T: Copy,
{
    let keys_path = format!("{path}.keys");
    if keys.is_empty() {
        errors.push(SceneError::new(&keys_path, "a track needs at least 1 key"));
    }
    if keys.len() > MAX_KEYS_PER_TRACK {
        errors.push(SceneError::new(
            &keys_path,
            too_many(keys.len(), "keys", "a track", MAX_KEYS_PER_TRACK),
        ));
    }
    let mut previous: Option<f64> = None;
    for (k, key) in keys.iter().enumerate() {
        let at = format!("{keys_path}[{k}]");
        let time_ok =
            key.time.is_finite() && key.time >= 0.0 && duration.is_none_or(|d| key.time <= d);
        if !time_ok {
            let range = match duration {
                Some(d) => format!("from 0 to the animation's duration ({} s)", show(d)),
                None => "from 0".to_owned(),
            };
            errors.push(SceneError::new(
                format!("{at}.time"),
                format!(
                    "a key's time must be a number of seconds {range}, got {}",
                    show(key.time)
                ),
            ));
        } else if let Some(before) = previous.filter(|&before| key.time <= before) {
            errors.push(SceneError::new(
                format!("{at}.time"),
                format!(
                    "key out of order: its time {} s is not after the previous key's {} s (keys go in increasing time)",
                    show(key.time),
                    show(before)
                ),
            ));
        }
        if key.time.is_finite() {
            previous = Some(previous.map_or(key.time, |p| p.max(key.time)));
        }
        if let Err(message) = value_ok(key.value) {
            errors.push(SceneError::new(format!("{at}.value"), message));
        }
        if let Err(message) = key.easing.check() {
            errors.push(SceneError::new(format!("{at}.easing"), message));
        }
    }
}
