//! Markings: strokes drawn inside another stroke (their `parent`) that move and bend with it
//! when it deforms (paper §4 and Fig. 13).
//!
//! Each control point `p` of a marking is bound to the closest point of its parent among the
//! side-1 envelope, the side-2 envelope and the skeleton, at parent parameter `t` (found by
//! [`FeatureSamples::closest_point`], sampled once per parent; a tie, where a zero radius makes
//! an envelope the skeleton itself, goes to the envelope, side 1 first). Its position
//! is kept in the parent's local frame at `t`: with `c` the skeleton point, `a` the unit vector
//! from `c` toward side `k`'s envelope point (`k`: the envelope's side, or for the skeleton the
//! side `p` lies on), `b = a` turned by +90° (`(−a.y, a.x)`), and `r = r_k(t)` that side's
//! radius,
//!
//! ```text
//! p = c + r (λ a + μ b)
//! ```
//!
//! so `λ` is the fraction of the way from the skeleton to the envelope (inside: `0 <= λ <= 1`)
//! and `μ` the sideways offset in the same unit (0 for a closest point inside the stroke, since
//! the exact envelope's normal is `a`). After the parent deforms, the same `(t, k, λ, μ)` in
//! the new frame give the new position, and the marking's radii are scaled by `r_k'(t)/r_k(t)`:
//! a marking halfway between skeleton and envelope stays halfway, and its width follows the
//! parent's local width. Where `r_k(t)` is zero at binding, the unit is `r_1 + r_2` instead,
//! and where that is zero too, one pixel (the point then moves rigidly with the frame).

use kurbo::{Point, Vec2};

use super::squash::check_moved_point;
use super::DeformError;
use crate::closest::{Feature, FeatureSamples};
use crate::envelope::{CrossSection, Side};
use crate::scene::{Scene, Stroke, MAX_RADIUS};
use crate::skeleton::Skeleton;

/// The length unit of a binding's frame.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FrameUnit {
    /// The radius of the frame's side at `t`.
    SideRadius,
    /// `r_1(t) + r_2(t)` (the side's radius was zero at binding).
    Width,
    /// One pixel (the parent had no width at `t` at binding).
    Pixel,
}

/// Where one marking control point sits relative to its parent.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PointBinding {
    /// The parent's curve parameter of the closest point.
    pub t: f64,
    /// The curve of the parent the point is tied to.
    pub anchor: Feature,
    /// The side whose envelope direction is the frame's first axis.
    pub side: Side,
    /// Toward the envelope, in units of `unit`.
    pub along: f64,
    /// Sideways, in units of `unit`.
    pub sideways: f64,
    pub unit: FrameUnit,
    /// The unit's length at binding, px: radii scale by (length now / this).
    pub unit_length: f64,
    /// The distance from the point to the anchor at binding, px.
    pub distance: f64,
}

/// A marking's binding to its parent: one [`PointBinding`] per control point.
#[derive(Clone, Debug, PartialEq)]
pub struct MarkingBinding {
    pub points: Vec<PointBinding>,
}

impl MarkingBinding {
    /// Binds every control point of `marking` to `parent` as it is now.
    pub fn bind(marking: &Stroke, parent: &Stroke) -> MarkingBinding {
        let skeleton = Skeleton::new(parent);
        let mode = parent.outline_mode;
        let samples = FeatureSamples::new(&skeleton, mode);
        let points = marking
            .points
            .iter()
            .map(|point| {
                let p = Point::new(point.x, point.y);
                // Ties (an envelope of zero radius is the skeleton) go to the envelope.
                let closest = samples.closest_point(p);
                let t = closest.t;
                let section = skeleton.cross_section(t, mode);
                let side = match closest.feature {
                    Feature::Envelope(side) => side,
                    Feature::Skeleton => {
                        if (p - section.point).dot(section.normal) >= 0.0 {
                            Side::One
                        } else {
                            Side::Two
                        }
                    }
                };
                let (unit, unit_length) = frame_unit(&section, side);
                let (a, b) = frame_axes(&section, side);
                let offset = p - section.point;
                PointBinding {
                    t,
                    anchor: closest.feature,
                    side,
                    along: offset.dot(a) / unit_length,
                    sideways: offset.dot(b) / unit_length,
                    unit,
                    unit_length,
                    distance: closest.distance,
                }
            })
            .collect();
        MarkingBinding { points }
    }

