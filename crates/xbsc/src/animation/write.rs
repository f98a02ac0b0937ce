//! Writing an animation as JSON, in the field order of `docs/FORMAT.md`, defaults left out.

use super::easing::Easing;
use super::model::{Animation, DeformTrack, Key, Property, PropertyKeys, PropertyTrack, Track};
use crate::deform::{AreaKind, Axis, Method, SquashMode};
use crate::envelope::Side;
use crate::scene::json::Json;
use std::borrow::Cow;

fn field<'a>(name: &'static str, value: Json<'a>) -> (Cow<'a, str>, Json<'a>) {
    (Cow::Borrowed(name), value)
}

fn text(value: &str) -> Json<'_> {
    Json::String(value.into())
}

pub(crate) fn animation(animation: &Animation) -> Json<'_> {
    let mut fields = vec![
        field("fps", Json::Number(animation.fps)),
        field("duration", Json::Number(animation.duration)),
    ];
    if animation.looping {
        fields.push(field("loop", Json::Bool(true)));
    }
    let tracks = animation.tracks.iter().map(|track| match track {
        Track::Deform(track) => deform_track(track),
        Track::Property(track) => property_track(track),
    });
    fields.push(field("tracks", Json::Array(tracks.collect())));
    Json::Object(fields)
}

fn deform_track(track: &DeformTrack) -> Json<'_> {
    let strokes = track.strokes.iter().map(|id| text(id)).collect();
    let mut fields = vec![
        field("strokes", Json::Array(strokes)),
        field("deform", text("squash-stretch")),
    ];
    match track.axis {
        Axis::Y => {}
        Axis::X => fields.push(field("axis", text("x"))),
        Axis::Degrees(degrees) => fields.push(field("axis", Json::Number(degrees))),
    }
    if let Some(pivot) = track.pivot {
        let pair = vec![Json::Number(pivot.x), Json::Number(pivot.y)];
        fields.push(field("pivot", Json::Array(pair)));
    }
    if track.mode == SquashMode::Skeleton {
        fields.push(field("mode", text("skeleton")));
    }
    if let Method::Anneal(options) = track.method {
        fields.push(field("method", text("anneal")));
        fields.push(field("iterations", Json::Number(options.iterations as f64)));
        fields.push(field("rate", Json::Number(options.rate)));
        fields.push(field("seed", Json::Number(options.seed as f64)));
    }
    if track.area == AreaKind::Mesh {
        fields.push(field("area", text("mesh")));
    }
    if !track.locks.is_empty() {
        let locks = track.locks.iter().map(|lock| {
            let side = match lock.side {
                Side::One => 1.0,
                Side::Two => 2.0,
            };
            Json::Object(vec![
                field("stroke", text(&lock.stroke)),
                field("point", Json::Number(lock.point as f64)),
                field("side", Json::Number(side)),
            ])
        });
        fields.push(field("lock", Json::Array(locks.collect())));
    }
    if !track.fixes.is_empty() {
        let fixes = track.fixes.iter().map(|fix| {
            Json::Object(vec![
                field("stroke", text(&fix.stroke)),
                field("point", Json::Number(fix.point as f64)),
            ])
        });
        fields.push(field("fix", Json::Array(fixes.collect())));
    }
    fields.push(field("keys", keys(&track.keys, |v| Json::Number(*v))));
    Json::Object(fields)
}

fn property_track(track: &PropertyTrack) -> Json<'_> {
    let mut fields = vec![field("stroke", text(&track.stroke))];
    if let Property::Point { index, .. } = track.property {
        fields.push(field("point", Json::Number(index as f64)));
    }
    fields.push(field("property", text(track.property.name())));
    let keys = match &track.keys {
        PropertyKeys::Number(list) => keys(list, |v| Json::Number(*v)),
        PropertyKeys::Color(list) => keys(list, |c| Json::String(c.to_hex().into())),
    };
    fields.push(field("keys", keys));
    Json::Object(fields)
}

fn keys<T>(keys: &[Key<T>], value: impl Fn(&T) -> Json) -> Json<'_> {
    Json::Array(
        keys.iter()
            .map(|key| {
                let mut fields = vec![
                    field("time", Json::Number(key.time)),
                    field("value", value(&key.value)),
                ];
                if key.easing != Easing::Linear {
                    fields.push(field("easing", easing(key.easing)));
                }
                Json::Object(fields)
            })
            .collect(),
    )
}

fn easing(easing: Easing) -> Json<'static> {
    match (easing.name(), easing) {
        (Some(name), _) => text(name),
        (None, Easing::CubicBezier(numbers)) => {
            Json::Array(numbers.iter().map(|n| Json::Number(*n)).collect())
        }
        // Every other easing has a name.
        (None, _) => text("linear"),
    }
}
