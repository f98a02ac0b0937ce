//! Restoring one stroke's area by the chosen method, and squashing one stroke.

use super::anneal::{restore_area_anneal_with, AnnealOptions, AnnealOutcome};
use super::area::AreaMeasure;
use super::constraints::StrokeConstraints;
use super::exact::{restore_area_exact_with, ExactOptions};
use super::squash::{control_point_centre, squash_shape, Squash};
use super::DeformError;
use crate::scene::Stroke;

/// How the area is restored after the skeleton moved.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Method {
    /// One common factor on the free radii, solved to a relative tolerance (the default).
    Exact(ExactOptions),
    /// The paper's simulated annealing.
    Anneal(AnnealOptions),
}

impl Default for Method {
    fn default() -> Self {
        Method::Exact(ExactOptions::DEFAULT)
    }
}

/// How a deformation restores areas: the method and the area it keeps.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct DeformOptions {
    pub method: Method,
    pub area: AreaMeasure,
}

impl DeformOptions {
    pub fn check(&self) -> Result<(), DeformError> {
        self.area.check()?;
        match &self.method {
            Method::Exact(options) => {
                if options.relative_tolerance.is_finite() && options.relative_tolerance >= 0.0 {
                    Ok(())
                } else {
                    Err(DeformError::InvalidParameter {
                        name: "relative tolerance",
                        value: options.relative_tolerance,
                        expected: "a finite number >= 0",
                    })
                }
            }
            Method::Anneal(options) => options.check(),
        }
    }
}

/// What restoring one stroke's area did.
#[derive(Clone, Debug, PartialEq)]
pub struct StrokeReport {
    pub stroke: String,
    /// The area to keep (before the deformation), px².
    pub area_before: f64,
    /// The area after, px².
    pub area_after: f64,
    /// `|area_after − area_before| / area_before` (0 when both are 0).
    pub relative_error: f64,
    /// Area evaluations of the exact solver, or annealing iterations.
    pub iterations: usize,
    /// The annealing run's trace and counts, for [`Method::Anneal`].
    pub anneal: Option<AnnealOutcome>,
}

/// Changes the radii of `stroke` that `constraints` leave free until its area (by
/// `options.area`) is `target` px². On error the stroke is left exactly as it was.
pub fn restore_area(
    stroke: &mut Stroke,
    target: f64,
    constraints: &StrokeConstraints,
    options: &DeformOptions,
) -> Result<StrokeReport, DeformError> {
    options.check()?;
    constraints.check(stroke)?;
    let free = constraints.free_radii(stroke);
    let area = |s: &Stroke| options.area.measure(s);
    let (area_after, iterations, anneal) = match &options.method {
        Method::Exact(exact) => {
            let outcome = restore_area_exact_with(stroke, &free, target, exact, area)?;
            (outcome.area, outcome.evaluations, None)
        }
        Method::Anneal(settings) => {
            let outcome = restore_area_anneal_with(stroke, &free, target, settings, area)?;
            (outcome.area, outcome.trace.len(), Some(outcome))
        }
    };
    let relative_error = if target > 0.0 {
        (area_after - target).abs() / target
    } else {
        area_after.abs()
    };
    Ok(StrokeReport {
        stroke: stroke.id.clone(),
        area_before: target,
        area_after,
        relative_error,
        iterations,
        anneal,
    })
}

/// Squashes or stretches one stroke on its own: its shape is squashed as the mode says
/// ([`super::SquashMode`]; fixed points stay) about the pivot (by default the centre of its
/// control points' bounding box), then its area is restored. Markings are a scene matter: see [`super::deform_scene`].
pub fn squash_stroke(
    stroke: &Stroke,
    squash: &Squash,
    constraints: &StrokeConstraints,
    options: &DeformOptions,
) -> Result<(Stroke, StrokeReport), DeformError> {
    let direction = squash.check()?;
    options.check()?;
    constraints.check(stroke)?;
    let pivot = match squash.pivot {
        Some(pivot) => pivot,
        None => control_point_centre([stroke]).ok_or(DeformError::EmptySelection)?,
    };
    let target = options.area.measure(stroke);
    let mut deformed = stroke.clone();
    squash_shape(&mut deformed, pivot, direction, squash, constraints)?;
    let report = restore_area(&mut deformed, target, constraints, options)?;
    Ok((deformed, report))
}
