//! What can go wrong when deforming: a request that names something that is not there, a
//! parameter out of range, or an area that the allowed changes cannot reach.

use std::fmt;

use crate::scene::echo;

/// Why a stroke's area cannot be brought back to its target.
#[derive(Clone, Debug, PartialEq)]
pub enum Unreachable {
    /// Every radius of the stroke is locked, and the area differs from the target.
    EveryRadiusLocked,
    /// The radii that may change are all zero, so scaling them changes nothing.
    FreeRadiiAllZero,
    /// Even with every free radius at zero the area is above the target: reaching it would need
    /// negative radii. `smallest` is that zero-radius area, in px².
    NeedsNegativeRadii { smallest: f64 },
    /// The target needs a radius above [`crate::scene::MAX_RADIUS`]. `largest` is the area at
    /// the largest allowed radii, in px².
    NeedsRadiusAboveMaximum { largest: f64 },
}

/// An error from [`crate::deform`]: it names the stroke, control point or parameter at fault.
/// On any error the input is left unchanged.
#[derive(Clone, Debug, PartialEq)]
pub enum DeformError {
    /// A stroke id that is not in the scene.
    UnknownStroke { id: String },
    /// A control point index past the end of a stroke.
    PointOutOfRange {
        stroke: String,
        index: usize,
        count: usize,
    },
    /// A lock or a fixed point on a stroke that this deformation does not solve for (not
    /// selected, or a marking that follows its parent).
    ConstraintOnUnsolvedStroke { stroke: String },
    /// Nothing to deform.
    EmptySelection,
    /// A numeric parameter outside its range; `expected` says what is allowed.
    InvalidParameter {
        name: &'static str,
        value: f64,
        expected: &'static str,
    },
    /// The scene itself is not valid (for example a `parent` that is not there), so the
    /// deformation cannot start.
    InvalidScene { message: String },
    /// A deformed control point would leave the coordinate range of the format.
    CoordinateOutOfRange {
        stroke: String,
        index: usize,
        value: f64,
    },
    /// The classic squash would divide a radius of a control point beyond the format's
    /// maximum (the shape stretches across the axis, and the radii with it). `side` is 1 or 2.
    RadiusOutOfRange {
        stroke: String,
        index: usize,
        side: usize,
        value: f64,
    },
    /// The target area cannot be met under the constraints.
    TargetUnreachable {
        stroke: String,
        target: f64,
        reason: Unreachable,
    },
}

impl fmt::Display for DeformError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            DeformError::UnknownStroke { id } => write!(f, "no stroke with id \"{}\"", echo(id)),
            DeformError::PointOutOfRange { stroke, index, count } => write!(
                f,
                "stroke \"{}\": control point {index} does not exist (it has {count}, numbered from 0)",
                echo(stroke)
            ),
            DeformError::ConstraintOnUnsolvedStroke { stroke } => write!(
                f,
                "stroke \"{}\" has a lock or a fixed point but is not being deformed \
                 (not selected, or a marking that follows its parent)",
                echo(stroke)
            ),
            DeformError::EmptySelection => f.write_str("no stroke to deform"),
            DeformError::InvalidParameter { name, value, expected } => {
                write!(f, "{name} must be {expected}, got {value}")
            }
            DeformError::InvalidScene { message } => write!(f, "invalid scene: {message}"),
            DeformError::CoordinateOutOfRange { stroke, index, value } => write!(
                f,
                "stroke \"{}\", control point {index}: the deformation would move it to \
                 coordinate {value}, beyond the format's limit of {}",
                echo(stroke),
                crate::scene::MAX_COORDINATE
            ),
            DeformError::RadiusOutOfRange { stroke, index, side, value } => write!(
                f,
                "stroke \"{}\", control point {index}: the classic squash would make its radius \
                 on side {side} {value} px, beyond the format's limit of {} (a squash this strong \
                 stretches the shape as much across the axis)",
                echo(stroke),
                crate::scene::MAX_RADIUS
            ),
            DeformError::TargetUnreachable { stroke, target, reason } => {
                write!(
                    f,
                    "stroke \"{}\": cannot restore the area {target} px²: ",
                    echo(stroke)
                )?;
                match reason {
                    Unreachable::EveryRadiusLocked => f.write_str("every radius is locked"),
                    Unreachable::FreeRadiiAllZero => {
                        f.write_str("every radius that may change is zero, so scaling them cannot change the area")
                    }
                    Unreachable::NeedsNegativeRadii { smallest } => write!(
                        f,
                        "even with every free radius at zero the area is {smallest} px², \
                         so the target would need negative radii"
                    ),
                    Unreachable::NeedsRadiusAboveMaximum { largest } => write!(
                        f,
                        "the radii would have to exceed the maximum of {} px (area there: {largest} px²)",
                        crate::scene::MAX_RADIUS
                    ),
                }
            }
        }
    }
}

impl std::error::Error for DeformError {}
