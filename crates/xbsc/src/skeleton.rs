//! The skeleton of a stroke: the B-spline through its control points, with radii and colours
//! blended by the same basis (the paper's Eqn. 1 for `k_0 <= t <= k_m`).
//!
//! ```text
//! c(t) = Σ N_{i,p}(t) x_i        r_k(t) = Σ N_{i,p}(t) r_i^k        colour_k(t) = Σ N_{i,p}(t) c_i^k
//! ```
//!
//! on the clamped uniform knot vector of [`ClampedBasis`]. Colours are blended channel by
//! channel as straight-alpha sRGB values scaled to `0..=1` (`[r, g, b, a]`).

use kurbo::{Point, Vec2};

use crate::bspline::{clamp_parameter, BasisValues, ClampedBasis, PowerForm};
use crate::scene::{Cap, Caps, Color, ColorMode, OutlineMode, Stroke, MAX_RADIUS};

/// A colour as four straight-alpha channels in `0..=1`: `[r, g, b, a]`.
pub type Rgba = [f64; 4];

/// Converts an 8-bit colour to [`Rgba`].
pub fn rgba(color: Color) -> Rgba {
    [color.r, color.g, color.b, color.a].map(|c| f64::from(c) / 255.0)
}

/// Everything the skeleton gives at one parameter.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SkeletonSample {
    /// The parameter, clamped into the domain.
    pub t: f64,
    /// `c(t)`.
    pub point: Point,
    /// `c'(t)`.
    pub d1: Vec2,
    /// `c''(t)`.
    pub d2: Vec2,
    /// `[r_1(t), r_2(t)]`, never negative.
    pub radius: [f64; 2],
    /// `[r_1'(t), r_2'(t)]`.
    pub radius_d1: [f64; 2],
    /// The inner colours of side 1 and side 2.
    pub color: [Rgba; 2],
    /// The outer colours of side 1 and side 2, by the rule of [`Skeleton::outer_color`].
    pub outer: [Option<Rgba>; 2],
}

/// Position and radius data at one parameter, without colours: the hot path of tessellation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct ShapeSample {
    pub point: Point,
    pub d1: Vec2,
    pub d2: Vec2,
    pub radius: [f64; 2],
    pub radius_d1: [f64; 2],
    pub radius_d2: [f64; 2],
}

/// The B-spline skeleton of one stroke and its blended radii and colours.
#[derive(Clone, Debug, PartialEq)]
pub struct Skeleton {
    basis: ClampedBasis,
    /// `[x, y, r1, r2]` in power form, for fast evaluation of positions and radii.
    shape: PowerForm<4>,
    /// The inner colours (side 1's in `[0..4]`, side 2's in `[4..8]`) and the radii (`[8..10]`)
    /// in power form: the flat render evaluates them at every pixel, with one span lookup.
    color_shape: PowerForm<10>,
    positions: Vec<[f64; 2]>,
    radii: Vec<[f64; 2]>,
    /// Side 1's colour in `[0..4]`, side 2's in `[4..8]`.
    colors: Vec<[f64; 8]>,
    outer: Vec<[Option<Rgba>; 2]>,
    caps: Caps,
    color_mode: ColorMode,
    outline_mode: OutlineMode,
    /// The diagonal of the bounding box of control points and radii: the length scale for the
    /// "is this derivative zero" tests.
    extent: f64,
    /// The parameter intervals on which the skeleton stands still (every control point of the
    /// knot spans in them coincides), merged, increasing: see [`Skeleton::stationary_interval`].
    stationary: Vec<(f64, f64)>,
    /// `Some(R)` when the whole skeleton is one point: the stroke is the dot of radius `R`
    /// (see [`Skeleton::dot_radius`]).
    dot: Option<f64>,
}

