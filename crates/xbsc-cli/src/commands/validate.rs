//! `xbsc validate SCENE`: read and check a scene file.

use super::{files, output, CliError};
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct Args {
    /// The scene file (JSON, format version 1).
    pub scene: PathBuf,
}

/// Prints `FILE: valid: ...` on stdout, or every error as `FILE: path: message` on stderr and
/// fails.
pub fn run(args: Args) -> Result<(), CliError> {
    let scene = files::read_scene_json(&args.scene, "validate")?;
    let markings = scene.markings().count();
    let points: usize = scene.strokes.iter().map(|stroke| stroke.points.len()).sum();
    output::print_line(&format!(
        "{}: valid: {} {}, {} {}, {} {}; canvas {}x{}",
        args.scene.display(),
        scene.strokes.len(),
        plural(scene.strokes.len(), "stroke", "strokes"),
        points,
        plural(points, "control point", "control points"),
        markings,
        plural(markings, "marking", "markings"),
        scene.canvas.width,
        scene.canvas.height,
    ))
}

fn plural<'a>(count: usize, one: &'a str, many: &'a str) -> &'a str {
    if count == 1 {
        one
    } else {
        many
    }
}
