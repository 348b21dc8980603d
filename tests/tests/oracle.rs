//! The reference model against an independent oracle: Pinocchio, on the URDF the project's
//! exporter (`excavator urdf`) writes for each machine. For every machine in
//! `machine-specs/` and in the machine zoo `tests/zoo/specs/` (when it exists), and for
//! variants that no shipped machine has (a joint with `axis: -1`, angle offsets, tilted
//! gravity), D, Cθ̇, G, τ, the tip pose, J and J̇θ̇ must agree to 1e-9 relative at
//! seeded random states within the joint limits (and the limit box's corners).
//!
//! The oracle is `tests/oracle/pinocchio_oracle.py` (it documents how Pinocchio's 6-D
//! quantities map to our planar rows), run by the interpreter `EXCAVATOR_ORACLE_PYTHON`, or
//! else `.venv-oracle/bin/python` at the workspace root, which `.ci/run` creates with the
//! pinned `tests/oracle/requirements.txt`. Without it the tests print `SKIPPED: <reason>`
//! and pass, except when `CI=true`, where a missing oracle is a failure.
//!
//! `cargo test -p excavator-tests --test oracle -- --nocapture` prints the worst relative
//! error per machine and quantity.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

use excavator_control::Machine;
use excavator_model::ReferenceModel;
use excavator_model::checks::{self, Margins};
use excavator_spec::{LoadedSpec, SourceFile};
use excavator_tests::{apply_edits, workspace_root};
use nalgebra::Vector3;
use serde_json::{Value, json};

/// The agreement required, relative to the largest entry of the quantity at the state.
const TOLERANCE: f64 = 1e-9;
/// Random states per machine; the 8 corners of the joint-limit box come on top.
const RANDOM_STATES: usize = 128;
/// Joint speeds and accelerations are drawn uniformly from ±these: the fast end of what the
/// cylinders give (the exported URDFs' velocity limits are about 0.5–1.5 rad/s), so that the
/// velocity terms weigh as much as they ever do against gravity.
const MAX_SPEED: f64 = 1.5;
const MAX_ACCELERATION: f64 = 5.0;
/// The floor under each quantity's scale, as a fraction of the size of the terms it is
/// computed from at that state: for Cθ̇, G and τ the torque terms |G| + |D|·(|θ̇|² + |θ̈|)
/// (largest entries), for the tip pose and J the machine's reach, for J̇θ̇ the reach times
/// |θ̇|²; D needs none (positive definite, its largest entry is a diagonal one, never
/// small). Both sides compute in f64 from intermediates of that size, so their round-off is
/// a few ulps of it, 1e-15 to 1e-14; at a floor of 1e-4 of it that is at most 1e-10
/// relative, a tenth of the tolerance, however near zero the quantity itself comes (Cθ̇ at
/// a slow state, a J̇θ̇ whose terms cancel). A quantity above the floor, as all of them are
/// at nearly every state, is judged against its own largest entry.
const FLOOR: f64 = 1e-4;
/// The frame the exporter writes at the bucket tip.
const TIP_FRAME: &str = "bucket_tip";

const QUANTITIES: [&str; 7] = ["D", "C_qd", "G", "tau", "tip", "J", "Jdot_qd"];

/// A machine to compare: its checked spec, under a name for the report.
struct Case {
    label: String,
    loaded: LoadedSpec,
    margins: Margins,
}

/// One state: q within the limits, θ̇, θ̈.
#[derive(Clone, Copy, Debug)]
struct State {
    q: Vector3<f64>,
    qd: Vector3<f64>,
    qdd: Vector3<f64>,
}

/// splitmix64: a seeded, portable stream of uniform numbers.
struct Rng(u64);

impl Rng {
    /// Seeded by the machine's label, so that a machine's states do not change when others
    /// are added.
    fn for_label(label: &str) -> Rng {
        Rng(label.bytes().fold(0xcbf2_9ce4_8422_2325_u64, |h, b| (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3)))
    }

    fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    /// Uniform in [lo, hi].
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * ((self.next_u64() >> 11) as f64 / (1u64 << 53) as f64)
    }
}

