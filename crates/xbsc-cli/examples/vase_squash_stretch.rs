//! Renders the picture of the paper's Fig. 14 from a scene: its strokes stretched, as they are,
//! and squashed, side by side, each stroke's area kept, markings following.
//!
//! `cargo run -p xbsc-cli --example vase_squash_stretch -- examples/vase.json docs/images/vase-squash-stretch.png`
//!
//! The pivot is the middle of the bottom of the control points' bounding box, so that every
//! vase stands on the same ground line.

use std::process::ExitCode;
use xbsc::deform::{
    DeformOptions, DeformPlan, Point, SceneConstraints, Selection, Squash, SquashMode,
};
use xbsc::Scene;
use xbsc_render::{OutputSize, RenderMode, RenderOptions};

/// Left to right, as in Fig. 14: stretched, the original in the middle, squashed.
const FACTORS: [f64; 5] = [1.5, 1.25, 1.0, 0.8, 0.6];

fn main() -> ExitCode {
    let arguments: Vec<String> = std::env::args().skip(1).collect();
    let [input, output] = arguments.as_slice() else {
        eprintln!("usage: vase_squash_stretch SCENE.json OUT.png");
        return ExitCode::FAILURE;
    };
    match run(input, output) {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("{message}");
            ExitCode::FAILURE
        }
    }
}

fn run(input: &str, output: &str) -> Result<(), String> {
    let text = std::fs::read_to_string(input).map_err(|e| format!("{input}: {e}"))?;
    let scene = Scene::from_json_str(&text).map_err(|e| format!("{input}: {e}"))?;
    let plan = DeformPlan::new(&scene, &Selection::All, &SceneConstraints::default())
        .map_err(|e| e.to_string())?;
    let points = || scene.strokes.iter().flat_map(|stroke| stroke.points.iter());
    let bottom = points().map(|p| p.y).fold(f64::NEG_INFINITY, f64::max);
    let pivot = Point::new(plan.default_pivot().x, bottom);
    let lift =
        (FACTORS[0] - 1.0) * (bottom - points().map(|p| p.y).fold(f64::INFINITY, f64::min)) * 0.8;
    let mut sheet = scene.clone();
    sheet.strokes.clear();
    sheet.canvas.height = scene.canvas.height + lift;
    // Each deformed scene gets a slot as wide as its strokes reach (control point ± radius).
    let margin = 0.04 * scene.canvas.width;
    let mut left = 0.0;
    for &factor in &FACTORS {
        let deformed = plan
            .apply(
                // The paper's figure: the skeleton-only squash.
                &Squash::new(factor)
                    .with_pivot(pivot)
                    .with_mode(SquashMode::Skeleton),
                &DeformOptions::default(),
            )
            .map_err(|e| e.to_string())?;
        for report in &deformed.reports {
            eprintln!(
                "factor {factor}: {} area {:.1} -> {:.1} px², relative error {:.1e}",
                report.stroke, report.area_before, report.area_after, report.relative_error
            );
        }
        let reach = deformed
            .scene
            .strokes
            .iter()
            .flat_map(|stroke| stroke.points.iter())
            .map(|p| (p.x - pivot.x).abs() + p.r[0].max(p.r[1]))
            .fold(0.0, f64::max);
        let dx = left + margin + reach - pivot.x;
        for mut stroke in deformed.scene.strokes {
            stroke.id = format!("{}-{factor}", stroke.id);
            stroke.parent = stroke.parent.map(|parent| format!("{parent}-{factor}"));
            for point in &mut stroke.points {
                point.x += dx;
                point.y += lift;
            }
            sheet.strokes.push(stroke);
        }
        left += 2.0 * (margin + reach);
    }
    sheet.canvas.width = left;
    let options = RenderOptions::DEFAULT.with_size(OutputSize::Width(1600));
    let image =
        xbsc_render::render_rgba(&sheet, RenderMode::Flat, &options).map_err(|e| e.to_string())?;
    let png = image.encode_png().map_err(|e| e.to_string())?;
    std::fs::write(output, png).map_err(|e| format!("{output}: {e}"))
}
