//! Property tests of the geometry core on seeded random strokes: every degree, repeated points,
//! zero radii, all cap shapes, both outline modes.

use proptest::prelude::*;
use proptest::test_runner::{Config, RngSeed};
use xbsc::region::is_simple_polygon;
use xbsc::{
    Cap, Caps, Color, ColorMode, ControlPoint, End, GeometryOptions, OutlineMode, OutlinePart,
    Region, Side, Stroke, StrokeGeometry,
};

/// A fixed seed: every run checks the same cases.
const SEED: u64 = 0x5eed_0b5c;

fn config(cases: u32) -> Config {
    Config {
        cases,
        rng_seed: RngSeed::Fixed(SEED),
        failure_persistence: None,
        ..Config::default()
    }
}

fn cap() -> impl Strategy<Value = Cap> {
    prop_oneof![
        Just(Cap::Round),
        Just(Cap::Flat),
        (0.0..3.0f64).prop_map(|length| Cap::Point { length }),
        prop::collection::vec([-2.0..2.0f64, -2.0..2.0f64], 1..5)
            .prop_map(|points| Cap::Custom { points }),
    ]
}

/// A radius, exactly zero one time in six.
fn radius() -> impl Strategy<Value = f64> {
    prop_oneof![1 => Just(0.0), 5 => 0.0..40.0f64]
}

prop_compose! {
    fn control_points(count: usize)(
        raw in prop::collection::vec(((0.0..300.0f64, 0.0..300.0f64), [radius(), radius()], any::<bool>(), 0u8..6), count)
    ) -> Vec<ControlPoint> {
        let mut points: Vec<ControlPoint> = Vec::with_capacity(count);
        for ((x, y), r, outer, repeat) in raw {
            // One point in six repeats its predecessor's position.
            let (x, y) = match points.last() {
                Some(previous) if repeat == 0 => (previous.x, previous.y),
                _ => (x, y),
            };
            let outer = if outer { [Some(Color::rgb(0, 255, 0)), None] } else { [None, None] };
            points.push(ControlPoint { x, y, r, color: [Color::rgb(255, 0, 0), Color::rgb(0, 0, 255)], outer });
        }
        points
    }
}

prop_compose! {
    fn any_stroke()(degree in 1usize..=5, extra in 0usize..5)(
        degree in Just(degree),
        points in control_points(degree + 1 + extra),
        start in cap(),
        end in cap(),
        exact in any::<bool>(),
        radial in any::<bool>(),
    ) -> Stroke {
        Stroke {
            id: "s".into(),
            degree,
            color_mode: if radial { ColorMode::Radial } else { ColorMode::Linear },
            outline_mode: if exact { OutlineMode::Exact } else { OutlineMode::Offset },
            caps: Caps { start, end },
            points,
            parent: None,
            hidden: false,
            locked: false,
        }
    }
}

fn finite(p: xbsc::kurbo::Point) -> bool {
    p.x.is_finite() && p.y.is_finite()
}

