//! Every generated function allocates nothing: a counting global allocator (per thread,
//! because the test harness runs tests on several threads) around calls of each one, on
//! good input and on the error paths.

use excavator::{Machine, Vector3};
use excavator_tests::allocations::{Counting, allocations};
use pc05::Pc05;
use pc05::can::{self, ArmStatus, AxisCommand, BoomSetpoint, BoomStatus, BucketStatus, EmergencyStop, RodPressures};

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn the_counter_sees_a_heap_allocation() {
    let (n, v) = allocations(|| vec![1.0f64; 16]);
    assert!(n >= 1 && v.len() == 16, "the counting allocator counted {n}");
}

#[test]
fn the_machine_functions_do_not_allocate() {
    let m = Pc05;
    let (q, qd, qdd) = (Vector3::new(0.5, -1.5, -1.0), Vector3::new(0.1, -0.2, 0.3), Vector3::new(1.0, 0.5, -0.5));
    let far = Vector3::new(50.0, 0.0, 0.0);
    let (n, acc) = allocations(|| {
        let mut acc = 0.0;
        for _ in 0..100 {
            let t = m.dynamics_terms(&q, &qd);
            acc += t.inertia[(0, 0)] + t.coriolis[0] + t.gravity[0] + t.jacobian[(0, 0)] + t.tip[0];
            acc += m.tip_pose(&q)[0] + m.jacobian(&q)[(1, 1)] + m.jacobian_derivative(&q, &qd)[(0, 1)];
            acc += m.jacobian_derivative_times_velocity(&q, &qd)[1] + m.inertia_matrix(&q)[(1, 2)];
            acc += m.coriolis_matrix(&q, &qd)[(0, 1)] + m.coriolis_vector(&q, &qd)[2] + m.gravity_vector(&q)[1];
            acc += m.inverse_dynamics(&q, &qd, &qdd)[0] + m.actuation_matrix(&q)[(2, 2)];
            acc += m.forward_dynamics(&q, &qd, &qdd).map_or(0.0, |a| a[0]);
            acc += m.cartesian_dynamics(&q, &qd).map_or(0.0, |c| c.inertia[(0, 0)]);
            acc += m.inverse_kinematics(&t.tip).map_or(0.0, |x| x[0]);
            acc += m.inverse_kinematics(&far).map_or(1.0, |x| x[0]);
            let y = m.cylinder_positions(&q);
            acc += m.joint_angles(&y).map_or(0.0, |x| x[0]) + m.moment_arms(&q)[0];
            acc += m.joint_angles(&(y * 10.0)).map_or(1.0, |x| x[0]);
            acc += m.load_torques(&q, &Vector3::new(100.0, 10.0, 0.0))[0];
            acc +=
                Pc05::bucket_force_model(0.1, 5e6, 2e6, 1.0).b1 + Pc05::arm_pressure_rates(0.2, 0.1, 5e6, 2e6, -1.0).0;
            acc += Pc05::boom_ram_force(5e6, 2e6);
        }
        acc
    });
    assert_eq!(n, 0, "the generated machine functions allocated {n} times");
    assert!(acc.is_finite());
}

#[test]
fn the_can_codec_does_not_allocate() {
    let (n, ok) = allocations(|| {
        let mut ok = 0;
        for _ in 0..100 {
            let commands = BoomSetpoint {
                boom_position_setpoint: 0.15,
                boom_velocity_setpoint: -0.2,
                boom_acceleration_setpoint: 0.5,
                boom_force_setpoint: 12_000.0,
            };
            let data = commands.encode();
            ok += usize::from(data.is_ok());
            // The round trip is exact up to the scaling's quantum.
            ok += usize::from(data.and_then(|d| BoomSetpoint::decode(&d)).is_ok_and(|back| {
                (back.boom_position_setpoint - commands.boom_position_setpoint).abs() <= 1e-5
                    && (back.boom_velocity_setpoint - commands.boom_velocity_setpoint).abs() <= 1e-4
                    && (back.boom_acceleration_setpoint - commands.boom_acceleration_setpoint).abs() <= 1e-3
                    && (back.boom_force_setpoint - commands.boom_force_setpoint).abs() <= 2.0
            }));
            ok += usize::from(BoomSetpoint { boom_force_setpoint: f64::NAN, ..commands }.encode().is_err());
            ok += usize::from(BoomStatus::decode(&[0; 3]).is_err());
            ok += usize::from(ArmStatus::decode(&[0; 8]).is_ok() && BucketStatus::decode(&[0; 8]).is_ok());
            ok += usize::from(RodPressures::decode(&[0; 8]).is_ok() && EmergencyStop::decode(&[1]).is_ok());
            ok += usize::from(AxisCommand { enable: 1.0 }.encode().is_ok());
            ok += usize::from(can::decode(0x7ff, false, &[]).is_err());
            ok += usize::from(can::Message::EmergencyStop(EmergencyStop { stop: 1.0 }).encode().is_ok());
        }
        ok
    });
    assert_eq!(n, 0, "the generated CAN codec allocated {n} times");
    assert_eq!(ok, 900);
}

#[test]
fn the_generated_controllers_do_not_allocate() {
    let m = Pc05;
    let q = Vector3::new(0.4, -1.3, -0.9);
    let reference = excavator::TipReference::hold(m.tip_pose(&q) + Vector3::new(0.01, -0.01, 0.0));
    let sensors = excavator::Sensors {
        joint_angles: [q[0], q[1], q[2]],
        ram_forces: [15e3, -2e3, 1e3],
        head_pressures: [6e6, 3e6, 4e6],
        rod_pressures: [4e6, 4e6, 2e6],
    };
    let (n, volts) = allocations(|| {
        let mut controllers = (pc05::Controller::new(), pc05::PositionController::new(), pc05::HybridController::new());
        let mut volts = 0.0;
        // Ten outer-law samples at the axis rate.
        for _ in 0..100 {
            volts += controllers.0.step(&reference, &sensors).valve_voltages[0];
            volts += controllers.1.step(&reference, &sensors).valve_voltages[1];
            volts += controllers.2.step(&reference, &sensors).valve_voltages[2];
        }
        volts
    });
    assert_eq!(n, 0, "the generated controllers allocated {n} times");
    assert!(volts.is_finite());
}
