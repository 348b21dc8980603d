//! What may be written where: a target is a regular file or nothing yet, never a symbolic
//! link (a link planted in the output directory is refused, not followed), a directory, a
//! device, a pipe or a socket; and no file of ours lands in /dev, /proc or /sys.

use std::io;
use std::path::{Path, PathBuf};

use crate::Failure;

/// What is at a path, without following a link there.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Found {
    Nothing,
    File,
    Directory,
    Link,
    /// A character device (`/dev/null`, `/dev/full`, a terminal).
    Device,
    /// A block device, a pipe or a socket.
    Special,
}

pub fn found(path: &Path) -> io::Result<Found> {
    use std::os::unix::fs::FileTypeExt;
    match std::fs::symlink_metadata(path) {
        Err(e) if e.kind() == io::ErrorKind::NotFound => Ok(Found::Nothing),
        Err(e) => Err(e),
        Ok(m) => {
            let t = m.file_type();
            Ok(if t.is_symlink() {
                Found::Link
            } else if t.is_dir() {
                Found::Directory
            } else if t.is_file() {
                Found::File
            } else if t.is_char_device() {
                Found::Device
            } else {
                Found::Special
            })
        }
    }
}

/// Refuses `path` unless it is a regular file or absent.
pub fn check_file(path: &Path, what: &str) -> Result<(), Failure> {
    let at = |why: &str| Failure::Usage(format!("{}: {why}; the {what} is not written", path.display()));
    match found(path) {
        Ok(Found::Nothing | Found::File) => Ok(()),
        Ok(Found::Link) => {
            Err(at("is a symbolic link, and nothing is written through one (remove it, or write elsewhere)"))
        }
        Ok(Found::Directory) => Err(at("is a directory")),
        Ok(Found::Device | Found::Special) => Err(at("is not a regular file (a device, a pipe or a socket)")),
        Err(e) => Err(at(&format!("cannot be inspected: {e}"))),
    }
}

/// The directories the kernel makes up (devices, processes, its own settings): never an
/// output directory.
const SYSTEM_DIRECTORIES: [&str; 3] = ["/dev", "/proc", "/sys"];

/// Refuses an output directory that is, or is inside, a system directory; `dir` need not
/// exist yet (its nearest existing ancestor is what counts).
pub fn check_dir(dir: &Path) -> Result<(), Failure> {
    let existing = dir.ancestors().find(|a| a.as_os_str().is_empty() || a.exists()).unwrap_or(dir);
    let existing = if existing.as_os_str().is_empty() { Path::new(".") } else { existing };
    let real = std::fs::canonicalize(existing).unwrap_or_else(|_| existing.to_path_buf());
    if SYSTEM_DIRECTORIES.iter().any(|s| real.starts_with(s)) {
        let system = SYSTEM_DIRECTORIES.iter().find(|s| real.starts_with(s)).unwrap_or(&"/dev");
        return Err(Failure::Usage(format!(
            "{}: is inside {system}, where the kernel keeps its devices and settings; no output file is written there",
            dir.display(),
        )));
    }
    match found(dir) {
        Ok(Found::Nothing | Found::Directory) => Ok(()),
        // A link the user named as the directory is followed: it is theirs, not planted.
        Ok(Found::Link) if dir.is_dir() => Ok(()),
        Ok(_) => Err(Failure::Usage(format!(
            "{}: cannot create the output directory: something that is not a directory is there",
            dir.display()
        ))),
        Err(e) => Err(Failure::Usage(format!("{}: cannot be inspected: {e}", dir.display()))),
    }
}

/// `root/relative` after checking every component below `root`: each directory that
/// exists is a real directory (not a link out of the tree), the file itself a regular file
/// or absent. `relative` is a plain relative path (no `..`).
pub fn check_below(root: &Path, relative: &str, what: &str) -> Result<PathBuf, Failure> {
    let rel = Path::new(relative);
    if rel.is_absolute() || rel.components().any(|c| !matches!(c, std::path::Component::Normal(_))) {
        return Err(Failure::Internal(format!("{relative}: not a plain relative path")));
    }
    let mut at = root.to_path_buf();
    let parts: Vec<_> = rel.components().collect();
    for (k, part) in parts.iter().enumerate() {
        at.push(part);
        if k + 1 == parts.len() {
            check_file(&at, what)?;
        } else {
            match found(&at) {
                Ok(Found::Nothing | Found::Directory) => {}
                Ok(Found::Link) => {
                    return Err(Failure::Usage(format!(
                        "{}: is a symbolic link, and nothing is written through one (remove it); the {what} is not written",
                        at.display()
                    )));
                }
                Ok(_) => return Err(Failure::Usage(format!("{}: is not a directory", at.display()))),
                Err(e) => return Err(Failure::Usage(format!("{}: cannot be inspected: {e}", at.display()))),
            }
        }
    }
    Ok(at)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("excavator-target-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        dir
    }

    #[test]
    fn outputs_links_directories_and_devices_are_refused_files_and_nothing_are_not() {
        let dir = scratch("kinds");
        std::fs::write(dir.join("file"), "x").unwrap();
        std::os::unix::fs::symlink("/etc/hostname", dir.join("link")).unwrap();
        std::os::unix::fs::symlink(dir.join("nowhere"), dir.join("dangling")).unwrap();
        assert!(check_file(&dir.join("file"), "CSV").is_ok());
        assert!(check_file(&dir.join("new"), "CSV").is_ok());
        for bad in ["link", "dangling"] {
            let Err(Failure::Usage(m)) = check_file(&dir.join(bad), "CSV") else { panic!("{bad} accepted") };
            assert!(m.contains("is a symbolic link"), "{m}");
        }
        assert!(check_file(&dir, "CSV").is_err());
        assert!(check_file(Path::new("/dev/null"), "CSV").is_err());
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn outputs_no_output_directory_in_dev_proc_or_sys() {
        for d in ["/dev", "/dev/shm/x", "/proc/self", "/sys/kernel/new"] {
            assert!(check_dir(Path::new(d)).is_err(), "{d}");
        }
        let dir = scratch("dirs");
        assert!(check_dir(&dir.join("a/b")).is_ok());
        std::os::unix::fs::symlink("/dev", dir.join("devlink")).unwrap();
        assert!(check_dir(&dir.join("devlink")).is_err(), "a link into /dev is /dev");
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn outputs_a_link_inside_the_tree_is_never_followed() {
        let dir = scratch("tree");
        let elsewhere = scratch("tree-elsewhere");
        std::fs::create_dir_all(dir.join("generated")).unwrap();
        std::os::unix::fs::symlink(&elsewhere, dir.join("generated/digger")).unwrap();
        let Err(Failure::Usage(m)) = check_below(&dir, "generated/digger/src/lib.rs", "crate") else {
            panic!("a link in the tree was accepted")
        };
        assert!(m.contains("generated/digger: is a symbolic link"), "{m}");
        assert_eq!(
            check_below(&dir, "generated/other/src/lib.rs", "crate").ok(),
            Some(dir.join("generated/other/src/lib.rs"))
        );
        assert!(check_below(&dir, "../x", "crate").is_err());
        let _ = std::fs::remove_dir_all(&dir);
        let _ = std::fs::remove_dir_all(&elsewhere);
    }
}
