//! `excavator eval`: the model, one JSON line in, one JSON line out, so an engineer can
//! inspect a model from the shell and cross-check it with other tools.

use std::io::{BufRead, Write};
use std::path::Path;

use excavator_control::Machine;
use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};

use crate::Failure;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Input {
    q: [f64; 3],
    qd: [f64; 3],
    #[serde(default)]
    qdd: Option<[f64; 3]>,
}

#[derive(Serialize)]
#[allow(non_snake_case)]
struct Output {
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

/// Evaluates one line.
fn evaluate<M: Machine>(m: &M, line: &str) -> Result<String, String> {
    let input: Input = serde_json::from_str(line).map_err(|e| e.to_string())?;
    let all = input.q.iter().chain(&input.qd).chain(input.qdd.iter().flatten());
    if !all.into_iter().all(|x| x.is_finite()) {
        return Err("every number must be finite".into());
    }
    let (q, qd) = (Vector3::from(input.q), Vector3::from(input.qd));
    let qdd = Vector3::from(input.qdd.unwrap_or([0.0; 3]));
    let mut terms = excavator_control::Terms::default();
    m.all_terms(&q, &qd, &mut terms);
    let out = Output {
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

/// Evaluates every line of `input`; malformed lines are reported on `errors` with their
/// line number and skipped. Returns how many were malformed.
pub fn eval_lines<M: Machine>(
    m: &M,
    input: impl BufRead,
    mut output: impl Write,
    mut errors: impl Write,
) -> Result<usize, Failure> {
    let mut bad = 0;
    for (i, line) in input.lines().enumerate() {
        let n = i + 1;
        let line = match line {
            Ok(l) => l,
            Err(e) => {
                bad += 1;
                writeln!(errors, "line {n}: cannot read: {e}").map_err(Failure::Output)?;
                continue;
            }
        };
        if line.trim().is_empty() {
            continue;
        }
        match evaluate(m, &line) {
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
