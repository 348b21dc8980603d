//! Identification of 60 s of 1 kHz data (issue 22's target: under 1 s): the PC05's
//! excitation run against a plant 20 % heavier with 50 % more friction, every axis sample's
//! sensor readings, through `identify_log` (filtering, regression samples, two weighted
//! least-squares passes, the held-out score, the physical parameters).
//! `cargo bench -p excavator-sim --bench identification`; see docs/performance.md.

use divan::{Bencher, black_box};
use excavator_model::ReferenceModel;
use excavator_sim::identification::log::JointLog;
use excavator_sim::identification::{Settings, identify_log};
use excavator_sim::scenario::{Perturbation, Scenario, simulate};

fn main() {
    divan::main();
}

#[divan::bench(sample_count = 10)]
fn identify_60_s_at_1_khz(b: Bencher) {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../machine-specs/pc05.yaml");
    let spec = excavator_spec::load(&path, "pc05.yaml").unwrap_or_else(|d| panic!("{d}")).spec;
    let model = ReferenceModel::new(&spec);
    let perturbation = Perturbation { mass: 0.2, inertia: 0.2, friction: 0.5, ..Perturbation::default() };
    let s = Scenario { task: "excite".into(), soil: None, duration: Some(60.0), perturbation, ..Scenario::default() };
    let rec = simulate(&model, &spec, &s, |_| {}).unwrap_or_else(|e| panic!("{e}"));
    let log = JointLog::from_recording(&rec);
    assert_eq!(log.time.len(), 60_000);
    let settings = Settings::default();
    b.bench_local(|| identify_log(&model, &spec, black_box(&log), &settings).map(|r| r.identified.condition_number));
}
