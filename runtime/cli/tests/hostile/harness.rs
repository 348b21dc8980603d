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

/// Prepares a case's directory beyond its files.
pub type Setup = fn(&Path) -> Result<(), String>;
/// A case's own check of a run: why it fails, if it does.
pub type Check = fn(&Ran) -> Result<(), String>;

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
    /// Run in the case's directory after its files are written, before the binary: for
    /// what bytes cannot make (a FIFO, a symlink, a sparse file).
    pub setup: Option<Setup>,
    /// Symbolic links to create before the run, (link relative to the case's directory,
    /// target with `{dir}` substituted): a link planted where the tool writes.
    pub links: Vec<(String, String)>,
    /// Named pipes to create before the run (relative).
    pub fifos: Vec<String>,
    /// Standard output goes to this file (`/dev/full`) instead of a pipe.
    pub stdout_to: Option<String>,
    /// A disk that fills up: a tmpfs of this many KiB at this directory (relative), mounted
    /// for the run alone in a private mount namespace (`unshare -m`). What the run left on
    /// it is listed in `<dir>.left` (must be empty). Skipped, with a note, where no tmpfs
    /// can be mounted.
    pub small_disk: Option<(String, u32)>,
    /// Sends this signal (`TERM`, `HUP`, `INT`) once a file in the case's directory whose
    /// name starts with the prefix has a complete line (the run is under way).
    pub signal: Option<(String, String)>,
    /// A check of its own after the shared ones.
    pub check: Option<Check>,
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
            setup: None,
            links: Vec::new(),
            fifos: Vec::new(),
            stdout_to: None,
            small_disk: None,
            signal: None,
            check: None,
        }
    }
    pub fn setup(mut self, f: Setup) -> Case {
        self.setup = Some(f);
        self
    }
    pub fn check(mut self, f: Check) -> Case {
        self.check = Some(f);
        self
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
    pub fn symlink(mut self, link: &str, target: &str) -> Case {
        self.links.push((link.to_owned(), target.to_owned()));
        self
    }
    pub fn fifo(mut self, path: &str) -> Case {
        self.fifos.push(path.to_owned());
        self
    }
    pub fn stdout_to(mut self, path: &str) -> Case {
        self.stdout_to = Some(path.to_owned());
        self
    }
    pub fn small_disk(mut self, dir: &str, kib: u32) -> Case {
        self.small_disk = Some((dir.to_owned(), kib));
        self.must_create(&format!("{dir}.left"))
    }
    pub fn signal_when(mut self, signal: &str, file_prefix: &str) -> Case {
        self.signal = Some((signal.to_owned(), file_prefix.to_owned()));
        self
    }
}

/// How one run is started beyond its arguments and stdin.
#[derive(Default)]
pub struct Launch<'a> {
    pub stdout_to: Option<&'a str>,
    pub small_disk: Option<(&'a str, u32)>,
    pub signal: Option<(&'a str, &'a str)>,
}

/// Whether this machine lets a test mount a tmpfs in a private mount namespace.
pub fn can_mount_tmpfs() -> bool {
    static PROBE: std::sync::OnceLock<bool> = std::sync::OnceLock::new();
    *PROBE.get_or_init(|| {
        let dir = scratch_root().join("mount-probe");
        let _ = std::fs::create_dir_all(&dir);
        Command::new("unshare")
            .args(["-m", "sh", "-c", "mount -t tmpfs -o size=16k tmpfs \"$0\""])
            .arg(&dir)
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .status()
            .is_ok_and(|s| s.success())
    })
}

/// Whether a file in `dir` whose name starts with `prefix` has a complete line.
fn has_line(dir: &Path, prefix: &str) -> bool {
    let Ok(entries) = std::fs::read_dir(dir) else { return false };
    entries.filter_map(Result::ok).any(|e| {
        e.file_name().to_string_lossy().starts_with(prefix) && std::fs::read(e.path()).is_ok_and(|b| b.contains(&b'\n'))
    })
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
    run_with(dir, args, stdin, &Launch::default())
}

