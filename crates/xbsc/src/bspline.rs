//! Clamped uniform B-spline bases: the knot vector, the basis functions and their derivatives.
//!
//! An XBSC with `n + 1` control points and degree `p` has the knot vector computed
//! automatically (the paper's "the knot vector T is automatically computed"): clamped (open)
//! uniform on the domain `[0, 1]`,
//!
//! ```text
//! T = { 0, …, 0 (p + 1 times), 1/(n−p+1), 2/(n−p+1), …, (n−p)/(n−p+1), 1, …, 1 (p + 1 times) }
//! ```
//!
//! with `m + 1 = n + p + 2` knots. Clamping makes the curve start at the first control point and
//! end at the last, tangent to the first and last legs of the control polygon.
//!
//! The basis functions `N_{i,p}` and their derivatives are evaluated with the Cox–de Boor
//! recurrence in the triangular form of Piegl and Tiller, *The NURBS Book* (2nd ed., 1997),
//! algorithms A2.1 (`FindSpan`) and A2.3 (`DersBasisFuns`). Only the `p + 1` functions that are
//! non-zero on the knot span containing `t` are computed; they sum to one (partition of unity) and
//! are non-negative, so any attribute blended with them (positions, radii, colours) stays in the
//! convex hull of the control values.

use kurbo::Point;

pub use crate::scene::MAX_DEGREE;

/// The most derivatives [`ClampedBasis::eval`] computes: all the non-zero ones of the highest
/// degree (the power form needs them).
pub const MAX_DERIVATIVES: usize = MAX_DEGREE;

/// The non-zero basis functions at one parameter and their derivatives.
///
/// `values[k][j]` is the `k`-th derivative of `N_{span − degree + j, degree}` at `t`, for
/// `j` in `0..=degree`; entries past `degree` are zero.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BasisValues {
    /// Index of the first control point the values apply to (`span − degree`).
    pub first: usize,
    pub values: [[f64; MAX_DEGREE + 1]; MAX_DERIVATIVES + 1],
}

impl BasisValues {
    /// Blends control values with the `derivative`-th basis functions:
    /// `Σ_j N^{(k)}_{first+j}(t) · get(first + j)`.
    #[inline]
    pub fn blend<const D: usize>(
        &self,
        derivative: usize,
        degree: usize,
        get: impl Fn(usize) -> [f64; D],
    ) -> [f64; D] {
        let mut out = [0.0; D];
        for (j, weight) in self.values[derivative].iter().take(degree + 1).enumerate() {
            let value = get(self.first + j);
            for (o, v) in out.iter_mut().zip(value) {
                *o += weight * v;
            }
        }
        out
    }
}

/// A clamped uniform B-spline basis on `[0, 1]` for a given number of control points and degree.
#[derive(Clone, Debug, PartialEq)]
pub struct ClampedBasis {
    degree: usize,
    knots: Vec<f64>,
}

impl ClampedBasis {
    /// The basis for `count` control points of degree `degree`.
    ///
    /// The degree is clamped into `1..=min(MAX_DEGREE, count − 1)` so that any input gives a
    /// usable basis (a validated stroke never needs the clamp); `count` below 2 is treated as 2,
    /// and the caller repeats its single control value.
    pub fn new(count: usize, degree: usize) -> ClampedBasis {
        let count = count.max(2);
        let degree = degree.clamp(1, MAX_DEGREE.min(count - 1));
        let interior = count - degree - 1;
        let mut knots = Vec::with_capacity(count + degree + 1);
        knots.extend(std::iter::repeat_n(0.0, degree + 1));
        knots.extend((1..=interior).map(|j| j as f64 / (interior + 1) as f64));
        knots.extend(std::iter::repeat_n(1.0, degree + 1));
        ClampedBasis { degree, knots }
    }

    pub fn degree(&self) -> usize {
        self.degree
    }

    /// The knot vector, `count + degree + 1` non-decreasing values from 0 to 1.
    pub fn knots(&self) -> &[f64] {
        &self.knots
    }

    /// The number of control points this basis blends.
    pub fn count(&self) -> usize {
        self.knots.len() - self.degree - 1
    }

