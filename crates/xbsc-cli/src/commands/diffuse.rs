//! `xbsc diffuse IN.png -o OUT.png [--stats]`: solves the diffusion problem given as an RGBA
//! constraint image. A pixel with alpha 255 is fixed at its colour; every other pixel is free
//! and gets the solution of the Laplace equation. The output keeps the fixed pixels exactly and
//! is opaque.

use super::files;
use super::memory::MemoryArgs;
use super::output::{self, Outputs};
use super::threads::ThreadArgs;
use super::CliError;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;
use xbsc_diffuse::{Constraints, SolveOptions, Solver};
use xbsc_render::Image;

#[derive(clap::Args)]
pub struct Args {
    /// The constraint image: an 8-bit RGBA PNG, alpha 255 = fixed, anything else = free.
    input: PathBuf,
    /// Where to write the diffused image (opaque 8-bit RGBA PNG; `-` for stdout).
    #[arg(short = 'o', long = "output")]
    output: PathBuf,
    /// Print one JSON line: width, height, fixed_pixels, free_pixels, ms, iterations, residual,
    /// converged, levels.
    #[arg(long)]
    stats: bool,
    /// Relative residual at which the solver stops.
    #[arg(long, default_value_t = SolveOptions::DEFAULT.tolerance)]
    tolerance: f32,
    #[command(flatten)]
    memory: MemoryArgs,
    #[command(flatten)]
    threads: ThreadArgs,
}

/// The largest constraint PNG read: more than an uncompressed RGBA image of the largest
/// canvas (8192 x 8192 x 4 bytes) would need.
pub const MAX_PNG_BYTES: usize = 320 << 20;

pub fn run(args: Args) -> Result<(), CliError> {
    let threads = args.threads.clone();
    threads.run(|| diffuse_file(args))
}

fn diffuse_file(args: Args) -> Result<(), CliError> {
    let outputs = Outputs::check(&[&args.input], &[("-o", &args.output)])?;
    outputs.check_stdout_free(args.stats, "--stats")?;
    let bytes = files::read_bytes(&args.input, MAX_PNG_BYTES)?;
    let (width, height) = png_size(&bytes);
    let pixels = u64::from(width) * u64::from(height);
    args.memory.check_diffuse(
        &format!("diffusing a {width}x{height} image"),
        pixels,
        pixels,
        3,
        args.threads.count(),
        None,
    )?;
    let in_input =
        |e: xbsc_diffuse::DiffuseError| CliError::new(format!("{}: {e}", args.input.display()));
    // While this thread decodes the image, another makes the solver's memory ready for the
    // size the header gives (see `Solver::prepare`), so that the solve pays no page faults;
    // a file that fails to decode stops it.
    let mut solver = Solver::new(width, height, 3).ok();
    let failed = AtomicBool::new(false);
    let (decoded, prepared) = rayon::join(
        || {
            let decoded = read_constraints(&args.input, &bytes);
            failed.store(decoded.is_err(), Ordering::Relaxed);
            decoded
        },
        || solver.as_mut().map(|solver| solver.prepare(Some(&failed))),
    );
    let (image, constraints) = decoded?;
    drop(bytes);
    let (width, height) = (image.width(), image.height());
    let mut solver = match solver {
        Some(solver) if solver.grid() == constraints.grid() => {
            prepared.transpose().map_err(in_input)?;
            solver
        }
        // A decoder that disagrees with the header: the solver of the image decoded.
        _ => Solver::new(width, height, 3).map_err(in_input)?,
    };
    if constraints.fixed_count() == 0 {
        return Err(CliError::new(format!(
            "{}: no fixed pixel: nothing to diffuse (fixed pixels are those with alpha 255)",
            args.input.display()
        )));
    }
    let options = SolveOptions::DEFAULT.with_tolerance(args.tolerance);
    // The picture is written over the constraint image, whose memory is in place already; the
    // solution's values are never written (see `solve_owned_to_rgba8`).
    let mut pixels = image.into_pixels();
    let start = Instant::now();
    let stats = solver
        .solve_owned_to_rgba8(constraints, &options, &mut pixels)
        .map_err(in_input)?;
    let milliseconds = start.elapsed().as_secs_f64() * 1e3;

    let png = Image::from_rgba(width, height, pixels)
        .and_then(|image| image.encode_png())
        .map_err(|e| CliError::new(format!("encoding {}: {e}", args.output.display())))?;
    outputs.write_all(&[Some(&png)])?;

    if !stats.converged {
        output::print_error_line(&format!(
            "warning: the solver stopped after {} iterations at relative residual {:.2e}, above the tolerance {:.1e}",
            stats.iterations, stats.residual, args.tolerance
        ));
    }
    if args.stats {
        let line = serde_json::json!({
            "width": width,
            "height": height,
            "fixed_pixels": stats.fixed_pixels,
            "free_pixels": stats.free_pixels,
            "ms": (milliseconds * 1000.0).round() / 1000.0,
            "iterations": stats.iterations,
            "residual": stats.residual,
            "converged": stats.converged,
            "levels": stats.levels,
        });
        output::print_line(&line.to_string())?;
    }
    Ok(())
}

