//! Scene format v1 and v2: the JSON Schemas and the reader agree. Every example scene passes
//! both and round-trips; a corpus of broken scenes fails both. The version 1 schema stays as
//! it was: every version 1 example still passes it.

use serde_json::{json, Value};
use std::path::{Path, PathBuf};
use xbsc::Scene;

fn repository_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The schema of the newest version, which reads every version.
fn schema_validator() -> jsonschema::Validator {
    schema_validator_of(2)
}

fn schema_validator_of(version: u32) -> jsonschema::Validator {
    let path = repository_root().join(format!("schema/xbsc-scene-v{version}.schema.json"));
    let text = std::fs::read_to_string(&path).expect("the schema file");
    let schema: Value = serde_json::from_str(&text).expect("the schema is JSON");
    jsonschema::draft202012::new(&schema).expect("the schema is a valid draft 2020-12 schema")
}

fn schema_errors(validator: &jsonschema::Validator, document: &Value) -> Vec<String> {
    validator
        .iter_errors(document)
        .map(|e| format!("{}: {e}", e.instance_path()))
        .collect()
}

/// The example scenes, and the scenes FORMAT.md's pictures are rendered from.
fn example_files() -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = ["examples", "docs/images"]
        .iter()
        .flat_map(|folder| {
            std::fs::read_dir(repository_root().join(folder)).expect("a scene folder")
        })
        .map(|entry| entry.expect("a directory entry").path())
        .filter(|path| path.extension().is_some_and(|e| e == "json"))
        .collect();
    files.sort();
    files
}

#[test]
fn every_example_passes_the_schema_and_the_reader_and_round_trips() {
    let validator = schema_validator();
    let files = example_files();
    assert!(!files.is_empty(), "no example scenes found");
    for path in files {
        let text = std::fs::read_to_string(&path).unwrap();
        let document: Value = serde_json::from_str(&text).unwrap();
        let errors = schema_errors(&validator, &document);
        assert!(
            errors.is_empty(),
            "{} fails the schema:\n{}",
            path.display(),
            errors.join("\n")
        );
        if document["version"] == json!(1) {
            let errors = schema_errors(&schema_validator_of(1), &document);
            assert!(
                errors.is_empty(),
                "{} fails the version 1 schema",
                path.display()
            );
        }
        let scene = Scene::from_json_str(&text)
            .unwrap_or_else(|e| panic!("{} fails the reader:\n{e}", path.display()));
        let written = scene.to_json_string();
        assert_eq!(
            Scene::from_json_str(&written).unwrap(),
            scene,
            "{} does not round-trip",
            path.display()
        );
        let rewritten: Value = serde_json::from_str(&written).unwrap();
        assert!(
            schema_errors(&validator, &rewritten).is_empty(),
            "{}: the writer's output fails the schema",
            path.display()
        );
    }
}

/// A valid scene using every optional field.
fn full() -> Value {
    let point = |x: f64| json!({ "x": x, "y": 50, "r": [10, 5], "color": ["#ff0000", "#00ff0080"], "outer": [null, "#000000"] });
    json!({
        "$schema": "../schema/xbsc-scene-v1.schema.json",
        "format": "xbsc", "version": 1,
        "canvas": { "width": 300, "height": 200, "background": "#ffffff", "diffusion": "canvas" },
        "strokes": [
            {
                "id": "body", "degree": 2, "colorMode": "radial", "outlineMode": "offset",
                "caps": { "start": { "shape": "point", "length": 2 }, "end": { "shape": "custom", "points": [[1, 0.5], [1, -0.5]] } },
                "points": [point(10.0), point(100.0), point(200.0)]
            },
            { "id": "mark", "parent": "body", "caps": { "start": { "shape": "flat" } }, "points": [point(50.0), point(60.0), point(70.0), point(80.0)] }
        ]
    })
}

fn set(path: &[&str], value: Value) -> impl Fn(&mut Value) {
    let path: Vec<String> = path.iter().map(|s| s.to_string()).collect();
    move |document: &mut Value| *lookup(document, &path) = value.clone()
}

fn remove(path: &[&str], field: &'static str) -> impl Fn(&mut Value) {
    let path: Vec<String> = path.iter().map(|s| s.to_string()).collect();
    move |document: &mut Value| {
        lookup(document, &path)
            .as_object_mut()
            .unwrap()
            .remove(field);
    }
}

