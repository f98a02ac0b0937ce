//! Scene format v1: `Scene::to_json_string` writes what `Scene::from_json_str` reads back to an
//! equal scene, for any valid scene, with defaults left out.

use proptest::prelude::*;
use xbsc::{
    Canvas, Cap, Caps, Color, ColorMode, ControlPoint, DiffusionExtent, OutlineMode, Scene, Stroke,
};

fn color() -> impl Strategy<Value = Color> {
    any::<[u8; 4]>().prop_map(|[r, g, b, a]| Color::rgba(r, g, b, a))
}

/// Any finite value in the range, including awkward ones for a printer (tiny, negative zero).
fn number(range: std::ops::RangeInclusive<f64>) -> impl Strategy<Value = f64> {
    prop_oneof![
        range.clone(),
        Just(0.0),
        Just(-0.0),
        (-10i32..10).prop_map(f64::from),
        Just(1e-300),
        Just(0.1 + 0.2),
    ]
    .prop_filter("in range", move |v| range.contains(v))
}

fn cap() -> impl Strategy<Value = Cap> {
    prop_oneof![
        Just(Cap::Round),
        Just(Cap::Flat),
        (1e-6f64..=100.0).prop_map(|length| Cap::Point { length }),
        Just(Cap::Point { length: 1.0 }),
        prop::collection::vec([number(-100.0..=100.0), number(-100.0..=100.0)], 1..6)
            .prop_map(|points| Cap::Custom { points }),
    ]
}

fn point() -> impl Strategy<Value = ControlPoint> {
    (
        number(-1e6..=1e6),
        number(-1e6..=1e6),
        [number(0.0..=1e5), number(0.0..=1e5)],
        [color(), color()],
        [prop::option::of(color()), prop::option::of(color())],
    )
        .prop_map(|(x, y, r, color, outer)| ControlPoint {
            x,
            y,
            r,
            color,
            outer,
        })
}

fn stroke(index: usize) -> impl Strategy<Value = Stroke> {
    (1usize..=5)
        .prop_flat_map(|degree| {
            (
                Just(degree),
                prop::collection::vec(point(), degree + 1..degree + 5),
            )
        })
        .prop_flat_map(move |(degree, points)| {
            (
                Just(degree),
                Just(points),
                prop_oneof![Just(ColorMode::Linear), Just(ColorMode::Radial)],
                prop_oneof![Just(OutlineMode::Exact), Just(OutlineMode::Offset)],
                cap(),
                cap(),
                // Odd characters in ids must survive quoting.
                prop_oneof![
                    Just(format!("s{index}")),
                    Just(format!("stroke \"{index}\" \\ é\n"))
                ],
            )
        })
        .prop_map(
            |(degree, points, color_mode, outline_mode, start, end, id)| Stroke {
                id,
                degree,
                color_mode,
                outline_mode,
                caps: Caps { start, end },
                points,
                parent: None,
                hidden: false,
                locked: false,
            },
        )
}

fn scene() -> impl Strategy<Value = Scene> {
    (
        1u32..=8192,
        1u32..=8192,
        color(),
        prop_oneof![
            Just(DiffusionExtent::Strokes),
            Just(DiffusionExtent::Canvas)
        ],
        prop::collection::vec(any::<prop::sample::Index>(), 0..4),
    )
        .prop_flat_map(|(width, height, background, diffusion, strokes)| {
            let strokes: Vec<_> = (0..strokes.len()).map(stroke).collect();
            (
                Just(Canvas {
                    width: f64::from(width),
                    height: f64::from(height),
                    background,
                    diffusion,
                }),
                strokes,
            )
        })
        .prop_map(|(canvas, mut strokes)| {
            // Every later stroke a marking inside the first: parents always point backwards,
            // so there is no cycle.
            for i in 1..strokes.len() {
                strokes[i].parent = Some(strokes[0].id.clone());
            }
            Scene {
                canvas,
                strokes,
                animation: None,
            }
        })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 200, ..ProptestConfig::default() })]

    #[test]
    fn every_valid_scene_round_trips_exactly(scene in scene()) {
        prop_assert!(scene.validate().is_ok(), "generator made an invalid scene: {:?}", scene.validate());
        let text = scene.to_json_string();
        let back = Scene::from_json_str(&text).map_err(|e| TestCaseError::fail(format!("{e}\n{text}")))?;
        prop_assert_eq!(&back, &scene);
        // Bit-exact, beyond f64's ==, which takes -0.0 for 0.0.
        for (a, b) in back.strokes.iter().zip(&scene.strokes) {
            for (p, q) in a.points.iter().zip(&b.points) {
                prop_assert_eq!(p.x.to_bits(), q.x.to_bits());
                prop_assert_eq!(p.r[1].to_bits(), q.r[1].to_bits());
            }
        }
        // Writing is deterministic and a fixed point.
        prop_assert_eq!(back.to_json_string(), text);
        // The one-line form reads back to the same scene.
        let compact = scene.to_json_compact();
        prop_assert_eq!(Scene::from_json_str(&compact).map_err(|e| TestCaseError::fail(format!("{e}\n{compact}")))?, scene);
        prop_assert!(!compact.contains('\n'));
    }
}

