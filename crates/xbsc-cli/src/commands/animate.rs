//! `xbsc animate`: the frames of a scene's keyframed animation (`docs/FORMAT.md`,
//! "Animation") as PNG files in a folder, an APNG, a GIF or an SVG animation; or, for a scene
//! without one, a squash-and-stretch cycle built on the fly from `--squash-to` (paper Fig. 14).
//!
//! Everything is checked before the first frame is written: the options, the output, the
//! memory, the size of the whole sequence, and every frame's scene (each is computed first,
//! cheap beside rendering). The outputs appear only when all frames were written.

use super::deform::{check_deform_memory, ModeArg, SolveArgs};
use super::memory::MemoryArgs;
use super::output::{self, Outputs};
use super::render::{admit_domain, check_memory, painted_crossings};
use super::{files, CliError};
use std::fs;
use std::path::{Path, PathBuf};
use std::time::Instant;
use xbsc::animation::{
    scene_at, Animation, DeformTrack, Frame, Key, PointFix, RadiusLock, Timeline, Track,
};
use xbsc::deform::ExactOptions;
use xbsc::Scene;
use xbsc_render::sequence::{
    SequenceEncoder, SequenceFormat, SequenceTiming, MAX_GIF_FPS, MAX_SEQUENCE_PIXELS,
};
use xbsc_render::{DiffusionSession, OutputSize, RenderMode, RenderOptions, Viewport};

#[derive(clap::Args)]
pub struct Args {
    /// The scene file, with an animation (or see --squash-to).
    pub scene: PathBuf,
    /// Where the frames go; the form of OUT picks the output. A folder (an existing one, a
    /// name ending in /, or a name without an extension): frame-0000.png, frame-0001.png, ...,
    /// created if missing (its parent must exist), appearing only when all were rendered; in
    /// an existing folder they replace the frames of an earlier run, and that run's frames
    /// beyond this run's last are removed. NAME.png or NAME.apng: an animated PNG. NAME.gif:
    /// a GIF, each frame with its own 256-colour palette. NAME.svg: the filled outlines as an
    /// SVG animation (SMIL, one step a frame) that browsers play.
    #[arg(short, long, value_name = "DIR/|OUT.png|OUT.apng|OUT.gif|OUT.svg")]
    pub output: PathBuf,
    /// outline, flat or diffuse [default: flat]; not for .svg, which has its own look.
    #[arg(long)]
    pub mode: Option<String>,
    /// The frame width in pixels (default: the canvas width); the height keeps the aspect.
    #[arg(long)]
    pub width: Option<u32>,
    /// The first frame's time, seconds [default: 0].
    #[arg(long, value_name = "T", allow_hyphen_values = true)]
    pub from: Option<f64>,
    /// The last frame's time, seconds [default: the duration; a looping animation leaves its
    /// end out, the frame there being the first again].
    #[arg(long, value_name = "T", allow_hyphen_values = true)]
    pub to: Option<f64>,
    /// Frames per second [default: the animation's].
    #[arg(long, value_name = "F", allow_hyphen_values = true)]
    pub fps: Option<f64>,
    /// Print one JSON line per frame: frame, time, ms, relative_error (the largest relative
    /// area error of its deformed strokes) and factors (each deformation track's).
    #[arg(long)]
    pub stats: bool,
    /// With a folder: also write each frame's scene, frame-0000.json, ... (valid scenes
    /// without the animation).
    #[arg(long)]
    pub scenes: bool,
    /// For a scene without an animation: build a squash-and-stretch cycle on the fly, the
    /// deepest squash F (0 < F <= 1), stretching to 1/F, with the strokes of --stroke or
    /// --all and the deformation options of `xbsc deform`.
    #[arg(long, value_name = "F", allow_hyphen_values = true)]
    pub squash_to: Option<f64>,
    /// With --squash-to: frames in one cycle [default: 24], played at --fps [default: 24].
    #[arg(long, value_name = "N")]
    pub frames: Option<usize>,
    /// With --squash-to: what the squash does to the shape (`xbsc deform --mode`) [default:
    /// classic].
    #[arg(long = "squash-mode", value_enum)]
    pub squash_mode: Option<ModeArg>,
    #[command(flatten)]
    pub solve: SolveArgs,
    #[command(flatten)]
    pub memory: MemoryArgs,
}

