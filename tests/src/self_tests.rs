//! The self-tests of a generated machine: its code checked against its mathematics
//! (symmetry and definiteness of D, skew-symmetry of Ḋ − 2C, J and J̇ and the moment arms
//! against finite differences, inverse maps against forward maps), against the reference
//! model at a few hundred poses in the joint limits, and against its spec (constants,
//! hydraulics, the CAN codec's bit layout, the controllers' gains). One copy here, generic
//! over the machine; the module `machine!` generates has one `#[test]` a check that calls
//! the check of the same name on [`SelfTests::new`] (and [`check_can_message!`] for each
//! CAN message), so a machine crate needs only `excavator-tests` as a dev-dependency.
//!
//! [`check_can_message!`]: crate::check_can_message

use std::path::Path;

use excavator::can::CanError;
use excavator::hydraulics::{self, ForceModel};
use excavator::{
    Cascade, ControllerGains, KinematicsError, Machine, Matrix3, Output, Parameters, Sensors, Terms, TipReference,
    Vector3,
};
use excavator_model::ReferenceModel;
use excavator_spec::LoadedSpec;
use excavator_spec::ir::Signal;

/// Poses per property.
const SAMPLES: u64 = 300;

/// A generated machine's `regressor`: Y_B(θ, θ̇, θ̈) with N base parameters.
pub type RegressorFn<const N: usize> = fn(&Vector3<f64>, &Vector3<f64>, &Vector3<f64>) -> [[f64; N]; 3];
/// Relative agreement with the reference model.
const RELATIVE: f64 = 1e-10;
/// Central-difference step, rad.
const H: f64 = 1e-6;

/// A machine's generated eq. 28, eq. 25 and eq. 27 of a cylinder by its index (`Pc05::force_model`,
/// `Pc05::pressure_rates`, `Pc05::ram_force`).
pub struct HydraulicsFunctions {
    pub force_model: fn(usize, f64, f64, f64, f64) -> ForceModel,
    pub pressure_rates: fn(usize, f64, f64, f64, f64, f64) -> (f64, f64),
    pub ram_force: fn(usize, f64, f64) -> f64,
}