    /// Moves `marking` (as it was when bound: `original`) to follow `parent` as it is now:
    /// positions from the bindings, radii scaled by the local width. Fails, leaving `marking`
    /// unchanged, when a coordinate or radius would leave the format's range.
    pub fn apply(
        &self,
        original: &Stroke,
        parent: &Stroke,
        marking: &mut Stroke,
    ) -> Result<(), DeformError> {
        let skeleton = Skeleton::new(parent);
        let mode = parent.outline_mode;
        let mut points = original.points.clone();
        for (index, (point, binding)) in points.iter_mut().zip(&self.points).enumerate() {
            let section = skeleton.cross_section(binding.t, mode);
            let length = unit_length_now(&section, binding.side, binding.unit);
            let (a, b) = frame_axes(&section, binding.side);
            let p = section.point + (a * binding.along + b * binding.sideways) * length;
            check_moved_point(&original.id, index, p)?;
            let scale = if binding.unit == FrameUnit::Pixel {
                1.0
            } else {
                length / binding.unit_length
            };
            for r in point.r.iter_mut() {
                let scaled = *r * scale;
                if !(scaled.is_finite() && scaled <= MAX_RADIUS) {
                    return Err(DeformError::InvalidParameter {
                        name: "marking radius",
                        value: scaled,
                        expected: "at most the format's maximum radius after following the parent",
                    });
                }
                *r = scaled;
            }
            point.x = p.x;
            point.y = p.y;
        }
        marking.points = points;
        Ok(())
    }
}

/// Makes markings follow an edit of their parents (the editor's drags of a parent's points or
/// radii): each marking of `after` named in `follow` is bound to its parent as the parent is in
/// `before` and placed by that binding on the parent as it is in `after`. Parents go first, so
/// a marking inside a marking follows its moved parent. A marking whose parent is the same in
/// both scenes gets its record from `before` back; one whose parent or own record is missing
/// from either scene is left as it is, as are the strokes not named.
///
/// Fails, with nothing changed, when a marking would leave the format's range.
pub fn follow_parents(
    before: &Scene,
    after: &Scene,
    follow: &[&str],
) -> Result<Scene, DeformError> {
    let mut out = after.clone();
    let index_of = |id: &str| out.strokes.iter().position(|s| s.id == id);
    // Depth below the top in `after`; a chain longer than the scene (only in a model that
    // fails validation) stops counting.
    let depth = |mut index: usize| {
        let mut depth = 0;
        while let Some(parent) = after.strokes[index].parent.as_deref().and_then(index_of) {
            depth += 1;
            index = parent;
            if depth > after.strokes.len() {
                break;
            }
        }
        depth
    };
    let mut order: Vec<(usize, usize)> = (0..after.strokes.len())
        .filter(|&i| follow.contains(&after.strokes[i].id.as_str()))
        .map(|i| (depth(i), i))
        .collect();
    order.sort_unstable();
    for (_, index) in order {
        let id = out.strokes[index].id.clone();
        let Some(parent_id) = out.strokes[index].parent.clone() else {
            continue;
        };
        let (Some(old), Some(old_parent), Some(new_parent)) = (
            before.stroke(&id),
            before.stroke(&parent_id),
            out.stroke(&parent_id).cloned(),
        ) else {
            continue;
        };
        if *old_parent == new_parent {
            out.strokes[index] = old.clone();
            continue;
        }
        let binding = MarkingBinding::bind(old, old_parent);
        let mut moved = old.clone();
        binding.apply(old, &new_parent, &mut moved)?;
        out.strokes[index] = moved;
    }
    Ok(out)
}

/// The frame's axes at a cross-section: `a` toward side `side`'s envelope, `b = a` turned +90°.
fn frame_axes(section: &CrossSection, side: Side) -> (Vec2, Vec2) {
    let a = section.direction[side.index()];
    (a, Vec2::new(-a.y, a.x))
}

