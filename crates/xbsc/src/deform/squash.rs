//! The shape part of squash and stretch, before the area is restored: in the classic mode the
//! stroke is squashed by `F` along the axis and stretched by `1/F` across it, radii with it; in
//! the paper's skeleton mode only the control points scale along the axis.

use kurbo::{Point, Vec2};

use super::constraints::StrokeConstraints;
use super::DeformError;
use crate::scene::{Stroke, MAX_COORDINATE, MAX_RADIUS};
use crate::skeleton::Skeleton;

/// What a squash does to a stroke before its area is restored.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum SquashMode {
    /// The animator's squash (the default): the area-preserving map `A` that scales by `F`
    /// along the axis `u` and by `1/F` across it (`v`) moves the control points about the
    /// pivot, and each free radius becomes `r / |A t|`, `t` the skeleton's unit tangent at the
    /// point's Greville abscissa: a band of half-width `r` along `t` keeps its area under `A`
    /// (`det A = 1`) when its length grows by `|A t|` and its width shrinks by the same factor.
    /// The area is then restored exactly as in the skeleton mode, correcting what the thin-band
    /// rule leaves (caps, curvature). So a vertical stroke squashed along x grows narrower and
    /// taller, and one squashed along y wider and shorter.
    #[default]
    Classic,
    /// The paper's deformation: only the control points scale along the axis; the area restore
    /// alone widens or narrows the stroke. A stroke whose skeleton is perpendicular to the axis
    /// (the vase along x) does not move at all.
    Skeleton,
}

/// The direction along which a squash or stretch scales.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Axis {
    /// Horizontal.
    X,
    /// Vertical (the default: squash and stretch usually act along gravity).
    Y,
    /// At this angle in degrees from the +x axis toward the +y axis. With y pointing down on
    /// screen, positive angles turn clockwise as seen; 90 is [`Axis::Y`].
    Degrees(f64),
}

impl Axis {
    /// The unit vector of the axis. Multiples of 90° give exact axis vectors, so `Degrees(90.0)`
    /// moves points exactly as [`Axis::Y`] does.
    pub fn direction(self) -> Result<Vec2, DeformError> {
        match self {
            Axis::X => Ok(Vec2::new(1.0, 0.0)),
            Axis::Y => Ok(Vec2::new(0.0, 1.0)),
            Axis::Degrees(degrees) => {
                if !degrees.is_finite() {
                    return Err(DeformError::InvalidParameter {
                        name: "axis angle",
                        value: degrees,
                        expected: "a finite number of degrees",
                    });
                }
                let turned = degrees.rem_euclid(180.0);
                if turned == 0.0 {
                    Ok(Vec2::new(1.0, 0.0))
                } else if turned == 90.0 {
                    Ok(Vec2::new(0.0, 1.0))
                } else {
                    let radians = turned.to_radians();
                    Ok(Vec2::new(radians.cos(), radians.sin()))
                }
            }
        }
    }
}

/// A squash (`factor < 1`) or stretch (`factor > 1`) along `axis` about `pivot`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Squash {
    /// The scale along the axis; finite and > 0.
    pub factor: f64,
    pub axis: Axis,
    /// The point that stays put; `None`: the centre of the bounding box of the deformed strokes'
    /// control points.
    pub pivot: Option<Point>,
    pub mode: SquashMode,
}

impl Squash {
    /// A squash or stretch by `factor` along [`Axis::Y`] about the default pivot.
    pub fn new(factor: f64) -> Squash {
        Squash {
            factor,
            axis: Axis::Y,
            pivot: None,
            mode: SquashMode::Classic,
        }
    }

    pub fn with_mode(mut self, mode: SquashMode) -> Squash {
        self.mode = mode;
        self
    }

    pub fn with_axis(mut self, axis: Axis) -> Squash {
        self.axis = axis;
        self
    }

    pub fn with_pivot(mut self, pivot: Point) -> Squash {
        self.pivot = Some(pivot);
        self
    }

    /// Checks the factor, the axis and the pivot; returns the axis direction.
    pub fn check(&self) -> Result<Vec2, DeformError> {
        if !(self.factor.is_finite() && self.factor > 0.0) {
            return Err(DeformError::InvalidParameter {
                name: "squash/stretch factor",
                value: self.factor,
                expected: "a finite number > 0",
            });
        }
        if let Some(pivot) = self.pivot {
            for value in [pivot.x, pivot.y] {
                if !(value.is_finite() && value.abs() <= MAX_COORDINATE) {
                    return Err(DeformError::InvalidParameter {
                        name: "pivot coordinate",
                        value,
                        expected: "a finite number within the coordinate range",
                    });
                }
            }
        }
        self.axis.direction()
    }
}

/// Scales `point` by `factor` along the unit vector `direction` about `pivot`, leaving the
/// perpendicular component alone: with `d = point − pivot`,
/// `point' = pivot + d + (factor − 1)(d·u)u`.
pub fn scale_along_axis(point: Point, pivot: Point, direction: Vec2, factor: f64) -> Point {
    let offset = point - pivot;
    let along = offset.dot(direction);
    pivot + offset + direction * ((factor - 1.0) * along)
}

/// The centre of the axis-aligned bounding box of the control points of `strokes`; `None` for
/// no control points.
pub fn control_point_centre<'a>(strokes: impl IntoIterator<Item = &'a Stroke>) -> Option<Point> {
    let mut bounds: Option<(Point, Point)> = None;
    for point in strokes.into_iter().flat_map(|stroke| stroke.points.iter()) {
        let p = Point::new(point.x, point.y);
        bounds = Some(match bounds {
            None => (p, p),
            Some((low, high)) => (
                Point::new(low.x.min(p.x), low.y.min(p.y)),
                Point::new(high.x.max(p.x), high.y.max(p.y)),
            ),
        });
    }
    bounds.map(|(low, high)| low.midpoint(high))
}

