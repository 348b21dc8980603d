//! The CAN runtime's commands: dbc, sil, replay, run and sim-machine; their outputs, and a
//! clear message with the right exit code for every bad input.

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

fn excavator(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_excavator")).args(args).output().unwrap()
}

fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("excavator-can-cli-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn spec(name: &str) -> String {
    excavator_tests::workspace_root().join("machine-specs").join(name).display().to_string()
}

#[test]
fn dbc_writes_the_layout() {
    let o = excavator(&["dbc"]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let dbc = text(&o.stdout);
    assert!(dbc.contains("BU_: PC MACHINE"));
    assert!(dbc.contains("BO_ 385 boom_status: 8 MACHINE"));
    assert!(dbc.contains(" SG_ boom_force_setpoint : 48|16@1- (2,0) [-60000|60000] \"N\" MACHINE"));
    let o = excavator(&["dbc", &spec("large.yaml")]);
    assert_eq!(o.status.code(), Some(0));
    let o = excavator(&["dbc", "no/such/spec.yaml"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o.stderr).contains("no/such/spec.yaml: cannot read the spec"), "{}", text(&o.stderr));
}

#[test]
fn sil_records_the_bus_and_compares_with_the_simulation() {
    let dir = scratch("sil");
    let log = dir.join("dig.log");
    let o =
        excavator(&["sil", "--machine", "pc05", "--task", "dig", "--duration", "2", "--log", log.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let out = text(&o.stdout);
    assert!(out.contains("the validator predicts 40.7 %"), "{out}");
    assert!(out.contains("SIL vs in-process simulation: tip differs by"), "{out}");
    assert!(out.contains("watchdog: never tripped"), "{out}");
    let lines = std::fs::read_to_string(&log).unwrap();
    assert_eq!(lines.lines().count(), 200 * 4 + 20 + 200 * 4);
    assert!(lines.starts_with("(0.000000) virtual 181#"));
    assert!(std::fs::read_to_string(dir.join("dig.log.dbc")).unwrap().contains("BO_ 512 axis_command: 1 PC"));
    assert!(dir.join("dig.log.events").exists());

    // The log decodes back.
    let rep = dir.join("replay");
    let o = excavator(&["replay", log.to_str().unwrap(), "--machine", "pc05", "--out", rep.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let csv = std::fs::read_to_string(rep.join("replay.csv")).unwrap();
    let header = csv.lines().next().unwrap_or_default();
    assert!(header.starts_with("time [s],boom_angle [rad],boom_ram_force [N],"), "{header}");
    assert_eq!(csv.lines().count(), 1 + 200);
    assert!(rep.join("replay_signals.png").exists() && rep.join("replay_signals.svg").exists());

    // Any spec runs on the reference model and the layout codec.
    let o = excavator(&[
        "sil",
        "--spec",
        &spec("mini.yaml"),
        "--duration",
        "1",
        "--log",
        dir.join("mini.log").to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    assert!(text(&o.stdout).contains("the layout codec"));
}

#[test]
fn bad_arguments_are_usage_errors() {
    let dir = scratch("usage");
    let log = dir.join("x.log");
    let log = log.to_str().unwrap();
    for (args, expected) in [
        (vec!["sil"], "--log <FILE>"),
        (vec!["sil", "--machine", "nope", "--log", log], "no built-in machine is called \"nope\""),
        (vec!["sil", "--duration", "-1", "--log", log], "--duration: must be a positive number"),
        (vec!["sil", "--duration", "1e9", "--log", log], "would record 1e12 samples"),
        (vec!["run", "--can", "virtual", "--duration", "1e-9", "--log", log], "would take no axis sample"),
        (vec!["sil", "--soil", "mud", "--log", log], "no soil is called \"mud\""),
        (vec!["sil", "--timeout-samples", "0", "--log", log], "--timeout-samples"),
        (vec!["sil", "--log", "/no/such/dir/x.log"], "/no/such/dir/x.log: cannot write the candump log"),
        (vec!["run", "--can", "nosuchcan0", "--log", log], "--can nosuchcan0: opening the CAN interface"),
        (vec!["sim-machine", "--can", "nosuchcan0", "--log", log], "--can nosuchcan0: opening the CAN interface"),
        (vec!["run", "--log", log], "--can <IFACE|virtual>"),
        (vec!["replay", "/no/such.log"], "/no/such.log: cannot read the log"),
    ] {
        let o = excavator(&args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", text(&o.stderr));
        assert!(text(&o.stderr).contains(expected), "{args:?}: {}", text(&o.stderr));
    }
}

#[test]
fn replay_reports_bad_lines_and_frames_with_their_line_numbers() {
    let dir = scratch("replay");
    let log = dir.join("bad.log");
    std::fs::write(
        &log,
        "(0.000000) can0 181#0000000000000000\n\
         not a frame\n\
         (0.010000) can0 181#00\n\
         (0.020000) can0 555#00\n\
         (0.030000) can0 181#FF7F000000000000\n",
    )
    .unwrap();
    let o = excavator(&["replay", log.to_str().unwrap(), "--out", dir.join("o").to_str().unwrap(), "--no-plots"]);
    assert_eq!(o.status.code(), Some(1), "{}", text(&o.stderr));
    let err = text(&o.stderr);
    let at = |n: usize| format!("{}:{n}: ", log.display());
    assert!(
        err.contains(&format!("{}expected a timestamp (seconds.micros) in parentheses, got \"not\"", at(2))),
        "{err}"
    );
    assert!(
        err.contains(&format!("{}181#00 does not decode: boom_status: expected 8 data bytes, got 1", at(3))),
        "{err}"
    );
    assert!(err.contains(&format!("{}555#00 not in the layout", at(4))), "{err}");
    assert!(err.contains(&format!("{}181#FF7F000000000000 does not decode: boom_status.boom_angle", at(5))), "{err}");
    assert!(err.contains("1 malformed line"), "{err}");
    // The good frame is in the CSV; the bad ones are not.
    let csv = std::fs::read_to_string(dir.join("o").join("replay.csv")).unwrap();
    assert_eq!(csv.lines().count(), 2);
    assert!(csv.lines().nth(1).unwrap_or_default().starts_with("0.000000,0,0,0,0,"));
}

#[test]
fn run_and_sim_machine_on_the_virtual_bus_report_their_timing() {
    let dir = scratch("rt");
    for command in ["run", "sim-machine"] {
        let log = dir.join(format!("{command}.log"));
        let o = excavator(&[command, "--can", "virtual", "--duration", "0.3", "--log", log.to_str().unwrap()]);
        assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
        let out = text(&o.stdout);
        assert!(out.contains("controller: 30 samples of 10000 µs,") && out.contains("deadline misses"), "{out}");
        assert!(out.contains("start jitter mean"), "{out}");
        assert!(std::fs::read_to_string(&log).unwrap().lines().count() > 200);
    }
}

/// Waits until the log being written as `name` (a temporary `.<name>.<pid>-<n>.partial`
/// beside it until the run ends) has `n` lines.
fn wait_for_lines(dir: &Path, name: &str, n: usize) -> bool {
    let partial = |e: &std::fs::DirEntry| {
        let f = e.file_name().to_string_lossy().into_owned();
        f.starts_with(&format!(".{name}.")) && f.ends_with(".partial")
    };
    for _ in 0..200 {
        let logs = std::fs::read_dir(dir).into_iter().flatten().flatten().filter(partial);
        if logs.into_iter().any(|e| std::fs::read_to_string(e.path()).is_ok_and(|t| t.lines().count() >= n)) {
            return true;
        }
        std::thread::sleep(std::time::Duration::from_millis(50));
    }
    false
}

#[test]
fn sigint_puts_the_machine_in_the_safe_state_and_is_logged() {
    let dir = scratch("sigint");
    let log = dir.join("run.log");
    let child = Command::new(env!("CARGO_BIN_EXE_excavator"))
        .args(["run", "--can", "virtual", "--duration", "60", "--log", log.to_str().unwrap()])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // The log is buffered: wait until the run has written some of it.
    let started = wait_for_lines(&dir, "run.log", 1);
    let _ = Command::new("kill").args(["-INT", &child.id().to_string()]).status();
    let o = child.wait_with_output().unwrap();
    assert!(started, "the run never wrote its log");
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let out = text(&o.stdout);
    assert!(out.contains("watchdog: safe state at") && out.contains("interrupted (SIGINT)"), "{out}");
    let events = std::fs::read_to_string(dir.join("run.log.events")).unwrap();
    assert!(events.contains("pc safe_state: interrupted (SIGINT) (interrupted); axis enable cleared"), "{events}");
    assert!(events.contains("machine axis_watchdog: valves held at zero (disabled)"), "{events}");
    // After the trip only the axis enable goes out, at 0.
    let frames = std::fs::read_to_string(&log).unwrap();
    assert!(frames.lines().rev().take(5).any(|l| l.ends_with(" 200#00")), "{frames}");
}

/// Issue 22's "the same from a `sil` candump log": the excitation run over the virtual bus
/// against a plant 20 % heavier with 50 % more friction, identified from the status frames
/// alone and scored against the plant's spec.
#[test]
fn a_sil_candump_log_identifies_the_plant() {
    let dir = scratch("identify-sil");
    let p = |f: &str| dir.join(f).display().to_string();
    let perturb = "mass=+20%,friction=+50%";
    let sil = excavator(&["sil", "--task", "excite", "--soil", "none", "--perturb", perturb, "--log", &p("ex.log")]);
    assert_eq!(sil.status.code(), Some(0), "{}", text(&sil.stderr));
    // The plant's spec, from a run of the same perturbation.
    let plant =
        excavator(&["simulate", "--duration", "0.01", "--no-plots", "--perturb", perturb, "--out", &p("plant")]);
    assert_eq!(plant.status.code(), Some(0), "{}", text(&plant.stderr));
    let o = excavator(&["identify", &p("ex.log"), "--truth", &p("plant/plant.yaml")]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let out = text(&o.stdout);
    assert!(out.contains("samples at 10 ms"), "{out}");
    let line = out.lines().find(|l| l.starts_with("against")).unwrap_or_else(|| panic!("no score in\n{out}"));
    // "… worst relative error): D 0.17 %, G 0.21 % (the spec's own …"
    let percent = |what: &str| -> f64 {
        let at = line.find(what).unwrap_or_else(|| panic!("no {what} in {line}")) + what.len();
        line[at..].split(' ').next().and_then(|v| v.parse().ok()).unwrap_or_else(|| panic!("{line}"))
    };
    assert!(percent("): D ") < 3.0 && percent(", G ") < 3.0, "{line}");
    let friction = out.lines().find(|l| l.starts_with("friction against")).unwrap_or_default();
    let parts: Vec<&str> = friction.split([',', ';']).filter(|p| p.contains('%')).collect();
    assert_eq!(parts.len(), 6, "{friction}");
    for part in parts {
        let v: f64 =
            part.trim().trim_end_matches('%').rsplit(' ').nth(1).and_then(|v| v.parse().ok()).unwrap_or(f64::NAN);
        assert!(v.abs() < 10.0, "{part} in {friction}");
    }
    let bad = excavator(&["sil", "--perturb", "mass=20", "--log", &p("x.log")]);
    assert_eq!(bad.status.code(), Some(2), "{}", text(&bad.stderr));
    assert!(text(&bad.stderr).contains("--perturb: \"mass=20\": the change must be a percentage"));
}
