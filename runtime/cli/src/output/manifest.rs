//! The manifest a complete run writes last: which files it wrote (with their sizes), when,
//! and with what command line. A directory whose manifest is missing holds no complete run
//! (a failed or killed one removed the old manifest before replacing a file); one whose
//! manifest lists a file of another size holds a file changed since.

use serde::{Deserialize, Serialize};

#[derive(Serialize, Deserialize, Debug, Clone, PartialEq)]
pub struct Manifest {
    /// `excavator <version>`.
    pub tool: String,
    /// The command line, as the tool was started (lossy UTF-8).
    pub command: Vec<String>,
    /// When the run's files were put in place, s since the Unix epoch.
    pub written_unix_s: u64,
    pub files: Vec<Entry>,
}

#[derive(Serialize, Deserialize, Debug, Clone, PartialEq)]
pub struct Entry {
    /// The file's name, in the manifest's directory.
    pub name: String,
    /// What it is: `CSV`, `figure`, `summary`, `candump log`, `DBC`, `events`, ….
    pub what: String,
    pub bytes: u64,
}

/// A manifest larger than this is not one of ours, and is not read.
const MAX_MANIFEST_BYTES: u64 = 1 << 20;

impl Manifest {
    pub fn new(files: Vec<Entry>) -> Manifest {
        Manifest {
            tool: format!("excavator {}", env!("CARGO_PKG_VERSION")),
            command: std::env::args_os().map(|a| a.to_string_lossy().into_owned()).collect(),
            written_unix_s: std::time::SystemTime::now()
                .duration_since(std::time::UNIX_EPOCH)
                .map_or(0, |d| d.as_secs()),
            files,
        }
    }

    pub fn to_text(&self) -> String {
        let mut text = serde_json::to_string_pretty(self).unwrap_or_default();
        text.push('\n');
        text
    }

    /// The manifest at `path`, if it is a regular file of ours that parses; else `None`
    /// (nothing of it is trusted then).
    pub fn read(path: &std::path::Path) -> Option<Manifest> {
        let m = std::fs::symlink_metadata(path).ok()?;
        if !m.is_file() || m.len() > MAX_MANIFEST_BYTES {
            return None;
        }
        serde_json::from_str(&std::fs::read_to_string(path).ok()?).ok()
    }
}
