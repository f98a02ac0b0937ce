//! Where a subcommand's results go: the files named by `-o` (and `--constraints`), stdout and
//! stderr.
//!
//! An output path is checked before any work ([`Outputs::check`]): it must not be one of the
//! inputs (compared as files, by device and inode, through links), nor another output, nor a
//! directory, and its folder must exist. What a write then does depends on what is at the path:
//!
//! - nothing, or a regular file: the bytes go to a new temporary file in the same folder
//!   (random name, created exclusively, never through a link: `tempfile`), which is flushed and
//!   renamed over the path, so that no reader ever sees half a file;
//! - a symbolic link: the file it points to is replaced that way, and the link stays a link;
//! - a FIFO, a character device (`/dev/null`, a terminal) or a socket: opened and written
//!   directly, as a stream;
//! - `-`: stdout.
//!
//! Several outputs of one run are staged first and put in place only when all were written
//! ([`Staged::commit`]), so that a failure leaves none of them.

use super::CliError;
use std::fs;
use std::io::{self, Write};
use std::os::unix::fs::{FileTypeExt, MetadataExt, PermissionsExt};
use std::path::{Path, PathBuf};

/// The largest number of symbolic links followed when resolving an output path (Linux's own).
const MAX_LINKS: usize = 40;

/// What stands at an output path, decided before any work.
#[derive(Clone, Debug, PartialEq, Eq)]
enum Destination {
    /// `-`.
    Stdout,
    /// Nothing yet, or a regular file: replaced atomically. The path has its links resolved.
    Replace(PathBuf),
    /// A FIFO, character device or socket, written in place.
    Stream(PathBuf),
}

/// The identity of a file for "is this the same file": device and inode when it exists, else
/// its resolved path.
#[derive(Clone, Debug, PartialEq, Eq)]
enum Identity {
    Inode(u64, u64),
    Path(PathBuf),
    Stdout,
}

/// The outputs of one run, checked together against its inputs.
pub struct Outputs {
    destinations: Vec<(PathBuf, Destination)>,
}

impl Outputs {
    /// Checks every output in `outputs` (each with the option that names it, for messages)
    /// against `inputs` and against each other. `subcommand` prefixes nothing: the caller does.
    pub fn check(inputs: &[&Path], outputs: &[(&str, &Path)]) -> Result<Outputs, CliError> {
        let mut destinations = Vec::with_capacity(outputs.len());
        let mut identities: Vec<(Identity, &str, &Path)> = Vec::new();
        for &(option, path) in outputs {
            let destination = destination(option, path)?;
            let identity = identity_of(&destination)?;
            if let Some((_, other_option, other)) = identities.iter().find(|(i, ..)| *i == identity)
            {
                return Err(CliError::new(format!(
                    "{option} {} is the same file as {other_option} {}: give each output its own file",
                    path.display(),
                    other.display()
                )));
            }
            if let Identity::Inode(..) = identity {
                for input in inputs {
                    let Ok(metadata) = fs::metadata(input) else {
                        continue; // the read reports it
                    };
                    if identity == Identity::Inode(metadata.dev(), metadata.ino()) {
                        return Err(CliError::new(format!(
                            "{option} {} is the input file {}: writing it would destroy the input; choose another output",
                            path.display(),
                            input.display()
                        )));
                    }
                }
            }
            identities.push((identity, option, path));
            destinations.push((path.to_path_buf(), destination));
        }
        Ok(Outputs { destinations })
    }

    /// Whether an output is stdout, which `--stats` and summaries must then leave alone.
    pub fn any_stdout(&self) -> bool {
        self.destinations
            .iter()
            .any(|(_, d)| *d == Destination::Stdout)
    }

    /// Refuses `--stats` (or any other printing on stdout, named by `what`) with an output on
    /// stdout.
    pub fn check_stdout_free(&self, printing: bool, what: &str) -> Result<(), CliError> {
        if printing && self.any_stdout() {
            Err(CliError::new(format!(
                "{what} prints on stdout, where the output given as - already goes"
            )))
        } else {
            Ok(())
        }
    }

