//! The reference model's evaluation functions allocate nothing (a counting global
//! allocator, per thread, because the test harness runs tests on several threads).

use excavator_control::Machine;
use excavator_model::ReferenceModel;
use excavator_tests::allocations::{Counting, allocations};
use nalgebra::Vector3;

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn the_counter_sees_a_heap_allocation() {
    let (n, v) = allocations(|| vec![1.0f64; 16]);
    assert!(n >= 1 && v.len() == 16, "the counting allocator counted {n}");
}

#[test]
fn model_evaluation_does_not_allocate() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../machine-specs/pc05.yaml");
    let spec = excavator_spec::load(&root, "pc05.yaml").unwrap_or_else(|d| panic!("{d}")).spec;
    let m = ReferenceModel::new(&spec);
    let (q, qd, qdd) = (Vector3::new(0.5, -1.5, -1.0), Vector3::new(0.1, -0.2, 0.3), Vector3::new(1.0, 0.5, -0.5));
    let (n, _) = allocations(|| {
        let mut acc = 0.0;
        for _ in 0..100 {
            let mut t = excavator_control::Terms::default();
            m.all_terms(&q, &qd, &mut t);
            acc += t.inertia[(0, 0)] + t.coriolis[0] + t.gravity[0] + t.jacobian[(0, 0)] + t.tip[0];
            acc += m.coriolis_matrix(&q, &qd)[(0, 1)] + m.inverse_dynamics(&q, &qd, &qdd)[0];
            acc += m.forward_dynamics(&q, &qd, &qdd).map_or(0.0, |a| a[0]);
            acc += m.cartesian_dynamics(&q, &qd).map_or(0.0, |c| c.inertia[(0, 0)]);
            acc += m.inverse_kinematics(&t.tip).map_or(0.0, |x| x[0]);
            let y = m.cylinder_positions(&q);
            acc += m.joint_angles(&y).map_or(0.0, |x| x[0]) + m.moment_arms(&q)[0];
            acc += m.load_torques(&q, &Vector3::new(100.0, 10.0, 0.0))[0];
        }
        acc
    });
    assert_eq!(n, 0, "the reference model allocated {n} times");
}
