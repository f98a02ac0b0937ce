//! eXpressive B-Spline Curves (XBSC): the geometry core.
//!
//! The data flows one way: a scene file is parsed and validated into a [`Scene`]; each
//! [`Stroke`] gives geometry (skeleton, envelopes, caps, outline, mesh, areas); the render crate
//! turns geometry into pictures. Deformation maps a scene to a scene.
//!
//! No I/O and no rendering here, so the crate builds for `wasm32-unknown-unknown`.

pub mod scene;

pub use scene::{Canvas, Cap, Caps, Color, ColorMode, ControlPoint, OutlineMode, Scene, Stroke};
