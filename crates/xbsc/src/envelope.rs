//! The two envelopes of a stroke: one curve per side, bounding the family of that side's disks.
//!
//! With `T` the unit tangent of the skeleton `c(t)` and `N1 = (T.y, −T.x)` side 1's unit normal
//! (on the left of the walking direction as seen on screen, y pointing down; side 2 uses `−N1`),
//! the exact envelope of the disks `{ |x − c(t)| <= r_k(t) }` is
//!
//! ```text
//! e_k(t) = c + r_k ( −q_k T ± sqrt(1 − q_k²) N1 ),     q_k = r_k' / |c'|        (+ for side 1)
//! ```
//!
//! the classic envelope of a circle family: the characteristic point where
//! `(x − c)·c' + r r' = 0` (the derivative in `t` of `|x − c|² − r²`). It satisfies
//! `|e_k − c| = r_k`, and `e_k'` is perpendicular to `e_k − c`, so the envelope is tangent to
//! every disk it touches. See Kim et al., "Disk B-spline curves" / Seah et al. (DBSC), and for
//! the offset-curve background Farouki & Neff, "Analytic properties of plane offset curves"
//! (CAGD 7, 1990).
//!
//! Where `|r_k'| >= |c'|` a disk contains its neighbour and the family has no envelope. There
//! `q_k` is clamped to `±MAX_RADIUS_SLOPE`, which keeps `e_k` continuous in `t`, on the disk,
//! and never NaN; the point then sits about 8° off the tangent.
//!
//! Where `c' = 0` (repeated control points; "zero" is `|c'| <= 1e-10 (1 + extent)`, since
//! rounding leaves noise of about 1e-13 there) the tangent is the limit direction of
//! [`Skeleton::tangent`] and `q_k` is the limit of `r_k'/|c'|` from the same side `σ` (`+1`
//! for `t → t₀⁺`, `−1` at `t = 1`), clamped as above:
//!
//! * `r_k' ≠ 0`: `q_k → ±∞`, so `q_k = ±MAX_RADIUS_SLOPE` by the sign of `r_k'`;
//! * `r_k' = 0` too (within the same threshold, e.g. the last two control points equal in
//!   position *and* radius): with `c'(t₀ + σh) ≈ σh c''` and `r'(t₀ + σh) ≈ σh r''`,
//!   L'Hôpital gives `q_k = σ r_k''/|c''|`; `±MAX_RADIUS_SLOPE` by the sign of `σ r_k''` when
//!   `c''` vanishes too, and 0 when `r_k''` does as well.
//!
//! Taking the ratio of the two rounding noises instead put the end's envelope point anywhere
//! between `q = −0.99` and `+0.99`, and made the areas jump by tens of square pixels under a
//! 0.02 % change of the radii. The limit itself is discontinuous in the data where `r_k'`
//! crosses zero at a stationary end (any `r_k' ≠ 0` gives `±0.99`): that is the exact
//! envelope's own behaviour (a disk family with `|r'| > |c'|` has none), not a sampling effect.
//!
//! Where the skeleton stands still over whole knot spans (a run of `degree + 1` coincident
//! control points, [`Skeleton::stationary_interval`]) its disks are concentric and no envelope
//! exists at all: the cross-section there is a round joint, turning from the one-sided limit
//! before the run to the one after it (`turn_between`). A skeleton that stands still
//! everywhere is a dot ([`Skeleton::dot_radius`]): the disk of its largest radius.
//!
//! [`OutlineMode::Offset`] is the plain normal offset `c ± r_k N1` (`q_k = 0`).

use kurbo::{Point, Vec2};

use crate::scene::OutlineMode;
use crate::skeleton::{side_one_normal, ShapeSample, Skeleton};

/// The largest `|q| = |r'|/|c'|` the exact envelope uses (see the module docs).
pub const MAX_RADIUS_SLOPE: f64 = 0.99;

/// One side of a stroke.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Side {
    /// Side 1: on the left when walking from the first control point to the last, on screen.
    One,
    /// Side 2: on the right.
    Two,
}

impl Side {
    pub const BOTH: [Side; 2] = [Side::One, Side::Two];

    /// 0 for side 1, 1 for side 2: the index into `r`, `color` and `outer`.
    pub fn index(self) -> usize {
        match self {
            Side::One => 0,
            Side::Two => 1,
        }
    }

    /// The sign of this side's normal relative to `N1`: `+1` for side 1, `−1` for side 2.
    pub fn normal_sign(self) -> f64 {
        match self {
            Side::One => 1.0,
            Side::Two => -1.0,
        }
    }
}

