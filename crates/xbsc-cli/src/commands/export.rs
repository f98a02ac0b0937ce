//! `xbsc export SCENE -o OUT.svg`: filled stroke outlines with their flat colours, the diffused
//! image clipped to the strokes, and the scene itself in the metadata.

use super::memory::MemoryArgs;
use super::output::Outputs;
use super::render::{admit_domain, check_memory, output_size, painted_crossings, read_scene};
use super::CliError;
use std::path::PathBuf;
use xbsc_render::{RenderMode, RenderOptions, Viewport};

#[derive(clap::Args)]
pub struct Args {
    /// The scene: a `.json` scene file or an `.svg` written by `xbsc export`.
    pub scene: PathBuf,
    /// The SVG to write (`-` for stdout).
    #[arg(short, long)]
    pub output: PathBuf,
    /// Pixels of the embedded diffused image per canvas pixel.
    #[arg(long, conflicts_with = "width")]
    pub scale: Option<f64>,
    /// The width in pixels of the embedded diffused image; the height keeps the aspect ratio.
    #[arg(long)]
    pub width: Option<u32>,
    #[command(flatten)]
    pub memory: MemoryArgs,
}

/// What `export` reads.
const READS: &str = "scene files (JSON) and SVGs written by xbsc export";

pub fn run(args: Args) -> Result<(), CliError> {
    export_file(args).map_err(|e| e.prefixed("xbsc export: "))
}

fn export_file(args: Args) -> Result<(), CliError> {
    let outputs = Outputs::check(&[&args.scene], &[("-o", &args.output)])?;
    let options = RenderOptions::DEFAULT.with_size(output_size(args.scale, args.width));
    let scene = read_scene(&args.scene, "export", READS)?;
    let fail =
        |e: xbsc_render::RenderError| CliError::new(format!("{}: {e}", args.scene.display()));
    let viewport =
        Viewport::new(scene.canvas.width, scene.canvas.height, options.size).map_err(fail)?;
    let union = painted_crossings(&scene, RenderMode::Diffuse);
    check_memory(&args.memory, &viewport, RenderMode::Diffuse, union.as_ref())?;
    // The diffused image as `render` makes it, its grown domain admitted the same way.
    let (diffused, _) = xbsc_render::render_once_within(
        &scene,
        &options,
        admit_domain(&args.memory, &viewport, union.as_ref()),
    )
    .map_err(fail)?;
    let svg = xbsc_render::export_svg_with_image(&scene, &options, &diffused).map_err(fail)?;
    outputs.write_all(&[Some(svg.as_bytes())])
}
