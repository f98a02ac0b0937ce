//! Diffusion-curve XML files: the three sample scenes (in `tests/data/orzan`), read, rasterised
//! and diffused at 700 pixels across, against a direct solve of the same system.

use std::path::PathBuf;
use xbsc_diffuse::{solve, solve_direct, Resolver, SolveOptions};
use xbsc_render::orzan::{self, DiffusionCurves};

const SCENES: [(&str, usize); 3] = [("lady_bug", 71), ("zephyr", 87), ("poivron", 38)];

fn scene(name: &str) -> DiffusionCurves {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/orzan")
        .join(format!("{name}.xml"));
    let xml = std::fs::read_to_string(&path)
        .unwrap_or_else(|error| panic!("{}: {error}", path.display()));
    orzan::parse(&xml).unwrap_or_else(|error| panic!("{name}: {error}"))
}

#[test]
fn the_sample_scenes_parse_with_their_curve_counts() {
    for (name, curves) in SCENES {
        let scene = scene(name);
        assert_eq!(scene.curves.len(), curves, "{name}");
        assert_eq!(
            (scene.image_width, scene.image_height),
            (512.0, 512.0),
            "{name}"
        );
        for curve in &scene.curves {
            assert_eq!(curve.control_points.len() % 3, 1);
            for stops in [&curve.left, &curve.right] {
                assert!(stops.windows(2).all(|w| w[0].position <= w[1].position));
                assert!(stops.iter().all(|s| (0.0..=1.0).contains(&s.position)));
            }
        }
    }
}

/// Multigrid within 0.5/255 of the direct solve at every pixel and channel, at 700 x 700; the
/// renders are written next to the test binaries for looking at.
#[test]
fn the_sample_scenes_at_700_match_a_direct_solve() {
    for (name, _) in SCENES {
        let constraints = scene(name).constraints(700).unwrap();
        assert_eq!((constraints.width(), constraints.height()), (700, 700));
        let solution = solve(&constraints, &SolveOptions::DEFAULT, None).unwrap();
        assert!(solution.stats.converged, "{name}: {:?}", solution.stats);
        let worst = worst_difference(&solution.values, &constraints);
        assert!(
            worst < 0.5 / 255.0,
            "{name}: {worst} ({:?})",
            solution.stats
        );
        eprintln!(
            "{name}: worst {worst:.2e} after {} iterations",
            solution.stats.iterations
        );

        let pixels: Vec<u8> = solution
            .values
            .chunks(3)
            .flat_map(|rgb| {
                [rgb[0], rgb[1], rgb[2], 1.0].map(|v| (v.clamp(0.0, 1.0) * 255.0).round() as u8)
            })
            .collect();
        let image = xbsc_render::Image::from_rgba(700, 700, pixels).unwrap();
        let out = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(format!("orzan-{name}-700.png"));
        std::fs::write(&out, image.encode_png().unwrap()).unwrap();
    }
}

/// The largest difference of `values` from the direct solve of `constraints`.
fn worst_difference(values: &[f32], constraints: &xbsc_diffuse::Constraints) -> f32 {
    worst_against(values, &solve_direct(constraints).unwrap().values)
}

fn worst_against(values: &[f32], reference: &[f32]) -> f32 {
    values
        .iter()
        .zip(reference)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0f32, f32::max)
}

