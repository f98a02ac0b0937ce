//! Closed-form and reference checks of the geometry core: areas, outline structure and
//! orientation, folded and self-overlapping strokes against a rasterised union of disks.

use std::f64::consts::PI;

use kurbo::Point;
use xbsc::{
    mesh_area, painted_area, Cap, Caps, Color, ColorMode, ControlPoint, End, GeometryOptions,
    OutlineMode, OutlinePart, Region, Side, Skeleton, Stroke, StrokeGeometry,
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

fn stroke(points: Vec<ControlPoint>, degree: usize, caps: Caps) -> Stroke {
    Stroke {
        id: "s".into(),
        degree,
        color_mode: ColorMode::Linear,
        outline_mode: OutlineMode::Exact,
        caps,
        points,
        parent: None,
        hidden: false,
        locked: false,
    }
}

/// A straight horizontal skeleton of length `length` with constant radii, evenly spread cubic
/// control points.
fn straight(length: f64, r: [f64; 2], caps: Caps) -> Stroke {
    let points = (0..6)
        .map(|i| control(20.0 + length * i as f64 / 5.0, 50.0, r))
        .collect();
    stroke(points, 3, caps)
}

fn caps(start: Cap, end: Cap) -> Caps {
    Caps { start, end }
}

fn relative_error(got: f64, expected: f64) -> f64 {
    (got - expected).abs() / expected.abs()
}

#[test]
fn straight_round_capped_stroke_has_area_2rl_plus_pi_r2() {
    let (length, r) = (200.0, 12.0);
    let expected = 2.0 * r * length + PI * r * r;
    let s = straight(length, [r, r], Caps::default());
    for mode in [OutlineMode::Exact, OutlineMode::Offset] {
        let mut s = s.clone();
        s.outline_mode = mode;
        let geometry = StrokeGeometry::new(&s, &GeometryOptions::tolerance(0.01));
        // A polygon inscribed in a circle to 0.01 px loses about (2/3) 2πr 0.01 of its area.
        assert!(
            relative_error(geometry.mesh_area(), expected) < 2e-4,
            "mesh {}",
            geometry.mesh_area()
        );
        assert!(
            relative_error(geometry.painted_area(), expected) < 2e-4,
            "painted {}",
            geometry.painted_area()
        );
        assert!(relative_error(painted_area(&s, 0.01), expected) < 2e-4);
        assert!(relative_error(mesh_area(&s, 0.01), expected) < 2e-4);
    }
    // The error shrinks with the tolerance, from below (inscribed polygons).
    let coarse = painted_area(&s, 1.0);
    let fine = painted_area(&s, 0.001);
    assert!(coarse < fine && fine < expected);
    assert!(expected - fine < 0.1 * (expected - coarse));
}

#[test]
fn straight_flat_capped_stroke_has_area_r1_plus_r2_times_l() {
    let (length, r1, r2) = (150.0, 5.0, 17.0);
    let s = straight(length, [r1, r2], caps(Cap::Flat, Cap::Flat));
    let geometry = StrokeGeometry::new(&s, &GeometryOptions::DEFAULT);
    let expected = (r1 + r2) * length;
    assert!(
        relative_error(geometry.mesh_area(), expected) < 1e-12,
        "{}",
        geometry.mesh_area()
    );
    assert!(
        relative_error(geometry.painted_area(), expected) < 1e-12,
        "{}",
        geometry.painted_area()
    );
}

#[test]
fn pointed_caps_add_triangles() {
    // Each pointed cap adds a triangle of base r1 + r2 and height length * (r1 + r2)/2.
    let (length, r1, r2, tip) = (100.0, 4.0, 8.0, 1.5);
    let s = straight(
        length,
        [r1, r2],
        caps(Cap::Point { length: tip }, Cap::Point { length: tip }),
    );
    let triangle = 0.5 * (r1 + r2) * tip * 0.5 * (r1 + r2);
    let expected = (r1 + r2) * length + 2.0 * triangle;
    let geometry = StrokeGeometry::new(&s, &GeometryOptions::DEFAULT);
    assert!(relative_error(geometry.painted_area(), expected) < 1e-12);
    assert!(relative_error(geometry.mesh_area(), expected) < 1e-12);
}

#[test]
fn asymmetric_round_caps_area() {
    // Offset envelopes and constant radii: each round cap of radii r1, r2 spans a quarter turn
    // on each side with ρ = r1 + (r2 − r1) S(s): area ∫ ρ²/2 dθ over θ from π/2 to −π/2.
    let (length, r1, r2) = (120.0, 6.0, 14.0);
    let mut s = straight(length, [r1, r2], Caps::default());
    s.outline_mode = OutlineMode::Offset;
    let steps = 100_000;
    let cap: f64 = (0..steps)
        .map(|k| {
            let u = (k as f64 + 0.5) / steps as f64;
            let smooth = u * u * (3.0 - 2.0 * u);
            let rho = r1 + (r2 - r1) * smooth;
            0.5 * rho * rho * PI / steps as f64
        })
        .sum();
    let expected = (r1 + r2) * length + 2.0 * cap;
    let got = painted_area(&s, 0.005);
    assert!(relative_error(got, expected) < 1e-4, "{got} vs {expected}");
}

#[test]
fn outline_is_closed_ordered_and_right_handed() {
    let s = stroke(
        vec![
            control(10.0, 10.0, [6.0, 3.0]),
            control(80.0, 90.0, [10.0, 4.0]),
            control(160.0, 20.0, [3.0, 9.0]),
            control(240.0, 70.0, [7.0, 7.0]),
        ],
        3,
        caps(Cap::Point { length: 2.0 }, Cap::Round),
    );
    let geometry = StrokeGeometry::new(&s, &GeometryOptions::DEFAULT);
    let outline = &geometry.outline;
    let parts: Vec<OutlinePart> = outline.vertices.iter().map(|v| v.part).collect();
    // The parts come in order: envelope 1, end cap, envelope 2, start cap.
    let mut order = parts.clone();
    order.dedup();
    assert_eq!(
        order,
        vec![
            OutlinePart::Envelope(Side::One),
            OutlinePart::Cap(End::End),
            OutlinePart::Envelope(Side::Two),
            OutlinePart::Cap(End::Start)
        ]
    );
    let skeleton = &geometry.skeleton;
    let first = outline.vertices.first().unwrap();
    assert!(
        (first.position - skeleton.envelope_point(0.0, Side::One, OutlineMode::Exact)).hypot()
            < 1e-12
    );
    // Envelope 1 runs forward in t, envelope 2 backward.
    let t1: Vec<f64> = outline
        .vertices
        .iter()
        .filter(|v| v.part == OutlinePart::Envelope(Side::One))
        .map(|v| v.t)
        .collect();
    let t2: Vec<f64> = outline
        .vertices
        .iter()
        .filter(|v| v.part == OutlinePart::Envelope(Side::Two))
        .map(|v| v.t)
        .collect();
    assert!(t1.windows(2).all(|w| w[0] < w[1]) && t2.windows(2).all(|w| w[0] > w[1]));
    // Interior on the right on screen: positive shoelace area equal to the painted area.
    assert!(outline.signed_area() > 0.0);
    assert!(relative_error(outline.signed_area(), geometry.painted_area()) < 1e-12);
    // The mesh's outline chain is the same polygon.
    let chain: Vec<Point> = geometry
        .mesh
        .outline_indices()
        .iter()
        .map(|&i| geometry.mesh.position(i))
        .collect();
    let points: Vec<Point> = outline.points().collect();
    assert_eq!(chain, points);
    // A point just right of the first edge (on screen) is inside: the skeleton side.
    let (a, b) = (points[0], points[1]);
    let right = Point::new(-(b - a).y, (b - a).x); // rotate +90° on a y-down screen = right turn
    let inside = a.midpoint(b) + (right.to_vec2().normalize() * 0.5);
    assert!(winding(&points, inside) != 0);
    // SVG path data round-trips through kurbo.
    let svg = geometry.outline_svg_path();
    assert!(svg.starts_with('M') && svg.ends_with('Z'));
    assert_eq!(
        kurbo::BezPath::from_svg(&svg).unwrap().elements().len(),
        points.len() + 1
    );
}

#[test]
fn outline_colours_follow_the_sides_and_blend_along_caps() {
    let mut s = straight(100.0, [5.0, 5.0], Caps::default());
    s.points[0].outer = [Some(Color::rgb(0, 255, 0)), None];
    let geometry = StrokeGeometry::new(&s, &GeometryOptions::DEFAULT);
    for v in &geometry.outline.vertices {
        match v.part {
            OutlinePart::Envelope(Side::One) => assert!(close(v.inner, [1.0, 0.0, 0.0, 1.0])),
            OutlinePart::Envelope(Side::Two) => assert!(close(v.inner, [0.0, 0.0, 1.0, 1.0])),
            OutlinePart::Cap(_) => {
                // Red to blue along the cap; the same as the mesh colour at (t, across).
                let color = geometry.skeleton.color_at(v.t, v.across, ColorMode::Linear);
                assert!(color
                    .iter()
                    .zip(v.inner)
                    .all(|(a, b)| (a - b).abs() < 1e-12));
                assert!((v.inner[0] + v.inner[2] - 1.0).abs() < 1e-12);
            }
        }
    }
    // The start cap's outer colour: green where side 1's weight dominates, unset near side 2.
    let start_cap: Vec<_> = geometry
        .outline
        .vertices
        .iter()
        .filter(|v| v.part == OutlinePart::Cap(End::Start))
        .collect();
    assert!(start_cap.last().unwrap().outer.is_some());
    assert!(start_cap.first().unwrap().outer.is_none());
    let first = &geometry.outline.vertices[0];
    assert!(close(first.outer.unwrap(), [0.0, 1.0, 0.0, 1.0]));
}

fn close(a: [f64; 4], b: [f64; 4]) -> bool {
    a.iter().zip(b).all(|(x, y)| (x - y).abs() < 1e-12)
}

#[test]
fn mesh_attributes_and_orientation() {
    let s = stroke(
        vec![
            control(0.0, 0.0, [6.0, 3.0]),
            control(50.0, 40.0, [4.0, 8.0]),
            control(110.0, -20.0, [5.0, 5.0]),
            control(170.0, 30.0, [2.0, 9.0]),
        ],
        3,
        caps(
            Cap::Custom {
                points: vec![[0.7, 0.8], [1.2, 0.0], [0.6, -0.9]],
            },
            Cap::Round,
        ),
    );
    let geometry = StrokeGeometry::new(&s, &GeometryOptions::DEFAULT);
    let mesh = &geometry.mesh;
    for v in &mesh.vertices {
        assert!((0.0..=1.0).contains(&v.t) && (-1.0..=1.0).contains(&v.across));
        let expected = geometry.skeleton.point(v.t);
        if v.across == 0.0 {
            assert!((v.position - expected).hypot() < 1e-9);
        }
    }
    for &triangle in &mesh.triangles {
        assert!(mesh.signed_double_area(triangle) >= 0.0, "{triangle:?}");
    }
    // The triangles tile the region exactly when nothing folds.
    assert!(relative_error(mesh.area(), geometry.painted_area()) < 1e-12);
}

/// The winding number of a closed polygon around `p`.
fn winding(polygon: &[Point], p: Point) -> i32 {
    let mut w = 0;
    for i in 0..polygon.len() {
        let (a, b) = (polygon[i], polygon[(i + 1) % polygon.len()]);
        let cross = (b - a).cross(p - a);
        if a.y <= p.y && b.y > p.y && cross > 0.0 {
            w += 1;
        } else if a.y > p.y && b.y <= p.y && cross < 0.0 {
            w -= 1;
        }
    }
    w
}

/// The area of the union of the stroke's disks `{ |x − c(t)| <= r(t) }` (symmetric radius),
/// rasterised: the disks at 12 000 skeleton samples (a few hundredths of a pixel apart on these
/// strokes) marked on a grid of `cell` px.
fn union_of_disks_area(skeleton: &Skeleton, cell: f64) -> f64 {
    let samples = 12_000;
    let disks: Vec<(Point, f64)> = (0..=samples)
        .map(|k| {
            let t = k as f64 / samples as f64;
            (skeleton.point(t), skeleton.radius(t)[0])
        })
        .collect();
    let pad = disks.iter().map(|d| d.1).fold(0.0, f64::max) + 2.0;
    let min_x = disks.iter().map(|d| d.0.x).fold(f64::INFINITY, f64::min) - pad;
    let min_y = disks.iter().map(|d| d.0.y).fold(f64::INFINITY, f64::min) - pad;
    let max_x = disks
        .iter()
        .map(|d| d.0.x)
        .fold(f64::NEG_INFINITY, f64::max)
        + pad;
    let max_y = disks
        .iter()
        .map(|d| d.0.y)
        .fold(f64::NEG_INFINITY, f64::max)
        + pad;
    let (w, h) = (
        ((max_x - min_x) / cell) as usize + 1,
        ((max_y - min_y) / cell) as usize + 1,
    );
    let mut covered = vec![false; w * h];
    for (c, r) in disks {
        let (x0, x1) = (
            ((c.x - r - min_x) / cell).floor() as usize,
            ((c.x + r - min_x) / cell).ceil() as usize,
        );
        let (y0, y1) = (
            ((c.y - r - min_y) / cell).floor() as usize,
            ((c.y + r - min_y) / cell).ceil() as usize,
        );
        for y in y0..=y1.min(h - 1) {
            let py = min_y + (y as f64 + 0.5) * cell;
            for x in x0..=x1.min(w - 1) {
                let px = min_x + (x as f64 + 0.5) * cell;
                if (px - c.x).powi(2) + (py - c.y).powi(2) <= r * r {
                    covered[y * w + x] = true;
                }
            }
        }
    }
    covered.iter().filter(|&&c| c).count() as f64 * cell * cell
}

#[test]
fn folded_stroke_paints_the_union_of_its_disks() {
    // A tight U-turn whose radius (30) exceeds the skeleton's radius of curvature at the bend:
    // the inner envelope folds into a swallowtail.
    let s = stroke(
        vec![
            control(0.0, 0.0, [30.0; 2]),
            control(70.0, 0.0, [30.0; 2]),
            control(70.0, 50.0, [30.0; 2]),
            control(0.0, 50.0, [30.0; 2]),
        ],
        3,
        Caps::default(),
    );
    let geometry = StrokeGeometry::new(&s, &GeometryOptions::tolerance(0.02));
    assert!(
        geometry.mesh.has_inverted_triangle(0.0),
        "the test stroke must fold"
    );
    let reference = union_of_disks_area(&geometry.skeleton, 0.25);
    let painted = geometry.painted_area();
    // The grid estimate is good to about the boundary length times a few hundredths of a cell.
    assert!(
        relative_error(painted, reference) < 3e-3,
        "painted {painted} vs disks {reference}"
    );
    assert!(
        geometry.mesh_area() > painted * 1.01,
        "the fold is counted twice by the mesh"
    );
    assert!(relative_error(painted_area(&s, 0.02), painted) < 1e-9);
}

#[test]
fn self_overlapping_stroke_paints_the_union_of_its_disks() {
    // A loop: the skeleton crosses itself, the stroke overlaps itself.
    let s = stroke(
        vec![
            control(0.0, 0.0, [8.0; 2]),
            control(120.0, 0.0, [8.0; 2]),
            control(120.0, 100.0, [8.0; 2]),
            control(50.0, 100.0, [8.0; 2]),
            control(50.0, -60.0, [8.0; 2]),
        ],
        3,
        Caps::default(),
    );
    let geometry = StrokeGeometry::new(&s, &GeometryOptions::tolerance(0.02));
    let reference = union_of_disks_area(&geometry.skeleton, 0.25);
    let painted = geometry.painted_area();
    assert!(
        relative_error(painted, reference) < 3e-3,
        "painted {painted} vs disks {reference}"
    );
    assert!(
        geometry.mesh_area() > painted + 100.0,
        "the crossing is counted twice by the mesh"
    );
    // The region has a hole where the loop closes around empty canvas.
    let contours = geometry.region_contours();
    assert!(contours.len() >= 2, "{} contours", contours.len());
    let areas: Vec<f64> = contours
        .iter()
        .map(|c| xbsc::outline::shoelace(c.iter().copied()))
        .collect();
    assert!(
        areas.iter().any(|&a| a > 0.0) && areas.iter().any(|&a| a < 0.0),
        "{areas:?}"
    );
}

#[test]
fn degenerate_strokes_give_sane_geometry() {
    let all_equal = stroke(
        vec![control(50.0, 50.0, [10.0, 10.0]); 4],
        3,
        Caps::default(),
    );
    let geometry = StrokeGeometry::new(&all_equal, &GeometryOptions::tolerance(0.01));
    // A single disk.
    assert!(
        relative_error(geometry.painted_area(), PI * 100.0) < 1e-3,
        "{}",
        geometry.painted_area()
    );
    let zero = stroke(
        vec![
            control(0.0, 0.0, [0.0; 2]),
            control(10.0, 5.0, [0.0; 2]),
            control(20.0, 0.0, [0.0; 2]),
        ],
        2,
        Caps::default(),
    );
    let geometry = StrokeGeometry::new(&zero, &GeometryOptions::DEFAULT);
    assert_eq!(geometry.painted_area(), 0.0);
    assert_eq!(geometry.mesh_area(), 0.0);
    // Zero radius mid-stroke pinches the outline to a point; the area is still right.
    let pinched = stroke(
        vec![
            control(0.0, 0.0, [5.0; 2]),
            control(50.0, 0.0, [0.0; 2]),
            control(100.0, 0.0, [5.0; 2]),
        ],
        1,
        caps(Cap::Flat, Cap::Flat),
    );
    let geometry = StrokeGeometry::new(&pinched, &GeometryOptions::DEFAULT);
    // Two triangles of base 10 and height 50, with the exact envelope's slant ignored: the
    // offset outline gives exactly 500; the exact one slightly less (cos of the slope).
    let mut offset = pinched.clone();
    offset.outline_mode = OutlineMode::Offset;
    assert!(relative_error(painted_area(&offset, 0.1), 500.0) < 1e-9);
    assert!(geometry.painted_area() > 490.0 && geometry.painted_area() <= 500.0 + 1e-9);
}

#[test]
fn fast_path_agrees_with_the_boolean_union() {
    let s = stroke(
        vec![
            control(0.0, 0.0, [6.0, 3.0]),
            control(50.0, 40.0, [4.0, 8.0]),
            control(110.0, -20.0, [5.0, 5.0]),
            control(170.0, 30.0, [2.0, 9.0]),
        ],
        3,
        Caps::default(),
    );
    let geometry = StrokeGeometry::new(&s, &GeometryOptions::DEFAULT);
    let union = Region::union(&geometry.mesh);
    assert!(
        relative_error(union.area, geometry.painted_area()) < 1e-12,
        "{} vs {}",
        union.area,
        geometry.painted_area()
    );
}
