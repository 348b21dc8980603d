//! Class 4, outputs: nothing is truncated or overwritten before a run is validated; files
//! are staged and renamed into place with a manifest written last; nothing is written
//! through a symbolic link or into /dev; a full disk is exit 1 with "no space left".

use std::path::Path;
use std::process::{Command, Stdio};

use crate::harness::{Case, Ran, run_class};

/// What a previous run left: the tool must not touch it when the new run is refused.
const OLD: &str = "(0.000000) virtual 181#0000000000000000\n";
/// A victim outside the tool's files that a planted link points at.
const VICTIM: &str = "not the tool's: must stay as it is\n";
/// A minimal workspace for `excavator new`.
const WORKSPACE: &str = "[workspace]\nresolver = \"3\"\nmembers = [\n    \"generated/pc05\",\n]\n";

fn old_log(case: Case, log: &str) -> Case {
    let mut case = case;
    for ext in ["", ".dbc", ".events", ".manifest"] {
        let name = format!("{log}{ext}");
        case = case.file(&name, OLD).unchanged(&name);
    }
    case
}

fn old_out(case: Case, dir: &str, names: &[&str]) -> Case {
    let mut case = case;
    for n in names.iter().chain(&["manifest.json"]) {
        let name = format!("{dir}/{n}");
        case = case.file(&name, OLD).unchanged(&name);
    }
    case
}

fn workspace(case: Case) -> Case {
    case.file("Cargo.toml", WORKSPACE)
        .file("machine-specs/.keep", "")
        .file("generated/.keep", "")
        .unchanged("Cargo.toml")
}

/// Runs refused before anything is written, with an old log `x.log` (and its side files)
/// in place: (name, arguments, message).
const REFUSED_WITH_A_LOG: &[(&str, &[&str], &str)] = &[
    ("sil-duration-too-long-keeps-the-log", &["sil", "--duration", "1e9"], "would record 1e12 samples"),
    ("sil-negative-duration-keeps-the-log", &["sil", "--duration", "-1"], "--duration"),
    ("sil-bad-soil-keeps-the-log", &["sil", "--soil", "mud"], "no soil is called"),
    ("sil-unknown-machine-keeps-the-log", &["sil", "--machine", "nope"], "no built-in machine"),
    ("sil-bad-spec-keeps-the-log", &["sil", "--spec", "{dir}/none.yaml"], "cannot read the spec"),
    (
        "run-no-axis-sample-keeps-the-log",
        &["run", "--can", "virtual", "--duration", "1e-9"],
        "would take no axis sample",
    ),
    ("run-bad-interface-keeps-the-log", &["run", "--can", "nosuchcan0"], "--can nosuchcan0"),
    (
        "sim-machine-bad-timeout-keeps-the-log",
        &["sim-machine", "--can", "virtual", "--timeout-samples", "0"],
        "--timeout-samples",
    ),
];

/// The same with an old `--out` directory: (name, arguments, message).
const REFUSED_WITH_AN_OUT: &[(&str, &[&str], &str)] = &[
    ("simulate-duration-too-long-keeps-the-out", &["simulate", "--duration", "1e9"], "would record"),
    ("simulate-bad-perturbation-keeps-the-out", &["simulate", "--perturb", "mass=20"], "--perturb"),
];

/// Refused before anything is written: every old file as it was, nothing new.
fn refused_runs() -> Vec<Case> {
    let with = |words: &[&str], tail: [&str; 2]| -> Vec<String> {
        words.iter().chain(&tail).map(|w| (*w).to_owned()).collect()
    };
    let mut cases = Vec::new();
    for (name, words, message) in REFUSED_WITH_A_LOG {
        let mut case = Case::new(name, &[]).exit(2).stderr_has(message);
        case.args = with(words, ["--log", "{dir}/x.log"]);
        cases.push(old_log(case, "x.log"));
    }
    for (name, words, message) in REFUSED_WITH_AN_OUT {
        let mut case = Case::new(name, &[]).exit(2).stderr_has(message);
        case.args = with(words, ["--out", "{dir}/out"]);
        cases.push(old_out(case, "out", &["simulation.csv", "summary.txt"]));
    }
    cases.extend([
        old_out(
            Case::new("compare-too-long-keeps-the-out", &["compare", "--duration", "8000", "--out", "{dir}/out"])
                .exit(2)
                .stderr_has("a run records at most"),
            "out/compare-dig",
            &["impedance.csv", "comparison.txt"],
        ),
        old_out(
            Case::new(
                "replay-unknown-machine-keeps-the-out",
                &["replay", "{dir}/x.log", "--machine", "nope", "--out", "{dir}/replay"],
            )
            .file("x.log", OLD)
            .exit(2)
            .stderr_has("no built-in machine"),
            "replay",
            &["replay.csv"],
        ),
    ]);
    cases
}

