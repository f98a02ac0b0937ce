//! The least-squares fit of a clamped uniform B-spline to the targets: positions and the two
//! radii as four coordinates on one basis.
//!
//! For `n + 1` control points `P_j = [x, y, r1, r2]` on [`ClampedBasis`] (the knots the scene
//! format implies), sample parameters `u_i` and weights `w_i`, the fit minimises
//!
//! ```text
//! E = Σ_i w_i |Σ_j N_j(u_i) P_j − Q_i|²  +  λ Σ_{j=1}^{n−1} |P_{j−1} − 2 P_j + P_{j+1}|²
//! ```
//!
//! with `P_0 = Q_first` and `P_n = Q_last` held (the ends interpolated). The second sum is the
//! smoothing term against jitter, `λ = smoothing · (Σ w_i) / (n + 1)`; it also keeps the
//! normal equations positive definite where a knot span holds no sample. `w_i` is the arc
//! length each sample stands for (half the distance to each neighbour, relative to the mean),
//! so that irregular spacing does not pull the curve toward dense stretches. The normal
//! equations are banded (half-bandwidth `max(p, 2)`) and solved by [`BandedSystem`].
//!
//! The parameters start as chord lengths, `u_i = s_i / s_last`, and after each solve move to
//! the closest point of the curve by Newton's method on `f(u) = (c(u) − q)·c'(u)`:
//! `u ← u − f / f'`, `f' = |c'|² + (c − q)·c''`, at most half a knot span a step, two steps a
//! round; two rounds a control-point count. The error of a sample is then a true distance to
//! the curve (to a local closest point, so never below the distance to the whole curve).
//!
//! The count: the format's knots are uniform, so points cannot be inserted where the error is
//! largest; the count grows for the whole stroke instead, from `p + 1`, by the rate at which a
//! spline of degree `p` converges (the error falls as `h^(p+1)`, `h` the knot spacing), until
//! the largest distance and the largest radius error are within the tolerance; a bisection
//! between the last count that failed and the first that passed then finds the fewest points.
//! Above [`SEARCH_SAMPLES`] samples the search runs on every k-th sample and only the chosen
//! count (grown if a sample in between is still too far) is fitted to them all.

use super::banded::BandedSystem;
use super::width::Targets;
use super::FitOptions;
use crate::bspline::{ClampedBasis, PowerForm};
use crate::scene::MAX_RADIUS;

/// The most control points a fit may have.
pub const MAX_FIT_POINTS: usize = 20_000;
/// The most control points a fit may have for each (distinct) sample.
const POINTS_PER_SAMPLE: usize = 4;
const NEWTON_STEPS: usize = 2;
const ROUNDS: usize = 2;
const BISECTIONS: usize = 8;
/// Above this many samples the count is searched for on a subset of about this many.
const SEARCH_SAMPLES: usize = 1000;

/// A fitted spline in the targets' frame.
#[derive(Clone, Debug)]
pub(crate) struct SplineFit {
    /// `[x, y, r1, r2]` of each control point, radii within `0..=MAX_RADIUS`.
    pub control: Vec<[f64; 4]>,
    pub max_error: f64,
    pub rms_error: f64,
    pub max_radius_error: f64,
    pub met: bool,
}

pub(crate) fn fit_spline(targets: &Targets, options: &FitOptions) -> Option<SplineFit> {
    let p = options.degree;
    let n = targets.points.len();
    // Beyond a few points a sample the fit is as close to interpolation as the smoothing lets it.
    let cap = MAX_FIT_POINTS.min(POINTS_PER_SAMPLE * n).max(p + 1);
    let full = Problem::new(targets, options);
    if n <= SEARCH_SAMPLES {
        return search(&full, p + 1, cap, true);
    }
    // Many samples: the count is searched for on every k-th sample, then all of them are fitted
    // with it, and with more points should a sample in between still be too far.
    let subset = targets.every(n.div_ceil(SEARCH_SAMPLES));
    let found = search(&Problem::new(&subset, options), p + 1, cap, true)?;
    search(&full, found.control.len(), cap, false)
}

/// The fit with the fewest points from `start` on that meets the tolerance (the last tried, at
/// `cap`, if none does): counts grow by the convergence estimate, then, with `bisect`, a
/// bisection between the last count that failed and the first that passed.
fn search(problem: &Problem, start: usize, cap: usize, bisect: bool) -> Option<SplineFit> {
    let p = problem.degree;
    let excess =
        |fit: &SplineFit| (fit.max_error.max(fit.max_radius_error) / problem.tolerance).max(1.0);
    let mut count = start.min(cap);
    let mut failed = None;
    let mut best = loop {
        let fit = problem.fit(count)?;
        if fit.met || count >= cap {
            break fit;
        }
        failed = Some(count);
        let spans = (count - p) as f64;
        let estimate = (spans * excess(&fit).powf(1.0 / (p + 1) as f64) * 1.1).ceil() as usize + p;
        count = estimate.max(count + (count / 8).max(1)).min(cap);
    };
    if let (true, true, Some(mut failed)) = (bisect, best.met, failed) {
        let mut passed = best.control.len();
        for _ in 0..BISECTIONS {
            if passed - failed <= 1 {
                break;
            }
            let middle = failed + (passed - failed) / 2;
            let fit = problem.fit(middle)?;
            if fit.met {
                passed = middle;
                best = fit;
            } else {
                failed = middle;
            }
        }
    }
    Some(best)
}

struct Problem<'a> {
    targets: &'a Targets,
    degree: usize,
    tolerance: f64,
    smoothing: f64,
    /// `[x, y, r1, r2]` of each sample.
    values: Vec<[f64; 4]>,
    weights: Vec<f64>,
    chord: Vec<f64>,
}

