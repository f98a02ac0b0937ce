//! The painted area is a smooth function of the radii, also where the mesh folds or overlaps
//! itself (the boolean union case): the exact deformation solver needs relative steps far below
//! its 1e-9 tolerance.

use xbsc::{painted_area, Caps, Color, ControlPoint, Scene, Stroke, StrokeGeometry};

fn control(x: f64, y: f64, r: f64) -> ControlPoint {
    ControlPoint {
        x,
        y,
        r: [r; 2],
        color: [Color::BLACK; 2],
        outer: [None; 2],
    }
}

fn stroke(points: Vec<ControlPoint>) -> Stroke {
    Stroke {
        id: "s".into(),
        degree: 3,
        color_mode: Default::default(),
        outline_mode: Default::default(),
        caps: Caps::default(),
        points,
        parent: None,
        hidden: false,
        locked: false,
    }
}

fn example_stroke(name: &str, id: &str) -> Stroke {
    let path = format!("{}/../../examples/{name}", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).unwrap();
    Scene::from_json_str(&text)
        .unwrap()
        .stroke(id)
        .unwrap()
        .clone()
}

fn scaled(stroke: &Stroke, factor: f64) -> Stroke {
    let mut out = stroke.clone();
    for p in &mut out.points {
        p.r = p.r.map(|r| r * factor);
    }
    out
}

/// Over `s = base + k h`, `k = 0..=16`, with every radius scaled by `s`: the largest deviation
/// of the first differences of the painted area from their mean, and that mean, both relative
/// to the area. For a smooth area the deviation is the curvature term `A'' h²` (about 1e-14 of
/// the area for h = 1e-7) plus f64 rounding.
fn roughness(stroke: &Stroke, base: f64, h: f64, tolerance: f64) -> (f64, f64) {
    let areas: Vec<f64> = (0..=16)
        .map(|k| painted_area(&scaled(stroke, base + k as f64 * h), tolerance))
        .collect();
    let steps: Vec<f64> = areas.windows(2).map(|w| w[1] - w[0]).collect();
    let mean = steps.iter().sum::<f64>() / steps.len() as f64;
    let worst = steps.iter().map(|d| (d - mean).abs()).fold(0.0, f64::max);
    (worst / areas[0], mean / areas[0])
}

#[test]
fn painted_area_of_folded_strokes_is_smooth_in_the_radii() {
    let u_turn = stroke(vec![
        control(0.0, 0.0, 30.0),
        control(70.0, 0.0, 30.0),
        control(70.0, 50.0, 30.0),
        control(0.0, 50.0, 30.0),
    ]);
    let cases = [
        ("u-turn", u_turn, 1.0),
        ("apple stem x3", example_stroke("apple.json", "stem"), 3.0),
        (
            "apple body-left",
            example_stroke("apple.json", "body-left"),
            1.0,
        ),
        (
            "apple body-right",
            example_stroke("apple.json", "body-right"),
            1.0,
        ),
    ];
    for (name, s, base) in cases {
        let geometry = StrokeGeometry::new(&scaled(&s, base), &Default::default());
        assert!(
            geometry.mesh.has_inverted_triangle(0.0),
            "{name} must fold to exercise the union"
        );
        // Measured: at most 4e-14 of the area (the 32-bit union grid gave 4e-10 to 2e-9).
        let (rough, slope) = roughness(&s, base, 1e-7, 0.1);
        assert!(
            slope > 1e-8,
            "{name}: the area must grow with the radii ({slope:e})"
        );
        assert!(
            rough <= 1e-12,
            "{name}: first differences vary by {rough:e} of the area"
        );
    }
}
