//! The closest point of a stroke's skeleton or envelopes to a given point: how markings are
//! bound to the stroke they sit in (the paper: "tied to the closest point on the deforming XBSC,
//! either side of its envelope or its skeleton").
//!
//! The search has two stages. [`FeatureSamples`] samples the skeleton and both envelopes at
//! `SAMPLES_PER_SPAN` (32) uniform parameters per knot span, enough to separate the local minima
//! of the distance on any curve a stroke makes; the nearest sample of a curve then brackets its
//! minimum between the sample's two neighbours, where the distance is unimodal, and a
//! golden-section search on the parameter refines it. The samples depend only on the stroke, so
//! binding many points (a marking's control points) builds them once.

use kurbo::Point;

use crate::envelope::Side;
use crate::scene::{OutlineMode, Stroke};
use crate::skeleton::Skeleton;

/// The closest point to `target` on `stroke`'s skeleton or envelopes: [`Skeleton::closest_point`]
/// of `Skeleton::new(stroke)`. To bind many points, build [`FeatureSamples`] once.
pub fn closest_point(stroke: &Stroke, target: Point) -> ClosestPoint {
    Skeleton::new(stroke).closest_point(target)
}

/// A curve of a stroke a point can be bound to.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Feature {
    Skeleton,
    Envelope(Side),
}

impl Feature {
    /// Every feature, in the order that breaks ties: side 1's envelope, side 2's, then the
    /// skeleton. Ties happen where a radius is zero and that envelope is the skeleton itself.
    pub const ALL: [Feature; 3] = [
        Feature::Envelope(Side::One),
        Feature::Envelope(Side::Two),
        Feature::Skeleton,
    ];

    /// The index of this feature's point in a [`FeatureSamples`] entry.
    fn index(self) -> usize {
        match self {
            Feature::Skeleton => 0,
            Feature::Envelope(side) => 1 + side.index(),
        }
    }
}

/// The result of [`Skeleton::closest_point`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ClosestPoint {
    pub feature: Feature,
    /// The skeleton parameter of the closest point, in `[0, 1]`.
    pub t: f64,
    /// The closest point itself.
    pub point: Point,
    /// Its distance to the query point, in pixels.
    pub distance: f64,
}

/// Samples a knot span is split into before refining; enough to separate the local minima of
/// the distance on any curve a stroke makes.
const SAMPLES_PER_SPAN: usize = 32;
/// Golden-section steps: shrink the bracket by 0.618^48 ≈ 1e-10.
const GOLDEN_SECTION_STEPS: usize = 48;

/// The skeleton and both envelopes of one stroke sampled at uniform parameters: the first stage
/// of the closest-point search, built once and queried for any number of points.
#[derive(Clone, Debug)]
pub struct FeatureSamples<'a> {
    skeleton: &'a Skeleton,
    mode: OutlineMode,
    /// Sample `k` is at `t = k / (len − 1)`: `[c(t), e_1(t), e_2(t)]` (see `Feature::index`).
    points: Vec<[Point; 3]>,
}

