//! The tests every generated machine crate runs besides the ones the macro writes into it:
//! its checked-in expansion is current, and nothing it exports allocates. One copy here,
//! called from each crate's `tests/` (and written there by `excavator new`).

use std::path::Path;

/// Checks that `<manifest_dir>/expanded.rs` is the macro's expansion of the spec at `spec`
/// (the literal the crate's `src/lib.rs` gives `excavator::machine!`), or rewrites it with
/// `UPDATE_SNAPSHOTS=1`.
pub fn check_expansion(manifest_dir: &Path, spec: &str) -> Result<(), String> {
    let lib_path = manifest_dir.join("src/lib.rs");
    let lib = std::fs::read_to_string(&lib_path).map_err(|e| format!("{}: {e}", lib_path.display()))?;
    if !lib.contains(&format!("excavator::machine!({spec:?});")) {
        return Err(format!("{}: no longer expands {spec}", lib_path.display()));
    }
    let (loaded, _) =
        excavator_model::checks::load_and_check(&manifest_dir.join(spec), spec).map_err(|d| d.to_string())?;
    let code = excavator_emit::emit(&loaded, spec).map_err(|d| d.to_string())?;
    let text = excavator_emit::pretty(&code, spec).map_err(|e| e.to_string())?;
    crate::check_snapshot(&manifest_dir.join("expanded.rs"), &text)
}

