//! Where the tool's files go, written so that a failed, refused or killed run never leaves
//! new and stale files mixed in a way that looks complete:
//!
//! - every target is checked before the run and again before it is written
//!   ([`target`]): a symbolic link, a directory or a device is refused, never followed,
//!   and nothing is written into /dev, /proc or /sys;
//! - each file is written to a temporary file beside its target, `.<name>.<pid>-<n>.partial`
//!   (a killed run leaves only those), and renamed over it when every file of the run is
//!   complete ([`Outputs::commit`]);
//! - the manifest ([`manifest`]) is removed before the first rename and written last: the
//!   files of the last complete run with their sizes and the command line. Files that the
//!   previous manifest listed and this run did not write (the figures of a run before one
//!   with `--no-plots`) are removed with it.
//!
//! Files are not synced to the disk before the rename: a killed process is covered, a
//! power cut is not.

pub mod failure;
pub mod log;
pub mod manifest;
pub mod target;

use std::fs::File;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};

use crate::Failure;
pub use failure::{open_failure, reason, write_failure};
use manifest::{Entry, Manifest};

/// The name of an output directory's manifest.
pub const MANIFEST: &str = "manifest.json";

/// One file written to its temporary name, not yet in place.
struct Staged {
    name: String,
    what: String,
    temp: PathBuf,
}

/// The files of one run in one directory, staged until [`Outputs::commit`]; whatever is
/// not committed is removed when this is dropped (a refused or failed run leaves nothing).
pub struct Outputs {
    dir: PathBuf,
    manifest: String,
    staged: Vec<Staged>,
    /// The directories created for the run, deepest first: removed again (each only if
    /// empty) if the run leaves nothing in them.
    created: Vec<PathBuf>,
}

static SERIAL: AtomicUsize = AtomicUsize::new(0);

impl Outputs {
    /// The files of `--out DIR` (created with its parents at the first file), with
    /// `manifest.json`. Nothing is created here.
    pub fn in_dir(dir: &Path) -> Result<Outputs, Failure> {
        target::check_dir(dir)?;
        Ok(Outputs { dir: dir.to_path_buf(), manifest: MANIFEST.to_owned(), staged: Vec::new(), created: Vec::new() })
    }

    /// The files of `<parent>/<sub>` (compare's `compare-<task>`): `sub` must not be a link.
    pub fn in_subdir(parent: &Path, sub: &str) -> Result<Outputs, Failure> {
        let dir = parent.join(sub);
        if target::found(&dir).ok() == Some(target::Found::Link) {
            return Err(Failure::Usage(format!(
                "{}: is a symbolic link, and nothing is written through one (remove it, or choose another --out)",
                dir.display()
            )));
        }
        Outputs::in_dir(&dir)
    }

    /// Files beside `<dir>/<manifest>`, with a manifest of another name (`<log>.manifest`).
    fn with_manifest(dir: &Path, manifest: String) -> Result<Outputs, Failure> {
        target::check_dir(dir)?;
        Ok(Outputs { dir: dir.to_path_buf(), manifest, staged: Vec::new(), created: Vec::new() })
    }

    pub fn path(&self, name: &str) -> PathBuf {
        self.dir.join(name)
    }

    /// Refuses `name` now if it could not be written (before a long run, not after it).
    pub fn check(&self, name: &str, what: &str) -> Result<(), Failure> {
        target::check_file(&self.path(name), what)
    }

    fn ensure_dir(&mut self) -> Result<(), Failure> {
        if !self.dir.as_os_str().is_empty() && !self.dir.exists() {
            let missing = self.dir.ancestors().take_while(|a| !a.as_os_str().is_empty() && !a.exists());
            self.created = missing.map(Path::to_path_buf).collect();
            std::fs::create_dir_all(&self.dir).map_err(|e| open_failure(&self.dir, "output directory", &e))?;
        }
        Ok(())
    }

