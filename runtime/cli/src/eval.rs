//! `excavator eval`: the model, one JSON line in, one JSON line out, so an engineer can
//! inspect a model from the shell and cross-check it with other tools.
//!
//! Each output line starts with `"line"`, the number of the input line it answers, and
//! echoes the input's `id` if it has one: a skipped line (malformed, or a state at which the
//! model is not finite) leaves no gap that could shift the answers against the questions.

use std::io::{BufRead, Write};
use std::path::Path;

use excavator_can::lines::{BoundedLines, Line};
use excavator_control::Machine;
use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};

use crate::Failure;

/// The longest input line, bytes: a state is under 300, so this leaves room for any `id`.
pub const MAX_LINE_BYTES: usize = 64 * 1024;

/// The longest error message about one line, characters (a parser's message can quote the
/// input).
const MAX_MESSAGE_CHARS: usize = 300;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Input {
    q: [f64; 3],
    qd: [f64; 3],
    #[serde(default)]
    qdd: Option<[f64; 3]>,
    /// Any JSON value (null too), echoed in the output.
    #[serde(default, deserialize_with = "present")]
    id: Option<serde_json::Value>,
}

/// `Some` whenever the key is there, `null` included.
fn present<'de, D: serde::Deserializer<'de>>(d: D) -> Result<Option<serde_json::Value>, D::Error> {
    serde_json::Value::deserialize(d).map(Some)
}

#[derive(Serialize)]
#[allow(non_snake_case)]
struct Output {
    /// The input line's number, from 1.
    line: usize,
    #[serde(skip_serializing_if = "Option::is_none")]
    id: Option<serde_json::Value>,
    D: [[f64; 3]; 3],
    C: [[f64; 3]; 3],
    C_qd: [f64; 3],
    G: [f64; 3],
    tau: [f64; 3],
    tip: [f64; 3],
    J: [[f64; 3]; 3],
    Jdot_qd: [f64; 3],
    y: [f64; 3],
    A: [f64; 3],
    /// The joints (`boom`, `arm`, `bucket`) whose angle in `q` is outside the spec's limits:
    /// the model is evaluated there all the same, but no machine can be in that pose.
    outside_limits: Vec<&'static str>,
}

fn rows(m: &Matrix3<f64>) -> [[f64; 3]; 3] {
    [0, 1, 2].map(|r| [m[(r, 0)], m[(r, 1)], m[(r, 2)]])
}

fn arr(v: &Vector3<f64>) -> [f64; 3] {
    [v[0], v[1], v[2]]
}

/// The first number of the output that is not finite, named as `D[1][2]`.
fn first_non_finite(out: &Output) -> Option<String> {
    let matrices = [("D", &out.D), ("C", &out.C), ("J", &out.J)];
    for (name, m) in matrices {
        for (r, row) in m.iter().enumerate() {
            if let Some(c) = row.iter().position(|x| !x.is_finite()) {
                return Some(format!("{name}[{r}][{c}] = {}", row[c]));
            }
        }
    }
    let vectors = [
        ("C_qd", &out.C_qd),
        ("G", &out.G),
        ("tau", &out.tau),
        ("tip", &out.tip),
        ("Jdot_qd", &out.Jdot_qd),
        ("y", &out.y),
        ("A", &out.A),
    ];
    vectors
        .into_iter()
        .find_map(|(name, v)| v.iter().position(|x| !x.is_finite()).map(|k| format!("{name}[{k}] = {}", v[k])))
}

/// A message cut to [`MAX_MESSAGE_CHARS`].
fn bounded(message: String) -> String {
    match message.char_indices().nth(MAX_MESSAGE_CHARS) {
        None => message,
        Some((end, _)) => format!("{}… ({} bytes)", &message[..end], message.len()),
    }
}

