//! Squash and stretch with the area kept, on a vase with markings (paper Figs. 13 and 14):
//! areas restored, constraints respected bit for bit, seeds reproducible, markings inside their
//! parent, impossible targets refused.

use kurbo::Point;
use xbsc::deform::{
    deform_scene, AnnealOptions, AreaKind, AreaMeasure, Axis, DeformError, DeformOptions,
    DeformPlan, Method, SceneConstraints, Selection, Squash, SquashMode, Unreachable,
};
use xbsc::{GeometryOptions, Scene, Side, Stroke, StrokeGeometry};

/// A vase stroke with three markings, kept with the tests so that they do not change when
/// the example gallery does.
fn vase() -> Scene {
    Scene::from_json_str(include_str!("deform_vase.json")).unwrap()
}

/// The gallery's vase too, when it is there.
fn vases() -> Vec<(String, Scene)> {
    let mut scenes = vec![("tests/deform_vase.json".to_owned(), vase())];
    let example = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/vase.json");
    if let Ok(text) = std::fs::read_to_string(example) {
        scenes.push((
            "examples/vase.json".to_owned(),
            Scene::from_json_str(&text).unwrap(),
        ));
    }
    scenes
}

fn options(kind: AreaKind, method: Method) -> DeformOptions {
    DeformOptions {
        method,
        area: AreaMeasure::new(kind),
    }
}

fn exact() -> Method {
    Method::default()
}

fn anneal(iterations: usize, seed: u64) -> Method {
    Method::Anneal(
        AnnealOptions::DEFAULT
            .with_iterations(iterations)
            .with_seed(seed),
    )
}

fn all() -> SceneConstraints {
    SceneConstraints::default()
}

fn area(kind: AreaKind, stroke: &Stroke) -> f64 {
    AreaMeasure::new(kind).measure(stroke)
}

#[test]
fn exact_solver_restores_both_areas_to_1e_9() {
    for (name, scene) in vases() {
        for kind in [AreaKind::Painted, AreaKind::Mesh] {
            for (factor, axis) in [
                (0.6, Axis::Y),
                (1.5, Axis::Y),
                (0.8, Axis::X),
                (1.3, Axis::Degrees(30.0)),
            ] {
                let squash = Squash::new(factor).with_axis(axis);
                let deformed = deform_scene(
                    &scene,
                    &Selection::All,
                    &all(),
                    &squash,
                    &options(kind, exact()),
                )
                .unwrap();
                for report in &deformed.reports {
                    let before = area(kind, scene.stroke(&report.stroke).unwrap());
                    let after = area(kind, deformed.scene.stroke(&report.stroke).unwrap());
                    assert_eq!(report.area_before, before);
                    assert_eq!(report.area_after, after);
                    assert!(
                        (after - before).abs() <= 1e-9 * before,
                        "{name} {kind:?} {factor} {axis:?} {}: relative error {}",
                        report.stroke,
                        (after - before).abs() / before
                    );
                    assert!(
                        report.iterations <= 16,
                        "{} area evaluations",
                        report.iterations
                    );
                }
                deformed.scene.validate().unwrap();
            }
        }
    }
}

#[test]
fn squash_scales_the_skeleton_along_the_axis_only_and_widens_the_stroke() {
    let scene = vase();
    let plan = DeformPlan::new(&scene, &Selection::Strokes(vec!["vase".into()]), &all()).unwrap();
    let pivot = plan.default_pivot();
    let deformed = plan
        .apply(&Squash::new(0.6), &DeformOptions::default())
        .unwrap();
    let (before, after) = (
        scene.stroke("vase").unwrap(),
        deformed.scene.stroke("vase").unwrap(),
    );
    for (a, b) in before.points.iter().zip(&after.points) {
        assert_eq!(
            a.x.to_bits(),
            b.x.to_bits(),
            "x changed by a squash along y"
        );
        assert!((b.y - pivot.y - 0.6 * (a.y - pivot.y)).abs() < 1e-9);
        // A squash along the skeleton must widen it to keep the area.
        assert!(b.r[0] > a.r[0] && b.r[1] > a.r[1]);
    }
    // The default pivot is the centre of the control points' bounding box.
    assert_eq!(pivot, Point::new(350.0, 350.0));
}