/// Moves every control point of `stroke` not marked in `fixed` by [`scale_along_axis`]. Fails,
/// leaving the stroke as it was, when a point would leave the format's coordinate range.
pub fn scale_control_points(
    stroke: &mut Stroke,
    pivot: Point,
    direction: Vec2,
    factor: f64,
    fixed: &[bool],
) -> Result<(), DeformError> {
    let mut moved = Vec::with_capacity(stroke.points.len());
    for (index, point) in stroke.points.iter().enumerate() {
        if fixed.get(index).copied().unwrap_or(false) {
            moved.push(None);
            continue;
        }
        let p = scale_along_axis(Point::new(point.x, point.y), pivot, direction, factor);
        check_moved_point(&stroke.id, index, p)?;
        moved.push(Some(p));
    }
    for (point, target) in stroke.points.iter_mut().zip(moved) {
        if let Some(p) = target {
            point.x = p.x;
            point.y = p.y;
        }
    }
    Ok(())
}

/// The shape step of a squash of `stroke` by `squash` (its mode, factor) along the unit
/// vector `direction` about `pivot`, before the area is restored: see [`SquashMode`]. Fixed
/// points stay; in the classic mode locked radii stay too. Fails, leaving the stroke as it was,
/// when a point or a radius would leave the format's range.
pub fn squash_shape(
    stroke: &mut Stroke,
    pivot: Point,
    direction: Vec2,
    squash: &Squash,
    constraints: &StrokeConstraints,
) -> Result<(), DeformError> {
    let fixed = constraints.fixed_mask(stroke);
    let factor = squash.factor;
    match squash.mode {
        SquashMode::Skeleton => scale_control_points(stroke, pivot, direction, factor, &fixed),
        SquashMode::Classic => {
            let across = Vec2::new(-direction.y, direction.x);
            let map = |d: Vec2| {
                direction * (factor * d.dot(direction)) + across * (d.dot(across) / factor)
            };
            let skeleton = Skeleton::new(stroke);
            let free = constraints.free_radii(stroke);
            let mut points = stroke.points.clone();
            for (index, point) in points.iter_mut().enumerate() {
                let stretch = map(skeleton.tangent(skeleton.basis().greville(index))).hypot();
                for side in 0..2 {
                    let is_free = free
                        .iter()
                        .any(|r| r.point == index && r.side.index() == side);
                    if !is_free {
                        continue;
                    }
                    let r = point.r[side] / stretch;
                    if !(r.is_finite() && r <= MAX_RADIUS) {
                        return Err(DeformError::RadiusOutOfRange {
                            stroke: stroke.id.clone(),
                            index,
                            side: side + 1,
                            value: r,
                        });
                    }
                    point.r[side] = r;
                }
                if fixed.get(index).copied().unwrap_or(false) {
                    continue;
                }
                let p = pivot + map(Point::new(point.x, point.y) - pivot);
                check_moved_point(&stroke.id, index, p)?;
                point.x = p.x;
                point.y = p.y;
            }
            stroke.points = points;
            Ok(())
        }
    }
}

/// Checks that control point `index` of stroke `stroke`, moved to `p`, keeps both coordinates
/// finite and within the format's range (`|x|, |y| <= MAX_COORDINATE`).
pub(crate) fn check_moved_point(stroke: &str, index: usize, p: Point) -> Result<(), DeformError> {
    for value in [p.x, p.y] {
        if !(value.is_finite() && value.abs() <= MAX_COORDINATE) {
            return Err(DeformError::CoordinateOutOfRange {
                stroke: stroke.to_owned(),
                index,
                value,
            });
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scaling_along_y_keeps_x_and_scales_distance_to_pivot() {
        let pivot = Point::new(10.0, 20.0);
        let p = scale_along_axis(
            Point::new(13.0, 30.0),
            pivot,
            Axis::Y.direction().unwrap(),
            0.5,
        );
        assert_eq!(p, Point::new(13.0, 25.0));
    }

    #[test]
    fn scaling_along_a_diagonal_keeps_the_perpendicular_component() {
        let direction = Axis::Degrees(45.0).direction().unwrap();
        let pivot = Point::new(1.0, 2.0);
        let point = Point::new(4.0, -3.0);
        let moved = scale_along_axis(point, pivot, direction, 1.7);
        let normal = Vec2::new(-direction.y, direction.x);
        let before = point - pivot;
        let after = moved - pivot;
        assert!((after.dot(normal) - before.dot(normal)).abs() < 1e-12);
        assert!((after.dot(direction) - 1.7 * before.dot(direction)).abs() < 1e-12);
    }

    #[test]
    fn right_angles_give_exact_axes() {
        assert_eq!(
            Axis::Degrees(90.0).direction().unwrap(),
            Vec2::new(0.0, 1.0)
        );
        assert_eq!(
            Axis::Degrees(-90.0).direction().unwrap(),
            Vec2::new(0.0, 1.0)
        );
        assert_eq!(
            Axis::Degrees(180.0).direction().unwrap(),
            Vec2::new(1.0, 0.0)
        );
        assert!(Axis::Degrees(f64::NAN).direction().is_err());
    }

    #[test]
    fn factors_must_be_finite_and_positive() {
        for factor in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            assert!(
                Squash::new(factor).check().is_err(),
                "factor {factor} accepted"
            );
        }
        assert!(Squash::new(0.6).check().is_ok());
        assert!(Squash::new(1.0)
            .with_pivot(Point::new(f64::NAN, 0.0))
            .check()
            .is_err());
    }
}
