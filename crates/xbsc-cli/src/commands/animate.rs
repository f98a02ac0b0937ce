//! `xbsc animate`: the PNG frames of a squash-and-stretch cycle (paper Fig. 14), each stroke's
//! area held on every frame.

use super::deform::{deform_error, ModeArg, SolveArgs};
use super::memory::MemoryArgs;
use super::render::check_memory;
use super::{files, output, CliError};
use std::fs;
use std::path::{Path, PathBuf};
use std::time::Instant;
use xbsc_render::{DiffusionSession, OutputSize, RenderMode, RenderOptions, Viewport};

#[derive(clap::Args)]
pub struct Args {
    /// The scene file.
    pub scene: PathBuf,
    /// The folder to write the frames into, as frame-0000.png, frame-0001.png, ... (created
    /// if missing; its parent folder must exist). The frames appear only when all were
    /// rendered; in an existing folder they replace the frames of an earlier run, and that
    /// run's frames beyond this run's last are removed.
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
    #[command(flatten)]
    pub memory: MemoryArgs,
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
    animate(args).map_err(|e| e.prefixed("xbsc animate: "))
}

fn animate(args: Args) -> Result<(), CliError> {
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
        .map_err(|e| CliError::new(e.to_string()))?;
    let folder = FrameFolder::check(&args.output, &args.scene)?;
    let scene = files::read_scene_json(&args.scene, "animate")?;
    // A frame of a stretched scene has the canvas's size; the warm start keeps one solve's
    // buffers, which the estimate of one diffuse render includes.
    let viewport = Viewport::new(scene.canvas.width, scene.canvas.height, render_options.size)
        .map_err(|e| CliError::new(format!("{}: {e}", args.scene.display())))?;
    check_memory(&args.memory, &viewport, mode)?;
    let (plan, squash, options) =
        args.solve
            .prepare(&scene, args.squash_to, args.squash_mode, "animate")?;
    args.solve.check_memory(&args.memory, &plan)?;
    let deform = |factor: f64| {
        plan.apply(&squash_with(&squash, factor), &options)
            .map_err(|e| deform_error("animate", e))
    };
    // The deepest squash and the furthest stretch are where a deformation fails, if anywhere:
    // try them before the first frame is rendered.
    let factors: Vec<f64> = (0..args.frames)
        .map(|k| cycle_factor(args.squash_to, k, args.frames))
        .collect();
    for extreme in [
        factors.iter().copied().fold(f64::INFINITY, f64::min),
        factors.iter().copied().fold(0.0, f64::max),
    ] {
        deform(extreme)?;
    }
    let staging = folder.stage()?;
    // The diffuse mode warm-starts each frame's solve from the previous frame's picture.
    let mut session = DiffusionSession::new();
    for (k, &factor) in factors.iter().enumerate() {
        let start = Instant::now();
        let frame = deform(factor)?;
        let render_fail = |e: xbsc_render::RenderError| CliError::new(format!("frame {k}: {e}"));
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
        let png = image.encode_png().map_err(render_fail)?;
        let path = staging.path().join(frame_name(k));
        fs::write(&path, png).map_err(|e| {
            CliError::new(format!(
                "cannot write frame {k} into the temporary folder {}: {e}",
                staging.path().display()
            ))
        })?;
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
            output::print_line(&line.to_string())?;
        }
    }
    let removed = folder.commit(staging, args.frames)?;
    if !args.stats {
        let removed = if removed > 0 {
            format!(" ({removed} frames of an earlier, longer run removed)")
        } else {
            String::new()
        };
        output::print_line(&format!(
            "{}: {} frames, squash to {} and stretch to {}{removed}",
            args.output.display(),
            args.frames,
            args.squash_to,
            1.0 / args.squash_to
        ))?;
    }
    Ok(())
}

/// The file name of frame `k`.
fn frame_name(k: usize) -> String {
    format!("frame-{k:04}.png")
}

/// Whether `name` is a frame's file name (`frame-` four or more digits `.png`), and which.
fn frame_number(name: &str) -> Option<usize> {
    let digits = name.strip_prefix("frame-")?.strip_suffix(".png")?;
    if digits.len() >= 4 && digits.bytes().all(|b| b.is_ascii_digit()) {
        digits.parse().ok()
    } else {
        None
    }
}

