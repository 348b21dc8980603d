//! `excavator new` as a user runs it, in a throwaway copy of a minimal workspace (a
//! Cargo.toml with `[workspace]` and its members, `machine-specs/`, `generated/`): what it
//! writes on success, and on every error exit 2 with nothing written.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use excavator_tests::workspace_root;

/// A minimal workspace in a fresh temporary directory, removed when dropped.
struct Workspace {
    dir: PathBuf,
}

const MANIFEST: &str = "[workspace]\nresolver = \"3\"\nmembers = [\n    \"runtime/cli\",\n    \"generated/pc05\",\n    \"tests\",\n]\n\n[workspace.dependencies]\nexcavator = { path = \"runtime/excavator\" }\nnalgebra = \"0.35\"\n";

impl Workspace {
    fn new(test: &str) -> Workspace {
        let dir = std::env::temp_dir().join(format!("excavator-new-{test}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        for d in ["machine-specs", "generated", "tests"] {
            std::fs::create_dir_all(dir.join(d)).unwrap_or_else(|e| panic!("{e}"));
        }
        std::fs::write(dir.join("Cargo.toml"), MANIFEST).unwrap_or_else(|e| panic!("{e}"));
        std::fs::write(dir.join("tests/Cargo.toml"), "[package]\nname = \"excavator-tests\"\n")
            .unwrap_or_else(|e| panic!("{e}"));
        Workspace { dir }
    }

    fn run(&self, args: &[&str]) -> Output {
        run_in(&self.dir, args)
    }

    fn path(&self, p: &str) -> PathBuf {
        self.dir.join(p)
    }

    fn read(&self, p: &str) -> String {
        std::fs::read_to_string(self.path(p)).unwrap_or_else(|e| panic!("{p}: {e}"))
    }

    fn write(&self, p: &str, text: &str) {
        std::fs::write(self.path(p), text).unwrap_or_else(|e| panic!("{p}: {e}"));
    }

    /// Nothing was added: no spec, no crate, the manifest as it was.
    fn untouched(&self) {
        let entries = |d: &str| std::fs::read_dir(self.path(d)).map(|r| r.count()).unwrap_or(0);
        assert_eq!(entries("generated"), 0, "generated/ is not empty");
        let specs: Vec<String> = std::fs::read_dir(self.path("machine-specs"))
            .into_iter()
            .flatten()
            .flatten()
            .map(|e| e.file_name().to_string_lossy().into_owned())
            .filter(|n| n.ends_with(".yaml"))
            .collect();
        assert!(specs.is_empty(), "specs were written: {specs:?}");
        assert_eq!(self.read("Cargo.toml"), MANIFEST, "Cargo.toml changed");
    }
}

impl Drop for Workspace {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.dir);
    }
}

