//! Keyframed animation (format version 2): the format round-trips and every bad field is named;
//! a frame is a pure function of the time, keeps each stroke's area like `xbsc deform`, and
//! changes smoothly from frame to frame, annealing included.

use serde_json::{json, Value};
use xbsc::animation::{scene_at, Easing, Timeline, Track};
use xbsc::deform::{
    deform_scene, AnnealOptions, AreaMeasure, DeformOptions, Method, SceneConstraints, Selection,
    Squash,
};
use xbsc::{Color, Scene};

fn vase_document() -> Value {
    serde_json::from_str(include_str!("deform_vase.json")).unwrap()
}

/// The test vase with `animation`, as a version 2 document.
fn animated(animation: Value) -> Value {
    let mut document = vase_document();
    document["version"] = json!(2);
    document["animation"] = animation;
    document
}

fn read(document: &Value) -> Scene {
    Scene::from_json_str(&document.to_string()).unwrap_or_else(|e| panic!("{e}\n{document:#}"))
}

/// The errors of a document the reader must refuse, as `path: message` lines.
fn errors(document: &Value) -> Vec<String> {
    match Scene::from_json_str(&document.to_string()) {
        Ok(_) => panic!("accepted:\n{document:#}"),
        Err(errors) => errors.errors().iter().map(|e| e.to_string()).collect(),
    }
}

/// A bounce of the vase: squash, stretch, back, 1 s at 24 fps, looping.
fn bounce(method: Value) -> Value {
    let mut track = json!({
        "strokes": ["vase"], "deform": "squash-stretch", "axis": "y", "pivot": [350, 570],
        "keys": [
            { "time": 0, "value": 1.0, "easing": "ease-in-out" },
            { "time": 0.25, "value": 0.6, "easing": [0.33, 0, 0.67, 1] },
            { "time": 0.5, "value": 1.3, "easing": "ease-out" },
            { "time": 1.0, "value": 1.0 }
        ]
    });
    for (name, value) in method.as_object().unwrap() {
        track[name] = value.clone();
    }
    animated(json!({ "fps": 24, "duration": 1, "loop": true, "tracks": [track] }))
}

fn every_field() -> Value {
    animated(json!({
        "fps": 30, "duration": 2, "loop": true,
        "tracks": [
            { "stroke": "vase", "point": 3, "property": "r1",
              "keys": [{ "time": 0, "value": 120 }, { "time": 1, "value": 110, "easing": "hold" }, { "time": 2, "value": 120 }] },
            { "stroke": "band", "point": 1, "property": "color2",
              "keys": [{ "time": 0, "value": "#ff0000" }, { "time": 2, "value": "#00ff0080" }] },
            { "strokes": ["vase"], "deform": "squash-stretch", "axis": 30, "pivot": [350, 570],
              "mode": "skeleton", "method": "anneal", "iterations": 50, "rate": 0.1, "seed": 7,
              "area": "mesh", "lock": [{ "stroke": "vase", "point": 0, "side": 2 }],
              "fix": [{ "stroke": "vase", "point": 6 }],
              "keys": [{ "time": 0, "value": 1, "easing": "ease" }, { "time": 1, "value": 0.7, "easing": [0.3, -0.5, 0.7, 1.6] }, { "time": 2, "value": 1 }] }
        ]
    }))
}

#[test]
fn version_2_round_trips_with_every_field() {
    let scene = read(&every_field());
    let animation = scene.animation.as_ref().unwrap();
    assert_eq!(animation.tracks.len(), 3);
    let written = scene.to_json_string();
    assert!(written.contains("\"version\": 2"), "{written}");
    assert_eq!(Scene::from_json_str(&written).unwrap(), scene, "{written}");
    let Track::Deform(deform) = &animation.tracks[2] else {
        panic!("not a deformation track")
    };
    assert_eq!(
        deform.keys[1].easing,
        Easing::CubicBezier([0.3, -0.5, 0.7, 1.6])
    );
    assert_eq!(deform.keys[0].easing, Easing::Ease);
    // A version 1 file reads as before, with no animation; written, it is version 2.
    let v1 = read(&vase_document());
    assert!(v1.animation.is_none());
    let rewritten = v1.to_json_string();
    assert!(!rewritten.contains("animation"));
    assert_eq!(Scene::from_json_str(&rewritten).unwrap(), v1);
}

