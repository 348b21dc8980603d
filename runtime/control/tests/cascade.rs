//! The cascade (outer law + observers + cylinder controllers) for the three-cylinder PC05:
//! it never emits a non-finite or out-of-range valve command, whatever finite values come
//! in, and it holds a machine at rest at rest.

mod plants;

use excavator_control::hydraulics::ram_force;
use excavator_control::{Cascade, Machine, OuterLaw, Sensors, TipReference};
use excavator_model::ReferenceModel;
use nalgebra::Vector3;
use plants::pc05;
use proptest::prelude::*;

/// Sensor readings of the machine standing still at `q`, its cylinders holding it against
/// gravity with the rod sides at a quarter of the supply pressure.
fn static_sensors(m: &ReferenceModel, q: &Vector3<f64>) -> Sensors {
    let p = m.parameters();
    let g = m.gravity_vector(q);
    let arms = m.moment_arms(q);
    let mut s = Sensors {
        joint_angles: [q[0], q[1], q[2]],
        ram_forces: [0.0; 3],
        head_pressures: [0.0; 3],
        rod_pressures: [0.0; 3],
    };
    for i in 0..3 {
        let c = &p.cylinders[i];
        let force = g[i] / arms[i];
        s.rod_pressures[i] = 0.25 * p.hydraulics.supply_pressure;
        s.head_pressures[i] = (force + c.annulus_area * s.rod_pressures[i]) / c.head_area;
        s.ram_forces[i] = ram_force(c, s.head_pressures[i], s.rod_pressures[i]);
    }
    s
}

fn check_output(o: &excavator_control::Output, m: &ReferenceModel) -> Result<(), TestCaseError> {
    for (i, u) in o.valve_voltages.iter().enumerate() {
        let c = &m.parameters().cylinders[i];
        prop_assert!(u.is_finite(), "valve {i}: {u}");
        prop_assert!(*u >= c.voltage_min && *u <= c.voltage_max, "valve {i}: {u} V");
    }
    Ok(())
}

fn holds_still<L: OuterLaw>(mut cascade: Cascade<L>, m: &ReferenceModel, name: &str) {
    let q = Vector3::new(0.4, -1.3, -0.9);
    let sensors = static_sensors(m, &q);
    let reference = TipReference::hold(m.tip_pose(&q));
    let mut largest = 0.0f64;
    for _ in 0..200 {
        let o = cascade.step(m, &reference, &sensors);
        assert!(
            !o.diagnostics.flags.invalid_sensor && !o.diagnostics.flags.reference_unreachable,
            "{name}: {:?}",
            o.diagnostics.flags
        );
        largest = largest.max(o.valve_voltages.iter().fold(0.0f64, |a, u| a.max(u.abs())));
    }
    // A machine already where it should be, with forces that hold it, needs only the
    // leakage-compensating trickle.
    assert!(largest < 0.05, "{name}: a machine at rest on its reference got {largest} V");
}

#[test]
fn every_law_holds_a_machine_at_rest_at_rest() {
    let (m, _, gains) = pc05();
    holds_still(Cascade::impedance(&m, &gains).unwrap_or_else(|| panic!("gains")), &m, "impedance");
    holds_still(Cascade::position(&m, &gains), &m, "position");
    holds_still(Cascade::hybrid(&m, &gains), &m, "hybrid");
}

#[test]
fn a_non_finite_sensor_commands_the_safe_state() {
    let (m, _, gains) = pc05();
    let mut c = Cascade::impedance(&m, &gains).unwrap_or_else(|| panic!("gains"));
    let q = Vector3::new(0.4, -1.3, -0.9);
    let mut s = static_sensors(&m, &q);
    s.head_pressures[1] = f64::NAN;
    let o = c.step(&m, &TipReference::hold(m.tip_pose(&q)), &s);
    assert!(o.diagnostics.flags.invalid_sensor);
    assert_eq!(o.valve_voltages, [0.0; 3]);
}

#[test]
fn an_unreachable_reference_is_flagged_and_held() {
    let (m, _, gains) = pc05();
    let mut c = Cascade::position(&m, &gains);
    let q = Vector3::new(0.4, -1.3, -0.9);
    let s = static_sensors(&m, &q);
    let o = c.step(&m, &TipReference::hold(Vector3::new(9.0, 9.0, 0.0)), &s);
    assert!(o.diagnostics.flags.reference_unreachable);
    assert!(o.valve_voltages.iter().all(|u| u.is_finite()));
}

fn finite(range: f64) -> impl Strategy<Value = f64> {
    prop_oneof![-range..range, Just(0.0), Just(range), Just(-range), -1e-9..1e-9f64]
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 1000, failure_persistence: None, ..ProptestConfig::default() })]

    /// Any finite readings and references, however wild, give finite commands inside the
    /// valve range, sample after sample (the cascade's state carries over).
    #[test]
    fn valve_commands_are_always_finite_and_in_range(
        samples in prop::collection::vec((
            [finite(10.0), finite(10.0), finite(10.0)],
            [finite(1e7), finite(1e7), finite(1e7)],
            [finite(1e9), finite(1e9), finite(1e9)],
            [finite(1e9), finite(1e9), finite(1e9)],
            [finite(20.0), finite(20.0), finite(20.0)],
            [finite(1e6), finite(1e6), finite(1e6)],
        ), 1..6),
        law in 0..3usize,
    ) {
        let (m, _, gains) = pc05();
        let mut impedance = Cascade::impedance(&m, &gains).unwrap_or_else(|| panic!("gains"));
        let mut position = Cascade::position(&m, &gains);
        let mut hybrid = Cascade::hybrid(&m, &gains);
        for (q, f, p1, p2, x, fr) in samples {
            let sensors = Sensors { joint_angles: q, ram_forces: f, head_pressures: p1, rod_pressures: p2 };
            let reference = TipReference {
                pose: Vector3::from(x),
                velocity: Vector3::new(x[1], x[2], x[0]),
                acceleration: Vector3::new(x[2], x[0], x[1]),
                force: Vector3::from(fr),
            };
            let o = match law {
                0 => impedance.step(&m, &reference, &sensors),
                1 => position.step(&m, &reference, &sensors),
                _ => hybrid.step(&m, &reference, &sensors),
            };
            check_output(&o, &m)?;
        }
    }
}