impl<'a> FeatureSamples<'a> {
    /// Samples `skeleton` and its envelopes in `mode`.
    pub fn new(skeleton: &'a Skeleton, mode: OutlineMode) -> FeatureSamples<'a> {
        let spans = skeleton
            .basis()
            .breakpoints()
            .count()
            .saturating_sub(1)
            .max(1);
        let count = spans * SAMPLES_PER_SPAN;
        let points = (0..=count)
            .map(|k| {
                let section = skeleton.cross_section(k as f64 / count as f64, mode);
                [section.point, section.envelope[0], section.envelope[1]]
            })
            .collect();
        FeatureSamples {
            skeleton,
            mode,
            points,
        }
    }

    /// The closest point to `target` on the skeleton and both envelopes; a tie goes to the
    /// feature first in [`Feature::ALL`].
    pub fn closest_point(&self, target: Point) -> ClosestPoint {
        let candidates = Feature::ALL.map(|feature| self.closest_point_on(feature, target));
        candidates[1..].iter().fold(candidates[0], |best, &c| {
            if c.distance < best.distance {
                c
            } else {
                best
            }
        })
    }

    /// The closest point to `target` on one feature: the nearest sample, refined by
    /// golden-section search on the parameter between its neighbours. A non-finite target
    /// gives the start of the feature at infinite distance.
    pub fn closest_point_on(&self, feature: Feature, target: Point) -> ClosestPoint {
        let at = |t: f64| self.skeleton.feature_point(feature, t, self.mode);
        if !(target.x.is_finite() && target.y.is_finite()) {
            return ClosestPoint {
                feature,
                t: 0.0,
                point: at(0.0),
                distance: f64::INFINITY,
            };
        }
        let last = self.points.len() - 1;
        let parameter = |k: usize| k as f64 / last as f64;
        let (nearest, _) = self
            .points
            .iter()
            .map(|sample| (sample[feature.index()] - target).hypot2())
            .enumerate()
            .fold(
                (0, f64::INFINITY),
                |best, c| if c.1 < best.1 { c } else { best },
            );
        let distance2 = |t: f64| (at(t) - target).hypot2();
        let refined = golden_section_minimum(
            distance2,
            parameter(nearest.saturating_sub(1)),
            parameter((nearest + 1).min(last)),
        );
        // Never worse than the nearest sample, should the bracket not be unimodal after all.
        let t = if distance2(parameter(nearest)) < distance2(refined) {
            parameter(nearest)
        } else {
            refined
        };
        let point = at(t);
        ClosestPoint {
            feature,
            t,
            point,
            distance: (point - target).hypot(),
        }
    }
}

impl Skeleton {
    /// The point of `feature` (the skeleton, or an envelope in `mode`) at `t`.
    pub fn feature_point(&self, feature: Feature, t: f64, mode: OutlineMode) -> Point {
        match feature {
            Feature::Skeleton => self.point(t),
            Feature::Envelope(side) => self.envelope_point(t, side, mode),
        }
    }

    /// The closest point to `target` on the skeleton and both envelopes (in the stroke's outline
    /// mode); a tie goes to the feature first in [`Feature::ALL`]. See [`FeatureSamples`].
    pub fn closest_point(&self, target: Point) -> ClosestPoint {
        FeatureSamples::new(self, self.outline_mode()).closest_point(target)
    }