impl Skeleton {
    /// The skeleton of a validated stroke.
    ///
    /// Never panics. A stroke that would fail validation still gives a skeleton, of the stroke
    /// made valid in the least surprising way: the degree clamped into `1..=min(5, n − 1)`,
    /// non-finite coordinates read as 0, radii clamped into `0..=MAX_RADIUS` (NaN as 0), and no
    /// points at all as one point at the origin with zero radii. Scene validation
    /// (`scene/validate.rs`) is where such a stroke is refused, with its field path.
    pub fn new(stroke: &Stroke) -> Skeleton {
        let finite = |v: f64| if v.is_finite() { v } else { 0.0 };
        let radius = |r: f64| {
            if r.is_nan() {
                0.0
            } else {
                r.clamp(0.0, MAX_RADIUS)
            }
        };
        let mut positions: Vec<[f64; 2]> = stroke
            .points
            .iter()
            .map(|p| [finite(p.x), finite(p.y)])
            .collect();
        let mut radii: Vec<[f64; 2]> = stroke.points.iter().map(|p| p.r.map(radius)).collect();
        let mut colors: Vec<[f64; 8]> = stroke
            .points
            .iter()
            .map(|p| {
                let [a, b] = p.color.map(rgba);
                [a[0], a[1], a[2], a[3], b[0], b[1], b[2], b[3]]
            })
            .collect();
        let mut outer: Vec<[Option<Rgba>; 2]> = stroke
            .points
            .iter()
            .map(|p| p.outer.map(|o| o.map(rgba)))
            .collect();
        if positions.is_empty() {
            positions.push([0.0; 2]);
            radii.push([0.0; 2]);
            colors.push([0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]);
            outer.push([None; 2]);
        }
        if positions.len() == 1 {
            // A single point is the degenerate curve through it twice.
            positions.push(positions[0]);
            radii.push(radii[0]);
            colors.push(colors[0]);
            outer.push(outer[0]);
        }
        let basis = ClampedBasis::new(positions.len(), stroke.degree);
        let extent = bounding_extent(&positions, &radii);
        let shape = PowerForm::new(&basis, |i| {
            [positions[i][0], positions[i][1], radii[i][0], radii[i][1]]
        });
        let color_shape = PowerForm::new(&basis, |i| {
            let (c, r) = (colors[i], radii[i]);
            [c[0], c[1], c[2], c[3], c[4], c[5], c[6], c[7], r[0], r[1]]
        });
        let stationary = stationary_intervals(&basis, &positions, zero_length(extent));
        let dot = (stationary == [(0.0, 1.0)]).then(|| largest_radius(&basis, &shape));
        Skeleton {
            basis,
            shape,
            color_shape,
            positions,
            radii,
            colors,
            outer,
            caps: stroke.caps.clone(),
            color_mode: stroke.color_mode,
            outline_mode: stroke.outline_mode,
            extent,
            stationary,
            dot,
        }
    }

    /// The knot vector (clamped uniform on `[0, 1]`).
    pub fn knots(&self) -> &[f64] {
        self.basis.knots()
    }

    /// The parameter domain, `(0, 1)`.
    pub fn domain(&self) -> (f64, f64) {
        self.basis.domain()
    }

    /// The degree in use (the stroke's, unless [`Skeleton::new`] had to clamp it).
    pub fn degree(&self) -> usize {
        self.basis.degree()
    }

    pub fn basis(&self) -> &ClampedBasis {
        &self.basis
    }

