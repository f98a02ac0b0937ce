//! End caps: the curves that close a stroke at each end (the paper's h¹ and h²).
//!
//! Every cap is a curve `h(s)`, `s ∈ [0, 1]`, from side 1's envelope end (`s = 0`) to side 2's
//! (`s = 1`), going around the outside of the end. It lives in the end's local frame: origin the
//! skeleton end point `c`, `U` the outward unit tangent (`T(1)` at the end, `−T(0)` at the start)
//! and `V = N1` the unit normal toward side 1, with `r1`, `r2` the end radii and
//! `ρ = (r1 + r2)/2` their mean. A point `(u, v)` of the frame is
//! `c + u ρ U + v r_k V`, with `k = 1` for `v > 0` and `k = 2` for `v < 0`.
//!
//! * [`Cap::Round`]: `h(s) = c + ρ(s) (cos θ(s) U + sin θ(s) V)`, with `θ` going linearly from
//!   the angle `θ1 ∈ (0, π)` of side 1's envelope end to the angle `θ2 ∈ (−π, 0)` of side 2's
//!   and `ρ(s) = r1 + (r2 − r1)(3s² − 2s³)` (smoothstep). Since `ρ'(0) = ρ'(1) = 0` the cap is
//!   tangent to the end disks where it meets the envelopes, as the envelopes are: the outline is
//!   G1 there. With `r1 = r2` and the offset outline it is the half circle.
//! * [`Cap::Flat`]: the straight segment between the two envelope ends.
//! * [`Cap::Point`]: the tip `c + length ρ U`, joined to both envelope ends by straight segments
//!   (`s = 1/2` at the tip).
//! * [`Cap::Custom`]: the clamped uniform B-spline of degree `min(3, n − 1)` whose `n` control
//!   points are side 1's envelope end, the given `(u, v)` points mapped through the frame, and
//!   side 2's envelope end. Since `V` points to side 1 at both ends, the same points give mirror
//!   images at the two ends, and the cap always runs from side 1 to side 2 going outward.

use kurbo::{Point, Vec2};

use crate::bspline::BSplineCurve;
use crate::envelope::CrossSection;
use crate::scene::{Cap, OutlineMode};
use crate::skeleton::{across_for_fraction, Skeleton};

/// Which end of a stroke.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum End {
    /// `t = 0`, the first control point.
    Start,
    /// `t = 1`, the last control point.
    End,
}

impl End {
    /// The skeleton parameter of this end.
    pub fn t(self) -> f64 {
        match self {
            End::Start => 0.0,
            End::End => 1.0,
        }
    }
}

/// An end's local frame (`docs/FORMAT.md`, Caps): origin the skeleton end `c`, `U` the outward
/// unit tangent, `V` the unit normal toward side 1, `r1`, `r2` the end radii and `ρ` their mean.
/// The frame point `(u, v)` is `c + u ρ U + v r1 V` for `v > 0` and `c + u ρ U + v r2 V`
/// otherwise.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CapFrame {
    pub center: Point,
    pub outward: Vec2,
    pub toward_side_one: Vec2,
    pub radius: [f64; 2],
}

impl CapFrame {
    /// The canvas point of frame coordinates `(u, v)`.
    pub fn point(&self, u: f64, v: f64) -> Point {
        let [r1, r2] = self.radius;
        let across = if v > 0.0 { v * r1 } else { v * r2 };
        self.center + self.outward * (u * 0.5 * (r1 + r2)) + self.toward_side_one * across
    }

    /// The frame coordinates `(u, v)` of canvas point `p`, the inverse of [`CapFrame::point`]
    /// (`U` and `V` are orthonormal). `None` where the frame cannot measure it: a mean radius
    /// of zero, or `p` off the skeleton's line on a side whose radius is zero.
    pub fn coordinates(&self, p: Point) -> Option<[f64; 2]> {
        let d = p - self.center;
        let [r1, r2] = self.radius;
        let mean = 0.5 * (r1 + r2);
        let along = d.dot(self.outward);
        let across = d.dot(self.toward_side_one);
        let v = match across {
            a if a > 0.0 => (r1 > 0.0).then(|| a / r1)?,
            a if a < 0.0 => (r2 > 0.0).then(|| a / r2)?,
            _ => 0.0,
        };
        (mean > 0.0 && v.is_finite()).then(|| [along / mean, v])
    }
}