/// The measurement that reuses the last pose's y, dy/dθ and D(θ)'s diagonal while the
/// encoders read the same angles is, sample for sample, the one computed afresh: over a
/// sequence that repeats angles, changes one by a single ulp and by a nanoradian, changes
/// the forces alone, and goes back to an earlier pose.
#[test]
fn the_reused_pose_measurement_is_the_fresh_one() {
    use excavator_control::axis::AxisControllers;
    let (m, _, gains) = pc05();
    let mut axes = AxisControllers::new(&m, &gains);
    let q = Vector3::new(0.4, -1.3, -0.9);
    let base = static_sensors(&m, &q);
    let mut ulp = base;
    ulp.joint_angles[1] = f64::from_bits(base.joint_angles[1].to_bits() + 1);
    let mut nudged = base;
    nudged.joint_angles[1] += 1e-9;
    let mut loaded = base;
    loaded.ram_forces = [1e4, -2e3, 5e2];
    let other = static_sensors(&m, &Vector3::new(0.2, -1.0, -1.4));
    for (k, s) in [base, base, ulp, nudged, nudged, loaded, other, base, other, other].iter().enumerate() {
        let reused = axes.observe(&m, s);
        assert_eq!(reused, AxisControllers::measure(&m, s), "sample {k}");
    }
    // The nudge moves y: a reuse keyed on anything coarser than the angles would fail above.
    assert_ne!(AxisControllers::measure(&m, &nudged).positions, AxisControllers::measure(&m, &base).positions);
    axes.reset();
    assert_eq!(axes.observe(&m, &loaded), AxisControllers::measure(&m, &loaded));
}

/// An output with every number NaN and every flag set: what a field `step_into` forgot to
/// write would keep.
fn stale_output() -> excavator_control::Output {
    use excavator_control::cylinder_control::{CylinderCommand, CylinderReference, CylinderState};
    let x = f64::NAN;
    let v = Vector3::repeat(x);
    let all = [true; 3];
    excavator_control::Output {
        valve_voltages: [x; 3],
        diagnostics: excavator_control::cascade::Diagnostics {
            tip: v,
            tip_force: v,
            payload: x,
            joint_velocities: v,
            joint_command: excavator_control::JointCommand { torque: v, position: v, velocity: v, acceleration: v },
            axes: excavator_control::axis::AxisOutput {
                voltages: [x; 3],
                references: [CylinderReference { position: x, velocity: x, acceleration: x, force: x, force_rate: x };
                    3],
                states: [CylinderState {
                    position: x,
                    force: x,
                    head_pressure: x,
                    rod_pressure: x,
                    velocity: x,
                    load_force: x,
                }; 3],
                commands: [CylinderCommand {
                    voltage: x,
                    surface: x,
                    equivalent: x,
                    switching: x,
                    fuzzy: x,
                    saturated: true,
                    degenerate: true,
                }; 3],
            },
            flags: excavator_control::Flags {
                singular_pose: true,
                reference_unreachable: true,
                invalid_sensor: true,
                force_saturated: all,
                valve_saturated: all,
                small_moment_arm: all,
                in_contact: true,
            },
        },
    }
}

/// `step_into` with one output reused from sample to sample is `step`, field for field:
/// from an output whose every field is stale, through the first samples, a moving
/// reference, and a non-finite reading (the safe state) and back.
#[test]
fn step_into_a_reused_output_writes_every_field() {
    let (m, _, gains) = pc05();
    let mut by_value = Cascade::impedance(&m, &gains).unwrap_or_else(|| panic!("gains"));
    let mut in_place = by_value;
    let q = Vector3::new(0.4, -1.3, -0.9);
    let mut out = stale_output();
    for k in 0..60 {
        let mut sensors = static_sensors(&m, &q);
        sensors.joint_angles[1] += 1e-3 * k as f64;
        if k == 30 {
            sensors.rod_pressures[2] = f64::INFINITY;
        }
        let mut reference = TipReference::hold(m.tip_pose(&q) + Vector3::new(0.002 * k as f64, 0.0, 0.0));
        reference.velocity = Vector3::new(0.2, 0.0, 0.0);
        let expected = by_value.step(&m, &reference, &sensors);
        in_place.step_into(&m, &reference, &sensors, &mut out);
        assert_eq!(out, expected, "sample {k}");
        if k == 30 {
            assert!(out.diagnostics.flags.invalid_sensor);
        }
        // From the first sample on, the outer law has decided and the axes have set-points.
        assert!(out.diagnostics.tip.iter().all(|x| x.is_finite()), "sample {k}");
    }
}