    /// The control point positions.
    pub fn control_points(&self) -> impl ExactSizeIterator<Item = Point> + '_ {
        self.positions.iter().map(|&[x, y]| Point::new(x, y))
    }

    pub fn caps(&self) -> &Caps {
        &self.caps
    }

    /// The cap the geometry uses at `end`: the stroke's, or round for a dot (see
    /// [`Skeleton::dot_radius`]).
    pub fn cap(&self, end: crate::cap::End) -> &Cap {
        static ROUND: Cap = Cap::Round;
        match (self.dot, end) {
            (Some(_), _) => &ROUND,
            (None, crate::cap::End::Start) => &self.caps.start,
            (None, crate::cap::End::End) => &self.caps.end,
        }
    }

    pub fn color_mode(&self) -> ColorMode {
        self.color_mode
    }

    pub fn outline_mode(&self) -> OutlineMode {
        self.outline_mode
    }

    /// The diagonal of the bounding box of the control points grown by their radii, in pixels.
    pub fn extent(&self) -> f64 {
        self.extent
    }

    /// `Some(R)` when the skeleton has zero length (all control points coincide): the stroke is
    /// then a **dot**, the disk of radius `R` about that point, `R` the largest radius either
    /// side reaches, `max_t max(r_1(t), r_2(t))` (the union of the stroke's disks, which are
    /// all concentric). Its outline is that circle and its caps are round whatever the stroke
    /// says, in every mode and for the areas alike: a pen's tap.
    pub fn dot_radius(&self) -> Option<f64> {
        self.dot
    }

    /// The interval `[a, b]` containing `t` on which the skeleton stands still (a run of
    /// coincident control points covering whole knot spans), if any.
    pub fn stationary_interval(&self, t: f64) -> Option<(f64, f64)> {
        self.stationary
            .iter()
            .copied()
            .find(|&(a, b)| a <= t && t <= b)
    }

    /// Position, derivatives, radii and colours at `t` (clamped into the domain).
    pub fn eval(&self, t: f64) -> SkeletonSample {
        let t = clamp_parameter(t);
        let basis = self.basis.eval(t, 0);
        let shape = self.shape(t);
        let color = self.inner_colors(t);
        SkeletonSample {
            t,
            point: shape.point,
            d1: shape.d1,
            d2: shape.d2,
            radius: shape.radius,
            radius_d1: shape.radius_d1,
            color,
            outer: [self.outer_from(&basis, 0), self.outer_from(&basis, 1)],
        }
    }

    /// The skeleton point `c(t)`.
    pub fn point(&self, t: f64) -> Point {
        let [x, y, _, _] = self.shape.value(t);
        Point::new(x, y)
    }

    /// `[r_1(t), r_2(t)]`.
    pub fn radius(&self, t: f64) -> [f64; 2] {
        let [_, _, r1, r2] = self.shape.value(t);
        [r1.max(0.0), r2.max(0.0)]
    }

    /// The inner colours of both sides at `t`.
    pub fn inner_colors(&self, t: f64) -> [Rgba; 2] {
        inner_colors_of(&self.color_shape.value(t))
    }

    /// The outer colour of `side` (0 or 1) at `t`.
    ///
    /// Outer colours are optional per control point. The rule for unset entries: blend the set
    /// entries with their basis weights `w_i = N_{i,p}(t)`, renormalised by `W = Σ_{set} w_i`;
    /// where `W < 0.5` (most of the weight sits on unset points) the outer colour is unset. So a
    /// stroke with no outer colours has none anywhere, one with all set blends them exactly like
    /// inner colours, and a run of set points gives a colour that fades in and out with them.
    pub fn outer_color(&self, t: f64, side: usize) -> Option<Rgba> {
        self.outer_from(&self.basis.eval(t, 0), side.min(1))
    }

    /// The unit tangent `T(t) = c'(t)/|c'(t)|`, defined everywhere.
    ///
    /// Where `c'` vanishes (repeated control points, a stroke whose points are all equal) the
    /// tangent is the limit direction along the curve: from the right (`t → t₀⁺`) inside the
    /// domain and from the left at `t = 1`. In order: `±c''/|c''|` (since `c'(t₀ ± h) ≈ ±h c''`),
    /// then the secant to a nearby point, then the chord from the first to the last control point
    /// and finally `(1, 0)`.
    pub fn tangent(&self, t: f64) -> Vec2 {
        let t = clamp_parameter(t);
        let shape = self.shape(t);
        self.tangent_from(t, shape.d1, shape.d2)
    }

    /// The unit normal of side 1: `N1 = (T.y, −T.x)`, on the left of the walking direction as
    /// seen on screen with y pointing down. Side 2's is `−N1`.
    pub fn normal(&self, t: f64) -> Vec2 {
        side_one_normal(self.tangent(t))
    }

    /// The colour at `(t, across)` inside the stroke, where `across` is `−1` on side 1's
    /// envelope, `0` on the skeleton and `+1` on side 2's (the mesh's vertex attribute).
    ///
    /// * [`ColorMode::Linear`]: by position between the envelopes. The fraction from side 1's
    ///   envelope to side 2's is `f = r1 (1 + a) / (r1 + r2)` for `a <= 0` and
    ///   `f = (r1 + a r2) / (r1 + r2)` for `a > 0` (`(1 + a)/2` when both radii are zero), and
    ///   the colour is `(1 − f) colour_1 + f colour_2`.
    /// * [`ColorMode::Radial`]: by distance from the skeleton. With `m` the mean of the two
    ///   colours, `(1 − |a|) m + |a| colour_k`, where `k` is the side `a` points to.
    ///
    /// `t` is clamped into the domain and `across` into `[−1, 1]`; NaN reads as 0.
    pub fn color_at(&self, t: f64, across: f64, mode: ColorMode) -> Rgba {
        let values = self.color_shape.value(t);
        let [c1, c2] = inner_colors_of(&values);
        let across = if across.is_nan() {
            0.0
        } else {
            across.clamp(-1.0, 1.0)
        };
        match mode {
            ColorMode::Linear => {
                let f = linear_fraction([values[8].max(0.0), values[9].max(0.0)], across);
                mix(c1, c2, f)
            }
            ColorMode::Radial => {
                let mean = mix(c1, c2, 0.5);
                let edge = if across < 0.0 { c1 } else { c2 };
                mix(mean, edge, across.abs())
            }
        }
    }

    /// Positions and radii at `t` with their derivatives, from the power form.
    pub(crate) fn shape(&self, t: f64) -> ShapeSample {
        shape_sample(self.shape.eval(t))
    }

    /// [`Skeleton::shape`] at a breakpoint from the knot span on its left (`t → t₀⁻`).
    pub(crate) fn shape_left(&self, t: f64) -> ShapeSample {
        shape_sample(self.shape.eval_left(t))
    }

    /// Derivative lengths at or below this count as zero: `1e-10 (1 + extent)`. Where the
    /// control points repeat, `c'` is exactly zero in real arithmetic but rounding noise in
    /// floating point, so the degenerate cases must be decided against a threshold.
    pub(crate) fn zero_derivative(&self) -> f64 {
        zero_length(self.extent)
    }

    /// The side a degenerate point's limits are taken from: `+1` for `t → t₀⁺` inside the
    /// domain, `−1` for `t → 1⁻` (see [`Skeleton::tangent`]).
    pub(crate) fn limit_side(t: f64) -> f64 {
        if t >= 1.0 {
            -1.0
        } else {
            1.0
        }
    }

    /// The tangent of [`Skeleton::tangent`] from derivatives already evaluated at `t`.
    pub(crate) fn tangent_from(&self, t: f64, d1: Vec2, d2: Vec2) -> Vec2 {
        self.tangent_from_side(t, d1, d2, Skeleton::limit_side(t))
    }

    /// The tangent as the limit from the side `sign` (`+1`: `t → t₀⁺`, `−1`: `t → t₀⁻`), with
    /// `d1`, `d2` evaluated on that side.
    pub(crate) fn tangent_from_side(&self, t: f64, d1: Vec2, d2: Vec2, sign: f64) -> Vec2 {
        let zero = self.zero_derivative();
        let speed = d1.hypot();
        if speed > zero {
            return d1 / speed;
        }
        let curvature_length = d2.hypot();
        if curvature_length > zero {
            return d2 * (sign / curvature_length);
        }
        let here = self.point(t);
        for h in [1e-6, 1e-4, 1e-2, 1e-1, 1.0] {
            for (toward, direction) in [(t + sign * h, sign), (t - sign * h, -sign)] {
                let chord = (self.point(toward) - here) * direction;
                let length = chord.hypot();
                if length > zero && (toward - t).abs() > 0.0 {
                    return chord / length;
                }
            }
        }
        let first = self.positions[0];
        let last = self.positions[self.positions.len() - 1];
        let chord = Vec2::new(last[0] - first[0], last[1] - first[1]);
        let length = chord.hypot();
        if length > 0.0 {
            chord / length
        } else {
            Vec2::new(1.0, 0.0)
        }
    }

    fn outer_from(&self, basis: &BasisValues, side: usize) -> Option<Rgba> {
        let mut sum = [0.0; 4];
        let mut weight = 0.0;
        for (j, &w) in basis.values[0].iter().take(self.degree() + 1).enumerate() {
            if let Some(color) = self.outer[basis.first + j][side] {
                weight += w;
                for (s, c) in sum.iter_mut().zip(color) {
                    *s += w * c;
                }
            }
        }
        blend_set_weights(sum, weight)
    }
}

