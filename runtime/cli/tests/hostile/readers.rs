//! Class 1, readers: every read is bounded (size, line length, nesting), a device or a pipe
//! is refused before it is read, and one bad line of a log is reported and skipped.

use std::path::Path;

use crate::harness::{Case, Ran, run_class, workspace_root};

/// Every argument that names a file the tool reads, as (subcommand words, where the path
/// goes). `{path}` is the hostile path.
fn file_arguments() -> Vec<(&'static str, Vec<&'static str>)> {
    vec![
        ("check", vec!["check", "{path}"]),
        ("eval-spec", vec!["eval", "--spec", "{path}"]),
        ("expand", vec!["expand", "{path}"]),
        ("urdf", vec!["urdf", "{path}"]),
        ("dbc", vec!["dbc", "{path}"]),
        ("simulate-spec", vec!["simulate", "--spec", "{path}", "--out", "{dir}/out"]),
        ("sil-spec", vec!["sil", "--spec", "{path}", "--log", "{dir}/bus.log"]),
        (
            "replay-spec",
            vec!["replay", "--spec", "{path}", "{root}/runtime/cli/tests/hostile/empty.log", "--out", "{dir}/replay"],
        ),
        ("replay-log", vec!["replay", "{path}", "--out", "{dir}/replay"]),
        ("new-urdf", vec!["new", "hostile", "--urdf", "{path}"]),
    ]
}

fn with_path(words: &[&str], path: &str) -> Vec<String> {
    words.iter().map(|w| w.replace("{path}", path)).collect()
}

/// A workspace `new` accepts: a Cargo.toml with `[workspace]` and a `machine-specs/`.
fn in_workspace(case: Case) -> Case {
    case.file("Cargo.toml", "[workspace]\nmembers = []\n").file("machine-specs/.keep", "")
}

/// The case for `name` of [`file_arguments`], with `new`'s workspace when it needs one.
fn case_for(name: &str, case: Case) -> Case {
    if name == "new-urdf" { in_workspace(case) } else { case }
}

#[cfg(unix)]
fn mkfifo(path: &Path) -> Result<(), String> {
    let ok = std::process::Command::new("mkfifo").arg(path).status().map_err(|e| e.to_string())?.success();
    if ok { Ok(()) } else { Err(format!("mkfifo {} failed", path.display())) }
}

/// `{dir}/pipe` is a FIFO nobody writes to: opening it to read would block forever.
fn fifo_at_pipe(dir: &Path) -> Result<(), String> {
    mkfifo(&dir.join("pipe"))
}

/// `{dir}/zero` is a symlink to /dev/zero.
fn link_to_zero(dir: &Path) -> Result<(), String> {
    std::os::unix::fs::symlink("/dev/zero", dir.join("zero")).map_err(|e| e.to_string())
}

/// `{dir}/huge.log` is a sparse file of 300 MB: over the log limit, and never read.
fn sparse_log(dir: &Path) -> Result<(), String> {
    let f = std::fs::File::create(dir.join("huge.log")).map_err(|e| e.to_string())?;
    f.set_len(300 * 1024 * 1024).map_err(|e| e.to_string())
}

/// Whatever a hostile input holds, stderr stays short: it quotes, it does not echo.
fn short_stderr(ran: &Ran) -> Result<(), String> {
    if ran.stderr.len() > 20_000 {
        Err(format!("stderr is {} bytes: an input echoed", ran.stderr.len()))
    } else {
        Ok(())
    }
}

/// replay.csv has the header and the two good frames' rows.
fn two_rows(ran: &Ran) -> Result<(), String> {
    short_stderr(ran)?;
    let csv = std::fs::read_to_string(ran.dir.join("replay/replay.csv")).map_err(|e| e.to_string())?;
    let rows = csv.lines().count();
    if rows == 3 { Ok(()) } else { Err(format!("replay.csv has {rows} lines, expected a header and 2 rows:\n{csv}")) }
}

fn pc05_urdf() -> String {
    std::fs::read_to_string(workspace_root().join("tests/corpus/urdf/pc05.urdf")).unwrap_or_default()
}