    /// Writes every output's bytes (one `Option` per output, in the order given to
    /// [`Outputs::check`]; `None` writes nothing there): all are staged first, then all put in
    /// place.
    pub fn write_all(&self, contents: &[Option<&[u8]>]) -> Result<(), CliError> {
        let mut staged = Vec::with_capacity(contents.len());
        for ((given, destination), bytes) in self.destinations.iter().zip(contents) {
            if let Some(bytes) = bytes {
                staged.push(stage(given, destination, bytes)?);
            }
        }
        // Renames first: they are the likeliest to succeed, and a stream once written cannot
        // be taken back.
        let (files, streams): (Vec<_>, Vec<_>) = staged
            .into_iter()
            .partition(|item| matches!(item.staging, Staging::File(..)));
        for item in files.into_iter().chain(streams) {
            item.commit()?;
        }
        Ok(())
    }
}

/// Decides what a write to `path` does, and refuses what it cannot be.
fn destination(option: &str, path: &Path) -> Result<Destination, CliError> {
    if path.as_os_str() == "-" {
        return Ok(Destination::Stdout);
    }
    let needs_name = |is: &str| {
        CliError::new(format!(
            "{option} {}: {is} a directory; {option} takes a file name (such as {})",
            path.display(),
            path.join("out.png").display()
        ))
    };
    if path.as_os_str().as_encoded_bytes().ends_with(b"/") {
        let is = if path.is_dir() { "is" } else { "names" };
        return Err(needs_name(is));
    }
    let resolved = resolve_links(path)?;
    match fs::metadata(&resolved) {
        Ok(metadata) => {
            let kind = metadata.file_type();
            if kind.is_dir() {
                Err(needs_name("is"))
            } else if kind.is_file() {
                Ok(Destination::Replace(resolved))
            } else if kind.is_fifo() || kind.is_char_device() || kind.is_socket() {
                Ok(Destination::Stream(resolved))
            } else {
                Err(CliError::new(format!(
                    "{option} {}: is a block device; xbsc writes regular files, FIFOs, character devices, sockets and - (stdout)",
                    path.display()
                )))
            }
        }
        Err(error) if error.kind() == io::ErrorKind::NotFound => {
            let folder = folder_of(&resolved);
            match fs::metadata(&folder) {
                Ok(metadata) if metadata.is_dir() => Ok(Destination::Replace(resolved)),
                Ok(_) => Err(CliError::new(format!(
                    "{option} {}: {} is not a directory",
                    path.display(),
                    folder.display()
                ))),
                Err(_) => Err(CliError::new(format!(
                    "{option} {}: the folder {} does not exist",
                    path.display(),
                    folder.display()
                ))),
            }
        }
        Err(error) => Err(CliError::new(format!(
            "{option} {}: cannot inspect it: {error}",
            path.display()
        ))),
    }
}

/// The folder a file at `path` lives in (`.` for a bare name).
fn folder_of(path: &Path) -> PathBuf {
    match path.parent() {
        Some(parent) if !parent.as_os_str().is_empty() => parent.to_path_buf(),
        _ => PathBuf::from("."),
    }
}

/// `path` with symbolic links at its end followed, even when the last one dangles (the file it
/// names will be created). The folders on the way are left as they are: renaming inside them
/// works through links.
fn resolve_links(path: &Path) -> Result<PathBuf, CliError> {
    let mut current = path.to_path_buf();
    for _ in 0..MAX_LINKS {
        match fs::symlink_metadata(&current) {
            Ok(metadata) if metadata.file_type().is_symlink() => {
                let target = fs::read_link(&current).map_err(|e| {
                    CliError::new(format!("{}: cannot read the link: {e}", current.display()))
                })?;
                current = folder_of(&current).join(target);
            }
            _ => return Ok(current),
        }
    }
    Err(CliError::new(format!(
        "{}: more than {MAX_LINKS} symbolic links in a row (a loop?)",
        path.display()
    )))
}

