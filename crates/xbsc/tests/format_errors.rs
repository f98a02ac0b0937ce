//! Scene format v1: every kind of bad input gives an error that names where it is and what is
//! wrong, all errors at once, and nothing panics.

use serde_json::{json, Value};
use xbsc::Scene;

/// A small valid scene: one cubic stroke of four points.
fn valid() -> Value {
    json!({
        "format": "xbsc", "version": 1,
        "canvas": { "width": 700, "height": 500 },
        "strokes": [{
            "id": "s", "degree": 3,
            "points": [
                { "x": 100, "y": 100, "r": [10, 20], "color": ["#ff0000", "#00ff00"] },
                { "x": 200, "y": 150, "r": [10, 20], "color": ["#ff0000", "#00ff00"] },
                { "x": 300, "y": 150, "r": [10, 20], "color": ["#ff0000", "#00ff00"] },
                { "x": 400, "y": 100, "r": [10, 20], "color": ["#ff0000", "#00ff00"], "outer": [null, "#000000"] }
            ]
        }]
    })
}

/// The errors for `text`, as `path: message` lines; panics if the text is accepted.
fn errors(text: &str) -> Vec<String> {
    match Scene::from_json_str(text) {
        Ok(scene) => panic!("accepted: {scene:?}"),
        Err(errors) => errors.errors().iter().map(|e| e.to_string()).collect(),
    }
}

fn errors_of(value: &Value) -> Vec<String> {
    errors(&value.to_string())
}

/// Asserts that exactly one error was reported, at `path`, containing each of `fragments`.
fn assert_single(found: &[String], path: &str, fragments: &[&str]) {
    assert_eq!(
        found.len(),
        1,
        "expected one error at {path}, got {found:#?}"
    );
    let line = &found[0];
    let prefix = if path.is_empty() {
        String::new()
    } else {
        format!("{path}: ")
    };
    assert!(
        line.starts_with(&prefix),
        "expected path {path:?} in {line:?}"
    );
    for fragment in fragments {
        assert!(line.contains(fragment), "expected {fragment:?} in {line:?}");
    }
}

fn with(mut value: Value, edit: impl FnOnce(&mut Value)) -> Value {
    edit(&mut value);
    value
}

#[test]
fn the_valid_scene_is_accepted() {
    let scene = Scene::from_json_str(&valid().to_string()).unwrap();
    assert_eq!(scene.strokes.len(), 1);
    assert_eq!(
        scene.strokes[0].points[3].outer,
        [None, Some(xbsc::Color::BLACK)]
    );
    assert_eq!(scene.canvas.background, xbsc::Color::WHITE);
}

#[test]
fn text_that_is_not_json_names_line_and_column() {
    let found = errors("{\n  \"format\": \"xbsc\",\n  \"version\": 1,,\n}");
    assert_single(&found, "", &["not valid JSON", "line 3 column 16"]);
    assert_single(&errors(""), "", &["not valid JSON", "EOF"]);
    assert_single(
        &errors("{} trailing"),
        "",
        &["not valid JSON", "trailing characters"],
    );
}

#[test]
fn a_number_too_large_for_a_float_is_rejected_not_made_infinite() {
    let text = valid().to_string().replace("\"x\":100", "\"x\":1e999");
    assert!(text.contains("1e999"));
    assert_single(
        &errors(&text),
        "",
        &["not valid JSON", "number out of range", "line 1"],
    );
}

#[test]
fn the_top_level_must_be_an_object() {
    assert_single(
        &errors("[1, 2]"),
        "",
        &["expected a scene (an object), got an array"],
    );
    assert_single(&errors("null"), "", &["got null"]);
}

