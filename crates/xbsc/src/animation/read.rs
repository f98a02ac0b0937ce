//! Reading a scene's `animation`: the first pass of the scene reader (`scene/read.rs`), which
//! reports what the JSON gets wrong and puts placeholders where a value is wrong; the
//! validator ([`super::validate`]) then checks ranges, order and references.

use kurbo::Point;

use super::easing::Easing;
use super::model::{
    Animation, CapEnd, DeformTrack, Key, PointField, PointFix, Property, PropertyKeys,
    PropertyTrack, RadiusLock, Track,
};
use super::{MAX_KEYS_PER_TRACK, MAX_TRACKS, SEED_LIMIT};
use crate::deform::{AnnealOptions, AreaKind, Axis, Method, SquashMode};
use crate::envelope::Side;
use crate::scene::json::Json;
use crate::scene::read::{closest_name, field_path, index_path, too_many, Object, Reader};

const ANIMATION_FIELDS: &[&str] = &["fps", "duration", "loop", "tracks"];
const DEFORM_FIELDS: &[&str] = &[
    "deform",
    "strokes",
    "axis",
    "pivot",
    "mode",
    "method",
    "iterations",
    "rate",
    "seed",
    "area",
    "lock",
    "fix",
    "keys",
];
const PROPERTY_FIELDS: &[&str] = &["stroke", "point", "property", "keys"];
const KEY_FIELDS: &[&str] = &["time", "value", "easing"];
const LOCK_FIELDS: &[&str] = &["stroke", "point", "side"];
const FIX_FIELDS: &[&str] = &["stroke", "point"];
/// The deformations a deformation track may name.
pub(crate) const DEFORMATIONS: &[&str] = &["squash-stretch"];

/// The property names a property track may give, point fields first.
fn property_names() -> Vec<&'static str> {
    PointField::ALL
        .iter()
        .map(|(name, _)| *name)
        .chain(CapEnd::ALL.iter().map(|(name, _)| *name))
        .collect()
}

impl Reader {
    pub(crate) fn animation(&mut self, value: &Json, path: &str) -> Animation {
        let mut animation = Animation {
            fps: 1.0,
            duration: 1.0,
            looping: false,
            tracks: Vec::new(),
        };
        let Some(object) = self.object(value, path, "an animation", ANIMATION_FIELDS) else {
            return animation;
        };
        if let Some(fps) = self.required(&object, path, "fps") {
            animation.fps = self.number(fps, &field_path(path, "fps"));
        }
        if let Some(duration) = self.required(&object, path, "duration") {
            animation.duration = self.number(duration, &field_path(path, "duration"));
        }
        if self.replaced.contains(&field_path(path, "fps"))
            || self.replaced.contains(&field_path(path, "duration"))
        {
            // The whole-frames rule and the key times depend on both.
            self.replaced.insert(field_path(path, "duration"));
        }
        if let Some(looping) = object.get("loop") {
            match looping {
                Json::Bool(b) => animation.looping = *b,
                other => self.fail_expected(&field_path(path, "loop"), "true or false", other),
            }
        }
        if let Some(tracks) = self.required(&object, path, "tracks") {
            let tracks_path = field_path(path, "tracks");
            match tracks {
                Json::Array(items) if items.len() > MAX_TRACKS => self.fail(
                    &tracks_path,
                    too_many(items.len(), "tracks", "an animation", MAX_TRACKS),
                ),
                Json::Array(items) => {
                    animation.tracks = items
                        .iter()
                        .enumerate()
                        .map(|(i, item)| self.track(item, &index_path(&tracks_path, i)))
                        .collect();
                }
                other => self.fail_expected(&tracks_path, "an array of tracks", other),
            }
        }
        animation
    }

