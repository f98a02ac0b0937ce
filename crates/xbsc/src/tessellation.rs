//! Adaptive sampling of a stroke: the parameters at which the outline and the mesh are built.
//!
//! The skeleton and both envelopes are sampled at the same parameters, chosen by subdividing
//! parameter intervals until the chord deviation of all three curves is below the tolerance:
//! an interval `[a, b]` is accepted when, for each curve `x`, the distance from `x((a+b)/2)` to
//! the segment `x(a) x(b)` is at most `tolerance`. Subdivision starts from four intervals per
//! knot span (one for degree 1, where every curve is straight within a span), so that an
//! S-shaped piece whose midpoint happens to lie on its chord is not missed, and stops at
//! [`MAX_DEPTH`] halvings (or [`MAX_SAMPLES`] samples). Each cap is flattened the same way over its own parameter.
//!
//! The tolerance is in canvas pixels; [`GeometryOptions::DEFAULT`](crate::GeometryOptions)
//! is 0.1 px. The sample count grows like `1/sqrt(tolerance)`.

use kurbo::Point;

use crate::cap::{CapCurve, End};
use crate::envelope::{joint_angle, turn_between, CrossSection};
use crate::scene::OutlineMode;
use crate::skeleton::Skeleton;

/// The most times an initial interval is halved.
pub const MAX_DEPTH: u32 = 16;

/// The most samples one flattened curve gets: past it, intervals are accepted as they are. Only
/// extreme strokes (radii near the 1e5 px maximum with sharp turns, at a fine tolerance) get near.
pub const MAX_SAMPLES: usize = 1 << 16;

/// The smallest tolerance used, in pixels: smaller requests are raised to it.
pub const MIN_TOLERANCE: f64 = 1e-4;

/// The skeleton and both envelopes at one sample.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Station {
    pub t: f64,
    pub point: Point,
    /// `[e_1(t), e_2(t)]`.
    pub envelope: [Point; 2],
}

impl From<&CrossSection> for Station {
    fn from(section: &CrossSection) -> Station {
        Station {
            t: section.t,
            point: section.point,
            envelope: section.envelope,
        }
    }
}

/// One flattened cap.
#[derive(Clone, Debug, PartialEq)]
pub struct CapSamples {
    pub curve: CapCurve,
    /// `(s, h(s))` with `s` increasing from 0 (side 1's envelope end) to 1 (side 2's),
    /// both ends included.
    pub points: Vec<(f64, Point)>,
}

/// The samples of one stroke: the stations along the skeleton and both caps.
#[derive(Clone, Debug, PartialEq)]
pub struct Tessellation {
    /// Non-decreasing in `t`, from 0 to 1, at least two. At a corner (a breakpoint where the
    /// tangent jumps: the bends of a degree-1 stroke, a cusp) several stations share its `t`:
    /// a round joint, the envelopes turning about the skeleton point.
    pub stations: Vec<Station>,
    /// `[start cap, end cap]`.
    pub caps: [CapSamples; 2],
}

impl Tessellation {
    /// Samples `skeleton` to `tolerance` pixels, envelopes in `mode`.
    pub fn new(skeleton: &Skeleton, tolerance: f64, mode: OutlineMode) -> Tessellation {
        let tolerance = sanitize_tolerance(tolerance);
        let per_span = if skeleton.degree() == 1 { 1 } else { 4 };
        let knots: Vec<f64> = skeleton.basis().breakpoints().collect();
        let section = |t: f64| skeleton.cross_section(t, mode);
        let mut stations: Vec<Station> = Vec::with_capacity(knots.len() * 8);
        let mut first: Option<CrossSection> = None;
        let mut last: Option<CrossSection> = None;
        // Span by span, each span's end evaluated from its own side, so that a corner (a
        // breakpoint where the tangent jumps) is seen as two cross-sections, joined below.
        for pair in knots.windows(2) {
            let (start, end) = (pair[0], pair[1]);
            let breaks = subdivided_breakpoints([start, end].into_iter(), per_span);
            let eval = |t: f64| {
                if t == end {
                    skeleton.cross_section_left(t, mode)
                } else {
                    section(t)
                }
            };
            let mut span: Vec<Station> = Vec::with_capacity(breaks.len() * 2);
            let (mut span_first, mut span_last) = (None, None);
            let room = MAX_SAMPLES.saturating_sub(stations.len()).max(breaks.len());
            flatten(
                &breaks,
                tolerance,
                room,
                eval,
                |_, points: CrossSection| span.push(Station::from(&points)),
                |s| [s.point, s.envelope[0], s.envelope[1]],
                &mut span_first,
                &mut span_last,
            );
            if let (Some(before), Some(after)) = (&last, &span_first) {
                // The joint at the breakpoint: nothing where the two sides agree, a round
                // joint turning from one to the other where they do not.
                let gap = (0..2)
                    .map(|k| (after.envelope[k] - before.envelope[k]).hypot())
                    .fold(0.0, f64::max);
                if gap > 1e-3 * tolerance {
                    stations.extend(joint(before, after, tolerance));
                } else {
                    span.remove(0);
                }
            }
            stations.append(&mut span);
            first = first.or(span_first);
            last = span_last.or(last);
        }
        let first = first.unwrap_or_else(|| section(0.0));
        let last = last.unwrap_or_else(|| section(1.0));
        let caps = [(End::Start, &first), (End::End, &last)].map(|(end, section)| {
            let curve = CapCurve::from_section(section, end, skeleton.cap(end));
            let points = flatten_cap(&curve, tolerance);
            CapSamples { curve, points }
        });
        Tessellation { stations, caps }
    }
}