#[test]
fn annealing_meets_half_a_percent_in_1000_iterations_and_improves_with_more() {
    for (name, scene) in vases() {
        let error = |iterations: usize, factor: f64| {
            let deformed = deform_scene(
                &scene,
                &Selection::All,
                &all(),
                &Squash::new(factor),
                &options(AreaKind::Painted, anneal(iterations, 7)),
            )
            .unwrap();
            let report = &deformed.reports[0];
            let trace = &report.anneal.as_ref().unwrap().trace;
            assert_eq!(trace.len(), iterations);
            assert!(trace.iter().all(|e| e.is_finite() && *e >= 0.0));
            let stroke = deformed.scene.stroke("vase").unwrap();
            assert!(stroke.points.iter().all(|p| p.r[0] >= 0.0 && p.r[1] >= 0.0));
            report.relative_error
        };
        for factor in [0.6, 1.5] {
            let (e100, e1000) = (error(100, factor), error(1000, factor));
            assert!(
                e1000 <= 0.005,
                "{name} squash {factor}: 1000 iterations left {e1000}"
            );
            assert!(
                e1000 < e100,
                "{name} squash {factor}: {e100} after 100, {e1000} after 1000"
            );
        }
    }
}

#[test]
fn the_same_seed_gives_the_same_scene_bit_for_bit() {
    let scene = vase();
    let run = |seed| {
        deform_scene(
            &scene,
            &Selection::All,
            &all(),
            &Squash::new(0.7),
            &options(AreaKind::Mesh, anneal(200, seed)),
        )
        .unwrap()
    };
    let (a, b, c) = (run(11), run(11), run(12));
    assert_eq!(a.scene.to_json_string(), b.scene.to_json_string());
    assert_eq!(a.reports, b.reports);
    assert_ne!(a.scene, c.scene);
}

#[test]
fn locked_radii_and_fixed_points_do_not_move_at_all() {
    let scene = vase();
    let mut constraints = SceneConstraints::default();
    constraints.lock_radius("vase", 0, Side::One);
    constraints.lock_radius("vase", 3, Side::Two);
    constraints.lock_radius("vase", 6, Side::One);
    constraints.fix_point("vase", 6);
    constraints.fix_point("vase", 2);
    for method in [exact(), anneal(300, 5)] {
        for factor in [0.6, 1.5] {
            let deformed = deform_scene(
                &scene,
                &Selection::All,
                &constraints,
                &Squash::new(factor),
                &options(AreaKind::Painted, method),
            )
            .unwrap();
            let (before, after) = (
                scene.stroke("vase").unwrap(),
                deformed.scene.stroke("vase").unwrap(),
            );
            let bits = |stroke: &Stroke, i: usize| {
                let p = &stroke.points[i];
                [
                    p.x.to_bits(),
                    p.y.to_bits(),
                    p.r[0].to_bits(),
                    p.r[1].to_bits(),
                ]
            };
            assert_eq!(
                before.points[0].r[0].to_bits(),
                after.points[0].r[0].to_bits()
            );
            assert_eq!(
                before.points[3].r[1].to_bits(),
                after.points[3].r[1].to_bits()
            );
            assert_eq!(
                before.points[6].r[0].to_bits(),
                after.points[6].r[0].to_bits()
            );
            assert_eq!(bits(before, 6)[..2], bits(after, 6)[..2]);
            assert_eq!(bits(before, 2)[..2], bits(after, 2)[..2]);
            // The free ones did move.
            assert_ne!(before.points[1].r[0], after.points[1].r[0]);
            assert_ne!(before.points[1].y, after.points[1].y);
        }
    }
}

