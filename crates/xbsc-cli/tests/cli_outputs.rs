//! Where the output goes: `-o` through links, into FIFOs and devices, to stdout; outputs that
//! are inputs or each other refused before any work; nothing left behind on failure; stdout and
//! stderr that cannot be written.

mod common;

use common::{stderr, stdout, xbsc_in as xbsc};
use std::fs;
use std::io::Read;
use std::os::unix::fs::{FileTypeExt, MetadataExt};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

const PNG_SIGNATURE: &[u8] = b"\x89PNG\r\n\x1a\n";

fn workspace(name: &str) -> PathBuf {
    common::line_scene_folder("outputs", name)
}

/// The PNG a plain render to a regular file gives, to compare other destinations with.
fn reference_png(dir: &Path) -> Vec<u8> {
    let output = xbsc(
        &[
            "render",
            "scene.json",
            "-o",
            "reference.png",
            "--mode",
            "flat",
        ],
        dir,
    );
    assert!(output.status.success(), "{}", stderr(&output));
    fs::read(dir.join("reference.png")).unwrap()
}

fn assert_refused(dir: &Path, args: &[&str], expected: &str) -> String {
    let output = xbsc(args, dir);
    let message = stderr(&output);
    assert_eq!(output.status.code(), Some(1), "{args:?}: {message}");
    assert!(
        message.contains(expected),
        "{args:?}: {message:?} should mention {expected:?}"
    );
    message
}