/// The value at `path`: object keys, or array indices written as numbers.
fn lookup<'a>(document: &'a mut Value, path: &[String]) -> &'a mut Value {
    let mut target = document;
    for key in path {
        target = match key.parse::<usize>() {
            Ok(index) => &mut target[index],
            Err(_) => &mut target[key.as_str()],
        };
    }
    target
}

/// A change to a scene document.
type Edit = Box<dyn Fn(&mut Value)>;

#[test]
fn the_full_scene_passes_both() {
    let document = full();
    assert_eq!(
        schema_errors(&schema_validator(), &document),
        Vec::<String>::new()
    );
    Scene::from_json_str(&document.to_string()).unwrap();
}

#[test]
fn schema_and_reader_reject_the_same_broken_scenes() {
    let validator = schema_validator();
    let p = ["strokes", "0", "points", "1"];
    let cases: Vec<(&str, Edit)> = vec![
        ("wrong format", Box::new(set(&["format"], json!("svg")))),
        ("wrong version", Box::new(set(&["version"], json!(3)))),
        (
            "animation in version 1",
            Box::new(set(
                &["animation"],
                json!({ "fps": 24, "duration": 1, "tracks": [] }),
            )),
        ),
        ("unknown top field", Box::new(set(&["title"], json!("x")))),
        ("no canvas", Box::new(remove(&[], "canvas"))),
        ("no strokes", Box::new(remove(&[], "strokes"))),
        ("zero width", Box::new(set(&["canvas", "width"], json!(0)))),
        (
            "huge height",
            Box::new(set(&["canvas", "height"], json!(9000))),
        ),
        (
            "fractional width",
            Box::new(set(&["canvas", "width"], json!(10.5))),
        ),
        (
            "bad background",
            Box::new(set(&["canvas", "background"], json!("white"))),
        ),
        (
            "bad diffusion",
            Box::new(set(&["canvas", "diffusion"], json!("all"))),
        ),
        (
            "empty id",
            Box::new(set(&["strokes", "0", "id"], json!(""))),
        ),
        ("no id", Box::new(remove(&["strokes", "0"], "id"))),
        (
            "degree 0",
            Box::new(set(&["strokes", "0", "degree"], json!(0))),
        ),
        (
            "degree 6",
            Box::new(set(&["strokes", "0", "degree"], json!(6))),
        ),
        (
            "degree 2.5",
            Box::new(set(&["strokes", "0", "degree"], json!(2.5))),
        ),
        (
            "too few points for degree 4",
            Box::new(set(&["strokes", "0", "degree"], json!(4))),
        ),
        (
            "too few points for the default degree",
            Box::new(remove(&["strokes", "0"], "degree")),
        ),
        (
            "unknown colour mode",
            Box::new(set(&["strokes", "0", "colorMode"], json!("spiral"))),
        ),
        (
            "unknown outline mode",
            Box::new(set(&["strokes", "0", "outlineMode"], json!("rough"))),
        ),
        (
            "parent not a string",
            Box::new(set(&["strokes", "1", "parent"], json!(3))),
        ),
        (
            "unknown stroke field",
            Box::new(set(&["strokes", "0", "width"], json!(3))),
        ),
        (
            "unknown cap field",
            Box::new(set(
                &["strokes", "0", "caps", "middle"],
                json!({ "shape": "round" }),
            )),
        ),
        (
            "unknown cap shape",
            Box::new(set(
                &["strokes", "0", "caps", "start", "shape"],
                json!("square"),
            )),
        ),
        (
            "cap without shape",
            Box::new(remove(&["strokes", "0", "caps", "start"], "shape")),
        ),
        (
            "zero cap length",
            Box::new(set(&["strokes", "0", "caps", "start", "length"], json!(0))),
        ),
        (
            "long cap",
            Box::new(set(
                &["strokes", "0", "caps", "start", "length"],
                json!(101),
            )),
        ),
        (
            "length on a flat cap",
            Box::new(set(&["strokes", "1", "caps", "start", "length"], json!(1))),
        ),
        (
            "points on a point cap",
            Box::new(set(
                &["strokes", "0", "caps", "start", "points"],
                json!([[1, 0]]),
            )),
        ),
        (
            "empty custom cap",
            Box::new(set(&["strokes", "0", "caps", "end", "points"], json!([]))),
        ),
        (
            "custom cap point of 3",
            Box::new(set(
                &["strokes", "0", "caps", "end", "points", "0"],
                json!([1, 0, 0]),
            )),
        ),
        (
            "custom cap point far",
            Box::new(set(
                &["strokes", "0", "caps", "end", "points", "0", "1"],
                json!(101),
            )),
        ),
        (
            "custom cap without points",
            Box::new(remove(&["strokes", "0", "caps", "end"], "points")),
        ),
        (
            "x a string",
            Box::new(set(
                &p,
                json!({ "x": "1", "y": 0, "r": [1, 1], "color": ["#000000", "#000000"] }),
            )),
        ),
        (
            "x far",
            Box::new(set(&[p[0], p[1], p[2], p[3], "x"], json!(2e6))),
        ),
        ("no y", Box::new(remove(&p, "y"))),
        (
            "negative radius",
            Box::new(set(&[p[0], p[1], p[2], p[3], "r", "0"], json!(-3))),
        ),
        (
            "huge radius",
            Box::new(set(&[p[0], p[1], p[2], p[3], "r", "1"], json!(2e5))),
        ),
        (
            "one radius",
            Box::new(set(&[p[0], p[1], p[2], p[3], "r"], json!([3]))),
        ),
        (
            "three radii",
            Box::new(set(&[p[0], p[1], p[2], p[3], "r"], json!([3, 3, 3]))),
        ),
        (
            "short colour",
            Box::new(set(&[p[0], p[1], p[2], p[3], "color", "0"], json!("#fff"))),
        ),
        (
            "named colour",
            Box::new(set(&[p[0], p[1], p[2], p[3], "color", "1"], json!("red"))),
        ),
        (
            "outer of one",
            Box::new(set(&[p[0], p[1], p[2], p[3], "outer"], json!([null]))),
        ),
        (
            "outer a number",
            Box::new(set(&[p[0], p[1], p[2], p[3], "outer", "0"], json!(0))),
        ),
        (
            "unknown point field",
            Box::new(set(&[p[0], p[1], p[2], p[3], "z"], json!(0))),
        ),
        ("strokes an object", Box::new(set(&["strokes"], json!({})))),
    ];
    for (name, edit) in cases {
        let mut document = full();
        edit(&mut document);
        let by_schema = schema_errors(&validator, &document);
        assert!(
            !by_schema.is_empty(),
            "{name}: the schema accepts it:\n{document:#}"
        );
        assert!(
            Scene::from_json_str(&document.to_string()).is_err(),
            "{name}: the reader accepts it:\n{document:#}"
        );
    }
}