/// A generated machine and the spec it was compiled from: the checks.
pub struct SelfTests<M> {
    machine: M,
    spec: LoadedSpec,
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

/// The i-th velocity (or acceleration) in [−1, 1]³.
fn rate(i: u64, bases: [u64; 3]) -> Vector3<f64> {
    Vector3::from_fn(|k, _| 2.0 * halton(i, bases[k]) - 1.0)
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

/// The same error, with its numbers equal to rounding.
fn same_error(a: &Result<Vector3<f64>, KinematicsError>, b: &Result<Vector3<f64>, KinematicsError>) -> bool {
    let near = |x: f64, y: f64| (x - y).abs() <= 1e-9 * x.abs().max(1.0) || (x.is_nan() && y.is_nan());
    match (a, b) {
        (
            Err(KinematicsError::OutOfReach { distance: d1, min: a1, max: b1 }),
            Err(KinematicsError::OutOfReach { distance: d2, min: a2, max: b2 }),
        ) => near(*d1, *d2) && near(*a1, *a2) && near(*b1, *b2),
        (
            Err(KinematicsError::OutsideJointLimits { joint: j1, angle: a1, lower: l1, upper: u1 }),
            Err(KinematicsError::OutsideJointLimits { joint: j2, angle: a2, lower: l2, upper: u2 }),
        ) => j1 == j2 && near(*a1, *a2) && l1 == l2 && u1 == u2,
        (Err(e1), Err(e2)) => e1 == e2,
        _ => false,
    }
}

/// The raw value of a signal read bit by bit from the spec's layout.
fn read_raw(data: &[u8], s: &Signal, frame: u8) -> i64 {
    let bits = excavator_spec::can::signal_bits(s.start_bit, s.length, s.byte_order, frame).unwrap_or_default();
    let raw = bits
        .iter()
        .enumerate()
        .fold(0u64, |raw, (i, b)| raw | (u64::from((data[usize::from(*b / 8)] >> (*b % 8)) & 1) << i));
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

impl<M: Machine> SelfTests<M> {
    /// The checks of `machine`, compiled by `machine!(spec)` in the crate at `manifest_dir`
    /// (the spec's path is relative to it, as the macro's literal is).
    pub fn new(machine: M, manifest_dir: &str, spec: &str) -> SelfTests<M> {
        let path = Path::new(manifest_dir).join(spec);
        let spec = excavator_spec::load(&path, spec).unwrap_or_else(|d| panic!("{d}"));
        SelfTests { machine, spec }
    }

    fn reference(&self) -> ReferenceModel {
        ReferenceModel::new(&self.spec.spec)
    }

    /// The i-th pose in the joint-limit box.
    fn pose(&self, i: u64) -> Vector3<f64> {
        let p = self.machine.parameters();
        let t = [halton(i, 2), halton(i, 3), halton(i, 5)];
        Vector3::from_fn(|k, _| p.joint_lower[k] + t[k] * (p.joint_upper[k] - p.joint_lower[k]))
    }

    fn samples(&self) -> impl Iterator<Item = (Vector3<f64>, Vector3<f64>, Vector3<f64>)> + '_ {
        (1..=SAMPLES).map(|i| (self.pose(i), rate(i, [7, 11, 13]), rate(i, [17, 19, 23])))
    }

    /// Every function of the `Machine` impl against the reference model, to 1e-10 relative;
    /// the fused ones against the separate ones, to the bit.
    pub fn every_function_agrees_with_the_reference_model(&self) {
        let (m, r) = (&self.machine, self.reference());
        for (q, qd, qdd) in self.samples() {
            let at = |what: &str| format!("{what} at q = {q:?}, qd = {qd:?}");
            assert!(close(&m.tip_pose(&q), &r.tip_pose(&q), RELATIVE), "{}", at("L"));
            assert!(close(&m.jacobian(&q), &r.jacobian(&q), RELATIVE), "{}", at("J"));
            assert!(close(&m.jacobian_derivative(&q, &qd), &r.jacobian_derivative(&q, &qd), RELATIVE), "{}", at("J̇"));
            assert!(
                close(
                    &m.jacobian_derivative_times_velocity(&q, &qd),
                    &r.jacobian_derivative_times_velocity(&q, &qd),
                    RELATIVE
                ),
                "{}",
                at("J̇θ̇")
            );
            assert!(close(&m.inertia_matrix(&q), &r.inertia_matrix(&q), RELATIVE), "{}", at("D"));
            assert!(close(&m.coriolis_matrix(&q, &qd), &r.coriolis_matrix(&q, &qd), RELATIVE), "{}", at("C"));
            assert!(close(&m.coriolis_vector(&q, &qd), &r.coriolis_vector(&q, &qd), RELATIVE), "{}", at("Cθ̇"));
            assert!(close(&m.gravity_vector(&q), &r.gravity_vector(&q), RELATIVE), "{}", at("G"));
            assert!(close(&m.cylinder_positions(&q), &r.cylinder_positions(&q), RELATIVE), "{}", at("y"));
            assert!(close(&m.moment_arms(&q), &r.moment_arms(&q), RELATIVE), "{}", at("dy/dθ"));
            assert!(close(&m.actuation_matrix(&q), &r.actuation_matrix(&q), RELATIVE), "{}", at("Ã"));
            let tau = (m.inverse_dynamics(&q, &qd, &qdd), r.inverse_dynamics(&q, &qd, &qdd));
            assert!(close(&tau.0, &tau.1, RELATIVE), "{}", at("τ"));
            // Each terms method fills its fields with the separate methods' values, to the bit,
            // and leaves the others alone.
            let untouched = Terms { tip: Vector3::repeat(7.0), ..Terms::default() };
            let mut c = untouched;
            m.cylinder_terms(&q, &mut c);
            let cylinders =
                Terms { cylinder_positions: m.cylinder_positions(&q), moment_arms: m.moment_arms(&q), ..untouched };
            assert_eq!(c, cylinders, "{}", at("cylinder terms"));
            let mut axis = untouched;
            m.axis_terms(&q, &mut axis);
            assert_eq!(axis, Terms { inertia: m.inertia_matrix(&q), ..cylinders }, "{}", at("axis terms"));
            let mut a = untouched;
            m.all_terms(&q, &qd, &mut a);
            let separate = Terms {
                cylinder_positions: m.cylinder_positions(&q),
                moment_arms: m.moment_arms(&q),
                inertia: m.inertia_matrix(&q),
                coriolis: m.coriolis_vector(&q, &qd),
                coriolis_matrix: m.coriolis_matrix(&q, &qd),
                gravity: m.gravity_vector(&q),
                jacobian: m.jacobian(&q),
                jacobian_derivative: m.jacobian_derivative(&q, &qd),
                tip: m.tip_pose(&q),
                jacobian_derivative_times_velocity: m.jacobian_derivative_times_velocity(&q, &qd),
            };
            assert_eq!(a, separate, "{}", at("all terms"));
            let mut dynamics = untouched;
            m.dynamics_terms(&q, &qd, &mut dynamics);
            let without_matrices = Terms {
                coriolis_matrix: untouched.coriolis_matrix,
                jacobian_derivative: untouched.jacobian_derivative,
                ..separate
            };
            assert_eq!(dynamics, without_matrices, "{}", at("dynamics terms"));
            let mut b = Terms::default();
            r.all_terms(&q, &qd, &mut b);
            assert!(
                close(&a.inertia, &b.inertia, RELATIVE) && close(&a.coriolis, &b.coriolis, RELATIVE),
                "{}",
                at("terms")
            );
            assert!(
                close(&a.gravity, &b.gravity, RELATIVE) && close(&a.jacobian, &b.jacobian, RELATIVE),
                "{}",
                at("terms")
            );
            assert!(close(&a.tip, &b.tip, RELATIVE), "{}", at("terms"));
            let drift = (a.jacobian_derivative_times_velocity, b.jacobian_derivative_times_velocity);
            assert!(close(&drift.0, &drift.1, RELATIVE), "{}", at("terms"));
            let (a, b) = (m.cartesian_dynamics(&q, &qd), r.cartesian_dynamics(&q, &qd));
            let (Some(a), Some(b)) = (a, b) else { panic!("{}", at("a singular J")) };
            assert!(
                close(&a.inertia, &b.inertia, RELATIVE) && close(&a.coriolis, &b.coriolis, RELATIVE),
                "{}",
                at("H, C_x")
            );
            assert!(close(&a.gravity, &b.gravity, RELATIVE), "{}", at("G_x"));
            let y = r.cylinder_positions(&q);
            let (a, b) = (m.joint_angles(&y), r.joint_angles(&y));
            assert!(matches!((a, b), (Ok(a), Ok(b)) if close(&a, &b, RELATIVE)), "{}: {a:?} vs {b:?}", at("f⁻¹"));
            let x = r.tip_pose(&q);
            let (a, b) = (m.inverse_kinematics(&x), r.inverse_kinematics(&x));
            assert!(matches!((a, b), (Ok(a), Ok(b)) if close(&a, &b, RELATIVE)), "{}: {a:?} vs {b:?}", at("L⁻¹"));
        }
    }

    /// The generated regressor: Y_B·π_B is Dθ̈ + Cθ̇ + G at every sample to 1e-12 of the sum
    /// of its terms' magnitudes, π_B is the reference model's grouping of the spec's
    /// parameters, and each column is the reference model's Newton–Euler regressor's column
    /// of the same parameter, to 1e-9 of Y's largest entry.
    pub fn regressor_is_the_dynamics_linear_in_the_base_parameters<const N: usize>(
        &self,
        regressor: RegressorFn<N>,
        base_parameters: &[f64; N],
    ) {
        let r = self.reference();
        let base = excavator_model::regressor::base_parameters(&r);
        assert_eq!(base.columns.len(), N, "the base parameters were chosen differently");
        let pi_b = base.grouping * r.inertial_parameters();
        for k in 0..N {
            assert!((base_parameters[k] - pi_b[k]).abs() <= 1e-12 * pi_b[k].abs().max(1e-9), "π_B[{k}]");
        }
        for (q, qd, qdd) in self.samples() {
            let y = regressor(&q, &qd, &qdd);
            let tau = self.machine.inverse_dynamics(&q, &qd, &qdd);
            let reference = r.regressor(&q, &qd, &qdd);
            for i in 0..3 {
                let terms = (0..N).map(|k| y[i][k] * base_parameters[k]);
                let (value, magnitude) = terms.fold((0.0, 0.0), |(v, m), t| (v + t, m + t.abs()));
                assert!(
                    (value - tau[i]).abs() <= 1e-12 * magnitude,
                    "(Y_B π_B)[{i}] {value} against τ {} at {q:?}",
                    tau[i]
                );
                for k in 0..N {
                    let expected = reference[(i, base.columns[k])];
                    assert!((y[i][k] - expected).abs() <= 1e-9 * reference.amax(), "Y_B[{i}][{k}] at {q:?}");
                }
            }
        }
    }

    pub fn inertia_matrix_is_symmetric_positive_definite(&self) {
        for (q, _, _) in self.samples() {
            let d = self.machine.inertia_matrix(&q);
            assert_eq!(d, d.transpose());
            assert!(d.symmetric_eigenvalues().min() > 0.0, "D = {d} at {q:?}");
        }
    }

    pub fn d_dot_minus_two_c_is_skew_symmetric(&self) {
        let m = &self.machine;
        for (q, qd, _) in self.samples() {
            let d_dot = (m.inertia_matrix(&(q + qd * H)) - m.inertia_matrix(&(q - qd * H))) / (2.0 * H);
            let n = d_dot - m.coriolis_matrix(&q, &qd) * 2.0;
            assert!((n + n.transpose()).amax() <= 1e-6 * d_dot.amax().max(1.0), "Ḋ − 2C = {n} at {q:?}");
            assert!(close(&m.coriolis_vector(&q, &qd), &(m.coriolis_matrix(&q, &qd) * qd), 1e-12));
        }
    }

    pub fn jacobians_match_finite_differences(&self) {
        let m = &self.machine;
        for (q, qd, _) in self.samples() {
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

    pub fn inverse_maps_invert_the_forward_maps(&self) {
        let m = &self.machine;
        for (q, _, _) in self.samples() {
            let back = m.inverse_kinematics(&m.tip_pose(&q)).unwrap_or_else(|e| panic!("{e} at {q:?}"));
            assert!((back - q).amax() <= 1e-9, "L⁻¹(L({q:?})) = {back:?}");
            let back = m.joint_angles(&m.cylinder_positions(&q)).unwrap_or_else(|e| panic!("{e} at {q:?}"));
            assert!((back - q).amax() <= 1e-9, "f⁻¹(f({q:?})) = {back:?}");
            let numeric =
                (m.cylinder_positions(&q.add_scalar(H)) - m.cylinder_positions(&q.add_scalar(-H))) / (2.0 * H);
            assert!(close(&m.moment_arms(&q), &numeric, 1e-7), "dy/dθ at {q:?}");
        }
    }

    pub fn bad_input_gets_the_reference_models_error(&self) {
        let (m, r) = (&self.machine, self.reference());
        let p = m.parameters();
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
                let mut y = r.cylinder_positions(&self.pose(1));
                y[k] = bad;
                let (a, b) = (m.joint_angles(&y), r.joint_angles(&y));
                assert!(a.is_err() && same_error(&a, &b), "f⁻¹({y:?}): {a:?} vs {b:?}");
            }
        }
    }

    /// The generated `PARAMETERS` and hydraulics functions are the spec's and the control
    /// crate's.
    pub fn constants_and_hydraulics_are_the_specs(&self, parameters: &Parameters, generated: HydraulicsFunctions) {
        let p = excavator_model::parameters(&self.spec.spec);
        assert_eq!(*parameters, p);
        assert_eq!(self.machine.parameters(), &p);
        // (y as a fraction of the stroke, v, P₁, P₂, u) on both flow directions.
        const STATES: [(f64, f64, f64, f64, f64); 3] =
            [(0.2, 0.05, 6e6, 3e6, 2.0), (0.7, -0.1, 2e6, 9e6, -4.0), (0.5, 0.0, 1.7e7, 1e6, 0.0)];
        let HydraulicsFunctions { force_model, pressure_rates, ram_force } = generated;
        for (i, c) in p.cylinders.iter().enumerate() {
            for (y, v, p1, p2, u) in STATES {
                let y = y * c.stroke;
                assert_eq!(force_model(i, y, p1, p2, u), hydraulics::force_model(c, &p.hydraulics, y, p1, p2, u));
                let rates = hydraulics::pressure_rates(c, &p.hydraulics, y, v, p1, p2, u);
                assert_eq!(pressure_rates(i, y, v, p1, p2, u), rates);
                assert_eq!(ram_force(i, p1, p2), hydraulics::ram_force(c, p1, p2));
            }
        }
    }

    /// The compiled-in gains are the spec's, and the controller types (`step` of the
    /// impedance, position and hybrid ones, in that order) drive this machine exactly as the
    /// control crate's cascade does with those gains.
    pub fn the_controllers_are_the_control_crates_laws_with_the_specs_gains(
        &self,
        compiled: &ControllerGains,
        mut step: impl FnMut(&TipReference, &Sensors) -> [Output; 3],
    ) {
        let gains = excavator_model::controller_gains(&self.spec.spec);
        assert_eq!(*compiled, gains);
        let m = &self.machine;
        let p = m.parameters();
        let q = Vector3::from_fn(|i, _| 0.5 * (p.joint_lower[i] + p.joint_upper[i]));
        let reference = TipReference::hold(m.tip_pose(&q) + Vector3::new(0.01, -0.01, 0.02));
        let mut impedance = Cascade::impedance(m, &gains).unwrap_or_else(|| panic!("M_t"));
        let mut position = Cascade::position(m, &gains);
        let mut hybrid = Cascade::hybrid(m, &gains);
        for k in 0..50 {
            let t = k as f64 * gains.axis_sample_time;
            let sensors = Sensors {
                joint_angles: [q[0] + 0.01 * t, q[1] - 0.02 * t, q[2]],
                ram_forces: [5e3, -1e3, 5e2],
                head_pressures: [5e6, 3e6, 2e6],
                rod_pressures: [3e6, 2e6, 2e6],
            };
            let [a, b, c] = step(&reference, &sensors);
            assert_eq!(a, impedance.step(m, &reference, &sensors));
            assert_eq!(b, position.step(m, &reference, &sensors));
            assert_eq!(c, hybrid.step(m, &reference, &sensors));
        }
    }

    /// The generated type of message `index` of the spec's CAN layout in the spec's bit
    /// layout: values across each signal's range encode to the spec's raw values and decode
    /// back to half a count, also through the module's `decode` (`decodes_as_itself`); a
    /// wrong length, a value out of range or not a number, and a raw value past the range
    /// are the codec's errors. [`check_can_message!`](crate::check_can_message) writes the
    /// call from the type and its fields.
    #[allow(clippy::too_many_arguments)]
    pub fn can_message<T: Copy + std::fmt::Debug, const N: usize, const L: usize>(
        &self,
        index: usize,
        name: &str,
        decode: impl Fn(&[u8]) -> Result<T, CanError>,
        encode: impl Fn(&T) -> Result<[u8; L], CanError>,
        values: impl Fn(&T) -> [f64; N],
        build: impl Fn([f64; N]) -> T,
        decodes_as_itself: impl Fn(&[u8], T) -> bool,
    ) {
        let m = &self.spec.spec.can.messages[index];
        let n = usize::from(m.length);
        assert_eq!((name, N, L), (m.name.as_str(), m.signals.len(), n), "the message type of {}", m.name);
        let at = |f: &dyn Fn(&Signal) -> f64| -> [f64; N] { std::array::from_fn(|k| f(&m.signals[k])) };
        for t in [0.0, 0.25, 0.5, 0.75, 1.0] {
            let values_in = at(&|s| s.min + t * (s.max - s.min));
            let data = encode(&build(values_in)).unwrap_or_else(|e| panic!("{e}"));
            let decoded = decode(&data).unwrap_or_else(|e| panic!("{e}"));
            let back = values(&decoded);
            for (k, s) in m.signals.iter().enumerate() {
                let half_count = 0.5 * s.scale.abs() * (1.0 + 1e-9);
                let on_the_wire = s.offset + s.scale * read_raw(&data, s, m.length) as f64;
                let value = values_in[k];
                assert!((on_the_wire - value).abs() <= half_count, "{}: {on_the_wire} on the wire for {value}", s.name);
                assert!((back[k] - value).abs() <= half_count, "{}: decoded {} for {value}", s.name, back[k]);
            }
            assert!(decodes_as_itself(&data, decoded), "{}: the module's decode of {data:?}", m.name);
        }
        let wrong = vec![0u8; n + 1];
        match decode(&wrong) {
            Err(CanError::WrongLength { message, expected, got }) => {
                assert_eq!((message, expected, got), (name, n, n + 1))
            }
            other => panic!("{}: decoding {} bytes gave {other:?}", m.name, n + 1),
        }
        let middle = at(&|s| 0.5 * (s.min + s.max));
        for (k, s) in m.signals.iter().enumerate() {
            for bad in [s.max + (s.max - s.min) + 1.0, f64::NAN] {
                let mut values = middle;
                values[k] = bad;
                match encode(&build(values)) {
                    Err(CanError::OutOfRange { signal, .. }) => assert_eq!(signal, s.name),
                    other => panic!("{}: encoding {bad} gave {other:?}", s.name),
                }
            }
            // A raw value just past the declared range, where the bits can hold one.
            let (lo, hi) = raw_range(s);
            let (_, max_raw) = excavator_spec::can::raw_range(s.length, s.signed);
            if (hi as f64) < max_raw {
                let mut data = encode(&build(middle)).unwrap_or_else(|e| panic!("{e}"));
                write_raw(&mut data, s, m.length, if s.scale > 0.0 { hi + 1 } else { lo - 1 });
                match decode(&data) {
                    Err(CanError::OutOfRange { signal, .. }) => assert_eq!(signal, s.name),
                    other => panic!("{}: decoding past the range gave {other:?}", s.name),
                }
            }
        }
    }
}

/// The check of one generated CAN message type, `can::Name { field: 0, … }` with its fields
/// and their indices in the spec's order, message `index` of the spec: [`SelfTests::can_message`]
/// with the type's constructor, fields, `decode` and `encode`, and the `can` module's
/// `decode` and `Message`.
#[macro_export]
macro_rules! check_can_message {
    ($checks:expr, $index:expr, $can:ident :: $ty:ident { $($field:ident : $k:literal),* $(,)? }) => {
        $checks.can_message(
            $index,
            $can::$ty::NAME,
            $can::$ty::decode,
            $can::$ty::encode,
            |m: &$can::$ty| [$(m.$field),*],
            // The fields by index, never as bindings: a signal may be called anything a
            // field can (`data`, `None`, `checks`).
            |values| {
                let _ = &values;
                $can::$ty { $($field: values[$k]),* }
            },
            |data: &[u8], m: $can::$ty| {
                $can::decode($can::$ty::ID, $can::$ty::EXTENDED, data) == Ok($can::Message::$ty(m))
            },
        )
    };
}
