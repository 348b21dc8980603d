//! The simulator's cost per 1 ms axis sample, by part, and the default run end to end
//! (divan): `cargo bench -p excavator-sim --bench simulation`. See docs/performance.md.

use divan::{Bencher, black_box};
use excavator_model::ReferenceModel;
use excavator_sim::plant::Plant;
use excavator_sim::rng::Rng;
use excavator_sim::scenario::{self, Scenario};
use excavator_spec::ir::MachineSpec;

fn main() {
    divan::main();
}

fn spec() -> MachineSpec {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../machine-specs/pc05.yaml");
    excavator_spec::load(&path, "pc05.yaml").unwrap_or_else(|d| panic!("{d}")).spec
}

/// The default digging run (12 s), with the generated PC05 controller.
#[divan::bench(sample_count = 20)]
fn default_dig_run(b: Bencher) {
    let spec = spec();
    b.bench_local(|| scenario::simulate(&pc05::Pc05, &spec, &Scenario::default(), |_| {}).map(|r| r.samples.len()));
}

/// Two axis samples of the plant (two integration steps of 1 ms and one evaluation of the
/// rigid-body terms, which are held for 2 ms: one period of the refresh, so that every
/// measured call does the same work), the terms from the reference model (as with a
/// perturbed plant).
#[divan::bench]
fn plant_two_samples(b: Bencher) {
    let spec = spec();
    let model = ReferenceModel::new(&spec);
    let p = scenario::prepare(&model, &spec, &Scenario::default()).unwrap_or_else(|e| panic!("{e}"));
    let mut plant: Plant<ReferenceModel> = p.plant;
    b.bench_local(|| {
        plant.advance(black_box(&[0.3, -0.2, 0.1]), 1e-3)?;
        plant.advance(black_box(&[0.3, -0.2, 0.1]), 1e-3)
    });
}

/// The same with the rigid-body terms from the generated PC05 (the unperturbed plant).
#[divan::bench]
fn plant_two_samples_generated(b: Bencher) {
    let spec = spec();
    let p =
        scenario::prepare_with(&pc05::Pc05, pc05::Pc05, &spec, &Scenario::default()).unwrap_or_else(|e| panic!("{e}"));
    let mut plant: Plant<pc05::Pc05> = p.plant;
    b.bench_local(|| {
        plant.advance(black_box(&[0.3, -0.2, 0.1]), 1e-3)?;
        plant.advance(black_box(&[0.3, -0.2, 0.1]), 1e-3)
    });
}

#[divan::bench]
fn sensors_one_sample(b: Bencher) {
    let spec = spec();
    let model = ReferenceModel::new(&spec);
    let p = scenario::prepare(&model, &spec, &Scenario::default()).unwrap_or_else(|e| panic!("{e}"));
    let sensors = Scenario::default().sensors;
    let mut rng = Rng::new(1);
    b.bench_local(|| sensors.read(black_box(&p.plant), &mut rng));
}

/// One axis sample of the generated impedance controller, averaged over an outer period,
/// each measured call from a clone of one state warmed up for 100 samples (the cylinder
/// controllers' path depends on the state; a state that drifts from call to call would
/// make the median depend on how many calls divan chose).
#[divan::bench]
fn controller_one_sample(b: Bencher) {
    let spec = spec();
    let p = scenario::prepare(&pc05::Pc05, &spec, &Scenario::default()).unwrap_or_else(|e| panic!("{e}"));
    let sensors = Scenario::default().sensors.read(&p.plant, &mut Rng::new(1));
    let reference = p.task.reference(3.0).0;
    let mut warmed = p.controller;
    for _ in 0..100 {
        warmed.step(&pc05::Pc05, &reference, &sensors);
    }
    // Into one output reused from call to call, as the run loop does.
    let mut out = excavator_control::Output::default();
    b.counter(divan::counter::ItemsCount::new(10usize)).with_inputs(|| warmed.clone()).bench_local_refs(|c| {
        let mut u = 0.0;
        for _ in 0..10 {
            c.step_into(&pc05::Pc05, black_box(&reference), black_box(&sensors), &mut out);
            u += out.valve_voltages[0];
        }
        u
    });
}
