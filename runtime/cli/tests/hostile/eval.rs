//! Class 7, `eval`: a non-finite result is an error of its line (exit 1), never a `null`;
//! every output line carries its input's line number and echoes its `id`, so that the
//! answers stay aligned with the questions after a skipped line.

use crate::harness::{Case, Ran, run_class};

const GOOD: &str = "{\"q\":[0,-1,-1],\"qd\":[0,0,0]}";

/// Both models: the reference model of a spec and a built-in machine's generated code.
fn both(name: &str, stdin: &str) -> Vec<Case> {
    vec![
        Case::new(&format!("{name}-spec"), &["eval", "--spec", "{root}/machine-specs/pc05.yaml"]).stdin(stdin),
        Case::new(&format!("{name}-machine"), &["eval", "--machine", "pc05"]).stdin(stdin),
    ]
}

/// No number of the output is null (JSON's stand-in for NaN and infinity); an `id` may be.
fn no_nulls(ran: &Ran) -> Result<(), String> {
    if ran.stdout.replace("\"id\":null", "").contains("null") {
        return Err("an output has a null".into());
    }
    Ok(())
}

/// The `line` of each output line.
fn lines_of(ran: &Ran) -> Result<Vec<u64>, String> {
    ran.stdout
        .lines()
        .map(|l| {
            let v: serde_json::Value = serde_json::from_str(l).map_err(|e| format!("{e}: {l}"))?;
            v["line"].as_u64().ok_or_else(|| format!("no line number in {l}"))
        })
        .collect()
}

fn aligned_1_3_5(ran: &Ran) -> Result<(), String> {
    no_nulls(ran)?;
    let lines = lines_of(ran)?;
    if lines == [1, 3, 5] { Ok(()) } else { Err(format!("outputs answer lines {lines:?}, expected [1, 3, 5]")) }
}

fn only_line_2(ran: &Ran) -> Result<(), String> {
    no_nulls(ran)?;
    let lines = lines_of(ran)?;
    if lines == [2] { Ok(()) } else { Err(format!("outputs answer lines {lines:?}, expected [2]")) }
}

pub fn cases() -> Vec<Case> {
    let mut cases = Vec::new();
    // States at which the model overflows: errors of their lines, the good line after them
    // answered as line 2.
    for (name, state, says) in [
        ("huge-velocity", "{\"q\":[0,-1,-1],\"qd\":[1e200,0,0]}", "(C_qd["),
        ("huge-velocity-arm", "{\"q\":[0,-1,-1],\"qd\":[0,1e160,0]}", "not finite"),
        ("huge-acceleration", "{\"q\":[0,-1,-1],\"qd\":[0,0,0],\"qdd\":[1e308,1e308,1e308]}", "(tau["),
        ("largest-velocity", "{\"q\":[0,-1,-1],\"qd\":[1.7976931348623157e308,0,0]}", "not finite"),
    ] {
        for case in both(&format!("non-finite-{name}"), &format!("{state}\n{GOOD}\n")) {
            cases.push(
                case.exit(1)
                    .stderr_has("line 1: the model is not finite at this state")
                    .stderr_has(says)
                    .stderr_has("1 input line could not be evaluated")
                    .check(only_line_2),
            );
        }
    }
    // Numbers JSON cannot carry as finite: refused where they enter.
    for (name, state) in [
        ("nan-literal", "{\"q\":[NaN,-1,-1],\"qd\":[0,0,0]}"),
        ("infinity-literal", "{\"q\":[Infinity,-1,-1],\"qd\":[0,0,0]}"),
        ("out-of-range", "{\"q\":[1e999,-1,-1],\"qd\":[0,0,0]}"),
        ("null-number", "{\"q\":[null,-1,-1],\"qd\":[0,0,0]}"),
        ("string-number", "{\"q\":[\"0\",-1,-1],\"qd\":[0,0,0]}"),
    ] {
        for case in both(&format!("input-{name}"), &format!("{state}\n{GOOD}\n")) {
            cases.push(case.exit(1).stderr_has("line 1: ").check(only_line_2));
        }
    }
    // Alignment: line numbers count blank and bad lines; ids are echoed as given.
    let mixed = format!("{GOOD}\nnot json\n{GOOD}\n\n{GOOD}\n");
    for case in both("aligned-after-bad-and-blank-lines", &mixed) {
        cases.push(case.exit(1).stderr_has("line 2: ").check(aligned_1_3_5));
    }
    let ids = "{\"q\":[0,-1,-1],\"qd\":[0,0,0],\"id\":\"a\"}\n\
               {\"q\":[0,-1,-1],\"qd\":[1e200,0,0],\"id\":\"b\"}\n\
               {\"q\":[0,-1,-1],\"qd\":[0,0,0],\"id\":[1,{\"k\":null}]}\n";
    for case in both("ids-echoed", ids) {
        cases.push(
            case.exit(1)
                .stdout_has("{\"line\":1,\"id\":\"a\",\"D\":")
                .stdout_has("{\"line\":3,\"id\":[1,{\"k\":null}],\"D\":")
                .stderr_has("line 2: the model is not finite"),
        );
    }
    for case in both("id-null-echoed", "{\"q\":[0,-1,-1],\"qd\":[0,0,0],\"id\":null}\n") {
        cases.push(case.exit(0).stdout_has("{\"line\":1,\"id\":null,\"D\":"));
    }
    let big_id = format!("{{\"q\":[0,-1,-1],\"qd\":[0,0,0],\"id\":\"{}\"}}\n", "i".repeat(60_000));
    for case in both("id-of-60-kb", &big_id) {
        cases.push(case.exit(0).stdout_has("{\"line\":1,\"id\":\"iii"));
    }
    for case in both("no-id-no-key", &format!("{GOOD}\n")) {
        cases.push(case.exit(0).stdout_has("{\"line\":1,\"D\":"));
    }
    for case in both("empty-stdin", "") {
        cases.push(case.exit(0));
    }
    for case in both("blank-lines-only", "\n \n\t\n") {
        cases.push(case.exit(0));
    }
    for case in both("crlf-line", &format!("{GOOD}\r\n")) {
        cases.push(case.exit(0).stdout_has("{\"line\":1,"));
    }
    for case in both("duplicate-key", "{\"q\":[0,-1,-1],\"q\":[0,0,0],\"qd\":[0,0,0]}\n") {
        cases.push(case.exit(1).stderr_has("line 1: duplicate field `q`"));
    }
    cases
}

#[test]
fn eval() {
    run_class("eval", cases());
}
