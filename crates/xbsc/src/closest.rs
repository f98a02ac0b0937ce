//! The closest point of a stroke's skeleton or envelopes to a given point: how markings are
//! bound to the stroke they sit in (the paper: "tied to the closest point on the deforming XBSC,
//! either side of its envelope or its skeleton").

use kurbo::Point;

use crate::envelope::Side;
use crate::scene::{OutlineMode, Stroke};
use crate::skeleton::Skeleton;

/// The closest point to `target` on `stroke`'s skeleton or envelopes: [`Skeleton::closest_point`]
/// of `Skeleton::new(stroke)`. Build the skeleton once and call the method to bind many points.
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
    pub const ALL: [Feature; 3] = [
        Feature::Skeleton,
        Feature::Envelope(Side::One),
        Feature::Envelope(Side::Two),
    ];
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
const REFINE_STEPS: usize = 48;

impl Skeleton {
    /// The point of `feature` (the skeleton, or an envelope in `mode`) at `t`.
    pub fn feature_point(&self, feature: Feature, t: f64, mode: OutlineMode) -> Point {
        match feature {
            Feature::Skeleton => self.point(t),
            Feature::Envelope(side) => self.envelope_point(t, side, mode),
        }
    }

    /// The closest point to `target` on the skeleton and both envelopes (in the stroke's outline
    /// mode); on a tie the skeleton wins, then side 1.
    pub fn closest_point(&self, target: Point) -> ClosestPoint {
        let mode = self.outline_mode();
        Feature::ALL
            .iter()
            .map(|&feature| self.closest_point_on(feature, target, mode))
            .reduce(|best, c| if c.distance < best.distance { c } else { best })
            .unwrap_or(ClosestPoint {
                feature: Feature::Skeleton,
                t: 0.0,
                point: self.point(0.0),
                distance: 0.0,
            })
    }

    /// The closest point to `target` on one feature: a dense sampling to find the best sample,
    /// then golden-section search on the parameter between its neighbours. Non-finite targets
    /// give the start of the feature.
    pub fn closest_point_on(
        &self,
        feature: Feature,
        target: Point,
        mode: OutlineMode,
    ) -> ClosestPoint {
        let at = |t: f64| self.feature_point(feature, t, mode);
        if !(target.x.is_finite() && target.y.is_finite()) {
            let point = at(0.0);
            return ClosestPoint {
                feature,
                t: 0.0,
                point,
                distance: f64::INFINITY,
            };
        }
        let spans = self.basis().breakpoints().count().saturating_sub(1).max(1);
        let samples = spans * SAMPLES_PER_SPAN;
        let parameter = |k: usize| k as f64 / samples as f64;
        let (best, _) = (0..=samples)
            .map(|k| (k, (at(parameter(k)) - target).hypot2()))
            .fold(
                (0, f64::INFINITY),
                |best, c| if c.1 < best.1 { c } else { best },
            );
        let (mut lo, mut hi) = (
            parameter(best.saturating_sub(1)),
            parameter((best + 1).min(samples)),
        );
        let distance2 = |t: f64| (at(t) - target).hypot2();
        let ratio = 0.5 * (5f64.sqrt() - 1.0);
        let mut x1 = hi - ratio * (hi - lo);
        let mut x2 = lo + ratio * (hi - lo);
        let (mut f1, mut f2) = (distance2(x1), distance2(x2));
        for _ in 0..REFINE_STEPS {
            if f1 <= f2 {
                hi = x2;
                x2 = x1;
                f2 = f1;
                x1 = hi - ratio * (hi - lo);
                f1 = distance2(x1);
            } else {
                lo = x1;
                x1 = x2;
                f1 = f2;
                x2 = lo + ratio * (hi - lo);
                f2 = distance2(x2);
            }
        }
        // The bracket ends may be the minimum (the curve's ends): keep the best seen.
        let t = [lo, 0.5 * (lo + hi), hi, parameter(best)]
            .into_iter()
            .map(|t| (t, distance2(t)))
            .fold(
                (0.0, f64::INFINITY),
                |best, c| if c.1 < best.1 { c } else { best },
            )
            .0;
        let point = at(t);
        ClosestPoint {
            feature,
            t,
            point,
            distance: (point - target).hypot(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::{Caps, Color, ColorMode, ControlPoint, Stroke};

    fn straight() -> Skeleton {
        let points = (0..4)
            .map(|i| ControlPoint {
                x: 100.0 * i as f64 / 3.0,
                y: 0.0,
                r: [10.0, 20.0],
                color: [Color::BLACK; 2],
                outer: [None; 2],
            })
            .collect();
        Skeleton::new(&Stroke {
            id: "s".into(),
            degree: 3,
            color_mode: ColorMode::Linear,
            outline_mode: OutlineMode::Exact,
            caps: Caps::default(),
            points,
            parent: None,
        })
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
}