#[test]
fn wrong_format_and_version() {
    let found = errors_of(&with(valid(), |v| v["format"] = json!("svg")));
    assert_single(&found, "format", &["\"xbsc\"", "got a string \"svg\""]);
    for version in [json!(3), json!(0), json!(1.5)] {
        let found = errors_of(&with(valid(), |v| v["version"] = version.clone()));
        assert_single(
            &found,
            "version",
            &[
                &format!("unsupported version {}", version.as_f64().unwrap()),
                "reads versions 1 to 2",
            ],
        );
    }
    let found = errors_of(&with(valid(), |v| v["version"] = json!("1")));
    assert_single(
        &found,
        "version",
        &["expected a version number (1 to 2), got a string \"1\""],
    );
    // Version 2 is version 1 plus `animation`: the same scene reads the same in both.
    let v1 = Scene::from_json_str(&valid().to_string()).unwrap();
    let v2 = Scene::from_json_str(&with(valid(), |v| v["version"] = json!(2)).to_string()).unwrap();
    assert_eq!(v1, v2);
}

#[test]
fn missing_required_fields_are_each_named() {
    let found = errors_of(&json!({}));
    let expected = [
        "format: missing",
        "version: missing",
        "canvas: missing",
        "strokes: missing",
    ];
    assert_eq!(found.len(), expected.len(), "{found:#?}");
    for (line, start) in found.iter().zip(expected) {
        assert!(
            line.starts_with(start),
            "{line:?} should start with {start:?}"
        );
    }
    let found = errors_of(&with(valid(), |v| {
        v["strokes"][0]["points"][2]
            .as_object_mut()
            .unwrap()
            .remove("r");
    }));
    assert_single(
        &found,
        "strokes[0].points[2].r",
        &["missing required field `r`"],
    );
    let found = errors_of(&with(valid(), |v| {
        v["canvas"].as_object_mut().unwrap().remove("width");
    }));
    assert_single(&found, "canvas.width", &["missing required field `width`"]);
}

#[test]
fn unknown_fields_are_named_with_a_suggestion() {
    let found = errors_of(&with(valid(), |v| {
        v["strokes"][0]["colour_mode"] = json!("radial")
    }));
    assert_single(
        &found,
        "strokes[0].colour_mode",
        &[
            "unknown field `colour_mode` in a stroke",
            "did you mean `colorMode`?",
        ],
    );
    let found = errors_of(&with(valid(), |v| {
        v["strokes"][0]["points"][1]["z"] = json!(3)
    }));
    assert_single(
        &found,
        "strokes[0].points[1].z",
        &[
            "unknown field `z` in a control point",
            "expected one of: x, y, r, color, outer",
        ],
    );
    let found = errors_of(&with(valid(), |v| v["canvas"]["my size"] = json!(3)));
    assert_single(&found, "canvas[\"my size\"]", &["unknown field `my size`"]);
}

#[test]
fn a_field_given_twice_is_an_error_not_a_silent_overwrite() {
    let text = r#"{"format":"xbsc","version":1,"canvas":{"width":10,"height":10,"width":20},"strokes":[]}"#;
    assert_single(&errors(text), "canvas.width", &["given more than once"]);
}

#[test]
fn wrong_types_say_what_was_expected_and_found() {
    let found = errors_of(&with(valid(), |v| {
        v["strokes"][0]["points"][0]["x"] = json!("100")
    }));
    assert_single(
        &found,
        "strokes[0].points[0].x",
        &["expected a number, got a string \"100\""],
    );
    let found = errors_of(&with(valid(), |v| {
        v["strokes"][0]["points"][0]["r"] = json!(10)
    }));
    assert_single(
        &found,
        "strokes[0].points[0].r",
        &["expected an array of 2 radii (side 1, side 2), got a number 10"],
    );
    let found = errors_of(&with(valid(), |v| {
        v["strokes"][0]["points"][0]["r"] = json!([1, 2, 3])
    }));
    assert_single(&found, "strokes[0].points[0].r", &["got 3 items"]);
    let found = errors_of(&with(valid(), |v| v["strokes"] = json!({})));
    assert_single(
        &found,
        "strokes",
        &["expected an array of strokes, got an object"],
    );
    let found = errors_of(&with(valid(), |v| {
        v["strokes"][0]["colorMode"] = json!("spiral")
    }));
    assert_single(
        &found,
        "strokes[0].colorMode",
        &["one of \"linear\", \"radial\"", "\"spiral\""],
    );
    let found = errors_of(&with(valid(), |v| v["strokes"][0]["id"] = json!(7)));
    assert_single(
        &found,
        "strokes[0].id",
        &["expected a string, got a number 7"],
    );
}