fn run_in(dir: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_excavator"))
        .args(args)
        .current_dir(dir)
        .output()
        .unwrap_or_else(|e| panic!("cannot run excavator: {e}"))
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn exit(o: &Output) -> Option<i32> {
    let err = stderr(o);
    assert!(!err.contains("panicked"), "excavator panicked:\n{err}");
    o.status.code()
}

fn mini_urdf() -> String {
    std::fs::read_to_string(workspace_root().join("machine-specs/mini.urdf")).unwrap_or_else(|e| panic!("{e}"))
}

/// A successful scaffold: the files, the member, and a spec that passes the check.
fn scaffolded(w: &Workspace, name: &str) {
    for f in ["Cargo.toml", "src/lib.rs", "expanded.rs", "tests/expansion.rs", "tests/allocations.rs"] {
        assert!(w.path(&format!("generated/{name}/{f}")).is_file(), "generated/{name}/{f} is missing");
    }
    assert!(
        w.read(&format!("generated/{name}/src/lib.rs"))
            .contains(&format!("excavator::machine!(\"../../machine-specs/{name}.yaml\");"))
    );
    assert!(
        w.read(&format!("generated/{name}/expanded.rs"))
            .starts_with(&format!("// The expansion of `excavator::machine!(\"../../machine-specs/{name}.yaml\")`"))
    );
    let manifest = w.read("Cargo.toml");
    assert!(
        manifest.contains(&format!("    \"generated/pc05\",\n    \"generated/{name}\",\n    \"tests\",\n")),
        "{manifest}"
    );
    let spec = w.read(&format!("machine-specs/{name}.yaml"));
    assert!(spec.contains(&format!("  name: {name}\n")), "{spec}");
    assert!(spec.matches("PLACEHOLDER").count() > 50, "the placeholders are not marked");
    let check = w.run(&["check", &format!("machine-specs/{name}.yaml")]);
    assert_eq!(exit(&check), Some(0), "{}", stderr(&check));
}

#[test]
fn without_a_urdf_the_scaffold_is_the_pc05_and_passes_the_check() {
    let w = Workspace::new("plain");
    let o = w.run(&["new", "digger"]);
    assert_eq!(exit(&o), Some(0), "{}", stderr(&o));
    let out = stdout(&o);
    assert!(out.contains("created machine-specs/digger.yaml"), "{out}");
    assert!(out.contains("added \"generated/digger\" to the workspace members"), "{out}");
    assert!(out.contains("type Digger"), "{out}");
    assert!(out.contains("excavator check machine-specs/digger.yaml"), "{out}");
    scaffolded(&w, "digger");
    let spec = w.read("machine-specs/digger.yaml");
    assert!(spec.contains("λ = 1 = reach 3.3 m"), "{spec}");
    assert!(!w.path("machine-specs/digger.urdf").exists());
    // The crate's files are the pattern of the repository's generated crates.
    let allocations = w.read("generated/digger/tests/allocations.rs");
    assert!(allocations.contains("excavator_tests::generated_allocation_tests! { digger, Digger }"), "{allocations}");
}

#[test]
fn with_a_urdf_the_linkage_is_the_urdfs_and_its_joints_are_listed() {
    let w = Workspace::new("urdf");
    w.write("robot.urdf", &mini_urdf());
    let o = w.run(&["new", "my_digger", "--urdf", "robot.urdf"]);
    assert_eq!(exit(&o), Some(0), "{}", stderr(&o));
    let out = stdout(&o);
    for line in [
        "created machine-specs/my_digger.urdf, a copy of robot.urdf; its joints:",
        "  boom_joint: revolute, base_link -> boom_link, axis (0, -1, 0), limits [-0.4553, 1.0602] rad  <- the boom joint",
        "  arm_joint: revolute, boom_link -> arm_link",
        "  bucket_joint: revolute, arm_link -> bucket_link",
        "  tip_joint: fixed, bucket_link -> bucket_tip  <- bucket_tip is the bucket tip",
        "type MyDigger",
    ] {
        assert!(out.contains(line), "no {line:?} in\n{out}");
    }
    scaffolded(&w, "my_digger");
    assert_eq!(w.read("machine-specs/my_digger.urdf"), mini_urdf());
    let spec = w.read("machine-specs/my_digger.yaml");
    assert!(spec.contains("  urdf: \"my_digger.urdf\"\n"), "{spec}");
    assert!(spec.contains("joints: { boom: \"boom_joint\", arm: \"arm_joint\", bucket: \"bucket_joint\" }"), "{spec}");
    assert!(spec.contains("#   boom_joint: revolute"), "the joints are not listed in the spec");
    // The mini's URDF is the eXact arm, whose pins the PC05's are scaled from: fitted back
    // to it they are the eXact pins again (machine-specs/mini.yaml).
    assert!(spec.contains("rod_pin: { link: \"arm_link\", at: [-0.2505 m, 0.1589 m] }"), "{spec}");
}

#[test]
fn the_scaffold_closes_the_loop_in_the_simulator() {
    let w = Workspace::new("simulate");
    w.write("robot.urdf", &mini_urdf());
    let o = w.run(&["new", "digger", "--urdf", "robot.urdf"]);
    assert_eq!(exit(&o), Some(0), "{}", stderr(&o));
    let o =
        w.run(&["simulate", "--spec", "machine-specs/digger.yaml", "--duration", "4", "--no-plots", "--out", "out"]);
    assert_eq!(exit(&o), Some(0), "{}", stderr(&o));
    assert!(w.path("out").is_dir());
}

#[test]
fn a_bad_name_is_a_usage_error() {
    let w = Workspace::new("names");
    for name in ["Digger", "1digger", "dig-ger", "dig.ger", "type", "std", "excavator", "nalgebra", &"d".repeat(65)] {
        let o = w.run(&["new", name]);
        assert_eq!(exit(&o), Some(2), "{name}: {}", stderr(&o));
        assert!(stderr(&o).contains(&format!("bad machine name {name:?}")), "{name}: {}", stderr(&o));
        w.untouched();
    }
    // A name that would clash with the generated code's own types.
    let o = w.run(&["new", "vector3"]);
    assert_eq!(exit(&o), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("Vector3"), "{}", stderr(&o));
    w.untouched();
}

#[test]
fn an_existing_machine_is_a_usage_error() {
    let w = Workspace::new("existing");
    assert_eq!(exit(&w.run(&["new", "digger"])), Some(0));
    let before = w.read("Cargo.toml");
    let o = w.run(&["new", "digger"]);
    assert_eq!(exit(&o), Some(2));
    let err = stderr(&o);
    assert!(err.contains("a machine called \"digger\" already exists (machine-specs/digger.yaml, generated/digger, generated/digger in Cargo.toml's members)"), "{err}");
    assert_eq!(w.read("Cargo.toml"), before);
    // A spec alone is a machine too.
    let w = Workspace::new("existing-spec");
    w.write("machine-specs/digger.yaml", "machine: {}\n");
    let o = w.run(&["new", "digger"]);
    assert_eq!(exit(&o), Some(2));
    assert!(stderr(&o).contains("already exists (machine-specs/digger.yaml)"), "{}", stderr(&o));
    assert_eq!(w.read("Cargo.toml"), MANIFEST);
}

#[test]
fn an_unreadable_urdf_is_a_usage_error() {
    let w = Workspace::new("unreadable");
    let o = w.run(&["new", "digger", "--urdf", "missing.urdf"]);
    assert_eq!(exit(&o), Some(2));
    assert!(stderr(&o).starts_with("error: missing.urdf: cannot read the URDF: "), "{}", stderr(&o));
    w.untouched();
    let o = w.run(&["new", "digger", "--urdf", "generated"]);
    assert_eq!(exit(&o), Some(2));
    assert!(stderr(&o).contains("generated: is a directory, not a URDF file"), "{}", stderr(&o));
    w.untouched();
    w.write("binary.urdf", "<robot>\u{0}\u{0}");
    std::fs::write(w.path("binary.urdf"), [0x3c, 0xff, 0xfe]).unwrap_or_else(|e| panic!("{e}"));
    let o = w.run(&["new", "digger", "--urdf", "binary.urdf"]);
    assert_eq!(exit(&o), Some(2));
    assert!(stderr(&o).contains("not UTF-8"), "{}", stderr(&o));
    w.untouched();
}

#[test]
fn an_invalid_urdf_is_a_usage_error_that_says_where() {
    let w = Workspace::new("invalid");
    let cases: Vec<(&str, String, &str)> = vec![
        ("xml", "<robot name=\"r\">\n  <link name=\"a\">\n</robot>\n".into(), "error: bad.urdf:3:1: not well-formed XML: expected 'link' tag, not 'robot'\n"),
        ("not-urdf", "<?xml version=\"1.0\"?>\n<model/>\n".into(), "bad.urdf:2:1: not a URDF: the root element is <model>, expected <robot>"),
        (
            "bad-joint-type",
            "<robot name=\"r\">\n  <link name=\"a\"/>\n  <link name=\"b\"/>\n  <joint name=\"j\" type=\"hinge\"><parent link=\"a\"/><child link=\"b\"/></joint>\n</robot>\n".into(),
            "bad.urdf:1:1: robot: not a valid URDF: ",
        ),
        (
            "no-chain",
            "<robot name=\"r\">\n  <link name=\"a\"/>\n  <link name=\"b\"/>\n  <joint name=\"slide\" type=\"prismatic\"><parent link=\"a\"/><child link=\"b\"/><axis xyz=\"1 0 0\"/><limit lower=\"0\" upper=\"1\" effort=\"1\" velocity=\"1\"/></joint>\n</robot>\n".into(),
            "bad.urdf: no boom, arm and bucket: expected a chain of three revolute joints about the y axis (0 ±1 0), each mounted on the link the one before moves (docs/conventions.md); its joints are:\n  slide: prismatic, a -> b, axis (1, 0, 0), limits [0, 1] m",
        ),
        (
            "no-tip",
            mini_urdf().replace("<link name=\"bucket_tip\"/>", "").replace("<joint name=\"tip_joint\" type=\"fixed\">\n    <origin xyz=\"0.567 0 0\" rpy=\"0 0 0\"/>\n    <parent link=\"bucket_link\"/>\n    <child link=\"bucket_tip\"/>\n  </joint>", ""),
            "bad.urdf: the bucket link bucket_link has no link fixed to it to be the bucket tip",
        ),
        (
            "axis-not-y",
            mini_urdf().replacen("<axis xyz=\"0 -1 0\"/>", "<axis xyz=\"0 0 1\"/>", 1),
            "bad.urdf: no boom, arm and bucket",
        ),
        (
            "too-wide",
            mini_urdf().replacen("lower=\"-2.7157\" upper=\"0.7224\"", "lower=\"-3.1\" upper=\"3.1\"", 1),
            "the bucket joint's range is 355.2 deg wide, the PC05's 199.3 deg",
        ),
    ];
    for (what, text, expected) in cases {
        w.write("bad.urdf", &text);
        let o = w.run(&["new", "digger", "--urdf", "bad.urdf"]);
        assert_eq!(exit(&o), Some(2), "{what}: {}", stderr(&o));
        assert!(stderr(&o).contains(expected), "{what}: expected {expected:?} in\n{}", stderr(&o));
        w.untouched();
    }
}

/// A URDF as others write them: its axes +y, its links, joints and tip named otherwise, its
/// limits and one inertial placeholders, its base frame at the boom foot, elements the model
/// ignores. The scaffold replaces the placeholders in the sidecar (marked, the URDF copied
/// as it is), warns of the ignored elements, passes the check and digs.
#[test]
fn a_rough_urdf_gets_its_placeholders_replaced_in_the_sidecar() {
    let w = Workspace::new("rough");
    let mut urdf = mini_urdf().replace("axis xyz=\"0 -1 0\"", "axis xyz=\"0 1 0\"");
    for (a, b) in [
        ("base_link", "chassis"),
        ("boom_link", "link_a"),
        ("arm_link", "link_b"),
        ("bucket_link", "link_c"),
        ("bucket_tip", "teeth"),
        ("boom_joint", "j_lift"),
        ("arm_joint", "j_stick"),
        ("bucket_joint", "j_curl"),
        ("tip_joint", "j_teeth"),
    ] {
        urdf = urdf.replace(a, b);
    }
    for limits in [
        "lower=\"-0.4553\" upper=\"1.0602\"",
        "lower=\"-2.5499\" upper=\"-0.5395\"",
        "lower=\"-2.7157\" upper=\"0.7224\"",
    ] {
        urdf = urdf.replacen(limits, "lower=\"-1e6\" upper=\"1e6\"", 1);
    }
    let urdf = urdf
        .replacen("<origin xyz=\"0.28 0 0.95737\"", "<origin xyz=\"0.28 0 0\"", 1)
        .replacen("<mass value=\"130.123\"/>", "<mass value=\"-130.123\"/>", 1)
        .replacen(
            "<link name=\"chassis\"/>",
            "<link name=\"chassis\"><visual><geometry><box size=\"1 1 1\"/></geometry></visual></link>",
            1,
        );
    w.write("rough.urdf", &urdf);
    let o = w.run(&["new", "rough", "--urdf", "rough.urdf"]);
    assert_eq!(exit(&o), Some(0), "{}", stderr(&o));
    assert!(stderr(&o).contains("warning: machine-specs/rough.urdf:"), "{}", stderr(&o));
    assert!(stderr(&o).contains("<visual> ignored"), "{}", stderr(&o));
    scaffolded(&w, "rough");
    assert_eq!(w.read("machine-specs/rough.urdf"), urdf, "the URDF was changed");
    let spec = w.read("machine-specs/rough.yaml");
    for entry in [
        "  base_height: 0.9573 m ",
        "  limits: ",
        "    boom: [-1.0559 rad, 0.452 rad] ",
        "    arm: [0.5428 rad, 2.5534 rad] ",
        "    bucket: [-0.7155 rad, 2.7628 rad] ",
        "  inertias: ",
        "    arm: { mass: ",
    ] {
        let line = spec.lines().find(|l| l.starts_with(entry)).unwrap_or_else(|| panic!("no {entry:?} in\n{spec}"));
        assert!(line.contains("PLACEHOLDER"), "{line}");
    }
    // The PC05's ranges between pin lines are the mini's, mirrored for the +y axes: the arm
    // hangs under the boom (positive angles about +y), as on the mini.
    let o = w.run(&["simulate", "--spec", "machine-specs/rough.yaml", "--duration", "4", "--no-plots", "--out", "out"]);
    assert_eq!(exit(&o), Some(0), "{}", stderr(&o));
}

#[test]
fn a_base_frame_off_the_ground_is_a_warning() {
    let w = Workspace::new("off-ground");
    // The boom foot 10 m up: a valid machine, but the tip cannot reach the ground at z = 0.
    w.write("high.urdf", &mini_urdf().replacen("<origin xyz=\"0.28 0 0.95737\"", "<origin xyz=\"0.28 0 10\"", 1));
    let o = w.run(&["new", "digger", "--urdf", "high.urdf"]);
    assert_eq!(exit(&o), Some(0), "{}", stderr(&o));
    let out = stdout(&o);
    assert!(out.contains("warning: the dig task does not fit this machine"), "{out}");
    assert!(out.contains("z = 0 of the base frame, which must be the ground"), "{out}");
    scaffolded(&w, "digger");
}

#[test]
fn outside_a_workspace_it_says_where_to_run() {
    let dir = std::env::temp_dir().join(format!("excavator-new-nowhere-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap_or_else(|e| panic!("{e}"));
    let o = run_in(&dir, &["new", "digger"]);
    let _ = std::fs::remove_dir_all(&dir);
    assert_eq!(exit(&o), Some(2));
    assert!(stderr(&o).contains("no excavator workspace here"), "{}", stderr(&o));
}

#[test]
fn it_runs_from_a_subdirectory_of_the_workspace() {
    let w = Workspace::new("subdir");
    let o = run_in(&w.path("generated"), &["new", "digger"]);
    assert_eq!(exit(&o), Some(0), "{}", stderr(&o));
    assert!(w.path("machine-specs/digger.yaml").is_file());
}