fn names_in(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

#[test]
fn a_symlink_stays_a_link_and_its_target_is_replaced() {
    let dir = workspace("symlink");
    let png = reference_png(&dir);
    fs::write(dir.join("target.png"), b"old").unwrap();
    std::os::unix::fs::symlink("target.png", dir.join("link.png")).unwrap();
    let output = xbsc(
        &["render", "scene.json", "-o", "link.png", "--mode", "flat"],
        &dir,
    );
    assert!(output.status.success(), "{}", stderr(&output));
    assert!(fs::symlink_metadata(dir.join("link.png"))
        .unwrap()
        .file_type()
        .is_symlink());
    assert_eq!(fs::read(dir.join("target.png")).unwrap(), png);
}

#[test]
fn a_fifo_gets_the_bytes_streamed() {
    let dir = workspace("fifo");
    let png = reference_png(&dir);
    let fifo = dir.join("pipe.png");
    let made = Command::new("mkfifo").arg(&fifo).status().unwrap();
    assert!(made.success());
    let reader = {
        let fifo = fifo.clone();
        std::thread::spawn(move || {
            let mut bytes = Vec::new();
            fs::File::open(fifo)
                .unwrap()
                .read_to_end(&mut bytes)
                .unwrap();
            bytes
        })
    };
    let output = xbsc(
        &["render", "scene.json", "-o", "pipe.png", "--mode", "flat"],
        &dir,
    );
    assert!(output.status.success(), "{}", stderr(&output));
    assert_eq!(reader.join().unwrap(), png);
    assert!(fs::symlink_metadata(&fifo).unwrap().file_type().is_fifo());
}

#[test]
fn a_character_device_is_written_to_not_replaced() {
    // Making a device node needs root; never touch a real one under /dev.
    let root = fs::metadata("/proc/self").is_ok_and(|m| m.uid() == 0);
    if !root {
        eprintln!("skipped: making a device node needs root");
        return;
    }
    let dir = workspace("device");
    let node = dir.join("null.png");
    // 1, 3: the null device's numbers on Linux, so that writing to it discards the bytes.
    let made = Command::new("mknod")
        .arg(&node)
        .args(["c", "1", "3"])
        .status()
        .unwrap();
    assert!(made.success());
    let output = xbsc(
        &["render", "scene.json", "-o", "null.png", "--mode", "flat"],
        &dir,
    );
    assert!(output.status.success(), "{}", stderr(&output));
    let metadata = fs::symlink_metadata(&node).unwrap();
    assert!(metadata.file_type().is_char_device(), "replaced by a file");
    assert_eq!(metadata.rdev(), fs::metadata("/dev/null").unwrap().rdev());
    assert_eq!(names_in(&dir), ["null.png", "scene.json"]);
}

#[test]
fn dash_writes_to_stdout() {
    let dir = workspace("dash");
    let png = reference_png(&dir);
    let output = xbsc(&["render", "scene.json", "-o", "-", "--mode", "flat"], &dir);
    assert!(output.status.success(), "{}", stderr(&output));
    assert_eq!(output.stdout, png);
    // A deformed scene on stdout comes without the summary line, and reads back.
    let output = xbsc(
        &[
            "deform",
            "scene.json",
            "-o",
            "-",
            "--squash",
            "0.5",
            "--all",
        ],
        &dir,
    );
    assert!(output.status.success(), "{}", stderr(&output));
    fs::write(dir.join("deformed.json"), &output.stdout).unwrap();
    let check = xbsc(&["validate", "deformed.json"], &dir);
    assert!(check.status.success(), "{}", stderr(&check));
    let output = xbsc(&["export", "scene.json", "-o", "-"], &dir);
    assert!(output.status.success(), "{}", stderr(&output));
    assert!(stdout(&output).starts_with("<?xml") || stdout(&output).starts_with("<svg"));
    let output = xbsc(
        &[
            "render",
            "scene.json",
            "-o",
            "d.png",
            "--constraints",
            "c.png",
        ],
        &dir,
    );
    assert!(output.status.success(), "{}", stderr(&output));
    let output = xbsc(&["diffuse", "c.png", "-o", "-"], &dir);
    assert!(output.status.success(), "{}", stderr(&output));
    assert!(output.stdout.starts_with(PNG_SIGNATURE));
    assert_refused(
        &dir,
        &["render", "scene.json", "-o", "-", "--stats"],
        "--stats prints on stdout",
    );
}

#[test]
fn planted_links_at_temporary_names_are_not_followed() {
    let dir = workspace("planted");
    fs::write(dir.join("victim.txt"), b"precious").unwrap();
    // The old temporary name was `.NAME.PID.tmp`: plant it for the next few hundred process
    // ids, as an attacker who can write the folder would.
    let last_pid: u32 = fs::read_to_string("/proc/loadavg")
        .ok()
        .and_then(|text| text.split_whitespace().nth(4)?.parse().ok())
        .unwrap_or(std::process::id());
    for pid in last_pid..last_pid + 300 {
        let _ = std::os::unix::fs::symlink("victim.txt", dir.join(format!(".out.png.{pid}.tmp")));
    }
    let output = xbsc(
        &["render", "scene.json", "-o", "out.png", "--mode", "flat"],
        &dir,
    );
    assert!(output.status.success(), "{}", stderr(&output));
    assert_eq!(fs::read(dir.join("victim.txt")).unwrap(), b"precious");
    let out = fs::symlink_metadata(dir.join("out.png")).unwrap();
    assert!(
        out.file_type().is_file(),
        "out.png must be a new regular file"
    );
    assert!(fs::read(dir.join("out.png"))
        .unwrap()
        .starts_with(PNG_SIGNATURE));
}

#[test]
fn an_output_that_is_an_input_is_refused_before_any_work() {
    let dir = workspace("same");
    std::os::unix::fs::symlink("scene.json", dir.join("link.json")).unwrap();
    fs::hard_link(dir.join("scene.json"), dir.join("hard.json")).unwrap();
    for args in [
        &["render", "scene.json", "-o", "scene.json", "--mode", "flat"][..],
        &[
            "render",
            "scene.json",
            "-o",
            "x.png",
            "--constraints",
            "scene.json",
        ],
        &["render", "scene.json", "-o", "link.json", "--mode", "flat"],
        &["render", "link.json", "-o", "hard.json", "--mode", "flat"],
        &["export", "scene.json", "-o", "./scene.json"],
        &[
            "deform",
            "scene.json",
            "-o",
            "hard.json",
            "--squash",
            "0.5",
            "--all",
        ],
    ] {
        assert_refused(&dir, args, "is the input file");
    }
    assert_eq!(
        fs::read_to_string(dir.join("scene.json")).unwrap(),
        common::LINE_SCENE
    );
    assert!(!dir.join("x.png").exists());
    let png = dir.join("c.png");
    fs::write(&png, b"not really").unwrap();
    assert_refused(
        &dir,
        &["diffuse", "c.png", "-o", "c.png"],
        "is the input file",
    );
}

#[test]
fn two_outputs_that_are_one_file_are_refused() {
    let dir = workspace("twice");
    assert_refused(
        &dir,
        &[
            "render",
            "scene.json",
            "-o",
            "b.png",
            "--constraints",
            "b.png",
        ],
        "is the same file as -o b.png",
    );
    assert_refused(
        &dir,
        &["render", "scene.json", "-o", "-", "--constraints", "-"],
        "the same file",
    );
    assert!(!dir.join("b.png").exists());
}

#[test]
fn a_directory_as_output_asks_for_a_file_name() {
    let dir = workspace("directory");
    fs::create_dir(dir.join("out")).unwrap();
    for target in ["out/", "out", "missing/"] {
        let message = assert_refused(
            &dir,
            &["render", "scene.json", "-o", target, "--mode", "flat"],
            "a directory; -o takes a file name",
        );
        assert!(message.contains("out.png"), "{message}");
    }
    // With two outputs, a bad second one stops the run before the first is written.
    assert_refused(
        &dir,
        &[
            "render",
            "scene.json",
            "-o",
            "ok.png",
            "--constraints",
            "out",
        ],
        "--constraints out: is a directory",
    );
    assert!(!dir.join("ok.png").exists());
}

#[test]
fn animate_leaves_nothing_behind_on_failure_and_names_itself() {
    let dir = workspace("animate-fail");
    fs::copy(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/fig03-four-points.json"),
        dir.join("fig03.json"),
    )
    .unwrap();
    let before = names_in(&dir);
    let message = assert_refused(
        &dir,
        &[
            "animate",
            "fig03.json",
            "--squash-to",
            "1e-9",
            "--all",
            "--frames",
            "4",
            "-o",
            "d/",
        ],
        "xbsc animate: ",
    );
    assert!(!message.contains("xbsc deform"), "{message}");
    assert_eq!(
        names_in(&dir),
        before,
        "nothing written, no temporary folder left"
    );
    assert_refused(
        &dir,
        &[
            "animate",
            "fig03.json",
            "--squash-to",
            "0.5",
            "--all",
            "-o",
            "no/such/d",
        ],
        "does not exist",
    );
}

#[test]
fn animate_replaces_an_earlier_sequence_in_an_existing_folder() {
    let dir = workspace("animate-again");
    let frames = dir.join("frames");
    fs::create_dir(&frames).unwrap();
    for name in ["frame-0000.png", "frame-0005.png", "notes.txt"] {
        fs::write(frames.join(name), b"old").unwrap();
    }
    let output = xbsc(
        &[
            "animate",
            "scene.json",
            "--squash-to",
            "0.5",
            "--all",
            "--frames",
            "3",
            "-o",
            "frames",
        ],
        &dir,
    );
    assert!(output.status.success(), "{}", stderr(&output));
    assert!(stdout(&output).contains("1 frames of an earlier, longer run removed"));
    assert_eq!(
        names_in(&frames),
        [
            "frame-0000.png",
            "frame-0001.png",
            "frame-0002.png",
            "notes.txt"
        ]
    );
    assert!(fs::read(frames.join("frame-0000.png"))
        .unwrap()
        .starts_with(PNG_SIGNATURE));
    assert_eq!(fs::read(frames.join("notes.txt")).unwrap(), b"old");
    assert_eq!(
        names_in(&dir),
        ["frames", "scene.json"],
        "no temporary folder left"
    );
}

/// Runs `xbsc ARGS` in `dir` with stdout going to `/dev/full` (every write fails with ENOSPC).
fn with_full_stdout(args: &[&str], dir: &Path) -> std::process::Output {
    let full = fs::OpenOptions::new()
        .write(true)
        .open("/dev/full")
        .unwrap();
    Command::new(env!("CARGO_BIN_EXE_xbsc"))
        .args(args)
        .current_dir(dir)
        .stdout(full)
        .stderr(Stdio::piped())
        .output()
        .unwrap()
}

#[test]
fn a_stdout_that_cannot_be_written_is_an_error_not_a_panic() {
    let dir = workspace("full");
    for args in [
        &["validate", "scene.json"][..],
        &["render", "scene.json", "-o", "x.png", "--stats"],
        &["render", "scene.json", "-o", "-"],
        &["geometry", "scene.json"],
        &[
            "deform",
            "scene.json",
            "-o",
            "d.json",
            "--squash",
            "0.5",
            "--all",
        ],
    ] {
        let output = with_full_stdout(args, &dir);
        let message = stderr(&output);
        assert_eq!(output.status.code(), Some(1), "{args:?}: {message}");
        assert!(
            message.contains("cannot write to stdout"),
            "{args:?}: {message}"
        );
        assert!(!message.contains("panicked"), "{args:?}: {message}");
    }
}

#[test]
fn a_pipe_closed_early_ends_quietly() {
    let dir = workspace("pipe");
    // Enough output to fill the pipe, whose reader is gone before it is written.
    let mut child = Command::new(env!("CARGO_BIN_EXE_xbsc"))
        .args(["geometry", "scene.json", "--samples", "200000"])
        .current_dir(&dir)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    let output = child.wait_with_output().unwrap();
    assert_eq!(output.status.code(), Some(0), "{}", stderr(&output));
    assert!(output.stderr.is_empty(), "{}", stderr(&output));
    // An error message to a closed stderr: exit 1, no panic (101).
    let mut child = Command::new(env!("CARGO_BIN_EXE_xbsc"))
        .args(["validate", "missing.json"])
        .current_dir(&dir)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stderr.take());
    assert_eq!(child.wait().unwrap().code(), Some(1));
}