fn sample_scene() -> Scene {
    let point = |x: f64| ControlPoint {
        x,
        y: 10.0,
        r: [5.0, 2.5],
        color: [Color::rgb(255, 0, 0), Color::rgba(0, 0, 255, 128)],
        outer: [None, None],
    };
    Scene {
        canvas: Canvas {
            width: 700.0,
            height: 700.0,
            background: Color::WHITE,
            diffusion: DiffusionExtent::Strokes,
        },
        strokes: vec![Stroke {
            id: "a".into(),
            degree: 3,
            color_mode: ColorMode::Linear,
            outline_mode: OutlineMode::Exact,
            caps: Caps::default(),
            points: vec![point(0.0), point(10.0), point(20.0), point(30.5)],
            parent: None,
            hidden: false,
            locked: false,
        }],
        animation: None,
    }
}

#[test]
fn defaults_are_left_out_and_points_are_one_line_each() {
    let text = sample_scene().to_json_string();
    for absent in [
        "colorMode",
        "outlineMode",
        "caps",
        "outer",
        "parent",
        "diffusion",
        "length",
        "animation",
    ] {
        assert!(
            !text.contains(absent),
            "{absent} should be left out:\n{text}"
        );
    }
    assert!(
        text.contains("\"degree\": 3"),
        "degree is always written:\n{text}"
    );
    assert!(
        text.starts_with("{\n  \"format\": \"xbsc\",\n  \"version\": 2,\n"),
        "{text}"
    );
    assert!(
        text.contains(
            r##"{ "x": 30.5, "y": 10, "r": [5, 2.5], "color": ["#ff0000", "#0000ff80"] }"##
        ),
        "{text}"
    );
    assert!(text.ends_with("}\n"));
}

#[test]
fn non_default_fields_are_written() {
    let mut scene = sample_scene();
    scene.canvas.diffusion = DiffusionExtent::Canvas;
    let stroke = &mut scene.strokes[0];
    stroke.color_mode = ColorMode::Radial;
    stroke.outline_mode = OutlineMode::Offset;
    stroke.caps = Caps {
        start: Cap::Point { length: 1.0 },
        end: Cap::Point { length: 2.0 },
    };
    stroke.points[0].outer = [None, Some(Color::BLACK)];
    let text = scene.to_json_string();
    for present in [
        r#""diffusion": "canvas""#,
        r#""colorMode": "radial""#,
        r#""outlineMode": "offset""#,
        r#""caps": { "start": { "shape": "point" }, "end": { "shape": "point", "length": 2 } }"#,
        r##""outer": [null, "#000000"]"##,
    ] {
        assert!(text.contains(present), "{present} missing:\n{text}");
    }
    assert_eq!(Scene::from_json_str(&text).unwrap(), scene);
}

#[test]
fn colours_are_written_in_lower_case_hex() {
    assert_eq!(Color::rgb(0xAB, 0x0C, 0xFF).to_hex(), "#ab0cff");
    assert_eq!(Color::rgba(1, 2, 3, 4).to_hex(), "#01020304");
    assert_eq!(
        Color::from_hex("#AB0CFF"),
        Some(Color::rgb(0xab, 0x0c, 0xff))
    );
    assert_eq!(
        Color::from_hex("#ab0cffff"),
        Some(Color::rgb(0xab, 0x0c, 0xff))
    );
    for bad in [
        "",
        "#",
        "ab0cff",
        "#ab0cf",
        "#ab0cffa",
        "#ab0cffaabb",
        "#+b0cff",
        "#ab0c f",
    ] {
        assert_eq!(Color::from_hex(bad), None, "{bad:?}");
    }
}