/// What the editor does while a user drags: a short stroke drawn, then a solve from the
/// previous solution, both warm-started over the whole grid and by `Resolver::resolve` (the
/// touched regions only). Both stay within 0.5/255 of the direct solve.
#[test]
fn a_solve_after_an_edit_matches_a_direct_solve() {
    for (name, _) in SCENES {
        let constraints = scene(name).constraints(700).unwrap();
        let mut solver = Resolver::new(700, 700, 3).unwrap();
        let previous = solver
            .resolve(&constraints, &SolveOptions::DEFAULT)
            .unwrap();
        let mut edited = constraints.clone();
        let stroke: Vec<(f64, f64)> = (0..20)
            .map(|k| {
                (
                    420.0 + 3.0 * k as f64,
                    300.0 + (k as f64 * 0.4).sin() * 12.0,
                )
            })
            .collect();
        edited.draw_polyline(
            &stroke,
            &[Some([0.9, 0.1, 0.1, 1.0]); 20],
            &[Some([0.1, 0.1, 0.9, 1.0]); 20],
            false,
        );
        let direct = solve_direct(&edited).unwrap();
        let warm = solve(&edited, &SolveOptions::DEFAULT, Some(&previous.values)).unwrap();
        let resolved = solver.resolve(&edited, &SolveOptions::DEFAULT).unwrap();
        for (how, solution) in [("warm-started", &warm), ("resolved", &resolved)] {
            assert!(
                solution.stats.converged,
                "{name}, {how}: {:?}",
                solution.stats
            );
            let worst = worst_against(&solution.values, &direct.values);
            eprintln!(
                "{name}, {how} after an edit: worst {worst:.2e} after {} iterations",
                solution.stats.iterations
            );
            assert!(
                worst < 0.5 / 255.0,
                "{name}, {how}: {worst} ({:?})",
                solution.stats
            );
        }
    }
}

/// The benchmarks of `xbsc-diffuse` solve the ladybug's constraint images at 700 and 2048,
/// kept as PNGs there (that crate does not read XML): they must be what the reader and the
/// rasteriser make now.
#[test]
fn the_benchmark_constraint_images_are_current() {
    for (name, width) in [("lady_bug", 700), ("lady_bug", 2048), ("zephyr", 700)] {
        let constraints = scene(name).constraints(width).unwrap();
        let image = xbsc_render::Image::from_rgba(width, width, constraints.to_rgba8()).unwrap();
        let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
            .join("../xbsc-diffuse/benches/data")
            .join(format!("{name}-{width}.png"));
        let fresh = PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
            .join(format!("{name}-{width}-constraints.png"));
        std::fs::write(&fresh, image.encode_png().unwrap()).unwrap();
        let stored =
            std::fs::read(&path).unwrap_or_else(|error| panic!("{}: {error}", path.display()));
        let stored = xbsc_render::Image::decode_png(&stored).unwrap();
        assert!(
            stored.pixels() == image.pixels(),
            "{} is stale: replace it with {}",
            path.display(),
            fresh.display()
        );
    }
}

#[test]
fn the_ladybug_is_red_not_blue() {
    // Read with B as red, the ladybug's shell is red: far more strongly red pixels than blue.
    let (image, _) = scene("lady_bug")
        .render(256, &SolveOptions::DEFAULT)
        .unwrap();
    let (mut red, mut blue) = (0, 0);
    for p in image.pixels().chunks(4) {
        let (r, g, b) = (i32::from(p[0]), i32::from(p[1]), i32::from(p[2]));
        if r > 140 && r > 2 * g && r > 2 * b {
            red += 1;
        }
        if b > 140 && b > 2 * g && b > 2 * r {
            blue += 1;
        }
    }
    assert!(
        red > 20 * (blue + 1) && red > 2000,
        "red {red}, blue {blue}"
    );
}

const ONE_CURVE: &str = r#"<!DOCTYPE CurveSetXML>
<curve_set image_width="100" image_height="50" nb_curves="1" >
 <curve nb_control_points="4" nb_left_colors="2" nb_right_colors="1" nb_blur_points="1" >
  <control_points_set>
   <control_point x="10" y="0" />
   <control_point x="10" y="30" />
   <control_point x="10" y="60" />
   <control_point x="10" y="90" />
  </control_points_set>
  <left_colors_set>
   <left_color G="0" R="0" globalID="0" B="255" />
   <left_color G="255" R="0" globalID="50" B="255" />
  </left_colors_set>
  <right_colors_set>
   <right_color G="0" R="255" globalID="7" B="0" />
  </right_colors_set>
  <blur_points_set>
   <best_scale value="0" globalID="0" />
  </blur_points_set>
 </curve>
</curve_set>
"#;