/// The two inner colours from [`Skeleton`]'s `color_shape` values, clamped into `0..=1`.
fn inner_colors_of(values: &[f64; 10]) -> [Rgba; 2] {
    let side = |k: usize| std::array::from_fn(|j| values[4 * k + j].clamp(0.0, 1.0));
    [side(0), side(1)]
}

fn shape_sample(
    [[x, y, r1, r2], [dx, dy, dr1, dr2], [ddx, ddy, ddr1, ddr2]]: [[f64; 4]; 3],
) -> ShapeSample {
    ShapeSample {
        point: Point::new(x, y),
        d1: Vec2::new(dx, dy),
        d2: Vec2::new(ddx, ddy),
        // Non-negative weights keep the radii >= 0; the max guards against rounding.
        radius: [r1.max(0.0), r2.max(0.0)],
        radius_d1: [dr1, dr2],
        radius_d2: [ddr1, ddr2],
    }
}

/// The length below which a derivative or a distance counts as zero, for a stroke of this
/// extent: `1e-10 (1 + extent)`.
fn zero_length(extent: f64) -> f64 {
    1e-10 * (1.0 + extent)
}

/// The merged parameter intervals of the knot spans whose `degree + 1` control points all lie
/// within `zero` of each other: there the skeleton is one point.
fn stationary_intervals(
    basis: &ClampedBasis,
    positions: &[[f64; 2]],
    zero: f64,
) -> Vec<(f64, f64)> {
    let p = basis.degree();
    let breaks: Vec<f64> = basis.breakpoints().collect();
    let mut intervals: Vec<(f64, f64)> = Vec::new();
    for (j, pair) in breaks.windows(2).enumerate() {
        // Span j is shaped by control points j..=j + p.
        let points = &positions[j..=j + p];
        let [x0, y0] = points[0];
        if points.iter().all(|&[x, y]| (x - x0).hypot(y - y0) <= zero) {
            match intervals.last_mut() {
                Some(last) if last.1 == pair[0] => last.1 = pair[1],
                _ => intervals.push((pair[0], pair[1])),
            }
        }
    }
    intervals
}

