//! One full control step: the outer law, three observers and three cylinder controllers,
//! with the reference model as the machine. Run: `cargo bench -p excavator-control`.

use excavator_control::{Cascade, Machine, Sensors, TipReference};
use excavator_model::ReferenceModel;
use nalgebra::Vector3;

fn main() {
    divan::main();
}

fn pc05() -> (ReferenceModel, excavator_control::ControllerGains) {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../machine-specs/pc05.yaml");
    let spec = match excavator_spec::load(&root, "pc05.yaml") {
        Ok(l) => l.spec,
        Err(d) => panic!("{d}"),
    };
    (ReferenceModel::new(&spec), excavator_model::controller_gains(&spec))
}

fn inputs(m: &ReferenceModel) -> (TipReference, Sensors) {
    let q = Vector3::new(0.4, -1.3, -0.9);
    let sensors = Sensors {
        joint_angles: [q[0], q[1], q[2]],
        ram_forces: [15e3, -2e3, 1e3],
        head_pressures: [6e6, 3e6, 4e6],
        rod_pressures: [4e6, 4e6, 2e6],
    };
    (TipReference::hold(m.tip_pose(&q) + Vector3::new(0.01, -0.01, 0.0)), sensors)
}

#[divan::bench]
fn impedance_step_reference_model(b: divan::Bencher) {
    let (m, gains) = pc05();
    let (r, s) = inputs(&m);
    let mut c = Cascade::impedance(&m, &gains).unwrap_or_else(|| panic!("gains"));
    b.bench_local(|| c.step(divan::black_box(&m), divan::black_box(&r), divan::black_box(&s)));
}

#[divan::bench]
fn position_step_reference_model(b: divan::Bencher) {
    let (m, gains) = pc05();
    let (r, s) = inputs(&m);
    let mut c = Cascade::position(&m, &gains);
    b.bench_local(|| c.step(divan::black_box(&m), divan::black_box(&r), divan::black_box(&s)));
}

#[divan::bench]
fn hybrid_step_reference_model(b: divan::Bencher) {
    let (m, gains) = pc05();
    let (r, s) = inputs(&m);
    let mut c = Cascade::hybrid(&m, &gains);
    b.bench_local(|| c.step(divan::black_box(&m), divan::black_box(&r), divan::black_box(&s)));
}
