//! The generated `#[cfg(test)]` module: the machine's own code checked against its
//! mathematics (symmetry and definiteness of D, skew-symmetry of Ḋ − 2C, J and J̇ and the
//! moment arms against finite differences, inverse maps against forward maps) and against
//! the reference model at a few hundred poses in the joint limits, plus its hydraulics and
//! CAN codec against the spec. It needs `excavator-model` and `excavator-spec` as
//! dev-dependencies of the generated crate.

use proc_macro2::{Ident, TokenStream};
use quote::quote;

use crate::Context;
use crate::cylinders::CYLINDERS;
use crate::expr::{ident, int};
use crate::names::{field_ident, type_ident};

fn can_checks(cx: &Context) -> TokenStream {
    let blocks = cx.spec.can.messages.iter().enumerate().filter_map(|(mi, m)| {
        let ty = type_ident(&m.name)?;
        let fields: Vec<Ident> = m.signals.iter().map(|s| field_ident(&s.name)).collect();
        let ks: Vec<TokenStream> = (0..fields.len()).map(int).collect();
        let mi = int(mi);
        let n = int(usize::from(m.length));
        Some(quote! {
            {
                let m = &spec.can.messages[#mi];
                let build = |values: &[f64]| #ty { #(#fields: values[#ks]),* };
                for t in [0.0, 0.25, 0.5, 0.75, 1.0] {
                    let values: std::vec::Vec<f64> = m.signals.iter().map(|s| s.min + t * (s.max - s.min)).collect();
                    let message = build(&values);
                    let data = message.encode().unwrap_or_else(|e| panic!("{e}"));
                    assert_eq!(data.len(), usize::from(m.length));
                    let decoded = #ty::decode(&data).unwrap_or_else(|e| panic!("{e}"));
                    let back = [#(decoded.#fields),*];
                    for (k, s) in m.signals.iter().enumerate() {
                        let half_count = 0.5 * s.scale.abs() * (1.0 + 1e-9);
                        let on_the_wire = s.offset + s.scale * read_raw(&data, s, m.length) as f64;
                        assert!((on_the_wire - values[k]).abs() <= half_count, "{}: {on_the_wire} on the wire for {}", s.name, values[k]);
                        assert!((back[k] - values[k]).abs() <= half_count, "{}: decoded {} for {}", s.name, back[k], values[k]);
                    }
                    assert_eq!(can::decode(#ty::ID, #ty::EXTENDED, &data), Ok(can::Message::#ty(decoded)));
                }
                let wrong = [0u8; #n + 1];
                assert_eq!(#ty::decode(&wrong), Err(CanError::WrongLength { message: #ty::NAME, expected: #n, got: #n + 1 }));
                let middle: std::vec::Vec<f64> = m.signals.iter().map(|s| 0.5 * (s.min + s.max)).collect();
                for (k, s) in m.signals.iter().enumerate() {
                    for bad in [s.max + (s.max - s.min) + 1.0, f64::NAN] {
                        let mut values = middle.clone();
                        values[k] = bad;
                        match build(&values).encode() {
                            Err(CanError::OutOfRange { signal, .. }) => assert_eq!(signal, s.name),
                            other => panic!("{}: encoding {bad} gave {other:?}", s.name),
                        }
                    }
                    // A raw value just past the declared range, where the bits can hold one.
                    let (lo, hi) = raw_range(s);
                    let (_, max_raw) = excavator_spec::can::raw_range(s.length, s.signed);
                    if (hi as f64) < max_raw {
                        let mut data = build(&middle).encode().unwrap_or_else(|e| panic!("{e}"));
                        write_raw(&mut data, s, m.length, if s.scale > 0.0 { hi + 1 } else { lo - 1 });
                        match #ty::decode(&data) {
                            Err(CanError::OutOfRange { signal, .. }) => assert_eq!(signal, s.name),
                            other => panic!("{}: decoding past the range gave {other:?}", s.name),
                        }
                    }
                }
            }
        })
    });
    quote!(#(#blocks)*)
}

pub fn module(cx: &Context, name: &Ident, spec_path: &str) -> TokenStream {
    let cylinder_checks = (0..3).map(|i| {
        let index = int(i);
        let f = ident(&format!("{}_force_model", CYLINDERS[i]));
        let r = ident(&format!("{}_pressure_rates", CYLINDERS[i]));
        let ram = ident(&format!("{}_ram_force", CYLINDERS[i]));
        quote! {
            let c = &p.cylinders[#index];
            for (y, v, p1, p2, u) in STATES {
                let y = y * c.stroke;
                assert_eq!(#name::#f(y, p1, p2, u), hydraulics::force_model(c, &p.hydraulics, y, p1, p2, u));
                assert_eq!(#name::#r(y, v, p1, p2, u), hydraulics::pressure_rates(c, &p.hydraulics, y, v, p1, p2, u));
                assert_eq!(#name::#ram(p1, p2), hydraulics::ram_force(c, p1, p2));
            }
        }
    });
    let can = can_checks(cx);
    quote! {
        /// The generated code checked against its mathematics, the reference model and the spec.
        #[cfg(test)]
        mod generated_tests {
            extern crate std;

            use ::excavator::can::CanError;
            use ::excavator::{hydraulics, KinematicsError, Machine, Matrix3, Vector3};
            use excavator_model::ReferenceModel;
            use excavator_spec::ir::Signal;
            use excavator_spec::LoadedSpec;

            use super::can::{self, *};
            use super::#name;

            /// Poses per property.
            const SAMPLES: u64 = 300;
            /// Relative agreement with the reference model.
            const RELATIVE: f64 = 1e-10;
            /// Central-difference step, rad.
            const H: f64 = 1e-6;

            fn spec() -> LoadedSpec {
                let path = concat!(env!("CARGO_MANIFEST_DIR"), "/", #spec_path);
                excavator_spec::load(std::path::Path::new(path), #spec_path).unwrap_or_else(|d| panic!("{d}"))
            }

            fn reference() -> ReferenceModel {
                ReferenceModel::new(&spec().spec)
            }

            /// The radical inverse of i in `base` (a Halton sequence): well-spread points in [0, 1).
            fn halton(mut i: u64, base: u64) -> f64 {
                let (mut f, mut r) = (1.0, 0.0);
                while i > 0 {
                    f /= base as f64;
                    r += f * (i % base) as f64;
                    i /= base;
                }
                r
            }

            /// The i-th pose in the joint-limit box.
            fn pose(i: u64) -> Vector3<f64> {
                let p = #name::PARAMETERS;
                let t = [halton(i, 2), halton(i, 3), halton(i, 5)];
                Vector3::from_fn(|k, _| p.joint_lower[k] + t[k] * (p.joint_upper[k] - p.joint_lower[k]))
            }

            /// The i-th velocity (or acceleration) in [−1, 1]³.
            fn rate(i: u64, bases: [u64; 3]) -> Vector3<f64> {
                Vector3::from_fn(|k, _| 2.0 * halton(i, bases[k]) - 1.0)
            }

            fn samples() -> impl Iterator<Item = (Vector3<f64>, Vector3<f64>, Vector3<f64>)> {
                (1..=SAMPLES).map(|i| (pose(i), rate(i, [7, 11, 13]), rate(i, [17, 19, 23])))
            }

            /// |a − b| ≤ tolerance·(largest entry of a or b), entrywise on matrices.
            fn close<const R: usize, const C: usize>(
                a: &nalgebra::SMatrix<f64, R, C>,
                b: &nalgebra::SMatrix<f64, R, C>,
                tolerance: f64,
            ) -> bool {
                let scale = a.amax().max(b.amax()).max(1e-300);
                (a - b).amax() <= tolerance * scale
            }

            #[test]
            fn every_function_agrees_with_the_reference_model() {
                let (m, r) = (#name, reference());
                for (q, qd, qdd) in samples() {
                    let at = |what: &str| std::format!("{what} at q = {q:?}, qd = {qd:?}");
                    assert!(close(&m.tip_pose(&q), &r.tip_pose(&q), RELATIVE), "{}", at("L"));
                    assert!(close(&m.jacobian(&q), &r.jacobian(&q), RELATIVE), "{}", at("J"));
                    assert!(close(&m.jacobian_derivative(&q, &qd), &r.jacobian_derivative(&q, &qd), RELATIVE), "{}", at("J̇"));
                    assert!(
                        close(&m.jacobian_derivative_times_velocity(&q, &qd), &r.jacobian_derivative_times_velocity(&q, &qd), RELATIVE),
                        "{}",
                        at("J̇θ̇")
                    );
                    assert!(close(&m.inertia_matrix(&q), &r.inertia_matrix(&q), RELATIVE), "{}", at("D"));
                    assert!(close(&m.coriolis_matrix(&q, &qd), &r.coriolis_matrix(&q, &qd), RELATIVE), "{}", at("C"));
                    assert!(close(&m.coriolis_vector(&q, &qd), &r.coriolis_vector(&q, &qd), RELATIVE), "{}", at("Cθ̇"));
                    assert!(close(&m.gravity_vector(&q), &r.gravity_vector(&q), RELATIVE), "{}", at("G"));
                    assert!(close(&m.cylinder_positions(&q), &r.cylinder_positions(&q), RELATIVE), "{}", at("y"));
                    assert!(close(&m.moment_arms(&q), &r.moment_arms(&q), RELATIVE), "{}", at("dy/dθ"));
                    // The fused map is the two separate ones, to the bit.
                    assert_eq!(m.cylinder_kinematics(&q), (m.cylinder_positions(&q), m.moment_arms(&q)), "{}", at("y, dy/dθ"));
                    let (y, arms, d) = m.cylinder_kinematics_and_inertia(&q);
                    assert_eq!((y, arms), m.cylinder_kinematics(&q), "{}", at("y, dy/dθ with D"));
                    assert!(close(&d, &r.inertia_matrix(&q), RELATIVE), "{}", at("D with y, dy/dθ"));
                    assert!(close(&m.actuation_matrix(&q), &r.actuation_matrix(&q), RELATIVE), "{}", at("Ã"));
                    assert!(close(&m.inverse_dynamics(&q, &qd, &qdd), &r.inverse_dynamics(&q, &qd, &qdd), RELATIVE), "{}", at("τ"));
                    let (a, b) = (m.dynamics_terms(&q, &qd), r.dynamics_terms(&q, &qd));
                    assert!(close(&a.inertia, &b.inertia, RELATIVE) && close(&a.coriolis, &b.coriolis, RELATIVE), "{}", at("terms"));
                    assert!(close(&a.gravity, &b.gravity, RELATIVE) && close(&a.jacobian, &b.jacobian, RELATIVE), "{}", at("terms"));
                    assert!(close(&a.tip, &b.tip, RELATIVE), "{}", at("terms"));
                    assert_eq!((a.cylinder_positions, a.moment_arms), m.cylinder_kinematics(&q), "{}", at("terms: y, dy/dθ"));
                    assert!(close(&a.jacobian_derivative_times_velocity, &b.jacobian_derivative_times_velocity, RELATIVE), "{}", at("terms"));
                    // With J̇ and C from the same sines and cosines: the separate methods' values, to the bit.
                    let (t, jdot, c) = m.dynamics_terms_and_matrices(&q, &qd);
                    assert_eq!((t, jdot, c), (a, m.jacobian_derivative(&q, &qd), m.coriolis_matrix(&q, &qd)), "{}", at("terms, J̇, C"));
                    let (a, b) = (m.cartesian_dynamics(&q, &qd), r.cartesian_dynamics(&q, &qd));
                    let (Some(a), Some(b)) = (a, b) else { panic!("{}", at("a singular J")) };
                    assert!(close(&a.inertia, &b.inertia, RELATIVE) && close(&a.coriolis, &b.coriolis, RELATIVE), "{}", at("H, C_x"));
                    assert!(close(&a.gravity, &b.gravity, RELATIVE), "{}", at("G_x"));
                    let y = r.cylinder_positions(&q);
                    let (a, b) = (m.joint_angles(&y), r.joint_angles(&y));
                    assert!(matches!((a, b), (Ok(a), Ok(b)) if close(&a, &b, RELATIVE)), "{}: {a:?} vs {b:?}", at("f⁻¹"));
                    let x = r.tip_pose(&q);
                    let (a, b) = (m.inverse_kinematics(&x), r.inverse_kinematics(&x));
                    assert!(matches!((a, b), (Ok(a), Ok(b)) if close(&a, &b, RELATIVE)), "{}: {a:?} vs {b:?}", at("L⁻¹"));
                }
            }

            #[test]
            fn inertia_matrix_is_symmetric_positive_definite() {
                for (q, _, _) in samples() {
                    let d = #name.inertia_matrix(&q);
                    assert_eq!(d, d.transpose());
                    assert!(d.symmetric_eigenvalues().min() > 0.0, "D = {d} at {q:?}");
                }
            }

            #[test]
            fn d_dot_minus_two_c_is_skew_symmetric() {
                let m = #name;
                for (q, qd, _) in samples() {
                    let d_dot = (m.inertia_matrix(&(q + qd * H)) - m.inertia_matrix(&(q - qd * H))) / (2.0 * H);
                    let n = d_dot - m.coriolis_matrix(&q, &qd) * 2.0;
                    assert!((n + n.transpose()).amax() <= 1e-6 * d_dot.amax().max(1.0), "Ḋ − 2C = {n} at {q:?}");
                    assert!(close(&m.coriolis_vector(&q, &qd), &(m.coriolis_matrix(&q, &qd) * qd), 1e-12));
                }
            }

            #[test]
            fn jacobians_match_finite_differences() {
                let m = #name;
                for (q, qd, _) in samples() {
                    let j = m.jacobian(&q);
                    let numeric = Matrix3::from_fn(|r, c| {
                        let e = Vector3::from_fn(|i, _| if i == c { H } else { 0.0 });
                        (m.tip_pose(&(q + e))[r] - m.tip_pose(&(q - e))[r]) / (2.0 * H)
                    });
                    assert!(close(&j, &numeric, 1e-7), "J = {j} vs {numeric} at {q:?}");
                    let j_dot = (m.jacobian(&(q + qd * H)) - m.jacobian(&(q - qd * H))) / (2.0 * H);
                    assert!(close(&m.jacobian_derivative(&q, &qd), &j_dot, 1e-6), "J̇ at {q:?}");
                    let drift = m.jacobian_derivative(&q, &qd) * qd;
                    assert!(close(&m.jacobian_derivative_times_velocity(&q, &qd), &drift, 1e-12), "J̇θ̇ at {q:?}");
                }
            }

            #[test]
            fn inverse_maps_invert_the_forward_maps() {
                let m = #name;
                for (q, _, _) in samples() {
                    let back = m.inverse_kinematics(&m.tip_pose(&q)).unwrap_or_else(|e| panic!("{e} at {q:?}"));
                    assert!((back - q).amax() <= 1e-9, "L⁻¹(L({q:?})) = {back:?}");
                    let back = m.joint_angles(&m.cylinder_positions(&q)).unwrap_or_else(|e| panic!("{e} at {q:?}"));
                    assert!((back - q).amax() <= 1e-9, "f⁻¹(f({q:?})) = {back:?}");
                    let numeric = (m.cylinder_positions(&q.add_scalar(H)) - m.cylinder_positions(&q.add_scalar(-H))) / (2.0 * H);
                    assert!(close(&m.moment_arms(&q), &numeric, 1e-7), "dy/dθ at {q:?}");
                }
            }

            #[test]
            fn bad_input_gets_the_reference_models_error() {
                let (m, r) = (#name, reference());
                let p = #name::PARAMETERS;
                let beyond = Vector3::new(p.joint_upper[0], p.joint_lower[1], p.joint_upper[2] + 0.3);
                let tip = r.tip_pose(&beyond);
                let far = Vector3::new(100.0, 0.0, 0.0);
                for x in [far, Vector3::new(f64::NAN, 0.0, 0.0), tip] {
                    let (a, b) = (m.inverse_kinematics(&x), r.inverse_kinematics(&x));
                    assert!(a.is_err() && same_error(&a, &b), "L⁻¹({x:?}): {a:?} vs {b:?}");
                }
                for k in 0..3 {
                    let stroke = p.cylinders[k].stroke;
                    for bad in [-1e-3, stroke + 1e-3, f64::INFINITY] {
                        let mut y = r.cylinder_positions(&pose(1));
                        y[k] = bad;
                        let (a, b) = (m.joint_angles(&y), r.joint_angles(&y));
                        assert!(a.is_err() && same_error(&a, &b), "f⁻¹({y:?}): {a:?} vs {b:?}");
                    }
                }
            }

            /// The same error, with its numbers equal to rounding.
            fn same_error(a: &Result<Vector3<f64>, KinematicsError>, b: &Result<Vector3<f64>, KinematicsError>) -> bool {
                let near = |x: f64, y: f64| (x - y).abs() <= 1e-9 * x.abs().max(1.0) || (x.is_nan() && y.is_nan());
                match (a, b) {
                    (Err(KinematicsError::OutOfReach { distance: d1, min: a1, max: b1 }), Err(KinematicsError::OutOfReach { distance: d2, min: a2, max: b2 })) => {
                        near(*d1, *d2) && near(*a1, *a2) && near(*b1, *b2)
                    }
                    (
                        Err(KinematicsError::OutsideJointLimits { joint: j1, angle: a1, lower: l1, upper: u1 }),
                        Err(KinematicsError::OutsideJointLimits { joint: j2, angle: a2, lower: l2, upper: u2 }),
                    ) => j1 == j2 && near(*a1, *a2) && l1 == l2 && u1 == u2,
                    (Err(e1), Err(e2)) => e1 == e2,
                    _ => false,
                }
            }

            #[test]
            fn constants_and_hydraulics_are_the_specs() {
                let spec = spec();
                let p = excavator_model::parameters(&spec.spec);
                assert_eq!(#name::PARAMETERS, p);
                assert_eq!(#name.parameters(), &p);
                /// (y as a fraction of the stroke, v, P₁, P₂, u) on both flow directions.
                const STATES: [(f64, f64, f64, f64, f64); 3] =
                    [(0.2, 0.05, 6e6, 3e6, 2.0), (0.7, -0.1, 2e6, 9e6, -4.0), (0.5, 0.0, 1.7e7, 1e6, 0.0)];
                #(#cylinder_checks)*
            }

            /// The raw value of a signal read bit by bit from the spec's layout.
            fn read_raw(data: &[u8], s: &Signal, frame: u8) -> i64 {
                let bits = excavator_spec::can::signal_bits(s.start_bit, s.length, s.byte_order, frame).unwrap_or_default();
                let raw = bits.iter().enumerate().fold(0u64, |raw, (i, b)| {
                    raw | (u64::from((data[usize::from(*b / 8)] >> (*b % 8)) & 1) << i)
                });
                let unused = 64 - u32::from(s.length);
                if s.signed { ((raw << unused) as i64) >> unused } else { raw as i64 }
            }

            fn write_raw(data: &mut [u8], s: &Signal, frame: u8, raw: i64) {
                let bits = excavator_spec::can::signal_bits(s.start_bit, s.length, s.byte_order, frame).unwrap_or_default();
                for (i, b) in bits.iter().enumerate() {
                    let (byte, bit) = (usize::from(*b / 8), *b % 8);
                    data[byte] = (data[byte] & !(1 << bit)) | ((((raw >> i) & 1) as u8) << bit);
                }
            }

            /// The raw integers of the declared range.
            fn raw_range(s: &Signal) -> (i64, i64) {
                let (a, b) = (((s.min - s.offset) / s.scale).round(), ((s.max - s.offset) / s.scale).round());
                (a.min(b) as i64, a.max(b) as i64)
            }

            #[test]
            fn can_messages_round_trip_in_the_specs_bit_layout() {
                let spec = spec().spec;
                #can
            }

            /// The compiled-in gains are the spec's, and each controller type drives this
            /// machine exactly as the control crate's cascade does with those gains.
            #[test]
            fn the_controllers_are_the_control_crates_laws_with_the_specs_gains() {
                use ::excavator::{Cascade, Sensors, TipReference};
                let gains = excavator_model::controller_gains(&spec().spec);
                assert_eq!(super::GAINS, gains);
                let m = #name;
                let p = m.parameters();
                let q = Vector3::from_fn(|i, _| 0.5 * (p.joint_lower[i] + p.joint_upper[i]));
                let reference = TipReference::hold(m.tip_pose(&q) + Vector3::new(0.01, -0.01, 0.02));
                let mut impedance = (super::Controller::new(), Cascade::impedance(&m, &gains).unwrap_or_else(|| panic!("M_t")));
                let mut position = (super::PositionController::new(), Cascade::position(&m, &gains));
                let mut hybrid = (super::HybridController::new(), Cascade::hybrid(&m, &gains));
                for k in 0..50 {
                    let t = k as f64 * gains.axis_sample_time;
                    let sensors = Sensors {
                        joint_angles: [q[0] + 0.01 * t, q[1] - 0.02 * t, q[2]],
                        ram_forces: [5e3, -1e3, 5e2],
                        head_pressures: [5e6, 3e6, 2e6],
                        rod_pressures: [3e6, 2e6, 2e6],
                    };
                    assert_eq!(impedance.0.step(&reference, &sensors), impedance.1.step(&m, &reference, &sensors));
                    assert_eq!(position.0.step(&reference, &sensors), position.1.step(&m, &reference, &sensors));
                    assert_eq!(hybrid.0.step(&reference, &sensors), hybrid.1.step(&m, &reference, &sensors));
                }
            }
        }
    }
}