/// `max_t max(r_1(t), r_2(t))` over `[0, 1]`: the largest sample of each span, then where the
/// radius's derivative changes sign from positive to negative, its root by bisection.
fn largest_radius(basis: &ClampedBasis, shape: &PowerForm<4>) -> f64 {
    const SAMPLES: usize = 16;
    let breaks: Vec<f64> = basis.breakpoints().collect();
    let radius = |t: f64, k: usize| shape.eval(t)[0][2 + k].max(0.0);
    let slope = |t: f64, k: usize| shape.eval(t)[1][2 + k];
    let mut largest = 0.0f64;
    for pair in breaks.windows(2) {
        let (a, b) = (pair[0], pair[1]);
        for k in 0..2 {
            let at = |i: usize| a + (b - a) * i as f64 / SAMPLES as f64;
            for i in 0..SAMPLES {
                let (mut lo, mut hi) = (at(i), at(i + 1));
                largest = largest.max(radius(lo, k)).max(radius(hi, k));
                if slope(lo, k) > 0.0 && slope(hi, k) < 0.0 {
                    for _ in 0..60 {
                        let mid = 0.5 * (lo + hi);
                        if slope(mid, k) > 0.0 {
                            lo = mid;
                        } else {
                            hi = mid;
                        }
                    }
                    largest = largest.max(radius(0.5 * (lo + hi), k));
                }
            }
        }
    }
    largest
}

