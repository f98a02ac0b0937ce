//! The exact area solver: one common factor on the free radii, found by safeguarded Newton
//! steps on the area's rate where the area gives one, else by inverse quadratic interpolation.
//!
//! With base radii `r_i` (the free ones) and the locked radii as they are, the area as a
//! function of a common factor `s`, `A(s)` = area with `r_i ← s r_i`, is continuous and
//! increasing: for round caps the painted region is the union of the stroke's disks, and every
//! disk grows with `s`; other caps and the mesh area behave alike in practice, and the method
//! below needs only a sign change, not monotonicity. So `A(s) = target` is solvable when
//! `A(0) <= target <= A(s_max)`, where `s_max` puts the largest free radius at
//! [`MAX_RADIUS`]; outside that range the error says which end fails.
//!
//! The painted area gives its rate `A'(s)` with each evaluation that takes the boolean union
//! ([`AreaMeasure::measure_with_rate`](super::AreaMeasure::measure_with_rate): the motion of
//! the samples as the radii grow, through the region's boundary), and each step is then the
//! Newton step of the latest evaluation in log-log form (`newton_step`). The measured area
//! is only piecewise smooth in `s`: the adaptive tessellation changes its samples every 1e-3
//! or so of the factor on a folded stroke, and the painted area jumps by up to 1e-3 of itself
//! there (the union of a fold's slivers depends on where they are). A rate is the slope of the
//! piece the evaluation lies in, right however the pieces before it jumped, where an
//! interpolation through several evaluations spans the jumps and wanders (its increments
//! vary ±30 % between neighbouring pieces). Without a rate (an area given as a plain
//! function), the step is the root of the inverse quadratic interpolation through the last
//! three evaluations (the step of Brent's method: R. P. Brent, "Algorithms for Minimization
//! without Derivatives", 1973, ch. 4). Either step is kept inside the bracket once the sign
//! has changed, with a bisection whenever a step fails to halve the best |A − target|, so it
//! takes at most about twice the steps of bisection. On the apple's strokes squashed to 0.6
//! this takes 5 area evaluations on each folded body half (each a boolean union) against 7 by
//! interpolation alone, and 3 on the stem (a small fold); the leaf and the highlight, whose
//! area is a cheap shoelace without a rate, take 6 and 4 by interpolation.
//!
//! The tolerance is met whenever the area is continuous in `s`. The measured area can jump
//! where the adaptive tessellation adds a sample (the painted-region union itself is smooth to
//! about 1e-14, see `region.rs`). When the target sits in such a step the bracket closes on it
//! and the solver keeps the closer side; the reported area and error are then the measured
//! ones. Every area reported is measured at the radii returned, on the tessellation the
//! renderer paints.

use super::constraints::RadiusRef;
use super::error::{DeformError, Unreachable};
use crate::scene::{Stroke, MAX_RADIUS};

/// Options of [`restore_area_exact_with`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ExactOptions {
    /// Stop when `|area − target| <= relative_tolerance · target`.
    pub relative_tolerance: f64,
    /// Give up refining after this many area evaluations and keep the best found.
    pub max_evaluations: usize,
}

impl ExactOptions {
    pub const DEFAULT: ExactOptions = ExactOptions {
        relative_tolerance: 1e-9,
        max_evaluations: 64,
    };
}

impl Default for ExactOptions {
    fn default() -> Self {
        ExactOptions::DEFAULT
    }
}

/// What the exact solver found.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ExactOutcome {
    /// The common factor applied to the free radii.
    pub scale: f64,
    /// The area at the final radii, px².
    pub area: f64,
    /// Area evaluations made, the first (at the radii as given) included.
    pub evaluations: usize,
}

/// Scales the radii in `free` by one common factor until `area(stroke)` meets `target` (px²) to
/// `options.relative_tolerance`. On error the stroke is left exactly as it was.
pub fn restore_area_exact_with(
    stroke: &mut Stroke,
    free: &[RadiusRef],
    target: f64,
    options: &ExactOptions,
    mut area: impl FnMut(&Stroke) -> f64,
) -> Result<ExactOutcome, DeformError> {
    restore_area_exact_with_rate(stroke, free, target, options, |stroke, _| {
        (area(stroke), None)
    })
}

