//! A control step allocates nothing: a counting global allocator, per thread.

mod plants;

use excavator_control::{Cascade, Machine, Sensors, TipReference};
use excavator_tests::allocations::{Counting, allocations};
use nalgebra::Vector3;

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn the_counter_sees_a_heap_allocation() {
    let (n, v) = allocations(|| vec![0u8; 32]);
    assert!(n >= 1 && v.len() == 32);
}

#[test]
fn a_control_step_does_not_allocate() {
    let (m, _, gains) = plants::pc05();
    let q = Vector3::new(0.4, -1.3, -0.9);
    let sensors = Sensors {
        joint_angles: [q[0], q[1], q[2]],
        ram_forces: [15e3, -2e3, 1e3],
        head_pressures: [6e6, 3e6, 4e6],
        rod_pressures: [4e6, 4e6, 2e6],
    };
    let reference = TipReference::hold(m.tip_pose(&q) + Vector3::new(0.01, -0.01, 0.0));
    let mut impedance = Cascade::impedance(&m, &gains).unwrap_or_else(|| panic!("gains"));
    let mut position = Cascade::position(&m, &gains);
    let mut hybrid = Cascade::hybrid(&m, &gains);
    let (n, sum) = allocations(|| {
        let mut sum = 0.0;
        for _ in 0..100 {
            sum += impedance.step(&m, &reference, &sensors).valve_voltages[0];
            sum += position.step(&m, &reference, &sensors).valve_voltages[1];
            sum += hybrid.step(&m, &reference, &sensors).valve_voltages[2];
        }
        sum
    });
    assert!(sum.is_finite());
    assert_eq!(n, 0, "300 control steps allocated {n} times");
}
