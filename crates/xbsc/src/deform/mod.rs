//! Deformation: squash and stretch with each stroke's area kept (paper §4, "Shape
//! Deformation"), with locked radii, fixed control points and markings that follow.
//!
//! A squash or stretch scales the skeleton's control points along an axis about a pivot
//! ([`squash`]); each stroke's area is then restored by changing its free radii, either exactly
//! ([`exact`], the default: one common factor on the free radii, to a relative error of 1e-9)
//! or by the paper's simulated annealing ([`anneal`]). The area kept is the painted region's by
//! default, or the paper's triangle sum ([`AreaKind`]). Markings (strokes with a `parent`) are
//! bound to their parent and follow it ([`markings`]); several strokes deform together about
//! one pivot ([`group`]).
//!
//! Everything maps a model to a new model: inputs are never changed, and on error nothing is.
//! No clocks and no threads, so it runs the same in WebAssembly; annealing is deterministic
//! for a seed on every platform.
//!
//! ```
//! use xbsc::deform::{deform_scene, DeformOptions, SceneConstraints, Selection, Squash};
//! # let text = r##"{"format":"xbsc","version":1,"canvas":{"width":200,"height":200,"background":"#ffffff"},
//! #   "strokes":[{"id":"s","points":[{"x":50,"y":40,"r":[10,10],"color":["#000000","#000000"]},
//! #   {"x":60,"y":80,"r":[12,12],"color":["#000000","#000000"]},{"x":50,"y":120,"r":[12,12],"color":["#000000","#000000"]},
//! #   {"x":60,"y":160,"r":[10,10],"color":["#000000","#000000"]}]}]}"##;
//! let scene = xbsc::Scene::from_json_str(text).unwrap();
//! let squashed = deform_scene(
//!     &scene,
//!     &Selection::All,
//!     &SceneConstraints::default(),
//!     &Squash::new(0.6),
//!     &DeformOptions::default(),
//! )
//! .unwrap();
//! assert!(squashed.reports[0].relative_error <= 1e-9);
//! ```

pub mod anneal;
pub mod area;
pub mod constraints;
pub mod error;
pub mod exact;
pub mod group;
pub mod markings;
pub mod restore;
pub mod rng;
pub mod squash;

pub use anneal::{restore_area_anneal_with, AnnealOptions, AnnealOutcome};
pub use area::{AreaKind, AreaMeasure};
pub use constraints::{RadiusRef, SceneConstraints, StrokeConstraints};
pub use error::{DeformError, Unreachable};
pub use exact::{
    restore_area_exact_with, restore_area_exact_with_rate, ExactOptions, ExactOutcome,
};
pub use group::{deform_scene, DeformPlan, Deformed, Selection};
pub use markings::{follow_parents, FrameUnit, MarkingBinding, PointBinding};
pub use restore::{restore_area, squash_stroke, DeformOptions, Method, StatValue, StrokeReport};
pub use squash::{
    control_point_centre, scale_along_axis, scale_control_points, squash_shape, Axis, Squash,
    SquashMode,
};

/// The point type of pivots (kurbo's), re-exported so callers need not depend on kurbo.
pub use kurbo::Point;