/// The PC05 spec whose linkage is the URDF `urdf` (a file beside it).
fn spec_naming(urdf: &str) -> String {
    std::fs::read_to_string(workspace_root().join("tests/corpus/urdf/pc05_urdf.yaml"))
        .unwrap_or_default()
        .replace("urdf: pc05.urdf", &format!("urdf: {urdf}"))
}

/// pc05.urdf with `levels` nested elements added under its root.
fn deep_urdf(levels: usize) -> String {
    pc05_urdf().replace("</robot>", &format!("{}{}</robot>", "<a>".repeat(levels), "</a>".repeat(levels)))
}

/// The commands that read a spec naming a URDF, with `{spec}` for it.
fn spec_commands() -> Vec<(&'static str, Vec<&'static str>, i32)> {
    vec![
        ("check", vec!["check", "{spec}"], 1),
        ("expand", vec!["expand", "{spec}"], 1),
        ("urdf", vec!["urdf", "{spec}"], 1),
        ("dbc", vec!["dbc", "{spec}"], 1),
        ("eval-spec", vec!["eval", "--spec", "{spec}"], 1),
        ("simulate-spec", vec!["simulate", "--spec", "{spec}", "--out", "{dir}/out", "--no-plots"], 1),
        ("sil-spec", vec!["sil", "--spec", "{spec}", "--log", "{dir}/bus.log"], 1),
    ]
}

fn devices_and_files() -> Vec<Case> {
    let mut cases = Vec::new();
    for (name, words) in file_arguments() {
        for (device, what) in [("/dev/zero", "zero"), ("/dev/urandom", "urandom"), ("/dev/stdin", "stdin")] {
            let mut case = Case::new(&format!("{name}-{what}"), &[]).exit(2).stderr_has("is not a regular file");
            case.args = with_path(&words, device);
            if what == "stdin" {
                // An endless stdin: without the refusal the read never ends.
                case = case.stdin(vec![b'a'; 1 << 20]);
            }
            cases.push(case_for(name, case));
        }
        let mut dir_case = Case::new(&format!("{name}-directory"), &[]).exit(2).file("d/keep", "");
        dir_case.args = with_path(&words, "{dir}/d");
        cases.push(case_for(name, dir_case));
        let mut missing = Case::new(&format!("{name}-missing"), &[]).exit(2);
        missing.args = with_path(&words, "{dir}/no-such-file");
        cases.push(case_for(name, missing));
        // A FIFO with no writer: a hang, without the refusal.
        let mut fifo = Case::new(&format!("{name}-fifo"), &[]).exit(2).stderr_has("is not a regular file");
        fifo.args = with_path(&words, "{dir}/pipe");
        cases.push(case_for(name, fifo.setup(fifo_at_pipe)));
        // A symlink to a device is the device.
        let mut link = Case::new(&format!("{name}-symlink-to-zero"), &[]).exit(2).stderr_has("is not a regular file");
        link.args = with_path(&words, "{dir}/zero");
        cases.push(case_for(name, link.setup(link_to_zero)));
    }
    cases
}

fn nesting() -> Vec<Case> {
    let mut cases = Vec::new();
    for (levels, what) in [(50_000, "deep"), (580_000, "deepest")] {
        let urdf = deep_urdf(levels);
        for (name, words, exit) in spec_commands() {
            let args: Vec<String> = words.iter().map(|w| w.replace("{spec}", "{dir}/spec.yaml")).collect();
            let mut case = Case::new(&format!("{name}-urdf-{what}"), &[])
                .exit(exit)
                .file("spec.yaml", spec_naming("nested.urdf"))
                .file("nested.urdf", urdf.clone())
                .stderr_has("nested.urdf:58:190: elements nested 65 deep here")
                .may_create("out/*");
            case.args = args;
            cases.push(case);
        }
        let case = Case::new(&format!("new-urdf-{what}"), &["new", "hostile", "--urdf", "{dir}/nested.urdf"])
            .exit(2)
            .file("nested.urdf", urdf)
            .stderr_has("nested.urdf:58:190: elements nested 65 deep here");
        cases.push(in_workspace(case));
    }
    // As deep as a URDF may be: read, its extra elements only warned about.
    cases.push(
        Case::new("check-urdf-63-deep", &["check", "{dir}/spec.yaml"])
            .exit(0)
            .file("spec.yaml", spec_naming("nested.urdf"))
            .file("nested.urdf", deep_urdf(63))
            .stderr_has("<a> ignored"),
    );
    cases
}