/// The skeleton and both envelopes at one parameter.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CrossSection {
    pub t: f64,
    /// The skeleton point `c(t)`.
    pub point: Point,
    /// The unit tangent `T(t)`.
    pub tangent: Vec2,
    /// Side 1's unit normal `N1 = (T.y, −T.x)`.
    pub normal: Vec2,
    pub radius: [f64; 2],
    /// For each side, the unit vector from `c` toward its envelope point.
    pub direction: [Vec2; 2],
    /// `[e_1(t), e_2(t)]`.
    pub envelope: [Point; 2],
}

impl Skeleton {
    /// The skeleton, tangent frame and both envelope points at `t`, for `mode`.
    pub fn cross_section(&self, t: f64, mode: OutlineMode) -> CrossSection {
        let t = crate::bspline::clamp_parameter(t);
        let shape = self.shape(t);
        self.cross_section_from(t, &shape, mode)
    }

    /// The envelope point of `side` at `t` (see the module docs for the formula).
    pub fn envelope_point(&self, t: f64, side: Side, mode: OutlineMode) -> Point {
        self.cross_section(t, mode).envelope[side.index()]
    }

    pub(crate) fn cross_section_from(
        &self,
        t: f64,
        shape: &ShapeSample,
        mode: OutlineMode,
    ) -> CrossSection {
        if let Some(radius) = self.dot_radius() {
            return self.dot_section(t, radius);
        }
        if let Some(interval) = self.stationary_interval(t) {
            return self.joint_section(t, shape, interval, mode);
        }
        self.sided_section(t, shape, mode, Skeleton::limit_side(t))
    }

    /// The cross-section of a dot (see [`Skeleton::dot_radius`]): the same at every `t`, both
    /// radii `R`, the envelope points straight across the tangent, so that two round caps make
    /// the circle.
    fn dot_section(&self, t: f64, radius: f64) -> CrossSection {
        let point = self.point(0.0);
        let tangent = self.tangent(0.0);
        let normal = side_one_normal(tangent);
        let direction = [normal, -normal];
        CrossSection {
            t,
            point,
            tangent,
            normal,
            radius: [radius; 2],
            direction,
            envelope: direction.map(|d| point + d * radius),
        }
    }

    /// The cross-section at `t` inside `[a, b]`, an interval where the skeleton stands still
    /// (a run of coincident control points). Its disks are concentric, so no envelope exists;
    /// the cross-section turns instead from the one-sided limit at `a` (from the left) to the
    /// one at `b` (from the right), both the frame and each side's direction by the fraction
    /// `s = (t − a)/(b − a)` of their angles, at the blended radius: a round joint, so the
    /// outline runs on with no gap and no spike. At an end of the stroke the other side's
    /// limit is held.
    fn joint_section(
        &self,
        t: f64,
        shape: &ShapeSample,
        (a, b): (f64, f64),
        mode: OutlineMode,
    ) -> CrossSection {
        let incoming = (a > 0.0).then(|| self.sided_section(a, &self.shape_left(a), mode, -1.0));
        let outgoing = (b < 1.0).then(|| self.sided_section(b, &self.shape(b), mode, 1.0));
        let (from, to) = match (incoming, outgoing) {
            (Some(from), Some(to)) => (from, to),
            (Some(only), None) | (None, Some(only)) => (only, only),
            // A dot, handled before.
            (None, None) => return self.dot_section(t, shape.radius[0].max(shape.radius[1])),
        };
        let s = if b > a {
            ((t - a) / (b - a)).clamp(0.0, 1.0)
        } else {
            0.0
        };
        turn_between(&from, &to, s, t, shape.point, shape.radius)
    }

    /// The cross-section at `t` from the side `t → t₀⁻`: the end of the knot span on the left
    /// of a breakpoint. The same as [`Skeleton::cross_section`] except at a corner (a
    /// breakpoint where the tangent jumps, as at every bend of a degree-1 stroke).
    pub(crate) fn cross_section_left(&self, t: f64, mode: OutlineMode) -> CrossSection {
        let t = crate::bspline::clamp_parameter(t);
        if self.dot_radius().is_some() || self.stationary_interval(t).is_some() {
            return self.cross_section(t, mode);
        }
        self.sided_section(t, &self.shape_left(t), mode, -1.0)
    }

