//! eXpressive B-Spline Curves (XBSC): the geometry core.
//!
//! The data flows one way: a scene file is parsed and validated into a [`Scene`]; each
//! [`Stroke`] gives geometry (skeleton, envelopes, caps, outline, mesh, areas); the render crate
//! turns geometry into pictures. Deformation maps a scene to a scene.
//!
//! No I/O and no rendering here, so the crate builds for `wasm32-unknown-unknown`.
//!
//! # Geometry of a stroke, stage by stage
//!
//! 1. [`Skeleton`] ([`skeleton`], [`bspline`]): the clamped uniform B-spline on `[0, 1]` through
//!    the control points, with radii and colours blended by the same basis.
//! 2. Envelopes ([`envelope`]): side 1 on the left of the walking direction on screen (y down),
//!    `N1 = (T.y, −T.x)`; the exact envelope of each side's disks or the plain normal offset.
//! 3. Caps ([`cap`]): each end's curve from side 1's envelope end to side 2's, going outward.
//! 4. [`Tessellation`] ([`tessellation`]): adaptive samples shared by the outline and the mesh,
//!    to a tolerance in pixels ([`GeometryOptions::DEFAULT`]: 0.1 px).
//! 5. [`Outline`] ([`outline`]): the closed polyline, interior on the walker's right on screen,
//!    every vertex with its part, parameter and inner/outer colours.
//! 6. [`Mesh`] ([`mesh`]): the paper's triangle strips and cap fans, vertices carrying
//!    `(t, across)` for [`Skeleton::color_at`]; [`Mesh::area`] is the paper's area.
//! 7. [`Region`] ([`region`]): the painted region, the union of the mesh triangles, with its area.
//!
//! [`StrokeGeometry`] holds all of it; [`painted_area`] and [`mesh_area`] are the fast calls for
//! the deformation loop, and [`Skeleton::closest_point`] ([`closest`]) binds markings.
//!
//! Freehand input: [`fit::fit_stroke`] fits pen, touch or mouse samples into a stroke.

pub mod animation;
pub mod bspline;
pub mod cap;
pub mod closest;
pub mod deform;
pub mod envelope;
pub mod fit;
pub mod geometry;
pub mod hit;
pub mod insert;
pub mod mesh;
pub mod outline;
pub mod region;
pub mod scene;
pub mod skeleton;
pub mod tessellation;
#[cfg(test)]
mod test_support;

pub use scene::{
    Canvas, Cap, Caps, Color, ColorMode, ControlPoint, DiffusionExtent, OutlineMode, Scene,
    SceneError, SceneErrors, Stroke, MAX_FILE_BYTES, MAX_JSON_VALUES, MAX_POINTS_PER_STROKE,
    MAX_STROKES,
};

/// The 2D geometry types of the public API (`Point`, `Vec2`, `BezPath`).
pub use kurbo;

pub use bspline::{BSplineCurve, ClampedBasis};
pub use cap::{CapCurve, CapFrame, End};
pub use closest::{closest_point, ClosestPoint, Feature, FeatureSamples};
pub use envelope::{CrossSection, Side, MAX_RADIUS_SLOPE};
pub use fit::{fit_stroke, Fit, FitError, FitOptions, FitStats, PressureMode, Sample};
pub use geometry::{
    mesh_area, painted_area, painted_area_and_rate, GeometryOptions, StrokeGeometry,
};
pub use hit::{HitIndex, SpliceError};
pub use insert::insert_point;
pub use mesh::{Mesh, MeshVertex};
pub use outline::{Outline, OutlinePart, OutlineVertex};
pub use region::Region;
pub use skeleton::{Rgba, Skeleton, SkeletonSample};
pub use tessellation::{Station, Tessellation};