fn sizes_and_encodings() -> Vec<Case> {
    let big_spec = format!("{}\n# {}\n", spec_naming("pc05.urdf"), "x".repeat(5 << 20));
    let mut junk_urdf = pc05_urdf().into_bytes();
    junk_urdf.splice(10..10, [0xff, 0xfe, 0x00]);
    vec![
        Case::new("check-spec-over-4-mib", &["check", "{dir}/spec.yaml"])
            .exit(1)
            .file("spec.yaml", big_spec.clone())
            .stderr_has("a spec file may have at most 4194304 bytes"),
        Case::new("check-urdf-over-4-mib", &["check", "{dir}/spec.yaml"])
            .exit(1)
            .file("spec.yaml", spec_naming("big.urdf"))
            .file("big.urdf", format!("{}<!-- {} -->", pc05_urdf(), "x".repeat(5 << 20)))
            .stderr_has("at most 4194304 bytes"),
        Case::new("check-urdf-not-utf8", &["check", "{dir}/spec.yaml"])
            .exit(1)
            .file("spec.yaml", spec_naming("junk.urdf"))
            .file("junk.urdf", junk_urdf.clone())
            .stderr_has("junk.urdf")
            .stderr_has("not UTF-8"),
        in_workspace(
            Case::new("new-urdf-not-utf8", &["new", "hostile", "--urdf", "{dir}/junk.urdf"])
                .exit(2)
                .file("junk.urdf", junk_urdf)
                .stderr_has("not UTF-8"),
        ),
        in_workspace(
            Case::new("new-urdf-over-4-mib", &["new", "hostile", "--urdf", "{dir}/big.urdf"])
                .exit(2)
                .file("big.urdf", big_spec)
                .stderr_has("at most 4194304 bytes"),
        ),
        // A Cargo.toml that is a FIFO or a link to /dev/zero is not read either: that is a test
        // of excavator-scaffold (`readers_a_manifest_that_is_a_fifo_or_a_device_is_not_read`),
        // since here `new` would walk up past the case's directory into this repository.
        Case::new("replay-log-over-256-mib", &["replay", "{dir}/huge.log", "--out", "{dir}/replay"])
            .exit(2)
            .stderr_has("replay reads at most 268435456 bytes")
            .setup(sparse_log),
    ]
}