/// The most frames a --squash-to cycle may have.
const MAX_CYCLE_FRAMES: usize = 10_000;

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

/// Where the frames go.
enum Target {
    Folder(FrameFolder),
    Sequence(SequenceFormat, Outputs),
    Svg(Outputs),
}

impl Target {
    fn check(given: &Path, input: &Path) -> Result<Target, CliError> {
        if given.as_os_str() == "-" {
            return Err(CliError::new(
                "-o takes a folder or a file name ending in .png, .apng, .gif or .svg, not - (stdout)",
            ));
        }
        let is_folder = given.as_os_str().as_encoded_bytes().ends_with(b"/") || given.is_dir();
        let extension = given
            .extension()
            .map(|e| e.to_string_lossy().to_ascii_lowercase());
        let file = |format: Option<SequenceFormat>| {
            let outputs = Outputs::check(&[input], &[("-o", given)])?;
            Ok(match format {
                Some(format) => Target::Sequence(format, outputs),
                None => Target::Svg(outputs),
            })
        };
        match extension.as_deref() {
            _ if is_folder => Ok(Target::Folder(FrameFolder::check(given, input)?)),
            None => Ok(Target::Folder(FrameFolder::check(given, input)?)),
            Some("png" | "apng") => file(Some(SequenceFormat::Apng)),
            Some("gif") => file(Some(SequenceFormat::Gif)),
            Some("svg") => file(None),
            Some(other) => Err(CliError::new(format!(
                "-o {}: xbsc animate writes a folder of PNG frames, .png or .apng (animated PNG), .gif or .svg, not .{other}",
                given.display()
            ))),
        }
    }

    fn what(&self) -> &'static str {
        match self {
            Target::Folder(_) => "PNG frames",
            Target::Sequence(SequenceFormat::Apng, _) => "an animated PNG",
            Target::Sequence(SequenceFormat::Gif, _) => "a GIF",
            Target::Svg(_) => "an SVG animation",
        }
    }
}