/// As [`restore_area_exact_with`], for an area that also gives its rate: `area(stroke, moved)`
/// is the area of `stroke` and, where known, its first-order change toward `moved` (the same
/// stroke with the free radii a little larger: factor `s + δ` for `s`). The solver then takes
/// Newton steps in log-log form (below) on the rate of the latest evaluation, which stays
/// right where the measured area jumps between evaluations (a tessellation that changes its
/// samples), where interpolating through several evaluations does not.
pub fn restore_area_exact_with_rate(
    stroke: &mut Stroke,
    free: &[RadiusRef],
    target: f64,
    options: &ExactOptions,
    mut area: impl FnMut(&Stroke, &Stroke) -> (f64, Option<f64>),
) -> Result<ExactOutcome, DeformError> {
    check_target(target)?;
    let base: Vec<f64> = free
        .iter()
        .map(|radius| stroke.points[radius.point].r[radius.side.index()])
        .collect();
    let tolerance = options.relative_tolerance.max(0.0) * target;
    let evaluations = std::cell::Cell::new(0usize);
    // f(s) = A(s) − target with the free radii at s · base, and f'(s) where the area gives
    // its rate (over a step δ small against s, large against rounding).
    let mut excess = |stroke: &mut Stroke, scale: f64| {
        for (radius, &r) in free.iter().zip(&base) {
            stroke.points[radius.point].r[radius.side.index()] = r * scale;
        }
        evaluations.set(evaluations.get() + 1);
        let delta = 1e-7 * scale.max(1e-3);
        let mut moved = stroke.clone();
        for (radius, &r) in free.iter().zip(&base) {
            moved.points[radius.point].r[radius.side.index()] = r * (scale + delta);
        }
        let (value, rate) = area(stroke, &moved);
        (value - target, rate.map(|rate| rate / delta))
    };

    let (at_one, slope) = excess(stroke, 1.0);
    let done = |scale: f64, value: f64| {
        Ok(ExactOutcome {
            scale,
            area: value + target,
            evaluations: evaluations.get(),
        })
    };
    if at_one.abs() <= tolerance {
        return done(1.0, at_one);
    }
    let unreachable = |stroke: &mut Stroke, reason: Unreachable| {
        for (radius, &r) in free.iter().zip(&base) {
            stroke.points[radius.point].r[radius.side.index()] = r;
        }
        Err(DeformError::TargetUnreachable {
            stroke: stroke.id.clone(),
            target,
            reason,
        })
    };
    if free.is_empty() {
        return unreachable(stroke, Unreachable::EveryRadiusLocked);
    }
    let largest_base = base.iter().copied().fold(0.0, f64::max);
    if largest_base == 0.0 {
        return unreachable(stroke, Unreachable::FreeRadiiAllZero);
    }

    // A first guess: the area grows between linearly (a long thin stroke: A ≈ 2sRL) and
    // quadratically (a round blob: A ≈ πs²R²) in s, so s ≈ (target / A(1))^(2/3) is usually
    // within a few percent. From there, inverse quadratic interpolation through the last three
    // evaluations (a secant through the last two while there are only two), kept inside the
    // bracket once the sign has changed, and a bisection whenever a step fails to halve the
    // best |f|. Before the sign changes, a step that does not move toward the target steps on,
    // at least doubling the last step, until s reaches 0 (radii would have to go negative) or
    // the radius limit.
    let largest_scale = MAX_RADIUS / largest_base;
    let newton = |scale: f64, value: f64, slope: Option<f64>| match slope {
        Some(slope) => newton_step(scale, value, slope, target),
        None => f64::NAN,
    };
    let mut guess = newton(1.0, at_one, slope);
    if !guess.is_finite() {
        guess = (target / (at_one + target)).powf(2.0 / 3.0);
    }
    guess = if guess.is_nan() {
        1.0
    } else {
        guess.clamp(0.0, largest_scale)
    };
    // The largest scale known to fall short and the smallest known to exceed.
    let (mut low, mut high) = if at_one < 0.0 {
        (Some((1.0, at_one)), None)
    } else {
        (None, Some((1.0, at_one)))
    };
    let mut history = [(f64::NAN, f64::NAN), (f64::NAN, f64::NAN), (1.0, at_one)];
    let mut best = (1.0, at_one);
    let mut scale = guess;
    // Aim five times inside the tolerance: the steps converge superlinearly, so this rarely
    // costs an evaluation, and the result does not sit at the tolerance's edge, where it would
    // depend on the path the steps took (the skeleton-mode files in the tests were written by
    // the earlier solver and must be met to 1e-9 in the radii).
    let aim = 0.2 * tolerance;
    while evaluations.get() < options.max_evaluations.max(3) {
        let (value, slope) = excess(stroke, scale);
        if value.abs() <= aim {
            return done(scale, value);
        }
        let improved = value.abs() <= 0.5 * best.1.abs();
        if value.abs() < best.1.abs() {
            best = (scale, value);
        }
        if value < 0.0 {
            low = Some((scale, value));
        } else {
            high = Some((scale, value));
        }
        history = [history[1], history[2], (scale, value)];
        let previous = history[1].0;
        let step = newton(scale, value, slope);
        let interpolate = |history: &[(f64, f64); 3]| {
            if step.is_finite() {
                step
            } else {
                interpolate(history)
            }
        };
        scale = match (low, high) {
            (Some((low, _)), Some((high, _))) => {
                // The area's relative change over the bracket is about (s A'/A) times its
                // relative width, and s A'/A is between 1 and 2: once the bracket is a
                // thousandth of the tolerance wide, a continuous area would have met the
                // tolerance, so the area jumps across the target here (the tessellation
                // changing its sample count, or the painted region's boolean union rounding
                // its vertices): keep the closer end.
                if high - low <= (1e-3 * options.relative_tolerance).max(4.0 * f64::EPSILON) * high
                {
                    break;
                }
                let next = interpolate(&history);
                if improved && next > low && next < high {
                    next
                } else {
                    0.5 * (low + high)
                }
            }
            (_, None) => {
                if scale >= largest_scale {
                    return unreachable(
                        stroke,
                        Unreachable::NeedsRadiusAboveMaximum {
                            largest: value + target,
                        },
                    );
                }
                let next = interpolate(&history);
                let least = scale + (2.0 * (scale - previous).abs()).max(1e-6);
                (if next > scale { next } else { least }).min(largest_scale)
            }
            (None, Some(_)) => {
                if scale <= 0.0 {
                    return unreachable(
                        stroke,
                        Unreachable::NeedsNegativeRadii {
                            smallest: value + target,
                        },
                    );
                }
                let next = interpolate(&history);
                let least = scale - (2.0 * (scale - previous).abs()).max(1e-6);
                (if next < scale { next } else { least }).max(0.0)
            }
        };
    }
    let (scale, value) = best;
    for (radius, &r) in free.iter().zip(&base) {
        stroke.points[radius.point].r[radius.side.index()] = r * scale;
    }
    done(scale, value)
}