#[test]
fn too_few_control_points_says_how_many_are_needed() {
    let found = errors_of(&with(valid(), |v| {
        v["strokes"][0]["points"]
            .as_array_mut()
            .unwrap()
            .truncate(2);
    }));
    assert_single(
        &found,
        "strokes[0].points",
        &["degree 3 needs at least 4 control points, got 2"],
    );
    let found = errors_of(&with(valid(), |v| {
        v["strokes"][0]["degree"] = json!(5);
    }));
    assert_single(
        &found,
        "strokes[0].points",
        &["degree 5 needs at least 6 control points, got 4"],
    );
    // Degree 1 with two points is the smallest stroke.
    let two = with(valid(), |v| {
        v["strokes"][0]["degree"] = json!(1);
        v["strokes"][0]["points"]
            .as_array_mut()
            .unwrap()
            .truncate(2);
    });
    assert!(Scene::from_json_str(&two.to_string()).is_ok());
}

#[test]
fn degree_outside_one_to_five() {
    for degree in [json!(0), json!(6), json!(-1), json!(2.5), json!(1e300)] {
        let found = errors_of(&with(valid(), |v| {
            v["strokes"][0]["degree"] = degree.clone()
        }));
        assert_single(
            &found,
            "strokes[0].degree",
            &["degree must be a whole number from 1 to 5"],
        );
    }
    // A whole number written with a fraction is the same number, as in JSON Schema.
    let scene = Scene::from_json_str(
        &with(valid(), |v| v["strokes"][0]["degree"] = json!(2.0)).to_string(),
    )
    .unwrap();
    assert_eq!(scene.strokes[0].degree, 2);
}

#[test]
fn radii_must_be_finite_non_negative_and_bounded() {
    let found = errors_of(&with(valid(), |v| {
        v["strokes"][0]["points"][1]["r"][0] = json!(-3)
    }));
    assert_single(
        &found,
        "strokes[0].points[1].r[0]",
        &["radius must be a finite number from 0 to", "got -3"],
    );
    let found = errors_of(&with(valid(), |v| {
        v["strokes"][0]["points"][1]["r"][1] = json!(1e6)
    }));
    assert_single(
        &found,
        "strokes[0].points[1].r[1]",
        &["from 0 to 100000", "got 1000000"],
    );
    let zero = with(valid(), |v| {
        v["strokes"][0]["points"][1]["r"] = json!([0, 0])
    });
    assert!(
        Scene::from_json_str(&zero.to_string()).is_ok(),
        "a zero radius is allowed"
    );
}

#[test]
fn coordinates_must_be_bounded() {
    let found = errors_of(&with(valid(), |v| {
        v["strokes"][0]["points"][2]["y"] = json!(-2e6)
    }));
    assert_single(
        &found,
        "strokes[0].points[2].y",
        &["|y| <= 1000000", "got -2000000"],
    );
}

#[test]
fn canvas_size_limits() {
    for (width, shown) in [
        (json!(0), "got 0"),
        (json!(-5), "got -5"),
        (json!(10000), "got 10000"),
        (json!(10.5), "got 10.5"),
    ] {
        let found = errors_of(&with(valid(), |v| v["canvas"]["width"] = width.clone()));
        assert_single(
            &found,
            "canvas.width",
            &["whole number of pixels from 1 to 8192", shown],
        );
    }
}

