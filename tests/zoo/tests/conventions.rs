//! A convention is a way of writing a machine down, not a property of the machine: each
//! seed digs as its canonical twin does (the same machine written in the PC05's frames, axis
//! signs and ground), under the same controller, task and soil. What may differ is the
//! round-off of the transformed numbers and where the encoders' counts fall.

use excavator_model::ReferenceModel;
use excavator_sim::scenario::{Scenario, simulate};
use excavator_spec::MachineSpec;
use excavator_zoo::design::{Proto, make};

/// The payload at the end, kg, and the RMS tip error against the reference, m.
fn dig(spec: &MachineSpec) -> (f64, f64) {
    let rec = simulate(&ReferenceModel::new(spec), spec, &Scenario::default(), |_| {})
        .unwrap_or_else(|e| panic!("{}: {e}", spec.name));
    let s = &rec.samples;
    let squares: f64 =
        s.iter().map(|x| (x.reference.pose[0] - x.tip[0]).powi(2) + (x.reference.pose[1] - x.tip[1]).powi(2)).sum();
    (s.last().map_or(0.0, |x| x.payload), (squares / s.len() as f64).sqrt())
}

#[test]
fn every_seed_digs_as_its_canonical_twin() {
    let proto = Proto::load().unwrap_or_else(|e| panic!("{e}"));
    let mut failures = Vec::new();
    for seed in 0..16 {
        let s = make(&proto, seed).unwrap_or_else(|e| panic!("{e}"));
        let ((payload, error), (twin_payload, twin_error)) = (dig(&s.loaded.spec), dig(&s.canonical));
        eprintln!(
            "{}: payload {payload:.2} kg (twin {twin_payload:.2}), tip error {:.1} mm RMS (twin {:.1})",
            s.name(),
            error * 1e3,
            twin_error * 1e3
        );
        if (payload - twin_payload).abs() > 0.01 * twin_payload || (error - twin_error).abs() > 0.02 * twin_error {
            failures.push(s.name());
        }
    }
    assert!(failures.is_empty(), "these seeds dig otherwise than their canonical twins: {failures:?}");
}