#[test]
fn every_bad_animation_field_is_named() {
    let cases: Vec<(&str, Value, &str, &str)> = vec![
        (
            "key out of order",
            json!({ "fps": 24, "duration": 1, "tracks": [{ "strokes": ["vase"], "deform": "squash-stretch",
                "keys": [{ "time": 0.5, "value": 1 }, { "time": 0.25, "value": 0.8 }] }] }),
            "animation.tracks[0].keys[1].time",
            "key out of order: its time 0.25 s is not after the previous key's 0.5 s",
        ),
        (
            "unknown property",
            json!({ "fps": 24, "duration": 1, "tracks": [{ "stroke": "vase", "point": 0, "property": "radius",
                "keys": [{ "time": 0, "value": 1 }] }] }),
            "animation.tracks[0].property",
            "unknown property \"radius\"",
        ),
        (
            "missing stroke",
            json!({ "fps": 24, "duration": 1, "tracks": [{ "strokes": ["jug"], "deform": "squash-stretch",
                "keys": [{ "time": 0, "value": 1 }] }] }),
            "animation.tracks[0].strokes[0]",
            "no stroke has the id \"jug\"",
        ),
        (
            "missing point",
            json!({ "fps": 24, "duration": 1, "tracks": [{ "stroke": "band", "point": 9, "property": "y",
                "keys": [{ "time": 0, "value": 1 }] }] }),
            "animation.tracks[0].point",
            "stroke \"band\" has 4 control points (0 to 3), got point 9",
        ),
        (
            "negative time",
            json!({ "fps": 24, "duration": 1, "tracks": [{ "stroke": "band", "point": 0, "property": "y",
                "keys": [{ "time": -1, "value": 1 }] }] }),
            "animation.tracks[0].keys[0].time",
            "from 0 to the animation's duration (1 s), got -1",
        ),
        (
            "negative fps",
            json!({ "fps": -24, "duration": 1, "tracks": [] }),
            "animation.fps",
            "fps must be a number above 0 and at most 240",
        ),
        (
            "easing with 3 numbers",
            json!({ "fps": 24, "duration": 1, "tracks": [{ "stroke": "band", "point": 0, "property": "y",
                "keys": [{ "time": 0, "value": 1, "easing": [0.4, 0, 1] }] }] }),
            "animation.tracks[0].keys[0].easing",
            "a cubic Bézier easing is 4 numbers [x1, y1, x2, y2], got 3 numbers",
        ),
        (
            "Bézier x out of 0..1",
            json!({ "fps": 24, "duration": 1, "tracks": [{ "stroke": "band", "point": 0, "property": "y",
                "keys": [{ "time": 0, "value": 1, "easing": [1.4, 0, 1, 1] }] }] }),
            "animation.tracks[0].keys[0].easing",
            "x1 of a cubic Bézier easing must be from 0 to 1",
        ),
        (
            "unknown easing",
            json!({ "fps": 24, "duration": 1, "tracks": [{ "stroke": "band", "point": 0, "property": "y",
                "keys": [{ "time": 0, "value": 1, "easing": "easeInOut" }] }] }),
            "animation.tracks[0].keys[0].easing",
            "(did you mean \"ease-in-out\"?)",
        ),
        (
            "not a whole number of frames",
            json!({ "fps": 24, "duration": 1.01, "tracks": [] }),
            "animation.duration",
            "a duration of 1.01 s at 24 fps is 24.24 frames",
        ),
        (
            "colour for a coordinate",
            json!({ "fps": 24, "duration": 1, "tracks": [{ "stroke": "band", "point": 0, "property": "x",
                "keys": [{ "time": 0, "value": "#ff0000" }] }] }),
            "animation.tracks[0].keys[0].value",
            "expected a number, got a string \"#ff0000\"",
        ),
        (
            "a radius below 0",
            json!({ "fps": 24, "duration": 1, "tracks": [{ "stroke": "band", "point": 0, "property": "r2",
                "keys": [{ "time": 0, "value": -3 }] }] }),
            "animation.tracks[0].keys[0].value",
            "r2 takes a radius from 0 to 100000, got -3",
        ),
        (
            "a factor of 0",
            json!({ "fps": 24, "duration": 1, "tracks": [{ "strokes": ["vase"], "deform": "squash-stretch",
                "keys": [{ "time": 0, "value": 0 }] }] }),
            "animation.tracks[0].keys[0].value",
            "a squash/stretch factor must be a number above 0",
        ),
        (
            "annealing settings with the exact method",
            json!({ "fps": 24, "duration": 1, "tracks": [{ "strokes": ["vase"], "deform": "squash-stretch",
                "seed": 3, "keys": [{ "time": 0, "value": 1 }] }] }),
            "animation.tracks[0].seed",
            "`seed` belongs to \"method\": \"anneal\"",
        ),
        (
            "a lock on a stroke the track does not deform",
            json!({ "fps": 24, "duration": 1, "tracks": [{ "strokes": ["vase"], "deform": "squash-stretch",
                "lock": [{ "stroke": "band", "point": 0, "side": 1 }], "keys": [{ "time": 0, "value": 1 }] }] }),
            "animation.tracks[0].lock[0].stroke",
            "which this track does not deform",
        ),
        (
            "a cap length on a flat cap",
            json!({ "fps": 24, "duration": 1, "tracks": [{ "stroke": "vase", "property": "capEndLength",
                "keys": [{ "time": 0, "value": 2 }] }] }),
            "animation.tracks[0].property",
            "capEndLength animates a pointed cap's length, and the end cap of stroke \"vase\" is \"flat\"",
        ),
        (
            "a track that is neither",
            json!({ "fps": 24, "duration": 1, "tracks": [{ "stroke": "vase", "keys": [] }] }),
            "animation.tracks[0]",
            "a track needs `deform`",
        ),
        (
            "no keys",
            json!({ "fps": 24, "duration": 1, "tracks": [{ "stroke": "band", "point": 0, "property": "y", "keys": [] }] }),
            "animation.tracks[0].keys",
            "a track needs at least 1 key",
        ),
        (
            "an unknown animation field",
            json!({ "fps": 24, "duration": 1, "tracks": [], "frames": 24 }),
            "animation.frames",
            "unknown field `frames` in an animation",
        ),
    ];
    for (what, animation, path, fragment) in cases {
        let found = errors(&animated(animation));
        assert_eq!(found.len(), 1, "{what}: {found:#?}");
        assert!(
            found[0].starts_with(&format!("{path}: ")) && found[0].contains(fragment),
            "{what}: expected {path}: …{fragment}…, got {}",
            found[0]
        );
    }
    // An animation in a version 1 file is refused, naming the version it needs.
    let mut document = bounce(json!({}));
    document["version"] = json!(1);
    let found = errors(&document);
    assert_eq!(found.len(), 1, "{found:#?}");
    assert!(
        found[0].starts_with("animation: an animation needs version 2"),
        "{}",
        found[0]
    );
}

