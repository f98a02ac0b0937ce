//! Coincident control points: a skeleton of zero length is a dot, the disk of its largest
//! radius, in every part of the geometry; a run of coincident points inside a longer stroke is
//! a round joint, with no spike and no gap.

use std::f64::consts::PI;

use kurbo::Point;
use xbsc::region::is_simple_polygon;
use xbsc::{
    painted_area, Cap, Caps, Color, ColorMode, ControlPoint, GeometryOptions, OutlineMode,
    Skeleton, Stroke, StrokeGeometry,
};

fn control(x: f64, y: f64, r: [f64; 2]) -> ControlPoint {
    ControlPoint {
        x,
        y,
        r,
        color: [Color::rgb(255, 0, 0), Color::rgb(0, 0, 255)],
        outer: [None, None],
    }
}

fn stroke(points: Vec<ControlPoint>, degree: usize, caps: Caps, mode: OutlineMode) -> Stroke {
    Stroke {
        id: "s".into(),
        degree,
        color_mode: ColorMode::Linear,
        outline_mode: mode,
        caps,
        points,
        parent: None,
        hidden: false,
        locked: false,
    }
}

fn every_cap() -> Vec<Cap> {
    vec![
        Cap::Round,
        Cap::Flat,
        Cap::Point { length: 2.5 },
        Cap::Custom {
            points: vec![[1.2, 1.4], [2.2, 0.0], [1.2, -1.4]],
        },
    ]
}

/// The largest radius by brute force: 100 001 samples of both sides.
fn sampled_largest_radius(skeleton: &Skeleton) -> f64 {
    (0..=100_000)
        .map(|i| skeleton.radius(i as f64 / 100_000.0))
        .map(|[a, b]| a.max(b))
        .fold(0.0, f64::max)
}

#[test]
fn four_points_at_one_place_are_the_disk_of_the_largest_radius() {
    // The case: four points at (300, 200), different radii on each side.
    let radii = [[30.0, 20.0], [55.0, 25.0], [20.0, 50.0], [25.0, 30.0]];
    let tolerance = 0.05;
    for mode in [OutlineMode::Exact, OutlineMode::Offset] {
        for cap in every_cap() {
            let points = radii.iter().map(|&r| control(300.0, 200.0, r)).collect();
            let s = stroke(
                points,
                3,
                Caps {
                    start: cap.clone(),
                    end: cap,
                },
                mode,
            );
            let geometry = StrokeGeometry::new(&s, &GeometryOptions::tolerance(tolerance));
            let radius = geometry.skeleton.dot_radius().expect("a dot");
            assert!((radius - sampled_largest_radius(&geometry.skeleton)).abs() < 1e-6);
            // Neither the largest control radius (55) nor an end radius.
            assert!(radius > 38.0 && radius < 40.0, "{radius}");
            let centre = Point::new(300.0, 200.0);
            for vertex in &geometry.outline.vertices {
                let distance = (vertex.position - centre).hypot();
                assert!(
                    (distance - radius).abs() < 1e-9,
                    "{distance} against {radius}"
                );
            }
            assert!(is_simple_polygon(
                &geometry.outline.points().collect::<Vec<_>>()
            ));
            // pi r^2, less at most the flattening's chords (tolerance times the perimeter).
            let disk = PI * radius * radius;
            for area in [
                geometry.painted_area(),
                geometry.mesh_area(),
                geometry.outline.signed_area(),
                painted_area(&s, tolerance),
            ] {
                assert!(
                    area <= disk && area >= disk - 2.0 * PI * radius * tolerance,
                    "{area} against {disk}"
                );
            }
            // The region is the outline's disk: one contour.
            assert_eq!(geometry.region_contours().len(), 1);
        }
    }
}

#[test]
fn two_identical_points_of_degree_one_are_a_dot() {
    let s = stroke(
        vec![
            control(40.0, 60.0, [3.0, 7.0]),
            control(40.0, 60.0, [5.0, 2.0]),
        ],
        1,
        Caps {
            start: Cap::Flat,
            end: Cap::Point { length: 3.0 },
        },
        OutlineMode::Exact,
    );
    let geometry = StrokeGeometry::new(&s, &GeometryOptions::tolerance(0.01));
    // Linear radii: the largest is an end's.
    assert_eq!(geometry.skeleton.dot_radius(), Some(7.0));
    let area = geometry.painted_area();
    assert!((area - PI * 49.0).abs() < 2.0 * PI * 7.0 * 0.01, "{area}");
    // A tap of zero radius paints nothing, without NaN.
    let zero = stroke(
        vec![control(1.0, 2.0, [0.0; 2]), control(1.0, 2.0, [0.0; 2])],
        1,
        Caps::default(),
        OutlineMode::Exact,
    );
    let geometry = StrokeGeometry::new(&zero, &GeometryOptions::DEFAULT);
    assert_eq!(geometry.painted_area(), 0.0);
    assert!(geometry.outline.points().all(|p| p == Point::new(1.0, 2.0)));
}

