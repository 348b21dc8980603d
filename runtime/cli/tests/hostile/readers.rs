//! Class 1, readers: every read is bounded (size, line length, nesting), a device or a pipe
//! is refused before it is read, and one bad line of a log is reported and skipped.

use crate::harness::{Case, run_class};

/// Every argument that names a file the tool reads, as (subcommand words, where the path
/// goes). `{path}` is the hostile path.
fn file_arguments() -> Vec<(&'static str, Vec<&'static str>)> {
    vec![
        ("check", vec!["check", "{path}"]),
        ("eval-spec", vec!["eval", "--spec", "{path}"]),
        ("expand", vec!["expand", "{path}"]),
        ("urdf", vec!["urdf", "{path}"]),
        ("dbc", vec!["dbc", "{path}"]),
        ("simulate-spec", vec!["simulate", "--spec", "{path}", "--out", "{dir}/out"]),
        ("sil-spec", vec!["sil", "--spec", "{path}", "--log", "{dir}/bus.log"]),
        (
            "replay-spec",
            vec!["replay", "--spec", "{path}", "{root}/runtime/cli/tests/hostile/empty.log", "--out", "{dir}/replay"],
        ),
    ]
}

fn with_path(words: &[&str], path: &str) -> Vec<String> {
    words.iter().map(|w| w.replace("{path}", path)).collect()
}

pub fn cases() -> Vec<Case> {
    let mut cases = Vec::new();
    for (name, words) in file_arguments() {
        for (device, what) in [("/dev/zero", "zero"), ("/dev/urandom", "urandom"), ("/dev/stdin", "stdin")] {
            let args = with_path(&words, device);
            let mut case = Case::new(&format!("{name}-{what}"), &[]).exit(2).stderr_has("is not a regular file");
            case.args = args;
            if what == "stdin" {
                // An endless stdin: without the refusal the read never ends.
                case = case.stdin(vec![b'a'; 1 << 20]);
            }
            cases.push(case);
        }
        let mut dir_case = Case::new(&format!("{name}-directory"), &[]).exit(2).file("d/keep", "");
        dir_case.args = with_path(&words, "{dir}/d");
        cases.push(dir_case);
        let mut missing = Case::new(&format!("{name}-missing"), &[]).exit(2);
        missing.args = with_path(&words, "{dir}/no-such-file");
        cases.push(missing);
    }
    cases
}

#[test]
fn readers() {
    run_class("readers", cases());
}