    /// The Greville abscissa of control point `i`, `(t_{i+1} + … + t_{i+p}) / p`: the parameter
    /// the point pulls on most. `i` past the last point is read as the last.
    pub fn greville(&self, i: usize) -> f64 {
        let p = self.degree;
        let i = i.min(self.count() - 1);
        self.knots[i + 1..=i + p].iter().sum::<f64>() / p as f64
    }

    /// The parameter domain `[t_p, t_{m−p}] = [0, 1]`.
    pub fn domain(&self) -> (f64, f64) {
        (0.0, 1.0)
    }

    /// The distinct knot values bounding the non-empty knot spans, from 0 to 1.
    pub fn breakpoints(&self) -> impl Iterator<Item = f64> + '_ {
        self.knots[self.degree..=self.count()].iter().copied()
    }

    /// The index `s` of the knot span `[t_s, t_{s+1})` that holds `t` (A2.1); `t = 1` belongs to
    /// the last non-empty span. `t` is clamped into the domain first.
    pub fn span(&self, t: f64) -> usize {
        let last = self.count() - 1;
        let t = clamp_parameter(t);
        if t >= self.knots[last + 1] {
            return last;
        }
        // The knots are sorted: the span is the last index in degree..=last whose knot is <= t.
        let upper = self.knots[self.degree..=last].partition_point(|&k| k <= t);
        (self.degree + upper).saturating_sub(1).max(self.degree)
    }

    /// The non-zero basis functions at `t` and their first `derivatives` derivatives (A2.3).
    /// `t` is clamped into `[0, 1]` (NaN is read as 0); `derivatives` above
    /// [`MAX_DERIVATIVES`] are not computed.
    pub fn eval(&self, t: f64, derivatives: usize) -> BasisValues {
        let p = self.degree;
        let n_ders = derivatives.min(MAX_DERIVATIVES);
        let t = clamp_parameter(t);
        let span = self.span(t);
        let knots = &self.knots;

        // ndu holds the basis functions (upper triangle incl. diagonal) and knot differences.
        let mut ndu = [[0.0f64; MAX_DEGREE + 1]; MAX_DEGREE + 1];
        let mut left = [0.0f64; MAX_DEGREE + 1];
        let mut right = [0.0f64; MAX_DEGREE + 1];
        ndu[0][0] = 1.0;
        for j in 1..=p {
            left[j] = t - knots[span + 1 - j];
            right[j] = knots[span + j] - t;
            let mut saved = 0.0;
            for r in 0..j {
                ndu[j][r] = right[r + 1] + left[j - r];
                let temp = ndu[r][j - 1] / ndu[j][r];
                ndu[r][j] = saved + right[r + 1] * temp;
                saved = left[j - r] * temp;
            }
            ndu[j][j] = saved;
        }

        let mut values = [[0.0f64; MAX_DEGREE + 1]; MAX_DERIVATIVES + 1];
        for j in 0..=p {
            values[0][j] = ndu[j][p];
        }
        let mut a = [[0.0f64; MAX_DEGREE + 1]; 2];
        for r in 0..=p {
            let (mut s1, mut s2) = (0usize, 1usize);
            a[0][0] = 1.0;
            for k in 1..=n_ders.min(p) {
                let mut d = 0.0;
                let rk = r as isize - k as isize;
                let pk = p - k;
                if r >= k {
                    a[s2][0] = a[s1][0] / ndu[pk + 1][rk as usize];
                    d = a[s2][0] * ndu[rk as usize][pk];
                }
                let j1 = if rk >= -1 { 1 } else { (-rk) as usize };
                let j2 = if r as isize - 1 <= pk as isize {
                    k - 1
                } else {
                    p - r
                };
                for j in j1..=j2 {
                    let idx = (rk + j as isize) as usize;
                    a[s2][j] = (a[s1][j] - a[s1][j - 1]) / ndu[pk + 1][idx];
                    d += a[s2][j] * ndu[idx][pk];
                }
                if r <= pk {
                    a[s2][k] = -a[s1][k - 1] / ndu[pk + 1][r];
                    d += a[s2][k] * ndu[r][pk];
                }
                values[k][r] = d;
                std::mem::swap(&mut s1, &mut s2);
            }
        }
        // Multiply through by p! / (p − k)!.
        let mut factor = p as f64;
        for (k, row) in values.iter_mut().enumerate().skip(1).take(n_ders.min(p)) {
            for value in row.iter_mut().take(p + 1) {
                *value *= factor;
            }
            factor *= (p - k) as f64;
        }
        BasisValues {
            first: span - p,
            values,
        }
    }
}

