//! Instruction counts under callgrind, for the benchmarks whose wall-clock times this noisy
//! machine moves by tens of percent: a count is the same on every run.

use std::process::Command;

/// Instructions executed by this executable run again with `args` under callgrind (it
/// needs valgrind on the PATH).
pub fn instructions_of_self(args: &[&str]) -> Result<u64, String> {
    let exe = std::env::current_exe().map_err(|e| e.to_string())?;
    let out = Command::new("valgrind")
        .args(["--tool=callgrind", "--callgrind-out-file=/dev/null"])
        .arg(exe)
        .args(args)
        .output()
        .map_err(|e| format!("cannot run valgrind: {e}"))?;
    let err = String::from_utf8_lossy(&out.stderr);
    err.lines()
        .find_map(|l| l.split("Collected :").nth(1).and_then(|n| n.trim().parse().ok()))
        .ok_or_else(|| format!("no instruction count in valgrind's output:\n{err}"))
}