impl Tessellation {
    /// Whether `other` samples at the same parameters: the same stations' `t` and the same cap
    /// parameters, so that its mesh has the same triangles and its vertices are this one's
    /// moved (a stroke with other radii, sampled the same way).
    pub fn same_samples(&self, other: &Tessellation) -> bool {
        self.stations
            .iter()
            .map(|s| s.t)
            .eq(other.stations.iter().map(|s| s.t))
            && self.caps.iter().zip(&other.caps).all(|(a, b)| {
                a.points
                    .iter()
                    .map(|p| p.0)
                    .eq(b.points.iter().map(|p| p.0))
            })
    }
}

/// NaN and non-positive tolerances become the default; tiny ones are raised to
/// [`MIN_TOLERANCE`].
pub fn sanitize_tolerance(tolerance: f64) -> f64 {
    if tolerance.is_nan() || tolerance <= 0.0 {
        crate::GeometryOptions::DEFAULT.tolerance
    } else {
        tolerance.max(MIN_TOLERANCE)
    }
}

/// The stations strictly between `from` and `to` (two cross-sections at one breakpoint) of the
/// round joint that turns from one to the other ([`turn_between`]), the step angle keeping the
/// chord deviation of the larger radius within `tolerance`.
fn joint(from: &CrossSection, to: &CrossSection, tolerance: f64) -> Vec<Station> {
    let radius = from.radius.into_iter().chain(to.radius).fold(0.0, f64::max);
    let step = if radius > tolerance {
        2.0 * (1.0 - tolerance / radius).acos()
    } else {
        std::f64::consts::PI
    };
    let steps = ((joint_angle(from, to) / step).ceil() as usize).clamp(1, 1024);
    (1..steps)
        .map(|i| {
            let s = i as f64 / steps as f64;
            let radius = [0, 1].map(|k| from.radius[k] + s * (to.radius[k] - from.radius[k]));
            Station::from(&turn_between(from, to, s, to.t, to.point, radius))
        })
        .collect()
}

fn subdivided_breakpoints(breakpoints: impl Iterator<Item = f64>, per_span: usize) -> Vec<f64> {
    let knots: Vec<f64> = breakpoints.collect();
    let mut out = Vec::with_capacity(knots.len() * per_span);
    for pair in knots.windows(2) {
        for k in 0..per_span {
            out.push(pair[0] + (pair[1] - pair[0]) * k as f64 / per_span as f64);
        }
    }
    out.extend(knots.last());
    out
}

fn flatten_cap(curve: &CapCurve, tolerance: f64) -> Vec<(f64, Point)> {
    let breaks = curve.breakpoints();
    let mut points = Vec::with_capacity(breaks.len() * 2);
    if curve.is_polyline() {
        points.extend(breaks.iter().map(|&s| (s, curve.eval(s))));
        return points;
    }
    let mut first = None;
    let mut last = None;
    flatten(
        &breaks,
        tolerance,
        MAX_SAMPLES,
        |s| curve.eval(s),
        |s, p| points.push((s, p)),
        |p| [*p],
        &mut first,
        &mut last,
    );
    points
}