/// [`run_in`], started as `launch` says.
pub fn run_with(dir: &Path, args: &[String], stdin: Option<&[u8]>, launch: &Launch) -> Result<Ran, String> {
    let limit = format!("ulimit -v {MEMORY_LIMIT_KIB}");
    let mut command = match launch.small_disk {
        // The binary is not exec'd: the shell lists what it left on the disk afterwards.
        Some((small, kib)) => {
            let mut c = Command::new("unshare");
            c.args(["-m", "sh", "-c"]).arg(format!(
                "mount -t tmpfs -o size={kib}k tmpfs '{small}' && ({limit} && exec \"$0\" \"$@\"); rc=$?; ls -A '{small}' > '{small}.left'; exit $rc"
            ));
            c
        }
        None => {
            let mut c = Command::new("sh");
            c.arg("-c").arg(format!("{limit} && exec \"$0\" \"$@\""));
            c
        }
    };
    let stdout = match launch.stdout_to {
        Some(path) => Stdio::from(
            std::fs::File::options().write(true).open(path).map_err(|e| format!("cannot open {path}: {e}"))?,
        ),
        None => Stdio::piped(),
    };
    let mut child = command
        .arg(env!("CARGO_BIN_EXE_excavator"))
        .args(args.iter().map(|a| substitute(a, dir)))
        .current_dir(dir)
        .env("HOME", dir)
        .env("TMPDIR", dir)
        .stdin(if stdin.is_some() { Stdio::piped() } else { Stdio::null() })
        .stdout(stdout)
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
    let mut signal = launch.signal;
    let status = loop {
        if let Some((name, prefix)) = signal
            && has_line(dir, prefix)
        {
            let sent = Command::new("kill").args(["-s", name, &child.id().to_string()]).status();
            if !sent.is_ok_and(|s| s.success()) {
                return Err(format!("cannot send SIG{name}"));
            }
            signal = None;
        }
        match child.try_wait() {
            Ok(Some(status)) => break status,
            Ok(None) if start.elapsed() > TIMEOUT => {
                let _ = child.kill();
                let _ = child.wait();
                let never = if signal.is_some() { " (the signal was never sent: no line was written)" } else { "" };
                return Err(format!("still running after {} s: a hang{never}", TIMEOUT.as_secs()));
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
    if let Some(setup) = case.setup {
        setup(&dir).map_err(|e| format!("setup: {e}"))?;
    }
    for (link, target) in &case.links {
        let path = dir.join(link);
        if let Some(parent) = path.parent() {
            std::fs::create_dir_all(parent).map_err(|e| e.to_string())?;
        }
        std::os::unix::fs::symlink(substitute(target, &dir), &path)
            .map_err(|e| format!("cannot link {}: {e}", path.display()))?;
    }
    for fifo in &case.fifos {
        let made = Command::new("mkfifo").arg(dir.join(fifo)).status();
        if !made.is_ok_and(|s| s.success()) {
            return Err(format!("cannot make the pipe {fifo}"));
        }
    }
    if let Some((small, _)) = &case.small_disk {
        if !can_mount_tmpfs() {
            eprintln!("SKIPPED {class}/{}: no tmpfs can be mounted here (unshare -m, mount)", case.name);
            return Ok(Ran { dir, code: Some(case.exit), stdout: String::new(), stderr: String::new() });
        }
        std::fs::create_dir_all(dir.join(small)).map_err(|e| e.to_string())?;
    }
    let before = tree(&dir);
    let launch = Launch {
        stdout_to: case.stdout_to.as_deref(),
        small_disk: case.small_disk.as_ref().map(|(d, k)| (d.as_str(), *k)),
        signal: case.signal.as_ref().map(|(s, p)| (s.as_str(), p.as_str())),
    };
    let ran = run_with(&dir, &case.args, case.stdin.as_deref(), &launch)?;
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
    if let Some((small, _)) = &case.small_disk {
        let left = std::fs::read_to_string(dir.join(format!("{small}.left"))).unwrap_or_default();
        if !left.trim().is_empty() {
            return Err(format!("left on the full disk: {left:?}\n{}", context()));
        }
    }
    if let Some(check) = case.check {
        check(&ran).map_err(|why| format!("{why}\n{}", context()))?;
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