/// Side 1's unit normal for a unit tangent: `N1 = (T.y, −T.x)`.
#[inline]
pub fn side_one_normal(tangent: Vec2) -> Vec2 {
    Vec2::new(tangent.y, -tangent.x)
}

/// The outer-colour rule shared by the skeleton and the caps: a weighted blend of the set
/// entries, unset when their weights sum below one half.
pub(crate) fn blend_set_weights(sum: Rgba, weight: f64) -> Option<Rgba> {
    if weight < 0.5 {
        None
    } else {
        Some(sum.map(|v| (v / weight).clamp(0.0, 1.0)))
    }
}

/// The fraction of the way from side 1's envelope to side 2's at `across`, for the linear
/// colour mode (see [`Skeleton::color_at`]).
pub(crate) fn linear_fraction([r1, r2]: [f64; 2], across: f64) -> f64 {
    let total = r1 + r2;
    if total <= 0.0 {
        return 0.5 * (1.0 + across);
    }
    let f = if across <= 0.0 {
        r1 * (1.0 + across)
    } else {
        r1 + across * r2
    };
    (f / total).clamp(0.0, 1.0)
}

/// The `across` at which [`linear_fraction`] is `fraction`: its inverse.
pub(crate) fn across_for_fraction([r1, r2]: [f64; 2], fraction: f64) -> f64 {
    let total = r1 + r2;
    let split = if total > 0.0 { r1 / total } else { 0.5 };
    let fraction = fraction.clamp(0.0, 1.0);
    if fraction <= split && split > 0.0 {
        fraction / split - 1.0
    } else if split < 1.0 {
        (fraction - split) / (1.0 - split)
    } else {
        0.0
    }
}

/// `(1 − f) a + f b`, channel by channel.
pub fn mix(a: Rgba, b: Rgba, f: f64) -> Rgba {
    std::array::from_fn(|i| a[i] + (b[i] - a[i]) * f)
}