fn log_lines() -> Vec<Case> {
    let good = "(0.000000) can0 200#01\n";
    let later = "(0.010000) can0 200#00\n";
    let replay = |name: &str| Case::new(name, &["replay", "{dir}/x.log", "--out", "{dir}/replay", "--no-plots"]);
    let mut junk = good.as_bytes().to_vec();
    junk.extend_from_slice(b"\x7fELF\x02\x01\x01\x00\x00\xff\xfe\xfd binary\n");
    junk.extend_from_slice(later.as_bytes());
    let mut long = good.as_bytes().to_vec();
    long.extend(std::iter::repeat_n(b'x', 50_000_000));
    long.push(b'\n');
    long.extend_from_slice(later.as_bytes());
    let mut no_newline = good.as_bytes().to_vec();
    no_newline.extend(std::iter::repeat_n(b'y', 20_000_000));
    let mut random = Vec::with_capacity(4 << 20);
    let mut x: u64 = 0x9E37_79B9_7F4A_7C15;
    while random.len() < 4 << 20 {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        random.extend_from_slice(&x.to_le_bytes());
    }
    let mut nul = good.as_bytes().to_vec();
    nul.extend_from_slice(b"(0.005000) can0 2\x0000#01\n");
    nul.extend_from_slice(later.as_bytes());
    vec![
        replay("replay-binary-junk-line")
            .exit(1)
            .file("x.log", junk)
            .stderr_has("{dir}/x.log:2: the line is not UTF-8 text")
            .stderr_has("1 malformed line")
            .may_create("replay/*")
            .check(two_rows),
        replay("replay-50-mb-line")
            .exit(1)
            .file("x.log", long)
            .stderr_has("{dir}/x.log:2: the line is 50000000 bytes long, more than the 1024")
            .may_create("replay/*")
            .check(two_rows),
        replay("replay-no-newline-at-all")
            .exit(1)
            .file("x.log", no_newline)
            .stderr_has("{dir}/x.log:2: the line is 20000000 bytes long")
            .may_create("replay/*")
            .check(short_stderr),
        replay("replay-random-bytes")
            .exit(1)
            .file("x.log", random)
            .stderr_has("more malformed lines (not shown)")
            .may_create("replay/*")
            .check(short_stderr),
        replay("replay-non-ascii-in-data")
            .exit(1)
            .file("x.log", format!("{good}(0.005000) can0 200#0\u{e9}1\n{later}"))
            .stderr_has("{dir}/x.log:2: the data \"0\u{e9}1\" is not hexadecimal")
            .may_create("replay/*")
            .check(two_rows),
        replay("replay-non-ascii-in-id")
            .exit(1)
            .file("x.log", format!("{good}(0.005000) can0 2\u{e9}#01\n{later}"))
            .stderr_has("{dir}/x.log:2: the identifier \"2\u{e9}\" is not hexadecimal")
            .may_create("replay/*")
            .check(two_rows),
        replay("replay-non-ascii-interface")
            .exit(0)
            .file("x.log", "(0.000000) cän0 200#01\n(0.010000) cän0 200#00\n")
            .stdout_has("2 rows decoded")
            .may_create("replay/*"),
        replay("replay-nul-in-a-field")
            .exit(1)
            .file("x.log", nul)
            .stderr_has("{dir}/x.log:2: the identifier")
            .may_create("replay/*")
            .check(two_rows),
        replay("replay-long-field-quoted-in-part")
            .exit(1)
            .file("x.log", format!("{good}(0.005000) can0 200#{}\n{later}", "Z".repeat(900)))
            .stderr_has("is not hexadecimal")
            .may_create("replay/*")
            .check(two_rows),
        Case::new("eval-50-mb-line", &["eval", "--machine", "pc05"])
            .exit(1)
            .stdin({
                let mut v = vec![b'['; 50_000_000];
                v.extend_from_slice(b"\n{\"q\":[0,-1,-1],\"qd\":[0,0,0]}\n");
                v
            })
            .stderr_has("line 1: the line is 50000000 bytes long, more than the 65536")
            .stdout_has("{\"line\":2,")
            .check(short_stderr),
        Case::new("eval-no-newline-at-all", &["eval", "--spec", "{root}/machine-specs/pc05.yaml"])
            .exit(1)
            .stdin(vec![b' '; 30_000_000])
            .stderr_has("line 1: the line is 30000000 bytes long")
            .check(short_stderr),
        Case::new("eval-binary-junk-line", &["eval", "--machine", "pc05"])
            .exit(1)
            .stdin(&b"{\"q\":[0,-1,-1],\"qd\":[0,0,0]}\n\xff\xfe\x00\n{\"q\":[0,-1,-1],\"qd\":[0,0,0]}\n"[..])
            .stderr_has("line 2: the line is not UTF-8 text")
            .stdout_has("{\"line\":3,"),
        Case::new("eval-nested-json", &["eval", "--machine", "pc05"])
            .exit(1)
            // `id` takes any JSON value: the parser's depth limit holds there.
            .stdin(format!("{{\"q\":[0,-1,-1],\"qd\":[0,0,0],\"id\":{}\n", "[".repeat(60_000)))
            .stderr_has("line 1: recursion limit exceeded"),
        Case::new("eval-long-key-quoted-in-part", &["eval", "--machine", "pc05"])
            .exit(1)
            .stdin(format!("{{\"q\":[0,-1,-1],\"qd\":[0,0,0],\"{}\":1}}\n", "k".repeat(60_000)))
            .stderr_has("line 1: unknown field")
            .check(short_stderr),
    ]
}

pub fn cases() -> Vec<Case> {
    let mut cases = devices_and_files();
    cases.extend(nesting());
    cases.extend(sizes_and_encodings());
    cases.extend(log_lines());
    cases
}

#[test]
fn readers() {
    run_class("readers", cases());
}
