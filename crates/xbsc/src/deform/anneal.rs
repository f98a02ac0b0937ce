//! The paper's simulated annealing of the radii (Kirkpatrick, Gelatt and Vecchi, "Optimization
//! by simulated annealing", Science 220 (1983) 671–680, doi:10.1126/science.220.4598.671).
//!
//! The state is the free radii; its energy is the relative area error `E = |A − A*| / A*`.
//! Each iteration draws a fair sign (the paper's "added or deducted") and, for every free
//! radius, its own `u_i` uniform in `[0, 1)` (the paper's random value times the user's rate),
//! and moves `r_i ← r_i (1 ± u_i δ)`; it recomputes the area and accepts the move when it does
//! not raise the energy, or otherwise with the Metropolis probability
//! `exp(−(E_new − E_old) / T_k)`; a rejected move reverts the radii.
//!
//! Choices the paper leaves open, and why:
//! * One sign for all radii per iteration: with a sign per radius the changes mostly cancel,
//!   the area creeps toward the target (hundreds of iterations for a squash to 0.6) and the
//!   radii random-walk apart, leaving a lumpy stroke. With one sign every move is a clear step
//!   up or down in area, and the independent `u_i` still vary the shape.
//! * Relative steps (`r_i · u_i δ`, not `u_i δ` pixels): `rate` means the same on a stroke of
//!   any size, radii never go negative (`δ < 1`), and a radius at zero stays zero, so pointed
//!   tips stay pointed. With every free radius at zero nothing can move: an error.
//! * Step control after Corana, Marchesi, Martini and Ridella, "Minimizing multimodal functions
//!   of continuous variables with the simulated annealing algorithm", ACM TOMS 13 (1987)
//!   262–280, doi:10.1145/29380.29864: `δ` starts at `rate` and, every 10 iterations, halves
//!   when fewer than 3 moves were accepted and doubles (up to `rate`) when more than 4 were.
//!   Near the target big steps overshoot and are rejected, so `δ` shrinks with the error and
//!   the error keeps falling geometrically instead of stalling at the step size.
//! * Temperature schedule: geometric cooling, `T_k = T_0 · (T_end / T_0)^(k / (N − 1))` for
//!   iteration `k` of `N`, with `T_0 = E_0 / 10` and `T_end = T_0 · 10⁻⁶`, `E_0` the error at
//!   the start. Scaling by `E_0` makes the schedule independent of the stroke's size and of
//!   how hard it was squashed; at the start a move that worsens the error by a tenth of the
//!   initial error passes with probability 1/e, letting the radii wander among the shapes of
//!   nearly the right area (the paper's "constant area but not the same shape"); at the end
//!   only moves worse by about `10⁻⁷ E_0` pass, so the last iterations descend.
//! * The best state seen is the result.
//!
//! A seed gives the same result on every platform: the generator is SplitMix64 and the
//! exponential is [`super::rng::exp_neg`], both basic IEEE arithmetic.

use super::constraints::RadiusRef;
use super::error::{DeformError, Unreachable};
use super::rng::{exp_neg, SplitMix64};
use crate::scene::{Stroke, MAX_RADIUS};

/// Iterations between step-size adjustments, and the accepted-move counts (of that many)
/// below which the step halves and above which it doubles (see the module docs).
const STEP_WINDOW: usize = 10;
const STEP_SHRINK_BELOW: usize = 3;
const STEP_GROW_ABOVE: usize = 4;

/// The most iterations a run may ask for (the trace keeps one number per iteration).
pub const MAX_ITERATIONS: usize = 1_000_000;

/// The user's settings for [`restore_area_anneal_with`] (paper §4: number of iterations, rate
/// of change of the radii, and which radii stay unchanged, the latter given as constraints).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AnnealOptions {
    /// Iterations, each one area evaluation; `1..=MAX_ITERATIONS`.
    pub iterations: usize,
    /// The largest relative change of a radius in one iteration (0.05: up to 5 %);
    /// `0 < rate < 1`.
    pub rate: f64,
    /// The seed of the random sequence: the same seed gives the same result.
    pub seed: u64,
}

impl AnnealOptions {
    pub const DEFAULT: AnnealOptions = AnnealOptions {
        iterations: 1000,
        rate: 0.05,
        seed: 1,
    };

    pub fn with_iterations(mut self, iterations: usize) -> AnnealOptions {
        self.iterations = iterations;
        self
    }

    pub fn with_rate(mut self, rate: f64) -> AnnealOptions {
        self.rate = rate;
        self
    }

    pub fn with_seed(mut self, seed: u64) -> AnnealOptions {
        self.seed = seed;
        self
    }

