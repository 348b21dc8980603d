//! Class 5, signals and the safe state: SIGTERM and SIGHUP (what systemd, docker and `kill`
//! send) are handled as SIGINT is — the axis enable cleared on the bus, the valves held at
//! zero, every log flushed in whole lines and put in place with its `.events` and manifest,
//! exit 0.

use excavator_can::candump::parse_line;
use excavator_can::codec::{Codec, LayoutCodec};

use crate::harness::{Case, Check, Ran, run_class, workspace_root};

/// The PC05's layout: the codec the logs are decoded with.
fn codec() -> Result<LayoutCodec, String> {
    let path = workspace_root().join("machine-specs/pc05.yaml");
    let loaded = excavator_spec::load(&path, "pc05.yaml").map_err(|d| d.to_string())?;
    Ok(LayoutCodec::new(&loaded.spec.can))
}

/// The log ends with a whole line; every line parses; after the safe state was logged the
/// axis enable is 0 in every frame that carries it, and at least one did.
fn enable_cleared(ran: &Ran, log: &str, signal: &str) -> Result<(), String> {
    let text = std::fs::read_to_string(ran.dir.join(log)).map_err(|e| format!("{log}: {e}"))?;
    if !text.ends_with('\n') {
        return Err(format!("{log} does not end with a whole line"));
    }
    let events = std::fs::read_to_string(ran.dir.join(format!("{log}.events"))).map_err(|e| format!("events: {e}"))?;
    let safe = format!("safe_state: interrupted ({signal}) (interrupted); axis enable cleared");
    let trip_line = events.lines().find(|l| l.contains(&safe)).ok_or_else(|| format!("no {safe:?} in\n{events}"))?;
    if !events.lines().any(|l| l.contains("valves held at zero")) {
        return Err(format!("the machine never held its valves at zero:\n{events}"));
    }
    let trip = micros(trip_line).ok_or_else(|| format!("the trip has no time: {trip_line:?}"))?;
    let codec = codec()?;
    let enable = codec.layout().messages.iter().position(|m| m.name == "axis_command").ok_or("no axis_command")?;
    let mut after = 0;
    for (k, line) in text.lines().enumerate() {
        let (time, _, frame) = parse_line(line).map_err(|e| format!("{log}:{}: {e}", k + 1))?.ok_or("blank line")?;
        let Ok(d) = codec.decode(&frame) else { continue };
        if d.message == enable && time >= trip {
            after += 1;
            if d.values()[0] != 0.0 {
                return Err(format!("{log}:{}: the axis enable is {} after the trip", k + 1, d.values()[0]));
            }
        }
    }
    if after == 0 {
        return Err(format!("{log}: no axis enable frame after the trip"));
    }
    Ok(())
}

/// The µs of a log line's `(seconds.micros)`.
fn micros(line: &str) -> Option<u64> {
    let (s, us) = line.strip_prefix('(')?.split(')').next()?.split_once('.')?;
    Some(s.parse::<u64>().ok()? * 1_000_000 + us.parse::<u64>().ok()?)
}

fn stopped(name: &str, args: &[&str], signal: &str, check: Check) -> Case {
    Case::new(name, args)
        .signal_when(signal, ".x.log.")
        .exit(0)
        .stdout_has(&format!("interrupted (SIG{signal})"))
        .must_create("x.log")
        .must_create("x.log.events")
        .must_create("x.log.manifest")
        .check(check)
}

pub fn cases() -> Vec<Case> {
    let run = ["run", "--can", "virtual", "--duration", "50", "--log", "{dir}/x.log"];
    let machine = ["sim-machine", "--can", "virtual", "--duration", "50", "--log", "{dir}/x.log"];
    let sil = ["sil", "--duration", "600", "--log", "{dir}/x.log"];
    vec![
        stopped("run-sigterm", &run, "TERM", |r| enable_cleared(r, "x.log", "SIGTERM")),
        stopped("run-sighup", &run, "HUP", |r| enable_cleared(r, "x.log", "SIGHUP")),
        stopped("run-sigint", &run, "INT", |r| enable_cleared(r, "x.log", "SIGINT")),
        stopped("sim-machine-sigterm", &machine, "TERM", |r| enable_cleared(r, "x.log", "SIGTERM")),
        stopped("sim-machine-sighup", &machine, "HUP", |r| enable_cleared(r, "x.log", "SIGHUP")),
        stopped("sim-machine-sigint", &machine, "INT", |r| enable_cleared(r, "x.log", "SIGINT")),
        stopped(
            "run-spec-sigterm",
            &[
                "run",
                "--spec",
                "{root}/machine-specs/pc05.yaml",
                "--can",
                "virtual",
                "--duration",
                "50",
                "--log",
                "{dir}/x.log",
            ],
            "TERM",
            |r| enable_cleared(r, "x.log", "SIGTERM"),
        ),
        stopped(
            "run-free-task-sighup",
            &["run", "--task", "free", "--can", "virtual", "--duration", "50", "--log", "{dir}/x.log"],
            "HUP",
            |r| enable_cleared(r, "x.log", "SIGHUP"),
        ),
        stopped("sil-sigterm", &sil, "TERM", |r| enable_cleared(r, "x.log", "SIGTERM"))
            .must_create("x.log.dbc")
            .stdout_has("stopped early by SIGTERM"),
        stopped("sil-sighup", &sil, "HUP", |r| enable_cleared(r, "x.log", "SIGHUP")).must_create("x.log.dbc"),
        // A run that replaces an old log: the old one stays until the stopped run is complete.
        stopped("run-sigterm-replaces-an-old-log", &run, "TERM", |r| enable_cleared(r, "x.log", "SIGTERM"))
            .file("x.log", "(0.000000) virtual 181#0000000000000000\n"),
        // The default name: found by its prefix once the run is under way.
        Case::new("run-default-log-sigterm", &["run", "--can", "virtual", "--duration", "50"])
            .signal_when("TERM", ".excavator-run-")
            .exit(0)
            .stdout_has("interrupted (SIGTERM)")
            .may_create("excavator-run-*")
            .check(|r| {
                let logs: Vec<String> = std::fs::read_dir(&r.dir)
                    .map_err(|e| e.to_string())?
                    .filter_map(Result::ok)
                    .map(|e| e.file_name().to_string_lossy().into_owned())
                    .filter(|n| n.starts_with("excavator-run-") && n.ends_with(".log"))
                    .collect();
                match logs.as_slice() {
                    [log] => enable_cleared(r, log, "SIGTERM"),
                    _ => Err(format!("expected one log, found {logs:?}")),
                }
            }),
    ]
}

#[test]
fn signals() {
    run_class("signals", cases());
}