/// The Newton step from `(s, f(s), f'(s))` toward `A(s) = target` (`A = f + target`), taken in
/// log-log form where it can be: `A` is locally `A(s) (σ/s)^p` with the exponent
/// `p = s A'(s) / A(s)` (1 for a long thin stroke, 2 for a round blob), whose root
/// `s (target / A(s))^(1/p)` is exact for a power law and agrees with the plain Newton step
/// `s − f/f'` to first order. The plain step where the power law does not apply (an area or
/// target of 0, an exponent below 0.1); NaN where neither exists.
fn newton_step(scale: f64, value: f64, slope: f64, target: f64) -> f64 {
    let area = value + target;
    let exponent = scale * slope / area;
    let next = if area > 0.0 && target > 0.0 && exponent.is_finite() && exponent > 0.1 {
        scale * (target / area).powf(1.0 / exponent)
    } else {
        scale - value / slope
    };
    if next.is_finite() {
        next
    } else {
        f64::NAN
    }
}

/// The next scale from the last three evaluations `(s, f(s))`, oldest first: the root of the
/// inverse quadratic interpolation through them (the quadratic `s(f)` at `f = 0`) where their
/// values are distinct, else the secant through the last two; NaN when neither exists.
fn interpolate(history: &[(f64, f64); 3]) -> f64 {
    let [(a, fa), (b, fb), (c, fc)] = *history;
    if fa.is_finite() && fa != fb && fa != fc && fb != fc {
        let next = a * fb * fc / ((fa - fb) * (fa - fc))
            + b * fa * fc / ((fb - fa) * (fb - fc))
            + c * fa * fb / ((fc - fa) * (fc - fb));
        if next.is_finite() {
            return next;
        }
    }
    if fb != fc {
        c - fc * (c - b) / (fc - fb)
    } else {
        f64::NAN
    }
}