/// A link planted where a file goes: refused with a message, the target untouched.
fn planted_links() -> Vec<Case> {
    let victim = |case: Case| case.file("victim", VICTIM).unchanged("victim").exit(2).stderr_has("is a symbolic link");
    let sil = ["sil", "--duration", "0.5", "--log", "{dir}/x.log"];
    let mut cases = Vec::new();
    for (name, link) in [
        ("sil-log-is-a-link", "x.log"),
        ("sil-dbc-is-a-link", "x.log.dbc"),
        ("sil-events-is-a-link", "x.log.events"),
        ("sil-manifest-is-a-link", "x.log.manifest"),
    ] {
        cases.push(victim(Case::new(name, &sil).symlink(link, "{dir}/victim")));
    }
    cases.push(
        Case::new("sil-log-is-a-dangling-link", &sil)
            .symlink("x.log", "{dir}/created-through-the-link")
            .exit(2)
            .stderr_has("is a symbolic link"),
    );
    cases.push(victim(
        Case::new("run-log-is-a-link", &["run", "--can", "virtual", "--duration", "0.2", "--log", "{dir}/x.log"])
            .symlink("x.log", "{dir}/victim"),
    ));
    let simulate = ["simulate", "--duration", "1", "--no-plots", "--out", "{dir}/out"];
    for (name, link) in [
        ("simulate-csv-is-a-link", "out/simulation.csv"),
        ("simulate-summary-is-a-link", "out/summary.txt"),
        ("simulate-manifest-is-a-link", "out/manifest.json"),
    ] {
        cases.push(victim(Case::new(name, &simulate).symlink(link, "{dir}/victim")));
    }
    // Found only when the figures are written, after the run: still nothing is left.
    cases.push(victim(
        Case::new("simulate-figure-is-a-link", &["simulate", "--task", "cut", "--duration", "1", "--out", "{dir}/out"])
            .symlink("out/fig07_arm_cylinder.png", "{dir}/victim"),
    ));
    cases.push(
        Case::new("compare-directory-is-a-link", &["compare", "--duration", "1", "--no-plots", "--out", "{dir}/out"])
            .file("elsewhere/keep", "")
            .symlink("out/compare-dig", "{dir}/elsewhere")
            .exit(2)
            .stderr_has("compare-dig: is a symbolic link"),
    );
    cases.push(victim(
        Case::new("replay-csv-is-a-link", &["replay", "{dir}/x.log", "--no-plots", "--out", "{dir}/replay"])
            .file("x.log", OLD)
            .symlink("replay/replay.csv", "{dir}/victim"),
    ));
    cases.push(workspace(
        Case::new("new-spec-is-a-dangling-link", &["new", "digger"])
            .symlink("machine-specs/digger.yaml", "{dir}/created-through-the-link")
            .exit(2)
            .stderr_has("machine-specs/digger.yaml: is a symbolic link"),
    ));
    cases.push(workspace(
        Case::new("new-crate-directory-is-a-dangling-link", &["new", "digger"])
            .symlink("generated/digger", "{dir}/elsewhere")
            .exit(2)
            .stderr_has("generated/digger: is a symbolic link"),
    ));
    cases.push(victim(
        Case::new("new-manifest-is-a-link", &["new", "digger"])
            .file("real.toml", WORKSPACE)
            .unchanged("real.toml")
            .file("machine-specs/.keep", "")
            .file("generated/.keep", "")
            .symlink("Cargo.toml", "{dir}/real.toml"),
    ));
    cases
}

