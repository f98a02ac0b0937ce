//! Fixtures shared by the unit tests.

use crate::scene::{Caps, Color, ColorMode, ControlPoint, OutlineMode, Stroke};

/// A control point at `(x, y)` with radii `r`, black on both sides, with no outer colours.
pub(crate) fn point(x: f64, y: f64, r: [f64; 2]) -> ControlPoint {
    ControlPoint {
        x,
        y,
        r,
        color: [Color::BLACK; 2],
        outer: [None; 2],
    }
}

/// The stroke `"s"` through `points` with `degree`: linear colours, exact outline, round caps,
/// no parent.
pub(crate) fn stroke(points: Vec<ControlPoint>, degree: usize) -> Stroke {
    Stroke {
        id: "s".into(),
        degree,
        color_mode: ColorMode::Linear,
        outline_mode: OutlineMode::Exact,
        caps: Caps::default(),
        points,
        parent: None,
        hidden: false,
        locked: false,
    }
}
