//! The `excavator` binary as a user runs it: exit codes, messages, and no panic on any
//! input.

use std::path::Path;
use std::process::{Command, Output};

use excavator_tests::{check_snapshot, workspace_root};

fn excavator(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_excavator"))
        .args(args)
        .current_dir(workspace_root())
        .output()
        .unwrap_or_else(|e| panic!("cannot run excavator: {e}"))
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn no_panic(o: &Output) {
    let err = stderr(o);
    assert!(!err.contains("panicked"), "excavator panicked:\n{err}");
    assert_ne!(o.status.code(), Some(101), "exit code 101 is a panic:\n{err}");
}

#[test]
fn pc05_passes_with_its_snapshotted_summary() {
    let o = excavator(&["check", "machine-specs/pc05.yaml"]);
    no_panic(&o);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let snapshot = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/snapshots/check-pc05.stdout");
    check_snapshot(&snapshot, &stdout(&o)).unwrap_or_else(|e| panic!("{e}"));
    // `check` without a spec checks the built-in PC05, the same machine.
    assert_eq!(stdout(&excavator(&["check"])), stdout(&o));
}

#[test]
fn every_corpus_file_exits_1_with_its_messages() {
    let dir = workspace_root().join("tests/corpus/invalid");
    let mut n = 0;
    for entry in std::fs::read_dir(&dir).unwrap_or_else(|e| panic!("{e}")).filter_map(Result::ok) {
        let path = entry.path();
        if path.extension().is_none_or(|x| x != "yaml") {
            continue;
        }
        let name = path.file_name().and_then(|n| n.to_str()).unwrap_or_default();
        let rel = format!("tests/corpus/invalid/{name}");
        let o = excavator(&["check", &rel]);
        no_panic(&o);
        assert_eq!(o.status.code(), Some(1), "{rel}: {}", stderr(&o));
        let expected = std::fs::read_to_string(path.with_extension("expected")).unwrap_or_default();
        let err = stderr(&o);
        assert!(err.starts_with(&expected), "{rel}: stderr\n{err}\ndoes not start with\n{expected}");
        let count = expected.lines().count();
        assert!(
            err.ends_with(&format!("error: {count} problem{} found\n", if count == 1 { "" } else { "s" })),
            "{err}"
        );
        n += 1;
    }
    assert!(n >= 25, "only {n} corpus files");
}

#[test]
fn usage_errors_exit_2() {
    for args in [&["frobnicate"][..], &["check", "--nonsense"], &["check", "a.yaml", "b.yaml"]] {
        let o = excavator(args);
        no_panic(&o);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
    }
}

#[test]
fn a_path_that_does_not_exist_or_is_a_directory_exits_2() {
    let o = excavator(&["check", "machine-specs/no-such-machine.yaml"]);
    no_panic(&o);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("machine-specs/no-such-machine.yaml: cannot read the spec"), "{}", stderr(&o));
    let o = excavator(&["check", "machine-specs"]);
    no_panic(&o);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("machine-specs: is a directory"), "{}", stderr(&o));
}

/// A scratch file that is removed again.
struct Scratch(std::path::PathBuf);

impl Scratch {
    fn new(name: &str) -> Scratch {
        Scratch(std::env::temp_dir().join(format!("excavator-cli-{}-{name}", std::process::id())))
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_file(&self.0);
    }
}