    /// A track; where it is not recognisably one, a placeholder, its path marked replaced so
    /// that the validator says nothing about it and the later tracks keep their indices.
    fn track(&mut self, value: &Json, path: &str) -> Track {
        let placeholder = || {
            Track::Property(PropertyTrack {
                stroke: String::new(),
                property: Property::Point {
                    index: 0,
                    field: PointField::X,
                },
                keys: PropertyKeys::Number(Vec::new()),
            })
        };
        let Json::Object(fields) = value else {
            self.fail_expected(path, "a track (an object)", value);
            return placeholder();
        };
        let has = |name: &str| fields.iter().any(|(key, _)| key == name);
        match (has("deform"), has("property")) {
            (true, false) => match self.object(value, path, "a deformation track", DEFORM_FIELDS) {
                Some(object) => Track::Deform(self.deform_track(&object, path)),
                None => placeholder(),
            },
            (false, true) => match self.object(value, path, "a property track", PROPERTY_FIELDS) {
                Some(object) => Track::Property(self.property_track(&object, path)),
                None => placeholder(),
            },
            (true, true) => {
                self.fail(
                    path,
                    "a track has either `deform` (a deformation track) or `property` (a property track), not both",
                );
                placeholder()
            }
            (false, false) => {
                self.fail(
                    path,
                    "a track needs `deform` (a deformation track: \"squash-stretch\") or `property` (a property track: x, y, r1, r2, color1, color2, capStartLength, capEndLength)",
                );
                placeholder()
            }
        }
    }

    fn deform_track(&mut self, object: &Object<'_>, path: &str) -> DeformTrack {
        let mut track = DeformTrack::new(Vec::new(), Vec::new());
        if let Some(deform) = object.get("deform") {
            let deform_path = field_path(path, "deform");
            match deform {
                Json::String(name) if DEFORMATIONS.contains(&name.as_ref()) => {}
                other => {
                    let hint = match other {
                        Json::String(name) => closest_name(name, DEFORMATIONS)
                            .map(|s| format!(" (did you mean \"{s}\"?)"))
                            .unwrap_or_default(),
                        _ => String::new(),
                    };
                    self.fail_expected(
                        &deform_path,
                        &format!("the deformation \"squash-stretch\"{hint}"),
                        other,
                    );
                }
            }
        }
        if let Some(strokes) = self.required(object, path, "strokes") {
            let strokes_path = field_path(path, "strokes");
            match strokes {
                Json::Array(items) => {
                    track.strokes = items
                        .iter()
                        .enumerate()
                        .map(|(i, item)| {
                            self.string(item, &index_path(&strokes_path, i))
                                .unwrap_or_default()
                                .to_owned()
                        })
                        .collect();
                }
                other => self.fail_expected(&strokes_path, "an array of stroke ids", other),
            }
        }
        if let Some(axis) = object.get("axis") {
            let axis_path = field_path(path, "axis");
            track.axis = match axis {
                Json::String(name) if name == "x" => Axis::X,
                Json::String(name) if name == "y" => Axis::Y,
                Json::Number(degrees) => Axis::Degrees(*degrees),
                other => {
                    self.fail_expected(
                        &axis_path,
                        "\"x\", \"y\" or an angle in degrees from +x toward +y",
                        other,
                    );
                    Axis::Y
                }
            };
        }
        if let Some(pivot) = object.get("pivot") {
            let [x, y] = self.pair(
                pivot,
                &field_path(path, "pivot"),
                "numbers [x, y]",
                0.0,
                |reader, v, p| reader.number(v, p),
            );
            track.pivot = Some(Point::new(x, y));
        }
        if let Some(mode) = object.get("mode") {
            let options = [
                ("classic", SquashMode::Classic),
                ("skeleton", SquashMode::Skeleton),
            ];
            track.mode = self
                .name(mode, &field_path(path, "mode"), &options)
                .unwrap_or_default();
        }
        let mut anneal = false;
        if let Some(method) = object.get("method") {
            anneal = self.name(
                method,
                &field_path(path, "method"),
                &[("exact", false), ("anneal", true)],
            ) == Some(true);
        }
        let mut settings = AnnealOptions::DEFAULT;
        for name in ["iterations", "rate", "seed"] {
            let Some(value) = object.get(name) else {
                continue;
            };
            let value_path = field_path(path, name);
            if !anneal {
                self.fail(
                    &value_path,
                    format!("`{name}` belongs to \"method\": \"anneal\""),
                );
                continue;
            }
            match name {
                "rate" => settings.rate = self.number(value, &value_path),
                _ => {
                    let number = self.number(value, &value_path);
                    // 2^53 (SEED_LIMIT): every whole number below it is exact in a JSON number.
                    if !(number.fract() == 0.0 && (0.0..SEED_LIMIT as f64).contains(&number)) {
                        if !self.replaced.contains(&value_path) {
                            self.fail(
                                &value_path,
                                format!(
                                    "{name} must be a whole number from 0 to 2^53, got {}",
                                    crate::scene::validate::show(number)
                                ),
                            );
                        }
                    } else if name == "seed" {
                        settings.seed = number as u64;
                    } else {
                        settings.iterations = number as usize;
                    }
                }
            }
        }
        if anneal {
            track.method = Method::Anneal(settings);
        }
        if let Some(area) = object.get("area") {
            let options = [("region", AreaKind::Painted), ("mesh", AreaKind::Mesh)];
            track.area = self
                .name(area, &field_path(path, "area"), &options)
                .unwrap_or_default();
        }
        if let Some(locks) = object.get("lock") {
            track.locks = self.list(
                locks,
                &field_path(path, "lock"),
                "radius locks",
                |r, v, p| {
                    let object = r.object(v, p, "a radius lock", LOCK_FIELDS)?;
                    let stroke = r.stroke_id(&object, p)?;
                    let point = r.index(&object, p)?;
                    let side = match r.required(&object, p, "side")? {
                        Json::Number(n) if *n == 1.0 => Side::One,
                        Json::Number(n) if *n == 2.0 => Side::Two,
                        other => {
                            r.fail_expected(&field_path(p, "side"), "1 or 2", other);
                            return None;
                        }
                    };
                    Some(RadiusLock {
                        stroke,
                        point,
                        side,
                    })
                },
            );
        }
        if let Some(fixes) = object.get("fix") {
            track.fixes = self.list(
                fixes,
                &field_path(path, "fix"),
                "fixed points",
                |r, v, p| {
                    let object = r.object(v, p, "a fixed point", FIX_FIELDS)?;
                    let stroke = r.stroke_id(&object, p)?;
                    let point = r.index(&object, p)?;
                    Some(PointFix { stroke, point })
                },
            );
        }
        if let Some(keys) = self.required(object, path, "keys") {
            track.keys = self.keys(keys, &field_path(path, "keys"), |r, v, p| r.number(v, p));
        }
        track
    }