/// The folder the frames go to, checked before any work. The frames are rendered into a
/// temporary folder beside it, and moved into place only when all were written.
struct FrameFolder {
    /// The folder, with a link at its end resolved.
    target: PathBuf,
    exists: bool,
}

impl FrameFolder {
    fn check(given: &Path, input: &Path) -> Result<FrameFolder, CliError> {
        let target = fs::canonicalize(given).unwrap_or_else(|_| given.to_path_buf());
        match fs::metadata(&target) {
            Ok(metadata) if metadata.is_dir() => Ok(FrameFolder {
                target,
                exists: true,
            }),
            Ok(_) => {
                let what = if fs::canonicalize(input).is_ok_and(|i| i == target) {
                    "is the input file"
                } else {
                    "is not a folder"
                };
                Err(CliError::new(format!(
                    "-o {} {what}; -o takes the folder the frames go into",
                    given.display()
                )))
            }
            Err(_) => {
                let parent = match target.parent() {
                    Some(parent) if !parent.as_os_str().is_empty() => parent.to_path_buf(),
                    _ => PathBuf::from("."),
                };
                if fs::metadata(&parent).is_ok_and(|m| m.is_dir()) {
                    Ok(FrameFolder {
                        target,
                        exists: false,
                    })
                } else {
                    Err(CliError::new(format!(
                        "-o {}: the folder {} does not exist",
                        given.display(),
                        parent.display()
                    )))
                }
            }
        }
    }

    /// A new, empty temporary folder beside the target (so that moving out of it is a rename),
    /// removed with whatever is in it if the run fails.
    fn stage(&self) -> Result<tempfile::TempDir, CliError> {
        let beside = match self.target.parent() {
            Some(parent) if !parent.as_os_str().is_empty() => parent,
            _ => Path::new("."),
        };
        tempfile::Builder::new()
            .prefix(".xbsc-frames-")
            .tempdir_in(beside)
            .map_err(|e| {
                CliError::new(format!(
                    "cannot create a temporary folder in {}: {e}",
                    beside.display()
                ))
            })
    }

    /// Puts the frames in place: a new folder is the temporary one renamed; in an existing
    /// folder each frame replaces its namesake, and frames numbered `frames` and above (left
    /// by an earlier, longer run, which would otherwise play on after this one) are removed.
    /// Returns how many were removed.
    fn commit(&self, staging: tempfile::TempDir, frames: usize) -> Result<usize, CliError> {
        let fail = |what: String, e: std::io::Error| CliError::new(format!("{what}: {e}"));
        if !self.exists {
            let path = staging.keep();
            return fs::rename(&path, &self.target).map(|()| 0).map_err(|e| {
                let _ = fs::remove_dir_all(&path);
                fail(
                    format!("cannot move the frames to {}", self.target.display()),
                    e,
                )
            });
        }
        for k in 0..frames {
            let name = frame_name(k);
            fs::rename(staging.path().join(&name), self.target.join(&name)).map_err(|e| {
                fail(
                    format!("cannot move {name} into {}", self.target.display()),
                    e,
                )
            })?;
        }
        let mut removed = 0;
        let entries = fs::read_dir(&self.target)
            .map_err(|e| fail(format!("cannot list {}", self.target.display()), e))?;
        for entry in entries.flatten() {
            let name = entry.file_name();
            let stale = name
                .to_str()
                .and_then(frame_number)
                .is_some_and(|number| number >= frames);
            if stale && entry.file_type().is_ok_and(|t| t.is_file()) {
                fs::remove_file(entry.path()).map_err(|e| {
                    fail(
                        format!("cannot remove the old frame {}", entry.path().display()),
                        e,
                    )
                })?;
                removed += 1;
            }
        }
        Ok(removed)
    }
}

fn squash_with(squash: &xbsc::deform::Squash, factor: f64) -> xbsc::deform::Squash {
    xbsc::deform::Squash { factor, ..*squash }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frame_names_read_back() {
        assert_eq!(frame_number(&frame_name(7)), Some(7));
        assert_eq!(frame_number(&frame_name(12345)), Some(12345));
        assert_eq!(frame_number("frame-12.png"), None);
        assert_eq!(frame_number("frame-0001.png.bak"), None);
        assert_eq!(frame_number("cover.png"), None);
    }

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