    /// The plain cross-section, with the limits at a point where `c' = 0` taken from the side
    /// `sign` (`+1`: `t → t₀⁺`, `−1`: `t → t₀⁻`), `shape` evaluated on that side.
    fn sided_section(
        &self,
        t: f64,
        shape: &ShapeSample,
        mode: OutlineMode,
        sign: f64,
    ) -> CrossSection {
        let tangent = self.tangent_from_side(t, shape.d1, shape.d2, sign);
        let normal = side_one_normal(tangent);
        let zero = self.zero_derivative();
        let direction = Side::BOTH.map(|side| {
            let q = match mode {
                OutlineMode::Offset => 0.0,
                OutlineMode::Exact => radius_slope(shape, side.index(), zero, sign),
            };
            let across = (1.0 - q * q).sqrt();
            tangent * -q + normal * (side.normal_sign() * across)
        });
        let envelope = [0, 1].map(|k| shape.point + direction[k] * shape.radius[k]);
        CrossSection {
            t,
            point: shape.point,
            tangent,
            normal,
            radius: shape.radius,
            direction,
            envelope,
        }
    }
}

/// The cross-section the fraction `s` of the way from `from` to `to`, turning about `point`:
/// the frame by `s` of the angle from `from`'s tangent to `to`'s, and each side's direction
/// by `s` of the way between its angles in the two frames (in the frame `(T, N1)` side 1's
/// angle is in `(0, π)` and side 2's in `(−π, 0)`, so neither wraps), at `radius`. The one
/// rule of the round joints: a stationary interval ([`Skeleton::stationary_interval`]) and a
/// corner of the tessellation.
pub(crate) fn turn_between(
    from: &CrossSection,
    to: &CrossSection,
    s: f64,
    t: f64,
    point: Point,
    radius: [f64; 2],
) -> CrossSection {
    let turn = frame_turn(from, to);
    let (sin, cos) = (s * turn).sin_cos();
    let v = from.tangent;
    let tangent = Vec2::new(v.x * cos - v.y * sin, v.x * sin + v.y * cos);
    let normal = side_one_normal(tangent);
    let direction = [0, 1].map(|k| {
        let (start, end) = (frame_angle(from, k), frame_angle(to, k));
        let angle = start + s * (end - start);
        tangent * angle.cos() + normal * angle.sin()
    });
    CrossSection {
        t,
        point,
        tangent,
        normal,
        radius,
        direction,
        envelope: [0, 1].map(|k| point + direction[k] * radius[k]),
    }
}

/// The largest angle, in radians, between `from`'s and `to`'s directions of either side
/// measured as [`turn_between`] turns them.
pub(crate) fn joint_angle(from: &CrossSection, to: &CrossSection) -> f64 {
    let turn = frame_turn(from, to);
    (0..2)
        .map(|k| (turn + frame_angle(to, k) - frame_angle(from, k)).abs())
        .fold(0.0, f64::max)
}

/// The angle of side `k`'s direction in the frame `(T, N1)`: the direction is
/// `T cos α + N1 sin α`.
fn frame_angle(section: &CrossSection, k: usize) -> f64 {
    let d = section.direction[k];
    d.dot(section.normal).atan2(d.dot(section.tangent))
}

/// The signed angle from `from`'s tangent to `to`'s, in `(−π, π]`.
fn frame_turn(from: &CrossSection, to: &CrossSection) -> f64 {
    from.tangent
        .cross(to.tangent)
        .atan2(from.tangent.dot(to.tangent))
}

