//! Keyframed animation (format version 2): keys on a timeline that edit the rest shape
//! (property tracks: a control point's position, radii and colours, a pointed cap's length) and
//! squash and stretch it with the area kept (deformation tracks), evaluated as a pure function
//! of the scene and the time.
//!
//! The paper names this as its future work: "keyframing the deformation to produce coherent
//! and smooth deformation animation". Concerns, one module each:
//!
//! - [`model`]: what an `animation` holds ([`Animation`], [`Track`], [`Key`]);
//! - [`easing`]: the shape of a segment between keys (linear, hold, CSS's named curves and
//!   `cubic-bezier`);
//! - [`interpolate`]: a track's value at a time, colours in linear light;
//! - [`timing`]: which frames a sequence has;
//! - [`evaluate`]: the scene at a time ([`scene_at`]), coherent annealing included;
//! - reading, validating and writing, as part of the scene file (`docs/FORMAT.md`).

pub mod easing;
pub mod evaluate;
pub mod interpolate;
pub mod model;
pub(crate) mod read;
pub mod timing;
pub(crate) mod validate;
pub(crate) mod write;

pub use easing::{Easing, MAX_BEZIER_Y};
pub use evaluate::{frame_seed, rest_scene, scene_at, AnimationError, Frame};
pub use interpolate::{sample, Interpolate};
pub use model::{
    Animation, CapEnd, DeformTrack, Key, PointField, PointFix, Property, PropertyKeys,
    PropertyTrack, RadiusLock, Track,
};
pub use timing::{whole_frames, Timeline};
pub use validate::MAX_FACTOR;

/// The highest frame rate, frames per second.
pub const MAX_FPS: f64 = 240.0;
/// The longest animation, seconds (an hour).
pub const MAX_DURATION: f64 = 3600.0;
/// The most tracks an animation may have.
pub const MAX_TRACKS: usize = 10_000;
/// The most keys a track may have.
pub const MAX_KEYS_PER_TRACK: usize = 10_000;
/// An annealing track's seed is below this, 2^53: every whole number below it is exact in a
/// JSON number, so the file keeps the seed it was given.
pub const SEED_LIMIT: u64 = 1 << 53;