#[test]
fn bad_colours() {
    for bad in ["red", "#12345", "#1234567", "#gg0000", "ff0000", "#ff0000 "] {
        let found = errors_of(&with(valid(), |v| {
            v["strokes"][0]["points"][0]["color"][1] = json!(bad)
        }));
        assert_single(
            &found,
            "strokes[0].points[0].color[1]",
            &["expected a colour \"#rrggbb\" or \"#rrggbbaa\""],
        );
    }
    let found = errors_of(&with(valid(), |v| v["canvas"]["background"] = json!(null)));
    assert_single(&found, "canvas.background", &["got null"]);
    let found = errors_of(&with(valid(), |v| {
        v["strokes"][0]["points"][0]["outer"] = json!([null, 5])
    }));
    assert_single(&found, "strokes[0].points[0].outer[1]", &["got a number 5"]);
    let ok = with(valid(), |v| {
        v["strokes"][0]["points"][0]["color"] = json!(["#AbCdEf", "#00000080"])
    });
    let scene = Scene::from_json_str(&ok.to_string()).unwrap();
    assert_eq!(
        scene.strokes[0].points[0].color,
        [
            xbsc::Color::rgb(0xab, 0xcd, 0xef),
            xbsc::Color::rgba(0, 0, 0, 0x80)
        ]
    );
}

#[test]
fn cap_shapes_and_their_fields() {
    let found = errors_of(&with(valid(), |v| {
        v["strokes"][0]["caps"] = json!({ "start": { "shape": "sqare" } })
    }));
    assert_single(
        &found,
        "strokes[0].caps.start.shape",
        &["unknown cap shape \"sqare\"", "round, flat, point, custom"],
    );
    let found = errors_of(&with(valid(), |v| {
        v["strokes"][0]["caps"] = json!({ "end": { "shape": "rond" } })
    }));
    assert_single(
        &found,
        "strokes[0].caps.end.shape",
        &["did you mean \"round\"?"],
    );
    let found = errors_of(&with(valid(), |v| {
        v["strokes"][0]["caps"] = json!({ "end": { "length": 2 } })
    }));
    assert_single(
        &found,
        "strokes[0].caps.end.shape",
        &["missing required field `shape`"],
    );
    let found = errors_of(&with(valid(), |v| {
        v["strokes"][0]["caps"] = json!({ "end": { "shape": "round", "length": 2 } })
    }));
    assert_single(
        &found,
        "strokes[0].caps.end.length",
        &["belongs to shape \"point\", not to \"round\""],
    );
    let found = errors_of(&with(valid(), |v| {
        v["strokes"][0]["caps"] = json!({ "middle": { "shape": "round" } })
    }));
    assert_single(
        &found,
        "strokes[0].caps.middle",
        &["unknown field `middle`"],
    );
}

#[test]
fn bad_cap_lengths_and_custom_points() {
    for length in [json!(0), json!(-1), json!(101)] {
        let found = errors_of(&with(valid(), |v| {
            v["strokes"][0]["caps"] = json!({ "end": { "shape": "point", "length": length } })
        }));
        assert_single(
            &found,
            "strokes[0].caps.end.length",
            &["length must be a number above 0 and at most 100"],
        );
    }
    let found = errors_of(&with(valid(), |v| {
        v["strokes"][0]["caps"] = json!({ "start": { "shape": "custom", "points": [] } })
    }));
    assert_single(
        &found,
        "strokes[0].caps.start.points",
        &["needs at least 1 point"],
    );
    let found = errors_of(&with(valid(), |v| {
        v["strokes"][0]["caps"] = json!({ "start": { "shape": "custom" } })
    }));
    assert_single(
        &found,
        "strokes[0].caps.start.points",
        &["missing required field `points`"],
    );
    let found =
        errors_of(&with(
            valid(),
            |v| {
                v["strokes"][0]["caps"] =
                    json!({ "start": { "shape": "custom", "points": [[1, 0], [0.5, 500]] } })
            },
        ));
    assert_single(
        &found,
        "strokes[0].caps.start.points[1][1]",
        &["|v| <= 100", "got 500"],
    );
    let found = errors_of(&with(valid(), |v| {
        v["strokes"][0]["caps"] = json!({ "start": { "shape": "custom", "points": [[1]] } })
    }));
    assert_single(
        &found,
        "strokes[0].caps.start.points[0]",
        &["array of 2 numbers [u, v], got 1 item"],
    );
}

