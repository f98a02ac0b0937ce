//! Reading and writing files for the subcommands, with messages that name the file.

use super::CliError;
use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};

/// Reads a whole file as UTF-8 text.
pub fn read_text(path: &Path) -> Result<String, CliError> {
    fs::read_to_string(path)
        .map_err(|e| CliError::new(format!("cannot read {}: {e}", path.display())))
}

/// Writes `bytes` to `path` so that no reader ever sees a half-written file: the bytes go to a
/// temporary file in the same directory, which is flushed to disk and then renamed over `path`
/// (an atomic replacement on one file system). On failure the temporary file is removed.
pub fn write_atomically(path: &Path, bytes: &[u8]) -> Result<(), CliError> {
    let fail = |what: &str, e: std::io::Error| {
        CliError::new(format!("cannot write {}: {what}: {e}", path.display()))
    };
    let file_name = path.file_name().ok_or_else(|| {
        CliError::new(format!("cannot write {}: not a file name", path.display()))
    })?;
    let directory = match path.parent() {
        Some(parent) if !parent.as_os_str().is_empty() => parent.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let mut temporary_name = std::ffi::OsString::from(".");
    temporary_name.push(file_name);
    temporary_name.push(format!(".{}.tmp", std::process::id()));
    let temporary = directory.join(temporary_name);
    let result = (|| {
        let mut file =
            fs::File::create(&temporary).map_err(|e| fail("cannot create a temporary file", e))?;
        file.write_all(bytes).map_err(|e| fail("writing", e))?;
        file.sync_all().map_err(|e| fail("flushing", e))?;
        fs::rename(&temporary, path).map_err(|e| fail("renaming the temporary file", e))
    })();
    if result.is_err() {
        let _ = fs::remove_file(&temporary);
    }
    result
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn writes_and_replaces_without_leftovers() {
        let directory =
            std::env::temp_dir().join(format!("xbsc-files-test-{}", std::process::id()));
        fs::create_dir_all(&directory).unwrap();
        let path = directory.join("out.bin");
        write_atomically(&path, b"first").unwrap();
        write_atomically(&path, b"second").unwrap();
        assert_eq!(fs::read(&path).unwrap(), b"second");
        let names: Vec<_> = fs::read_dir(&directory)
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(names.len(), 1, "left over: {names:?}");
        fs::remove_dir_all(&directory).unwrap();
    }

    #[test]
    fn missing_directory_is_named() {
        let path = Path::new("no-such-directory-xbsc/out.png");
        let error = write_atomically(path, b"x").unwrap_err();
        assert!(
            error.to_string().contains("no-such-directory-xbsc/out.png"),
            "{error}"
        );
    }
}
