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
pub fn read_source(path: &Path, display: &str) -> Result<SourceFile, Diagnostic> {
    let meta = std::fs::metadata(path).map_err(|e| file_error(display, format!("cannot read the file: {e}")))?;
    if meta.is_dir() {
        return Err(file_error(display, "is a directory, not a file".into()));
    }
    if meta.len() > MAX_FILE_BYTES {
        return Err(file_error(
            display,
            format!("the file is {} bytes; a spec file may have at most {MAX_FILE_BYTES} bytes", meta.len()),
        ));
    }
    let bytes = std::fs::read(path).map_err(|e| file_error(display, format!("cannot read the file: {e}")))?;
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