fn identity_of(destination: &Destination) -> Result<Identity, CliError> {
    let path = match destination {
        Destination::Stdout => return Ok(Identity::Stdout),
        Destination::Replace(path) | Destination::Stream(path) => path,
    };
    match fs::metadata(path) {
        Ok(metadata) => Ok(Identity::Inode(metadata.dev(), metadata.ino())),
        // Not there yet: the same folder (as a file) and the same name.
        Err(_) => {
            let folder = fs::canonicalize(folder_of(path)).map_err(|e| {
                CliError::new(format!(
                    "{}: cannot resolve its folder: {e}",
                    path.display()
                ))
            })?;
            Ok(Identity::Path(
                folder.join(path.file_name().unwrap_or_default()),
            ))
        }
    }
}

/// An output written but not yet in place.
enum Staging<'a> {
    Stdout(&'a [u8]),
    Stream(&'a Path, &'a [u8]),
    File(tempfile::NamedTempFile, &'a Path),
}

struct Staged<'a> {
    given: &'a Path,
    staging: Staging<'a>,
}

fn stage<'a>(
    given: &'a Path,
    destination: &'a Destination,
    bytes: &'a [u8],
) -> Result<Staged<'a>, CliError> {
    let staging = match destination {
        Destination::Stdout => Staging::Stdout(bytes),
        Destination::Stream(path) => Staging::Stream(path, bytes),
        Destination::Replace(path) => {
            let fail = |what: &str, e: io::Error| {
                CliError::new(format!("cannot write {}: {what}: {e}", given.display()))
            };
            // A replaced file keeps its permissions; a new one gets 0666 less the umask, as
            // any program's new file does.
            let mode = fs::metadata(path)
                .map(|m| m.permissions().mode())
                .unwrap_or(0o666);
            let mut file = tempfile::Builder::new()
                .prefix(".xbsc-")
                .suffix(".tmp")
                .permissions(fs::Permissions::from_mode(mode))
                .tempfile_in(folder_of(path))
                .map_err(|e| fail("cannot create a temporary file beside it", e))?;
            file.write_all(bytes).map_err(|e| fail("writing", e))?;
            file.as_file().sync_all().map_err(|e| fail("flushing", e))?;
            Staging::File(file, path)
        }
    };
    Ok(Staged { given, staging })
}

impl Staged<'_> {
    fn commit(self) -> Result<(), CliError> {
        let given = self.given;
        match self.staging {
            Staging::Stdout(bytes) => write_stdout(bytes),
            Staging::Stream(path, bytes) => {
                let result = if fs::metadata(path).is_ok_and(|m| m.file_type().is_socket()) {
                    std::os::unix::net::UnixStream::connect(path)
                        .and_then(|mut socket| socket.write_all(bytes))
                } else {
                    fs::OpenOptions::new()
                        .write(true)
                        .open(path)
                        .and_then(|mut file| file.write_all(bytes).and_then(|()| file.flush()))
                };
                result.map_err(|e| match e.kind() {
                    io::ErrorKind::BrokenPipe => CliError::broken_pipe(),
                    _ => CliError::new(format!("cannot write {}: {e}", given.display())),
                })
            }
            Staging::File(file, path) => file.persist(path).map(drop).map_err(|e| {
                CliError::new(format!(
                    "cannot write {}: renaming the temporary file into place: {}",
                    given.display(),
                    e.error
                ))
            }),
        }
    }
}

/// Writes `bytes` to stdout and flushes: a write error is an error, a closed pipe a quiet end
/// ([`CliError::broken_pipe`]). Every subcommand prints through this, never `println!`, which
/// panics when stdout cannot be written.
pub fn write_stdout(bytes: &[u8]) -> Result<(), CliError> {
    let mut stdout = io::stdout().lock();
    stdout
        .write_all(bytes)
        .and_then(|()| stdout.flush())
        .map_err(|e| match e.kind() {
            io::ErrorKind::BrokenPipe => CliError::broken_pipe(),
            _ => CliError::new(format!("cannot write to stdout: {e}")),
        })
}