/// The allocation tests of a generated machine crate `$krate` with machine type `$machine`:
/// a counting global allocator around calls of every generated function (good input and
/// error paths), every CAN identifier below 0x800 with all-zero and all-one data of every
/// length through the codec, and 100 axis samples of each controller. Nothing depends on
/// the machine: the pose is the middle of its joint ranges. Use it in a test file of its
/// own (it installs the global allocator): `excavator_tests::generated_allocation_tests!(pc05, Pc05);`
#[macro_export]
macro_rules! generated_allocation_tests {
    ($krate:ident, $machine:ident) => {
        #[global_allocator]
        static GLOBAL: $crate::allocations::Counting = $crate::allocations::Counting;

        mod generated_allocations {
            use ::excavator::{Machine, Vector3};
            use $crate::allocations::allocations;

            use $krate::can;
            use $krate::$machine as Generated;
            use $krate::{Controller, HybridController, PositionController};

            #[test]
            fn the_counter_sees_a_heap_allocation() {
                let (n, v) = allocations(|| vec![1.0f64; 16]);
                assert!(n >= 1 && v.len() == 16, "the counting allocator counted {n}");
            }

            #[test]
            fn the_machine_functions_do_not_allocate() {
                let m = Generated;
                let p = m.parameters();
                let mid = |i: usize| 0.5 * (p.joint_lower[i] + p.joint_upper[i]);
                let (q, qd, qdd) =
                    (Vector3::new(mid(0), mid(1), mid(2)), Vector3::new(0.1, -0.2, 0.3), Vector3::new(1.0, 0.5, -0.5));
                let far = Vector3::new(1e3, 0.0, 0.0);
                let (n, acc) = allocations(|| {
                    let mut acc = 0.0;
                    for _ in 0..100 {
                        let mut t = ::excavator::Terms::default();
                        m.all_terms(&q, &qd, &mut t);
                        acc += t.inertia[(0, 0)] + t.coriolis[0] + t.gravity[0] + t.jacobian[(0, 0)] + t.tip[0];
                        acc += m.tip_pose(&q)[0] + m.jacobian(&q)[(1, 1)] + m.jacobian_derivative(&q, &qd)[(0, 1)];
                        acc += m.jacobian_derivative_times_velocity(&q, &qd)[1] + m.inertia_matrix(&q)[(1, 2)];
                        acc += m.coriolis_matrix(&q, &qd)[(0, 1)] + m.coriolis_vector(&q, &qd)[2];
                        acc += m.gravity_vector(&q)[1] + m.inverse_dynamics(&q, &qd, &qdd)[0];
                        acc += m.actuation_matrix(&q)[(2, 2)];
                        acc += t.moment_arms[0] + t.jacobian_derivative[(1, 0)] + t.coriolis_matrix[(0, 2)];
                        let mut a = ::excavator::Terms::default();
                        m.axis_terms(&q, &mut a);
                        m.cylinder_terms(&q, &mut a);
                        acc += a.cylinder_positions[0] + a.moment_arms[1] + a.inertia[(1, 1)];
                        acc += m.forward_dynamics(&q, &qd, &qdd).map_or(0.0, |a| a[0]);
                        acc += m.cartesian_dynamics(&q, &qd).map_or(0.0, |c| c.inertia[(0, 0)]);
                        acc += m.inverse_kinematics(&t.tip).map_or(0.0, |x| x[0]);
                        acc += m.inverse_kinematics(&far).map_or(1.0, |x| x[0]);
                        let y = m.cylinder_positions(&q);
                        acc += m.joint_angles(&y).map_or(0.0, |x| x[0]) + m.moment_arms(&q)[0];
                        acc += m.joint_angles(&(y * 10.0)).map_or(1.0, |x| x[0]);
                        acc += m.load_torques(&q, &Vector3::new(100.0, 10.0, 0.0))[0];
                        acc += Generated::force_model(2, 0.1, 5e6, 2e6, 1.0).b1;
                        acc += Generated::pressure_rates(1, 0.2, 0.1, 5e6, 2e6, -1.0).0;
                        acc += Generated::ram_force(0, 5e6, 2e6);
                    }
                    acc
                });
                assert_eq!(n, 0, "the generated machine functions allocated {n} times");
                assert!(acc.is_finite());
            }

            #[test]
            fn the_can_codec_does_not_allocate() {
                // Unknown identifiers, wrong lengths, out-of-range signals, and the frames
                // that decode, which are encoded again and must decode to the same message.
                let (n, (decoded, round_trips)) = allocations(|| {
                    let (mut decoded, mut round_trips) = (0usize, 0usize);
                    for (id, extended) in (0..0x800u32).flat_map(|id| [(id, false), (id, true)]) {
                        for len in 0..=8 {
                            for byte in [0x00u8, 0xff] {
                                let data = [byte; 8];
                                let Ok(message) = can::decode(id, extended, &data[..len]) else { continue };
                                decoded += 1;
                                if let Ok((back_id, back_extended, frame, length)) = message.encode() {
                                    let again = can::decode(back_id, back_extended, &frame[..length]);
                                    round_trips += usize::from(
                                        (back_id, back_extended) == (id, extended) && again.ok() == Some(message),
                                    );
                                }
                            }
                        }
                    }
                    (decoded, round_trips)
                });
                assert_eq!(n, 0, "the generated CAN codec allocated {n} times");
                assert!(decoded > 0, "no frame of any identifier decoded");
                assert_eq!(
                    round_trips,
                    decoded,
                    "{} decoded frames did not survive encode and decode",
                    decoded - round_trips
                );
            }

            #[test]
            fn the_generated_controllers_do_not_allocate() {
                let m = Generated;
                let p = m.parameters();
                let q = Vector3::from_fn(|i, _| 0.5 * (p.joint_lower[i] + p.joint_upper[i]));
                let reference = ::excavator::TipReference::hold(m.tip_pose(&q) + Vector3::new(0.01, -0.01, 0.0));
                let supply = p.hydraulics.supply_pressure;
                let (p1, p2) = (0.4 * supply, 0.25 * supply);
                let sensors = ::excavator::Sensors {
                    joint_angles: [q[0], q[1], q[2]],
                    ram_forces: p.cylinders.map(|c| c.head_area * p1 - c.annulus_area * p2),
                    head_pressures: [p1; 3],
                    rod_pressures: [p2; 3],
                };
                let (n, volts) = allocations(|| {
                    let mut controllers = (Controller::new(), PositionController::new(), HybridController::new());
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
        }
    };
}
