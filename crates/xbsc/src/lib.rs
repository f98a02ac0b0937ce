//! eXpressive B-Spline Curves (XBSC): the geometry core.
//!
//! The data flows one way: a scene file is parsed and validated into a [`Scene`]; each
//! [`Stroke`] gives geometry (skeleton, envelopes, caps, outline, mesh, areas); the render crate
//! turns geometry into pictures. Deformation maps a scene to a scene.
//!
//! No I/O and no rendering here, so the crate builds for `wasm32-unknown-unknown`.

pub mod bspline;
pub mod cap;
pub mod closest;
pub mod deform;
pub mod envelope;
mod error;
pub mod geometry;
pub mod mesh;
pub mod outline;
pub mod region;
pub mod scene;
pub mod skeleton;
pub mod tessellation;

pub use scene::{
    Canvas, Cap, Caps, Color, ColorMode, ControlPoint, DiffusionExtent, OutlineMode, Scene, SceneError, SceneErrors, Stroke,
};

/// The 2D geometry types of the public API (`Point`, `Vec2`, `BezPath`).
pub use kurbo;

pub use bspline::{BSplineCurve, ClampedBasis};
pub use cap::{CapCurve, End};
pub use closest::{ClosestPoint, Feature};
pub use envelope::{CrossSection, Side, MAX_RADIUS_SLOPE};
pub use error::GeometryError;
pub use geometry::{mesh_area, painted_area, GeometryOptions, StrokeGeometry};
pub use mesh::{Mesh, MeshVertex};
pub use outline::{Outline, OutlinePart, OutlineVertex};
pub use region::Region;
pub use skeleton::{Rgba, Skeleton, SkeletonSample};
pub use tessellation::{Station, Tessellation};
