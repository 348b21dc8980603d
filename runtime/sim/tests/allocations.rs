//! The simulation loop allocates nothing per sample: a counting global allocator, per
//! thread. A whole run allocates once, however long it is: its recording, a `Vec` reserved
//! for the whole run before the loop starts.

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
fn a_run_allocates_its_recording_once_however_long_it_is() {
    let spec = spec();
    let run = |duration: f64| {
        let s = Scenario { duration: Some(duration), ..Scenario::default() };
        let mut p = scenario::prepare(&pc05::Pc05, &spec, &s).unwrap_or_else(|e| panic!("{e}"));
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
        let samples = (duration / p.gains.axis_sample_time).round() as usize;
        assert_eq!(rec.samples.len(), samples);
        n
    };
    for duration in [1.0, 12.0, 60.0] {
        assert_eq!(run(duration), 1, "{duration} s");
    }
}