    fn property_track(&mut self, object: &Object<'_>, path: &str) -> PropertyTrack {
        let stroke = self.stroke_id(object, path).unwrap_or_default();
        let names = property_names();
        let property_path = field_path(path, "property");
        let name = match self.required(object, path, "property") {
            Some(Json::String(name)) if names.contains(&name.as_ref()) => Some(name.as_ref()),
            Some(Json::String(name)) => {
                let hint = closest_name(name, &names)
                    .map(|s| format!(" (did you mean \"{s}\"?)"))
                    .unwrap_or_default();
                self.fail(
                    &property_path,
                    format!(
                        "unknown property \"{}\"{hint}; expected one of: {}",
                        crate::scene::error::echo(name),
                        names.join(", ")
                    ),
                );
                None
            }
            Some(other) => {
                self.fail_expected(&property_path, "a property name", other);
                None
            }
            None => None,
        };
        let point_field = name.and_then(|name| {
            PointField::ALL
                .iter()
                .find(|(n, _)| *n == name)
                .map(|(_, f)| *f)
        });
        let cap_end = name.and_then(|name| {
            CapEnd::ALL
                .iter()
                .find(|(n, _)| *n == name)
                .map(|(_, e)| *e)
        });
        let property = match (point_field, cap_end) {
            (Some(field), _) => {
                let index = self.index(object, path);
                Property::Point {
                    index: index.unwrap_or(0),
                    field,
                }
            }
            (None, Some(end)) => {
                if object.get("point").is_some() {
                    self.fail(
                        &field_path(path, "point"),
                        format!(
                            "`point` belongs to the point properties, not to \"{}\"",
                            end.name()
                        ),
                    );
                }
                Property::CapLength(end)
            }
            (None, None) => {
                // Unknown property: the keys are still read, as numbers or colours as written.
                Property::Point {
                    index: 0,
                    field: PointField::X,
                }
            }
        };
        let keys_path = field_path(path, "keys");
        let keys = match self.required(object, path, "keys") {
            Some(keys) if property.is_color() => {
                PropertyKeys::Color(self.keys(keys, &keys_path, |r, v, p| r.color(v, p)))
            }
            Some(keys) => {
                PropertyKeys::Number(self.keys(keys, &keys_path, |r, v, p| r.number(v, p)))
            }
            None => PropertyKeys::Number(Vec::new()),
        };
        if name.is_none() {
            // Nothing about this track means anything to the validator.
            self.replaced.insert(path.to_owned());
        }
        PropertyTrack {
            stroke,
            property,
            keys,
        }
    }

