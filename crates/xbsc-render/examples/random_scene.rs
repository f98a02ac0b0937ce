//! Writes a scene of N random five-point strokes as JSON to stdout, the same scene the scale
//! benchmarks render: `cargo run --release -p xbsc-render --example random_scene -- N [SEED]`
//! (`scripts/random-scene.sh` wraps it).

#[path = "../benches/support/random_scene.rs"]
mod random_scene;

use std::io::Write;
use std::process::ExitCode;

fn main() -> ExitCode {
    let arguments: Vec<String> = std::env::args().skip(1).collect();
    let parse = |index: usize, default: Option<u64>| -> Result<u64, String> {
        match arguments.get(index) {
            Some(text) => text.parse().map_err(|_| {
                format!(
                    "argument {}: expected a whole number, got {text:?}",
                    index + 1
                )
            }),
            None => default.ok_or_else(|| "usage: random_scene N [SEED]".to_string()),
        }
    };
    let result = parse(0, None).and_then(|count| {
        let seed = parse(1, Some(1))?;
        let scene = random_scene::random_scene(count as usize, seed);
        let mut stdout = std::io::stdout().lock();
        writeln!(stdout, "{}", scene.to_json_string())
            .map_err(|e| format!("cannot write the scene: {e}"))
    });
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("random_scene: {message}");
            ExitCode::FAILURE
        }
    }
}