fn two_strokes(first: Value, second: Value) -> Value {
    with(valid(), |v| {
        let stroke = v["strokes"][0].clone();
        let mut a = stroke.clone();
        let mut b = stroke;
        a.as_object_mut()
            .unwrap()
            .extend(first.as_object().unwrap().clone());
        b.as_object_mut()
            .unwrap()
            .extend(second.as_object().unwrap().clone());
        v["strokes"] = json!([a, b]);
    })
}

#[test]
fn ids_must_be_unique_and_not_empty() {
    let found = errors_of(&two_strokes(json!({ "id": "eye" }), json!({ "id": "eye" })));
    assert_single(
        &found,
        "strokes[1].id",
        &["duplicate id \"eye\"", "strokes[0]"],
    );
    let found = errors_of(&two_strokes(json!({ "id": "a" }), json!({ "id": "" })));
    assert_single(&found, "strokes[1].id", &["id must not be empty"]);
}

#[test]
fn parents_must_exist_and_not_form_cycles() {
    let found = errors_of(&two_strokes(
        json!({ "id": "vase" }),
        json!({ "id": "mark", "parent": "vace" }),
    ));
    assert_single(
        &found,
        "strokes[1].parent",
        &["parent \"vace\" is not the id of any stroke"],
    );
    let found = errors_of(&two_strokes(
        json!({ "id": "a", "parent": "a" }),
        json!({ "id": "b" }),
    ));
    assert_single(
        &found,
        "strokes[0].parent",
        &["cannot be a marking inside itself"],
    );
    let found = errors_of(&two_strokes(
        json!({ "id": "a", "parent": "b" }),
        json!({ "id": "b", "parent": "a" }),
    ));
    assert_single(
        &found,
        "strokes[0].parent",
        &["cycle: \"a\" -> \"b\" -> \"a\""],
    );
    let ok = two_strokes(
        json!({ "id": "vase" }),
        json!({ "id": "mark", "parent": "vase" }),
    );
    let scene = Scene::from_json_str(&ok.to_string()).unwrap();
    assert_eq!(
        scene.markings().map(|s| s.id.as_str()).collect::<Vec<_>>(),
        ["mark"]
    );
    // `null` is the same as no parent.
    let null = two_strokes(json!({ "id": "a", "parent": null }), json!({ "id": "b" }));
    assert_eq!(
        Scene::from_json_str(&null.to_string())
            .unwrap()
            .markings()
            .count(),
        0
    );
}

#[test]
fn a_long_cycle_is_named_once_from_its_first_stroke() {
    let mut scene = Scene::from_json_str(&valid().to_string()).unwrap();
    let template = scene.strokes[0].clone();
    let ids = ["root", "c", "d", "e"];
    scene.strokes = ids
        .iter()
        .map(|id| xbsc::Stroke {
            id: id.to_string(),
            ..template.clone()
        })
        .collect();
    scene.strokes[1].parent = Some("e".into()); // c -> e -> d -> c
    scene.strokes[3].parent = Some("d".into());
    scene.strokes[2].parent = Some("c".into());
    scene.strokes[0].parent = Some("c".into()); // root leads into the cycle but is not in it
    let found: Vec<String> = scene
        .validate()
        .unwrap_err()
        .errors()
        .iter()
        .map(|e| e.to_string())
        .collect();
    assert_single(
        &found,
        "strokes[1].parent",
        &["\"c\" -> \"e\" -> \"d\" -> \"c\""],
    );
}

