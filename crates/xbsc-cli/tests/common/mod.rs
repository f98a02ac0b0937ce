//! What the CLI's integration tests share: running the built `xbsc` as a user would, reading
//! what it printed, and fresh scratch folders. Each test file uses some of it.
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// Runs `xbsc ARGS` in the current folder.
pub fn xbsc(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_xbsc"))
        .args(args)
        .output()
        .expect("the xbsc binary runs")
}

/// Runs `xbsc ARGS` in `directory`, so that relative paths in ARGS are inside it.
pub fn xbsc_in(args: &[&str], directory: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_xbsc"))
        .args(args)
        .current_dir(directory)
        .output()
        .expect("the xbsc binary runs")
}

pub fn stdout(output: &Output) -> String {
    String::from_utf8_lossy(&output.stdout).into_owned()
}

pub fn stderr(output: &Output) -> String {
    String::from_utf8_lossy(&output.stderr).into_owned()
}

/// A fresh, empty folder for one test: `xbsc-cli-{suite}-{name}-{process id}` in the temporary
/// folder, emptied first if an earlier run left it.
pub fn fresh_directory(suite: &str, name: &str) -> PathBuf {
    let directory =
        std::env::temp_dir().join(format!("xbsc-cli-{suite}-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&directory);
    std::fs::create_dir_all(&directory).unwrap();
    directory
}

/// A small valid scene: one straight two-point stroke, red on side 1 and blue on side 2.
pub const LINE_SCENE: &str = r##"{
  "format": "xbsc", "version": 1,
  "canvas": { "width": 60, "height": 40, "background": "#ffffff" },
  "strokes": [ {
    "id": "s", "degree": 1,
    "points": [
      { "x": 10, "y": 20, "r": [6, 6], "color": ["#ff0000", "#0000ff"] },
      { "x": 50, "y": 20, "r": [6, 6], "color": ["#ff0000", "#0000ff"] }
    ]
  } ]
}"##;

/// A fresh folder for one test of `suite`, holding [`LINE_SCENE`] as `scene.json`.
pub fn line_scene_folder(suite: &str, name: &str) -> PathBuf {
    let directory = fresh_directory(suite, name);
    std::fs::write(directory.join("scene.json"), LINE_SCENE).unwrap();
    directory
}
