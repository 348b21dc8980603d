//! Running one hostile case: files in a fresh directory, the binary under `ulimit -v` and a
//! timeout, and the checks every case shares.

use std::collections::BTreeSet;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::{Duration, Instant};

/// Address-space limit for one run, KiB: far above what any good run needs (the default
/// job peaks near 100 MB), far below what an unbounded read reaches before it is noticed.
const MEMORY_LIMIT_KIB: u64 = 2_000_000;
/// Wall-clock limit for one run: the slowest good case (a short simulation) takes seconds.
const TIMEOUT: Duration = Duration::from_secs(60);

/// One hostile input and what the binary must do with it.
#[derive(Clone, Debug)]
pub struct Case {
    /// Unique within its class; names the case's directory.
    pub name: String,
    /// Arguments after `excavator`. `{dir}` is replaced by the case's directory and
    /// `{root}` by the workspace root (for the shipped specs).
    pub args: Vec<String>,
    /// Files to create before the run, relative to the case's directory.
    pub files: Vec<(String, Vec<u8>)>,
    /// Bytes on standard input (empty stdin when `None`).
    pub stdin: Option<Vec<u8>>,
    /// The exit code the run must end with.
    pub exit: i32,
    /// Each must occur in stderr (after `{dir}` substitution).
    pub stderr_has: Vec<String>,
    /// Each must occur in stdout.
    pub stdout_has: Vec<String>,
    /// Files the run may create in its directory (beyond its inputs), relative; a trailing
    /// `*` matches any suffix. Anything else new there is a failure.
    pub may_create: Vec<String>,
    /// Files the run must have created (exact relative paths).
    pub must_create: Vec<String>,
    /// Input files that must be byte-for-byte unchanged afterwards (all inputs when empty
    /// is not assumed: list them, since some cases legitimately overwrite an output).
    pub unchanged: Vec<String>,
    /// Each must not occur in stderr (a NaN, 300 digits).
    pub stderr_lacks: Vec<String>,
    /// (file, text): the file the run wrote must contain the text.
    pub file_has: Vec<(String, String)>,
}

impl Case {
    pub fn new(name: &str, args: &[&str]) -> Case {
        Case {
            name: name.to_owned(),
            args: args.iter().map(|s| (*s).to_owned()).collect(),
            files: Vec::new(),
            stdin: None,
            exit: 1,
            stderr_has: Vec::new(),
            stdout_has: Vec::new(),
            may_create: Vec::new(),
            must_create: Vec::new(),
            unchanged: Vec::new(),
            stderr_lacks: Vec::new(),
            file_has: Vec::new(),
        }
    }
    pub fn file(mut self, path: &str, bytes: impl Into<Vec<u8>>) -> Case {
        self.files.push((path.to_owned(), bytes.into()));
        self
    }
    pub fn stdin(mut self, bytes: impl Into<Vec<u8>>) -> Case {
        self.stdin = Some(bytes.into());
        self
    }
    pub fn exit(mut self, code: i32) -> Case {
        self.exit = code;
        self
    }
    pub fn stderr_has(mut self, text: &str) -> Case {
        self.stderr_has.push(text.to_owned());
        self
    }
    pub fn stdout_has(mut self, text: &str) -> Case {
        self.stdout_has.push(text.to_owned());
        self
    }
    pub fn may_create(mut self, path: &str) -> Case {
        self.may_create.push(path.to_owned());
        self
    }
    pub fn must_create(mut self, path: &str) -> Case {
        self.must_create.push(path.to_owned());
        self.may_create.push(path.to_owned());
        self
    }
    pub fn unchanged(mut self, path: &str) -> Case {
        self.unchanged.push(path.to_owned());
        self
    }
    pub fn stderr_lacks(mut self, text: &str) -> Case {
        self.stderr_lacks.push(text.to_owned());
        self
    }
    /// The run must create `path` with `text` in it.
    pub fn file_has(mut self, path: &str, text: &str) -> Case {
        self.file_has.push((path.to_owned(), text.to_owned()));
        self.must_create(path)
    }
}

/// What one run printed, for cases that check more than the shared assertions.
pub struct Ran {
    pub dir: PathBuf,
    pub code: Option<i32>,
    pub stdout: String,
    pub stderr: String,
}

pub fn workspace_root() -> PathBuf {
    excavator_tests::workspace_root()
}