#[test]
fn all_errors_are_reported_at_once_in_document_order() {
    let bad = with(valid(), |v| {
        v["canvas"]["height"] = json!(0);
        v["strokes"][0]["points"][0]["r"][0] = json!(-1);
        v["strokes"][0]["points"][1]["color"][0] = json!("blue");
        v["strokes"][0]["points"][3]["x"] = json!(f64::MAX);
        v["strokes"][0]["extra"] = json!(true);
    });
    let found = errors_of(&bad);
    assert_eq!(found.len(), 5, "{found:#?}");
    assert!(found[0].starts_with("canvas.height: "));
    for path in [
        "strokes[0].points[0].r[0]",
        "strokes[0].points[1].color[0]",
        "strokes[0].points[3].x",
        "strokes[0].extra",
    ] {
        assert!(
            found
                .iter()
                .any(|line| line.starts_with(&format!("{path}: "))),
            "no error at {path}: {found:#?}"
        );
    }
    let display = Scene::from_json_str(&bad.to_string())
        .unwrap_err()
        .to_string();
    assert_eq!(display.lines().count(), 5);
}

#[test]
fn a_wrong_value_does_not_cause_a_second_error_about_its_placeholder() {
    // The bad degree must not also produce a point-count error about a placeholder degree.
    let found = errors_of(&with(valid(), |v| {
        v["strokes"][0]["degree"] = json!("three")
    }));
    assert_single(
        &found,
        "strokes[0].degree",
        &["expected a whole number from 1 to 5"],
    );
    // A stroke that is not an object gives one error, not also "needs 4 control points".
    let found = errors_of(&with(valid(), |v| v["strokes"] = json!([5])));
    assert_single(
        &found,
        "strokes[0]",
        &["expected a stroke (an object), got a number 5"],
    );
    let found = errors_of(&with(valid(), |v| v["canvas"] = json!("big")));
    assert_single(&found, "canvas", &["expected the canvas (an object)"]);
}

#[test]
fn validate_catches_what_only_code_can_build() {
    let mut scene = Scene::from_json_str(&valid().to_string()).unwrap();
    assert!(scene.validate().is_ok());
    scene.strokes[0].points[0].x = f64::NAN;
    scene.strokes[0].points[1].r[1] = f64::INFINITY;
    scene.strokes[0].caps.end = xbsc::Cap::Point { length: f64::NAN };
    let found: Vec<String> = scene
        .validate()
        .unwrap_err()
        .errors()
        .iter()
        .map(|e| e.to_string())
        .collect();
    assert_eq!(found.len(), 3, "{found:#?}");
    assert!(found
        .iter()
        .any(|l| l.starts_with("strokes[0].points[0].x: ") && l.contains("got NaN")));
    assert!(found
        .iter()
        .any(|l| l.starts_with("strokes[0].points[1].r[1]: ") && l.contains("got inf")));
    assert!(found
        .iter()
        .any(|l| l.starts_with("strokes[0].caps.end.length: ")));
}

#[test]
fn an_unknown_field_with_a_newline_in_its_name_is_one_line() {
    let text = valid().to_string().replace("\"canvas\"", "\"c\\nvas\"");
    let found = errors(&text);
    assert!(
        found[0].starts_with("[\"c\\nvas\"]: unknown field `c\\nvas`"),
        "{found:#?}"
    );
    assert!(found.iter().all(|line| !line.contains('\n')), "{found:#?}");
}

#[test]
fn deeply_nested_input_is_an_error_not_a_stack_overflow() {
    let text = "[".repeat(100_000);
    assert_single(&errors(&text), "", &["not valid JSON", "recursion limit"]);
}

mod never_panics {
    use super::valid;
    use proptest::prelude::*;
    use xbsc::Scene;