fn no_dev_files(_: &Ran) -> Result<(), String> {
    for p in ["/dev/null.dbc", "/dev/null.events", "/dev/null.manifest", "/dev/excavator-hostile.log"] {
        if Path::new(p).exists() {
            return Err(format!("{p} was created"));
        }
    }
    Ok(())
}

/// Devices, pipes, directories and system directories as outputs.
fn special_targets() -> Vec<Case> {
    vec![
        Case::new("sil-log-dev-null", &["sil", "--duration", "0.5", "--log", "/dev/null"])
            .exit(0)
            .stdout_has("no .dbc, .events or manifest beside a device")
            .check(no_dev_files),
        Case::new("run-log-dev-null", &["run", "--can", "virtual", "--duration", "0.2", "--log", "/dev/null"])
            .exit(0)
            .stdout_has("no .dbc, .events or manifest beside a device")
            .check(no_dev_files),
        Case::new("sil-log-dev-full", &["sil", "--duration", "0.5", "--log", "/dev/full"])
            .exit(1)
            .stderr_has("/dev/full: cannot write the candump log: no space left on device"),
        Case::new("sil-log-in-dev", &["sil", "--duration", "0.5", "--log", "/dev/excavator-hostile.log"])
            .exit(2)
            .stderr_has("is inside /dev")
            .check(no_dev_files),
        Case::new("simulate-out-in-dev", &["simulate", "--duration", "0.5", "--out", "/dev/excavator-hostile"])
            .exit(2)
            .stderr_has("is inside /dev"),
        Case::new("simulate-out-in-proc", &["simulate", "--duration", "0.5", "--out", "/proc/self/out"])
            .exit(2)
            .stderr_has("is inside /proc"),
        Case::new("sil-log-is-a-pipe", &["sil", "--duration", "0.5", "--log", "{dir}/pipe"])
            .fifo("pipe")
            .exit(2)
            .stderr_has("is not a regular file"),
        Case::new("sil-log-is-a-directory", &["sil", "--duration", "0.5", "--log", "{dir}/d"])
            .file("d/keep", "")
            .exit(2)
            .stderr_has("is a directory"),
        Case::new("sil-log-in-a-missing-directory", &["sil", "--duration", "0.5", "--log", "{dir}/no/x.log"])
            .exit(2)
            .stderr_has("does not exist"),
        Case::new("simulate-out-is-a-file", &["simulate", "--duration", "0.5", "--out", "{dir}/f"])
            .file("f", OLD)
            .unchanged("f")
            .exit(2)
            .stderr_has("cannot create the output directory"),
    ]
}

/// Standard output on a full disk: exit 1, "no space left", never the usage code.
fn full_stdout() -> Vec<Case> {
    let pc05 = "{root}/machine-specs/pc05.yaml";
    let full = |name: &str, args: &[&str]| {
        Case::new(name, args)
            .stdout_to("/dev/full")
            .exit(1)
            .stderr_has("cannot write the output: no space left on device")
    };
    vec![
        full("dbc-to-dev-full", &["dbc"]),
        full("urdf-to-dev-full", &["urdf", pc05]),
        full("check-to-dev-full", &["check"]),
        full("machines-to-dev-full", &["machines"]),
        full("expand-to-dev-full", &["expand", pc05]),
        full("eval-to-dev-full", &["eval", "--machine", "pc05"]).stdin("{\"q\":[0.5,-1.5,-1.0],\"qd\":[0,0,0]}\n"),
        full("sil-summary-to-dev-full", &["sil", "--duration", "0.5", "--log", "{dir}/x.log"]).may_create("x.log*"),
    ]
}

/// A disk that fills up during the run: exit 1, "no space left", nothing left on it.
fn full_disk() -> Vec<Case> {
    let small = |name: &str, args: &[&str]| {
        Case::new(name, args).small_disk("small", 64).exit(1).stderr_has("no space left on device")
    };
    vec![
        small("simulate-fills-the-disk", &["simulate", "--duration", "2", "--no-plots", "--out", "small/out"]),
        small("compare-fills-the-disk", &["compare", "--duration", "2", "--no-plots", "--out", "small/out"]),
        small("sil-fills-the-disk", &["sil", "--duration", "3", "--log", "small/x.log"]),
        small("run-fills-the-disk", &["run", "--can", "virtual", "--duration", "2", "--log", "small/x.log"]),
        small("replay-fills-the-disk", &["replay", "{dir}/big.log", "--no-plots", "--out", "small/r"])
            .file("big.log", big_log()),
    ]
}