/// The width and height in a PNG's IHDR header, `(0, 0)` when there is none (the decoder then
/// says what is wrong).
fn png_size(bytes: &[u8]) -> (u32, u32) {
    let be = |i: usize| {
        bytes
            .get(i..i + 4)
            .map_or(0, |b| u32::from_be_bytes([b[0], b[1], b[2], b[3]]))
    };
    (be(16), be(20))
}

/// Decodes `bytes` as an 8-bit RGBA PNG; any other kind of file or PNG is an error saying what
/// it is.
/// The constraint image and its constraints.
fn read_constraints(path: &Path, bytes: &[u8]) -> Result<(Image, Constraints), CliError> {
    let image = read_constraint_image(path, bytes)?;
    let constraints = Constraints::from_rgba8(image.width(), image.height(), image.pixels())
        .map_err(|e| CliError::new(format!("{}: {e}", path.display())))?;
    Ok((image, constraints))
}

fn read_constraint_image(path: &Path, bytes: &[u8]) -> Result<Image, CliError> {
    let fail = |message: String| CliError::new(format!("{}: {message}", path.display()));
    const SIGNATURE: [u8; 8] = [0x89, b'P', b'N', b'G', b'\r', b'\n', 0x1a, b'\n'];
    if bytes.len() < 8 || bytes[..8] != SIGNATURE {
        let format = files::sniff(bytes);
        return Err(fail(format!(
            "not a PNG file (no PNG signature); xbsc diffuse reads constraint images (8-bit RGBA PNG), and this file looks like {}{}",
            format.description(),
            if matches!(format, files::Format::Png | files::Format::Unknown) {
                ""
            } else {
                " (xbsc render reads scenes)"
            }
        )));
    }
    // The PNG specification puts IHDR first: length, "IHDR", width, height, bit depth, colour type.
    if bytes.len() < 8 + 8 + 10 || &bytes[12..16] != b"IHDR" {
        return Err(fail(
            "not a readable PNG: the IHDR header is missing or truncated".into(),
        ));
    }
    let (depth, colour_type) = (bytes[24], bytes[25]);
    let colour = match colour_type {
        0 => "greyscale",
        2 => "RGB",
        3 => "indexed-colour",
        4 => "greyscale with alpha",
        6 => "RGBA",
        _ => "an unknown colour type",
    };
    if colour_type != 6 || depth != 8 {
        return Err(fail(format!(
            "the constraint image must be an 8-bit RGBA PNG (alpha 255 marks the fixed pixels), got {depth}-bit {colour}"
        )));
    }
    Image::decode_png(bytes).map_err(|e| fail(format!("cannot decode the PNG: {e}")))
}