    proptest! {
        #![proptest_config(ProptestConfig { cases: 300, ..ProptestConfig::default() })]

        /// Any text at all gives a scene or errors, each error with a message.
        #[test]
        fn on_any_text(text in "\\PC{0,200}") {
            if let Err(errors) = Scene::from_json_str(&text) {
                prop_assert!(errors.errors().iter().all(|e| !e.message.is_empty()));
            }
        }

        /// A valid scene with one character deleted or replaced: near-misses reach deep into
        /// the reader and the validator.
        #[test]
        fn on_a_damaged_scene(position in any::<prop::sample::Index>(), replacement in prop::option::of(any::<char>())) {
            let mut text: Vec<char> = valid().to_string().chars().collect();
            let i = position.index(text.len());
            match replacement {
                Some(c) => text[i] = c,
                None => { text.remove(i); }
            }
            let text: String = text.into_iter().collect();
            match Scene::from_json_str(&text) {
                Ok(scene) => prop_assert!(scene.validate().is_ok()),
                Err(errors) => prop_assert!(!errors.is_empty() && errors.to_string().lines().count() == errors.len()),
            }
        }

        /// Any JSON value in any field position: replace one value in the valid scene.
        #[test]
        fn on_any_value_anywhere(path in prop::collection::vec(any::<prop::sample::Index>(), 1..6), value in json_value()) {
            let mut document = valid();
            // Walk down read-only to find a JSON pointer, then replace what it points at.
            let mut pointer = String::new();
            let mut current = &document;
            for step in &path {
                let (key, next) = match current {
                    serde_json::Value::Object(map) if !map.is_empty() => {
                        let (key, next) = map.iter().nth(step.index(map.len())).unwrap();
                        (key.replace('~', "~0").replace('/', "~1"), next)
                    }
                    serde_json::Value::Array(items) if !items.is_empty() => {
                        let i = step.index(items.len());
                        (i.to_string(), &items[i])
                    }
                    _ => break,
                };
                pointer.push('/');
                pointer.push_str(&key);
                current = next;
            }
            let target = document.pointer_mut(&pointer).unwrap();
            *target = value;
            let _ = Scene::from_json_str(&document.to_string());
        }
    }

    fn json_value() -> impl Strategy<Value = serde_json::Value> {
        let leaf = prop_oneof![
            Just(serde_json::Value::Null),
            any::<bool>().prop_map(serde_json::Value::from),
            any::<f64>()
                .prop_filter("JSON numbers are finite", |v| v.is_finite())
                .prop_map(serde_json::Value::from),
            any::<i64>().prop_map(serde_json::Value::from),
            "[#a-z0-9 ]{0,10}".prop_map(serde_json::Value::from),
        ];
        leaf.prop_recursive(3, 16, 4, |inner| {
            prop_oneof![
                prop::collection::vec(inner.clone(), 0..4).prop_map(serde_json::Value::from),
                prop::collection::btree_map("[a-z]{1,6}", inner, 0..4)
                    .prop_map(|map| serde_json::Value::Object(map.into_iter().collect())),
            ]
        })
    }
}

#[test]
fn hidden_and_locked_are_booleans_named_by_their_path() {
    let bad = with(valid(), |v| {
        v["strokes"][0]["hidden"] = json!("yes");
        v["strokes"][0]["locked"] = json!(1);
    });
    let found = errors_of(&bad);
    assert_eq!(found.len(), 2, "{found:#?}");
    assert!(
        found[0].starts_with("strokes[0].hidden: expected true or false, got a string"),
        "{found:#?}"
    );
    assert!(
        found[1].starts_with("strokes[0].locked: expected true or false, got a number"),
        "{found:#?}"
    );
}

#[test]
fn hidden_and_locked_round_trip_and_are_written_only_when_set() {
    let plain = Scene::from_json_str(&valid().to_string()).unwrap();
    assert!(!plain.strokes[0].hidden && !plain.strokes[0].locked);
    let text = plain.to_json_string();
    assert!(
        !text.contains("hidden") && !text.contains("locked"),
        "{text}"
    );
    let flagged = with(valid(), |v| {
        v["strokes"][0]["hidden"] = json!(true);
        v["strokes"][0]["locked"] = json!(true);
    });
    let scene = Scene::from_json_str(&flagged.to_string()).unwrap();
    assert!(scene.strokes[0].hidden && scene.strokes[0].locked);
    let again = Scene::from_json_str(&scene.to_json_string()).unwrap();
    assert_eq!(again, scene);
    // `false` written by another program reads as the default.
    let explicit = with(valid(), |v| v["strokes"][0]["hidden"] = json!(false));
    assert_eq!(Scene::from_json_str(&explicit.to_string()).unwrap(), plain);
}
