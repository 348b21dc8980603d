//! The simulation loop allocates nothing per sample: a counting global allocator, per
//! thread. A whole run allocates its recording once, reserved for the whole run, however
//! long it is (and, for a recording past a huge page, starts the thread that faults its
//! pages in ahead, runtime/sim/src/recorder.rs).

use excavator_sim::rng::Rng;
use excavator_sim::scenario::{self, Scenario};
use excavator_spec::ir::MachineSpec;
use excavator_tests::allocations::{Counting, allocations};

#[global_allocator]
static GLOBAL: Counting = Counting;

fn spec() -> MachineSpec {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../machine-specs/pc05.yaml");
    excavator_spec::load(&path, "pc05.yaml").unwrap_or_else(|d| panic!("{d}")).spec
}

#[test]
fn the_counter_sees_a_heap_allocation() {
    let (n, v) = allocations(|| vec![0u8; 32]);
    assert!(n >= 1 && v.len() == 32);
}

#[test]
fn a_sample_of_sensors_controller_and_plant_does_not_allocate() {
    let spec = spec();
    let s = Scenario::default();
    let mut p = scenario::prepare(&pc05::Pc05, &spec, &s).unwrap_or_else(|e| panic!("{e}"));
    let mut rng = Rng::new(1);
    let dt = p.gains.axis_sample_time;
    let (n, result) = allocations(|| {
        for k in 0..3000 {
            let (reference, _) = p.task.reference(k as f64 * dt);
            let readings = s.sensors.read(&p.plant, &mut rng);
            let output = p.controller.step(&pc05::Pc05, &reference, &readings);
            p.plant.advance(&output.valve_voltages, dt)?;
        }
        Ok::<_, excavator_sim::plant::PlantError>(p.plant.state.q)
    });
    let q = result.unwrap_or_else(|e| panic!("{e}"));
    assert!(q.iter().all(|x| x.is_finite()));
    assert_eq!(n, 0, "{n} allocations in 3000 samples");
}

#[test]
fn a_run_allocates_the_same_on_the_loop_thread_however_long_it_is() {
    let spec = spec();
    let run = |duration: f64| {
        let s = Scenario { duration: Some(duration), ..Scenario::default() };
        let p = scenario::prepare(&pc05::Pc05, &spec, &s).unwrap_or_else(|e| panic!("{e}"));
        let mut p = p;
        let (n, rec) = allocations(|| {
            excavator_sim::run::run(
                &pc05::Pc05,
                &mut p.controller,
                &mut p.plant,
                &p.task,
                &s.sensors,
                &p.gains,
                duration,
                s.seed,
                |_| {},
            )
        });
        let rec = rec.unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(rec.samples.len(), (duration / p.gains.axis_sample_time).round() as usize);
        n
    };
    // Longer and longer: each recording is too large for the storage the last one left.
    let (short, long, longer) = (run(1.0), run(12.0), run(60.0));
    eprintln!("allocations on the loop thread: 1 s {short}, 12 s {long}, 60 s {longer}");
    assert_eq!(longer, long, "12 s: {long} allocations, 60 s: {longer}");
    assert!(short <= 2, "1 s: {short} allocations");
    // The recording, and the prefaulting thread's start (its handle, name and closure).
    assert!(long <= short + 8, "12 s: {long} allocations, 1 s: {short}");
}