/// The winding number of `contours` around `p` (non-zero: inside).
fn winding(contours: &[Vec<Point>], p: Point) -> i32 {
    let mut winding = 0;
    for contour in contours {
        for (i, &a) in contour.iter().enumerate() {
            let b = contour[(i + 1) % contour.len()];
            let cross = (b.x - a.x) * (p.y - a.y) - (p.x - a.x) * (b.y - a.y);
            if a.y <= p.y && b.y > p.y && cross > 0.0 {
                winding += 1;
            } else if a.y > p.y && b.y <= p.y && cross < 0.0 {
                winding -= 1;
            }
        }
    }
    winding
}

#[test]
fn markings_stay_inside_their_parent_after_squash_and_stretch() {
    for (name, scene) in vases() {
        let markings: Vec<&Stroke> = scene.markings().collect();
        assert!(!markings.is_empty(), "{name} has no markings");
        for factor in [0.6, 1.5] {
            for method in [exact(), anneal(300, 3)] {
                let deformed = deform_scene(
                    &scene,
                    &Selection::All,
                    &all(),
                    &Squash::new(factor),
                    &options(AreaKind::Painted, method),
                )
                .unwrap();
                for marking in &markings {
                    let parent_id = marking.parent.as_deref().unwrap();
                    let parent = deformed.scene.stroke(parent_id).unwrap();
                    let region =
                        StrokeGeometry::new(parent, &GeometryOptions::DEFAULT).region_contours();
                    let moved = deformed.scene.stroke(&marking.id).unwrap();
                    assert_ne!(
                        moved.points, marking.points,
                        "{name}: {} did not follow",
                        marking.id
                    );
                    for (index, point) in moved.points.iter().enumerate() {
                        let p = Point::new(point.x, point.y);
                        let original = Point::new(marking.points[index].x, marking.points[index].y);
                        let was_inside = winding(
                            &StrokeGeometry::new(
                                scene.stroke(parent_id).unwrap(),
                                &GeometryOptions::DEFAULT,
                            )
                            .region_contours(),
                            original,
                        ) != 0;
                        assert!(
                            was_inside || name.starts_with("examples"),
                            "{name}: {} point {index} starts outside",
                            marking.id
                        );
                        if was_inside {
                            assert_ne!(
                                winding(&region, p),
                                0,
                                "{name} {factor}: {} point {index} left {parent_id}",
                                marking.id
                            );
                        }
                    }
                }
            }
        }
    }
}

#[test]
fn markings_bend_with_a_squash_and_scale_with_the_local_width() {
    let scene = vase();
    let deformed = deform_scene(
        &scene,
        &Selection::All,
        &all(),
        &Squash::new(0.6),
        &DeformOptions::default(),
    )
    .unwrap();
    let (before, after) = (
        scene.stroke("band").unwrap(),
        deformed.scene.stroke("band").unwrap(),
    );
    // The band runs across the belly: the squash brings it up toward the pivot and the wider
    // vase stretches it sideways, with thicker lines.
    let span = |s: &Stroke| s.points.last().unwrap().x - s.points[0].x;
    assert!(span(after) > span(before));
    assert!(after
        .points
        .iter()
        .zip(&before.points)
        .all(|(a, b)| a.r[0] > b.r[0]));
    assert!(after
        .points
        .iter()
        .zip(&before.points)
        .all(|(a, b)| (a.y - 350.0).abs() < (b.y - 350.0).abs()));
}