#[test]
fn a_deformation_frame_is_xbsc_deform_at_that_factor() {
    let scene = read(&bounce(json!({})));
    let rest = xbsc::animation::rest_scene(&scene);
    let timeline = Timeline::of(scene.animation.as_ref().unwrap());
    assert_eq!(timeline.count, 24);
    for k in [0, 3, 6, 12, 18] {
        let frame = scene_at(&scene, timeline.time(k)).unwrap();
        let factor = frame.factors[0];
        let expected = deform_scene(
            &rest,
            &Selection::Strokes(vec!["vase".into()]),
            &SceneConstraints::default(),
            &Squash::new(factor).with_pivot(kurbo::Point::new(350.0, 570.0)),
            &DeformOptions::default(),
        )
        .unwrap();
        assert_eq!(frame.scene, expected.scene, "frame {k}");
        assert!(frame.scene.animation.is_none());
        assert!(frame.largest_relative_error() <= 1e-9, "frame {k}");
    }
    // The keys are met: 0.6 at a quarter second (frame 6), 1.3 at half a second (frame 12).
    assert!((scene_at(&scene, 0.25).unwrap().factors[0] - 0.6).abs() < 1e-12);
    assert!((scene_at(&scene, 0.5).unwrap().factors[0] - 1.3).abs() < 1e-12);
}

/// The largest frame-to-frame change of any radius of the vase, divided by the change of the
/// factor, over the frames of `frames` (scenes and factors).
fn coherence(frames: &[(f64, Scene)]) -> f64 {
    let radii = |scene: &Scene| -> Vec<f64> {
        scene
            .stroke("vase")
            .unwrap()
            .points
            .iter()
            .flat_map(|p| p.r)
            .collect()
    };
    frames
        .windows(2)
        .filter(|pair| (pair[1].0 - pair[0].0).abs() > 1e-6)
        .map(|pair| {
            let jump = radii(&pair[0].1)
                .iter()
                .zip(radii(&pair[1].1))
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max);
            jump / (pair[1].0 - pair[0].0).abs()
        })
        .fold(0.0, f64::max)
}