/// One end's cap as a curve from side 1's envelope end to side 2's.
#[derive(Clone, Debug, PartialEq)]
pub struct CapCurve {
    pub end: End,
    /// The skeleton end point `c`, the apex of the cap's triangle fan.
    pub center: Point,
    /// The outward unit tangent `U`.
    pub outward: Vec2,
    /// The unit normal toward side 1, `V`.
    pub toward_side_one: Vec2,
    /// The end radii `[r1, r2]`.
    pub radius: [f64; 2],
    shape: CapShape,
}

#[derive(Clone, Debug, PartialEq)]
enum CapShape {
    Round {
        angle: [f64; 2],
    },
    /// Straight segments through these points, evenly spread over `s`.
    Polyline(Vec<Point>),
    Spline(BSplineCurve),
}

impl CapCurve {
    /// The cap `cap` at `end` of `skeleton`, with envelopes computed in `mode`.
    pub fn new(skeleton: &Skeleton, end: End, cap: &Cap, mode: OutlineMode) -> CapCurve {
        let section = skeleton.cross_section(end.t(), mode);
        CapCurve::from_section(&section, end, cap)
    }

    pub(crate) fn from_section(section: &CrossSection, end: End, cap: &Cap) -> CapCurve {
        let outward = match end {
            End::Start => -section.tangent,
            End::End => section.tangent,
        };
        let toward_side_one = section.normal;
        let [e1, e2] = section.envelope;
        let frame = CapFrame {
            center: section.point,
            outward,
            toward_side_one,
            radius: section.radius,
        };
        let local = |u: f64, v: f64| frame.point(u, v);
        let shape = match cap {
            Cap::Round => {
                let angle = [0, 1].map(|k| {
                    let d = section.direction[k];
                    d.dot(toward_side_one).atan2(d.dot(outward))
                });
                CapShape::Round { angle }
            }
            Cap::Flat => CapShape::Polyline(vec![e1, e2]),
            Cap::Point { length } => {
                let length = if length.is_finite() { *length } else { 0.0 };
                CapShape::Polyline(vec![e1, local(length, 0.0), e2])
            }
            Cap::Custom { points } => {
                let mut control = Vec::with_capacity(points.len() + 2);
                control.push(e1);
                control.extend(
                    points
                        .iter()
                        .filter(|p| p.iter().all(|v| v.is_finite()))
                        .map(|&[u, v]| local(u, v)),
                );
                control.push(e2);
                let degree = 3.min(control.len() - 1);
                CapShape::Spline(BSplineCurve::new(control, degree))
            }
        };
        CapCurve {
            end,
            center: section.point,
            outward,
            toward_side_one,
            radius: section.radius,
            shape,
        }
    }

    /// The end's local frame, in which a custom cap's points are given.
    pub fn frame(&self) -> CapFrame {
        CapFrame {
            center: self.center,
            outward: self.outward,
            toward_side_one: self.toward_side_one,
            radius: self.radius,
        }
    }

    /// The cap point at `s ∈ [0, 1]` (clamped): side 1's envelope end at 0, side 2's at 1.
    pub fn eval(&self, s: f64) -> Point {
        let s = crate::bspline::clamp_parameter(s);
        match &self.shape {
            CapShape::Round { angle: [a1, a2] } => {
                let [r1, r2] = self.radius;
                let smooth = s * s * (3.0 - 2.0 * s);
                let rho = r1 + (r2 - r1) * smooth;
                let theta = a1 + (a2 - a1) * s;
                let (sin, cos) = theta.sin_cos();
                self.center + (self.outward * cos + self.toward_side_one * sin) * rho
            }
            CapShape::Polyline(points) => {
                let segments = (points.len() - 1) as f64;
                let x = s * segments;
                let k = (x.floor() as usize).min(points.len() - 2);
                points[k].lerp(points[k + 1], x - k as f64)
            }
            CapShape::Spline(curve) => curve.eval(s),
        }
    }

    /// Parameters the flattening must start from: the corners of polyline caps, the knots of
    /// spline caps, quarter turns of round caps.
    pub fn breakpoints(&self) -> Vec<f64> {
        match &self.shape {
            CapShape::Round { .. } => vec![0.0, 0.25, 0.5, 0.75, 1.0],
            CapShape::Polyline(points) => {
                let segments = points.len() - 1;
                (0..=segments).map(|k| k as f64 / segments as f64).collect()
            }
            CapShape::Spline(curve) => {
                let knots: Vec<f64> = curve.basis().breakpoints().collect();
                let mut out = Vec::with_capacity(knots.len() * 4);
                for pair in knots.windows(2) {
                    for k in 0..4 {
                        out.push(pair[0] + (pair[1] - pair[0]) * k as f64 / 4.0);
                    }
                }
                out.push(1.0);
                out
            }
        }
    }