#[test]
fn a_group_shares_one_pivot_and_each_stroke_keeps_its_own_area() {
    let mut scene = vase();
    let mut second = scene.stroke("vase").unwrap().clone();
    second.id = "vase-2".into();
    for point in &mut second.points {
        point.x += 100.0;
        point.y += 60.0;
        point.r = point.r.map(|r| 0.5 * r);
    }
    scene.strokes.push(second);
    let selection = Selection::Strokes(vec!["vase".into(), "vase-2".into()]);
    let plan = DeformPlan::new(&scene, &selection, &all()).unwrap();
    // The bounding box of both: y from 130 to 630, x from 350 to 450.
    assert_eq!(plan.default_pivot(), Point::new(400.0, 380.0));
    assert_eq!(plan.solved_ids().collect::<Vec<_>>(), ["vase", "vase-2"]);
    assert_eq!(
        plan.follower_ids().collect::<Vec<_>>(),
        ["band", "wave", "neck-ring"]
    );
    let deformed = plan
        .apply(&Squash::new(0.7), &DeformOptions::default())
        .unwrap();
    for id in ["vase", "vase-2"] {
        let (before, after) = (
            scene.stroke(id).unwrap(),
            deformed.scene.stroke(id).unwrap(),
        );
        assert!(
            (area(AreaKind::Painted, after) / area(AreaKind::Painted, before) - 1.0).abs() <= 1e-9
        );
        for (a, b) in before.points.iter().zip(&after.points) {
            assert!((b.y - 380.0 - 0.7 * (a.y - 380.0)).abs() < 1e-9);
        }
    }
}

#[test]
fn impossible_targets_are_clear_errors_and_change_nothing() {
    let scene = vase();
    let text = scene.to_json_string();
    let mut everything = SceneConstraints::default();
    for point in 0..scene.stroke("vase").unwrap().points.len() {
        everything.lock_radius("vase", point, Side::One);
        everything.lock_radius("vase", point, Side::Two);
    }
    for method in [exact(), anneal(100, 1)] {
        let error = deform_scene(
            &scene,
            &Selection::All,
            &everything,
            &Squash::new(0.6),
            &options(AreaKind::Painted, method),
        )
        .unwrap_err();
        assert!(
            matches!(
                error,
                DeformError::TargetUnreachable {
                    reason: Unreachable::EveryRadiusLocked,
                    ..
                }
            ),
            "{error}"
        );
        assert!(
            error.to_string().contains("\"vase\"") && error.to_string().contains("locked"),
            "{error}"
        );
    }
    // Stretching with only a sliver free: even zero free radii leave too much area.
    let mut most = SceneConstraints::default();
    for point in 0..7 {
        most.lock_radius("vase", point, Side::One);
        if point != 3 {
            most.lock_radius("vase", point, Side::Two);
        }
    }
    let error = deform_scene(
        &scene,
        &Selection::All,
        &most,
        &Squash::new(3.0),
        &DeformOptions::default(),
    )
    .unwrap_err();
    assert!(
        matches!(
            error,
            DeformError::TargetUnreachable {
                reason: Unreachable::NeedsNegativeRadii { .. },
                ..
            }
        ),
        "{error}"
    );
    assert!(error.to_string().contains("negative"), "{error}");
    assert_eq!(scene.to_json_string(), text);
}

#[test]
fn bad_requests_name_what_is_wrong() {
    let scene = vase();
    let run = |selection: Selection, constraints: SceneConstraints, squash: Squash| {
        deform_scene(
            &scene,
            &selection,
            &constraints,
            &squash,
            &DeformOptions::default(),
        )
        .unwrap_err()
        .to_string()
    };
    let only_vase = || Selection::Strokes(vec!["vase".into()]);
    let message = run(
        Selection::Strokes(vec!["jug".into()]),
        all(),
        Squash::new(0.5),
    );
    assert!(message.contains("\"jug\""), "{message}");
    let mut far = SceneConstraints::default();
    far.fix_point("vase", 7);
    let message = run(only_vase(), far, Squash::new(0.5));
    assert!(
        message.contains("control point 7") && message.contains("has 7"),
        "{message}"
    );
    let mut on_marking = SceneConstraints::default();
    on_marking.lock_radius("band", 0, Side::One);
    let message = run(only_vase(), on_marking, Squash::new(0.5));
    assert!(message.contains("\"band\""), "{message}");
    for factor in [0.0, -2.0, f64::NAN, f64::INFINITY] {
        let message = run(only_vase(), all(), Squash::new(factor));
        assert!(message.contains("factor"), "{message}");
    }
    let message = run(Selection::Strokes(vec![]), all(), Squash::new(0.5));
    assert!(message.contains("no stroke"), "{message}");
}

