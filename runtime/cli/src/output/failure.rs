//! A failed write, as the command line reports it, decided in one place: a full disk (or a
//! quota, or a file-size limit) is the run's failure, exit 1, saying "no space left"; a
//! target that cannot even be opened (a missing directory, no permission, a read-only file
//! system) is a bad argument, exit 2.

use std::io;
use std::path::Path;

use crate::Failure;

/// What went wrong, in the words a user acts on.
pub fn reason(e: &io::Error) -> String {
    match e.kind() {
        io::ErrorKind::StorageFull => "no space left on device".to_owned(),
        io::ErrorKind::QuotaExceeded => "disk quota exceeded (no space left for this user)".to_owned(),
        io::ErrorKind::FileTooLarge => "file too large (the file system's or the process's file-size limit)".to_owned(),
        _ => e.to_string(),
    }
}

/// Whether `e` means the disk cannot take more, whatever was being done.
fn out_of_space(e: &io::Error) -> bool {
    matches!(e.kind(), io::ErrorKind::StorageFull | io::ErrorKind::QuotaExceeded | io::ErrorKind::FileTooLarge)
}

/// `path` could not be created or opened for writing.
pub fn open_failure(path: &Path, what: &str, e: &io::Error) -> Failure {
    let text = format!("{}: cannot write the {what}: {}", path.display(), reason(e));
    if out_of_space(e) { Failure::Run(text) } else { Failure::Usage(text) }
}

/// Writing `path` failed after it was opened: never a usage error.
pub fn write_failure(path: &Path, what: &str, e: &io::Error) -> Failure {
    Failure::Run(format!("{}: cannot write the {what}: {}", path.display(), reason(e)))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn code(f: &Failure) -> (u8, String) {
        match f {
            Failure::Usage(m) => (2, m.clone()),
            Failure::Run(m) => (1, m.clone()),
            _ => (0, String::new()),
        }
    }

    #[test]
    fn outputs_a_full_disk_is_exit_1_and_says_no_space_left() {
        let path = Path::new("out/simulation.csv");
        let enospc = io::Error::from_raw_os_error(28);
        assert_eq!(enospc.kind(), io::ErrorKind::StorageFull);
        for f in [open_failure(path, "CSV", &enospc), write_failure(path, "CSV", &enospc)] {
            assert_eq!(code(&f), (1, "out/simulation.csv: cannot write the CSV: no space left on device".into()));
        }
        let quota = io::Error::from(io::ErrorKind::QuotaExceeded);
        assert_eq!(code(&open_failure(path, "CSV", &quota)).0, 1);
        assert!(code(&write_failure(path, "CSV", &quota)).1.contains("no space left"));
    }

    #[test]
    fn outputs_a_path_that_cannot_be_opened_is_a_usage_error() {
        let path = Path::new("/no/such/dir/x.log");
        for kind in [io::ErrorKind::NotFound, io::ErrorKind::PermissionDenied, io::ErrorKind::ReadOnlyFilesystem] {
            let f = open_failure(path, "candump log", &io::Error::from(kind));
            assert_eq!(code(&f).0, 2, "{kind:?}");
        }
        // The same error while writing is the run's failure, not the command line's.
        assert_eq!(code(&write_failure(path, "log", &io::Error::from(io::ErrorKind::PermissionDenied))).0, 1);
    }
}