fn animate(args: Args) -> Result<(), CliError> {
    let target = Target::check(&args.output, &args.scene)?;
    if args.scenes && !matches!(target, Target::Folder(_)) {
        return Err(CliError::new(
            "--scenes writes frame-NNNN.json beside the PNG frames: give -o a folder",
        ));
    }
    if matches!(target, Target::Svg(_)) && args.mode.is_some() {
        return Err(CliError::new(
            "--mode does not apply to an SVG animation, which shows each stroke's filled outline with its colours along the stroke",
        ));
    }
    let mode: RenderMode = args
        .mode
        .as_deref()
        .unwrap_or("flat")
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
    let mut scene = files::read_scene_json(&args.scene, "animate")?;
    let cycle_fps = match args.squash_to {
        Some(squash_to) => {
            if scene.animation.is_some() {
                return Err(CliError::new(format!(
                    "{} has an animation of its own; --squash-to builds one for a scene without",
                    args.scene.display()
                )));
            }
            let fps = args.fps.unwrap_or(24.0);
            scene.animation = Some(squash_cycle(&scene, &args, squash_to, fps)?);
            scene.validate().map_err(|errors| {
                CliError::new(format!(
                    "the squash cycle of --squash-to does not fit {}: {}",
                    args.scene.display(),
                    errors.errors()[0].message
                ))
            })?;
            Some(fps)
        }
        None => {
            let mut legacy = args.solve.given();
            for (given, flag) in [
                (args.frames.is_some(), "--frames"),
                (args.squash_mode.is_some(), "--squash-mode"),
            ] {
                if given {
                    legacy.push(flag);
                }
            }
            if let Some(flag) = legacy.first() {
                return Err(CliError::new(format!(
                    "{flag} belongs to --squash-to, which builds a squash cycle for a scene without an animation"
                )));
            }
            if scene.animation.is_none() {
                return Err(CliError::new(format!(
                    "{} has no animation: add one (docs/FORMAT.md, \"Animation\"), or build a squash cycle with --squash-to F and --stroke ID or --all",
                    args.scene.display()
                )));
            }
            None
        }
    };
    let animation = scene
        .animation
        .as_ref()
        .ok_or_else(|| CliError::new("no animation"))?;
    // A cycle's --fps is its own already.
    let fps = if cycle_fps.is_some() { None } else { args.fps };
    let timeline = Timeline::between(animation, args.from, args.to, fps).map_err(|e| {
        // The core names the value; the user gave it as an option.
        let option = if e.starts_with("the fps") {
            "--fps"
        } else if e.contains("is after") {
            "--from, --to"
        } else if e.starts_with("the start") {
            "--from"
        } else {
            "--to"
        };
        CliError::new(format!("{option}: {e}"))
    })?;
    let looping = animation.looping && args.to.is_none_or(|to| to == animation.duration);
    let timing = SequenceTiming {
        fps: timeline.fps,
        looping,
    };
    if matches!(target, Target::Sequence(SequenceFormat::Gif, _)) && timeline.fps > MAX_GIF_FPS {
        return Err(CliError::new(format!(
            "a GIF plays at most {MAX_GIF_FPS} fps (its delays are whole centiseconds, and browsers slow delays below 2 cs to 10 cs); got {} fps: give --fps {MAX_GIF_FPS} or less, or write an APNG",
            timeline.fps
        )));
    }
    let viewport = Viewport::new(scene.canvas.width, scene.canvas.height, render_options.size)
        .map_err(|e| CliError::new(format!("{}: {e}", args.scene.display())))?;
    // The deformation tracks' memory, as xbsc deform estimates it: every stroke a track
    // deforms, its painted-region union the costliest.
    let deformed: Vec<&str> = animation
        .tracks
        .iter()
        .filter_map(|track| match track {
            Track::Deform(track) => Some(track),
            Track::Property(_) => None,
        })
        .flat_map(|track| track.strokes.iter().map(String::as_str))
        .collect();
    if !deformed.is_empty() {
        let painted = animation.tracks.iter().any(|track| {
            matches!(track, Track::Deform(track) if track.area == xbsc::deform::AreaKind::Painted)
        });
        let area = if painted {
            xbsc::deform::AreaKind::Painted
        } else {
            xbsc::deform::AreaKind::Mesh
        };
        check_deform_memory(&args.memory, &scene, deformed, area)?;
    }
    // The frames' render after their deformation (computed first, below).
    let union = painted_crossings(&scene, mode);
    check_memory(&args.memory, &viewport, mode, union.as_ref())?;
    let pixels = u64::from(viewport.width) * u64::from(viewport.height);
    let total = pixels.saturating_mul(timeline.count as u64);
    if total > MAX_SEQUENCE_PIXELS {
        return Err(CliError::new(format!(
            "{} frames of {}x{} pixels are {total} pixels, more than the {MAX_SEQUENCE_PIXELS} (2^30) a sequence may have: give fewer frames (--from, --to, --fps) or a smaller --width",
            timeline.count, viewport.width, viewport.height
        )));
    }

    // Every frame's scene first: a frame that cannot be computed stops the run before anything
    // is rendered or written.
    let mut frames: Vec<(Frame, f64)> = Vec::with_capacity(timeline.count);
    for (k, t) in timeline.times().enumerate() {
        let start = Instant::now();
        let frame = scene_at(&scene, t).map_err(|e| CliError::new(format!("frame {k} {e}")))?;
        let tolerance = ExactOptions::DEFAULT.relative_tolerance;
        for report in &frame.reports {
            if let Some(warning) = report.shortfall(tolerance) {
                output::print_error_line(&format!("xbsc animate: warning: frame {k}: {warning}"));
            }
        }
        frames.push((frame, start.elapsed().as_secs_f64() * 1e3));
    }

    let stats_line = |k: usize, frame: &Frame, ms: f64| {
        serde_json::json!({
            "frame": k,
            "time": frame.time,
            "ms": ms,
            "relative_error": frame.largest_relative_error(),
            "factors": frame.factors,
        })
        .to_string()
    };
    let render_fail =
        |k: usize| move |e: xbsc_render::RenderError| CliError::new(format!("frame {k}: {e}"));
    // The diffuse mode warm-starts each frame's solve from the previous frame's picture.
    let mut session = DiffusionSession::new();
    // Each diffuse frame's grown domain is admitted as `render` admits it.
    let admit = admit_domain(&args.memory, &viewport, union.as_ref());
    let mut render = |k: usize, scene: &Scene| {
        session
            .render_frame_within(scene, mode, &render_options, &admit)
            .map_err(render_fail(k))
    };
    let count = timeline.count;
    let removed = match &target {
        Target::Folder(folder) => {
            let staging = folder.stage()?;
            for (k, (frame, ms)) in frames.iter().enumerate() {
                let start = Instant::now();
                let png = render(k, &frame.scene)?
                    .encode_png()
                    .map_err(render_fail(k))?;
                write_staged(&staging, &frame_name(k, "png"), &png, k)?;
                if args.scenes {
                    let json = frame.scene.to_json_string();
                    write_staged(&staging, &frame_name(k, "json"), json.as_bytes(), k)?;
                }
                if args.stats {
                    let ms = ms + start.elapsed().as_secs_f64() * 1e3;
                    output::print_line(&stats_line(k, frame, ms))?;
                }
            }
            let extensions: &[&str] = if args.scenes {
                &["png", "json"]
            } else {
                &["png"]
            };
            folder.commit(staging, count, extensions)?
        }
        Target::Sequence(format, outputs) => {
            let mut bytes = Vec::new();
            let frame_count = u32::try_from(count)
                .map_err(|_| CliError::new(format!("{count} frames are too many")))?;
            let mut encoder = SequenceEncoder::new(
                &mut bytes,
                *format,
                viewport.width,
                viewport.height,
                frame_count,
                timing,
            )
            .map_err(|e| CliError::new(e.to_string()))?;
            for (k, (frame, ms)) in frames.iter().enumerate() {
                let start = Instant::now();
                let image = render(k, &frame.scene)?;
                encoder.push(&image).map_err(render_fail(k))?;
                if args.stats {
                    let ms = ms + start.elapsed().as_secs_f64() * 1e3;
                    output::print_line(&stats_line(k, frame, ms))?;
                }
            }
            encoder.finish().map_err(|e| CliError::new(e.to_string()))?;
            outputs.write_all(&[Some(&bytes)])?;
            0
        }
        Target::Svg(outputs) => {
            let start = Instant::now();
            let scenes: Vec<Scene> = frames
                .iter()
                .map(|(frame, _)| frame.scene.clone())
                .collect();
            let svg = xbsc_render::export_animated_svg(&scene, &scenes, timing, &render_options)
                .map_err(|e| CliError::new(e.to_string()))?;
            if args.stats {
                // One SVG is written for all frames: its time is spread over them.
                let each = start.elapsed().as_secs_f64() * 1e3 / count as f64;
                for (k, (frame, ms)) in frames.iter().enumerate() {
                    output::print_line(&stats_line(k, frame, ms + each))?;
                }
            }
            outputs.write_all(&[Some(svg.as_bytes())])?;
            0
        }
    };
    if !args.stats {
        let removed = if removed > 0 {
            format!(" ({removed} frames of an earlier, longer run removed)")
        } else {
            String::new()
        };
        output::print_line(&format!(
            "{}: {count} frames at {} fps, {}{removed}",
            args.output.display(),
            timeline.fps,
            target.what(),
        ))?;
    }
    Ok(())
}