    /// Whether the cap is made of straight segments between its breakpoints.
    pub fn is_polyline(&self) -> bool {
        matches!(self.shape, CapShape::Polyline(_))
    }

    /// The mesh attribute `across` at `s`: from −1 at side 1 to +1 at side 2, placed so that
    /// [`Skeleton::color_at`] in the linear mode gives `(1 − s) colour_1 + s colour_2`, the
    /// outline's inner colour along the cap.
    pub fn across(&self, s: f64) -> f64 {
        across_for_fraction(self.radius, s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::ControlPoint;
    use crate::test_support::{point, stroke};

    fn skeleton(r_end: [f64; 2], degree: usize) -> Skeleton {
        let mut points: Vec<ControlPoint> =
            [(0.0, 0.0), (40.0, 30.0), (90.0, -20.0), (140.0, 10.0)]
                .iter()
                .map(|&(x, y)| point(x, y, r_end))
                .collect();
        points[0].r = [6.0, 14.0];
        Skeleton::new(&stroke(points, degree))
    }

    #[test]
    fn every_cap_runs_from_side_one_to_side_two() {
        let skeleton = skeleton([10.0, 4.0], 3);
        let caps = [
            Cap::Round,
            Cap::Flat,
            Cap::Point { length: 2.0 },
            Cap::Custom {
                points: vec![[1.0, 0.5], [1.5, 0.0], [1.0, -0.5]],
            },
        ];
        for mode in [OutlineMode::Exact, OutlineMode::Offset] {
            for end in [End::Start, End::End] {
                let section = skeleton.cross_section(end.t(), mode);
                for cap in &caps {
                    let curve = CapCurve::new(&skeleton, end, cap, mode);
                    assert!(
                        (curve.eval(0.0) - section.envelope[0]).hypot() < 1e-9,
                        "{cap:?} {end:?}"
                    );
                    assert!(
                        (curve.eval(1.0) - section.envelope[1]).hypot() < 1e-9,
                        "{cap:?} {end:?}"
                    );
                    // Going outward: the middle of a curved or pointed cap is beyond the end.
                    if *cap != Cap::Flat {
                        let middle = curve.eval(0.5) - curve.center;
                        assert!(middle.dot(curve.outward) > 0.0, "{cap:?} {end:?}");
                    }
                }
            }
        }
    }

    #[test]
    fn frame_coordinates_invert_frame_points_and_place_the_custom_cap() {
        let skeleton = skeleton([10.0, 4.0], 3);
        let points = vec![[1.2, 1.4], [2.2, 0.0], [1.2, -1.4]];
        for end in [End::Start, End::End] {
            let cap = Cap::Custom {
                points: points.clone(),
            };
            let curve = CapCurve::new(&skeleton, end, &cap, OutlineMode::Exact);
            let frame = curve.frame();
            for &[u, v] in &points {
                let p = frame.point(u, v);
                let [u2, v2] = frame.coordinates(p).unwrap();
                assert!((u2 - u).abs() < 1e-12 && (v2 - v).abs() < 1e-12, "{end:?}");
            }
            // A one-point cap runs through e1, the point, e2: its middle is the point.
            let one = Cap::Custom {
                points: vec![[2.0, 0.0]],
            };
            let curve = CapCurve::new(&skeleton, end, &one, OutlineMode::Exact);
            let tip = frame.point(2.0, 0.0);
            let middle = curve.eval(0.5);
            let e = (curve.eval(0.0).to_vec2() + curve.eval(1.0).to_vec2()) * 0.25
                + tip.to_vec2() * 0.5;
            assert!((middle.to_vec2() - e).hypot() < 1e-9, "{end:?}");
        }
        let flat = CapFrame {
            center: Point::ZERO,
            outward: Vec2::new(1.0, 0.0),
            toward_side_one: Vec2::new(0.0, -1.0),
            radius: [0.0, 0.0],
        };
        assert_eq!(flat.coordinates(Point::new(1.0, 1.0)), None);
    }

    #[test]
    fn round_cap_with_equal_radii_is_a_half_circle() {
        let skeleton = skeleton([7.0, 7.0], 3);
        let curve = CapCurve::new(&skeleton, End::End, &Cap::Round, OutlineMode::Offset);
        for k in 0..=20 {
            let s = k as f64 / 20.0;
            assert!(((curve.eval(s) - curve.center).hypot() - 7.0).abs() < 1e-9);
        }
        let tip = curve.eval(0.5);
        assert!((tip - (curve.center + curve.outward * 7.0)).hypot() < 1e-9);
    }

    #[test]
    fn round_cap_is_tangent_to_the_envelopes() {
        // Unequal end radii: the cap meets each envelope along that envelope's direction.
        let skeleton = skeleton([12.0, 3.0], 3);
        let h = 1e-6;
        for end in [End::Start, End::End] {
            let curve = CapCurve::new(&skeleton, end, &Cap::Round, OutlineMode::Exact);
            for (k, s) in [(0usize, 0.0f64), (1, 1.0)] {
                let side = [crate::Side::One, crate::Side::Two][k];
                let cap_dir = (curve.eval((s - h).abs()) - curve.eval(s)).normalize();
                let t = end.t();
                let inward = if t == 0.0 { h } else { t - h };
                let envelope_dir = (skeleton.envelope_point(inward, side, OutlineMode::Exact)
                    - skeleton.envelope_point(t, side, OutlineMode::Exact))
                .normalize();
                // Both leave the junction along the same line, in opposite directions.
                assert!(
                    cap_dir.cross(envelope_dir).abs() < 1e-3,
                    "{end:?} side {k}: {cap_dir:?} {envelope_dir:?}"
                );
                assert!(cap_dir.dot(envelope_dir) < 0.0);
            }
        }
    }

    #[test]
    fn point_cap_tip_and_custom_cap_frame() {
        let skeleton = skeleton([10.0, 4.0], 3);
        let curve = CapCurve::new(
            &skeleton,
            End::End,
            &Cap::Point { length: 1.5 },
            OutlineMode::Offset,
        );
        let expected = skeleton.point(1.0) + skeleton.tangent(1.0) * (1.5 * 7.0);
        assert!((curve.eval(0.5) - expected).hypot() < 1e-9);
        // At the start the tip is behind the first point.
        let start = CapCurve::new(
            &skeleton,
            End::Start,
            &Cap::Point { length: 1.0 },
            OutlineMode::Offset,
        );
        let behind = skeleton.point(0.0) - skeleton.tangent(0.0) * 10.0;
        assert!((start.eval(0.5) - behind).hypot() < 1e-9);
        // A quadratic custom cap through (2, 0): control points e1, c + 2ρU, e2, so its middle is
        // (e1 + 2(c + 2ρU) + e2)/4 = c + ρU + (r1 − r2)/4 V with the offset envelopes.
        for end in [End::Start, End::End] {
            let custom = CapCurve::new(
                &skeleton,
                end,
                &Cap::Custom {
                    points: vec![[2.0, 0.0]],
                },
                OutlineMode::Offset,
            );
            let [r1, r2] = custom.radius;
            let expected = custom.center
                + custom.outward * (0.5 * (r1 + r2))
                + custom.toward_side_one * (0.25 * (r1 - r2));
            assert!((custom.eval(0.5) - expected).hypot() < 1e-9, "{end:?}");
        }
    }

    #[test]
    fn caps_follow_the_stroke_when_it_moves() {
        // Rotating and translating the control points moves every cap point the same way.
        let base = skeleton([10.0, 4.0], 3);
        let (sin, cos) = 0.7f64.sin_cos();
        let shift = Vec2::new(35.0, -12.0);
        let motion = |p: Point| Point::new(p.x * cos - p.y * sin, p.x * sin + p.y * cos) + shift;
        let points = base
            .control_points()
            .enumerate()
            .map(|(i, p)| {
                let q = motion(p);
                let r = if i == 0 { [6.0, 14.0] } else { [10.0, 4.0] };
                point(q.x, q.y, r)
            })
            .collect();
        let moved = Skeleton::new(&stroke(points, 3));
        let custom = Cap::Custom {
            points: vec![[0.5, 1.2], [1.4, 0.2], [0.3, -0.8]],
        };
        for cap in [Cap::Round, Cap::Point { length: 1.3 }, custom] {
            for end in [End::Start, End::End] {
                let a = CapCurve::new(&base, end, &cap, OutlineMode::Exact);
                let b = CapCurve::new(&moved, end, &cap, OutlineMode::Exact);
                for k in 0..=10 {
                    let s = k as f64 / 10.0;
                    assert!(
                        (motion(a.eval(s)) - b.eval(s)).hypot() < 1e-9,
                        "{cap:?} {end:?} s={s}"
                    );
                }
            }
        }
    }

    #[test]
    fn across_spans_minus_one_to_one() {
        let skeleton = skeleton([10.0, 4.0], 3);
        let curve = CapCurve::new(&skeleton, End::End, &Cap::Round, OutlineMode::Exact);
        assert!((curve.across(0.0) + 1.0).abs() < 1e-12);
        assert!((curve.across(1.0) - 1.0).abs() < 1e-12);
        assert!(curve.across(10.0 / 14.0).abs() < 1e-12);
    }
}