fn bounding_extent(positions: &[[f64; 2]], radii: &[[f64; 2]]) -> f64 {
    let mut min = [f64::INFINITY; 2];
    let mut max = [f64::NEG_INFINITY; 2];
    for (p, r) in positions.iter().zip(radii) {
        let grow = r[0].max(r[1]);
        for k in 0..2 {
            min[k] = min[k].min(p[k] - grow);
            max[k] = max[k].max(p[k] + grow);
        }
    }
    let diagonal = (max[0] - min[0]).hypot(max[1] - min[1]);
    if diagonal.is_finite() {
        diagonal
    } else {
        0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::ControlPoint;
    use crate::test_support::stroke;

    /// Red on side 1, blue on side 2.
    fn point(x: f64, y: f64, r: [f64; 2]) -> ControlPoint {
        ControlPoint {
            color: [Color::rgb(255, 0, 0), Color::rgb(0, 0, 255)],
            ..crate::test_support::point(x, y, r)
        }
    }

    fn wavy(degree: usize) -> Stroke {
        stroke(
            vec![
                point(10.0, 20.0, [5.0, 8.0]),
                point(60.0, -30.0, [9.0, 2.0]),
                point(120.0, 40.0, [3.0, 3.0]),
                point(150.0, 10.0, [12.0, 6.0]),
                point(200.0, 60.0, [4.0, 10.0]),
                point(230.0, 0.0, [7.0, 1.0]),
            ],
            degree,
        )
    }

    #[test]
    fn endpoints_interpolate_first_and_last_control_point() {
        for degree in 1..=5 {
            let skeleton = Skeleton::new(&wavy(degree));
            let start = skeleton.eval(0.0);
            let end = skeleton.eval(1.0);
            assert!((start.point - Point::new(10.0, 20.0)).hypot() < 1e-12);
            assert!((end.point - Point::new(230.0, 0.0)).hypot() < 1e-12);
            assert_eq!(start.radius, [5.0, 8.0]);
            assert!((end.radius[0] - 7.0).abs() < 1e-12 && (end.radius[1] - 1.0).abs() < 1e-12);
            // The clamped end tangent is along the first leg of the control polygon.
            let leg = Vec2::new(50.0, -50.0).normalize();
            assert!((skeleton.tangent(0.0) - leg).hypot() < 1e-12);
        }
    }

    #[test]
    fn derivatives_match_finite_differences() {
        let h = 1e-6;
        for degree in 1..=5 {
            let skeleton = Skeleton::new(&wavy(degree));
            for step in 1..50 {
                let t = step as f64 / 50.0 + 0.0013;
                let s = skeleton.eval(t);
                let fd = (skeleton.point(t + h) - skeleton.point(t - h)) / (2.0 * h);
                assert!(
                    (s.d1 - fd).hypot() < 1e-4 * (1.0 + fd.hypot()),
                    "degree {degree} t {t}"
                );
                let fd2 = (skeleton.eval(t + h).d1 - skeleton.eval(t - h).d1) / (2.0 * h);
                assert!(
                    (s.d2 - fd2).hypot() < 1e-3 * (1.0 + fd2.hypot()),
                    "degree {degree} t {t}"
                );
                for side in 0..2 {
                    let fdr =
                        (skeleton.radius(t + h)[side] - skeleton.radius(t - h)[side]) / (2.0 * h);
                    assert!((s.radius_d1[side] - fdr).abs() < 1e-4 * (1.0 + fdr.abs()));
                }
            }
        }
    }

    #[test]
    fn colors_blend_with_the_basis() {
        let mut s = wavy(3);
        s.points[0].color = [Color::rgb(255, 255, 255), Color::rgb(0, 0, 0)];
        let skeleton = Skeleton::new(&s);
        assert_eq!(skeleton.inner_colors(0.0), [[1.0; 4], [0.0, 0.0, 0.0, 1.0]]);
        // Mid-stroke every point is pure red on side 1 except the first, whose weight is zero
        // from the first interior knot on.
        let mid = skeleton.inner_colors(0.5)[0];
        assert!(
            mid.iter()
                .zip([1.0, 0.0, 0.0, 1.0])
                .all(|(a, b)| (a - b).abs() < 1e-12),
            "{mid:?}"
        );
    }

    #[test]
    fn color_at_linear_and_radial() {
        let mut s = stroke(
            vec![
                point(0.0, 0.0, [10.0, 30.0]),
                point(100.0, 0.0, [10.0, 30.0]),
            ],
            1,
        );
        s.points
            .iter_mut()
            .for_each(|p| p.color = [Color::rgb(0, 0, 0), Color::rgb(255, 255, 255)]);
        let skeleton = Skeleton::new(&s);
        let grey = |c: Rgba| c[0];
        // Linear: the skeleton sits a quarter of the way across (r1 = 10 of 40).
        assert!((grey(skeleton.color_at(0.5, 0.0, ColorMode::Linear)) - 0.25).abs() < 1e-12);
        assert!((grey(skeleton.color_at(0.5, -1.0, ColorMode::Linear)) - 0.0).abs() < 1e-12);
        assert!((grey(skeleton.color_at(0.5, 1.0, ColorMode::Linear)) - 1.0).abs() < 1e-12);
        assert!((grey(skeleton.color_at(0.5, 0.5, ColorMode::Linear)) - 25.0 / 40.0).abs() < 1e-12);
        // Radial: the mean on the skeleton, each side's own colour on its envelope.
        assert!((grey(skeleton.color_at(0.5, 0.0, ColorMode::Radial)) - 0.5).abs() < 1e-12);
        assert!((grey(skeleton.color_at(0.5, -1.0, ColorMode::Radial)) - 0.0).abs() < 1e-12);
        assert!((grey(skeleton.color_at(0.5, 0.5, ColorMode::Radial)) - 0.75).abs() < 1e-12);
        assert!(skeleton
            .color_at(f64::NAN, f64::NAN, ColorMode::Radial)
            .iter()
            .all(|v| v.is_finite()));
        for f in [0.0, 0.1, 0.25, 0.6, 1.0] {
            let across = across_for_fraction([10.0, 30.0], f);
            assert!((linear_fraction([10.0, 30.0], across) - f).abs() < 1e-12);
        }
    }

    #[test]
    fn outer_colors_follow_the_set_weight_rule() {
        let mut s = stroke(
            vec![
                point(0.0, 0.0, [1.0; 2]),
                point(10.0, 0.0, [1.0; 2]),
                point(20.0, 0.0, [1.0; 2]),
            ],
            1,
        );
        s.points[0].outer[1] = Some(Color::rgb(255, 255, 255));
        let skeleton = Skeleton::new(&s);
        assert_eq!(skeleton.outer_color(0.0, 1), Some([1.0; 4]));
        // At t = 0.25 the set point has weight 0.5: still set, and unmixed with unset ones.
        assert_eq!(skeleton.outer_color(0.25, 1), Some([1.0; 4]));
        assert_eq!(skeleton.outer_color(0.3, 1), None);
        assert_eq!(skeleton.outer_color(0.0, 0), None);
        assert_eq!(skeleton.eval(0.1).outer, [None, Some([1.0; 4])]);
    }

    #[test]
    fn tangent_survives_repeated_and_equal_points() {
        // Doubled first point: c'(0) = 0, the tangent comes from c''.
        let s = stroke(
            vec![
                point(0.0, 0.0, [1.0; 2]),
                point(0.0, 0.0, [1.0; 2]),
                point(10.0, 10.0, [1.0; 2]),
                point(20.0, 10.0, [1.0; 2]),
            ],
            3,
        );
        let skeleton = Skeleton::new(&s);
        assert!(skeleton.eval(0.0).d1.hypot() < 1e-12);
        let t0 = skeleton.tangent(0.0);
        let t_near = skeleton.tangent(1e-7);
        assert!((t0 - t_near).hypot() < 1e-4, "{t0:?} vs {t_near:?}");
        // All points equal: a defined tangent and normal, never NaN.
        let equal = stroke(vec![point(5.0, 5.0, [2.0; 2]); 4], 3);
        let skeleton = Skeleton::new(&equal);
        for t in [0.0, 0.3, 1.0] {
            let tangent = skeleton.tangent(t);
            assert!((tangent.hypot() - 1.0).abs() < 1e-12);
        }
        // Tripled last point: both derivatives vanish at t = 1; the secant takes over.
        let tripled = stroke(
            vec![
                point(0.0, 0.0, [1.0; 2]),
                point(10.0, 0.0, [1.0; 2]),
                point(10.0, 0.0, [1.0; 2]),
                point(10.0, 0.0, [1.0; 2]),
            ],
            3,
        );
        let tangent = Skeleton::new(&tripled).tangent(1.0);
        assert!(
            (tangent - Vec2::new(1.0, 0.0)).hypot() < 1e-6,
            "{tangent:?}"
        );
    }

    #[test]
    fn side_one_is_on_the_left_on_screen() {
        // Walking right (+x) on a y-down screen, the left is up: negative y.
        let n = side_one_normal(Vec2::new(1.0, 0.0));
        assert_eq!(n, Vec2::new(0.0, -1.0));
    }

    #[test]
    fn invalid_strokes_are_sanitised() {
        let mut s = wavy(3);
        s.degree = 9;
        assert_eq!(Skeleton::new(&s).degree(), 5);
        s.degree = 3;
        // Negative radii are read as 0 (unclamped, the curve of -1s would be -1 throughout).
        let radii: Vec<f64> = s.points.iter().map(|p| p.r[1]).collect();
        for point in &mut s.points {
            point.r[1] = -1.0;
        }
        assert_eq!(Skeleton::new(&s).eval(0.5).radius[1], 0.0);
        for (point, r) in s.points.iter_mut().zip(radii) {
            point.r[1] = r;
        }
        s.points[2].x = f64::NAN;
        let sample = Skeleton::new(&s).eval(0.5);
        assert!(sample.point.x.is_finite());
        s.points.clear();
        assert_eq!(Skeleton::new(&s).eval(0.5).point, Point::ORIGIN);
    }
}