#[test]
fn a_marking_selected_without_its_parent_is_solved_on_its_own() {
    let scene = vase();
    let deformed = deform_scene(
        &scene,
        &Selection::Strokes(vec!["band".into()]),
        &all(),
        &Squash::new(0.5),
        &DeformOptions::default(),
    )
    .unwrap();
    assert_eq!(deformed.reports.len(), 1);
    assert_eq!(deformed.reports[0].stroke, "band");
    assert!(deformed.reports[0].relative_error <= 1e-9);
    assert_eq!(deformed.scene.stroke("vase"), scene.stroke("vase"));
}

#[test]
fn markings_of_markings_follow_in_order_and_listed_markings_follow_their_listed_parent() {
    let mut scene = vase();
    let mut dot = scene.stroke("band").unwrap().clone();
    dot.id = "dot".into();
    dot.parent = Some("band".into());
    dot.points.truncate(2);
    dot.degree = 1;
    for point in &mut dot.points {
        point.x += 40.0;
        point.y += 1.0;
        point.r = [1.5, 1.5];
    }
    scene.strokes.insert(0, dot);
    let selection = Selection::Strokes(vec!["dot".into(), "band".into(), "vase".into()]);
    let plan = DeformPlan::new(&scene, &selection, &all()).unwrap();
    assert_eq!(plan.solved_ids().collect::<Vec<_>>(), ["vase"]);
    let followers: Vec<&str> = plan.follower_ids().collect();
    let position = |id: &str| followers.iter().position(|f| *f == id).unwrap();
    assert!(position("band") < position("dot"), "{followers:?}");
    let deformed = plan
        .apply(&Squash::new(0.6), &DeformOptions::default())
        .unwrap();
    let (before, after) = (
        scene.stroke("dot").unwrap(),
        deformed.scene.stroke("dot").unwrap(),
    );
    assert!(after
        .points
        .iter()
        .zip(&before.points)
        .all(|(a, b)| a.y != b.y && a.r[0] != b.r[0]));
}

#[test]
fn extreme_factors_are_errors_not_panics() {
    let scene = vase();
    for factor in [1e9, 1e-9] {
        let result = deform_scene(
            &scene,
            &Selection::All,
            &all(),
            &Squash::new(factor),
            &DeformOptions::default(),
        );
        match result {
            Ok(deformed) => deformed.scene.validate().unwrap(),
            Err(error) => assert!(!error.to_string().is_empty()),
        }
    }
    let error = deform_scene(
        &scene,
        &Selection::All,
        &all(),
        &Squash::new(1e9),
        &DeformOptions::default(),
    )
    .unwrap_err();
    assert!(
        matches!(error, DeformError::CoordinateOutOfRange { .. }),
        "{error}"
    );
}

#[test]
fn squashing_one_stroke_alone_matches_the_scene_deformation() {
    let scene = vase();
    let stroke = scene.stroke("vase").unwrap();
    let mut constraints = SceneConstraints::default();
    constraints.lock_radius("vase", 2, Side::Two);
    let squash = Squash::new(0.75).with_axis(Axis::X);
    let (alone, report) = xbsc::deform::squash_stroke(
        stroke,
        &squash,
        &constraints.get("vase"),
        &DeformOptions::default(),
    )
    .unwrap();
    let deformed = deform_scene(
        &scene,
        &Selection::Strokes(vec!["vase".into()]),
        &constraints,
        &squash,
        &DeformOptions::default(),
    )
    .unwrap();
    assert_eq!(&alone, deformed.scene.stroke("vase").unwrap());
    assert_eq!(report, deformed.reports[0]);
}

/// Every example scene with a stroke that is not a marking.
fn examples() -> Vec<(String, Scene)> {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples");
    let mut out: Vec<(String, Scene)> = std::fs::read_dir(dir)
        .unwrap()
        .filter_map(|e| {
            let path = e.ok()?.path();
            (path.extension()? == "json").then_some(path)
        })
        .map(|path| {
            let text = std::fs::read_to_string(&path).unwrap();
            (
                path.file_name().unwrap().to_string_lossy().into_owned(),
                Scene::from_json_str(&text).unwrap(),
            )
        })
        .collect();
    out.sort_by(|a, b| a.0.cmp(&b.0));
    out
}

