//! Time per call, generated code against the reference model (divan):
//! `cargo bench -p pc05 --bench speed`. Read the median (and fastest) column; see
//! docs/performance.md.

mod common;

use common::{FUNCTIONS, Q, QD, function, reference};
use divan::{Bencher, black_box};
use excavator::{Machine, Vector3};

fn main() {
    divan::main();
}

fn run<M: Machine + Sync>(b: Bencher, m: &M, name: &str) {
    let (q, qd) = (Vector3::from(Q), Vector3::from(QD));
    let x = m.tip_pose(&q);
    let f = function::<M>(name);
    b.bench(|| f(m, black_box(&q), black_box(&qd), black_box(&x)));
}

#[divan::bench(args = FUNCTIONS)]
fn generated(b: Bencher, function: &str) {
    run(b, &pc05::Pc05, function);
}

#[divan::bench(args = FUNCTIONS)]
fn reference_model(b: Bencher, function: &str) {
    run(b, &reference(), function);
}
