//! Class 3, names that become code: a machine, message or signal name that the generated
//! code could not compile or a DBC reader could not parse is refused by `check` (and by every
//! command that loads the spec) with the reason and its position, and `excavator new` refuses
//! the same machine names; every odd name that is accepted expands, and is the same name in
//! the code, the DBC and the CSV.

use crate::harness::{Case, run_class};
use crate::pc05_edits::{check, refused};

fn machine(name: &str) -> (&'static str, String) {
    ("  name: pc05\n", format!("  name: {name}\n"))
}

/// `excavator new NAME` in a workspace of its own: refused (exit 2) before anything is
/// written, as `check` refuses the name.
fn new(case: &str, name: &str, message: &str) -> Case {
    Case::new(case, &["new", name])
        .file("Cargo.toml", "[workspace]\nmembers = []\n")
        .file("machine-specs/README", "")
        .exit(2)
        .stderr_has(&format!("bad machine name {name:?}"))
        .stderr_has(message)
        .unchanged("Cargo.toml")
}

const ODD: &str = "tests/corpus/names/odd_names.yaml";
/// One frame of the odd-names spec's first message (`type`: signals `struct`, `data`,
/// `values`, `Ok`), all zero.
const ODD_LOG: &str = "(0.000000) vcan0 181#0000000000000000\n";