#[test]
fn x_is_the_row_y_the_column_b_is_red_and_r_is_blue() {
    let scene = orzan::parse(ONE_CURVE).unwrap();
    let curve = &scene.curves[0];
    assert_eq!(curve.control_points[0], (0.0, 10.0));
    assert_eq!(curve.control_points[3], (90.0, 10.0));
    assert_eq!(curve.left[0].rgb, [1.0, 0.0, 0.0]);
    assert_eq!(curve.left[1].rgb, [1.0, 1.0, 0.0]);
    assert_eq!(curve.right[0].rgb, [0.0, 0.0, 1.0]);
    assert_eq!(
        (curve.left[1].position, curve.right[0].position),
        (1.0, 1.0)
    );
    assert_eq!(curve.line, 3);
    // Half way along the left side is the mean of its two colours.
    assert_eq!(orzan::colour_at(&curve.left, 0.5), Some([1.0, 0.5, 0.0]));
    // The curve runs east along row 10 (at scale 1): left is above on screen.
    let constraints = scene.constraints(100).unwrap();
    assert_eq!((constraints.width(), constraints.height()), (100, 50));
    let above = constraints.fixed_value(45, 9).unwrap();
    let below = constraints.fixed_value(45, 10).unwrap();
    assert!(
        above[0] == 1.0 && (above[1] - 0.5).abs() < 0.02 && above[2] == 0.0,
        "{above:?}"
    );
    assert_eq!(below, [0.0, 0.0, 1.0]);
    assert!(
        !constraints.is_fixed(95, 9),
        "nothing beyond the curve's end"
    );
}

#[test]
fn malformed_files_are_errors_naming_the_line() {
    let cases: [(&str, String, u32, &str); 7] = [
        (
            "broken XML",
            ONE_CURVE.replace("</curve_set>", ""),
            0,
            "not well-formed",
        ),
        (
            "wrong root",
            ONE_CURVE.replace("curve_set", "curves"),
            2,
            "expected <curve_set>",
        ),
        (
            "missing attribute",
            ONE_CURVE.replace(
                r#"<control_point x="10" y="30" />"#,
                r#"<control_point x="10" />"#,
            ),
            6,
            "no attribute y",
        ),
        (
            "not a number",
            ONE_CURVE.replace(r#"B="255" />"#, r#"B="red" />"#),
            11,
            "not a number",
        ),
        (
            "control point count",
            ONE_CURVE.replace(
                r#"   <control_point x="10" y="90" />
"#,
                "",
            ),
            3,
            "nb_control_points",
        ),
        (
            "not 3k+1",
            ONE_CURVE
                .replace(r#"nb_control_points="4""#, r#"nb_control_points="3""#)
                .replace(
                    r#"   <control_point x="10" y="90" />
"#,
                    "",
                ),
            4,
            "3k + 1",
        ),
        (
            "colour count",
            ONE_CURVE.replace(r#"nb_right_colors="1""#, r#"nb_right_colors="2""#),
            3,
            "nb_right_colors",
        ),
    ];
    for (what, xml, line, words) in cases {
        let error = orzan::parse(&xml).unwrap_err();
        if line > 0 {
            assert_eq!(error.line, Some(line), "{what}: {error}");
        } else {
            assert!(error.line.is_some(), "{what}: {error}");
        }
        assert!(error.to_string().contains(words), "{what}: {error}");
    }
    assert!(orzan::parse(
        &ONE_CURVE
            .replace("<left_colors_set>", "<left_colours_set>")
            .replace("</left_colors_set>", "</left_colours_set>")
    )
    .unwrap_err()
    .to_string()
    .contains("no <left_colors_set>"));
    assert!(
        orzan::parse(&ONE_CURVE.replace(r#"B="255" />"#, r#"B="300" />"#))
            .unwrap_err()
            .to_string()
            .contains("outside 0..255")
    );
    assert!(orzan::parse("").is_err());
    // An attribute's text is quoted cut, however long it is.
    let huge = "x".repeat(1 << 20);
    let message = orzan::parse(&ONE_CURVE.replace(r#"B="255" />"#, &format!(r#"B="{huge}" />"#)))
        .unwrap_err()
        .to_string();
    assert!(
        message.len() < 500 && message.contains("xxxx…\" is not a number"),
        "{} bytes: {}",
        message.len(),
        &message[..message.len().min(300)]
    );
}