/// `q = r_k'/|c'|` clamped to `±MAX_RADIUS_SLOPE`; where `|c'| <= zero`, its one-sided limit
/// (see the module docs).
fn radius_slope(shape: &ShapeSample, k: usize, zero: f64, sign: f64) -> f64 {
    let clamp = |q: f64| {
        if q.is_nan() {
            0.0
        } else {
            q.clamp(-MAX_RADIUS_SLOPE, MAX_RADIUS_SLOPE)
        }
    };
    let speed = shape.d1.hypot();
    if speed > zero {
        return clamp(shape.radius_d1[k] / speed);
    }
    let radius_d1 = shape.radius_d1[k];
    if radius_d1.abs() > zero {
        return MAX_RADIUS_SLOPE.copysign(radius_d1);
    }
    let radius_d2 = sign * shape.radius_d2[k];
    let curvature_length = shape.d2.hypot();
    if curvature_length > zero {
        clamp(radius_d2 / curvature_length)
    } else if radius_d2.abs() > zero {
        MAX_RADIUS_SLOPE.copysign(radius_d2)
    } else {
        0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::Stroke;
    use crate::test_support::point;

    fn stroke(points: &[(f64, f64, f64, f64)], degree: usize) -> Stroke {
        let points = points
            .iter()
            .map(|&(x, y, r1, r2)| point(x, y, [r1, r2]))
            .collect();
        crate::test_support::stroke(points, degree)
    }

    fn wavy() -> Skeleton {
        Skeleton::new(&stroke(
            &[
                (0.0, 0.0, 5.0, 10.0),
                (50.0, -40.0, 15.0, 4.0),
                (110.0, 30.0, 8.0, 8.0),
                (170.0, -10.0, 20.0, 2.0),
                (220.0, 20.0, 6.0, 12.0),
            ],
            3,
        ))
    }

    #[test]
    fn envelope_points_lie_at_their_radius() {
        let skeleton = wavy();
        for mode in [OutlineMode::Exact, OutlineMode::Offset] {
            for step in 0..=100 {
                let t = step as f64 / 100.0;
                let section = skeleton.cross_section(t, mode);
                for side in Side::BOTH {
                    let k = side.index();
                    let distance = (section.envelope[k] - section.point).hypot();
                    assert!(
                        (distance - section.radius[k]).abs() < 1e-9,
                        "t={t} side={k}"
                    );
                    assert_eq!(skeleton.envelope_point(t, side, mode), section.envelope[k]);
                }
            }
        }
    }

    #[test]
    fn exact_envelope_is_tangent_to_the_disks() {
        let skeleton = wavy();
        let h = 1e-6;
        for step in 1..100 {
            let t = step as f64 / 100.0 + 0.001;
            for side in Side::BOTH {
                let e = skeleton.envelope_point(t, side, OutlineMode::Exact);
                let de = (skeleton.envelope_point(t + h, side, OutlineMode::Exact)
                    - skeleton.envelope_point(t - h, side, OutlineMode::Exact))
                    / (2.0 * h);
                let radial = e - skeleton.point(t);
                let cosine = de.dot(radial) / (de.hypot() * radial.hypot());
                assert!(cosine.abs() < 1e-4, "t={t} {side:?}: cos {cosine}");
            }
        }
    }

    #[test]
    fn side_one_is_on_the_left() {
        // Left to right on screen: side 1 is above (smaller y), side 2 below.
        let skeleton = Skeleton::new(&stroke(&[(0.0, 0.0, 3.0, 4.0), (100.0, 0.0, 3.0, 4.0)], 1));
        let e1 = skeleton.envelope_point(0.5, Side::One, OutlineMode::Exact);
        let e2 = skeleton.envelope_point(0.5, Side::Two, OutlineMode::Exact);
        assert!((e1 - Point::new(50.0, -3.0)).hypot() < 1e-12, "{e1:?}");
        assert!((e2 - Point::new(50.0, 4.0)).hypot() < 1e-12, "{e2:?}");
        // On a curved skeleton, side 1 is on the left of the tangent: cross(T, e1 − c) < 0 in
        // y-down coordinates, i.e. e1 − c has a positive component along N1.
        let skeleton = wavy();
        for step in 0..=20 {
            let section = skeleton.cross_section(step as f64 / 20.0, OutlineMode::Exact);
            assert!(section.direction[0].dot(section.normal) > 0.0);
            assert!(section.direction[1].dot(section.normal) < 0.0);
            let cross = section.tangent.cross(section.envelope[0] - section.point);
            assert!(cross < 0.0);
        }
    }

    #[test]
    fn growing_radius_tilts_the_exact_envelope_backward() {
        // r grows by 10 over a length of 100: q = 0.1, so e = c + r(−0.1 T + sqrt(0.99) N1).
        let skeleton = Skeleton::new(&stroke(
            &[(0.0, 0.0, 10.0, 10.0), (100.0, 0.0, 20.0, 20.0)],
            1,
        ));
        let section = skeleton.cross_section(0.5, OutlineMode::Exact);
        let expected = Vec2::new(-0.1, -(0.99f64).sqrt());
        assert!((section.direction[0] - expected).hypot() < 1e-12);
    }

    #[test]
    fn no_envelope_region_is_clamped_and_finite() {
        // The radius grows faster than the skeleton moves: |r'| > |c'|.
        let skeleton = Skeleton::new(&stroke(&[(0.0, 0.0, 0.0, 0.0), (1.0, 0.0, 50.0, 50.0)], 1));
        let section = skeleton.cross_section(0.5, OutlineMode::Exact);
        assert!((section.direction[0].dot(section.tangent) + MAX_RADIUS_SLOPE).abs() < 1e-12);
        // All points equal with different radii: c' = 0 everywhere.
        let skeleton = Skeleton::new(&stroke(
            &[
                (3.0, 3.0, 1.0, 2.0),
                (3.0, 3.0, 5.0, 0.0),
                (3.0, 3.0, 0.0, 0.0),
            ],
            2,
        ));
        for step in 0..=10 {
            let section = skeleton.cross_section(step as f64 / 10.0, OutlineMode::Exact);
            for e in section.envelope {
                assert!(e.x.is_finite() && e.y.is_finite());
            }
        }
    }
}
