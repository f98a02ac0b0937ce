//! `xbsc validate SCENE`: read and check a scene file.

use super::{files, CliError};
use std::path::{Path, PathBuf};
use xbsc::Scene;

#[derive(clap::Args)]
pub struct Args {
    /// The scene file (JSON, format version 1).
    pub scene: PathBuf,
}

/// Prints `FILE: valid: ...` on stdout, or every error as `FILE: path: message` on stderr and
/// fails.
pub fn run(args: Args) -> Result<(), CliError> {
    let scene = read_scene(&args.scene)?;
    let markings = scene.markings().count();
    let points: usize = scene.strokes.iter().map(|stroke| stroke.points.len()).sum();
    println!(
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
    );
    Ok(())
}

fn plural<'a>(count: usize, one: &'a str, many: &'a str) -> &'a str {
    if count == 1 {
        one
    } else {
        many
    }
}

/// Reads and validates a scene file, for every subcommand that takes one. The error names the
/// file, and lists every problem in it one a line, each as `FILE: path: message`.
pub fn read_scene(path: &Path) -> Result<Scene, CliError> {
    let text = files::read_text(path)?;
    Scene::from_json_str(&text)
        .map_err(|errors| CliError::new(errors.in_file(&path.display().to_string())))
}