    pub fn check(&self) -> Result<(), DeformError> {
        if !(1..=MAX_ITERATIONS).contains(&self.iterations) {
            return Err(DeformError::InvalidParameter {
                name: "iterations",
                value: self.iterations as f64,
                expected: "from 1 to 1000000",
            });
        }
        if !(self.rate > 0.0 && self.rate < 1.0) {
            return Err(DeformError::InvalidParameter {
                name: "rate",
                value: self.rate,
                expected: "a fraction with 0 < rate < 1",
            });
        }
        Ok(())
    }
}

impl Default for AnnealOptions {
    fn default() -> Self {
        AnnealOptions::DEFAULT
    }
}

/// What an annealing run did.
#[derive(Clone, Debug, PartialEq)]
pub struct AnnealOutcome {
    /// The area at the final (best) radii, px².
    pub area: f64,
    /// The relative area error of the current state after each iteration.
    pub trace: Vec<f64>,
    /// Moves accepted.
    pub accepted: usize,
    /// The iteration (from 0) that found the final radii; `None` when the start was best.
    pub best_iteration: Option<usize>,
}

/// Anneals the radii in `free` toward `area(stroke) == target` (px²). On error the stroke is
/// left exactly as it was.
pub fn restore_area_anneal_with(
    stroke: &mut Stroke,
    free: &[RadiusRef],
    target: f64,
    options: &AnnealOptions,
    mut area: impl FnMut(&Stroke) -> f64,
) -> Result<AnnealOutcome, DeformError> {
    options.check()?;
    super::exact::check_target(target)?;
    let relative_error = |value: f64| {
        if target > 0.0 {
            (value - target).abs() / target
        } else {
            value.abs()
        }
    };
    let start_area = area(stroke);
    let start_error = relative_error(start_area);
    if start_error == 0.0 {
        return Ok(AnnealOutcome {
            area: start_area,
            trace: Vec::new(),
            accepted: 0,
            best_iteration: None,
        });
    }
    if free.is_empty() {
        return Err(DeformError::TargetUnreachable {
            stroke: stroke.id.clone(),
            target,
            reason: Unreachable::EveryRadiusLocked,
        });
    }
    let mut current: Vec<f64> = free
        .iter()
        .map(|radius| stroke.points[radius.point].r[radius.side.index()])
        .collect();
    if current.iter().all(|&r| r == 0.0) {
        return Err(DeformError::TargetUnreachable {
            stroke: stroke.id.clone(),
            target,
            reason: Unreachable::FreeRadiiAllZero,
        });
    }

    let mut rng = SplitMix64::new(options.seed);
    // T_{k+1} = T_k · cooling, cooling = 10^(-6/(N-1)) = e^(-6 ln 10/(N-1)).
    let cooling = if options.iterations > 1 {
        exp_neg(6.0 * std::f64::consts::LN_10 / (options.iterations - 1) as f64)
    } else {
        1.0
    };
    let mut temperature = start_error / 10.0;
    let mut step = options.rate;
    let mut accepted_in_window = 0;
    let mut current_error = start_error;
    let mut best = current.clone();
    let mut best_error = start_error;
    let mut best_area = start_area;
    let mut best_iteration = None;
    let mut accepted = 0;
    let mut trace = Vec::with_capacity(options.iterations);
    let mut candidate = current.clone();
    for iteration in 0..options.iterations {
        let grow = rng.next_bool();
        for (value, &r) in candidate.iter_mut().zip(&current) {
            let change = rng.next_f64() * step;
            let moved = if grow {
                r * (1.0 + change)
            } else {
                r * (1.0 - change)
            };
            *value = moved.min(MAX_RADIUS);
        }
        write_radii(stroke, free, &candidate);
        let candidate_area = area(stroke);
        let candidate_error = relative_error(candidate_area);
        let rise = candidate_error - current_error;
        // A NaN area (never expected from the core) is rejected outright.
        let accept = !rise.is_nan()
            && (rise <= 0.0 || (temperature > 0.0 && rng.next_f64() < exp_neg(rise / temperature)));
        if accept {
            std::mem::swap(&mut current, &mut candidate);
            current_error = candidate_error;
            accepted += 1;
            accepted_in_window += 1;
            if current_error < best_error {
                best_error = current_error;
                best_area = candidate_area;
                best.copy_from_slice(&current);
                best_iteration = Some(iteration);
            }
        }
        trace.push(current_error);
        temperature *= cooling;
        if (iteration + 1) % STEP_WINDOW == 0 {
            if accepted_in_window < STEP_SHRINK_BELOW {
                step *= 0.5;
            } else if accepted_in_window > STEP_GROW_ABOVE {
                step = (2.0 * step).min(options.rate);
            }
            accepted_in_window = 0;
        }
    }
    write_radii(stroke, free, &best);
    Ok(AnnealOutcome {
        area: best_area,
        trace,
        accepted,
        best_iteration,
    })
}

