//! One control step of the paper's controller with the generated PC05 against the same
//! laws on the reference model (divan): `cargo bench -p pc05 --bench control`.
//!
//! "One full control step" (the controllers issue): the outer law (impedance, eqs. 12–23,
//! with the momentum observer and the set-points of eq. 10) plus three observers (eqs.
//! 29–31) and three cylinder controllers (eqs. 32–41): `outer_law` + `axis_controllers`.
//! `outer_period` is what runs in one 10 ms sample of the paper's PC: one outer-law step
//! and ten axis steps at 1 ms.

use divan::{Bencher, black_box};
use excavator::arm_controller::ArmMeasurement;
use excavator::axis::AxisOutput;
use excavator::{Cascade, ControllerGains, ImpedanceCascade, Machine, Sensors, TipReference, Vector3};
use excavator_model::ReferenceModel;

fn main() {
    divan::main();
}

fn spec() -> excavator_spec::ir::MachineSpec {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../machine-specs/pc05.yaml");
    excavator_spec::load(&path, "pc05.yaml").unwrap_or_else(|d| panic!("{d}")).spec
}

fn setup() -> (ReferenceModel, ControllerGains) {
    let spec = spec();
    (ReferenceModel::new(&spec), excavator_model::controller_gains(&spec))
}

fn inputs<M: Machine>(m: &M) -> (TipReference, Sensors) {
    let q = Vector3::new(0.4, -1.3, -0.9);
    let sensors = Sensors {
        joint_angles: [q[0], q[1], q[2]],
        ram_forces: [15e3, -2e3, 1e3],
        head_pressures: [6e6, 3e6, 4e6],
        rod_pressures: [4e6, 4e6, 2e6],
    };
    (TipReference::hold(m.tip_pose(&q) + Vector3::new(0.01, -0.01, 0.0)), sensors)
}

/// A cascade warmed up on `inputs` for 100 axis samples (observers converged, set-points
/// set). Every measured call starts from a clone of this state, so that each runs the same
/// path: from a state that drifts with the iteration count, the cylinder controllers try one
/// flow direction or both, and the time with them.
fn warm<M: Machine>(m: &M, gains: &ControllerGains) -> (ImpedanceCascade, TipReference, Sensors) {
    let (r, s) = inputs(m);
    let mut c = Cascade::impedance(m, gains).unwrap_or_else(|| panic!("M_t"));
    for _ in 0..100 {
        c.step(m, &r, &s);
    }
    (c, r, s)
}

fn outer_law<M: Machine>(b: Bencher, m: &M, gains: &ControllerGains) {
    let (c, r, s) = warm(m, gains);
    let measured =
        ArmMeasurement { joint_angles: s.joint_angles, ram_forces: s.ram_forces, piston_velocities: [0.01; 3] };
    b.with_inputs(|| c).bench_local_refs(|c| c.arm.step(black_box(m), black_box(&r), black_box(&measured)));
}

fn axis_controllers<M: Machine>(b: Bencher, m: &M, gains: &ControllerGains) {
    let (c, _, mut s) = warm(m, gains);
    // A pose the warm state has not measured, so that the pose is measured afresh (with the
    // warm one the axis controllers reuse their last measurement of it).
    s.joint_angles[0] += 1e-9;
    b.with_inputs(|| c).bench_local_refs(|c| {
        c.axes.observe(black_box(m), black_box(&s));
        let mut out = AxisOutput::default();
        c.axes.control(&s, &mut out);
        out
    });
}

fn outer_period<M: Machine>(b: Bencher, m: &M, gains: &ControllerGains) {
    let (c, r, s) = warm(m, gains);
    let n = c.outer_period();
    b.with_inputs(|| c).bench_local_refs(|c| {
        let mut u = 0.0;
        for _ in 0..n {
            u += c.step(black_box(m), black_box(&r), black_box(&s)).valve_voltages[0];
        }
        u
    });
}

#[divan::bench]
fn outer_law_generated(b: Bencher) {
    outer_law(b, &pc05::Pc05, &pc05::GAINS);
}

#[divan::bench]
fn outer_law_reference_model(b: Bencher) {
    let (m, g) = setup();
    outer_law(b, &m, &g);
}

#[divan::bench]
fn axis_controllers_generated(b: Bencher) {
    axis_controllers(b, &pc05::Pc05, &pc05::GAINS);
}

#[divan::bench]
fn axis_controllers_reference_model(b: Bencher) {
    let (m, g) = setup();
    axis_controllers(b, &m, &g);
}

#[divan::bench]
fn outer_period_generated(b: Bencher) {
    outer_period(b, &pc05::Pc05, &pc05::GAINS);
}

#[divan::bench]
fn outer_period_reference_model(b: Bencher) {
    let (m, g) = setup();
    outer_period(b, &m, &g);
}

/// The `pc05::Controller` type as a user calls it, per axis sample (averaged over the ten
/// samples of one outer period, from the same warmed state each time).
#[divan::bench]
fn pc05_controller_step(b: Bencher) {
    let (r, s) = inputs(&pc05::Pc05);
    let mut c = pc05::Controller::new();
    for _ in 0..100 {
        c.step(&r, &s);
    }
    b.counter(divan::counter::ItemsCount::new(10usize)).with_inputs(|| c.clone()).bench_local_refs(|c| {
        let mut u = 0.0;
        for _ in 0..10 {
            u += c.step(black_box(&r), black_box(&s)).valve_voltages[0];
        }
        u
    });
}