    /// The required `stroke` id of a track, lock or fix.
    fn stroke_id(&mut self, object: &Object<'_>, path: &str) -> Option<String> {
        let value = self.required(object, path, "stroke")?;
        self.string(value, &field_path(path, "stroke"))
            .map(str::to_owned)
    }

    /// The required `point` index of a track, lock or fix.
    fn index(&mut self, object: &Object<'_>, path: &str) -> Option<usize> {
        let point_path = field_path(path, "point");
        match self.required(object, path, "point")? {
            Json::Number(n) if n.fract() == 0.0 && (0.0..1e9).contains(n) => Some(*n as usize),
            other => {
                self.fail_expected(
                    &point_path,
                    "a control point index (a whole number from 0)",
                    other,
                );
                None
            }
        }
    }

    /// An array whose items `item` reads, dropping those it cannot (reported by it).
    fn list<T>(
        &mut self,
        value: &Json,
        path: &str,
        what: &str,
        mut item: impl FnMut(&mut Self, &Json, &str) -> Option<T>,
    ) -> Vec<T> {
        match value {
            Json::Array(items) => {
                let read: Vec<Option<T>> = items
                    .iter()
                    .enumerate()
                    .map(|(i, v)| item(self, v, &index_path(path, i)))
                    .collect();
                if read.iter().any(Option::is_none) {
                    // Indices of the rest would not match the file's.
                    self.replaced.insert(path.to_owned());
                }
                read.into_iter().flatten().collect()
            }
            other => {
                self.fail_expected(path, &format!("an array of {what}"), other);
                Vec::new()
            }
        }
    }

    fn keys<T: Copy>(
        &mut self,
        value: &Json,
        path: &str,
        mut read_value: impl FnMut(&mut Self, &Json, &str) -> T,
    ) -> Vec<Key<T>> {
        match value {
            Json::Array(items) if items.len() > MAX_KEYS_PER_TRACK => {
                self.fail(
                    path,
                    too_many(items.len(), "keys", "a track", MAX_KEYS_PER_TRACK),
                );
                Vec::new()
            }
            Json::Array(_) => self.list(value, path, "keys", |r, v, p| {
                let object = r.object(v, p, "a key", KEY_FIELDS)?;
                let time = r
                    .required(&object, p, "time")
                    .map(|t| r.number(t, &field_path(p, "time")));
                let value = r
                    .required(&object, p, "value")
                    .map(|v| read_value(r, v, &field_path(p, "value")));
                let easing = match object.get("easing") {
                    Some(easing) => r.easing(easing, &field_path(p, "easing")),
                    None => Easing::Linear,
                };
                Some(Key {
                    time: time?,
                    value: value?,
                    easing,
                })
            }),
            other => {
                self.fail_expected(path, "an array of keys", other);
                Vec::new()
            }
        }
    }

    fn easing(&mut self, value: &Json, path: &str) -> Easing {
        let names: Vec<&str> = Easing::NAMED.iter().map(|(name, _)| *name).collect();
        match value {
            Json::String(name) => match Easing::NAMED.iter().find(|(n, _)| n == name) {
                Some((_, easing)) => *easing,
                None => {
                    let hint = closest_name(name, &names)
                        .map(|s| format!(" (did you mean \"{s}\"?)"))
                        .unwrap_or_default();
                    self.fail(
                        path,
                        format!(
                            "unknown easing \"{}\"{hint}; expected one of {} or a cubic Bézier [x1, y1, x2, y2]",
                            crate::scene::error::echo(name),
                            names.join(", ")
                        ),
                    );
                    Easing::Linear
                }
            },
            Json::Array(items) if items.len() == 4 => {
                let mut numbers = [0.0; 4];
                for (i, item) in items.iter().enumerate() {
                    numbers[i] = self.number(item, &index_path(path, i));
                }
                Easing::CubicBezier(numbers)
            }
            Json::Array(items) => {
                let count = items.len();
                self.fail(
                    path,
                    format!(
                        "a cubic Bézier easing is 4 numbers [x1, y1, x2, y2], got {count} {}",
                        if count == 1 { "number" } else { "numbers" }
                    ),
                );
                Easing::Linear
            }
            other => {
                self.fail_expected(
                    path,
                    &format!("an easing ({} or [x1, y1, x2, y2])", names.join(", ")),
                    other,
                );
                Easing::Linear
            }
        }
    }
}
