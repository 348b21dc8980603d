//! `excavator simulate` and `excavator compare` as a user runs them: what they write, and
//! a clear message with exit code 2 for every bad argument.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use excavator_tests::workspace_root;

/// A fresh directory under the target directory for one test's output.
fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap_or_else(|e| panic!("{e}"));
    dir
}

fn excavator_in(dir: &Path, args: &[&str]) -> Output {
    let o = Command::new(env!("CARGO_BIN_EXE_excavator"))
        .args(args)
        .current_dir(dir)
        .output()
        .unwrap_or_else(|e| panic!("cannot run excavator: {e}"));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!err.contains("panicked") && o.status.code() != Some(101), "excavator panicked:\n{err}");
    o
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

#[test]
fn without_arguments_it_simulates_pc05_digging_into_out() {
    let dir = scratch("default");
    let o = excavator_in(&dir, &[]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let out = stdout(&o);
    assert!(out.starts_with("pc05: dig task, impedance control, soil sandy-loam"), "{out}");
    assert!(out.contains("tip error, in the soil, RMS [mm]"), "{out}");
    // Progress goes to a terminal only: none in a captured run.
    assert!(stderr(&o).is_empty(), "{}", stderr(&o));
    let out_dir = dir.join("out");
    for fig in ["fig05_digging_contact", "fig06_digging_trajectory", "fig07_arm_cylinder", "fig11_joint_angles"] {
        let png = std::fs::read(out_dir.join(format!("{fig}.png"))).unwrap_or_else(|e| panic!("{fig}.png: {e}"));
        assert!(png.starts_with(b"\x89PNG\r\n\x1a\n") && png.len() > 10_000, "{fig}.png is not a drawn PNG");
        let svg = std::fs::read_to_string(out_dir.join(format!("{fig}.svg"))).unwrap_or_else(|e| panic!("{e}"));
        assert!(svg.contains("<svg") && svg.contains("time [s]"), "{fig}.svg has no labelled axis");
    }
    let csv = std::fs::read_to_string(out_dir.join("simulation.csv")).unwrap_or_else(|e| panic!("{e}"));
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap_or_default().split(',').collect();
    assert_eq!(header[0], "time [s]");
    assert!(header[2..].iter().all(|h| h.ends_with(']')), "a column without a unit: {header:?}");
    for column in
        ["x_ref [m]", "q_arm [rad]", "ram_force_bucket [N]", "p_head_boom [Pa]", "u_arm [V]", "v_hat_arm [m/s]"]
    {
        assert!(header.contains(&column), "no {column} column");
    }
    // 12 s at the controller's 10 ms.
    let rows: Vec<&str> = lines.collect();
    assert_eq!(rows.len(), 1200);
    assert!(rows.iter().all(|r| r.split(',').count() == header.len()));
    let summary = std::fs::read_to_string(out_dir.join("summary.txt")).unwrap_or_else(|e| panic!("{e}"));
    assert!(out.starts_with(&summary), "summary.txt is not what was printed");
}

#[test]
fn any_spec_runs_with_the_reference_model() {
    let dir = scratch("spec");
    let spec = workspace_root().join("machine-specs/mini.yaml");
    let spec = spec.to_string_lossy();
    let o = excavator_in(&dir, &["simulate", "--spec", &spec, "--task", "free", "--duration", "2", "--no-plots"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(stdout(&o).contains("free task, impedance control"), "{}", stdout(&o));
    let csv = std::fs::read_to_string(dir.join("out/simulation.csv")).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(csv.lines().count(), 201);
    assert!(!dir.join("out/fig06_digging_trajectory.png").exists(), "--no-plots drew figures");
}

#[test]
fn compare_runs_the_three_controllers_on_one_task() {
    let dir = scratch("compare");
    let o = excavator_in(&dir, &["compare", "--task", "dig", "--duration", "4", "--out", "cmp"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let out = stdout(&o);
    let header = out.lines().nth(1).unwrap_or_default();
    for name in ["impedance", "position", "hybrid"] {
        assert!(header.contains(name), "{header}");
        assert!(dir.join(format!("cmp/compare-dig/{name}.csv")).is_file(), "no {name}.csv");
    }
    assert!(out.contains("ram force overshoot at contact [%]"), "{out}");
    assert!(dir.join("cmp/compare-dig/compare_contact.png").is_file());
    assert!(dir.join("cmp/compare-dig/comparison.txt").is_file());
}

#[test]
fn a_perturbed_plant_is_named_in_the_summary() {
    let dir = scratch("perturbed");
    let args = ["simulate", "--duration", "1", "--no-plots", "--perturb", "mass=+20%, valve-gain=-10%"];
    let o = excavator_in(&dir, &args);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(stdout(&o).contains("plant perturbation mass=+20%,valve-gain=-10%"), "{}", stdout(&o));
}

#[test]
fn bad_arguments_exit_2_with_a_message() {
    let dir = scratch("bad");
    std::fs::write(dir.join("a-file"), "").unwrap_or_else(|e| panic!("{e}"));
    let cases: &[(&[&str], &str)] = &[
        (&["simulate", "--task", "swim"], "invalid value 'swim' for '--task"),
        (&["simulate", "--controller", "pid"], "invalid value 'pid' for '--controller"),
        (
            &["simulate", "--soil", "mud"],
            "no soil is called \"mud\" (the soils are sandy-loam, sandy-loam-fee, clay, gravel, or none)",
        ),
        (&["simulate", "--perturb", "mass=20"], "--perturb: \"mass=20\": the change must be a percentage"),
        (&["simulate", "--perturb", "colour=+5%"], "\"colour\" is not a perturbable parameter"),
        (&["simulate", "--perturb", "mass=-100%"], "above -100 %"),
        (&["simulate", "--duration", "-1"], "--duration: must be a positive number of seconds (got -1)"),
        (&["simulate", "--duration", "soon"], "invalid value 'soon' for '--duration"),
        (&["simulate", "--duration", "1e9"], "the duration of 1e9 s would record 1e12 samples"),
        (&["compare", "--duration", "8000", "--no-plots"], "at the 0.001 s axis sample time; a run records at most"),
        (&["simulate", "--duration", "1e-9"], "the run would take no axis sample"),
        (&["simulate", "--plant-step", "0.5"], "--plant-step: must be a time from 1e-6 to 0.01 s (got 0.5)"),
        (&["simulate", "--plant-step", "1e-9"], "--plant-step: must be a time from 1e-6 to 0.01 s (got 0.000000001)"),
        (&["simulate", "--seed", "-3"], "for '--seed"),
        (&["simulate", "--machine", "pc06"], "no built-in machine is called \"pc06\""),
        (&["simulate", "--machine", "pc05", "--spec", "x.yaml"], "cannot be used with"),
        (&["simulate", "--spec", "no-such.yaml"], "no-such.yaml: cannot read the spec"),
        (&["simulate", "--plant", "no-such.yaml"], "no-such.yaml: cannot read the spec"),
        (&["simulate", "--duration", "1", "--out", "a-file"], "a-file: cannot create the output directory"),
        (&["compare", "--soil", "mud"], "no soil is called \"mud\""),
    ];
    for (args, message) in cases {
        let o = excavator_in(&dir, args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        assert!(stderr(&o).contains(message), "{args:?}: expected {message:?} in\n{}", stderr(&o));
    }
}

/// A perturbed excitation run of `machine` in `dir`: its CSV and `plant.yaml`.
fn excitation_run(dir: &Path, machine: &str) {
    let args = [
        "simulate",
        "--machine",
        machine,
        "--task",
        "excite",
        "--soil",
        "none",
        "--no-plots",
        "--perturb",
        "mass=+20%,friction=+50%",
        "--out",
        "run",
    ];
    let o = excavator_in(dir, &args);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(stdout(&o).contains("wrote run/plant.yaml"), "{}", stdout(&o));
    assert!(
        stdout(&o)
            .contains("excitation: the regressor stacked over the run's sensor readings has condition number 11."),
        "{}",
        stdout(&o)
    );
}

#[test]
fn an_excitation_run_is_identified_and_written_back_into_the_spec() {
    let dir = scratch("identify-pc05");
    excitation_run(&dir, "pc05");
    let args =
        ["identify", "run/simulation.csv", "--machine", "pc05", "--truth", "run/plant.yaml", "--out", "fit.yaml"];
    let o = excavator_in(&dir, &args);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let out = stdout(&o);
    for expected in [
        "against run/plant.yaml (100 poses inside the limits, worst relative error): D 0.",
        "(the spec's own: D 15.77 %, G 16.67 %)",
        "condition number 11",
        "boom cylinder viscous friction",
        "held-out torque prediction error (RMS): boom",
        "wrote fit.yaml (it passes `excavator check`)",
    ] {
        assert!(out.contains(expected), "no {expected:?} in\n{out}");
    }
    let fit = std::fs::read_to_string(dir.join("fit.yaml")).unwrap_or_else(|e| panic!("{e}"));
    // The spec's own comments stay; each changed value says where it came from.
    assert!(fit.starts_with("# Komatsu PC05-7 (1.5 t)"), "{fit}");
    assert!(fit.contains("# identified from simulation.csv (± "), "{fit}");
    assert!(fit.contains(", was 200 N. EST: 50-60 mm bore mobile cylinders (§1.2)"), "{fit}");
    // The plant's spec and the fitted one both pass `check`, and a controller from the
    // fitted one runs against the plant.
    for spec in ["fit.yaml", "run/plant.yaml"] {
        let c = excavator_in(&dir, &["check", spec]);
        assert_eq!(c.status.code(), Some(0), "{spec}: {}", stderr(&c));
    }
    let args = [
        "simulate",
        "--spec",
        "fit.yaml",
        "--plant",
        "run/plant.yaml",
        "--duration",
        "1",
        "--no-plots",
        "--out",
        "dig",
    ];
    let o = excavator_in(&dir, &args);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(stdout(&o).contains("plant run/plant.yaml with perturbation none"), "{}", stdout(&o));
}

#[test]
fn a_urdf_machine_is_identified_into_its_sidecar() {
    let dir = scratch("identify-mini");
    excitation_run(&dir, "mini");
    assert!(dir.join("run/plant.urdf").is_file(), "the plant's URDF is copied beside plant.yaml");
    let o = excavator_in(&dir, &["identify", "run/simulation.csv", "--spec", "run/plant.yaml", "--out", "fit.yaml"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(stdout(&o).contains("wrote fit.urdf"), "{}", stdout(&o));
    let fit = std::fs::read_to_string(dir.join("fit.yaml")).unwrap_or_else(|e| panic!("{e}"));
    assert!(fit.contains("  urdf: fit.urdf"), "{fit}");
    assert!(fit.contains("boom: { mass: "), "the sidecar's inertias are rewritten in place:\n{fit}");
    let c = excavator_in(&dir, &["check", "fit.yaml"]);
    assert_eq!(c.status.code(), Some(0), "{}", stderr(&c));
}

#[test]
fn a_log_that_does_not_excite_the_parameters_is_refused_naming_them() {
    let dir = scratch("identify-still");
    // The excite task holds the arm still for its first 1.5 s.
    let o = excavator_in(
        &dir,
        &["simulate", "--task", "excite", "--soil", "none", "--no-plots", "--duration", "1.2", "--out", "run"],
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let o = excavator_in(&dir, &["identify", "run/simulation.csv"]);
    assert_eq!(o.status.code(), Some(1), "{}", stdout(&o));
    let err = stderr(&o);
    assert!(
        err.contains("run/simulation.csv: the fitted part of the log does not move the boom's piston (never faster than 0.03 m/s) or the arm's"),
        "{err}"
    );
    assert!(err.contains("log a run that moves every joint back and forth"), "{err}");
}

#[test]
fn bad_logs_and_identify_arguments_are_errors_with_their_place() {
    let dir = scratch("identify-bad");
    excitation_run(&dir, "pc05");
    let csv = std::fs::read_to_string(dir.join("run/simulation.csv")).unwrap_or_else(|e| panic!("{e}"));
    let mut lines: Vec<&str> = csv.lines().collect();
    lines[2] = "0.01,free,1,2";
    std::fs::write(dir.join("truncated.csv"), lines.join("\n")).unwrap_or_else(|e| panic!("{e}"));
    std::fs::write(dir.join("other.csv"), "a,b\n1,2\n").unwrap_or_else(|e| panic!("{e}"));
    std::fs::write(dir.join("enable.log"), "(0.000000) can0 200#01\n(0.010000) can0 200#01\n")
        .unwrap_or_else(|e| panic!("{e}"));
    let cases: &[(&[&str], i32, &str)] = &[
        (&["identify", "truncated.csv"], 1, "truncated.csv:3:1: 4 fields, the header has"),
        (&["identify", "other.csv"], 1, "other.csv:1:1: no column \"time [s]\""),
        (&["identify", "missing.csv"], 2, "missing.csv: cannot read the log"),
        (&["identify", "enable.log"], 1, "enable.log: the log has no frame that carries joint_angle.boom"),
        (&["identify", "run/simulation.csv", "--cutoff", "0"], 2, "--cutoff: must be a positive frequency"),
        (&["identify", "run/simulation.csv", "--cutoff", "60"], 1, "a 60 Hz cutoff needs samples faster than"),
        (&["identify", "run/simulation.csv", "--held-out", "1"], 2, "--held-out: must be a share from 0 to 0.9"),
        (&["identify", "run/simulation.csv", "--torque", "strain"], 2, "invalid value 'strain' for '--torque"),
        (&["identify", "run/simulation.csv", "--out", "no-dir/fit.yaml"], 1, "no-dir/fit.yaml: cannot write"),
    ];
    for (args, code, expected) in cases {
        let o = excavator_in(&dir, args);
        assert_eq!(o.status.code(), Some(*code), "{args:?}: {}", stderr(&o));
        assert!(stderr(&o).contains(expected), "{args:?}: no {expected:?} in\n{}", stderr(&o));
    }
}
