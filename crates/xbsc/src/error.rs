//! Errors for geometry built from a stroke that has not been through scene validation.

use std::fmt;

/// What is wrong with a stroke handed to [`Skeleton::try_new`](crate::Skeleton::try_new).
///
/// Validated strokes (see `docs/FORMAT.md`) never produce these; they exist so that callers that
/// build strokes in code (the editor, deformation) get a named error instead of odd geometry.
#[derive(Clone, Debug, PartialEq)]
pub enum GeometryError {
    /// The stroke has no control points.
    NoPoints,
    /// `degree` is outside `1..=5`.
    DegreeOutOfRange { degree: usize },
    /// Fewer than `degree + 1` control points.
    TooFewPoints { degree: usize, count: usize },
    /// A coordinate is NaN or infinite.
    NonFiniteCoordinate { point: usize },
    /// A radius is NaN, negative, or above [`MAX_RADIUS`](crate::scene::MAX_RADIUS).
    RadiusOutOfRange {
        point: usize,
        side: usize,
        radius: f64,
    },
    /// A cap parameter (point length, custom point) is NaN or infinite.
    NonFiniteCap { end: &'static str },
}

impl fmt::Display for GeometryError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            GeometryError::NoPoints => {
                write!(f, "points: a stroke needs at least one control point")
            }
            GeometryError::DegreeOutOfRange { degree } => {
                write!(f, "degree: {degree} is outside 1..=5")
            }
            GeometryError::TooFewPoints { degree, count } => write!(
                f,
                "points: degree {degree} needs at least {} control points, got {count}",
                degree + 1
            ),
            GeometryError::NonFiniteCoordinate { point } => {
                write!(f, "points[{point}]: coordinates must be finite")
            }
            GeometryError::RadiusOutOfRange {
                point,
                side,
                radius,
            } => write!(
                f,
                "points[{point}].r[{side}]: radius {radius} must be in 0..={}",
                crate::scene::MAX_RADIUS
            ),
            GeometryError::NonFiniteCap { end } => {
                write!(f, "caps.{end}: cap parameters must be finite")
            }
        }
    }
}

impl std::error::Error for GeometryError {}