#[test]
fn the_classic_squash_keeps_every_examples_area_to_1e_9_along_x_y_and_45_degrees() {
    let mut checked = 0;
    for (name, scene) in examples() {
        for axis in [Axis::X, Axis::Y, Axis::Degrees(45.0)] {
            for factor in [0.6, 1.5] {
                let squash = Squash::new(factor).with_axis(axis);
                assert_eq!(squash.mode, SquashMode::Classic, "the default mode");
                let out = deform_scene(
                    &scene,
                    &Selection::All,
                    &SceneConstraints::default(),
                    &squash,
                    &DeformOptions::default(),
                )
                .unwrap_or_else(|e| panic!("{name} {axis:?} {factor}: {e}"));
                for report in &out.reports {
                    assert!(
                        report.relative_error <= 1e-9,
                        "{name} {axis:?} ×{factor} stroke {}: relative area error {:e}",
                        report.stroke,
                        report.relative_error
                    );
                    checked += 1;
                }
            }
        }
    }
    assert!(checked > 20, "{checked} strokes checked");
}

/// The vase's body: its skeleton is a vertical line.
fn vase_body(scene: &Scene) -> &Stroke {
    scene.stroke("vase").unwrap()
}

fn height_and_mean_radius(stroke: &Stroke) -> (f64, f64) {
    let ys = stroke.points.iter().map(|p| p.y);
    let height = ys.clone().fold(f64::NEG_INFINITY, f64::max) - ys.fold(f64::INFINITY, f64::min);
    let radius =
        stroke.points.iter().map(|p| p.r[0] + p.r[1]).sum::<f64>() / stroke.points.len() as f64;
    (height, radius)
}

#[test]
fn the_classic_squash_of_the_vase_along_x_makes_it_narrower_and_taller_the_skeleton_mode_does_nothing(
) {
    let (_, scene) = examples()
        .into_iter()
        .find(|(n, _)| n == "vase.json")
        .unwrap();
    let deform = |mode| {
        deform_scene(
            &scene,
            &Selection::All,
            &SceneConstraints::default(),
            &Squash::new(0.6).with_axis(Axis::X).with_mode(mode),
            &DeformOptions::default(),
        )
        .unwrap()
        .scene
    };
    let (h0, r0) = height_and_mean_radius(vase_body(&scene));
    let classic = deform(SquashMode::Classic);
    let (h1, r1) = height_and_mean_radius(vase_body(&classic));
    assert!((h1 / h0 - 1.0 / 0.6).abs() < 1e-9, "height ×{}", h1 / h0);
    assert!(r1 < 0.8 * r0, "mean radius {r0} → {r1}");
    // The paper's skeleton-only squash cannot move a vertical skeleton along x.
    let skeleton = deform(SquashMode::Skeleton);
    let (h2, r2) = height_and_mean_radius(vase_body(&skeleton));
    assert_eq!(h2, h0);
    assert!((r2 - r0).abs() < 1e-6 * r0, "{r0} → {r2}");
}

