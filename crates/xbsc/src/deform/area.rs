//! Which area a deformation keeps, and how it is measured.

use crate::scene::Stroke;

/// The area a deformation keeps.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum AreaKind {
    /// The area of the painted region, everything the stroke covers counted once, caps
    /// included: what the viewer sees ([`crate::painted_area`]).
    #[default]
    Painted,
    /// The paper's measure: the sum of the triangle areas of the stroke's mesh, caps included
    /// ([`crate::mesh_area`]). Counts twice what an envelope folding over itself covers twice.
    Mesh,
}

/// An area and the flattening tolerance it is measured with.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AreaMeasure {
    pub kind: AreaKind,
    /// The geometry tolerance in pixels (see [`crate::GeometryOptions`]); finite and > 0.
    pub tolerance: f64,
}

impl AreaMeasure {
    pub const DEFAULT: AreaMeasure = AreaMeasure {
        kind: AreaKind::Painted,
        tolerance: crate::GeometryOptions::DEFAULT.tolerance,
    };

    pub fn new(kind: AreaKind) -> AreaMeasure {
        AreaMeasure {
            kind,
            ..AreaMeasure::DEFAULT
        }
    }

    pub fn with_tolerance(mut self, tolerance: f64) -> AreaMeasure {
        self.tolerance = tolerance;
        self
    }

    /// The area of `stroke`, px².
    pub fn measure(&self, stroke: &Stroke) -> f64 {
        match self.kind {
            AreaKind::Painted => crate::painted_area(stroke, self.tolerance),
            AreaKind::Mesh => crate::mesh_area(stroke, self.tolerance),
        }
    }

    /// The area of `stroke`, px², and its first-order change toward `moved` (the same stroke
    /// with other radii) where it is worth its cost: the painted area where it takes the
    /// boolean union and both are sampled at the same parameters
    /// ([`crate::painted_area_and_rate`]). The mesh area and the painted area's fast path are
    /// cheap sums that the solver interpolates instead.
    pub fn measure_with_rate(&self, stroke: &Stroke, moved: &Stroke) -> (f64, Option<f64>) {
        match self.kind {
            AreaKind::Painted => crate::painted_area_and_rate(stroke, moved, self.tolerance),
            AreaKind::Mesh => (self.measure(stroke), None),
        }
    }

    pub fn check(&self) -> Result<(), super::DeformError> {
        if self.tolerance.is_finite() && self.tolerance > 0.0 {
            Ok(())
        } else {
            Err(super::DeformError::InvalidParameter {
                name: "area tolerance",
                value: self.tolerance,
                expected: "a finite number of pixels > 0",
            })
        }
    }
}

impl Default for AreaMeasure {
    fn default() -> Self {
        AreaMeasure::DEFAULT
    }
}