fn scratch_root() -> PathBuf {
    Path::new(env!("CARGO_TARGET_TMPDIR")).join("hostile")
}

fn substitute(text: &str, dir: &Path) -> String {
    text.replace("{dir}", &dir.display().to_string()).replace("{root}", &workspace_root().display().to_string())
}

fn tree(dir: &Path) -> BTreeSet<String> {
    fn walk(base: &Path, dir: &Path, out: &mut BTreeSet<String>) {
        let Ok(entries) = std::fs::read_dir(dir) else { return };
        for entry in entries.filter_map(Result::ok) {
            let path = entry.path();
            let rel = path.strip_prefix(base).map(|p| p.display().to_string()).unwrap_or_default();
            // A symlink is listed, not followed: a case may plant one pointing outside.
            let is_dir = entry.file_type().map(|t| t.is_dir()).unwrap_or(false);
            if is_dir {
                walk(base, &path, out);
            } else {
                out.insert(rel);
            }
        }
    }
    let mut out = BTreeSet::new();
    walk(dir, dir, &mut out);
    out
}

fn allowed(path: &str, patterns: &[String]) -> bool {
    patterns.iter().any(|p| match p.strip_suffix('*') {
        Some(prefix) => path.starts_with(prefix),
        None => path == p,
    })
}

/// Runs `args` on the binary under the memory limit and timeout, in `dir`.
pub fn run_in(dir: &Path, args: &[String], stdin: Option<&[u8]>) -> Result<Ran, String> {
    let mut child = Command::new("sh")
        .arg("-c")
        .arg(format!("ulimit -v {MEMORY_LIMIT_KIB} && exec \"$0\" \"$@\""))
        .arg(env!("CARGO_BIN_EXE_excavator"))
        .args(args.iter().map(|a| substitute(a, dir)))
        .current_dir(dir)
        .env("HOME", dir)
        .env("TMPDIR", dir)
        .stdin(if stdin.is_some() { Stdio::piped() } else { Stdio::null() })
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .map_err(|e| format!("cannot start the binary: {e}"))?;
    let writer = stdin.map(|bytes| {
        let bytes = bytes.to_vec();
        let mut pipe = child.stdin.take();
        std::thread::spawn(move || {
            // A broken pipe is the binary's choice to stop reading: not this test's failure.
            if let Some(p) = pipe.as_mut() {
                let _ = p.write_all(&bytes);
            }
        })
    });
    let (mut out, mut err) = (child.stdout.take(), child.stderr.take());
    let out_reader = std::thread::spawn(move || read_all(out.as_mut()));
    let err_reader = std::thread::spawn(move || read_all(err.as_mut()));
    let start = Instant::now();
    let status = loop {
        match child.try_wait() {
            Ok(Some(status)) => break status,
            Ok(None) if start.elapsed() > TIMEOUT => {
                let _ = child.kill();
                let _ = child.wait();
                return Err(format!("still running after {} s: a hang", TIMEOUT.as_secs()));
            }
            Ok(None) => std::thread::sleep(Duration::from_millis(10)),
            Err(e) => return Err(format!("cannot wait for the binary: {e}")),
        }
    };
    if let Some(w) = writer {
        let _ = w.join();
    }
    let stdout = out_reader.join().unwrap_or_default();
    let stderr = err_reader.join().unwrap_or_default();
    use std::os::unix::process::ExitStatusExt;
    if let Some(signal) = status.signal() {
        return Err(format!("killed by signal {signal} (memory limit or crash)\nstderr:\n{}", clip(&stderr)));
    }
    Ok(Ran { dir: dir.to_path_buf(), code: status.code(), stdout, stderr })
}

fn read_all(pipe: Option<&mut impl std::io::Read>) -> String {
    let mut bytes = Vec::new();
    if let Some(p) = pipe {
        let _ = p.read_to_end(&mut bytes);
    }
    String::from_utf8_lossy(&bytes).into_owned()
}

/// Long outputs are cut for the failure message, not for the checks.
fn clip(text: &str) -> String {
    if text.len() <= 2000 {
        return text.to_owned();
    }
    let mut end = 2000;
    while !text.is_char_boundary(end) {
        end -= 1;
    }
    format!("{}… ({} bytes)", &text[..end], text.len())
}

