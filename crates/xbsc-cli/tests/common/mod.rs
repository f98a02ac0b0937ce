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
