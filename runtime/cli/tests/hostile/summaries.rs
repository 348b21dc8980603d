//! Class 8, summaries never mislead: a figure with no samples is "n/a", never 0.0; rates
//! are over the time actually run; option values that can never work are refused.

use crate::harness::{Case, Ran, run_class};

/// The summary row that starts with `name`, trimmed.
fn row<'a>(text: &'a str, name: &str) -> Option<&'a str> {
    text.lines().find(|l| l.starts_with(name)).map(str::trim_end)
}

/// Each row named must end with n/a in every column (one run, or the three of `compare`).
fn rows_are_n_a(ran: &Ran, names: &[&str]) -> Result<(), String> {
    for name in names {
        let r = row(&ran.stdout, name).ok_or_else(|| format!("no row {name:?}"))?;
        let values: Vec<&str> = r[name.len()..].split("  ").map(str::trim).filter(|v| !v.is_empty()).collect();
        if values.is_empty() || values.iter().any(|v| *v != "n/a") {
            return Err(format!("{name}: {values:?}, expected n/a"));
        }
    }
    Ok(())
}

const FREE: [&str; 2] = ["tip error, free motion, RMS [mm]", "tip error, free motion, max [mm]"];
const SOIL: [&str; 2] = ["tip error, in the soil, RMS [mm]", "tip error, in the soil, max [mm]"];

fn free_is_n_a(ran: &Ran) -> Result<(), String> {
    rows_are_n_a(ran, &FREE)
}

fn soil_is_n_a(ran: &Ran) -> Result<(), String> {
    rows_are_n_a(ran, &SOIL)
}

/// The summary of a full run has numbers where it has samples.
fn free_is_measured(ran: &Ran) -> Result<(), String> {
    match rows_are_n_a(ran, &FREE) {
        Ok(()) => Err("a run with free motion shows n/a".into()),
        Err(_) => Ok(()),
    }
}

pub fn cases() -> Vec<Case> {
    let simulate = |name: &str, extra: &[&str]| {
        let mut c = Case::new(name, &["simulate", "--out", "{dir}/out", "--no-plots"]).exit(0).may_create("out/*");
        c.args.extend(extra.iter().map(|s| (*s).to_owned()));
        c
    };
    let mut cases = vec![
        // Under a second there is no free motion to measure (the first second is settling).
        simulate("simulate-half-a-second", &["--duration", "0.5"]).check(free_is_n_a),
        simulate("simulate-one-sample", &["--duration", "0.001"]).check(free_is_n_a),
        simulate("simulate-free-task-no-soil", &["--task", "free", "--soil", "none", "--duration", "2"])
            .check(soil_is_n_a),
        simulate("simulate-cut-no-soil", &["--task", "cut", "--soil", "none", "--duration", "1.5"]).check(soil_is_n_a),
        simulate("simulate-two-seconds-measures-free-motion", &["--duration", "2"]).check(free_is_measured),
        {
            let mut c = Case::new("compare-half-a-second", &["compare", "--out", "{dir}/out", "--no-plots"])
                .exit(0)
                .may_create("out/*")
                .check(free_is_n_a);
            c.args.extend(["--duration", "0.5"].map(str::to_owned));
            c
        },
        Case::new("sil-half-a-second", &["sil", "--duration", "0.5", "--log", "{dir}/s.log"])
            .exit(0)
            .stdout_has("0.5 s simulated")
            .stdout_has("watchdog: never tripped")
            .may_create("s.log*"),
    ];
    // A watchdog N that trips every run is refused before anything is opened or written.
    for (name, args) in [
        ("sil", vec!["sil", "--log", "{dir}/x.log"]),
        ("sil-spec", vec!["sil", "--spec", "{root}/machine-specs/mini.yaml", "--log", "{dir}/x.log"]),
        ("sil-large", vec!["sil", "--machine", "large", "--log", "{dir}/x.log"]),
        ("run-virtual", vec!["run", "--can", "virtual", "--log", "{dir}/x.log"]),
        ("sim-machine-virtual", vec!["sim-machine", "--can", "virtual", "--log", "{dir}/x.log"]),
        ("run-no-such-can", vec!["run", "--can", "nosuchcan0", "--log", "{dir}/x.log"]),
    ] {
        let mut c = Case::new(&format!("{name}-timeout-samples-1"), &args)
            .exit(2)
            .stderr_has("--timeout-samples 1: the watchdog would put the machine in the safe state in every run")
            .stderr_has("(cycle 100 ms) is 100 ms old just before each of its frames")
            .stderr_has("needs at least 2");
        c.args.extend(["--timeout-samples", "1"].map(str::to_owned));
        cases.push(c);
    }
    // The least N runs, and holds.
    cases.push(
        Case::new(
            "sil-timeout-samples-2",
            &["sil", "--duration", "1", "--timeout-samples", "2", "--log", "{dir}/x.log"],
        )
        .exit(0)
        .stdout_has("watchdog: never tripped")
        .may_create("x.log*"),
    );
    // An existing log is not touched by a refused N.
    cases.push(
        Case::new("sil-timeout-samples-1-keeps-the-log", &["sil", "--timeout-samples", "1", "--log", "{dir}/x.log"])
            .exit(2)
            .file("x.log", "(0.000000) can0 200#01\n")
            .unchanged("x.log"),
    );
    cases
}

#[test]
fn summaries() {
    run_class("summaries", cases());
}

/// The bus load after SIGINT is over the time the run took, not the duration asked: a run
/// stopped at a fifth of its length measures the load the bus had, not a fifth of it.
#[cfg(unix)]
#[test]
fn summaries_the_bus_load_after_sigint_is_over_the_time_run() {
    use std::process::{Command, Stdio};
    let dir = match crate::harness::fresh_dir("summaries-sigint", "run-virtual") {
        Ok(d) => d,
        Err(e) => panic!("{e}"),
    };
    let child = Command::new(env!("CARGO_BIN_EXE_excavator"))
        .args(["run", "--can", "virtual", "--duration", "10", "--log"])
        .arg(dir.join("run.log"))
        .current_dir(&dir)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn();
    let child = child.unwrap_or_else(|e| panic!("cannot start the binary: {e}"));
    std::thread::sleep(std::time::Duration::from_millis(1500));
    let killed = Command::new("kill").arg("-INT").arg(child.id().to_string()).status();
    assert!(killed.is_ok_and(|s| s.success()), "cannot send SIGINT");
    let out = child.wait_with_output().unwrap_or_else(|e| panic!("{e}"));
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert_eq!(out.status.code(), Some(0), "{stdout}\n{}", String::from_utf8_lossy(&out.stderr));
    let line = stdout.lines().find(|l| l.starts_with("bus load")).unwrap_or_default();
    // "bus load (frames this node saw) over the 1.52 s run: 34.6 % measured, …"
    let ran: f64 =
        line.split("over the ").nth(1).and_then(|r| r.split(' ').next()).and_then(|s| s.parse().ok()).unwrap_or(0.0);
    assert!((1.0..5.0).contains(&ran), "{line}");
    let measured: f64 =
        line.split(" run: ").nth(1).and_then(|r| r.split(' ').next()).and_then(|s| s.parse().ok()).unwrap_or(0.0);
    // The PC05's bus carries 35 % with actual stuffing; over the 10 s asked it would read 5 %.
    assert!((25.0..45.0).contains(&measured), "{line}");
}
