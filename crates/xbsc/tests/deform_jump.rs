//! The `deform_jump` case: a degree-5 stroke whose last two control points coincide (position
//! and radii), so the skeleton is stationary at its end. Its areas must be continuous when every
//! radius is scaled by a factor near 1; the end's envelope direction used to come from the ratio
//! of two rounding noises there, and jumped by ±40 px² for a 0.02 px radius change.

use xbsc::{
    Cap, Caps, Color, ControlPoint, GeometryOptions, OutlineMode, Side, Skeleton, Stroke,
    StrokeGeometry,
};

fn control(x: f64, y: f64, r: [f64; 2]) -> ControlPoint {
    ControlPoint {
        x,
        y,
        r,
        color: [Color::rgb(0, 0, 255), Color::rgb(255, 255, 0)],
        outer: [None, None],
    }
}

/// The stroke of the CLI's `deform_jump.json`, radii scaled by `factor`.
fn deform_jump(factor: f64, caps: Caps) -> Stroke {
    let points = [
        (50.0, 150.0, [90.0, 5.0]),
        (120.0, 100.0, [1.0, 80.0]),
        (130.0, 190.0, [40.0, 40.0]),
        (60.0, 120.0, [0.0, 30.0]),
        (250.0, 150.0, [5.0, 5.0]),
        (250.0, 150.0, [5.0, 5.0]),
    ]
    .iter()
    .map(|&(x, y, r): &(f64, f64, [f64; 2])| control(x, y, r.map(|r| r * factor)))
    .collect();
    Stroke {
        id: "fold".into(),
        degree: 5,
        color_mode: Default::default(),
        outline_mode: OutlineMode::Exact,
        caps,
        points,
        parent: None,
        hidden: false,
        locked: false,
    }
}

fn cap_variants() -> [(&'static str, Caps); 3] {
    [
        (
            "custom/point",
            Caps {
                start: Cap::Custom {
                    points: vec![[1.0, 0.5], [1.5, 0.0], [1.0, -0.5]],
                },
                end: Cap::Point { length: 3.0 },
            },
        ),
        (
            "round",
            Caps {
                start: Cap::Round,
                end: Cap::Round,
            },
        ),
        (
            "flat",
            Caps {
                start: Cap::Flat,
                end: Cap::Flat,
            },
        ),
    ]
}

#[test]
fn deform_jump_areas_are_continuous_in_a_radius_scale() {
    // Before the fix, f = 0.9998 / 1 / 1.0002 gave painted areas 11189.6 / 11231.8 / 11168.4:
    // second differences of about 100 px². A smooth area has A'' h² ≈ 0 here, and both areas
    // may move by the flattening's own changes, far below 2 px² at these tolerances.
    for (name, caps) in cap_variants() {
        for tolerance in [0.1, 0.02] {
            let options = GeometryOptions::DEFAULT.with_tolerance(tolerance);
            let areas = [0.9998, 1.0, 1.0002].map(|f| {
                let geometry = StrokeGeometry::new(&deform_jump(f, caps.clone()), &options);
                [geometry.painted_area(), geometry.mesh_area()]
            });
            for (k, what) in ["painted", "mesh"].iter().enumerate() {
                let second = areas[2][k] - 2.0 * areas[1][k] + areas[0][k];
                assert!(
                    second.abs() < 2.0,
                    "{name} tol {tolerance}: {what} areas {:?} (second difference {second})",
                    areas.map(|a| a[k])
                );
            }
        }
    }
}

#[test]
fn deform_jump_end_envelope_is_the_limit_from_inside() {
    // At the stationary end the envelope point is the limit of the envelope points as t → 1⁻
    // (q → −r''/|c''| by L'Hôpital), for every radius scale; before the fix it sat anywhere
    // between q = −0.99 and +0.99, up to 10 px away.
    for f in [0.9998, 1.0, 1.0002] {
        let skeleton = Skeleton::new(&deform_jump(f, cap_variants()[0].1.clone()));
        for side in Side::BOTH {
            let end = skeleton.envelope_point(1.0, side, OutlineMode::Exact);
            let inside = skeleton.envelope_point(1.0 - 1e-6, side, OutlineMode::Exact);
            assert!(
                (end - inside).hypot() < 1e-4,
                "f {f} {side:?}: {end:?} vs {inside:?}"
            );
        }
    }
}