/// The animation `--squash-to F` builds: one deformation track with the options of
/// `xbsc deform`, a key at every frame time `k / fps` with the factor
/// [`cycle_factor`]`(F, k, n)` (linear between them, so each frame has exactly its factor),
/// `n / fps` seconds, looping.
fn squash_cycle(
    scene: &Scene,
    args: &Args,
    squash_to: f64,
    fps: f64,
) -> Result<Animation, CliError> {
    if !(squash_to.is_finite() && squash_to > 0.0 && squash_to <= 1.0) {
        return Err(CliError::new(format!(
            "--squash-to takes a factor with 0 < F <= 1, got {squash_to}"
        )));
    }
    let n = args.frames.unwrap_or(24);
    if !(2..=MAX_CYCLE_FRAMES).contains(&n) {
        return Err(CliError::new(format!(
            "--frames takes 2 to {MAX_CYCLE_FRAMES}, got {n}"
        )));
    }
    if !(fps.is_finite() && fps > 0.0 && fps <= xbsc::animation::MAX_FPS) {
        return Err(CliError::new(format!(
            "--fps takes a number above 0 and at most {}, got {fps}",
            xbsc::animation::MAX_FPS
        )));
    }
    if args.solve.tolerance.is_some() {
        return Err(CliError::new(
            "--tolerance does not apply to xbsc animate: an animation keeps the area measured at the default 0.1 px",
        ));
    }
    let strokes = match args.solve.selection()? {
        xbsc::deform::Selection::All => scene
            .strokes
            .iter()
            .filter(|stroke| stroke.parent.is_none())
            .map(|stroke| stroke.id.clone())
            .collect(),
        xbsc::deform::Selection::Strokes(ids) => ids,
    };
    let timeline = Timeline {
        from: 0.0,
        fps,
        count: n + 1,
    };
    let keys = timeline
        .times()
        .enumerate()
        .map(|(k, t)| Key::new(t, cycle_factor(squash_to, k, n)))
        .collect();
    let mut track = DeformTrack::new(strokes, keys);
    track.axis = args.solve.axis()?;
    track.pivot = args.solve.pivot()?;
    track.mode = args.squash_mode.unwrap_or(ModeArg::Classic).squash_mode();
    track.method = args.solve.method()?;
    track.area = args.solve.area_kind();
    let (locks, fixes) = args.solve.constraints()?;
    track.locks = locks
        .into_iter()
        .map(|(stroke, point, side)| RadiusLock {
            stroke: stroke.to_owned(),
            point,
            side,
        })
        .collect();
    track.fixes = fixes
        .into_iter()
        .map(|(stroke, point)| PointFix {
            stroke: stroke.to_owned(),
            point,
        })
        .collect();
    Ok(Animation {
        fps,
        duration: timeline.time(n),
        looping: true,
        tracks: vec![Track::Deform(track)],
    })
}