/// Coherence: the radii follow the factor smoothly. Annealing from the exact solution with a
/// stream per frame stays as smooth as the exact method; independent annealing runs from the
/// squashed shape (what `xbsc deform --method anneal` does for each factor) jump about and
/// fail the same threshold.
#[test]
fn annealed_frames_are_coherent_and_independent_anneals_are_not() {
    const THRESHOLD: f64 = 200.0;
    let anneal = json!({ "method": "anneal", "iterations": 200, "seed": 11 });
    let scene = read(&bounce(anneal));
    let timeline = Timeline::of(scene.animation.as_ref().unwrap());
    let frames: Vec<(f64, Scene)> = timeline
        .times()
        .map(|t| {
            let frame = scene_at(&scene, t).unwrap();
            assert!(frame.largest_relative_error() <= 1e-9, "at {t}");
            (frame.factors[0], frame.scene)
        })
        .collect();
    let coherent = coherence(&frames);
    let exact_scene = read(&bounce(json!({})));
    let exact_frames: Vec<(f64, Scene)> = timeline
        .times()
        .map(|t| {
            let frame = scene_at(&exact_scene, t).unwrap();
            (frame.factors[0], frame.scene)
        })
        .collect();
    let exact = coherence(&exact_frames);
    let rest = xbsc::animation::rest_scene(&scene);
    let independent_frames: Vec<(f64, Scene)> = frames
        .iter()
        .map(|(factor, _)| {
            let options = DeformOptions {
                method: Method::Anneal(AnnealOptions::DEFAULT.with_iterations(200).with_seed(11)),
                area: AreaMeasure::default(),
            };
            let deformed = deform_scene(
                &rest,
                &Selection::Strokes(vec!["vase".into()]),
                &SceneConstraints::default(),
                &Squash::new(*factor).with_pivot(kurbo::Point::new(350.0, 570.0)),
                &options,
            )
            .unwrap();
            (*factor, deformed.scene)
        })
        .collect();
    let independent = coherence(&independent_frames);
    eprintln!("coherence (px per unit factor): exact {exact:.1}, coherent anneal {coherent:.1}, independent anneals {independent:.1}");
    assert!(coherent <= THRESHOLD, "coherent annealing: {coherent}");
    assert!(exact <= THRESHOLD, "exact: {exact}");
    assert!(
        independent > THRESHOLD,
        "independent anneals pass the threshold: {independent}"
    );
}

#[test]
fn a_frame_alone_is_the_frame_in_the_sequence() {
    let scene = read(&bounce(
        json!({ "method": "anneal", "iterations": 100, "seed": 5 }),
    ));
    let animation = scene.animation.as_ref().unwrap();
    let sequence: Vec<Scene> = Timeline::of(animation)
        .times()
        .map(|t| scene_at(&scene, t).unwrap().scene)
        .collect();
    for k in [1, 7, 17] {
        let alone = Timeline::between(animation, Some(k as f64 / 24.0), None, None).unwrap();
        assert_eq!(
            scene_at(&scene, alone.time(0)).unwrap().scene,
            sequence[k],
            "frame {k}"
        );
    }
    // Different frames draw different streams.
    assert_ne!(
        xbsc::animation::frame_seed(5, 0, 1.0 / 24.0),
        xbsc::animation::frame_seed(5, 0, 2.0 / 24.0)
    );
}