fn states(case: &Case) -> Vec<State> {
    let joints = &case.loaded.spec.linkage.joints;
    let mut rng = Rng::for_label(&case.label);
    let velocities = |rng: &mut Rng| {
        let qd = Vector3::from_fn(|_, _| rng.uniform(-MAX_SPEED, MAX_SPEED));
        let qdd = Vector3::from_fn(|_, _| rng.uniform(-MAX_ACCELERATION, MAX_ACCELERATION));
        (qd, qdd)
    };
    let mut out = Vec::with_capacity(RANDOM_STATES + 8);
    for _ in 0..RANDOM_STATES {
        let q = Vector3::from_fn(|i, _| rng.uniform(joints[i].lower, joints[i].upper));
        let (qd, qdd) = velocities(&mut rng);
        out.push(State { q, qd, qdd });
    }
    for corner in 0..8 {
        let q = Vector3::from_fn(|i, _| if corner >> i & 1 == 0 { joints[i].lower } else { joints[i].upper });
        let (qd, qdd) = velocities(&mut rng);
        out.push(State { q, qd, qdd });
    }
    out
}

/// The Python that runs the oracle, or why there is none.
fn oracle_python(root: &Path) -> Result<PathBuf, String> {
    let setup = "python3 -m venv .venv-oracle && .venv-oracle/bin/pip install -r tests/oracle/requirements.txt";
    let python = match std::env::var_os("EXCAVATOR_ORACLE_PYTHON") {
        // As given: a path, or a name to look up on PATH.
        Some(p) => PathBuf::from(p),
        None => {
            let venv = root.join(".venv-oracle/bin/python");
            if !venv.exists() {
                return Err(format!(
                    "no oracle interpreter at {} (or EXCAVATOR_ORACLE_PYTHON); create it with `{setup}`",
                    venv.display()
                ));
            }
            venv
        }
    };
    let script = root.join("tests/oracle/pinocchio_oracle.py");
    match Command::new(&python).arg(&script).arg("--version").output() {
        Err(e) => Err(format!("cannot run the oracle interpreter {}: {e}", python.display())),
        Ok(o) if !o.status.success() => Err(format!(
            "{}: {}; install it with `{setup}`",
            python.display(),
            String::from_utf8_lossy(&o.stderr).trim()
        )),
        Ok(_) => Ok(python),
    }
}

/// The interpreter, or `None` after printing SKIPPED; with `CI=true` a missing oracle fails.
fn oracle_or_skip(root: &Path) -> Option<PathBuf> {
    match oracle_python(root) {
        Ok(p) => Some(p),
        Err(reason) if std::env::var("CI").is_ok_and(|v| v == "true") => {
            panic!("the Pinocchio oracle is required on CI (CI=true): {reason}")
        }
        Err(reason) => {
            println!("SKIPPED: {reason}");
            None
        }
    }
}

/// The names of the revolute joints of an exported URDF, in the order written (boom, arm,
/// bucket): read from the file rather than rebuilt from the exporter's naming rule.
fn revolute_joints(urdf: &str) -> Vec<String> {
    urdf.lines()
        .filter(|l| l.contains("type=\"revolute\""))
        .filter_map(|l| l.split("name=\"").nth(1)?.split('"').next().map(str::to_owned))
        .collect()
}

fn check(loaded: LoadedSpec, label: &str) -> Case {
    let margins =
        checks::validate(&loaded).unwrap_or_else(|d| panic!("{label}: does not pass the kinematic checks:\n{d}"));
    Case { label: label.to_owned(), loaded, margins }
}

/// Every spec of `machine-specs/` and `tests/zoo/specs/`, checked as `excavator urdf` does.
fn machines(root: &Path) -> Vec<Case> {
    let mut paths = Vec::new();
    for dir in ["machine-specs", "tests/zoo/specs"] {
        let Ok(entries) = std::fs::read_dir(root.join(dir)) else {
            assert!(dir != "machine-specs", "{}: cannot read the directory", root.join(dir).display());
            continue;
        };
        let mut found: Vec<PathBuf> = entries
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.extension().is_some_and(|x| x == "yaml"))
            .collect();
        found.sort();
        paths.extend(found.into_iter().map(|p| (dir, p)));
    }
    paths
        .into_iter()
        .map(|(dir, path)| {
            let file = path.file_name().map(|f| f.to_string_lossy().into_owned()).unwrap_or_default();
            let display = format!("{dir}/{file}");
            let loaded = excavator_spec::load(&path, &display).unwrap_or_else(|d| panic!("{display}: invalid:\n{d}"));
            let stem = file.trim_end_matches(".yaml");
            let label = if dir == "machine-specs" { stem.to_owned() } else { format!("zoo/{stem}") };
            check(loaded, &label)
        })
        .collect()
}