static SERIAL: AtomicUsize = AtomicUsize::new(0);

/// A fresh, empty directory for one case of `class`.
pub fn fresh_dir(class: &str, name: &str) -> Result<PathBuf, String> {
    let n = SERIAL.fetch_add(1, Ordering::Relaxed);
    let dir = scratch_root().join(class).join(format!("{n:03}-{name}"));
    if dir.exists() {
        std::fs::remove_dir_all(&dir).map_err(|e| format!("cannot clear {}: {e}", dir.display()))?;
    }
    std::fs::create_dir_all(&dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
    Ok(dir)
}

/// Runs one case and applies the shared checks; the run is returned for extra checks.
pub fn run_case(class: &str, case: &Case) -> Result<Ran, String> {
    let dir = fresh_dir(class, &case.name)?;
    for (path, bytes) in &case.files {
        let path = dir.join(path);
        if let Some(parent) = path.parent() {
            std::fs::create_dir_all(parent).map_err(|e| e.to_string())?;
        }
        std::fs::write(&path, bytes).map_err(|e| format!("cannot write {}: {e}", path.display()))?;
    }
    let before = tree(&dir);
    let ran = run_in(&dir, &case.args, case.stdin.as_deref())?;
    let context = || format!("exit {:?}\nstderr:\n{}\nstdout:\n{}", ran.code, clip(&ran.stderr), clip(&ran.stdout));
    if ran.stderr.contains("panicked") || ran.code == Some(101) {
        return Err(format!("panicked\n{}", context()));
    }
    if ran.code != Some(case.exit) {
        return Err(format!("expected exit {}\n{}", case.exit, context()));
    }
    for text in &case.stderr_has {
        let text = substitute(text, &dir);
        if !ran.stderr.contains(&text) {
            return Err(format!("stderr lacks {text:?}\n{}", context()));
        }
    }
    for text in &case.stderr_lacks {
        if ran.stderr.contains(text.as_str()) {
            return Err(format!("stderr has {text:?}\n{}", context()));
        }
    }
    for text in &case.stdout_has {
        if !ran.stdout.contains(text) {
            return Err(format!("stdout lacks {text:?}\n{}", context()));
        }
    }
    let after = tree(&dir);
    let new: Vec<&String> = after.difference(&before).filter(|p| !allowed(p, &case.may_create)).collect();
    if !new.is_empty() {
        return Err(format!("left files it may not: {new:?}\n{}", context()));
    }
    let missing: Vec<&String> = case.must_create.iter().filter(|p| !after.contains(*p)).collect();
    if !missing.is_empty() {
        return Err(format!("did not create {missing:?}\n{}", context()));
    }
    for (path, text) in &case.file_has {
        let written = std::fs::read_to_string(dir.join(path)).unwrap_or_default();
        if !written.contains(text.as_str()) {
            return Err(format!("{path} lacks {text:?}\n{}", context()));
        }
    }
    for path in &case.unchanged {
        let original = case.files.iter().find(|(p, _)| p == path).map(|(_, b)| b.as_slice());
        let now = std::fs::read(dir.join(path)).ok();
        if original != now.as_deref() {
            return Err(format!("{path} was changed or removed\n{}", context()));
        }
    }
    Ok(ran)
}

/// Runs every case of a class in parallel (two at a time: the machine has two cores) and
/// fails with every failing case listed.
pub fn run_class(class: &str, cases: Vec<Case>) {
    let mut names = BTreeSet::new();
    for case in &cases {
        assert!(names.insert(case.name.clone()), "{class}: two cases are named {}", case.name);
    }
    let queue = std::sync::Mutex::new(cases.into_iter());
    let failures = std::sync::Mutex::new(Vec::new());
    std::thread::scope(|s| {
        for _ in 0..2 {
            s.spawn(|| {
                loop {
                    let next = queue.lock().map(|mut q| q.next()).unwrap_or(None);
                    let Some(case) = next else { break };
                    if let Err(why) = run_case(class, &case)
                        && let Ok(mut f) = failures.lock()
                    {
                        f.push(format!("--- {class}/{} {:?}\n{why}", case.name, case.args));
                    }
                }
            });
        }
    });
    let failures = failures.into_inner().unwrap_or_default();
    assert!(failures.is_empty(), "{} failing case(s):\n{}", failures.len(), failures.join("\n"));
}