/// A target area must be a finite number >= 0.
pub(crate) fn check_target(target: f64) -> Result<(), DeformError> {
    if target.is_finite() && target >= 0.0 {
        Ok(())
    } else {
        Err(DeformError::InvalidParameter {
            name: "target area",
            value: target,
            expected: "a finite number of px² >= 0",
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::deform::constraints::StrokeConstraints;
    use crate::envelope::Side;
    use crate::test_support::point;

    fn stroke(radii: &[[f64; 2]]) -> Stroke {
        let points = radii
            .iter()
            .enumerate()
            .map(|(i, &r)| point(100.0 * i as f64, 0.0, r))
            .collect();
        crate::test_support::stroke(points, 1)
    }

    /// A closed-form stand-in for the painted area of a polyline stroke: each segment a
    /// trapezoid per side, plus round caps: Σ L (r_a + r_b)/2 over both sides, + π/2 (r1² + r2²)
    /// at each end averaged over the sides.
    fn model_area(stroke: &Stroke) -> f64 {
        let mut area = 0.0;
        for pair in stroke.points.windows(2) {
            let length = ((pair[1].x - pair[0].x).powi(2) + (pair[1].y - pair[0].y).powi(2)).sqrt();
            for side in 0..2 {
                area += length * 0.5 * (pair[0].r[side] + pair[1].r[side]);
            }
        }
        let ends = [stroke.points[0].r, stroke.points[stroke.points.len() - 1].r];
        for r in ends {
            area += std::f64::consts::FRAC_PI_4 * (r[0] * r[0] + r[1] * r[1]);
        }
        area
    }

    #[test]
    fn reaches_a_larger_target_to_the_tolerance_in_a_handful_of_steps() {
        let mut s = stroke(&[[10.0, 5.0], [12.0, 8.0], [3.0, 4.0]]);
        let target = 1.6 * model_area(&s);
        let free = StrokeConstraints::default().free_radii(&s);
        let outcome =
            restore_area_exact_with(&mut s, &free, target, &ExactOptions::DEFAULT, model_area)
                .unwrap();
        assert!((model_area(&s) - target).abs() <= 1e-9 * target);
        assert_eq!(outcome.area, model_area(&s));
        assert!(
            outcome.evaluations <= 12,
            "{} evaluations",
            outcome.evaluations
        );
    }

    #[test]
    fn reaches_a_smaller_target_and_keeps_locked_radii_bitwise() {
        let mut s = stroke(&[[10.0, 5.0], [12.0, 8.0], [3.0, 4.0]]);
        let constraints = StrokeConstraints::default()
            .with_locked_radius(1, Side::One)
            .with_locked_radius(2, Side::Two);
        let target = 0.7 * model_area(&s);
        let free = constraints.free_radii(&s);
        restore_area_exact_with(&mut s, &free, target, &ExactOptions::DEFAULT, model_area).unwrap();
        assert!((model_area(&s) - target).abs() <= 1e-9 * target);
        assert_eq!(s.points[1].r[0].to_bits(), 12.0f64.to_bits());
        assert_eq!(s.points[2].r[1].to_bits(), 4.0f64.to_bits());
        // The free radii moved by one common factor.
        let factor = s.points[0].r[0] / 10.0;
        assert!((s.points[0].r[1] / 5.0 - factor).abs() < 1e-12);
        assert!((s.points[2].r[0] / 3.0 - factor).abs() < 1e-12);
    }

    #[test]
    fn unreachable_targets_are_errors_and_leave_the_stroke_unchanged() {
        let original = stroke(&[[10.0, 5.0], [12.0, 8.0], [0.0, 0.0]]);
        let area = model_area(&original);
        let cases: Vec<(StrokeConstraints, f64, Unreachable)> = vec![
            (
                StrokeConstraints::default()
                    .with_locked_radius(0, Side::One)
                    .with_locked_radius(0, Side::Two)
                    .with_locked_radius(1, Side::One)
                    .with_locked_radius(1, Side::Two)
                    .with_locked_radius(2, Side::One)
                    .with_locked_radius(2, Side::Two),
                1.5 * area,
                Unreachable::EveryRadiusLocked,
            ),
            (
                StrokeConstraints::default()
                    .with_locked_radius(0, Side::One)
                    .with_locked_radius(0, Side::Two)
                    .with_locked_radius(1, Side::One)
                    .with_locked_radius(1, Side::Two),
                1.5 * area,
                Unreachable::FreeRadiiAllZero,
            ),
            (
                StrokeConstraints::default()
                    .with_locked_radius(0, Side::One)
                    .with_locked_radius(1, Side::One),
                0.1 * area,
                Unreachable::NeedsNegativeRadii { smallest: 0.0 },
            ),
            (
                StrokeConstraints::default(),
                1e30,
                Unreachable::NeedsRadiusAboveMaximum { largest: 0.0 },
            ),
        ];
        for (constraints, target, expected) in cases {
            let mut s = original.clone();
            let free = constraints.free_radii(&s);
            let error =
                restore_area_exact_with(&mut s, &free, target, &ExactOptions::DEFAULT, model_area)
                    .unwrap_err();
            match (&error, &expected) {
                (DeformError::TargetUnreachable { reason, .. }, expected) => {
                    assert_eq!(
                        std::mem::discriminant(reason),
                        std::mem::discriminant(expected),
                        "{error}"
                    );
                }
                _ => panic!("unexpected error {error}"),
            }
            assert_eq!(s, original, "stroke changed by a failed solve: {error}");
            assert!(error.to_string().contains("stroke \"s\""), "{error}");
        }
    }

    #[test]
    fn a_met_target_needs_no_change_even_when_everything_is_locked() {
        let mut s = stroke(&[[10.0, 5.0], [12.0, 8.0]]);
        let before = s.clone();
        let target = model_area(&s);
        let outcome =
            restore_area_exact_with(&mut s, &[], target, &ExactOptions::DEFAULT, model_area)
                .unwrap();
        assert_eq!(outcome.evaluations, 1);
        assert_eq!(s, before);
    }

    /// The model area and its change toward `moved` (a difference over the solver's step of
    /// 1e-7 of the factor: first order to within 1e-7 of itself).
    fn model_rate(stroke: &Stroke, moved: &Stroke) -> (f64, Option<f64>) {
        let area = model_area(stroke);
        (area, Some(model_area(moved) - area))
    }

    #[test]
    fn with_the_rate_it_meets_the_same_target_in_fewer_evaluations() {
        let start = stroke(&[[10.0, 5.0], [12.0, 8.0], [3.0, 4.0]]);
        let free = StrokeConstraints::default().free_radii(&start);
        for factor in [0.3, 0.7, 1.6, 4.0] {
            let target = factor * model_area(&start);
            let (mut plain, mut newton) = (start.clone(), start.clone());
            let options = &ExactOptions::DEFAULT;
            let without =
                restore_area_exact_with(&mut plain, &free, target, options, model_area).unwrap();
            let with =
                restore_area_exact_with_rate(&mut newton, &free, target, options, model_rate)
                    .unwrap();
            assert!((model_area(&newton) - target).abs() <= 1e-9 * target);
            assert_eq!(with.area, model_area(&newton));
            assert!((with.scale - without.scale).abs() <= 1e-9 * without.scale);
            assert!(
                with.evaluations <= without.evaluations && with.evaluations <= 5,
                "factor {factor}: {} evaluations with the rate, {} without",
                with.evaluations,
                without.evaluations
            );
        }
    }

    #[test]
    fn a_jump_in_the_area_ends_at_the_closer_side_without_looping() {
        let mut s = stroke(&[[10.0, 10.0], [10.0, 10.0]]);
        let free = StrokeConstraints::default().free_radii(&s);
        // Area jumps from 100 s to 100 s + 50 at s = 1.5; the target 170 sits in the gap.
        let jumpy = |stroke: &Stroke| {
            let s = stroke.points[0].r[0] / 10.0;
            100.0 * s + if s >= 1.5 { 50.0 } else { 0.0 }
        };
        let outcome =
            restore_area_exact_with(&mut s, &free, 170.0, &ExactOptions::DEFAULT, jumpy).unwrap();
        assert!((outcome.scale - 1.5).abs() < 1e-12);
        assert!(outcome.evaluations <= ExactOptions::DEFAULT.max_evaluations);
        assert!((outcome.area - 150.0).abs() < 1e-9 || (outcome.area - 200.0).abs() < 1e-9);
    }
}
