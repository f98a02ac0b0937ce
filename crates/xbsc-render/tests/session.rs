//! A [`DiffusionSession`] rasterises again only the strokes an edit changed: the problem it
//! builds after any edit is the one a fresh build gives, constraints and picture alike.

#[path = "../benches/support/random_scene.rs"]
mod random_scene;

use std::path::Path;
use xbsc::Scene;
use xbsc_render::{DiffusionProblem, DiffusionSession, Image, RenderOptions};

fn example(name: &str) -> Scene {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../examples")
        .join(format!("{name}.json"));
    let text = std::fs::read_to_string(&path).unwrap();
    Scene::from_json_str(&text).unwrap()
}

/// The constraint image and the picture composed from one solution, for `problem`.
fn outputs(problem: &DiffusionProblem, solved_by: &DiffusionProblem) -> (Image, Image) {
    let solution = solved_by.solve(&RenderOptions::DEFAULT).unwrap();
    (
        problem.constraint_image().unwrap(),
        problem.compose(solution.as_ref()).unwrap(),
    )
}

/// `scene` through `session` and built afresh give the same problem.
fn assert_same(session: &mut DiffusionSession, scene: &Scene, options: &RenderOptions, what: &str) {
    let kept = session.problem(scene, options).unwrap();
    assert_same_problem(&kept, scene, options, what);
}

/// `scene` built through `session` in steps of `strokes` strokes and built afresh give the same
/// problem; the number of steps it took.
fn assert_same_in_steps(
    session: &mut DiffusionSession,
    scene: &Scene,
    options: &RenderOptions,
    strokes: usize,
    what: &str,
) -> usize {
    let mut steps = 1;
    let kept = loop {
        if let Some(problem) = session.problem_in_steps(scene, options, strokes).unwrap() {
            break problem;
        }
        steps += 1;
    };
    assert_same_problem(
        &kept,
        scene,
        options,
        &format!("{what}, in steps of {strokes}"),
    );
    steps
}

/// `kept` is the problem of `scene` a fresh build gives.
fn assert_same_problem(
    kept: &DiffusionProblem,
    scene: &Scene,
    options: &RenderOptions,
    what: &str,
) {
    let fresh = DiffusionProblem::new(scene, options).unwrap();
    assert_eq!(kept.viewport(), fresh.viewport(), "{what}: the viewport");
    // The constraints to the bit (an edit draws again only the pixels it reaches).
    let (k, f) = (kept.constraints(), fresh.constraints());
    assert_eq!(k.grid(), f.grid(), "{what}: the grid");
    assert!(k.fixed_mask() == f.fixed_mask(), "{what}: the fixed pixels");
    assert_eq!(k.fixed_count(), f.fixed_count(), "{what}: the fixed count");
    let same_values = k
        .values()
        .iter()
        .zip(f.values())
        .all(|(a, b)| a.to_bits() == b.to_bits());
    assert!(same_values, "{what}: the fixed values");
    let (kept_constraints, kept_picture) = outputs(kept, &fresh);
    let (fresh_constraints, fresh_picture) = outputs(&fresh, &fresh);
    assert!(
        kept_constraints == fresh_constraints,
        "{what}: the constraints differ"
    );
    assert!(kept_picture == fresh_picture, "{what}: the pictures differ");
}

/// The middle control point of stroke `index` moved by (dx, dy).
fn moved(scene: &Scene, index: usize, dx: f64, dy: f64) -> Scene {
    let mut next = scene.clone();
    let points = &mut next.strokes[index].points;
    let middle = points.len() / 2;
    points[middle].x += dx;
    points[middle].y += dy;
    next
}

#[test]
fn a_session_rebuilds_the_problem_a_fresh_build_gives_after_every_edit() {
    // The eye's diffusion covers the canvas (edge anti-aliasing), the apple's the strokes.
    for name in ["eye", "apple"] {
        let scene = example(name);
        let options = RenderOptions::DEFAULT;
        let mut session = DiffusionSession::new();
        assert_same(&mut session, &scene, &options, &format!("{name}, first"));
        let dragged = moved(&scene, 0, 14.0, -9.0);
        assert_same(&mut session, &dragged, &options, &format!("{name}, a drag"));
        let twice = moved(&dragged, scene.strokes.len() - 1, -6.0, 11.0);
        assert_same(
            &mut session,
            &twice,
            &options,
            &format!("{name}, a second drag"),
        );
        let mut hidden = twice.clone();
        hidden.strokes[1].hidden = true;
        assert_same(
            &mut session,
            &hidden,
            &options,
            &format!("{name}, a hidden stroke"),
        );
        let mut reordered = twice.clone();
        reordered.strokes.swap(0, 1);
        assert_same(
            &mut session,
            &reordered,
            &options,
            &format!("{name}, reordered"),
        );
        let mut removed = twice.clone();
        removed.strokes.remove(0);
        assert_same(
            &mut session,
            &removed,
            &options,
            &format!("{name}, a stroke removed"),
        );
        let mut recoloured = removed.clone();
        recoloured.strokes[0].points[0].color[0].r ^= 0x40;
        assert_same(
            &mut session,
            &recoloured,
            &options,
            &format!("{name}, a colour changed"),
        );
        // Another output size and another tolerance make every stroke anew.
        let half = options.with_scale(0.5);
        assert_same(
            &mut session,
            &recoloured,
            &half,
            &format!("{name}, half the size"),
        );
        let coarse = half.with_tolerance(0.4);
        assert_same(
            &mut session,
            &recoloured,
            &coarse,
            &format!("{name}, a coarser tolerance"),
        );
        // And back: the undo of every edit.
        assert_same(&mut session, &scene, &options, &format!("{name}, undone"));
    }
}

