//! The `xbsc` command-line program: argument parsing and files, nothing clever.
//!
//! Each subcommand lives in its own module under `commands/`, and returns `Result<(), CliError>`;
//! `main` prints the error and exits with status 1. A closed stdout pipe (`xbsc validate big.json
//! | head -1`) ends the program quietly with status 0, as ripgrep does: the reader chose to stop.

mod commands;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    name = "xbsc",
    version,
    about = "eXpressive B-Spline Curves: validate, inspect, render, deform, export and draw vector strokes"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Check a scene file; print a one-line summary, or the errors and exit 1.
    Validate(commands::validate::Args),
    /// Print a scene's geometry (knots, samples, outline, areas) as JSON.
    Geometry(commands::geometry::Args),
    /// Render a scene (or a diffusion-curve XML file, or an SVG written by `xbsc export`) to PNG.
    Render(commands::render::Args),
    /// Solve a diffusion problem given as an RGBA PNG: opaque pixels are fixed, others free.
    Diffuse(commands::diffuse::Args),
    /// Export a scene to SVG: filled outlines, the diffused image, the scene in the metadata.
    Export(commands::export::Args),
    /// Squash or stretch strokes, keeping each stroke's area.
    Deform(commands::deform::Args),
    /// Write the PNG frames of a squash-and-stretch cycle with the area held on every frame.
    Animate(commands::animate::Args),
    /// Fit pen, touch or mouse samples into one stroke: pressure and tilt to the two radii.
    Fit(commands::fit::Args),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Validate(args) => commands::validate::run(args),
        Command::Geometry(args) => commands::geometry::run(args),
        Command::Render(args) => commands::render::run(args),
        Command::Diffuse(args) => commands::diffuse::run(args),
        Command::Export(args) => commands::export::run(args),
        Command::Deform(args) => commands::deform::run(args),
        Command::Animate(args) => commands::animate::run(args),
        Command::Fit(args) => commands::fit::run(args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(error) if error.is_broken_pipe() => ExitCode::SUCCESS,
        Err(error) => {
            commands::output::print_error_line(&error.to_string());
            ExitCode::FAILURE
        }
    }
}