/// A valid version 2 scene: `full()` with an animation using every kind of track.
fn animated_full() -> Value {
    let mut document = full();
    document["$schema"] = json!("../schema/xbsc-scene-v2.schema.json");
    document["version"] = json!(2);
    document["animation"] = json!({
        "fps": 24, "duration": 2, "loop": true,
        "tracks": [
            { "strokes": ["body"], "deform": "squash-stretch", "axis": "x", "pivot": [100, 50],
              "mode": "skeleton", "method": "anneal", "iterations": 10, "rate": 0.1, "seed": 3, "area": "mesh",
              "lock": [{ "stroke": "body", "point": 0, "side": 1 }], "fix": [{ "stroke": "body", "point": 2 }],
              "keys": [{ "time": 0, "value": 1, "easing": "ease-in-out" }, { "time": 1, "value": 0.6, "easing": [0.3, -0.4, 0.7, 1.5] }, { "time": 2, "value": 1 }] },
            { "stroke": "mark", "point": 1, "property": "y", "keys": [{ "time": 0, "value": 50, "easing": "hold" }, { "time": 1, "value": 55 }] },
            { "stroke": "mark", "point": 0, "property": "color1", "keys": [{ "time": 0, "value": "#ff0000" }, { "time": 2, "value": "#0000ff80" }] },
            { "stroke": "body", "property": "capStartLength", "keys": [{ "time": 0.5, "value": 2 }, { "time": 1.5, "value": 3 }] }
        ]
    });
    document
}