/// A good log of 5 000 frames: its CSV is larger than the small disk.
fn big_log() -> Vec<u8> {
    (0..5000)
        .map(|k| format!("({}.{:06}) can0 181#0000000000000000\n", k / 100, (k % 100) * 10_000))
        .collect::<String>()
        .into_bytes()
}

fn manifest(ran: &Ran, path: &str) -> Result<serde_json::Value, String> {
    let text = std::fs::read_to_string(ran.dir.join(path)).map_err(|e| format!("{path}: {e}"))?;
    serde_json::from_str(&text).map_err(|e| format!("{path}: not JSON: {e}"))
}

/// Every file the manifest lists is there with its size, and it lists exactly `names`.
fn lists(ran: &Ran, path: &str, names: &[&str]) -> Result<(), String> {
    let m = manifest(ran, path)?;
    let dir = ran.dir.join(path).parent().map(Path::to_path_buf).unwrap_or_default();
    let files = m["files"].as_array().ok_or("no files in the manifest")?;
    let mut listed = Vec::new();
    for f in files {
        let name = f["name"].as_str().ok_or("a file without a name")?;
        let size = std::fs::metadata(dir.join(name)).map_err(|e| format!("{name}: {e}"))?.len();
        if f["bytes"].as_u64() != Some(size) {
            return Err(format!("{name}: the manifest says {} bytes, the file has {size}", f["bytes"]));
        }
        listed.push(name.to_owned());
    }
    listed.sort();
    let mut want: Vec<String> = names.iter().map(|s| (*s).to_owned()).collect();
    want.sort();
    if listed != want {
        return Err(format!("the manifest lists {listed:?}, expected {want:?}"));
    }
    if m["command"].as_array().is_none_or(|c| c.len() <= 1) {
        return Err("the manifest has no command line".into());
    }
    Ok(())
}

/// Runs that succeed: the manifest is right, stale files of the last run are gone, and a
/// hostile manifest left behind removes nothing that is not the tool's.
fn manifests() -> Vec<Case> {
    let simulate = ["simulate", "--duration", "1", "--no-plots", "--out", "{dir}/out"];
    vec![
        Case::new("simulate-writes-its-manifest-last", &simulate)
            .exit(0)
            .must_create("out/simulation.csv")
            .must_create("out/summary.txt")
            .must_create("out/view.html")
            .must_create("out/manifest.json")
            .check(|r| lists(r, "out/manifest.json", &["simulation.csv", "summary.txt", "view.html"])),
        Case::new("sil-writes-its-manifest-last", &["sil", "--duration", "0.5", "--log", "{dir}/x.log"])
            .exit(0)
            .must_create("x.log")
            .must_create("x.log.dbc")
            .must_create("x.log.events")
            .must_create("x.log.manifest")
            .check(|r| lists(r, "x.log.manifest", &["x.log", "x.log.dbc", "x.log.events"])),
        // The figures of an earlier run with plots, which this one does not write.
        Case::new("simulate-removes-the-last-runs-stale-figures", &simulate)
            .file("out/fig06_digging_trajectory.png", OLD)
            .file(
                "out/manifest.json",
                r#"{"tool":"excavator","command":["excavator"],"written_unix_s":0,"files":[{"name":"simulation.csv","what":"CSV","bytes":1},{"name":"fig06_digging_trajectory.png","what":"figure","bytes":1}]}"#,
            )
            .exit(0)
            .may_create("out/*")
            .check(|r| {
                if r.dir.join("out/fig06_digging_trajectory.png").exists() {
                    return Err("the stale figure is still there".into());
                }
                lists(r, "out/manifest.json", &["simulation.csv", "summary.txt", "view.html"])
            }),
        // A manifest that names files outside the directory, hidden ones and a directory.
        Case::new("simulate-a-hostile-manifest-removes-nothing-else", &simulate)
            .file("victim", VICTIM)
            .unchanged("victim")
            .file("out/.hidden", VICTIM)
            .unchanged("out/.hidden")
            .file("out/sub/keep", VICTIM)
            .unchanged("out/sub/keep")
            .file(
                "out/manifest.json",
                r#"{"tool":"x","command":[],"written_unix_s":0,"files":[{"name":"../victim","what":"","bytes":0},{"name":".hidden","what":"","bytes":0},{"name":"sub","what":"","bytes":0},{"name":"/etc/hostname","what":"","bytes":0}]}"#,
            )
            .exit(0)
            .may_create("out/*"),
        Case::new("simulate-a-garbage-manifest-is-replaced", &simulate)
            .file("out/manifest.json", vec![0xFFu8; 4096])
            .exit(0)
            .may_create("out/*")
            .check(|r| lists(r, "out/manifest.json", &["simulation.csv", "summary.txt", "view.html"])),
        Case::new("replay-writes-its-manifest-last", &["replay", "{dir}/x.log", "--no-plots", "--out", "{dir}/r"])
            .file("x.log", OLD)
            .exit(0)
            .must_create("r/replay.csv")
            .must_create("r/manifest.json")
            .check(|r| lists(r, "r/manifest.json", &["replay.csv"])),
    ]
}