/// A spline in power form on each knot span: on `[a_s, a_{s+1})`,
/// `f(t) = Σ_k c_{s,k} (t − a_s)^k` with `c_{s,k} = f^{(k)}(a_s⁺) / k!` (the Taylor expansion of
/// the span's polynomial, from [`ClampedBasis::eval`]'s derivatives). The same curve as the
/// B-spline form, evaluated by Horner's rule in a fraction of the time: the tessellation's hot
/// path.
#[derive(Clone, Debug, PartialEq)]
pub struct PowerForm<const D: usize> {
    degree: usize,
    starts: Vec<f64>,
    coefficients: Vec<[[f64; D]; MAX_DEGREE + 1]>,
}

impl<const D: usize> PowerForm<D> {
    /// The power form of the spline with control values `get(i)` on `basis`.
    pub fn new(basis: &ClampedBasis, get: impl Fn(usize) -> [f64; D]) -> PowerForm<D> {
        let p = basis.degree();
        let spans: Vec<f64> = basis.breakpoints().collect();
        let mut starts = Vec::with_capacity(spans.len());
        let mut coefficients = Vec::with_capacity(spans.len());
        for pair in spans.windows(2) {
            let a = pair[0];
            let values = basis.eval(a, p);
            let mut c = [[0.0; D]; MAX_DEGREE + 1];
            let mut factorial = 1.0;
            for (k, ck) in c.iter_mut().enumerate().take(p + 1) {
                if k > 0 {
                    factorial *= k as f64;
                }
                *ck = values.blend(k, p, &get).map(|v| v / factorial);
            }
            starts.push(a);
            coefficients.push(c);
        }
        PowerForm {
            degree: p,
            starts,
            coefficients,
        }
    }

    /// `f(t)` alone, `t` clamped into `[0, 1]`: Horner's rule on the span's coefficients.
    #[inline]
    pub fn value(&self, t: f64) -> [f64; D] {
        let t = clamp_parameter(t);
        let span = self.starts.partition_point(|&a| a <= t).saturating_sub(1);
        let c = &self.coefficients[span];
        let u = t - self.starts[span];
        let mut value = c[self.degree];
        for k in (0..self.degree).rev() {
            for j in 0..D {
                value[j] = value[j] * u + c[k][j];
            }
        }
        value
    }

    /// `(f(t), f'(t), f''(t))`, `t` clamped into `[0, 1]`.
    #[inline]
    pub fn eval(&self, t: f64) -> [[f64; D]; 3] {
        let t = clamp_parameter(t);
        let span = self.starts.partition_point(|&a| a <= t).saturating_sub(1);
        self.eval_in(span, t)
    }

    /// As [`PowerForm::eval`], but at a breakpoint from the span on its left (the one-sided
    /// limit `t → t₀⁻`); the same as `eval` everywhere else.
    #[inline]
    pub fn eval_left(&self, t: f64) -> [[f64; D]; 3] {
        let t = clamp_parameter(t);
        let span = self.starts.partition_point(|&a| a < t).saturating_sub(1);
        self.eval_in(span, t)
    }

    #[inline]
    fn eval_in(&self, span: usize, t: f64) -> [[f64; D]; 3] {
        let c = &self.coefficients[span];
        let u = t - self.starts[span];
        let mut value = c[self.degree];
        let mut d1 = [0.0; D];
        let mut d2 = [0.0; D];
        for k in (0..self.degree).rev() {
            for j in 0..D {
                d2[j] = d2[j] * u + 2.0 * d1[j];
                d1[j] = d1[j] * u + value[j];
                value[j] = value[j] * u + c[k][j];
            }
        }
        [value, d1, d2]
    }
}