    /// A temporary file for `name`, to be written by the caller (a log streamed during the
    /// run) and put in place by [`Outputs::commit`].
    pub fn create(&mut self, name: &str, what: &str) -> Result<File, Failure> {
        self.check(name, what)?;
        if !self.manifest.is_empty() {
            self.check(&self.manifest, "manifest")?;
        }
        self.ensure_dir()?;
        let pid = std::process::id();
        let temp = self.path(&format!(".{name}.{pid}-{}.partial", SERIAL.fetch_add(1, Ordering::Relaxed)));
        let file = File::options()
            .write(true)
            .create_new(true)
            .open(&temp)
            .map_err(|e| open_failure(&self.path(name), what, &e))?;
        self.staged.push(Staged { name: name.to_owned(), what: what.to_owned(), temp });
        Ok(file)
    }

    /// Writes `name` through `write` (buffered) to its temporary file; its final path.
    pub fn write_with(
        &mut self,
        name: &str,
        what: &str,
        write: impl FnOnce(&mut dyn Write) -> std::io::Result<()>,
    ) -> Result<PathBuf, Failure> {
        let mut w = std::io::BufWriter::new(self.create(name, what)?);
        write(&mut w).and_then(|()| w.flush()).map_err(|e| write_failure(&self.path(name), what, &e))?;
        Ok(self.path(name))
    }

    pub fn write(&mut self, name: &str, what: &str, bytes: &[u8]) -> Result<PathBuf, Failure> {
        self.write_with(name, what, |w| w.write_all(bytes))
    }

    /// Puts every staged file in place, in order, and the manifest last; the paths of the
    /// files (without the manifest).
    pub fn commit(mut self) -> Result<Vec<PathBuf>, Failure> {
        let manifest_path = self.path(&self.manifest);
        for s in &self.staged {
            self.check(&s.name, &s.what)?;
        }
        self.check(&self.manifest, "manifest")?;
        let old = Manifest::read(&manifest_path);
        remove_if_file(&manifest_path).map_err(|e| write_failure(&manifest_path, "manifest", &e))?;
        let mut entries = Vec::new();
        let mut written = Vec::new();
        while !self.staged.is_empty() {
            // Taken off the list only once in place: on an error, Drop removes the rest.
            let s = &self.staged[0];
            let path = self.path(&s.name);
            let bytes = std::fs::metadata(&s.temp).map(|m| m.len()).unwrap_or(0);
            keep_permissions(&path, &s.temp);
            std::fs::rename(&s.temp, &path).map_err(|e| write_failure(&path, &s.what, &e))?;
            let s = self.staged.remove(0);
            entries.push(Entry { name: s.name, what: s.what, bytes });
            written.push(path);
        }
        // The previous run's files that this one did not replace are stale: they go.
        for stale in old.iter().flat_map(|m| &m.files) {
            let plain = !stale.name.contains('/') && !stale.name.starts_with('.');
            if plain && stale.name != self.manifest && !entries.iter().any(|e| e.name == stale.name) {
                let _ = remove_if_file(&self.path(&stale.name));
            }
        }
        let text = Manifest::new(entries).to_text();
        let name = self.manifest.clone();
        self.write(&name, "manifest", text.as_bytes())?;
        let s = self.staged.pop().ok_or_else(|| Failure::Internal("the manifest was not staged".into()))?;
        std::fs::rename(&s.temp, &manifest_path).map_err(|e| {
            let _ = std::fs::remove_file(&s.temp);
            write_failure(&manifest_path, "manifest", &e)
        })?;
        self.created.clear();
        Ok(written)
    }
}

impl Drop for Outputs {
    fn drop(&mut self) {
        for s in &self.staged {
            let _ = std::fs::remove_file(&s.temp);
        }
        // Only if empty: nothing of anyone else's is removed.
        for dir in &self.created {
            let _ = std::fs::remove_dir(dir);
        }
    }
}

/// Removes `path` if it is a regular file (not a link, a directory or a device).
fn remove_if_file(path: &Path) -> std::io::Result<()> {
    match target::found(path)? {
        target::Found::File => std::fs::remove_file(path),
        _ => Ok(()),
    }
}