/// Evaluates line `n`.
fn evaluate<M: Machine>(m: &M, n: usize, line: &str) -> Result<String, String> {
    let input: Input = serde_json::from_str(line).map_err(|e| bounded(e.to_string()))?;
    let all = input.q.iter().chain(&input.qd).chain(input.qdd.iter().flatten());
    if !all.into_iter().all(|x| x.is_finite()) {
        return Err("every number must be finite".into());
    }
    let (q, qd) = (Vector3::from(input.q), Vector3::from(input.qd));
    let qdd = Vector3::from(input.qdd.unwrap_or([0.0; 3]));
    let mut terms = excavator_control::Terms::default();
    m.all_terms(&q, &qd, &mut terms);
    let out = Output {
        line: n,
        id: input.id,
        D: rows(&terms.inertia),
        C: rows(&terms.coriolis_matrix),
        C_qd: arr(&terms.coriolis),
        G: arr(&terms.gravity),
        tau: arr(&m.inverse_dynamics(&q, &qd, &qdd)),
        tip: arr(&terms.tip),
        J: rows(&terms.jacobian),
        Jdot_qd: arr(&terms.jacobian_derivative_times_velocity),
        y: arr(&terms.cylinder_positions),
        A: arr(&terms.moment_arms),
        outside_limits: outside_limits(m, &q),
    };
    // JSON has no NaN or infinity (serde_json would write null): a state at which the model
    // overflows is an error of that line, not a row of nulls.
    if let Some(what) = first_non_finite(&out) {
        return Err(format!("the model is not finite at this state ({what}); no output for this line"));
    }
    serde_json::to_string(&out).map_err(|e| e.to_string())
}

fn outside_limits<M: Machine>(m: &M, q: &Vector3<f64>) -> Vec<&'static str> {
    let p = m.parameters();
    ["boom", "arm", "bucket"]
        .into_iter()
        .enumerate()
        .filter(|&(k, _)| !(p.joint_lower[k]..=p.joint_upper[k]).contains(&q[k]))
        .map(|(_, name)| name)
        .collect()
}

/// Evaluates every line of `input`; malformed lines (not JSON, not a state, longer than
/// [`MAX_LINE_BYTES`], not UTF-8) and states at which the model is not finite are reported
/// on `errors` with their line number and skipped. Returns how many were skipped.
pub fn eval_lines<M: Machine>(
    m: &M,
    input: impl BufRead,
    mut output: impl Write,
    mut errors: impl Write,
) -> Result<usize, Failure> {
    let mut bad = 0;
    let mut lines = BoundedLines::new(input, MAX_LINE_BYTES);
    loop {
        let (n, line) = match lines.next_line() {
            Ok(Some(l)) => l,
            Ok(None) => break,
            Err(e) => {
                bad += 1;
                writeln!(errors, "line {}: cannot read: {e}", lines.line_number() + 1).map_err(Failure::Output)?;
                break;
            }
        };
        let line = match line {
            Line::Text(t) => t,
            other => {
                bad += 1;
                let message = other.problem(MAX_LINE_BYTES).unwrap_or_default();
                writeln!(errors, "line {n}: {message}").map_err(Failure::Output)?;
                continue;
            }
        };
        if line.trim().is_empty() {
            continue;
        }
        match evaluate(m, n, &line) {
            Ok(json) => writeln!(output, "{json}").map_err(Failure::Output)?,
            Err(e) => {
                bad += 1;
                writeln!(errors, "line {n}: {e}").map_err(Failure::Output)?;
            }
        }
    }
    Ok(bad)
}

pub fn eval_spec(spec: &Path) -> Result<(), Failure> {
    let (loaded, _) = crate::spec_arg::load(Some(spec))?;
    eval_stdio(&excavator_model::ReferenceModel::new(&loaded.spec))
}

/// The same, computed by a built-in machine's generated code.
pub fn eval_machine(name: &str) -> Result<(), Failure> {
    crate::machines::with_machine!(name, |m| eval_stdio(m))
}

fn eval_stdio<M: Machine>(m: &M) -> Result<(), Failure> {
    let bad = eval_lines(m, std::io::stdin().lock(), std::io::stdout().lock(), std::io::stderr().lock())?;
    if bad > 0 { Err(Failure::BadLines(bad)) } else { Ok(()) }
}