    /// The closest point to `target` on one feature, in `mode`. See
    /// [`FeatureSamples::closest_point_on`].
    pub fn closest_point_on(
        &self,
        feature: Feature,
        target: Point,
        mode: OutlineMode,
    ) -> ClosestPoint {
        FeatureSamples::new(self, mode).closest_point_on(feature, target)
    }
}

/// The minimiser of `f` on `[low, high]` by golden-section search, for `f` unimodal there: each
/// step keeps the part of the bracket `[x1, x2]` (at `φ − 1 ≈ 0.618` of the way from either end)
/// that holds the smaller value. After [`GOLDEN_SECTION_STEPS`] the best of the bracket's ends
/// and midpoint is returned, so a minimum at `low` or `high` (a curve's end) is found too.
fn golden_section_minimum(f: impl Fn(f64) -> f64, mut low: f64, mut high: f64) -> f64 {
    let ratio = 0.5 * (5f64.sqrt() - 1.0);
    let mut x1 = high - ratio * (high - low);
    let mut x2 = low + ratio * (high - low);
    let (mut f1, mut f2) = (f(x1), f(x2));
    for _ in 0..GOLDEN_SECTION_STEPS {
        if f1 <= f2 {
            high = x2;
            x2 = x1;
            f2 = f1;
            x1 = high - ratio * (high - low);
            f1 = f(x1);
        } else {
            low = x1;
            x1 = x2;
            f1 = f2;
            x2 = low + ratio * (high - low);
            f2 = f(x2);
        }
    }
    [low, 0.5 * (low + high), high]
        .into_iter()
        .map(|x| (x, f(x)))
        .fold(
            (low, f64::INFINITY),
            |best, c| if c.1 < best.1 { c } else { best },
        )
        .0
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_support::{point, stroke};

    fn straight() -> Skeleton {
        let points = (0..4)
            .map(|i| point(100.0 * i as f64 / 3.0, 0.0, [10.0, 20.0]))
            .collect();
        Skeleton::new(&stroke(points, 3))
    }

    #[test]
    fn closest_point_on_a_straight_stroke() {
        let skeleton = straight();
        // Side 1 is at y = −10, side 2 at y = +20, the skeleton at 0.
        let near_side_one = skeleton.closest_point(Point::new(30.0, -8.0));
        assert_eq!(near_side_one.feature, Feature::Envelope(Side::One));
        assert!((near_side_one.t - 0.3).abs() < 1e-6, "{near_side_one:?}");
        assert!((near_side_one.distance - 2.0).abs() < 1e-6);
        let near_skeleton = skeleton.closest_point(Point::new(70.0, 4.0));
        assert_eq!(near_skeleton.feature, Feature::Skeleton);
        assert!(
            (near_skeleton.t - 0.7).abs() < 1e-6 && (near_skeleton.distance - 4.0).abs() < 1e-6
        );
        let near_side_two = skeleton.closest_point(Point::new(50.0, 30.0));
        assert_eq!(near_side_two.feature, Feature::Envelope(Side::Two));
        assert!((near_side_two.distance - 10.0).abs() < 1e-6);
        // Beyond the end: the end point.
        let beyond = skeleton.closest_point_on(
            Feature::Skeleton,
            Point::new(150.0, 0.0),
            OutlineMode::Exact,
        );
        assert_eq!(beyond.t, 1.0);
        assert!((beyond.distance - 50.0).abs() < 1e-9);
        let nan = skeleton.closest_point(Point::new(f64::NAN, 0.0));
        assert!(nan.t == 0.0 && nan.point.x.is_finite());
    }

    #[test]
    fn closest_point_is_a_local_minimum_of_the_distance() {
        let skeleton = straight();
        for (x, y) in [(12.0, 5.0), (44.0, -3.0), (91.0, 25.0)] {
            let target = Point::new(x, y);
            let c = skeleton.closest_point(target);
            for dt in [-1e-3, 1e-3] {
                let t = (c.t + dt).clamp(0.0, 1.0);
                let d = (skeleton.feature_point(c.feature, t, OutlineMode::Exact) - target).hypot();
                assert!(d >= c.distance - 1e-9);
            }
        }
    }

    #[test]
    fn an_envelope_of_zero_radius_wins_the_tie_with_the_skeleton() {
        // Side 1's radius is zero: its envelope is the skeleton, at exactly the same distance.
        let points = (0..4)
            .map(|i| point(100.0 * i as f64 / 3.0, 0.0, [0.0, 20.0]))
            .collect();
        let skeleton = Skeleton::new(&stroke(points, 3));
        let on_side_two = skeleton.closest_point(Point::new(40.0, 6.0));
        assert_eq!(on_side_two.feature, Feature::Envelope(Side::One));
        assert!((on_side_two.distance - 6.0).abs() < 1e-9);
        assert!((on_side_two.t - 0.4).abs() < 1e-6);
    }

    #[test]
    fn shared_samples_answer_like_a_fresh_search() {
        let skeleton = Skeleton::new(&stroke(
            vec![
                point(0.0, 0.0, [12.0, 5.0]),
                point(60.0, 70.0, [20.0, 9.0]),
                point(130.0, -30.0, [6.0, 15.0]),
                point(190.0, 40.0, [10.0, 10.0]),
                point(240.0, 0.0, [3.0, 8.0]),
            ],
            3,
        ));
        let samples = FeatureSamples::new(&skeleton, OutlineMode::Exact);
        for (x, y) in [(10.0, 30.0), (95.0, 20.0), (170.0, -5.0), (260.0, 10.0)] {
            let target = Point::new(x, y);
            let shared = samples.closest_point(target);
            assert_eq!(shared, skeleton.closest_point(target));
            // No sample of any feature is closer than the answer.
            for k in 0..=200 {
                for feature in Feature::ALL {
                    let p = skeleton.feature_point(feature, k as f64 / 200.0, OutlineMode::Exact);
                    assert!((p - target).hypot() >= shared.distance - 1e-9);
                }
            }
        }
    }

    #[test]
    fn golden_section_finds_interior_and_end_minima() {
        let interior = golden_section_minimum(|x| (x - 0.3).powi(2), 0.0, 1.0);
        assert!((interior - 0.3).abs() < 1e-9, "{interior}");
        let at_low_end = golden_section_minimum(|x| x, 0.25, 0.5);
        assert_eq!(at_low_end, 0.25);
        let at_high_end = golden_section_minimum(|x| -x, 0.25, 0.5);
        assert_eq!(at_high_end, 0.5);
    }
}