/// Degree 1 from (0, 100) up to the corner (100, 0), the corner twice, then down to (200, 100).
fn corner_run(second: Point, radii: [f64; 2]) -> Stroke {
    stroke(
        vec![
            control(0.0, 100.0, [10.0; 2]),
            control(100.0, 0.0, [radii[0]; 2]),
            control(second.x, second.y, [radii[1]; 2]),
            control(200.0, 100.0, [10.0; 2]),
        ],
        1,
        Caps::default(),
        OutlineMode::Exact,
    )
}

#[test]
fn a_run_of_coincident_points_is_a_round_joint() {
    let corner = Point::new(100.0, 0.0);
    for radii in [[10.0, 10.0], [10.0, 25.0]] {
        let s = corner_run(corner, radii);
        let geometry = StrokeGeometry::new(&s, &GeometryOptions::tolerance(0.05));
        assert_eq!(
            geometry.skeleton.stationary_interval(0.5),
            Some((1.0 / 3.0, 2.0 / 3.0))
        );
        // Side 1 is the outer side of this turn (a right turn on screen): its envelope is
        // simple and runs on with no gap: every step about the corner is short, and the
        // joint's points lie at their radius from the corner, above it (no spike back along
        // the legs).
        let side_one = geometry
            .outline
            .part(xbsc::OutlinePart::Envelope(xbsc::Side::One));
        assert!(is_simple_polygon(&side_one));
        let stations = &geometry.tessellation.stations;
        for pair in stations.windows(2) {
            if pair[0].t >= 1.0 / 3.0 && pair[1].t <= 2.0 / 3.0 {
                let step = (pair[1].envelope[0] - pair[0].envelope[0]).hypot();
                assert!(step < 3.0, "a gap of {step} px at t {}", pair[0].t);
            }
        }
        for station in stations {
            if (1.0 / 3.0..=2.0 / 3.0).contains(&station.t) {
                let r = geometry.skeleton.radius(station.t)[0];
                let offset = station.envelope[0] - corner;
                assert!((offset.hypot() - r).abs() < 1e-9);
                // Between the legs' side-1 normals (up-left and up-right), through straight up.
                assert!(offset.y < -0.6 * r, "a spike: {offset:?} at r {r}");
            }
        }
    }
}

#[test]
fn a_joint_of_equal_radii_paints_the_union_of_its_disks() {
    // The corner disk's outer side: the union of the disks along the skeleton, as a moving
    // point with a round joint would paint it.
    let s = corner_run(Point::new(100.0, 0.0), [10.0, 10.0]);
    let geometry = StrokeGeometry::new(&s, &GeometryOptions::tolerance(0.02));
    let (leg, r) = (100.0 * 2f64.sqrt(), 10.0);
    // Two rectangles, two end half-disks, and at the right-angle corner the outer quarter disk
    // less the inner overlap square.
    let expected = 2.0 * leg * 2.0 * r + PI * r * r + PI * r * r / 4.0 - r * r;
    let area = geometry.painted_area();
    assert!(
        (area - expected).abs() < 0.05 * 2.0 * (2.0 * leg + PI * r),
        "{area} against {expected}"
    );
}

#[test]
fn the_area_is_continuous_as_a_point_moves_onto_its_neighbour() {
    // The corner point's copy comes in from several directions, inside and outside the angle
    // of the legs; every bend is a round joint, so the limit is the coincident run's area.
    let corner = Point::new(100.0, 0.0);
    let at = painted_area(&corner_run(corner, [10.0; 2]), 0.05);
    for direction in [(0.6, 0.8), (1.0, 0.0), (-0.8, 0.6), (0.0, -1.0)] {
        let mut areas = Vec::new();
        for distance in [1e-1, 1e-3, 1e-5, 1e-7] {
            let moved = Point::new(
                corner.x + distance * direction.0,
                corner.y + distance * direction.1,
            );
            areas.push(painted_area(&corner_run(moved, [10.0; 2]), 0.05));
        }
        // Within the flattening's error (0.05 px along a 600 px outline) all the way down.
        for area in &areas {
            assert!((area - at).abs() < 0.05 * 600.0, "{areas:?} against {at}");
        }
        // And at 1e-7 px within 0.1 px² (the two flatten their joints with different steps),
        // where a bevelled bend left 35 px² out.
        let last = areas[areas.len() - 1];
        assert!((last - at).abs() < 0.1, "{areas:?} against {at}");
    }
}