/// A spec of machine-specs/ with text edits, loaded from memory (with its URDF edited too, if given).
fn variant(
    root: &Path,
    label: &str,
    spec: &str,
    edits: &[(&str, &str)],
    urdf: Option<(&str, &[(&str, &str)])>,
) -> Case {
    let read = |p: &str| std::fs::read_to_string(root.join(p)).unwrap_or_else(|e| panic!("{p}: {e}"));
    let text = apply_edits(&read(spec), edits).unwrap_or_else(|e| panic!("{label}: {e}"));
    let mut companions = Vec::new();
    if let Some((path, edits)) = urdf {
        let urdf = apply_edits(&read(path), edits).unwrap_or_else(|e| panic!("{label}: {e}"));
        companions.push(SourceFile::in_memory(path, root.join(path), urdf));
    }
    let source = SourceFile::in_memory(format!("{label} ({spec} edited)"), root.join(spec), text);
    let loaded =
        excavator_spec::load_source_with(source, &companions).unwrap_or_else(|d| panic!("{label}: invalid:\n{d}"));
    check(loaded, label)
}

/// Variants with what no shipped machine has: joints turning clockwise (`axis: -1`, or a
/// URDF axis `0 1 0`), angle offsets (a URDF origin pitch), gravity tilted in x–z by 10°.
/// A flipped joint gets negated limits and an offset one limits shifted by the offset, so
/// that each variant is the same machine in other coordinates and passes the same checks.
fn variants(root: &Path) -> Vec<Case> {
    let pc05 = "machine-specs/pc05.yaml";
    let arm_clockwise = [
        ("axis: 1\n      lower: -146.3 deg", "axis: -1\n      lower: 31.1 deg"),
        ("upper: -31.1 deg", "upper: 146.3 deg"),
    ];
    let boom_offset = [
        ("axis: 1                           # θ2 > 0 raises the boom", "axis: 1\n      angle_offset: 25 deg"),
        ("lower: -25.9 deg", "lower: -50.9 deg"),
        ("upper: 60.5 deg", "upper: 35.5 deg"),
    ];
    let tilted = [("gravity: [0, 0, -9.81 m/s^2]", "gravity: [1.7035 m/s^2, 0, -9.6610 m/s^2]")];
    let all = [
        boom_offset.as_slice(),
        &[
            ("axis: 1\n      lower: -146.3 deg", "axis: 1\n      angle_offset: -20 deg\n      lower: -126.3 deg"),
            ("upper: -31.1 deg", "upper: -11.1 deg"),
            ("axis: 1\n      lower: -158.3 deg", "axis: -1\n      lower: -41.0 deg"),
            ("upper: 41.0 deg", "upper: 158.3 deg"),
        ],
        &tilted,
    ]
    .concat();
    let mini = "machine-specs/mini.yaml";
    let mini_urdf = "machine-specs/mini.urdf";
    let mini_flipped = [
        (
            "<child link=\"bucket_link\"/>\n    <axis xyz=\"0 -1 0\"/>",
            "<child link=\"bucket_link\"/>\n    <axis xyz=\"0 1 0\"/>",
        ),
        ("lower=\"-2.7157\" upper=\"0.7224\"", "lower=\"-0.7224\" upper=\"2.7157\""),
        // A pitch p is an angle_offset of -p: the arm frame turns by 0.2 rad, its limits back.
        ("<origin xyz=\"2.050 0 0\" rpy=\"0 0 0\"/>", "<origin xyz=\"2.050 0 0\" rpy=\"0 -0.2 0\"/>"),
        ("lower=\"-2.5499\" upper=\"-0.5395\"", "lower=\"-2.7499\" upper=\"-0.7395\""),
    ];
    vec![
        variant(root, "pc05 arm axis -1", pc05, &arm_clockwise, None),
        variant(root, "pc05 boom offset 25 deg", pc05, &boom_offset, None),
        variant(root, "pc05 gravity tilted", pc05, &tilted, None),
        variant(root, "pc05 all three", pc05, &all, None),
        variant(root, "mini urdf bucket 0 1 0, arm pitch", mini, &[], Some((mini_urdf, &mini_flipped))),
    ]
}