#[test]
fn the_skeleton_mode_is_unchanged_from_before_the_classic_mode() {
    // tests/data/vase-skeleton-*.json: `xbsc deform examples/vase.json --all --squash 0.6
    // --axis A` written by the CLI before the classic mode existed.
    let (_, scene) = examples()
        .into_iter()
        .find(|(n, _)| n == "vase.json")
        .unwrap();
    for (axis, name, text) in [
        (Axis::X, "x", include_str!("data/vase-skeleton-x.json")),
        (Axis::Y, "y", include_str!("data/vase-skeleton-y.json")),
        (
            Axis::Degrees(45.0),
            "45",
            include_str!("data/vase-skeleton-45.json"),
        ),
    ] {
        let before = Scene::from_json_str(text).unwrap();
        let now = deform_scene(
            &scene,
            &Selection::All,
            &SceneConstraints::default(),
            &Squash::new(0.6)
                .with_axis(axis)
                .with_mode(SquashMode::Skeleton),
            &DeformOptions::default(),
        )
        .unwrap()
        .scene;
        // The same scene up to the last bits of the area's rounding (the files were written
        // before later changes to the tessellation moved the measured area by ~1e-15): every
        // coordinate and radius within 1e-9 relative, everything else equal.
        assert_eq!(now.strokes.len(), before.strokes.len(), "axis {name}");
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-9 * b.abs().max(1.0);
        for (s, (a, b)) in now.strokes.iter().zip(&before.strokes).enumerate() {
            assert_eq!(a.points.len(), b.points.len(), "axis {name}: strokes[{s}]");
            for (i, (p, q)) in a.points.iter().zip(&b.points).enumerate() {
                let numbers = [(p.x, q.x), (p.y, q.y), (p.r[0], q.r[0]), (p.r[1], q.r[1])];
                assert!(
                    numbers.iter().all(|&(u, v)| close(u, v)),
                    "axis {name}: strokes[{s}].points[{i}]: {p:?} against {q:?}"
                );
                assert_eq!((p.color, p.outer), (q.color, q.outer));
            }
            let mut a = a.clone();
            a.points.clone_from(&b.points);
            assert_eq!(&a, b, "axis {name}: strokes[{s}]");
        }
        assert_eq!(now.canvas, before.canvas);
    }
}

/// The apple's folded body halves take the painted region's boolean union on every area
/// evaluation, so the exact solver's evaluation count is its cost: a squash to 0.6 of the whole
/// apple (the `deform/exact, apple` benchmark) meets the 1e-9 tolerance in at most 5
/// evaluations on each body half, by Newton steps on the area's rate (inverse quadratic
/// interpolation alone took 7; the earlier regula falsi 9), at most 6 on each other stroke
/// (whose area is a cheap shoelace, interpolated) and 23 in all (before: 28 and 35).
#[test]
fn the_apple_squash_needs_few_area_evaluations() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/apple.json");
    let scene = Scene::from_json_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    let deformed = deform_scene(
        &scene,
        &Selection::All,
        &SceneConstraints::default(),
        &Squash::new(0.6),
        &DeformOptions::default(),
    )
    .unwrap();
    assert_eq!(deformed.reports.len(), 5);
    let mut total = 0;
    for report in &deformed.reports {
        assert!(report.relative_error <= 1e-9, "{report:?}");
        let most = if report.stroke.starts_with("body") {
            5
        } else {
            6
        };
        assert!(
            report.iterations <= most,
            "{}: {} area evaluations",
            report.stroke,
            report.iterations
        );
        total += report.iterations;
    }
    assert!(total <= 23, "{total} area evaluations in all");
}

/// A plan keeps each stroke's target area between applies; a later apply with another area
/// measure or tolerance still restores the area by that measure.
#[test]
fn a_plan_reused_with_another_measure_keeps_that_measure() {
    let scene = vase();
    let plan = DeformPlan::new(&scene, &Selection::All, &all()).unwrap();
    let squash = Squash::new(0.7);
    let measures = [
        AreaMeasure::new(AreaKind::Painted),
        AreaMeasure::new(AreaKind::Mesh),
        AreaMeasure::new(AreaKind::Painted).with_tolerance(0.5),
        AreaMeasure::new(AreaKind::Painted),
    ];
    for measure in measures {
        let options = DeformOptions {
            method: exact(),
            area: measure,
        };
        let deformed = plan.apply(&squash, &options).unwrap();
        assert_eq!(
            deformed,
            deform_scene(&scene, &Selection::All, &all(), &squash, &options).unwrap()
        );
        for report in &deformed.reports {
            let stroke = scene.stroke(&report.stroke).unwrap();
            assert_eq!(report.area_before, measure.measure(stroke), "{measure:?}");
        }
    }
}
