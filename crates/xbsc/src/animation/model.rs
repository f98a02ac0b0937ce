//! The animation model: what a scene's `animation` holds once read and validated.

use kurbo::Point;

use super::easing::Easing;
use crate::deform::{AreaKind, Axis, Method, SquashMode};
use crate::envelope::Side;
use crate::scene::Color;

/// A scene's keyframed animation (`docs/FORMAT.md`, "Animation").
#[derive(Clone, Debug, PartialEq)]
pub struct Animation {
    /// Frames per second; finite, `0 < fps <= MAX_FPS`.
    pub fps: f64,
    /// Seconds; finite, `0 < duration <= MAX_DURATION`, a whole number of frames.
    pub duration: f64,
    /// Whether the animation plays again from the start after its end: then it has
    /// `duration · fps` frames (the frame at `duration` would be the first again), otherwise
    /// one more, the last at `duration`.
    pub looping: bool,
    /// Applied property tracks first, in order, then the deformation tracks, in order.
    pub tracks: Vec<Track>,
}

/// One animated thing.
#[derive(Clone, Debug, PartialEq)]
pub enum Track {
    Deform(DeformTrack),
    Property(PropertyTrack),
}

impl Track {
    /// The key times, in order.
    pub fn key_times(&self) -> Vec<f64> {
        match self {
            Track::Deform(track) => track.keys.iter().map(|k| k.time).collect(),
            Track::Property(track) => match &track.keys {
                PropertyKeys::Number(keys) => keys.iter().map(|k| k.time).collect(),
                PropertyKeys::Color(keys) => keys.iter().map(|k| k.time).collect(),
            },
        }
    }
}

/// A value at a time, and the easing of the segment from it to the next key.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Key<T> {
    /// Seconds from the start; `0 <= time <= duration`, strictly increasing along a track.
    pub time: f64,
    pub value: T,
    /// How the segment to the next key is shaped (ignored on the last key).
    pub easing: Easing,
}

impl<T> Key<T> {
    pub fn new(time: f64, value: T) -> Key<T> {
        Key {
            time,
            value,
            easing: Easing::Linear,
        }
    }

    pub fn with_easing(mut self, easing: Easing) -> Key<T> {
        self.easing = easing;
        self
    }
}

/// A squash-and-stretch factor on a timeline, for one stroke or several together: each frame
/// is `xbsc deform` with the factor of that time, the area kept and markings following.
#[derive(Clone, Debug, PartialEq)]
pub struct DeformTrack {
    /// The strokes deformed together about one pivot (non-empty, each id once).
    pub strokes: Vec<String>,
    pub axis: Axis,
    /// `None`: the centre of the bounding box of the deformed strokes' control points, as
    /// edited by the property tracks at that time.
    pub pivot: Option<Point>,
    pub mode: SquashMode,
    /// The exact method, or annealing (started from the exact solution, with a random stream
    /// per frame derived from the seed and the frame's time: see [`super::evaluate`]).
    pub method: Method,
    pub area: AreaKind,
    pub locks: Vec<RadiusLock>,
    pub fixes: Vec<PointFix>,
    /// The factor along the axis: below 1 squashes, above 1 stretches; finite and > 0.
    pub keys: Vec<Key<f64>>,
}

impl DeformTrack {
    /// A track on `strokes` with the defaults of `xbsc deform` (axis y, default pivot, classic
    /// mode, exact method, painted area, nothing locked or fixed).
    pub fn new(strokes: Vec<String>, keys: Vec<Key<f64>>) -> DeformTrack {
        DeformTrack {
            strokes,
            axis: Axis::Y,
            pivot: None,
            mode: SquashMode::Classic,
            method: Method::default(),
            area: AreaKind::Painted,
            locks: Vec::new(),
            fixes: Vec::new(),
            keys,
        }
    }
}

/// One radius the area restore keeps (`xbsc deform --lock ID:INDEX:SIDE`).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct RadiusLock {
    pub stroke: String,
    pub point: usize,
    pub side: Side,
}

/// One control point the squash leaves in place (`xbsc deform --fix ID:INDEX`).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct PointFix {
    pub stroke: String,
    pub point: usize,
}

/// One property of one stroke on a timeline: keyed shape editing.
#[derive(Clone, Debug, PartialEq)]
pub struct PropertyTrack {
    pub stroke: String,
    pub property: Property,
    /// Colour keys for [`Property::Color1`] and [`Property::Color2`], numbers otherwise.
    pub keys: PropertyKeys,
}

#[derive(Clone, Debug, PartialEq)]
pub enum PropertyKeys {
    Number(Vec<Key<f64>>),
    Color(Vec<Key<Color>>),
}

/// What a property track animates.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Property {
    /// A control point's `x`, `y`, radius of side 1 or 2, colour of side 1 or 2.
    Point { index: usize, field: PointField },
    /// The `length` of a pointed cap at the start or the end.
    CapLength(CapEnd),
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PointField {
    X,
    Y,
    R1,
    R2,
    Color1,
    Color2,
}

impl PointField {
    /// Every field with its name in the format, in the order FORMAT.md lists them.
    pub const ALL: [(&'static str, PointField); 6] = [
        ("x", PointField::X),
        ("y", PointField::Y),
        ("r1", PointField::R1),
        ("r2", PointField::R2),
        ("color1", PointField::Color1),
        ("color2", PointField::Color2),
    ];

    pub fn name(self) -> &'static str {
        PointField::ALL
            .iter()
            .find(|(_, field)| *field == self)
            .map_or("", |(name, _)| name)
    }

    pub fn is_color(self) -> bool {
        matches!(self, PointField::Color1 | PointField::Color2)
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CapEnd {
    Start,
    End,
}

impl CapEnd {
    /// Every end with its property name in the format.
    pub const ALL: [(&'static str, CapEnd); 2] = [
        ("capStartLength", CapEnd::Start),
        ("capEndLength", CapEnd::End),
    ];

    pub fn name(self) -> &'static str {
        match self {
            CapEnd::Start => "capStartLength",
            CapEnd::End => "capEndLength",
        }
    }
}

impl Property {
    /// The `property` field as the format spells it.
    pub fn name(self) -> &'static str {
        match self {
            Property::Point { field, .. } => field.name(),
            Property::CapLength(end) => end.name(),
        }
    }

    pub fn is_color(self) -> bool {
        matches!(self, Property::Point { field, .. } if field.is_color())
    }
}
