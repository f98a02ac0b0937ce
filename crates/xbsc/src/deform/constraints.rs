//! What stays as it is while a stroke deforms: locked radii (each side of each control point
//! separately) and fixed control points.

use std::collections::BTreeMap;

use super::DeformError;
use crate::envelope::Side;
use crate::scene::{Scene, Stroke};

/// One radius of a stroke: `points[point].r[side.index()]`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct RadiusRef {
    pub point: usize,
    pub side: Side,
}

/// The constraints on one stroke. Empty by default: every radius may change, every control
/// point moves with the squash.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct StrokeConstraints {
    /// Radii the area solvers leave exactly as they are.
    pub locked_radii: Vec<RadiusRef>,
    /// Control points that the squash leaves exactly where they are.
    pub fixed_points: Vec<usize>,
}

impl StrokeConstraints {
    /// Locks the radius of `side` at control point `point`.
    pub fn with_locked_radius(mut self, point: usize, side: Side) -> StrokeConstraints {
        self.locked_radii.push(RadiusRef { point, side });
        self
    }

    /// Keeps control point `point` in place.
    pub fn with_fixed_point(mut self, point: usize) -> StrokeConstraints {
        self.fixed_points.push(point);
        self
    }

    /// Checks that every index exists in `stroke`.
    pub fn check(&self, stroke: &Stroke) -> Result<(), DeformError> {
        let count = stroke.points.len();
        for lock in &self.locked_radii {
            if lock.point >= count {
                return Err(DeformError::PointOutOfRange {
                    stroke: stroke.id.clone(),
                    index: lock.point,
                    count,
                });
            }
        }
        for &index in &self.fixed_points {
            if index >= count {
                return Err(DeformError::PointOutOfRange {
                    stroke: stroke.id.clone(),
                    index,
                    count,
                });
            }
        }
        Ok(())
    }

    /// The radii the solvers may change, in point order, side 1 before side 2. Assumes
    /// [`StrokeConstraints::check`] passed.
    pub fn free_radii(&self, stroke: &Stroke) -> Vec<RadiusRef> {
        let mut free = Vec::with_capacity(2 * stroke.points.len());
        for point in 0..stroke.points.len() {
            for side in Side::BOTH {
                let radius = RadiusRef { point, side };
                if !self.locked_radii.contains(&radius) {
                    free.push(radius);
                }
            }
        }
        free
    }

    /// `mask[i]` is true when control point `i` is fixed.
    pub fn fixed_mask(&self, stroke: &Stroke) -> Vec<bool> {
        let mut mask = vec![false; stroke.points.len()];
        for &index in &self.fixed_points {
            if let Some(fixed) = mask.get_mut(index) {
                *fixed = true;
            }
        }
        mask
    }

    pub fn is_empty(&self) -> bool {
        self.locked_radii.is_empty() && self.fixed_points.is_empty()
    }
}

/// Constraints for several strokes, by stroke id.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct SceneConstraints {
    pub strokes: BTreeMap<String, StrokeConstraints>,
}

impl SceneConstraints {
    /// Locks the radius of `side` at control point `point` of stroke `id`.
    pub fn lock_radius(&mut self, id: &str, point: usize, side: Side) {
        self.strokes
            .entry(id.to_owned())
            .or_default()
            .locked_radii
            .push(RadiusRef { point, side });
    }

    /// Keeps control point `point` of stroke `id` in place.
    pub fn fix_point(&mut self, id: &str, point: usize) {
        self.strokes
            .entry(id.to_owned())
            .or_default()
            .fixed_points
            .push(point);
    }

    /// The constraints of stroke `id` (empty when it has none).
    pub fn get(&self, id: &str) -> StrokeConstraints {
        self.strokes.get(id).cloned().unwrap_or_default()
    }

    /// Checks that every stroke named exists in `scene` and every index exists in its stroke.
    pub fn check(&self, scene: &Scene) -> Result<(), DeformError> {
        for (id, constraints) in &self.strokes {
            let stroke = scene
                .stroke(id)
                .ok_or_else(|| DeformError::UnknownStroke { id: id.clone() })?;
            constraints.check(stroke)?;
        }
        Ok(())
    }
}