/// Below this many pixels a radius counts as zero for the frame unit.
const ZERO_WIDTH: f64 = 1e-9;

fn frame_unit(section: &CrossSection, side: Side) -> (FrameUnit, f64) {
    let radius = section.radius[side.index()];
    let width = section.radius[0] + section.radius[1];
    if radius > ZERO_WIDTH {
        (FrameUnit::SideRadius, radius)
    } else if width > ZERO_WIDTH {
        (FrameUnit::Width, width)
    } else {
        (FrameUnit::Pixel, 1.0)
    }
}

fn unit_length_now(section: &CrossSection, side: Side, unit: FrameUnit) -> f64 {
    match unit {
        FrameUnit::SideRadius => section.radius[side.index()],
        FrameUnit::Width => section.radius[0] + section.radius[1],
        FrameUnit::Pixel => 1.0,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_support;

    fn stroke(id: &str, points: &[(f64, f64, [f64; 2])], parent: Option<&str>) -> Stroke {
        let degree = 3.min(points.len() - 1);
        let points = points
            .iter()
            .map(|&(x, y, r)| test_support::point(x, y, r))
            .collect();
        Stroke {
            id: id.into(),
            parent: parent.map(Into::into),
            ..test_support::stroke(points, degree)
        }
    }

    fn straight_parent(radius: [f64; 2]) -> Stroke {
        stroke(
            "body",
            &[
                (0.0, 0.0, radius),
                (100.0, 0.0, radius),
                (200.0, 0.0, radius),
                (300.0, 0.0, radius),
            ],
            None,
        )
    }

    #[test]
    fn binding_then_applying_to_the_same_parent_gives_the_marking_back() {
        let parent = stroke(
            "body",
            &[
                (0.0, 0.0, [30.0, 20.0]),
                (80.0, 60.0, [40.0, 25.0]),
                (200.0, 40.0, [20.0, 30.0]),
                (260.0, -30.0, [15.0, 15.0]),
            ],
            None,
        );
        let marking = stroke(
            "mark",
            &[
                (60.0, 20.0, [3.0, 2.0]),
                (120.0, 40.0, [2.0, 2.0]),
                (190.0, 30.0, [4.0, 1.0]),
            ],
            Some("body"),
        );
        let binding = MarkingBinding::bind(&marking, &parent);
        let mut moved = marking.clone();
        binding.apply(&marking, &parent, &mut moved).unwrap();
        for (a, b) in marking.points.iter().zip(&moved.points) {
            assert!(
                (a.x - b.x).abs() < 1e-9 && (a.y - b.y).abs() < 1e-9,
                "{a:?} vs {b:?}"
            );
            assert!((a.r[0] - b.r[0]).abs() < 1e-12);
        }
    }

    #[test]
    fn anchors_are_the_nearest_of_skeleton_and_envelopes() {
        // Straight skeleton along +x; side 1 is the left of the walking direction on screen
        // with y down, that is toward −y.
        let parent = straight_parent([20.0, 20.0]);
        let marking = stroke(
            "m",
            &[
                (150.0, -18.0, [1.0; 2]),
                (150.0, 3.0, [1.0; 2]),
                (150.0, 17.0, [1.0; 2]),
            ],
            Some("body"),
        );
        let binding = MarkingBinding::bind(&marking, &parent);
        let anchors: Vec<Feature> = binding.points.iter().map(|b| b.anchor).collect();
        assert_eq!(
            anchors,
            [
                Feature::Envelope(Side::One),
                Feature::Skeleton,
                Feature::Envelope(Side::Two)
            ]
        );
        assert!((binding.points[0].distance - 2.0).abs() < 1e-6);
        assert!((binding.points[1].distance - 3.0).abs() < 1e-6);
        assert!((binding.points[0].along - 0.9).abs() < 1e-6);
        assert!(
            (binding.points[1].t - 0.5).abs() < 1e-6,
            "{}",
            binding.points[1].t
        );
    }

    #[test]
    fn a_wider_parent_moves_points_outward_in_proportion_and_widens_the_marking() {
        let parent = straight_parent([20.0, 10.0]);
        let marking = stroke(
            "m",
            &[(150.0, -10.0, [2.0; 2]), (160.0, 5.0, [2.0; 2])],
            Some("body"),
        );
        let binding = MarkingBinding::bind(&marking, &parent);
        let wider = straight_parent([40.0, 30.0]);
        let mut moved = marking.clone();
        binding.apply(&marking, &wider, &mut moved).unwrap();
        // Halfway to side 1's envelope stays halfway: −10 of 20 becomes −20 of 40; 5 of 10 on
        // side 2 becomes 15 of 30.
        assert!(
            (moved.points[0].y + 20.0).abs() < 1e-6,
            "{}",
            moved.points[0].y
        );
        assert!((moved.points[0].r[0] - 4.0).abs() < 1e-6);
        assert!(
            (moved.points[1].y - 15.0).abs() < 1e-6,
            "{}",
            moved.points[1].y
        );
        assert!((moved.points[1].r[0] - 6.0).abs() < 1e-6);
        assert!((moved.points[0].x - 150.0).abs() < 1e-6);
    }

    fn scene(strokes: Vec<Stroke>) -> Scene {
        Scene {
            canvas: crate::scene::Canvas {
                width: 400.0,
                height: 400.0,
                background: crate::scene::Color::WHITE,
                diffusion: Default::default(),
            },
            strokes,
            animation: None,
        }
    }

    #[test]
    fn follow_parents_moves_a_marking_with_its_parents_point_and_back() {
        let marking = stroke(
            "m",
            &[(140.0, -10.0, [2.0; 2]), (160.0, 5.0, [2.0; 2])],
            Some("body"),
        );
        let nested = stroke(
            "n",
            &[(145.0, -10.0, [0.5; 2]), (150.0, -9.0, [0.5; 2])],
            Some("m"),
        );
        let before = scene(vec![straight_parent([20.0, 20.0]), marking, nested]);
        // Every control point of the parent down by 30 px: the markings come along exactly.
        let mut after = before.clone();
        for p in after.strokes[0].points.iter_mut() {
            p.y += 30.0;
        }
        let moved = follow_parents(&before, &after, &["m", "n"]).unwrap();
        for (a, b) in before.strokes.iter().zip(&moved.strokes).skip(1) {
            for (p, q) in a.points.iter().zip(&b.points) {
                assert!(
                    (q.y - p.y - 30.0).abs() < 1e-6 && (q.x - p.x).abs() < 1e-6,
                    "{p:?} {q:?}"
                );
                assert!((q.r[0] - p.r[0]).abs() < 1e-9);
            }
        }
        // Not named: left alone. Parent back where it was: the marking's own record back.
        let alone = follow_parents(&before, &after, &[]).unwrap();
        assert_eq!(alone, after);
        let back = follow_parents(&before, &before, &["m", "n"]).unwrap();
        assert_eq!(back, before);
        // A wider parent widens the marking, as a squash does.
        let mut wider = before.clone();
        for p in wider.strokes[0].points.iter_mut() {
            p.r = [40.0, 40.0];
        }
        let widened = follow_parents(&before, &wider, &["m"]).unwrap();
        assert!((widened.strokes[1].points[0].y + 20.0).abs() < 1e-6);
        assert!((widened.strokes[1].points[0].r[0] - 4.0).abs() < 1e-6);
    }

    #[test]
    fn a_zero_width_parent_binds_by_pixels_without_nan() {
        let parent = straight_parent([0.0, 0.0]);
        let marking = stroke(
            "m",
            &[(150.0, 5.0, [1.0; 2]), (160.0, 0.0, [1.0; 2])],
            Some("body"),
        );
        let binding = MarkingBinding::bind(&marking, &parent);
        assert_eq!(binding.points[0].unit, FrameUnit::Pixel);
        let mut moved = marking.clone();
        binding.apply(&marking, &parent, &mut moved).unwrap();
        assert!((moved.points[0].y - 5.0).abs() < 1e-6);
        assert!(moved
            .points
            .iter()
            .all(|p| p.x.is_finite() && p.y.is_finite()));
    }
}
