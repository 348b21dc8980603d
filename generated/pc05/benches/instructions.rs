//! Instructions per call under callgrind, generated code against the reference model:
//! `cargo bench -p pc05 --bench instructions` (needs valgrind). Each figure is the
//! difference of two runs, with N and with 0 calls, divided by N, so start-up and the
//! reference model's construction cancel out.

mod common;

use common::{FUNCTIONS, Q, QD, function, reference};
use excavator::{Machine, Vector3};

const CALLS: u64 = 20_000;

fn run<M: Machine>(m: &M, name: &str, n: u64) -> f64 {
    let (q, qd) = (Vector3::from(Q), Vector3::from(QD));
    let x = m.tip_pose(&q);
    let f = function::<M>(name);
    (0..n).map(|_| f(m, std::hint::black_box(&q), std::hint::black_box(&qd), std::hint::black_box(&x))).sum()
}

fn child(name: &str, which: &str, n: u64) {
    let total = if which == "generated" { run(&pc05::Pc05, name, n) } else { run(&reference(), name, n) };
    std::hint::black_box(total);
}

/// Instructions executed by the whole child process.
fn instructions(function: &str, which: &str, n: u64) -> Result<u64, String> {
    excavator_tests::callgrind::instructions_of_self(&["--child", function, which, &n.to_string()])
}

fn per_call(function: &str, which: &str) -> Result<f64, String> {
    let base = instructions(function, which, 0)?;
    let full = instructions(function, which, CALLS)?;
    Ok(full.saturating_sub(base) as f64 / CALLS as f64)
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    if let Some(i) = args.iter().position(|a| a == "--child") {
        let n = args.get(i + 3).and_then(|n| n.parse().ok()).unwrap_or(0);
        child(args.get(i + 1).map_or("", String::as_str), args.get(i + 2).map_or("", String::as_str), n);
        return;
    }
    println!("{:<36} {:>12} {:>12} {:>8}", "instructions per call", "generated", "reference", "ratio");
    for f in FUNCTIONS {
        match (per_call(f, "generated"), per_call(f, "reference")) {
            (Ok(g), Ok(r)) => println!("{f:<36} {g:>12.1} {r:>12.1} {:>7.1}x", r / g),
            (Err(e), _) | (_, Err(e)) => {
                println!("{f}: {e}");
                return;
            }
        }
    }
}
