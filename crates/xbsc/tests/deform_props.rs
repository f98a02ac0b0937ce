//! Seeded property tests: on random valid strokes, any squash or stretch either succeeds with
//! the area kept and a valid scene out, or fails with an error; never a panic, never NaN.

use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};
use xbsc::deform::{
    deform_scene, AnnealOptions, AreaKind, AreaMeasure, Axis, DeformOptions, Method,
    SceneConstraints, Selection, Squash,
};
use xbsc::{
    Canvas, Cap, Caps, Color, ColorMode, ControlPoint, DiffusionExtent, OutlineMode, Scene, Side,
    Stroke,
};

fn stroke_strategy() -> impl Strategy<Value = Stroke> {
    let point = (0.0..400.0f64, 0.0..400.0f64, 0.0..40.0f64, 0.0..40.0f64);
    (
        1usize..=4,
        prop::collection::vec(point, 5..9),
        0usize..4,
        any::<bool>(),
    )
        .prop_map(|(degree, points, cap, offset)| {
            let cap = match cap {
                0 => Cap::Round,
                1 => Cap::Flat,
                2 => Cap::Point { length: 1.5 },
                _ => Cap::Custom {
                    points: vec![[0.8, 0.5], [1.0, -0.3]],
                },
            };
            Stroke {
                id: "s".into(),
                degree,
                color_mode: ColorMode::Linear,
                outline_mode: if offset {
                    OutlineMode::Offset
                } else {
                    OutlineMode::Exact
                },
                caps: Caps {
                    start: cap.clone(),
                    end: cap,
                },
                points: points
                    .into_iter()
                    .map(|(x, y, r1, r2)| ControlPoint {
                        x,
                        y,
                        r: [r1, r2],
                        color: [Color::BLACK; 2],
                        outer: [None; 2],
                    })
                    .collect(),
                parent: None,
                hidden: false,
                locked: false,
            }
        })
}

fn scene(stroke: Stroke) -> Scene {
    let canvas = Canvas {
        width: 400.0,
        height: 400.0,
        background: Color::WHITE,
        diffusion: DiffusionExtent::Strokes,
    };
    Scene {
        canvas,
        strokes: vec![stroke],
        animation: None,
    }
}

#[test]
fn random_strokes_deform_or_fail_cleanly() {
    let config = Config {
        cases: 96,
        failure_persistence: None,
        ..Config::default()
    };
    let mut runner =
        TestRunner::new_with_rng(config, TestRng::from_seed(RngAlgorithm::ChaCha, &[5; 32]));
    let (succeeded, failed) = (std::cell::Cell::new(0), std::cell::Cell::new(0));
    let case = (
        stroke_strategy(),
        0.2..4.0f64,
        -180.0..180.0f64,
        0usize..3,
        0usize..3,
        any::<bool>(),
    );
    runner
        .run(&case, |(stroke, factor, degrees, locks, kind, anneal)| {
            let scene = scene(stroke);
            prop_assume!(scene.validate().is_ok());
            let mut constraints = SceneConstraints::default();
            for point in 0..locks {
                constraints.lock_radius("s", point, Side::One);
                constraints.fix_point("s", point + 1);
            }
            let method = if anneal {
                Method::Anneal(AnnealOptions::DEFAULT.with_iterations(60))
            } else {
                Method::default()
            };
            let area = AreaMeasure::new(if kind == 0 {
                AreaKind::Mesh
            } else {
                AreaKind::Painted
            });
            let squash = Squash::new(factor).with_axis(Axis::Degrees(degrees));
            match deform_scene(
                &scene,
                &Selection::All,
                &constraints,
                &squash,
                &DeformOptions { method, area },
            ) {
                Ok(deformed) => {
                    succeeded.set(succeeded.get() + 1);
                    prop_assert!(deformed.scene.validate().is_ok());
                    let report = &deformed.reports[0];
                    prop_assert!(
                        report.area_after.is_finite() && report.relative_error.is_finite()
                    );
                    if !anneal && report.area_before > 1.0 {
                        // The exact solver's tolerance, met also on folded strokes: the painted
                        // area is smooth in the radii (see `xbsc::region`).
                        prop_assert!(
                            report.relative_error <= 1e-9,
                            "relative error {}",
                            report.relative_error
                        );
                    }
                }
                Err(error) => {
                    failed.set(failed.get() + 1);
                    prop_assert!(!error.to_string().is_empty());
                }
            }
            Ok(())
        })
        .unwrap();
    // Most random requests are reachable; the rest must be the clear errors counted here.
    assert!(
        succeeded.get() > 3 * failed.get(),
        "{} succeeded, {} failed",
        succeeded.get(),
        failed.get()
    );
}
