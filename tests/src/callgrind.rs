//! Instruction counts under callgrind, for the benchmarks whose wall-clock times this noisy
//! machine moves by tens of percent: a count is the same on every run.

use std::process::Command;

/// Instructions executed by this executable run again with `args` under callgrind (it
/// needs valgrind on the PATH), all threads together.
pub fn instructions_of_self(args: &[&str]) -> Result<u64, String> {
    Ok(instructions_by_thread_of_self(args)?.iter().sum())
}

/// [`instructions_of_self`] per thread, in the order the threads started (the main thread
/// first).
pub fn instructions_by_thread_of_self(args: &[&str]) -> Result<Vec<u64>, String> {
    let exe = std::env::current_exe().map_err(|e| e.to_string())?;
    let dir = std::env::temp_dir().join(format!("callgrind-{}", std::process::id()));
    std::fs::create_dir_all(&dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
    let out = Command::new("valgrind")
        .args(["--tool=callgrind", "--separate-threads=yes"])
        .arg(format!("--callgrind-out-file={}", dir.join("out").display()))
        .arg(exe)
        .args(args)
        .output()
        .map_err(|e| format!("cannot run valgrind: {e}"))?;
    let counts = thread_totals(&dir);
    let _ = std::fs::remove_dir_all(&dir);
    match counts {
        Ok(c) if !c.is_empty() => Ok(c),
        Ok(_) => Err(format!("valgrind wrote no profile:\n{}", String::from_utf8_lossy(&out.stderr))),
        Err(e) => Err(e),
    }
}

/// The `summary:` line of each per-thread profile `out-NN` in `dir`, by thread number.
fn thread_totals(dir: &std::path::Path) -> Result<Vec<u64>, String> {
    let mut files: Vec<_> = std::fs::read_dir(dir)
        .map_err(|e| format!("cannot read {}: {e}", dir.display()))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.file_name().and_then(|n| n.to_str()).is_some_and(|n| n.starts_with("out-")))
        .collect();
    files.sort();
    files
        .iter()
        .map(|f| {
            let text = std::fs::read_to_string(f).map_err(|e| format!("cannot read {}: {e}", f.display()))?;
            text.lines()
                .find_map(|l| l.strip_prefix("summary:").and_then(|n| n.trim().parse().ok()))
                .ok_or_else(|| format!("no summary line in {}", f.display()))
        })
        .collect()
}
