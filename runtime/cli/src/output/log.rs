//! A run's candump log and the files beside it: `<log>.dbc`, `<log>.events` and, last,
//! `<log>.manifest`, staged and put in place together ([`super::Outputs`]), so that a
//! refused or failed run leaves an existing log and its side files as they were.
//!
//! A log that is a character device (`--log /dev/null`) is written straight to it, and no
//! side file is written beside a device: there is no directory of the user's there.

use std::fs::File;
use std::io::Write;
use std::path::{Path, PathBuf};

use excavator_can::record::EventSink;

use super::Outputs;
use super::target::{self, Found};
use crate::Failure;

pub enum LogFiles {
    /// A regular file (or none yet): the log and its side files.
    Files { outputs: Outputs, name: String },
    /// A character device: the log only.
    Device { path: PathBuf },
}

impl LogFiles {
    /// Checks the log and its side files before anything runs or is written.
    pub fn new(log: &Path) -> Result<LogFiles, Failure> {
        if target::found(log).ok() == Some(Found::Device) {
            return Ok(LogFiles::Device { path: log.to_path_buf() });
        }
        let name = log
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .ok_or_else(|| Failure::Usage(format!("--log {}: not a file name", log.display())))?;
        // The log's own directory, as named (empty for the current one).
        let dir = log.parent().unwrap_or(Path::new(""));
        if !dir.as_os_str().is_empty() && !dir.is_dir() {
            return Err(Failure::Usage(format!(
                "{}: cannot write the candump log: its directory {} does not exist",
                log.display(),
                dir.display()
            )));
        }
        let outputs = Outputs::with_manifest(dir, format!("{name}.manifest"))?;
        outputs.check(&name, "candump log")?;
        for (ext, what) in [("dbc", "DBC"), ("events", "events"), ("manifest", "manifest")] {
            outputs.check(&format!("{name}.{ext}"), what)?;
        }
        Ok(LogFiles::Files { outputs, name })
    }

    /// Where the frames go during the run (a temporary file until the commit).
    pub fn open_log(&mut self) -> Result<Box<dyn Write + Send>, Failure> {
        match self {
            LogFiles::Files { outputs, name } => Ok(Box::new(outputs.create(&name.clone(), "candump log")?)),
            LogFiles::Device { path } => {
                let file = File::options()
                    .write(true)
                    .open(&path)
                    .map_err(|e| super::open_failure(path, "candump log", &e))?;
                Ok(Box::new(file))
            }
        }
    }

    /// Where the events go as they happen; none beside a device.
    pub fn open_events(&mut self) -> Result<Option<EventSink>, Failure> {
        match self {
            LogFiles::Files { outputs, name } => {
                let file = outputs.create(&format!("{name}.events"), "events")?;
                Ok(Some(EventSink::new(Box::new(file))))
            }
            LogFiles::Device { .. } => Ok(None),
        }
    }

    /// Writes `<log>.<ext>`; nothing beside a device.
    pub fn write_side(&mut self, ext: &str, what: &str, text: &str) -> Result<(), Failure> {
        match self {
            LogFiles::Files { outputs, name } => {
                outputs.write(&format!("{name}.{ext}"), what, text.as_bytes()).map(drop)
            }
            LogFiles::Device { .. } => Ok(()),
        }
    }

    /// The path of the log as the user named it, and of a side file.
    pub fn log_path(&self) -> PathBuf {
        match self {
            LogFiles::Files { outputs, name } => outputs.path(name),
            LogFiles::Device { path } => path.clone(),
        }
    }

    /// Puts the log and its side files in place, the manifest last; what to tell the user.
    pub fn commit(self) -> Result<String, Failure> {
        match self {
            LogFiles::Files { outputs, name } => {
                let manifest = outputs.path(&format!("{name}.manifest"));
                let mut text = String::new();
                for path in outputs.commit()? {
                    text.push_str(&format!("wrote {}\n", path.display()));
                }
                text.push_str(&format!("wrote {} (what the run wrote)\n", manifest.display()));
                Ok(text)
            }
            LogFiles::Device { path } => Ok(format!(
                "wrote the candump log to {}; no .dbc, .events or manifest beside a device\n",
                path.display()
            )),
        }
    }
}

/// A default log name no other run has: `excavator-<command>-<unix time>-<pid>.log`, with
/// `-2`, `-3`, … if that (or a side file of it) is there already — two runs started in the
/// same second differ by their process ids.
pub fn default_log(command: &str, unix_s: u64) -> PathBuf {
    let pid = std::process::id();
    let taken = |p: &Path| {
        ["", ".dbc", ".events", ".manifest"].iter().any(|ext| {
            let mut s = p.as_os_str().to_owned();
            s.push(ext);
            target::found(Path::new(&s)).map_or(true, |f| f != Found::Nothing)
        })
    };
    let first = PathBuf::from(format!("excavator-{command}-{unix_s}-{pid}.log"));
    if !taken(&first) {
        return first;
    }
    (2..)
        .map(|k| PathBuf::from(format!("excavator-{command}-{unix_s}-{pid}-{k}.log")))
        .find(|p| !taken(p))
        .unwrap_or(first)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn outputs_default_log_names_carry_the_process_id() {
        let a = default_log("run", 1_700_000_000);
        assert!(a.display().to_string().starts_with("excavator-run-1700000000-"), "{}", a.display());
        assert!(a.display().to_string().contains(&std::process::id().to_string()));
    }

    #[test]
    fn outputs_a_device_log_has_no_side_files() {
        let mut log = LogFiles::new(Path::new("/dev/null")).unwrap_or_else(|_| panic!("/dev/null refused"));
        assert!(matches!(log, LogFiles::Device { .. }));
        assert!(log.open_events().ok().flatten().is_none());
        assert!(log.write_side("dbc", "DBC", "x").is_ok());
        assert!(!Path::new("/dev/null.dbc").exists());
    }
}