pub fn cases() -> Vec<Case> {
    [refused_runs(), planted_links(), special_targets(), full_stdout(), full_disk(), manifests()].concat()
}

#[test]
fn outputs() {
    run_class("outputs", cases());
}

/// Two runs started in the same second in one directory, without `--log`: two logs.
#[test]
fn outputs_default_log_names_are_unique() {
    let dir = crate::harness::fresh_dir("outputs", "two-default-logs").unwrap_or_else(|e| panic!("{e}"));
    let start = || {
        Command::new(env!("CARGO_BIN_EXE_excavator"))
            .args(["run", "--can", "virtual", "--duration", "0.3"])
            .current_dir(&dir)
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap_or_else(|e| panic!("{e}"))
    };
    let (a, b) = (start(), start());
    for child in [a, b] {
        let o = child.wait_with_output().unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
    }
    let mut logs: Vec<String> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{e}"))
        .filter_map(Result::ok)
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with("excavator-run-") && n.ends_with(".log"))
        .collect();
    logs.sort();
    assert_eq!(logs.len(), 2, "{logs:?}");
    for log in &logs {
        assert!(dir.join(format!("{log}.manifest")).exists(), "{log} has no manifest");
    }
}

/// A run killed outright (SIGKILL, no handler) in the middle: the previous log and its side
/// files stay as they were, a complete set under its manifest; the killed run's data is
/// only in a hidden `.partial` file.
#[test]
fn outputs_a_killed_run_leaves_the_previous_log_whole() {
    let dir = crate::harness::fresh_dir("outputs", "killed").unwrap_or_else(|e| panic!("{e}"));
    for ext in ["", ".events", ".manifest"] {
        std::fs::write(dir.join(format!("x.log{ext}")), OLD).unwrap_or_else(|e| panic!("{e}"));
    }
    let mut child = Command::new(env!("CARGO_BIN_EXE_excavator"))
        .args(["run", "--can", "virtual", "--duration", "60", "--log", "x.log"])
        .current_dir(&dir)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap_or_else(|e| panic!("{e}"));
    let partial = || {
        std::fs::read_dir(&dir).into_iter().flatten().filter_map(Result::ok).find(|e| {
            let n = e.file_name().to_string_lossy().into_owned();
            n.starts_with(".x.log.")
                && n.ends_with(".partial")
                && std::fs::metadata(e.path()).is_ok_and(|m| m.len() > 0)
        })
    };
    let started = (0..400).any(|_| {
        std::thread::sleep(std::time::Duration::from_millis(50));
        partial().is_some()
    });
    let _ = child.kill();
    let _ = child.wait();
    assert!(started, "the run never wrote its log");
    for ext in ["", ".events", ".manifest"] {
        let text = std::fs::read_to_string(dir.join(format!("x.log{ext}"))).unwrap_or_default();
        assert_eq!(text, OLD, "x.log{ext} changed");
    }
    let text = partial().map(|e| std::fs::read_to_string(e.path()).unwrap_or_default()).unwrap_or_default();
    assert!(text.ends_with('\n'), "the killed run's log does not end with a whole line");
}