fn write_staged(
    staging: &tempfile::TempDir,
    name: &str,
    bytes: &[u8],
    k: usize,
) -> Result<(), CliError> {
    fs::write(staging.path().join(name), bytes).map_err(|e| {
        CliError::new(format!(
            "cannot write frame {k} into the temporary folder {}: {e}",
            staging.path().display()
        ))
    })
}

/// The file name of frame `k`, `frame-0007.png`.
fn frame_name(k: usize, extension: &str) -> String {
    format!("frame-{k:04}.{extension}")
}

/// Whether `name` is a frame's file name (`frame-`, four or more digits, `.png` or `.json`),
/// and which.
fn frame_number(name: &str) -> Option<usize> {
    let rest = name.strip_prefix("frame-")?;
    let digits = rest
        .strip_suffix(".png")
        .or_else(|| rest.strip_suffix(".json"))?;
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
    /// folder each frame file (of each of `extensions`) replaces its namesake, and frame files
    /// numbered `frames` and above (left by an earlier, longer run, which would otherwise play
    /// on after this one) are removed. Returns how many frames were removed.
    fn commit(
        &self,
        staging: tempfile::TempDir,
        frames: usize,
        extensions: &[&str],
    ) -> Result<usize, CliError> {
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
            for extension in extensions {
                let name = frame_name(k, extension);
                fs::rename(staging.path().join(&name), self.target.join(&name)).map_err(|e| {
                    fail(
                        format!("cannot move {name} into {}", self.target.display()),
                        e,
                    )
                })?;
            }
        }
        let mut removed = std::collections::BTreeSet::new();
        let entries = fs::read_dir(&self.target)
            .map_err(|e| fail(format!("cannot list {}", self.target.display()), e))?;
        for entry in entries.flatten() {
            let name = entry.file_name();
            let stale = name
                .to_str()
                .and_then(frame_number)
                .filter(|&number| number >= frames);
            if let Some(number) = stale {
                if entry.file_type().is_ok_and(|t| t.is_file()) {
                    fs::remove_file(entry.path()).map_err(|e| {
                        fail(
                            format!("cannot remove the old frame {}", entry.path().display()),
                            e,
                        )
                    })?;
                    removed.insert(number);
                }
            }
        }
        Ok(removed.len())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frame_names_read_back() {
        assert_eq!(frame_number(&frame_name(7, "png")), Some(7));
        assert_eq!(frame_number(&frame_name(12345, "json")), Some(12345));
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