proptest! {
    #![proptest_config(config(300))]

    #[test]
    fn geometry_is_finite_closed_and_consistent(stroke in any_stroke()) {
        let geometry = StrokeGeometry::new(&stroke, &GeometryOptions::tolerance(0.25));
        let outline = &geometry.outline;
        prop_assert!(outline.vertices.iter().all(|v| finite(v.position) && v.t.is_finite() && v.across.is_finite()));
        prop_assert!(outline.vertices.iter().all(|v| v.inner.iter().all(|c| (0.0..=1.0).contains(c))));
        prop_assert!(geometry.mesh.vertices.iter().all(|v| finite(v.position)));
        // Closed: envelope 1, end cap, envelope 2, start cap, in that order, each at most once
        // (a flat cap has no vertex of its own).
        let mut parts: Vec<OutlinePart> = outline.vertices.iter().map(|v| v.part).collect();
        parts.dedup();
        let order = [
            OutlinePart::Envelope(Side::One),
            OutlinePart::Cap(End::End),
            OutlinePart::Envelope(Side::Two),
            OutlinePart::Cap(End::Start),
        ];
        let expected: Vec<OutlinePart> = order.iter().copied().filter(|p| parts.contains(p)).collect();
        prop_assert_eq!(&parts, &expected);
        prop_assert!(parts.contains(&order[0]) && parts.contains(&order[2]));
        // The cap polylines join the envelopes end to end.
        let side_one = outline.part(OutlinePart::Envelope(Side::One));
        let side_two = outline.part(OutlinePart::Envelope(Side::Two));
        let end_cap = outline.part(OutlinePart::Cap(End::End));
        let start_cap = outline.part(OutlinePart::Cap(End::Start));
        prop_assert_eq!(end_cap.first(), side_one.last());
        prop_assert_eq!(end_cap.last(), side_two.first());
        prop_assert_eq!(start_cap.first(), side_two.last());
        prop_assert_eq!(start_cap.last(), side_one.first());
        // The mesh's outline chain is the outline.
        let chain: Vec<_> = geometry.mesh.outline_indices().iter().map(|&i| geometry.mesh.position(i)).collect();
        prop_assert_eq!(chain, outline.points().collect::<Vec<_>>());

        let mesh = geometry.mesh_area();
        let painted = geometry.painted_area();
        prop_assert!(mesh.is_finite() && painted.is_finite() && painted >= 0.0);
        // The region never exceeds the mesh (up to the boolean union's grid, about 1e-16 px).
        prop_assert!(painted <= mesh * (1.0 + 1e-11) + 1e-11, "painted {} > mesh {}", painted, mesh);
        prop_assert!(geometry.region_contours().iter().flatten().all(|&p| finite(p)));
        // The fast functions give the same numbers.
        prop_assert!((xbsc::painted_area(&stroke, 0.25) - painted).abs() <= 1e-9 * (1.0 + painted));
        prop_assert!((xbsc::mesh_area(&stroke, 0.25) - mesh).abs() <= 1e-9 * (1.0 + mesh));
        // Colours are defined everywhere inside.
        for v in &geometry.mesh.vertices {
            let c = geometry.skeleton.color_at(v.t, v.across, stroke.color_mode);
            prop_assert!(c.iter().all(|x| (0.0..=1.0).contains(x)));
        }
    }

    #[test]
    fn fast_path_matches_the_boolean_union(stroke in any_stroke()) {
        let geometry = StrokeGeometry::new(&stroke, &GeometryOptions::tolerance(0.25));
        let union = Region::union(&geometry.mesh).area;
        let painted = geometry.painted_area();
        prop_assert!((union - painted).abs() <= 1e-11 * (1.0 + painted), "union {} vs painted {}", union, painted);
        // Where nothing folds or overlaps, the region is the mesh.
        let outline: Vec<_> = geometry.outline.points().collect();
        if !geometry.mesh.has_inverted_triangle(0.0) && is_simple_polygon(&outline) {
            let mesh = geometry.mesh_area();
            prop_assert!((union - mesh).abs() <= 1e-11 * (1.0 + mesh), "union {} vs mesh {}", union, mesh);
        }
    }

    #[test]
    fn painted_area_grows_with_every_radius(mut stroke in any_stroke(), grow in 1.05..2.0f64) {
        // The union of the disks grows with each disk; round caps keep the region that union.
        stroke.caps = Caps::default();
        let before = xbsc::painted_area(&stroke, 0.1);
        for point in &mut stroke.points {
            point.r = point.r.map(|r| r * grow + 0.5);
        }
        let after = xbsc::painted_area(&stroke, 0.1);
        prop_assert!(after > before, "{} -> {}", before, after);
    }
}

prop_compose! {
    /// Strokes at the limits of the format: coordinates up to 1e6 px, radii up to 1e5 px.
    fn extreme_stroke()(degree in 1usize..=5, extra in 0usize..4)(
        degree in Just(degree),
        raw in prop::collection::vec(((-1e6..1e6f64, -1e6..1e6f64), [0.0..1e5f64, 0.0..1e5f64]), degree + 1 + extra),
        start in cap(),
        end in cap(),
    ) -> Stroke {
        let points = raw
            .into_iter()
            .map(|((x, y), r)| ControlPoint { x, y, r, color: [Color::BLACK; 2], outer: [None; 2] })
            .collect();
        Stroke {
            id: "s".into(),
            degree,
            color_mode: ColorMode::Linear,
            outline_mode: OutlineMode::Exact,
            caps: Caps { start, end },
            points,
            parent: None,
            hidden: false,
            locked: false,
        }
    }
}

proptest! {
    #![proptest_config(config(10))]

    #[test]
    fn extreme_strokes_stay_finite(stroke in extreme_stroke()) {
        let geometry = StrokeGeometry::new(&stroke, &GeometryOptions::DEFAULT);
        prop_assert!(geometry.outline.vertices.iter().all(|v| finite(v.position)));
        let mesh = geometry.mesh_area();
        let painted = geometry.painted_area();
        prop_assert!(mesh.is_finite() && painted.is_finite());
        prop_assert!(painted <= mesh * (1.0 + 1e-11) + 1e-11);
        prop_assert!(geometry.tessellation.stations.len() <= xbsc::tessellation::MAX_SAMPLES);
    }
}