/// The exported URDFs of `cases` and their states, through the oracle in one Python run.
/// Returns the oracle's answer per case and the directory of the URDFs.
fn run_oracle(python: &Path, root: &Path, tag: &str, cases: &[&Case], states: &[Vec<State>]) -> (Vec<Value>, PathBuf) {
    let dir = std::env::temp_dir().join(format!("excavator-oracle-{}-{tag}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap_or_else(|e| panic!("{}: {e}", dir.display()));
    let mut input = String::new();
    for (k, (case, states)) in cases.iter().zip(states).enumerate() {
        let text = excavator_model::urdf_export::urdf(&case.loaded.spec, &case.margins.moment_arm);
        let joints = revolute_joints(&text);
        assert_eq!(joints.len(), 3, "{}: the exported URDF has revolute joints {joints:?}", case.label);
        let urdf = dir.join(format!("{k}-{}.urdf", case.loaded.spec.name));
        std::fs::write(&urdf, &text).unwrap_or_else(|e| panic!("{}: {e}", urdf.display()));
        let g = case.loaded.spec.gravity;
        let states: Vec<Value> = states
            .iter()
            .map(|s| json!({"q": s.q.as_slice(), "qd": s.qd.as_slice(), "qdd": s.qdd.as_slice()}))
            .collect();
        let job = json!({
            "urdf": urdf.to_string_lossy(),
            "tip_frame": TIP_FRAME,
            "joints": joints,
            "gravity": [g[0], 0.0, g[1]],
            "states": states,
        });
        writeln!(input, "{job}").unwrap_or_else(|e| panic!("{e}"));
    }
    let input_path = dir.join("input.jsonl");
    std::fs::write(&input_path, input).unwrap_or_else(|e| panic!("{}: {e}", input_path.display()));
    let stdin = std::fs::File::open(&input_path).unwrap_or_else(|e| panic!("{}: {e}", input_path.display()));
    let script = root.join("tests/oracle/pinocchio_oracle.py");
    let out = Command::new(python)
        .arg(&script)
        .stdin(Stdio::from(stdin))
        .output()
        .unwrap_or_else(|e| panic!("cannot run {} {}: {e}", python.display(), script.display()));
    assert!(
        out.status.success(),
        "the oracle failed ({}) on {}:\n{}",
        out.status,
        input_path.display(),
        String::from_utf8_lossy(&out.stderr)
    );
    let answers: Vec<Value> = String::from_utf8_lossy(&out.stdout)
        .lines()
        .map(|l| serde_json::from_str(l).unwrap_or_else(|e| panic!("the oracle printed {l:?}: {e}")))
        .collect();
    assert_eq!(answers.len(), cases.len(), "the oracle answered {} of {} machines", answers.len(), cases.len());
    (answers, dir)
}

/// The numbers of a JSON array, nested arrays (matrix rows) flattened in order.
fn numbers(v: &Value, out: &mut Vec<f64>) {
    match v {
        Value::Array(items) => items.iter().for_each(|i| numbers(i, out)),
        Value::Number(n) => out.push(n.as_f64().unwrap_or(f64::NAN)),
        _ => out.push(f64::NAN),
    }
}

fn entries(v: &Value, key: &str, len: usize) -> Vec<f64> {
    let mut out = Vec::new();
    numbers(&v[key], &mut out);
    assert_eq!(out.len(), len, "the oracle's {key} has {} numbers, not {len}: {}", out.len(), v[key]);
    out
}

/// `x <= bound`, false for a NaN: a NaN from either side is a failure, never a pass.
fn within(x: f64, bound: f64) -> bool {
    x <= bound
}

fn max_abs(x: &[f64]) -> f64 {
    x.iter().fold(0.0, |m, v| m.max(v.abs()))
}

/// The name of entry `k` of a quantity, for the failure report.
fn entry_name(quantity: &str, k: usize) -> String {
    const JOINT: [&str; 3] = ["boom", "arm", "bucket"];
    const POSE: [&str; 3] = ["x4", "z4", "θ_O4"];
    match quantity {
        "D" => format!("({}, {})", JOINT[k / 3], JOINT[k % 3]),
        "J" => format!("({}, {})", POSE[k / 3], JOINT[k % 3]),
        "tip" | "Jdot_qd" => POSE[k].to_owned(),
        _ => JOINT[k].to_owned(),
    }
}

/// One quantity at one state: ours, the oracle's, and the floor under its scale.
struct Compared<'a> {
    name: &'a str,
    ours: Vec<f64>,
    oracle: Vec<f64>,
    floor: f64,
}

/// The largest distance the tip can have from the base origin, m.
fn reach(case: &Case) -> f64 {
    let l = &case.loaded.spec.linkage;
    let norm = |p: [f64; 2]| p[0].hypot(p[1]);
    l.joints.iter().map(|j| norm(j.origin)).sum::<f64>() + norm(l.tip)
}

/// The worst relative error of each quantity over the states, with the state where it
/// occurred, and a description of every entry over the tolerance.
struct Outcome {
    worst: [(f64, usize); QUANTITIES.len()],
    failures: Vec<String>,
}

fn compare(case: &Case, states: &[State], answer: &Value) -> Outcome {
    let model = ReferenceModel::new(&case.loaded.spec);
    let reach = reach(case);
    let oracle_states = answer["states"].as_array().map(Vec::as_slice).unwrap_or_default();
    assert_eq!(
        oracle_states.len(),
        states.len(),
        "{}: the oracle answered for {} states",
        case.label,
        oracle_states.len()
    );
    let mut worst = [(0.0, 0); QUANTITIES.len()];
    let mut failures = Vec::new();
    for (i, (s, o)) in states.iter().zip(oracle_states).enumerate() {
        let (q, qd, qdd) = (&s.q, &s.qd, &s.qdd);
        let d = model.inertia_matrix(q);
        let g = model.gravity_vector(q);
        let matrix = |m: nalgebra::Matrix3<f64>| (0..9).map(|k| m[(k / 3, k % 3)]).collect::<Vec<f64>>();
        let vector = |v: Vector3<f64>| v.as_slice().to_vec();
        // The size of the terms the torques are sums of (G, D θ̈, and C θ̇ ~ D θ̇²).
        let torque_terms = max_abs(g.as_slice()) + max_abs(d.as_slice()) * (qd.amax().powi(2) + qdd.amax());
        let quantities = [
            // D is positive definite: its largest entry, a diagonal one, is never small.
            Compared { name: "D", ours: matrix(d), oracle: entries(o, "D", 9), floor: 0.0 },
            Compared {
                name: "C_qd",
                ours: vector(model.coriolis_vector(q, qd)),
                oracle: entries(o, "C_qd", 3),
                floor: FLOOR * torque_terms,
            },
            Compared { name: "G", ours: vector(g), oracle: entries(o, "G", 3), floor: FLOOR * torque_terms },
            Compared {
                name: "tau",
                ours: vector(model.inverse_dynamics(q, qd, qdd)),
                oracle: entries(o, "tau", 3),
                floor: FLOOR * torque_terms,
            },
            Compared {
                name: "tip",
                ours: vector(model.tip_pose(q)),
                oracle: entries(o, "tip", 3),
                floor: FLOOR * reach,
            },
            Compared { name: "J", ours: matrix(model.jacobian(q)), oracle: entries(o, "J", 9), floor: FLOOR * reach },
            Compared {
                name: "Jdot_qd",
                ours: vector(model.jacobian_derivative_times_velocity(q, qd)),
                oracle: entries(o, "Jdot_qd", 3),
                floor: FLOOR * reach * qd.amax().powi(2),
            },
        ];
        let state = || format!("state {i} (q {:?}, qd {:?}, qdd {:?})", q.as_slice(), qd.as_slice(), qdd.as_slice());
        for (n, c) in quantities.iter().enumerate() {
            let scale = max_abs(&c.ours).max(max_abs(&c.oracle)).max(c.floor);
            for (k, (a, b)) in c.ours.iter().zip(&c.oracle).enumerate() {
                let mut diff = a - b;
                if c.name == "tip" && k == 2 {
                    // Pinocchio's angle is in (-π, π]; ours is the sum of the joints' angles.
                    diff -= std::f64::consts::TAU * (diff / std::f64::consts::TAU).round();
                }
                let rel = if diff == 0.0 { 0.0 } else { diff.abs() / scale };
                if !within(rel, TOLERANCE) {
                    failures.push(format!(
                        "{}: {} {}: ours {a:e}, Pinocchio {b:e}, relative error {rel:.2e} (scale {scale:.3e}) at {}",
                        case.label,
                        c.name,
                        entry_name(c.name, k),
                        state()
                    ));
                }
                if rel.is_nan() || rel > worst[n].0 {
                    worst[n] = (rel, i);
                }
            }
        }
        // The export is planar: nothing moves out of the x–z plane.
        let out_of_plane = o["out_of_plane"].as_f64().unwrap_or(f64::NAN);
        let bound = TOLERANCE * (1.0 + reach * (1.0 + qd.amax().powi(2)));
        if !within(out_of_plane, bound) {
            failures.push(format!(
                "{}: Pinocchio moves the tip out of the x–z plane by {out_of_plane:e} (> {bound:e}) at {}",
                case.label,
                state()
            ));
        }
    }
    Outcome { worst, failures }
}

/// The report: one line per machine, the worst relative error of each quantity.
fn report(title: &str, version: &str, rows: &[(&Case, usize, &Outcome)]) -> String {
    let mut s = format!("{title} (Pinocchio {version}; worst relative error per quantity, tolerance {TOLERANCE:e})\n");
    let _ = write!(s, "{:<36} {:>6}", "machine", "states");
    QUANTITIES.iter().for_each(|q| {
        let _ = write!(s, " {q:>9}");
    });
    s.push('\n');
    for (case, n, outcome) in rows {
        let _ = write!(s, "{:<36} {n:>6}", case.label);
        outcome.worst.iter().for_each(|(rel, _)| {
            let _ = write!(s, " {rel:>9.1e}");
        });
        s.push('\n');
    }
    s
}

/// Compares every case with the oracle, prints the report and fails on any disagreement.
fn agree(python: &Path, root: &Path, tag: &str, title: &str, cases: &[Case]) {
    let states: Vec<Vec<State>> = cases.iter().map(states).collect();
    let refs: Vec<&Case> = cases.iter().collect();
    let (answers, dir) = run_oracle(python, root, tag, &refs, &states);
    let outcomes: Vec<Outcome> = cases.iter().zip(&states).zip(&answers).map(|((c, s), a)| compare(c, s, a)).collect();
    let version = answers.first().and_then(|a| a["pinocchio"].as_str()).unwrap_or("?");
    let rows: Vec<(&Case, usize, &Outcome)> =
        cases.iter().zip(&states).zip(&outcomes).map(|((c, s), o)| (c, s.len(), o)).collect();
    let table = report(title, version, &rows);
    println!("{table}");
    let failures: Vec<&String> = outcomes.iter().flat_map(|o| &o.failures).collect();
    if failures.is_empty() {
        let _ = std::fs::remove_dir_all(&dir);
    } else {
        let shown: Vec<&str> = failures.iter().take(40).map(|f| f.as_str()).collect();
        panic!(
            "{} entries disagree with Pinocchio beyond {TOLERANCE:e} (the URDFs and the input are in {}); the first {}:\n{}\n\n{table}",
            failures.len(),
            dir.display(),
            shown.len(),
            shown.join("\n")
        );
    }
}

#[test]
fn every_machine_agrees_with_pinocchio() {
    let root = workspace_root();
    let Some(python) = oracle_or_skip(&root) else { return };
    let cases = machines(&root);
    agree(&python, &root, "machines", "machine-specs/ and tests/zoo/specs/", &cases);
}

#[test]
fn variants_agree_with_pinocchio() {
    let root = workspace_root();
    let Some(python) = oracle_or_skip(&root) else { return };
    agree(&python, &root, "variants", "variants: clockwise joints, angle offsets, tilted gravity", &variants(&root));
}

/// The comparison sees changes far below what any other test would: against the oracle on
/// the PC05's URDF, a model whose bucket is 1e-7 heavier fails on D, Cθ̇, G and τ only, and
/// one whose tip is 1.2e-7 farther out on the tip pose, J and J̇θ̇ only.
#[test]
fn changes_of_1e7_are_caught() {
    let root = workspace_root();
    let Some(python) = oracle_or_skip(&root) else { return };
    let pc05 = "machine-specs/pc05.yaml";
    let exported = variant(&root, "pc05", pc05, &[], None);
    let states = vec![states(&exported)];
    let (answers, dir) = run_oracle(&python, &root, "control", &[&exported], &states);
    let _ = std::fs::remove_dir_all(&dir);
    let controls = [
        ("pc05 bucket 1e-7 heavier", ("mass: 38.6 kg", "mass: 38.6000039 kg"), ["D", "C_qd", "G", "tau"].as_slice()),
        ("pc05 tip 1.2e-7 farther", ("tip: [0.5103 m, 0 m]", "tip: [0.51030006 m, 0 m]"), &["tip", "J", "Jdot_qd"]),
    ];
    for (label, edit, expected) in controls {
        let changed = variant(&root, label, pc05, &[edit], None);
        let outcome = compare(&changed, &states[0], &answers[0]);
        let worst: Vec<(&str, f64)> = QUANTITIES.iter().zip(&outcome.worst).map(|(q, (rel, _))| (*q, *rel)).collect();
        let listed: Vec<String> = worst.iter().map(|(q, rel)| format!("{q} {rel:.1e}")).collect();
        println!("{label}, against the oracle on pc05's URDF: worst relative errors {}", listed.join(", "));
        let failed: Vec<&str> = worst.iter().filter(|(_, rel)| !within(*rel, TOLERANCE)).map(|(q, _)| *q).collect();
        assert_eq!(failed, expected, "{label}: worst errors {worst:?}");
    }
}

#[test]
fn states_are_reproducible_and_within_the_limits() {
    let root = workspace_root();
    for case in machines(&root).iter().chain(&variants(&root)) {
        let a = states(case);
        let b = states(case);
        assert!(a.len() > RANDOM_STATES && a.len() >= 100);
        let joints = &case.loaded.spec.linkage.joints;
        for (s, t) in a.iter().zip(&b) {
            assert_eq!((s.q, s.qd, s.qdd), (t.q, t.qd, t.qdd), "{}: not reproducible", case.label);
            for i in 0..3 {
                assert!((joints[i].lower..=joints[i].upper).contains(&s.q[i]), "{}: {:?}", case.label, s.q);
                assert!(s.qd[i].abs() <= MAX_SPEED && s.qdd[i].abs() <= MAX_ACCELERATION);
            }
        }
    }
}

#[test]
fn the_exported_joints_are_read_in_chain_order() {
    let root = workspace_root();
    for case in machines(&root).iter().chain(&variants(&root)) {
        let text = excavator_model::urdf_export::urdf(&case.loaded.spec, &case.margins.moment_arm);
        let joints = revolute_joints(&text);
        let expected: Vec<String> = case.loaded.spec.linkage.joint_names.to_vec();
        assert_eq!(joints.len(), 3, "{}: {joints:?}", case.label);
        for (read, name) in joints.iter().zip(&expected) {
            assert!(read == name || *read == format!("{name}_joint"), "{}: {joints:?} for {expected:?}", case.label);
        }
    }
}

/// Each variant has what its label says (and its export shows it), so that its pass means
/// that case was tested.
#[test]
fn the_variants_are_what_they_are_named_for() {
    let cases = variants(&workspace_root());
    let find = |label: &str| {
        let case = cases.iter().find(|c| c.label == label).unwrap_or_else(|| panic!("no variant {label:?}"));
        let urdf = excavator_model::urdf_export::urdf(&case.loaded.spec, &case.margins.moment_arm);
        (&case.loaded.spec, urdf)
    };
    let (spec, urdf) = find("pc05 arm axis -1");
    assert_eq!(spec.linkage.joints.each_ref().map(|j| j.axis_sign), [1.0, -1.0, 1.0]);
    assert_eq!(urdf.matches("<axis xyz=\"0 1 0\"/>").count(), 1, "{urdf}");
    let (spec, urdf) = find("pc05 boom offset 25 deg");
    assert!((spec.linkage.joints[0].angle_offset - 25f64.to_radians()).abs() < 1e-15);
    assert!(urdf.contains(&format!("rpy=\"0 {} 0\"", -25f64.to_radians())), "{urdf}");
    let (spec, _) = find("pc05 gravity tilted");
    assert!((spec.gravity[0].atan2(-spec.gravity[1]).to_degrees() - 10.0).abs() < 1e-3, "{:?}", spec.gravity);
    let (spec, urdf) = find("pc05 all three");
    let joints = &spec.linkage.joints;
    assert!(joints[0].angle_offset > 0.0 && joints[1].angle_offset < 0.0 && joints[2].axis_sign == -1.0);
    assert!(spec.gravity[0] > 1.0 && urdf.contains("<axis xyz=\"0 1 0\"/>"));
    let (spec, urdf) = find("mini urdf bucket 0 1 0, arm pitch");
    let joints = &spec.linkage.joints;
    assert!(joints[2].axis_sign == -1.0 && (joints[1].angle_offset - 0.2).abs() < 1e-15, "{joints:?}");
    assert!(urdf.contains("<axis xyz=\"0 1 0\"/>") && urdf.contains("rpy=\"0 -0.2 0\""), "{urdf}");
}
