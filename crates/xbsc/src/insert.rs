//! Inserting a control point into a stroke so that the stroke changes as little as possible.
//!
//! Knot insertion (Boehm) adds a control point without changing the curve, but only on a
//! non-uniform knot vector; the format uses automatic uniform clamped knots
//! ([`ClampedBasis`]), so a stroke of `n + 1` control points gets a different basis. The rule
//! here: the new stroke's `n + 1` control values (position, both radii, both inner colours) are
//! the least-squares fit of the new spline to the old one,
//!
//! ```text
//! minimise  Σ_k | C'(u_k) − C(u_k) |²   over the new control values,
//! ```
//!
//! sampled at `M` uniform parameters `u_k` in `[0, 1]` (both curves on the same parameter), with
//! the first and last control points kept, so the stroke still starts and ends where it did. The
//! normal equations `(AᵀA) P = Aᵀ V` are banded (a basis function overlaps `2p + 1` others) and
//! solved by a banded Cholesky factorisation. Every value the old curve reproduces exactly in
//! the new basis (any polynomial of degree ≤ p in `t`, e.g. a straight stroke with evenly
//! spread points) comes back exactly. Radii are clamped into the format's range and colours
//! into `0..=1` before rounding to 8 bits. The inserted point is the one whose Greville abscissa
//! (the parameter it pulls on most) is nearest `t`; it takes the outer colours of the old point
//! before it, the other points keep theirs.

use crate::bspline::ClampedBasis;
use crate::scene::{Color, ControlPoint, Stroke, MAX_RADIUS};
use crate::skeleton::rgba;

/// Samples per new control point in the least-squares fit (at least `MIN_SAMPLES` in all).
const SAMPLES_PER_POINT: usize = 16;
const MIN_SAMPLES: usize = 64;

/// Channels fitted: x, y, r1, r2 and the two inner colours' RGBA.
const CHANNELS: usize = 12;

/// `stroke` with one more control point, inserted at skeleton parameter `t` (clamped into
/// `[0, 1]`), and the index of the inserted point. The rule is in the module documentation.
pub fn insert_point(stroke: &Stroke, t: f64) -> (Stroke, usize) {
    let t = if t.is_finite() {
        t.clamp(0.0, 1.0)
    } else {
        0.0
    };
    let old_count = stroke.points.len().max(1);
    let count = old_count + 1;
    let old_basis = ClampedBasis::new(old_count, stroke.degree);
    let basis = ClampedBasis::new(count, stroke.degree);
    let degree = basis.degree();
    let values: Vec<[f64; CHANNELS]> = stroke.points.iter().map(channels).collect();
    let old_value = |i: usize| values[i.min(values.len() - 1)];

    let samples = (SAMPLES_PER_POINT * count).max(MIN_SAMPLES);
    // Unknowns: the interior control points 1..count-1; the ends are pinned.
    let unknowns = count - 2;
    let first = values[0];
    let last = values[values.len() - 1];
    let mut normal = Banded::new(unknowns, degree);
    let mut rhs = vec![[0.0; CHANNELS]; unknowns];
    for k in 0..samples {
        let u = k as f64 / (samples - 1) as f64;
        let target = old_basis.eval(u, 0).blend(0, old_basis.degree(), old_value);
        let b = basis.eval(u, 0);
        // The residual the interior points must explain: the old value minus the pinned ends.
        let mut wanted = target;
        let weights: Vec<(usize, f64)> = (0..=degree)
            .map(|j| (b.first + j, b.values[0][j]))
            .filter(|&(_, w)| w != 0.0)
            .collect();
        for &(i, w) in &weights {
            let pinned = if i == 0 {
                Some(first)
            } else if i == count - 1 {
                Some(last)
            } else {
                None
            };
            if let Some(v) = pinned {
                for (c, value) in wanted.iter_mut().zip(v) {
                    *c -= w * value;
                }
            }
        }
        for &(i, wi) in &weights {
            if i == 0 || i == count - 1 {
                continue;
            }
            for (c, value) in rhs[i - 1].iter_mut().zip(wanted) {
                *c += wi * value;
            }
            for &(j, wj) in &weights {
                if (1..count - 1).contains(&j) && j <= i {
                    normal.add(i - 1, j - 1, wi * wj);
                }
            }
        }
    }
    let interior = normal.solve(rhs);

    let inserted = (1..count - 1)
        .min_by(|&a, &b| {
            let da = (basis.greville(a) - t).abs();
            let db = (basis.greville(b) - t).abs();
            da.total_cmp(&db)
        })
        .unwrap_or(1);
    let template = |i: usize| -> &ControlPoint {
        let old = if i < inserted { i } else { i - 1 };
        &stroke.points[old.min(stroke.points.len() - 1)]
    };
    let points: Vec<ControlPoint> = (0..count)
        .map(|i| {
            let v = if i == 0 {
                first
            } else if i == count - 1 {
                last
            } else {
                interior[i - 1]
            };
            point_of(&v, template(i).outer)
        })
        .collect();
    (
        Stroke {
            points,
            ..stroke.clone()
        },
        inserted,
    )
}