#[test]
fn the_animated_scene_passes_both_and_round_trips() {
    let document = animated_full();
    assert_eq!(
        schema_errors(&schema_validator(), &document),
        Vec::<String>::new()
    );
    let scene = Scene::from_json_str(&document.to_string()).unwrap();
    let written = scene.to_json_string();
    let rewritten: Value = serde_json::from_str(&written).unwrap();
    assert!(
        schema_errors(&schema_validator(), &rewritten).is_empty(),
        "{written}"
    );
    assert_eq!(Scene::from_json_str(&written).unwrap(), scene);
    // The version 1 schema knows no animation.
    assert!(!schema_errors(&schema_validator_of(1), &document).is_empty());
}

#[test]
fn schema_and_reader_reject_the_same_broken_animations() {
    let validator = schema_validator();
    let cases: Vec<(&str, Edit)> = vec![
        ("fps 0", Box::new(set(&["animation", "fps"], json!(0)))),
        ("no tracks", Box::new(remove(&["animation"], "tracks"))),
        (
            "easing with 3 numbers",
            Box::new(set(
                &["animation", "tracks", "0", "keys", "0", "easing"],
                json!([0.4, 0, 1]),
            )),
        ),
        (
            "unknown property",
            Box::new(set(
                &["animation", "tracks", "1", "property"],
                json!("radius"),
            )),
        ),
        (
            "negative time",
            Box::new(set(
                &["animation", "tracks", "1", "keys", "0", "time"],
                json!(-1),
            )),
        ),
        (
            "factor 0",
            Box::new(set(
                &["animation", "tracks", "0", "keys", "0", "value"],
                json!(0),
            )),
        ),
        (
            "unknown deformation",
            Box::new(set(&["animation", "tracks", "0", "deform"], json!("twist"))),
        ),
        (
            "side 3",
            Box::new(set(
                &["animation", "tracks", "0", "lock", "0", "side"],
                json!(3),
            )),
        ),
        (
            "colour for y",
            Box::new(set(
                &["animation", "tracks", "1", "keys", "0", "value"],
                json!("#ffffff"),
            )),
        ),
        (
            "seed with exact",
            Box::new(set(&["animation", "tracks", "0", "method"], json!("exact"))),
        ),
    ];
    for (name, edit) in cases {
        let mut document = animated_full();
        edit(&mut document);
        assert!(
            !schema_errors(&validator, &document).is_empty(),
            "{name}: the schema accepts it:\n{document:#}"
        );
        assert!(
            Scene::from_json_str(&document.to_string()).is_err(),
            "{name}: the reader accepts it"
        );
    }
}

#[test]
fn rules_beyond_the_schema_are_left_to_the_reader() {
    // Unique ids and existing, acyclic parents cannot be said in JSON Schema: the schema
    // accepts these and the reader rejects them. FORMAT.md and the schema's description say so.
    let validator = schema_validator();
    let cases = [
        ("duplicate id", set(&["strokes", "1", "id"], json!("body"))),
        (
            "missing parent",
            set(&["strokes", "1", "parent"], json!("vase")),
        ),
        (
            "self parent",
            set(&["strokes", "0", "parent"], json!("body")),
        ),
    ];
    let animated = |path: &[&str], value: Value| -> Edit {
        let edit = set(path, value);
        Box::new(move |document: &mut Value| {
            *document = animated_full();
            edit(document)
        })
    };
    let cases: Vec<(&str, Edit)> = cases
        .into_iter()
        .map(|(name, edit)| (name, Box::new(edit) as Edit))
        .chain([
            (
                "key out of order",
                animated(&["animation", "tracks", "1", "keys", "1", "time"], json!(0)),
            ),
            (
                "missing stroke",
                animated(&["animation", "tracks", "1", "stroke"], json!("nose")),
            ),
            (
                "missing point",
                animated(&["animation", "tracks", "1", "point"], json!(40)),
            ),
            (
                "key after the end",
                animated(&["animation", "tracks", "1", "keys", "1", "time"], json!(5)),
            ),
            (
                "not a whole number of frames",
                animated(&["animation", "duration"], json!(1.01)),
            ),
        ])
        .collect();
    for (name, edit) in cases {
        let mut document = full();
        edit(&mut document);
        assert!(schema_errors(&validator, &document).is_empty(), "{name}");
        assert!(
            Scene::from_json_str(&document.to_string()).is_err(),
            "{name}: the reader accepts it"
        );
    }
}