/// Prints one line on stdout (see [`write_stdout`]).
pub fn print_line(line: &str) -> Result<(), CliError> {
    let mut text = String::with_capacity(line.len() + 1);
    text.push_str(line);
    text.push('\n');
    write_stdout(text.as_bytes())
}

/// Prints one line on stderr. A warning or error that cannot be written has nowhere else to
/// go, so a failure is ignored rather than a panic (`eprintln!` would panic).
pub fn print_error_line(line: &str) {
    let mut stderr = io::stderr().lock();
    let _ = stderr
        .write_all(line.as_bytes())
        .and_then(|()| stderr.write_all(b"\n"));
}

#[cfg(test)]
mod tests {
    use super::*;

    fn write_one(
        inputs: &[&Path],
        option: &str,
        path: &Path,
        bytes: &[u8],
    ) -> Result<(), CliError> {
        Outputs::check(inputs, &[(option, path)])?.write_all(&[Some(bytes)])
    }

    fn scratch(name: &str) -> tempfile::TempDir {
        tempfile::Builder::new()
            .prefix(&format!("xbsc-output-{name}-"))
            .tempdir()
            .unwrap()
    }

    #[test]
    fn writes_and_replaces_without_leftovers() {
        let directory = scratch("replace");
        let path = directory.path().join("out.bin");
        write_one(&[], "-o", &path, b"first").unwrap();
        write_one(&[], "-o", &path, b"second").unwrap();
        assert_eq!(fs::read(&path).unwrap(), b"second");
        let names: Vec<_> = fs::read_dir(directory.path())
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(names.len(), 1, "left over: {names:?}");
    }

    #[test]
    fn a_replaced_file_keeps_its_permissions() {
        let directory = scratch("mode");
        let path = directory.path().join("out.bin");
        fs::write(&path, b"old").unwrap();
        fs::set_permissions(&path, fs::Permissions::from_mode(0o640)).unwrap();
        write_one(&[], "-o", &path, b"new").unwrap();
        let mode = fs::metadata(&path).unwrap().permissions().mode() & 0o777;
        assert_eq!(mode, 0o640);
    }

    #[test]
    fn missing_folder_is_named() {
        let path = Path::new("no-such-directory-xbsc/out.png");
        let error = write_one(&[], "-o", path, b"x").unwrap_err();
        assert!(
            error
                .to_string()
                .contains("the folder no-such-directory-xbsc does not exist"),
            "{error}"
        );
    }

    #[test]
    fn a_dangling_link_creates_its_target() {
        let directory = scratch("dangling");
        let link = directory.path().join("link.png");
        std::os::unix::fs::symlink("target.png", &link).unwrap();
        write_one(&[], "-o", &link, b"png").unwrap();
        assert!(fs::symlink_metadata(&link)
            .unwrap()
            .file_type()
            .is_symlink());
        assert_eq!(
            fs::read(directory.path().join("target.png")).unwrap(),
            b"png"
        );
    }

    #[test]
    fn a_link_loop_is_an_error() {
        let directory = scratch("loop");
        let a = directory.path().join("a");
        let b = directory.path().join("b");
        std::os::unix::fs::symlink(&b, &a).unwrap();
        std::os::unix::fs::symlink(&a, &b).unwrap();
        let error = write_one(&[], "-o", &a, b"x").unwrap_err();
        assert!(error.to_string().contains("symbolic links"), "{error}");
    }

    #[test]
    fn two_new_outputs_with_the_same_name_are_refused() {
        let directory = scratch("twice");
        let one = directory.path().join("same.png");
        let other = directory.path().join(".").join("same.png");
        let error = Outputs::check(&[], &[("-o", &one), ("--constraints", &other)])
            .err()
            .unwrap();
        assert!(error.to_string().contains("the same file"), "{error}");
    }
}