pub fn cases() -> Vec<Case> {
    let odd = format!("{{root}}/{ODD}");
    let odd = odd.as_str();
    let long = "pc05_with_a_name_longer_than_a_crate_may_have_on_crates_io_which_is_64";
    let owned: Vec<(String, (&str, String))> = vec![
        ("machine-keyword".into(), machine("async")),
        ("machine-keyword-gen".into(), machine("gen")),
        ("machine-standard-crate".into(), machine("core")),
        ("machine-shadows-vector3".into(), machine("vector3")),
        ("machine-shadows-controller".into(), machine("position_controller")),
        ("machine-shadows-self-tests".into(), machine("self_tests")),
        ("machine-shadows-prelude".into(), machine("result")),
        ("machine-too-long".into(), machine(long)),
        ("machine-not-ascii".into(), machine("pç05")),
    ];
    let messages = [
        "\"async\" is a Rust keyword",
        "\"gen\" is a Rust keyword",
        "\"core\" is the name of a standard crate",
        "\"vector3\" would name the generated type Vector3, which the generated code already uses",
        "\"position_controller\" would name the generated type PositionController, which the generated code already uses",
        "\"self_tests\" would name the generated type SelfTests, which the generated code already uses",
        "\"result\" would name the generated type Result, which would shadow Rust's prelude Result",
        "at most 64 characters (got 70)",
        "expected a lower-case Rust identifier",
    ];
    let mut cases: Vec<Case> = owned
        .iter()
        .zip(messages)
        .map(|((name, (from, to)), message)| {
            check(name, &[(from, to.as_str())], &format!("spec.yaml:{{line}}:9: machine.name: {message}"))
        })
        .collect();
    cases.extend([
        check(
            "message-dbc-keyword",
            &[("    - name: boom_status\n", "    - name: BO_\n")],
            "spec.yaml:{line}:13: can.messages[0].name: \"BO_\" is a DBC keyword",
        ),
        check(
            "message-dbc-keyword-version",
            &[("    - name: boom_status\n", "    - name: VERSION\n")],
            "can.messages[0].name: \"VERSION\" is a DBC keyword",
        ),
        check(
            "message-shadows-can-module",
            &[("    - name: rod_pressures\n", "    - name: can_error\n")],
            "spec.yaml:{line}:13: can.messages[3].name: the message name \"can_error\" would name the generated type CanError",
        ),
        check(
            "message-shadows-prelude",
            &[("    - name: rod_pressures\n", "    - name: Option\n")],
            "can.messages[3].name: the message name \"Option\" would name the generated type Option, which would shadow",
        ),
        check(
            "message-no-type",
            &[("    - name: rod_pressures\n", "    - name: __\n")],
            "can.messages[3].name: the message name \"__\" gives no Rust type name",
        ),
        check(
            "message-self",
            &[("    - name: rod_pressures\n", "    - name: self\n")],
            "can.messages[3].name: the message name \"self\" gives no Rust type name",
        ),
        check(
            "messages-one-type",
            &[("    - name: arm_status\n", "    - name: BOOM_status\n"), ("    - name: boom_status\n", "    - name: BOOM__status\n")],
            "can.messages[1].name: \"BOOM_status\" and \"BOOM__status\" (at can.messages[0].name) would both be the Rust type BOOMStatus",
        ),
        check(
            "message-dash",
            &[("    - name: rod_pressures\n", "    - name: rod-pressures\n")],
            "can.messages[3].name: expected a message name: letters, digits and _",
        ),
        check(
            "message-too-long",
            &[("    - name: rod_pressures\n", &format!("    - name: {}\n", "r".repeat(65)))],
            "can.messages[3].name: a message name has at most 64 characters (got 65)",
        ),
        check(
            "signal-dbc-keyword",
            &[("- { name: supply, carries:", "- { name: SG_, carries:")],
            "spec.yaml:{line}:19: can.messages[3].signals[3].name: \"SG_\" is a DBC keyword",
        ),
        check(
            "signal-dbc-keyword-filter",
            &[("- { name: supply, carries:", "- { name: FILTER, carries:")],
            "can.messages[3].signals[3].name: \"FILTER\" is a DBC keyword",
        ),
        check(
            "signal-self",
            &[("- { name: supply, carries:", "- { name: self, carries:")],
            "can.messages[3].signals[3].name: \"self\" cannot be a Rust field name",
        ),
        check(
            "signal-upper-self",
            &[("- { name: supply, carries:", "- { name: Self, carries:")],
            "can.messages[3].signals[3].name: \"Self\" cannot be a Rust field name",
        ),
        check(
            "signal-time-column",
            &[("- { name: supply, carries:", "- { name: time, carries:")],
            "can.messages[3].signals[3].name: \"time\" is the first column of excavator replay's CSV",
        ),
        check(
            "signal-unicode",
            &[("- { name: supply, carries:", "- { name: supplü, carries:")],
            "can.messages[3].signals[3].name: expected a signal name: letters, digits and _",
        ),
        // Every command that loads a spec refuses such a name, before writing anything.
        refused(
            "dbc-refuses-a-keyword",
            &["dbc", "spec.yaml"],
            &[("- { name: supply, carries:", "- { name: VAL_, carries:")],
            "spec.yaml:{line}:19: can.messages[3].signals[3].name: \"VAL_\" is a DBC keyword",
        ),
        refused(
            "replay-refuses-the-time-column",
            &["replay", "--spec", "spec.yaml", "bus.log", "--out", "replay"],
            &[("- { name: supply, carries:", "- { name: time, carries:")],
            "\"time\" is the first column",
        )
        .file("bus.log", ODD_LOG),
        refused(
            "expand-refuses-a-shadowing-machine",
            &["expand", "spec.yaml"],
            &[("  name: pc05\n", "  name: option\n")],
            "spec.yaml:{line}:9: machine.name: \"option\" would name the generated type Option",
        ),
        // `excavator new` refuses what `check` refuses.
        new("new-keyword", "async", "is a Rust keyword"),
        new("new-standard-crate", "core", "is the name of a standard crate"),
        new("new-shadows-vector3", "vector3", "Vector3, which the generated code already uses"),
        new("new-shadows-self-tests", "self_tests", "SelfTests, which the generated code already uses"),
        new("new-shadows-prelude", "result", "shadow Rust's prelude Result"),
        new("new-too-long", long, "at most 64 characters"),
        // Odd names that are accepted compile, and are themselves in the code, DBC and CSV.
        Case::new("odd-names-check", &["check", odd])
            .exit(0)
            .stdout_has("is a valid machine spec"),
        Case::new("odd-names-expand", &["expand", odd])
            .exit(0)
            .stdout_has("pub r#struct: f64")
            .stdout_has("pub Ok: f64")
            .stdout_has("pub struct Type {"),
        Case::new("odd-names-dbc", &["dbc", odd])
            .exit(0)
            .stdout_has("BO_ 385 type: 8 MACHINE")
            .stdout_has(" SG_ struct : 0|16@1-"),
        Case::new(
            "odd-names-replay-csv",
            &["replay", "--spec", odd, "bus.log", "--out", "replay", "--no-plots"],
        )
        .file("bus.log", ODD_LOG)
        .exit(0)
        .file_has("replay/replay.csv", "struct [rad],data [N],values [m/s],Ok [Pa]")
        .may_create("replay/*"),
    ]);
    cases
}

#[test]
fn names() {
    run_class("names", cases());
}
