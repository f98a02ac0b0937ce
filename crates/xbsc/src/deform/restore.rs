//! Restoring one stroke's area by the chosen method, and squashing one stroke.

use super::anneal::{restore_area_anneal_with, AnnealOptions, AnnealOutcome};
use super::area::AreaMeasure;
use super::constraints::StrokeConstraints;
use super::exact::{restore_area_exact_with_rate, ExactOptions};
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

/// One value of a [`StrokeReport::stats`] field.
#[derive(Clone, Debug, PartialEq)]
pub enum StatValue {
    Text(String),
    Number(f64),
    Count(usize),
}

impl StrokeReport {
    /// The report as the named fields of `xbsc deform --stats` (and of the Python package's
    /// deformation statistics), less the time, which only the caller can measure: `stroke`,
    /// `area_before`, `area_after`, `relative_error`, `iterations`, and `accepted` (moves
    /// accepted) for annealing.
    pub fn stats(&self) -> Vec<(&'static str, StatValue)> {
        let mut fields = vec![
            ("stroke", StatValue::Text(self.stroke.clone())),
            ("area_before", StatValue::Number(self.area_before)),
            ("area_after", StatValue::Number(self.area_after)),
            ("relative_error", StatValue::Number(self.relative_error)),
            ("iterations", StatValue::Count(self.iterations)),
        ];
        if let Some(anneal) = &self.anneal {
            fields.push(("accepted", StatValue::Count(anneal.accepted)));
        }
        fields
    }

    /// For the exact method, what to warn of when the area was restored only to a relative
    /// error above `tolerance`: not an error (the stroke is as close as the measured area
    /// allows), but never silent. `None` otherwise, and for annealing.
    pub fn shortfall(&self, tolerance: f64) -> Option<String> {
        (self.anneal.is_none() && self.relative_error > tolerance).then(|| {
            format!(
                "stroke \"{}\": the area was restored only to a relative error of {:.1e} (the exact method aims at {tolerance:.0e}): the measured area jumps across the target, where the outline's sampling or an envelope's fallback changes",
                crate::scene::echo(&self.stroke), self.relative_error
            )
        })
    }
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
            let area = |s: &Stroke, moved: &Stroke| options.area.measure_with_rate(s, moved);
            let outcome = restore_area_exact_with_rate(stroke, &free, target, exact, area)?;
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

#[cfg(test)]
mod tests {
    use super::*;

    fn report(relative_error: f64, anneal: Option<AnnealOutcome>) -> StrokeReport {
        StrokeReport {
            stroke: "vase".into(),
            area_before: 100.0,
            area_after: 100.0 * (1.0 + relative_error),
            relative_error,
            iterations: 7,
            anneal,
        }
    }

    #[test]
    fn stats_name_every_field_and_accepted_moves_only_for_annealing() {
        let exact = report(1e-12, None);
        let names: Vec<&str> = exact.stats().iter().map(|(name, _)| *name).collect();
        assert_eq!(
            names,
            [
                "stroke",
                "area_before",
                "area_after",
                "relative_error",
                "iterations"
            ]
        );
        assert_eq!(exact.stats()[4].1, StatValue::Count(7));
        let annealed = report(
            1e-3,
            Some(AnnealOutcome {
                area: 100.1,
                trace: vec![],
                accepted: 3,
                best_iteration: None,
            }),
        );
        assert_eq!(
            annealed.stats().last(),
            Some(&("accepted", StatValue::Count(3)))
        );
    }

    #[test]
    fn only_an_exact_solve_outside_its_tolerance_warns() {
        assert_eq!(report(1e-10, None).shortfall(1e-9), None);
        let warning = report(2e-6, None).shortfall(1e-9).unwrap();
        assert!(
            warning.starts_with("stroke \"vase\": the area was restored only to a relative error of 2.0e-6 (the exact method aims at 1e-9)"),
            "{warning}"
        );
        let annealed = AnnealOutcome {
            area: 0.0,
            trace: vec![],
            accepted: 0,
            best_iteration: None,
        };
        assert_eq!(report(0.5, Some(annealed)).shortfall(1e-9), None);
    }
}