#[test]
fn property_tracks_edit_the_rest_shape_and_markings_follow() {
    let scene = read(&animated(json!({
        "fps": 10, "duration": 1,
        "tracks": [
            { "stroke": "vase", "point": 4, "property": "x",
              "keys": [{ "time": 0, "value": 350 }, { "time": 1, "value": 390 }] },
            { "stroke": "band", "point": 0, "property": "color1",
              "keys": [{ "time": 0, "value": "#ff0000" }, { "time": 1, "value": "#00ff00" }] },
            { "stroke": "vase", "point": 3, "property": "r2",
              "keys": [{ "time": 0, "value": 120, "easing": "hold" }, { "time": 0.5, "value": 100 }] }
        ]
    })));
    let rest = xbsc::animation::rest_scene(&scene);
    let half = scene_at(&scene, 0.5).unwrap().scene;
    assert_eq!(half.stroke("vase").unwrap().points[4].x, 370.0);
    // Red to green half way in linear light.
    assert_eq!(
        half.stroke("band").unwrap().points[0].color[0],
        Color::rgb(188, 188, 0)
    );
    // Hold: 120 until the next key, then its value.
    assert_eq!(
        scene_at(&scene, 0.4)
            .unwrap()
            .scene
            .stroke("vase")
            .unwrap()
            .points[3]
            .r[1],
        120.0
    );
    assert_eq!(half.stroke("vase").unwrap().points[3].r[1], 100.0);
    // The band, a marking of the vase, moved with the vase's edit (its colour edit kept).
    let band_rest = rest.stroke("band").unwrap();
    let band = half.stroke("band").unwrap();
    assert!(band.points[1].x > band_rest.points[1].x + 1.0, "{band:?}");
    // After the last key the value holds; at time 0 the scene is the rest shape.
    assert_eq!(
        scene_at(&scene, 5.0)
            .unwrap()
            .scene
            .stroke("vase")
            .unwrap()
            .points[4]
            .x,
        390.0
    );
    let start = scene_at(&scene, 0.0).unwrap().scene;
    assert_eq!(start.stroke("vase"), rest.stroke("vase"));
}

#[test]
fn deformation_keeps_the_area_of_the_shape_as_edited_at_that_time() {
    let scene = read(&animated(json!({
        "fps": 4, "duration": 1,
        "tracks": [
            { "strokes": ["vase"], "deform": "squash-stretch", "keys": [{ "time": 0, "value": 0.7 }] },
            { "stroke": "vase", "point": 4, "property": "r1",
              "keys": [{ "time": 0, "value": 130 }, { "time": 1, "value": 90 }] }
        ]
    })));
    let measure = AreaMeasure::default();
    for t in [0.0, 0.5, 1.0] {
        let frame = scene_at(&scene, t).unwrap();
        let mut edited = xbsc::animation::rest_scene(&scene);
        edited.strokes[0].points[4].r[0] = 130.0 - 40.0 * t;
        let target = measure.measure(&edited.strokes[0]);
        let area = measure.measure(frame.scene.stroke("vase").unwrap());
        assert!(
            (area - target).abs() <= 1e-9 * target,
            "at {t}: {area} vs {target}"
        );
        assert_eq!(frame.reports[0].area_before, target);
    }
}

#[test]
fn an_overshoot_out_of_range_is_an_error_naming_the_time_and_field() {
    let scene = read(&animated(json!({
        "fps": 10, "duration": 1,
        "tracks": [{ "stroke": "band", "point": 0, "property": "r1",
            "keys": [{ "time": 0, "value": 0, "easing": [0.3, -2, 0.7, 1] }, { "time": 1, "value": 5 }] }]
    })));
    let error = scene_at(&scene, 0.3).unwrap_err();
    let text = error.to_string();
    assert!(
        text.starts_with(
            "at 0.3 s: strokes[1].points[0].r[0]: the property tracks take it out of range"
        ),
        "{text}"
    );
    assert!(scene_at(&scene, f64::NAN).is_err());
}

/// Found by the `animation` fuzz target (crash-a2ff0fdd): an annealing track built in code with
/// a seed of 9.4e18 passed `Scene::validate`, but its file did not read back (the reader takes
/// seeds below 2^53, the whole numbers a JSON number holds exactly). The validator now refuses
/// it, naming the field; the largest seed allowed writes and reads back equal.
#[test]
fn fuzz_animation_a2ff0fdd_a_seed_a_file_cannot_hold_is_refused_by_validate() {
    let mut scene = read(&bounce(json!({ "method": "anneal", "seed": 7 })));
    let set_seed = |scene: &mut Scene, seed: u64| {
        let Some(Track::Deform(track)) = scene.animation.as_mut().unwrap().tracks.first_mut()
        else {
            panic!("the bounce is a deformation track");
        };
        track.method = Method::Anneal(AnnealOptions::default().with_seed(seed));
    };
    set_seed(&mut scene, 9_370_350_542_929_015_000);
    let errors = scene.validate().unwrap_err();
    assert_eq!(
        errors.errors()[0].to_string(),
        "animation.tracks[0].seed: seed must be a whole number from 0 to 2^53, got 9370350542929015000"
    );
    set_seed(&mut scene, xbsc::animation::SEED_LIMIT - 1);
    assert!(scene.validate().is_ok());
    let again = Scene::from_json_str(&scene.to_json_string()).unwrap();
    assert_eq!(again, scene);
}
