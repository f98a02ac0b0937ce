//! `xbsc validate SCENE`: read and check a scene file.

use super::{files, output, CliError};
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct Args {
    /// The scene file (JSON, format version 1 or 2).
    pub scene: PathBuf,
}

/// Prints `FILE: valid: ...` on stdout, or every error as `FILE: path: message` on stderr and
/// fails.
pub fn run(args: Args) -> Result<(), CliError> {
    let scene = files::read_scene_json(&args.scene, "validate")?;
    let markings = scene.markings().count();
    let points: usize = scene.strokes.iter().map(|stroke| stroke.points.len()).sum();
    let animation = match &scene.animation {
        Some(animation) => {
            let frames = xbsc::animation::Timeline::of(animation).count;
            let tracks = animation.tracks.len();
            format!(
                "; animated: {} s, {frames} {} at {} fps{}, {tracks} {}",
                animation.duration,
                plural(frames, "frame", "frames"),
                animation.fps,
                if animation.looping { ", looping" } else { "" },
                plural(tracks, "track", "tracks"),
            )
        }
        None => String::new(),
    };
    output::print_line(&format!(
        "{}: valid: {} {}, {} {}, {} {}; canvas {}x{}{animation}",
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
