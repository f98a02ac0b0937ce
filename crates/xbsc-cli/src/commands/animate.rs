//! `xbsc animate`: the PNG frames of a squash-and-stretch cycle (paper Fig. 14), each stroke's
//! area held on every frame.

use super::deform::{deform_error, ModeArg, SolveArgs};
use super::{files, validate::read_scene, CliError};
use std::path::PathBuf;
use std::time::Instant;
use xbsc_render::{DiffusionSession, OutputSize, RenderMode, RenderOptions};

#[derive(clap::Args)]
pub struct Args {
    /// The scene file.
    pub scene: PathBuf,
    /// The directory to write the frames into (created if missing), as frame-0000.png,
    /// frame-0001.png, ...
    #[arg(short, long, value_name = "DIR/")]
    pub output: PathBuf,
    /// The deepest squash of the cycle, 0 < F <= 1; the cycle stretches to 1/F.
    #[arg(long, value_name = "F", allow_hyphen_values = true)]
    pub squash_to: f64,
    /// Frames in one cycle (the cycle loops: the frame after the last is the first).
    #[arg(long, value_name = "N", default_value_t = 24)]
    pub frames: usize,
    /// outline, flat or diffuse.
    #[arg(long, default_value = "flat")]
    pub mode: String,
    /// What the squash does to the shape before the area is restored (`xbsc deform --mode`).
    #[arg(long = "squash-mode", value_enum, default_value_t = ModeArg::Classic)]
    pub squash_mode: ModeArg,
    /// The frame width in pixels (default: the canvas width); the height keeps the aspect.
    #[arg(long)]
    pub width: Option<u32>,
    #[command(flatten)]
    pub solve: SolveArgs,
    /// Print one JSON line per frame: frame, factor, the largest relative area error, ms.
    #[arg(long)]
    pub stats: bool,
}

/// The most frames one cycle may have.
const MAX_FRAMES: usize = 10_000;

/// The squash factor of frame `k` of `n`: `F^sin(2π k / n)`, a smooth loop 1 → F → 1 → 1/F → 1
/// (squash, back, stretch by the reciprocal, back), symmetric in log scale so that the stretch
/// undoes the squash.
pub fn cycle_factor(squash_to: f64, k: usize, n: usize) -> f64 {
    let phase = std::f64::consts::TAU * k as f64 / n as f64;
    squash_to.powf(phase.sin())
}

pub fn run(args: Args) -> Result<(), CliError> {
    if !(args.squash_to.is_finite() && args.squash_to > 0.0 && args.squash_to <= 1.0) {
        return Err(CliError::new(format!(
            "--squash-to takes a factor with 0 < F <= 1, got {}",
            args.squash_to
        )));
    }
    if !(2..=MAX_FRAMES).contains(&args.frames) {
        return Err(CliError::new(format!(
            "--frames takes 2 to {MAX_FRAMES}, got {}",
            args.frames
        )));
    }
    let mode: RenderMode = args
        .mode
        .parse()
        .map_err(|e: xbsc_render::RenderError| CliError::new(e.to_string()))?;
    let size = match args.width {
        Some(width) => OutputSize::Width(width),
        None => OutputSize::Scale(1.0),
    };
    let render_options = RenderOptions::DEFAULT.with_size(size);
    render_options
        .check()
        .map_err(|e| CliError::new(format!("xbsc animate: {e}")))?;
    let scene = read_scene(&args.scene)?;
    let (plan, squash, options) = args
        .solve
        .prepare(&scene, args.squash_to, args.squash_mode)?;
    std::fs::create_dir_all(&args.output)
        .map_err(|e| CliError::new(format!("cannot create {}: {e}", args.output.display())))?;
    // The diffuse mode warm-starts each frame's solve from the previous frame's picture.
    let mut session = DiffusionSession::new();
    for k in 0..args.frames {
        let start = Instant::now();
        let factor = cycle_factor(args.squash_to, k, args.frames);
        let frame = plan
            .apply(&squash_with(&squash, factor), &options)
            .map_err(deform_error)?;
        let render_fail =
            |e: xbsc_render::RenderError| CliError::new(format!("xbsc animate: frame {k}: {e}"));
        let image = match mode {
            RenderMode::Diffuse => {
                session
                    .render(&frame.scene, &render_options)
                    .map_err(render_fail)?
                    .0
            }
            _ => xbsc_render::render_rgba(&frame.scene, mode, &render_options)
                .map_err(render_fail)?,
        };
        let path = args.output.join(format!("frame-{k:04}.png"));
        files::write_atomically(&path, &image.encode_png().map_err(render_fail)?)?;
        if args.stats {
            let worst = frame
                .reports
                .iter()
                .map(|report| report.relative_error)
                .fold(0.0, f64::max);
            let line = serde_json::json!({
                "frame": k,
                "factor": factor,
                "relative_error": worst,
                "ms": start.elapsed().as_secs_f64() * 1e3,
            });
            println!("{line}");
        }
    }
    if !args.stats {
        println!(
            "{}: {} frames, squash to {} and stretch to {}",
            args.output.display(),
            args.frames,
            args.squash_to,
            1.0 / args.squash_to
        );
    }
    Ok(())
}

fn squash_with(squash: &xbsc::deform::Squash, factor: f64) -> xbsc::deform::Squash {
    xbsc::deform::Squash { factor, ..*squash }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_cycle_squashes_then_stretches_by_the_reciprocal_and_loops() {
        let n = 8;
        let factors: Vec<f64> = (0..n).map(|k| cycle_factor(0.5, k, n)).collect();
        assert_eq!(factors[0], 1.0);
        assert!((factors[2] - 0.5).abs() < 1e-12);
        assert!((factors[4] - 1.0).abs() < 1e-12);
        assert!((factors[6] - 2.0).abs() < 1e-12);
        assert!(factors[1] < 1.0 && factors[3] < 1.0 && factors[5] > 1.0 && factors[7] > 1.0);
        assert!((cycle_factor(0.5, n, n) - 1.0).abs() < 1e-12);
    }
}
