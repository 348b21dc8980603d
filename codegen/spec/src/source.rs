//! Reading spec and URDF files with the limits a build tool needs: no panic and no
//! unbounded work on a hostile file.

use std::path::{Path, PathBuf};

use crate::diagnostics::{Diagnostic, Location};

/// The largest file the tool reads. A real machine spec is a few kilobytes; anything this
/// large is a mistake (or an attack on the proc-macro at build time).
pub const MAX_FILE_BYTES: u64 = 4 * 1024 * 1024;

/// A file read into memory.
#[derive(Clone, Debug)]
pub struct SourceFile {
    /// The name used in diagnostics (as the user wrote it).
    pub display: String,
    /// The path it was read from.
    pub path: PathBuf,
    pub text: String,
}

impl SourceFile {
    /// A source that did not come from disk (tests, fuzzing, the built-in spec).
    pub fn in_memory(display: impl Into<String>, path: impl Into<PathBuf>, text: impl Into<String>) -> Self {
        SourceFile { display: display.into(), path: path.into(), text: text.into() }
    }

    pub fn error(&self, location: Location, path: impl Into<String>, message: impl Into<String>) -> Diagnostic {
        Diagnostic { file: self.display.clone(), location, path: path.into(), message: message.into() }
    }
}

fn file_error(display: &str, message: String) -> Diagnostic {
    Diagnostic { file: display.to_owned(), location: Location::START, path: String::new(), message }
}

/// Reads `path` as UTF-8 text; `display` is the name diagnostics use.
///
/// Only regular files are read: a device (`/dev/zero`) never ends and a FIFO blocks until
/// someone writes, and neither has a size to check first. The read itself stops one byte past
/// the limit, so a file that grows after the check cannot make it unbounded either.
pub fn read_source(path: &Path, display: &str) -> Result<SourceFile, Diagnostic> {
    use std::io::Read;
    let meta = std::fs::metadata(path).map_err(|e| file_error(display, format!("cannot read the file: {e}")))?;
    if meta.is_dir() {
        return Err(file_error(display, "is a directory, not a file".into()));
    }
    if !meta.is_file() {
        return Err(file_error(
            display,
            "is not a regular file (a device, a pipe or a socket), so it has no end to read to: give a spec file"
                .into(),
        ));
    }
    if meta.len() > MAX_FILE_BYTES {
        return Err(file_error(
            display,
            format!("the file is {} bytes; a spec file may have at most {MAX_FILE_BYTES} bytes", meta.len()),
        ));
    }
    let file = std::fs::File::open(path).map_err(|e| file_error(display, format!("cannot read the file: {e}")))?;
    let mut bytes = Vec::new();
    file.take(MAX_FILE_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| file_error(display, format!("cannot read the file: {e}")))?;
    source_from_bytes(display, path, bytes)
}

/// Checks size and encoding of bytes that came from anywhere.
pub fn source_from_bytes(display: &str, path: &Path, bytes: Vec<u8>) -> Result<SourceFile, Diagnostic> {
    if bytes.len() as u64 > MAX_FILE_BYTES {
        return Err(file_error(
            display,
            format!("the file is {} bytes; a spec file may have at most {MAX_FILE_BYTES} bytes", bytes.len()),
        ));
    }
    match String::from_utf8(bytes) {
        Ok(text) => Ok(SourceFile { display: display.to_owned(), path: path.to_owned(), text }),
        Err(e) => {
            let valid = e.utf8_error().valid_up_to();
            let bytes = e.as_bytes();
            let prefix = String::from_utf8_lossy(&bytes[..valid]);
            let location = Location::of_offset(&prefix, valid);
            Err(Diagnostic {
                file: display.to_owned(),
                location,
                path: String::new(),
                message: format!(
                    "the file is not UTF-8 text (invalid byte 0x{:02x} at byte offset {valid})",
                    bytes[valid]
                ),
            })
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[cfg(unix)]
    #[test]
    fn devices_and_pipes_are_refused_before_they_are_read() {
        let e = read_source(Path::new("/dev/zero"), "/dev/zero").err().map(|d| d.message).unwrap_or_default();
        assert!(e.starts_with("is not a regular file"), "{e}");
        let dir = std::env::temp_dir().join(format!("excavator-fifo-{}", std::process::id()));
        let _ = std::fs::create_dir_all(&dir);
        let fifo = dir.join("spec.yaml");
        let made = std::process::Command::new("mkfifo").arg(&fifo).status().is_ok_and(|s| s.success());
        if made {
            // Opening a FIFO to read would block until a writer came; it is never opened.
            let e = read_source(&fifo, "spec.yaml").err().map(|d| d.message).unwrap_or_default();
            assert!(e.starts_with("is not a regular file"), "{e}");
        }
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn a_directory_and_a_missing_file_are_errors() {
        let e = read_source(&std::env::temp_dir(), "tmp").err().map(|d| d.message).unwrap_or_default();
        assert_eq!(e, "is a directory, not a file");
        let missing = Path::new("/nonexistent-excavator-dir/spec.yaml");
        let e = read_source(missing, "spec.yaml").err().map(|d| d.message).unwrap_or_default();
        assert!(e.starts_with("cannot read the file:"), "{e}");
    }
}