fn channels(p: &ControlPoint) -> [f64; CHANNELS] {
    let [a, b] = p.color.map(rgba);
    [
        p.x, p.y, p.r[0], p.r[1], a[0], a[1], a[2], a[3], b[0], b[1], b[2], b[3],
    ]
}

fn point_of(v: &[f64; CHANNELS], outer: [Option<Color>; 2]) -> ControlPoint {
    let radius = |r: f64| r.clamp(0.0, MAX_RADIUS);
    let byte = |c: f64| (c.clamp(0.0, 1.0) * 255.0).round() as u8;
    let color = |o: usize| Color::rgba(byte(v[o]), byte(v[o + 1]), byte(v[o + 2]), byte(v[o + 3]));
    ControlPoint {
        x: v[0],
        y: v[1],
        r: [radius(v[2]), radius(v[3])],
        color: [color(4), color(8)],
        outer,
    }
}

/// A symmetric positive definite matrix of half-bandwidth `band`, lower triangle stored by
/// rows: `rows[i][k]` is entry `(i, i − k)`.
struct Banded {
    band: usize,
    rows: Vec<Vec<f64>>,
}

impl Banded {
    fn new(size: usize, band: usize) -> Banded {
        Banded {
            band,
            rows: vec![vec![0.0; band + 1]; size],
        }
    }

    /// Adds `value` to entry `(i, j)`, `j <= i`, within the band.
    fn add(&mut self, i: usize, j: usize, value: f64) {
        if let Some(entry) = self.rows[i].get_mut(i - j) {
            *entry += value;
        }
    }