fn write_radii(stroke: &mut Stroke, free: &[RadiusRef], values: &[f64]) {
    for (radius, &value) in free.iter().zip(values) {
        stroke.points[radius.point].r[radius.side.index()] = value;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::deform::constraints::StrokeConstraints;
    use crate::envelope::Side;
    use crate::test_support::point;

    fn stroke() -> Stroke {
        let radii = [[30.0, 20.0], [40.0, 35.0], [25.0, 30.0], [10.0, 12.0]];
        let points = radii
            .iter()
            .enumerate()
            .map(|(i, &r)| point(0.0, 80.0 * i as f64, r))
            .collect();
        crate::test_support::stroke(points, 1)
    }

    /// Trapezoids per side along a polyline, no caps: linear in the radii.
    fn model_area(stroke: &Stroke) -> f64 {
        stroke
            .points
            .windows(2)
            .map(|pair| {
                let length =
                    ((pair[1].x - pair[0].x).powi(2) + (pair[1].y - pair[0].y).powi(2)).sqrt();
                length * 0.5 * (pair[0].r[0] + pair[1].r[0] + pair[0].r[1] + pair[1].r[1])
            })
            .sum()
    }

    fn run(iterations: usize, seed: u64) -> (Stroke, AnnealOutcome, f64) {
        let mut s = stroke();
        let target = 1.4 * model_area(&s);
        let free = StrokeConstraints::default()
            .with_locked_radius(1, Side::Two)
            .free_radii(&s);
        let options = AnnealOptions::DEFAULT
            .with_iterations(iterations)
            .with_seed(seed);
        let outcome =
            restore_area_anneal_with(&mut s, &free, target, &options, model_area).unwrap();
        (s, outcome, target)
    }

    #[test]
    fn approaches_the_target_and_keeps_the_trace() {
        let (s, outcome, target) = run(1000, 3);
        assert_eq!(outcome.trace.len(), 1000);
        assert_eq!(outcome.area, model_area(&s));
        assert!(
            (outcome.area - target).abs() / target < 0.005,
            "{}",
            outcome.area / target - 1.0
        );
        assert_eq!(s.points[1].r[1].to_bits(), 35.0f64.to_bits());
        assert!(s.points.iter().all(|p| p.r[0] >= 0.0 && p.r[1] >= 0.0));
    }

    #[test]
    fn the_same_seed_gives_the_same_radii_and_another_seed_does_not() {
        let (a, trace_a, _) = run(300, 42);
        let (b, trace_b, _) = run(300, 42);
        let (c, _, _) = run(300, 43);
        assert_eq!(a, b);
        assert_eq!(trace_a, trace_b);
        assert_ne!(a, c);
    }

    #[test]
    fn more_iterations_end_closer() {
        let error = |iterations| {
            let (_, outcome, target) = run(iterations, 9);
            (outcome.area - target).abs() / target
        };
        let (e100, e1000, e10000) = (error(100), error(1000), error(10000));
        assert!(e1000 < e100 && e10000 < e1000, "{e100} {e1000} {e10000}");
    }

    #[test]
    fn zero_radii_stay_zero_and_nan_areas_are_never_accepted() {
        let mut s = stroke();
        s.points[3].r = [0.0, 0.0];
        let free = StrokeConstraints::default().free_radii(&s);
        let target = 1.3 * model_area(&s);
        // An area function that fails (NaN) on every other call.
        let mut calls = 0;
        let flaky = |stroke: &Stroke| {
            calls += 1;
            if calls % 2 == 0 {
                f64::NAN
            } else {
                model_area(stroke)
            }
        };
        let outcome =
            restore_area_anneal_with(&mut s, &free, target, &AnnealOptions::DEFAULT, flaky)
                .unwrap();
        assert!(outcome.trace.iter().all(|e| e.is_finite()));
        assert!(outcome.area.is_finite());
        assert_eq!(s.points[3].r, [0.0, 0.0]);
        let mut zero = stroke();
        for point in &mut zero.points {
            point.r = [0.0, 0.0];
        }
        let error =
            restore_area_anneal_with(&mut zero, &free, 100.0, &AnnealOptions::DEFAULT, model_area)
                .unwrap_err();
        assert!(matches!(
            error,
            DeformError::TargetUnreachable {
                reason: Unreachable::FreeRadiiAllZero,
                ..
            }
        ));
    }

    #[test]
    fn bad_options_are_errors() {
        let mut s = stroke();
        let free = StrokeConstraints::default().free_radii(&s);
        for options in [
            AnnealOptions::DEFAULT.with_iterations(0),
            AnnealOptions::DEFAULT.with_iterations(MAX_ITERATIONS + 1),
            AnnealOptions::DEFAULT.with_rate(1.0),
            AnnealOptions::DEFAULT.with_rate(f64::NAN),
            AnnealOptions::DEFAULT.with_rate(-1.0),
        ] {
            assert!(restore_area_anneal_with(&mut s, &free, 100.0, &options, model_area).is_err());
        }
        assert_eq!(s, stroke());
    }
}