impl<'a> Problem<'a> {
    fn new(targets: &'a Targets, options: &FitOptions) -> Problem<'a> {
        let n = targets.points.len();
        let s = &targets.arclen;
        let length = s[n - 1];
        let values = targets
            .points
            .iter()
            .zip(&targets.radii)
            .map(|(p, r)| [p[0], p[1], r[0], r[1]])
            .collect();
        let mean = length / (n - 1) as f64;
        let weights = (0..n)
            .map(|i| {
                let (a, b) = (s[i.saturating_sub(1)], s[(i + 1).min(n - 1)]);
                ((b - a) / 2.0 / mean).max(1e-3)
            })
            .collect();
        let chord = s.iter().map(|v| v / length).collect();
        Problem {
            targets,
            degree: options.degree,
            tolerance: options.tolerance,
            smoothing: options.smoothing,
            values,
            weights,
            chord,
        }
    }

    /// The fit with `count` control points; `None` if the normal equations are singular.
    fn fit(&self, count: usize) -> Option<SplineFit> {
        let basis = ClampedBasis::new(count, self.degree);
        let mut params = self.chord.clone();
        let mut control = Vec::new();
        let max_step = 0.5 / (count - basis.degree()) as f64;
        for _ in 0..ROUNDS {
            control = self.solve(&basis, &params)?;
            let form = PowerForm::new(&basis, |i| control[i]);
            for (u, q) in params.iter_mut().zip(&self.targets.points) {
                *u = project(&form, *q, *u, max_step);
            }
        }
        let form = PowerForm::new(&basis, |i| control[i]);
        let (mut max_error, mut sum_squares, mut max_radius_error) = (0.0f64, 0.0, 0.0f64);
        for (u, value) in params.iter().zip(&self.values) {
            let [c, ..] = form.eval(*u);
            let error = (c[0] - value[0]).hypot(c[1] - value[1]);
            max_error = max_error.max(error);
            sum_squares += error * error;
            let radius_error = (c[2] - value[2]).abs().max((c[3] - value[3]).abs());
            max_radius_error = max_radius_error.max(radius_error);
        }
        let met = max_error <= self.tolerance && max_radius_error <= self.tolerance;
        Some(SplineFit {
            control,
            max_error,
            rms_error: (sum_squares / params.len() as f64).sqrt(),
            max_radius_error,
            met,
        })
    }

    /// The least-squares control points for fixed parameters (the module docs' `E`).
    fn solve(&self, basis: &ClampedBasis, params: &[f64]) -> Option<Vec<[f64; 4]>> {
        let count = basis.count();
        let p = basis.degree();
        let first = self.values[0];
        let last = self.values[self.values.len() - 1];
        let fixed = |j: usize| -> Option<[f64; 4]> {
            if j == 0 {
                Some(first)
            } else if j == count - 1 {
                Some(last)
            } else {
                None
            }
        };
        // Unknown k is control point k + 1.
        let mut system = BandedSystem::<4>::new(count - 2, p.max(2))?;
        let add_row = |system: &mut BandedSystem<4>,
                       start: usize,
                       coefficients: &[f64],
                       target: [f64; 4],
                       weight: f64| {
            let mut rest = target;
            for (k, &c) in coefficients.iter().enumerate() {
                if let Some(value) = fixed(start + k) {
                    for d in 0..4 {
                        rest[d] -= c * value[d];
                    }
                }
            }
            for (a, &ca) in coefficients.iter().enumerate() {
                let ja = start + a;
                if fixed(ja).is_some() || ca == 0.0 {
                    continue;
                }
                system.add_rhs(ja - 1, rest.map(|v| weight * ca * v));
                for (b, &cb) in coefficients.iter().enumerate().take(a + 1) {
                    let jb = start + b;
                    if fixed(jb).is_none() {
                        system.add(ja - 1, jb - 1, weight * ca * cb);
                    }
                }
            }
        };
        if system.size() > 0 {
            let mut total_weight = 0.0;
            for ((u, value), w) in params.iter().zip(&self.values).zip(&self.weights) {
                let b = basis.eval(*u, 0);
                add_row(&mut system, b.first, &b.values[0][..=p], *value, *w);
                total_weight += w;
            }
            let lambda = self.smoothing * total_weight / count as f64;
            for j in 1..count - 1 {
                add_row(&mut system, j - 1, &[1.0, -2.0, 1.0], [0.0; 4], lambda);
            }
        }
        let inner = system.solve()?;
        let mut control = Vec::with_capacity(count);
        control.push(first);
        control.extend(inner);
        control.push(last);
        for point in &mut control {
            for r in &mut point[2..] {
                *r = if r.is_nan() {
                    0.0
                } else {
                    r.clamp(0.0, MAX_RADIUS)
                };
            }
        }
        Some(control)
    }
}

/// Newton steps toward the parameter of the curve point closest to `q`, from `u`.
fn project(form: &PowerForm<4>, q: [f64; 2], mut u: f64, max_step: f64) -> f64 {
    for _ in 0..NEWTON_STEPS {
        let [c, d1, d2] = form.eval(u);
        let (ex, ey) = (c[0] - q[0], c[1] - q[1]);
        let f = ex * d1[0] + ey * d1[1];
        let speed2 = d1[0] * d1[0] + d1[1] * d1[1];
        let curvature_term = ex * d2[0] + ey * d2[1];
        let derivative = if speed2 + curvature_term > 0.0 {
            speed2 + curvature_term
        } else {
            speed2
        };
        if derivative.is_nan() || derivative <= 0.0 {
            break;
        }
        let step = (f / derivative).clamp(-max_step, max_step);
        u = (u - step).clamp(0.0, 1.0);
    }
    u
}