#[test]
fn a_session_renders_what_a_one_shot_render_does_after_an_edit() {
    let scene = example("apple");
    let options = RenderOptions::DEFAULT.with_scale(0.5);
    let mut session = DiffusionSession::new();
    session.render(&scene, &options).unwrap();
    let dragged = moved(&scene, 0, 10.0, 6.0);
    let (picture, _) = session.render(&dragged, &options).unwrap();
    let (once, _) = xbsc_render::render_once(&dragged, &options).unwrap();
    // Solved warm or cold, every pixel within 0.5/255 of the exact solution: one apart at most.
    let most = picture
        .pixels()
        .iter()
        .zip(once.pixels())
        .map(|(a, b)| a.abs_diff(*b))
        .max()
        .unwrap();
    assert!(most <= 1, "{most}");
}

#[test]
fn dragging_one_stroke_of_a_thousand_gives_the_problem_a_fresh_build_gives() {
    let scene = random_scene::random_scene(1000, 7);
    let options = RenderOptions::DEFAULT;
    let mut session = DiffusionSession::new();
    assert_same(&mut session, &scene, &options, "1,000 strokes, first");
    let mut dragged = scene.clone();
    for (step, index) in [3usize, 3, 500, 999].into_iter().enumerate() {
        dragged = moved(&dragged, index, 7.0, -4.0);
        assert_same(
            &mut session,
            &dragged,
            &options,
            &format!("1,000 strokes, drag {step} of stroke {index}"),
        );
    }
    // Unchanged: the last problem again.
    assert_same(&mut session, &dragged, &options, "1,000 strokes, unchanged");
    // Dragged far off the canvas, and back.
    let far = moved(&dragged, 10, 5000.0, -3000.0);
    assert_same(&mut session, &far, &options, "1,000 strokes, far off");
    assert_same(&mut session, &dragged, &options, "1,000 strokes, back");
}

#[test]
fn a_problem_built_in_steps_is_the_one_built_at_once() {
    let scene = random_scene::random_scene(60, 3);
    let options = RenderOptions::DEFAULT.with_scale(0.5);
    for strokes in [1, 7, 1000] {
        let mut session = DiffusionSession::new();
        let steps = assert_same_in_steps(&mut session, &scene, &options, strokes, "60 strokes");
        // Rasterised, then drawn, `strokes` at a time (the stage's end shares a step).
        assert!(
            steps >= (2 * 60usize).div_ceil(strokes).saturating_sub(1).max(1),
            "60 strokes in steps of {strokes}: {steps} steps"
        );
        // An edit of one stroke: rasterised and drawn again alone.
        let dragged = moved(&scene, 20, 6.0, 3.0);
        let cold = steps;
        let steps = assert_same_in_steps(&mut session, &dragged, &options, strokes, "a drag");
        // (The strokes around it are drawn again where they reach its pixels.)
        assert!(
            steps <= 2 || steps * 4 < cold,
            "a drag in steps of {strokes}: {steps} steps, against {cold} cold"
        );
        assert_same_in_steps(&mut session, &dragged, &options, strokes, "unchanged");
        assert_same(&mut session, &scene, &options, "back, at once");
    }
}

#[test]
fn a_build_in_steps_given_up_or_finished_at_once_gives_the_right_problem() {
    let scene = random_scene::random_scene(40, 5);
    let options = RenderOptions::DEFAULT.with_scale(0.5);
    let dragged = moved(&scene, 7, -5.0, 4.0);
    let mut session = DiffusionSession::new();
    // Begun, then another scene asked for in steps: the first is given up.
    assert!(session
        .problem_in_steps(&scene, &options, 3)
        .unwrap()
        .is_none());
    assert_same_in_steps(
        &mut session,
        &dragged,
        &options,
        5,
        "another scene meanwhile",
    );
    // Begun afresh, left in its drawing stage (40 strokes rasterised in 14 steps, then 18
    // drawn), and finished at once.
    let mut session = DiffusionSession::new();
    for _ in 0..20 {
        assert!(session
            .problem_in_steps(&scene, &options, 3)
            .unwrap()
            .is_none());
    }
    assert_same(&mut session, &scene, &options, "finished at once");
    // Begun, then another scene at once: the build under way is given up.
    let far = moved(&scene, 30, 300.0, 100.0);
    assert!(session
        .problem_in_steps(&far, &options, 2)
        .unwrap()
        .is_none());
    assert_same(&mut session, &dragged, &options, "another scene at once");
    // Other options give it up too.
    let smaller = RenderOptions::DEFAULT.with_scale(0.25);
    assert!(session
        .problem_in_steps(&scene, &options, 2)
        .unwrap()
        .is_none());
    assert_same_in_steps(&mut session, &scene, &smaller, 4, "other options");
    // A build in steps whose domain is refused when finished at once fails, and the next
    // build is whole again.
    assert!(session
        .problem_in_steps(&scene, &options, 1)
        .unwrap()
        .is_none());
    let refused = session.problem_within(&scene, &options, |_| Err("too large".into()));
    assert!(refused.is_err());
    assert_same(&mut session, &scene, &options, "after a refusal");
}