/// Adaptive flattening over `breaks`: calls `emit` with every accepted sample in increasing
/// parameter order, the first break included. `curves` lists the points whose chord deviation
/// is tested. `first` and `last` receive the values at the first and last break.
#[allow(clippy::too_many_arguments)]
fn flatten<V: Clone, const K: usize>(
    breaks: &[f64],
    tolerance: f64,
    max_samples: usize,
    eval: impl Fn(f64) -> V,
    mut emit: impl FnMut(f64, V),
    curves: impl Fn(&V) -> [Point; K],
    first: &mut Option<V>,
    last: &mut Option<V>,
) {
    let Some(&start) = breaks.first() else { return };
    let mut previous = (start, eval(start));
    *first = Some(previous.1.clone());
    emit(previous.0, previous.1.clone());
    // (a, value at a) is `previous`; the stack holds right ends still to reach, with depth.
    let mut stack: Vec<(f64, V, u32)> = Vec::with_capacity(32);
    for &b in breaks[1..].iter().rev() {
        stack.push((b, eval(b), 0));
    }
    let mut emitted = 1;
    while let Some((b, value_b, depth)) = stack.pop() {
        let (a, ref value_a) = previous;
        let m = 0.5 * (a + b);
        let value_m = eval(m);
        let (pa, pb, pm) = (curves(value_a), curves(&value_b), curves(&value_m));
        let deviation = (0..K)
            .map(|k| segment_distance(pm[k], pa[k], pb[k]))
            .fold(0.0, f64::max);
        let room = emitted + stack.len() < max_samples;
        if deviation > tolerance && depth < MAX_DEPTH && room && m > a && m < b {
            stack.push((b, value_b, depth + 1));
            stack.push((m, value_m, depth + 1));
        } else {
            emit(b, value_b.clone());
            emitted += 1;
            previous = (b, value_b);
        }
    }
    *last = Some(previous.1);
}

/// The distance from `p` to the segment `a b`.
pub(crate) fn segment_distance(p: Point, a: Point, b: Point) -> f64 {
    let ab = b - a;
    let ap = p - a;
    let length2 = ab.hypot2();
    let u = if length2 > 0.0 {
        (ap.dot(ab) / length2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (ap - ab * u).hypot()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_support::{point, stroke};

    fn skeleton(radius: f64) -> Skeleton {
        let points = [(0.0, 0.0), (60.0, 80.0), (120.0, -40.0), (200.0, 30.0)]
            .iter()
            .map(|&(x, y)| point(x, y, [radius, radius * 0.5]))
            .collect();
        Skeleton::new(&stroke(points, 3))
    }

    #[test]
    fn samples_meet_the_tolerance_between_them() {
        let skeleton = skeleton(10.0);
        for tolerance in [1.0, 0.1, 0.01] {
            let tess = Tessellation::new(&skeleton, tolerance, OutlineMode::Exact);
            assert!(tess.stations.windows(2).all(|w| w[0].t < w[1].t));
            assert_eq!(tess.stations[0].t, 0.0);
            assert_eq!(tess.stations.last().unwrap().t, 1.0);
            // Check the chord error at several interior points of every interval, not only the
            // midpoint the subdivision tested.
            for w in tess.stations.windows(2) {
                for k in 1..4 {
                    let t = w[0].t + (w[1].t - w[0].t) * k as f64 / 4.0;
                    let section = skeleton.cross_section(t, OutlineMode::Exact);
                    let d = segment_distance(section.point, w[0].point, w[1].point);
                    assert!(
                        d <= 2.0 * tolerance,
                        "skeleton deviation {d} at tol {tolerance}"
                    );
                    for side in 0..2 {
                        let d = segment_distance(
                            section.envelope[side],
                            w[0].envelope[side],
                            w[1].envelope[side],
                        );
                        assert!(
                            d <= 2.0 * tolerance,
                            "envelope deviation {d} at tol {tolerance}"
                        );
                    }
                }
            }
        }
    }

    #[test]
    fn finer_tolerance_gives_more_samples() {
        let skeleton = skeleton(10.0);
        let coarse = Tessellation::new(&skeleton, 1.0, OutlineMode::Exact)
            .stations
            .len();
        let fine = Tessellation::new(&skeleton, 0.01, OutlineMode::Exact)
            .stations
            .len();
        assert!(fine > 3 * coarse, "{coarse} -> {fine}");
    }

    #[test]
    fn bad_tolerances_are_sanitised() {
        assert_eq!(
            sanitize_tolerance(f64::NAN),
            crate::GeometryOptions::DEFAULT.tolerance
        );
        assert_eq!(
            sanitize_tolerance(-1.0),
            crate::GeometryOptions::DEFAULT.tolerance
        );
        assert_eq!(
            sanitize_tolerance(0.0),
            crate::GeometryOptions::DEFAULT.tolerance
        );
        assert_eq!(sanitize_tolerance(1e-12), MIN_TOLERANCE);
        assert_eq!(sanitize_tolerance(f64::INFINITY), f64::INFINITY);
        // An infinite tolerance still gives the initial samples and both caps.
        let tess = Tessellation::new(&skeleton(5.0), f64::INFINITY, OutlineMode::Exact);
        assert_eq!(tess.stations.len(), 5);
        assert!(tess.caps.iter().all(|c| c.points.len() >= 2));
    }
}