    /// Solves `A x = b` for each of the right-hand sides' channels by banded Cholesky
    /// (`A = L Lᵀ`, Golub & Van Loan, Algorithm 4.3.5). A pivot that is not positive (a basis
    /// function no sample reaches, impossible with the sample counts used) is read as 1.
    fn solve<const D: usize>(mut self, mut b: Vec<[f64; D]>) -> Vec<[f64; D]> {
        let n = self.rows.len();
        let w = self.band;
        for i in 0..n {
            for k in (0..=w.min(i)).rev() {
                let j = i - k;
                // L[i][j] = (A[i][j] − Σ_{m < j} L[i][m] L[j][m]) / L[j][j]
                let mut sum = self.rows[i][k];
                for m in j.saturating_sub(w).max(i.saturating_sub(w))..j {
                    sum -= self.rows[i][i - m] * self.rows[j][j - m];
                }
                if k == 0 {
                    self.rows[i][0] = if sum > 0.0 { sum.sqrt() } else { 1.0 };
                } else {
                    self.rows[i][k] = sum / self.rows[j][0];
                }
            }
        }
        // Forward: L y = b.
        for i in 0..n {
            for k in 1..=w.min(i) {
                let (head, tail) = b.split_at_mut(i);
                let l = self.rows[i][k];
                for (c, v) in tail[0].iter_mut().zip(head[i - k]) {
                    *c -= l * v;
                }
            }
            let d = self.rows[i][0];
            for c in b[i].iter_mut() {
                *c /= d;
            }
        }
        // Back: Lᵀ x = y.
        for i in (0..n).rev() {
            let d = self.rows[i][0];
            for c in b[i].iter_mut() {
                *c /= d;
            }
            for k in 1..=w.min(i) {
                let l = self.rows[i][k];
                let (head, tail) = b.split_at_mut(i);
                for (c, v) in head[i - k].iter_mut().zip(tail[0]) {
                    *c -= l * v;
                }
            }
        }
        b
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::skeleton::Skeleton;
    use crate::test_support;

    fn stroke(points: &[(f64, f64, f64)], degree: usize) -> Stroke {
        test_support::stroke(
            points
                .iter()
                .map(|&(x, y, r)| test_support::point(x, y, [r, r + 1.0]))
                .collect(),
            degree,
        )
    }

    /// The largest distance from a dense sampling of one skeleton to the other's polyline
    /// sampled ten times as densely: how far the stroke moved.
    fn max_deviation(a: &Stroke, b: &Stroke) -> f64 {
        let (sa, sb) = (Skeleton::new(a), Skeleton::new(b));
        let dense: Vec<kurbo::Point> = (0..=4000).map(|k| sb.point(k as f64 / 4000.0)).collect();
        (0..=400)
            .map(|k| {
                let p = sa.point(k as f64 / 400.0);
                dense
                    .iter()
                    .map(|q| (*q - p).hypot())
                    .fold(f64::INFINITY, f64::min)
            })
            .fold(0.0, f64::max)
    }

    #[test]
    fn a_straight_evenly_spread_stroke_is_reproduced_exactly() {
        // Control points at the Greville abscissae of a line: x(t) = 100 + 300 t, radii linear.
        let basis = ClampedBasis::new(5, 3);
        let points: Vec<(f64, f64, f64)> = (0..5)
            .map(|i| {
                let g = basis.greville(i);
                (100.0 + 300.0 * g, 200.0, 10.0 + 20.0 * g)
            })
            .collect();
        let old = stroke(&points, 3);
        let (new, index) = insert_point(&old, 0.4);
        assert_eq!(new.points.len(), 6);
        assert!((1..5).contains(&index));
        let (a, b) = (Skeleton::new(&old), Skeleton::new(&new));
        for k in 0..=100 {
            let u = k as f64 / 100.0;
            assert!((a.point(u) - b.point(u)).hypot() < 1e-9, "at {u}");
            assert!((a.radius(u)[0] - b.radius(u)[0]).abs() < 1e-9);
            assert!((a.radius(u)[1] - b.radius(u)[1]).abs() < 1e-9);
        }
        // The inserted point lies where t = 0.4 is.
        let p = &new.points[index];
        assert!((p.x - 100.0 - 300.0 * ClampedBasis::new(6, 3).greville(index)).abs() < 1e-9);
    }

    #[test]
    fn the_ends_stay_and_a_curved_stroke_moves_little() {
        // The paper's Fig. 8 stroke.
        let old = stroke(
            &[
                (100.0, 300.0, 10.0),
                (250.0, 150.0, 14.0),
                (400.0, 350.0, 12.0),
                (550.0, 200.0, 16.0),
            ],
            3,
        );
        for t in [0.1, 0.37, 0.5, 0.8] {
            let (new, _) = insert_point(&old, t);
            assert_eq!(new.points[0], old.points[0]);
            assert_eq!(new.points[4], old.points[3]);
            let deviation = max_deviation(&old, &new);
            // The stroke spans about 450 px; the new one stays within 1.5 px of it.
            assert!(deviation < 1.5, "t = {t}: {deviation}");
        }
    }

    #[test]
    fn the_fit_beats_the_knot_insertion_points_on_uniform_knots() {
        // Boehm's points are exact on their own knots; on the format's uniform knots they move
        // the stroke more than the least-squares points do.
        let old = stroke(
            &[
                (0.0, 0.0, 5.0),
                (100.0, 200.0, 5.0),
                (300.0, -50.0, 5.0),
                (400.0, 100.0, 5.0),
                (500.0, 0.0, 5.0),
            ],
            3,
        );
        let t = 0.3;
        let (fitted, _) = insert_point(&old, t);
        let boehm = boehm_insert(&old, t);
        let (a, b) = (max_deviation(&old, &fitted), max_deviation(&old, &boehm));
        assert!(a < b, "least squares {a} vs Boehm on uniform knots {b}");
    }

    /// Boehm's knot insertion of `t` into the old uniform clamped knots (The NURBS Book, A5.1).
    fn boehm_insert(stroke: &Stroke, t: f64) -> Stroke {
        let basis = ClampedBasis::new(stroke.points.len(), stroke.degree);
        let p = basis.degree();
        let knots = basis.knots();
        let s = basis.span(t);
        let old = &stroke.points;
        let mut points = Vec::new();
        for i in 0..=old.len() {
            let point = if i <= s - p {
                old[i].clone()
            } else if i > s {
                old[i - 1].clone()
            } else {
                let a = (t - knots[i]) / (knots[i + p] - knots[i]);
                let mut q = old[i].clone();
                q.x = (1.0 - a) * old[i - 1].x + a * old[i].x;
                q.y = (1.0 - a) * old[i - 1].y + a * old[i].y;
                q
            };
            points.push(point);
        }
        Stroke {
            points,
            ..stroke.clone()
        }
    }

    #[test]
    fn degree_one_and_two_point_strokes_work() {
        let line = stroke(&[(0.0, 0.0, 4.0), (100.0, 0.0, 4.0)], 1);
        let (new, index) = insert_point(&line, 0.25);
        assert_eq!(index, 1);
        assert_eq!(new.points.len(), 3);
        assert!((new.points[1].x - 50.0).abs() < 1e-9, "{}", new.points[1].x);
        assert!(max_deviation(&line, &new) < 1e-9);
        // A non-finite parameter is read as 0 and still gives a valid stroke.
        let (odd, _) = insert_point(&line, f64::NAN);
        assert!(odd
            .points
            .iter()
            .all(|p| p.x.is_finite() && p.y.is_finite()));
    }
}