/// A file replaced keeps its permissions (an executable script, a private log).
fn keep_permissions(target: &Path, temp: &Path) {
    if let Ok(m) = std::fs::symlink_metadata(target)
        && m.is_file()
    {
        let _ = std::fs::set_permissions(temp, m.permissions());
    }
}

/// Writes `bytes` to `path` through a temporary file beside it and a rename (one file of a
/// tree, such as `excavator new`'s); `path` is checked first.
pub fn replace_file(path: &Path, what: &str, bytes: &[u8]) -> Result<(), Failure> {
    let (dir, name) = match (path.parent(), path.file_name()) {
        (Some(d), Some(n)) => (if d.as_os_str().is_empty() { Path::new(".") } else { d }, n.to_string_lossy()),
        _ => return Err(Failure::Internal(format!("{}: not a file path", path.display()))),
    };
    std::fs::create_dir_all(dir).map_err(|e| open_failure(dir, what, &e))?;
    let mut one = Outputs { dir: dir.to_path_buf(), manifest: String::new(), staged: Vec::new(), created: Vec::new() };
    one.write(&name, what, bytes)?;
    let s = one.staged.pop().ok_or_else(|| Failure::Internal("nothing was staged".into()))?;
    target::check_file(path, what)?;
    keep_permissions(path, &s.temp);
    std::fs::rename(&s.temp, path).map_err(|e| {
        let _ = std::fs::remove_file(&s.temp);
        write_failure(path, what, &e)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("excavator-outputs-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        dir
    }

    fn names(dir: &Path) -> Vec<String> {
        let mut n: Vec<String> = std::fs::read_dir(dir)
            .map(|r| r.filter_map(Result::ok).map(|e| e.file_name().to_string_lossy().into_owned()).collect())
            .unwrap_or_default();
        n.sort();
        n
    }

    #[test]
    fn outputs_nothing_is_in_place_before_the_commit_and_a_dropped_run_leaves_nothing() {
        let dir = scratch("dropped");
        let mut out = Outputs::in_dir(&dir.join("a/b")).unwrap_or_else(|_| panic!("refused"));
        out.write("simulation.csv", "CSV", b"x\n").unwrap_or_else(|_| panic!("not written"));
        assert!(!dir.join("a/b/simulation.csv").exists(), "in place before the commit");
        assert_eq!(names(&dir.join("a/b")).len(), 1, "one temporary file");
        drop(out);
        assert!(!dir.join("a").exists(), "the directories made for the run are gone again");
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn outputs_the_commit_replaces_files_keeps_their_mode_and_drops_stale_ones() {
        use std::os::unix::fs::PermissionsExt;
        let dir = scratch("commit");
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(dir.join("summary.txt"), "old").unwrap();
        std::fs::set_permissions(dir.join("summary.txt"), std::fs::Permissions::from_mode(0o600)).unwrap();
        std::fs::write(dir.join("old.png"), "old").unwrap();
        let old = Manifest::new(vec![Entry { name: "old.png".into(), what: "figure".into(), bytes: 3 }]);
        std::fs::write(dir.join(MANIFEST), old.to_text()).unwrap();
        let mut out = Outputs::in_dir(&dir).unwrap_or_else(|_| panic!("refused"));
        out.write("summary.txt", "summary", b"new\n").unwrap_or_else(|_| panic!("not written"));
        let written = out.commit().unwrap_or_else(|_| panic!("not committed"));
        assert_eq!(written, vec![dir.join("summary.txt")]);
        assert_eq!(names(&dir), vec![MANIFEST.to_owned(), "summary.txt".to_owned()]);
        assert_eq!(std::fs::read_to_string(dir.join("summary.txt")).unwrap(), "new\n");
        assert_eq!(std::fs::metadata(dir.join("summary.txt")).unwrap().permissions().mode() & 0o777, 0o600);
        let m = Manifest::read(&dir.join(MANIFEST)).unwrap();
        assert_eq!(m.files, vec![Entry { name: "summary.txt".into(), what: "summary".into(), bytes: 4 }]);
        let _ = std::fs::remove_dir_all(&dir);
    }
}