/// Clamps a parameter into `[0, 1]`, reading NaN as 0 so that no caller ever indexes with it.
#[inline]
pub fn clamp_parameter(t: f64) -> f64 {
    if t.is_nan() {
        0.0
    } else {
        t.clamp(0.0, 1.0)
    }
}

/// A planar clamped uniform B-spline curve: used for custom caps.
#[derive(Clone, Debug, PartialEq)]
pub struct BSplineCurve {
    basis: ClampedBasis,
    points: Vec<Point>,
}

impl BSplineCurve {
    /// A clamped uniform B-spline of degree `min(degree, points.len() − 1)` through its first and
    /// last control point. An empty or single-point control polygon gives a constant curve.
    pub fn new(points: Vec<Point>, degree: usize) -> BSplineCurve {
        let mut points = points;
        match points.len() {
            0 => points.extend([Point::ORIGIN; 2]),
            1 => points.push(points[0]),
            _ => {}
        }
        BSplineCurve {
            basis: ClampedBasis::new(points.len(), degree),
            points,
        }
    }

    pub fn basis(&self) -> &ClampedBasis {
        &self.basis
    }

    pub fn control_points(&self) -> &[Point] {
        &self.points
    }

    /// The point at `t` in `[0, 1]`.
    pub fn eval(&self, t: f64) -> Point {
        let values = self.basis.eval(t, 0);
        let [x, y] = values.blend(0, self.basis.degree, |i| {
            [self.points[i].x, self.points[i].y]
        });
        Point::new(x, y)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Reference Cox–de Boor recursion, straight from the definition.
    fn cox_de_boor(knots: &[f64], i: usize, p: usize, t: f64, last_span: usize) -> f64 {
        if p == 0 {
            let inside = knots[i] <= t && t < knots[i + 1];
            // The right end of the domain belongs to the last non-empty span.
            let at_end = i == last_span && t == knots[i + 1];
            return if inside || at_end { 1.0 } else { 0.0 };
        }
        let mut value = 0.0;
        let d1 = knots[i + p] - knots[i];
        if d1 > 0.0 {
            value += (t - knots[i]) / d1 * cox_de_boor(knots, i, p - 1, t, last_span);
        }
        let d2 = knots[i + p + 1] - knots[i + 1];
        if d2 > 0.0 {
            value += (knots[i + p + 1] - t) / d2 * cox_de_boor(knots, i + 1, p - 1, t, last_span);
        }
        value
    }

    #[test]
    fn knot_vector_is_clamped_uniform() {
        let basis = ClampedBasis::new(6, 3);
        assert_eq!(
            basis.knots(),
            &[0.0, 0.0, 0.0, 0.0, 1.0 / 3.0, 2.0 / 3.0, 1.0, 1.0, 1.0, 1.0]
        );
        assert_eq!(basis.count(), 6);
        assert_eq!(ClampedBasis::new(2, 1).knots(), &[0.0, 0.0, 1.0, 1.0]);
        // Bezier case: count == degree + 1.
        assert_eq!(
            ClampedBasis::new(4, 3).knots(),
            &[0.0, 0.0, 0.0, 0.0, 1.0, 1.0, 1.0, 1.0]
        );
        // Out-of-range degrees are clamped, never a panic.
        assert_eq!(ClampedBasis::new(3, 7).degree(), 2);
        assert_eq!(ClampedBasis::new(0, 0).degree(), 1);
    }

    #[test]
    fn basis_matches_cox_de_boor_and_sums_to_one() {
        for degree in 1..=MAX_DEGREE {
            for count in degree + 1..degree + 6 {
                let basis = ClampedBasis::new(count, degree);
                let last_span = count - 1;
                for step in 0..=200 {
                    let t = step as f64 / 200.0;
                    let values = basis.eval(t, 0);
                    let mut sum = 0.0;
                    for i in 0..count {
                        let expected = cox_de_boor(basis.knots(), i, degree, t, last_span);
                        let got = if i >= values.first && i <= values.first + degree {
                            values.values[0][i - values.first]
                        } else {
                            0.0
                        };
                        assert!(
                            (got - expected).abs() < 1e-12,
                            "p={degree} n={count} t={t} i={i}: {got} vs {expected}"
                        );
                        assert!(got >= -1e-15);
                        sum += got;
                    }
                    assert!((sum - 1.0).abs() < 1e-12, "sum {sum}");
                }
            }
        }
    }

    #[test]
    fn derivatives_match_finite_differences() {
        let h = 1e-6;
        for degree in 1..=MAX_DEGREE {
            let count = degree + 4;
            let basis = ClampedBasis::new(count, degree);
            let coefficient = |i: usize| [(i as f64 * 1.7).sin() * 10.0];
            let value = |t: f64, k: usize| basis.eval(t, k).blend(k, degree, coefficient)[0];
            for step in 1..40 {
                let t = step as f64 / 40.0 + 0.0037; // stay off the knots
                let fd1 = (value(t + h, 0) - value(t - h, 0)) / (2.0 * h);
                assert!(
                    (value(t, 1) - fd1).abs() < 1e-5 * (1.0 + fd1.abs()),
                    "p={degree} t={t}"
                );
                let fd2 = (value(t + h, 1) - value(t - h, 1)) / (2.0 * h);
                assert!(
                    (value(t, 2) - fd2).abs() < 1e-4 * (1.0 + fd2.abs()),
                    "p={degree} t={t}"
                );
            }
        }
    }

    #[test]
    fn power_form_matches_the_basis() {
        for degree in 1..=MAX_DEGREE {
            for count in [degree + 1, degree + 2, degree + 7] {
                let basis = ClampedBasis::new(count, degree);
                let get = |i: usize| {
                    [
                        (i as f64 * 1.3).sin() * 100.0,
                        (i as f64 * 0.7).cos() * 50.0 + 1e3,
                    ]
                };
                let power = PowerForm::new(&basis, get);
                for step in 0..=300 {
                    let t = step as f64 / 300.0;
                    let values = basis.eval(t, 2);
                    let [f, d1, d2] = power.eval(t);
                    for (k, got) in [f, d1, d2].iter().enumerate() {
                        let expected = values.blend(k, degree, get);
                        for j in 0..2 {
                            let scale =
                                1.0 + expected[j].abs() + 1e3 * (count as f64).powi(k as i32);
                            assert!(
                                (got[j] - expected[j]).abs() < 1e-10 * scale,
                                "p={degree} n={count} t={t} k={k}"
                            );
                        }
                    }
                }
            }
        }
    }

    #[test]
    fn derivative_basis_sums_to_zero() {
        let basis = ClampedBasis::new(7, 3);
        for step in 0..=50 {
            let values = basis.eval(step as f64 / 50.0, 2);
            for k in 1..=2 {
                let sum: f64 = values.values[k].iter().sum();
                assert!(sum.abs() < 1e-9, "k={k} sum={sum}");
            }
        }
    }

    #[test]
    fn spans_and_clamping() {
        let basis = ClampedBasis::new(6, 3);
        assert_eq!(basis.span(0.0), 3);
        assert_eq!(basis.span(0.5), 4);
        assert_eq!(basis.span(1.0), 5);
        assert_eq!(basis.span(2.0), 5);
        assert_eq!(basis.span(-1.0), 3);
        assert_eq!(basis.span(f64::NAN), 3);
        let breakpoints: Vec<f64> = basis.breakpoints().collect();
        assert_eq!(breakpoints, vec![0.0, 1.0 / 3.0, 2.0 / 3.0, 1.0]);
    }

    #[test]
    fn curve_interpolates_its_ends() {
        let points = vec![
            Point::new(1.0, 2.0),
            Point::new(5.0, -3.0),
            Point::new(8.0, 4.0),
            Point::new(10.0, 0.0),
        ];
        for degree in 1..=3 {
            let curve = BSplineCurve::new(points.clone(), degree);
            assert!((curve.eval(0.0) - points[0]).hypot() < 1e-12);
            assert!((curve.eval(1.0) - points[3]).hypot() < 1e-12);
        }
        // Degree 1 is the control polygon itself.
        let polygon = BSplineCurve::new(points.clone(), 1);
        assert!((polygon.eval(1.0 / 3.0) - points[1]).hypot() < 1e-12);
        assert_eq!(BSplineCurve::new(vec![], 3).eval(0.5), Point::ORIGIN);
    }
}
