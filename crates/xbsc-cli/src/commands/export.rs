//! `xbsc export SCENE -o OUT.svg`: filled stroke outlines with their flat colours, the diffused
//! image clipped to the strokes, and the scene itself in the metadata.

use super::files::write_atomically;
use super::render::{output_size, read_scene};
use super::CliError;
use std::path::PathBuf;
use xbsc_render::RenderOptions;

#[derive(clap::Args)]
pub struct Args {
    /// The scene: a `.json` scene file or an `.svg` written by `xbsc export`.
    pub scene: PathBuf,
    /// The SVG to write.
    #[arg(short, long)]
    pub output: PathBuf,
    /// Pixels of the embedded diffused image per canvas pixel.
    #[arg(long, conflicts_with = "width")]
    pub scale: Option<f64>,
    /// The width in pixels of the embedded diffused image; the height keeps the aspect ratio.
    #[arg(long)]
    pub width: Option<u32>,
}

pub fn run(args: Args) -> Result<(), CliError> {
    export_file(args).map_err(|e| CliError::new(format!("xbsc export: {e}")))
}

fn export_file(args: Args) -> Result<(), CliError> {
    let options = RenderOptions::DEFAULT.with_size(output_size(args.scale, args.width));
    let scene = read_scene(&args.scene)?;
    let svg = xbsc_render::export_svg(&scene, &options)
        .map_err(|e| CliError::new(format!("{}: {e}", args.scene.display())))?;
    write_atomically(&args.output, svg.as_bytes())
}