#[test]
fn a_100_mb_file_is_refused_without_reading_it() {
    let f = Scratch::new("huge.yaml");
    let file = std::fs::File::create(&f.0).unwrap_or_else(|e| panic!("{e}"));
    file.set_len(100 * 1024 * 1024).unwrap_or_else(|e| panic!("{e}"));
    let o = excavator(&["check", &f.0.to_string_lossy()]);
    no_panic(&o);
    assert_eq!(o.status.code(), Some(1));
    assert!(
        stderr(&o).contains("the file is 104857600 bytes; a spec file may have at most 4194304 bytes"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn binary_garbage_is_an_error_not_a_panic() {
    let f = Scratch::new("garbage.yaml");
    // A deterministic byte soup with every byte value.
    let bytes: Vec<u8> = (0..4096u32).map(|i| (i.wrapping_mul(2_654_435_761) >> 13) as u8).collect();
    std::fs::write(&f.0, bytes).unwrap_or_else(|e| panic!("{e}"));
    let o = excavator(&["check", &f.0.to_string_lossy()]);
    no_panic(&o);
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("is not UTF-8 text"), "{}", stderr(&o));
}

fn excavator_with_stdin(args: &[&str], input: &str) -> Output {
    use std::io::Write;
    let mut child = Command::new(env!("CARGO_BIN_EXE_excavator"))
        .args(args)
        .current_dir(workspace_root())
        .stdin(std::process::Stdio::piped())
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap_or_else(|e| panic!("cannot run excavator: {e}"));
    if let Some(mut stdin) = child.stdin.take() {
        stdin.write_all(input.as_bytes()).unwrap_or_else(|e| panic!("{e}"));
    }
    child.wait_with_output().unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn eval_prints_one_json_line_per_input_line_and_reports_bad_lines() {
    let input = "{\"q\":[0.5,-1.5,-1.0],\"qd\":[0.1,0.2,0.3]}\n\
                 not json\n\
                 \n\
                 {\"q\":[0.5,-1.5],\"qd\":[0,0,0]}\n\
                 {\"q\":[0.5,-1.5,-1.0],\"qd\":[0,0,0],\"qdd\":[1,0,0],\"extra\":1}\n\
                 {\"q\":[0.5,-1.5,-1.0],\"qd\":[0,0,0],\"qdd\":[1,0,0]}\n";
    let o = excavator_with_stdin(&["eval", "--spec", "machine-specs/pc05.yaml"], input);
    no_panic(&o);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let out = stdout(&o);
    let lines: Vec<&str> = out.lines().collect();
    assert_eq!(lines.len(), 2, "{out}");
    for l in &lines {
        for key in [
            "\"D\":",
            "\"C\":",
            "\"C_qd\":",
            "\"G\":",
            "\"tau\":",
            "\"tip\":",
            "\"J\":",
            "\"Jdot_qd\":",
            "\"y\":",
            "\"A\":",
        ] {
            assert!(l.contains(key), "{key} missing from {l}");
        }
    }
    // The first line's D₁₁ is the PC05 value at this pose (see the model's tests); each
    // output line starts with the number of the input line it answers.
    assert!(lines[0].starts_with("{\"line\":1,\"D\":[[809.15"), "{}", lines[0]);
    assert!(lines[1].starts_with("{\"line\":6,\"D\":"), "{}", lines[1]);
    let err = stderr(&o);
    for n in ["line 2:", "line 4:", "line 5:"] {
        assert!(err.contains(n), "{n} not reported in\n{err}");
    }
    assert!(!err.contains("line 3:") && !err.contains("line 6:"), "{err}");
    assert!(err.contains("3 input lines could not be evaluated"), "{err}");
}

/// Class 7 (`eval`) of issue 18: a state at which the model overflows is an error of its
/// line (JSON has no infinity: it would print as null), and the answers stay aligned with
/// the questions by line number and echoed id.
#[test]
fn eval_non_finite_results_are_errors_and_outputs_carry_their_line_and_id() {
    let input = "{\"q\":[0,-1,-1],\"qd\":[0,0,0],\"id\":\"first\"}\n\
                 {\"q\":[0,-1,-1],\"qd\":[1e200,0,0],\"id\":2}\n\
                 {\"q\":[0,-1,-1],\"qd\":[0,0,0],\"id\":{\"run\":7,\"k\":[1,2]}}\n\
                 {\"q\":[0,-1,-1],\"qd\":[0,0,0],\"id\":null}\n";
    let runs: [&[&str]; 2] = [&["eval", "--spec", "machine-specs/pc05.yaml"], &["eval", "--machine", "pc05"]];
    for args in runs {
        let o = excavator_with_stdin(args, input);
        no_panic(&o);
        assert_eq!(o.status.code(), Some(1), "{args:?}: {}", stderr(&o));
        let err = stderr(&o);
        assert!(err.contains("line 2: the model is not finite at this state (C_qd["), "{err}");
        assert!(err.contains("1 input line could not be evaluated"), "{err}");
        let out: Vec<serde_json::Value> =
            stdout(&o).lines().map(|l| serde_json::from_str(l).unwrap_or_else(|e| panic!("{e}: {l}"))).collect();
        assert_eq!(out.iter().map(|v| v["line"].clone()).collect::<Vec<_>>(), [1, 3, 4].map(serde_json::Value::from));
        assert_eq!(out[0]["id"], "first");
        assert_eq!(out[1]["id"], serde_json::json!({"run": 7, "k": [1, 2]}));
        assert!(out[2].get("id").is_some_and(serde_json::Value::is_null), "{}", out[2]);
        assert!(!stdout(&o).replace("\"id\":null", "").contains("null"), "{}", stdout(&o));
    }
    // Without an id there is no id key.
    let o = excavator_with_stdin(&["eval", "--machine", "pc05"], "{\"q\":[0,-1,-1],\"qd\":[0,0,0]}\n");
    assert!(stdout(&o).starts_with("{\"line\":1,\"D\":"), "{}", stdout(&o));
}

/// Class 1 (readers) of issue 18: a line far longer than any state, without a newline, is
/// one bad line quoted in part, not an abort; the lines after it are evaluated.
#[test]
fn readers_eval_bounds_its_lines() {
    let mut input = "x".repeat(20 << 20);
    input.push_str("\n\u{0}{\n{\"q\":[0,-1,-1],\"qd\":[0,0,0]}\n");
    input.push_str(&format!("{{\"q\":[0,-1,-1],\"qd\":[0,0,0],\"{}\":1}}\n", "k".repeat(10_000)));
    input.push_str(&"y".repeat(1 << 20));
    let o = excavator_with_stdin(&["eval", "--machine", "pc05"], &input);
    no_panic(&o);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let err = stderr(&o);
    assert!(err.contains("line 1: the line is 20971520 bytes long, more than the 65536"), "{err}");
    assert!(err.contains("line 5: the line is 1048576 bytes long"), "{err}");
    assert!(err.contains("line 2: "), "{err}");
    assert!(err.contains("line 4: unknown field"), "{err}");
    assert!(err.len() < 2000, "stderr echoes the input: {} bytes", err.len());
    assert!(stdout(&o).starts_with("{\"line\":3,"), "{}", stdout(&o));
    assert!(err.contains("4 input lines could not be evaluated"), "{err}");
}

#[test]
fn eval_of_good_input_exits_0() {
    let o = excavator_with_stdin(&["eval", "--spec", "machine-specs/pc05.yaml"], "{\"q\":[0,-1,-1],\"qd\":[0,0,0]}\n");
    no_panic(&o);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert_eq!(stdout(&o).lines().count(), 1);
}

/// A pose outside the limits is evaluated (the model is defined there) and flagged.
#[test]
fn eval_flags_states_outside_the_joint_limits() {
    // pc05: boom [-25.9, 60.5] deg, arm [-146.3, -31.1] deg, bucket [-158.3, 41] deg.
    let input = "{\"q\":[0.5,-1.5,-1.0],\"qd\":[0,0,0]}\n{\"q\":[2.0,0.0,-1.0],\"qd\":[0,0,0]}\n";
    let o = excavator_with_stdin(&["eval", "--spec", "machine-specs/pc05.yaml"], input);
    no_panic(&o);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let lines: Vec<serde_json::Value> =
        stdout(&o).lines().map(|l| serde_json::from_str(l).unwrap_or_else(|e| panic!("{e}: {l}"))).collect();
    assert_eq!(lines.len(), 2);
    assert_eq!(lines[0]["outside_limits"], serde_json::json!([]));
    assert_eq!(lines[1]["outside_limits"], serde_json::json!(["boom", "arm"]));
}

/// A device never ends and a FIFO blocks until someone writes: neither is read.
#[cfg(unix)]
#[test]
fn a_device_or_a_pipe_as_a_spec_is_a_usage_error_not_a_hang() {
    let o = excavator(&["check", "/dev/zero"]);
    no_panic(&o);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("/dev/zero: is not a regular file"), "{}", stderr(&o));
    let dir = std::env::temp_dir().join(format!("excavator-cli-fifo-{}", std::process::id()));
    let _ = std::fs::create_dir_all(&dir);
    let fifo = dir.join("spec.yaml");
    if std::process::Command::new("mkfifo").arg(&fifo).status().is_ok_and(|s| s.success()) {
        let o = excavator(&["check", &fifo.to_string_lossy()]);
        assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn eval_needs_a_valid_spec() {
    let o = excavator_with_stdin(&["eval", "--spec", "tests/corpus/invalid/negative_mass.yaml"], "");
    no_panic(&o);
    assert_eq!(o.status.code(), Some(1));
    let o = excavator_with_stdin(&["eval"], "");
    assert_eq!(o.status.code(), Some(2));
}

#[test]
fn urdf_writes_the_linkage() {
    let o = excavator(&["urdf", "machine-specs/pc05.yaml"]);
    no_panic(&o);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let out = stdout(&o);
    assert!(out.contains("<robot name=\"pc05\">"), "{out}");
    for name in ["boom_joint", "arm_joint", "bucket_joint", "bucket_tip"] {
        assert!(out.contains(&format!("\"{name}\"")), "{name} missing");
    }
    let o = excavator(&["urdf", "tests/corpus/invalid/dead_point.yaml"]);
    assert_eq!(o.status.code(), Some(1));
}

#[test]
fn machines_lists_the_built_in_machines() {
    let o = excavator(&["machines"]);
    no_panic(&o);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let out = stdout(&o);
    assert!(out.starts_with("pc05\tmachine-specs/pc05.yaml\tKomatsu PC05-7"), "{out}");
    for line in out.lines() {
        let fields: Vec<&str> = line.split('\t').collect();
        assert_eq!(fields.len(), 3, "{line}");
        assert!(workspace_root().join(fields[1]).is_file(), "{line}: no such spec");
    }
}

/// The numbers of one `eval` output line, in order.
fn numbers(line: &str) -> Vec<f64> {
    fn walk(v: &serde_json::Value, out: &mut Vec<f64>) {
        match v {
            serde_json::Value::Number(n) => out.extend(n.as_f64()),
            serde_json::Value::Array(a) => a.iter().for_each(|x| walk(x, out)),
            serde_json::Value::Object(o) => o.values().for_each(|x| walk(x, out)),
            _ => {}
        }
    }
    let v: serde_json::Value = serde_json::from_str(line).unwrap_or_else(|e| panic!("{e}: {line}"));
    let mut out = Vec::new();
    walk(&v, &mut out);
    out
}

#[test]
fn eval_of_the_generated_code_prints_what_the_reference_model_prints() {
    let input = "{\"q\":[0.5,-1.5,-1.0],\"qd\":[0.1,0.2,0.3]}\n\
                 {\"q\":[1]}\n\
                 {\"q\":[-0.3,-2.2,0.4],\"qd\":[-0.5,0.7,-1.1],\"qdd\":[2,-1,3]}\n";
    let generated = excavator_with_stdin(&["eval", "--machine", "pc05"], input);
    let reference = excavator_with_stdin(&["eval", "--spec", "machine-specs/pc05.yaml"], input);
    for o in [&generated, &reference] {
        no_panic(o);
        assert_eq!(o.status.code(), Some(1), "{}", stderr(o));
    }
    assert_eq!(stderr(&generated), stderr(&reference));
    let (a, b) = (stdout(&generated), stdout(&reference));
    assert_eq!(a.lines().count(), 2, "{a}");
    for (la, lb) in a.lines().zip(b.lines()) {
        // The same keys in the same order, the same numbers to rounding.
        let keys = |l: &str| l.split('"').skip(1).step_by(2).map(str::to_owned).collect::<Vec<_>>();
        assert_eq!(keys(la), keys(lb));
        let (na, nb) = (numbers(la), numbers(lb));
        assert_eq!(na.len(), nb.len());
        let scale = nb.iter().fold(1.0f64, |m, x| m.max(x.abs()));
        for (x, y) in na.iter().zip(&nb) {
            assert!((x - y).abs() <= 1e-10 * scale, "{x} vs {y}\n{la}\n{lb}");
        }
    }
}

#[test]
fn eval_of_an_unknown_machine_or_of_both_is_a_usage_error() {
    let o = excavator_with_stdin(&["eval", "--machine", "pc06"], "");
    no_panic(&o);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("no built-in machine is called \"pc06\" (the built-in machines are pc05"),
        "{}",
        stderr(&o)
    );
    let o = excavator_with_stdin(&["eval", "--machine", "pc05", "--spec", "machine-specs/pc05.yaml"], "");
    assert_eq!(o.status.code(), Some(2));
}

#[test]
fn expand_prints_the_checked_in_expansion() {
    let dir = workspace_root().join("generated/pc05");
    let o = Command::new(env!("CARGO_BIN_EXE_excavator"))
        .args(["expand", "../../machine-specs/pc05.yaml"])
        .current_dir(&dir)
        .output()
        .unwrap_or_else(|e| panic!("cannot run excavator: {e}"));
    no_panic(&o);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let expected = std::fs::read_to_string(dir.join("expanded.rs")).unwrap_or_else(|e| panic!("{e}"));
    assert!(stdout(&o) == expected, "`excavator expand` differs from generated/pc05/expanded.rs");
}

#[test]
fn expand_of_a_bad_spec_reports_it() {
    let o = excavator(&["expand", "tests/corpus/invalid/many_errors.yaml"]);
    no_panic(&o);
    assert_eq!(o.status.code(), Some(1));
    let expected = std::fs::read_to_string(workspace_root().join("tests/corpus/invalid/many_errors.expected"))
        .unwrap_or_else(|e| panic!("{e}"));
    assert!(stderr(&o).starts_with(&expected), "{}", stderr(&o));
    let o = excavator(&["expand", "machine-specs/no-such-machine.yaml"]);
    assert_eq!(o.status.code(), Some(2));
}

/// `check --format json` reports each cylinder loop's margins by the cylinder's name, and
/// the built-in PC05 meets the twice-the-valve-gain its spec declares.
#[test]
fn check_reports_the_cylinder_loops_margins_as_json() {
    let o = excavator(&["check", "--format", "json", "machine-specs/pc05.yaml"]);
    no_panic(&o);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap_or_else(|e| panic!("{e}: {}", stdout(&o)));
    for name in ["boom", "arm", "bucket"] {
        let c = &v["stability"]["cylinders"][name];
        let limit = c["valve_gain_limit"].as_f64().unwrap_or(f64::INFINITY);
        let radius = c["worst_pole_radius"].as_f64().unwrap_or(f64::NAN);
        assert!(limit > 2.0, "{name}: valve-gain limit {limit}\n{v}");
        assert!(radius > 0.0 && radius < 1.0, "{name}: worst pole radius {radius}\n{v}");
    }
}

/// `check` prints the datasheet figures (ISO 7135's working range, ISO 6015's digging
/// forces) in its text summary and, in SI, under `working_range` and `digging_forces` in
/// its JSON: the two say the same, to the text's rounding.
#[test]
fn check_prints_the_working_range_and_digging_forces_as_text_and_json() {
    let text = excavator(&["check", "machine-specs/pc05.yaml"]);
    assert_eq!(text.status.code(), Some(0), "{}", stderr(&text));
    let json = excavator(&["check", "--format", "json", "machine-specs/pc05.yaml"]);
    assert_eq!(json.status.code(), Some(0), "{}", stderr(&json));
    let v: serde_json::Value =
        serde_json::from_str(&stdout(&json)).unwrap_or_else(|e| panic!("{e}: {}", stdout(&json)));
    let printed = |label: &str| -> f64 {
        let out = stdout(&text);
        let line =
            out.lines().find(|l| l.trim_start().starts_with(label)).unwrap_or_else(|| panic!("no {label}: {out}"));
        let number = line[line.find(label).map_or(0, |i| i + label.len())..].split_whitespace().next().unwrap_or("");
        number.parse().unwrap_or_else(|e| panic!("{label}: {number:?}: {e}"))
    };
    for (key, label) in [
        ("max_digging_reach", "max digging reach"),
        ("max_reach_at_ground", "max reach at ground"),
        ("max_digging_depth", "max digging depth"),
        ("max_vertical_wall_depth", "max vertical wall depth"),
        ("max_cutting_height", "max cutting height"),
        ("max_dumping_height", "max dumping height"),
    ] {
        let metres = v["working_range"][key].as_f64().unwrap_or_else(|| panic!("{key}: {v}"));
        assert!((metres - printed(label)).abs() <= 5e-4, "{key}: {metres} m against the text's {}", printed(label));
    }
    for (key, label) in [("bucket_digging_force", "bucket digging force"), ("arm_digging_force", "arm digging force")] {
        let newtons = v["digging_forces"][key].as_f64().unwrap_or_else(|| panic!("{key}: {v}"));
        assert!(
            (newtons / 1e3 - printed(label)).abs() <= 5e-3,
            "{key}: {newtons} N against the text's {} kN",
            printed(label)
        );
    }
}

/// `check --diagram` draws the working-range diagram as SVG, or PNG for a `.png` name, and
/// a place it cannot write is a usage error naming the path, not a panic.
#[test]
fn check_draws_the_working_range_diagram_or_says_why_not() {
    let dir = std::env::temp_dir().join(format!("excavator-diagram-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap_or_else(|e| panic!("{e}"));
    let svg = dir.join("range.svg");
    let o = excavator(&["check", "machine-specs/pc05.yaml", "--diagram", &svg.to_string_lossy()]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let text = std::fs::read_to_string(&svg).unwrap_or_else(|e| panic!("{e}"));
    assert!(text.starts_with("<svg") && text.contains("max dumping height"), "{}", &text[..200.min(text.len())]);
    let png = dir.join("range.png");
    let o = excavator(&["check", "machine-specs/pc05.yaml", "--diagram", &png.to_string_lossy()]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let bytes = std::fs::read(&png).unwrap_or_else(|e| panic!("{e}"));
    assert!(bytes.starts_with(b"\x89PNG"));
    let nowhere = dir.join("no-such-dir/range.svg");
    let o = excavator(&["check", "machine-specs/pc05.yaml", "--diagram", &nowhere.to_string_lossy()]);
    no_panic(&o);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("no-such-dir/range.svg") && stderr(&o).contains("cannot write the diagram"),
        "{}",
        stderr(&o)
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// `check --format json` on an invalid spec prints every error as an object (file, line,
/// column, path, message) on stdout, the same errors as the text on stderr, and exits 1.
#[test]
fn check_reports_an_invalid_specs_errors_as_json() {
    let o = excavator(&["check", "--format", "json", "tests/corpus/invalid/many_errors.yaml"]);
    no_panic(&o);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap_or_else(|e| panic!("{e}: {}", stdout(&o)));
    let errors = v["errors"].as_array().unwrap_or_else(|| panic!("no errors: {v}"));
    let text: Vec<String> = stderr(&o).lines().filter(|l| !l.starts_with("error:")).map(String::from).collect();
    assert_eq!(errors.len(), text.len(), "{v}\n{}", stderr(&o));
    for (e, line) in errors.iter().zip(&text) {
        let as_text = format!(
            "{}:{}:{}: {}: {}",
            e["file"].as_str().unwrap_or(""),
            e["line"],
            e["column"],
            e["path"].as_str().unwrap_or(""),
            e["message"].as_str().unwrap_or("")
        );
        assert_eq!(&as_text, line);
    }
    let valid = excavator(&["check", "--format", "json", "machine-specs/pc05.yaml"]);
    let v: serde_json::Value = serde_json::from_str(&stdout(&valid)).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(v["errors"], serde_json::json!([]));
}
