//! The reference model against its own mathematics: symmetry and definiteness of D, the
//! skew-symmetry of Ḋ − 2C, G as the gradient of the potential, J and J̇θ̇ and the moment
//! arms against finite differences, inverse maps against forward maps, at random poses
//! inside the joint limits of the PC05 spec.

use excavator_control::Machine;
use excavator_model::ReferenceModel;
use nalgebra::{Matrix3, Vector3};
use proptest::prelude::*;

fn pc05() -> ReferenceModel {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../machine-specs/pc05.yaml");
    let loaded = excavator_spec::load(&root, "pc05.yaml").unwrap_or_else(|d| panic!("{d}"));
    ReferenceModel::new(&loaded.spec)
}

/// A pose inside the limits, from three fractions of the ranges.
fn pose(m: &ReferenceModel, f: [f64; 3]) -> Vector3<f64> {
    let l = m.limits();
    Vector3::from_fn(|i, _| l.lower[i] + f[i] * (l.upper[i] - l.lower[i]))
}

fn fractions() -> impl Strategy<Value = [f64; 3]> {
    [0.0..=1.0f64, 0.0..=1.0f64, 0.0..=1.0f64]
}

fn velocities() -> impl Strategy<Value = [f64; 3]> {
    [-1.0..1.0f64, -1.0..1.0f64, -1.0..1.0f64]
}

fn rel_close(a: f64, b: f64, rel: f64, abs: f64) -> bool {
    (a - b).abs() <= rel * a.abs().max(b.abs()) + abs
}

fn mat_close(a: &Matrix3<f64>, b: &Matrix3<f64>, rel: f64) -> bool {
    let scale = a.abs().max().max(b.abs().max());
    (a - b).abs().max() <= rel * scale
}

const H: f64 = 1e-6;

proptest! {
    #![proptest_config(ProptestConfig { cases: 300, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn inertia_matrix_is_symmetric_positive_definite(f in fractions()) {
        let m = pc05();
        let d = m.inertia_matrix(&pose(&m, f));
        prop_assert!(mat_close(&d, &d.transpose(), 1e-14));
        prop_assert!(d.symmetric_eigenvalues().min() > 0.0, "{d}");
    }

    #[test]
    fn d_dot_minus_two_c_is_skew_symmetric(f in fractions(), v in velocities()) {
        let m = pc05();
        let (q, qd) = (pose(&m, f), Vector3::from(v));
        // Ḋ by central differences along the motion.
        let d_dot = (m.inertia_matrix(&(q + qd * H)) - m.inertia_matrix(&(q - qd * H))) / (2.0 * H);
        let n = d_dot - m.coriolis_matrix(&q, &qd) * 2.0;
        let scale = d_dot.abs().max().max(1.0);
        prop_assert!((n + n.transpose()).abs().max() <= 1e-6 * scale, "Ḋ − 2C = {n}");
    }

    #[test]
    fn gravity_is_the_gradient_of_the_potential(f in fractions()) {
        let m = pc05();
        let q = pose(&m, f);
        let g = m.gravity_vector(&q);
        for k in 0..3 {
            let e = Vector3::from_fn(|i, _| if i == k { H } else { 0.0 });
            let fd = (m.potential_energy(&(q + e)) - m.potential_energy(&(q - e))) / (2.0 * H);
            prop_assert!(rel_close(g[k], fd, 1e-7, 1e-6), "G[{k}] = {} vs {fd}", g[k]);
        }
    }

    #[test]
    fn jacobian_matches_finite_differences_of_the_tip(f in fractions()) {
        let m = pc05();
        let q = pose(&m, f);
        let j = m.jacobian(&q);
        for k in 0..3 {
            let e = Vector3::from_fn(|i, _| if i == k { H } else { 0.0 });
            let fd = (m.tip_pose(&(q + e)) - m.tip_pose(&(q - e))) / (2.0 * H);
            for r in 0..3 {
                prop_assert!(rel_close(j[(r, k)], fd[r], 1e-7, 1e-9), "J[{r},{k}] = {} vs {}", j[(r, k)], fd[r]);
            }
        }
    }

    #[test]
    fn jacobian_drift_matches_finite_differences(f in fractions(), v in velocities()) {
        let m = pc05();
        let (q, qd) = (pose(&m, f), Vector3::from(v));
        let fd = (m.jacobian(&(q + qd * H)) - m.jacobian(&(q - qd * H))) / (2.0 * H) * qd;
        let drift = m.jacobian_derivative_times_velocity(&q, &qd);
        for r in 0..3 {
            prop_assert!(rel_close(drift[r], fd[r], 1e-6, 1e-8), "J̇θ̇[{r}] = {} vs {}", drift[r], fd[r]);
        }
    }

    #[test]
    fn inverse_kinematics_inverts_forward_kinematics(f in fractions()) {
        let m = pc05();
        let q = pose(&m, f);
        let x = m.tip_pose(&q);
        let back = m.inverse_kinematics(&x).map_err(|e| TestCaseError::fail(format!("{e} at {q}")))?;
        prop_assert!((back - q).abs().max() < 1e-9, "IK(FK({q})) = {back}");
        prop_assert!((m.tip_pose(&back) - x).abs().max() < 1e-9);
    }

    #[test]
    fn cylinder_maps_invert(f in fractions()) {
        let m = pc05();
        let q = pose(&m, f);
        let y = m.cylinder_positions(&q);
        let back = m.joint_angles(&y).map_err(|e| TestCaseError::fail(format!("{e} at {q}")))?;
        prop_assert!((back - q).abs().max() < 1e-9, "f⁻¹(f({q})) = {back}");
    }

    #[test]
    fn moment_arms_match_finite_differences(f in fractions()) {
        let m = pc05();
        let q = pose(&m, f);
        let arms = m.moment_arms(&q);
        for k in 0..3 {
            let e = Vector3::from_fn(|i, _| if i == k { H } else { 0.0 });
            let fd = (m.cylinder_positions(&(q + e))[k] - m.cylinder_positions(&(q - e))[k]) / (2.0 * H);
            prop_assert!(rel_close(arms[k], fd, 1e-7, 1e-10), "dy/dθ[{k}] = {} vs {fd}", arms[k]);
        }
    }

    #[test]
    fn inverse_dynamics_inverts_forward_dynamics(f in fractions(), v in velocities(), a in velocities()) {
        let m = pc05();
        let (q, qd, qdd) = (pose(&m, f), Vector3::from(v), Vector3::from(a));
        let tau = m.inverse_dynamics(&q, &qd, &qdd);
        let back = m.forward_dynamics(&q, &qd, &tau).ok_or_else(|| TestCaseError::fail("D not PD"))?;
        prop_assert!((back - qdd).abs().max() < 1e-9, "{back} vs {qdd}");
    }

    /// Eq. 11: Ḣ − 2C_x is skew-symmetric too (Remark 1).
    #[test]
    fn cartesian_inertia_has_the_skew_property(f in fractions(), v in velocities()) {
        let m = pc05();
        let (q, qd) = (pose(&m, f), Vector3::from(v));
        let cd = m.cartesian_dynamics(&q, &qd).ok_or_else(|| TestCaseError::fail("singular"))?;
        let h = |q: &Vector3<f64>| m.cartesian_dynamics(q, &qd).map(|c| c.inertia).unwrap_or_else(Matrix3::zeros);
        let h_dot = (h(&(q + qd * H)) - h(&(q - qd * H))) / (2.0 * H);
        let n = h_dot - cd.coriolis * 2.0;
        prop_assert!((n + n.transpose()).abs().max() <= 1e-5 * h_dot.abs().max().max(1.0), "{n}");
    }
}

#[test]
fn inverse_kinematics_reports_unreachable_and_out_of_limit_targets() {
    let m = pc05();
    let far = m.inverse_kinematics(&Vector3::new(10.0, 0.0, 0.0));
    assert!(matches!(far, Err(excavator_control::KinematicsError::OutOfReach { .. })), "{far:?}");
    // Reachable, but only with the boom far above its upper limit.
    let q = Vector3::new(2.5, -1.0, -1.0);
    let x = m.tip_pose(&q);
    let high = m.inverse_kinematics(&x);
    assert!(matches!(high, Err(excavator_control::KinematicsError::OutsideJointLimits { .. })), "{high:?}");
    let nan = m.inverse_kinematics(&Vector3::new(f64::NAN, 0.0, 0.0));
    assert!(nan.is_err());
}

#[test]
fn cylinder_maps_reject_positions_outside_the_stroke() {
    let m = pc05();
    assert!(m.joint_angles(&Vector3::new(-0.01, 0.1, 0.1)).is_err());
    assert!(m.joint_angles(&Vector3::new(0.1, 0.47, 0.1)).is_err());
    assert!(m.joint_angles(&Vector3::new(f64::NAN, 0.1, 0.1)).is_err());
}

/// The values the parameter notes derive independently for the eXact arm (§2.3), scaled
/// to the PC05 surrogate: D by λ⁵, G by λ⁴, the moment arms by λ.
#[test]
fn matches_the_parameter_notes_at_their_first_pose() {
    let m = pc05();
    let q = Vector3::new(0.5, -1.5, -1.0);
    let (l5, l4, l1) = (0.9f64.powi(5), 0.9f64.powi(4), 0.9);
    let d = m.inertia_matrix(&q);
    for (got, want) in
        [(d[(0, 0)], 1370.0 * l5), (d[(1, 1)], 144.0 * l5), (d[(2, 2)], 8.9 * l5), (d[(0, 1)], 202.0 * l5)]
    {
        assert!(rel_close(got, want, 0.01, 0.0), "D: {got} vs {want}");
    }
    let g = m.gravity_vector(&q);
    for (got, want) in [(g[0], 5537.0 * l4), (g[1], 710.0 * l4)] {
        assert!(rel_close(got, want, 0.01, 0.0), "G: {got} vs {want}");
    }
    let a = m.moment_arms(&q);
    for (got, want) in [(a[0], 0.255 * l1), (a[1], -0.295 * l1), (a[2], -0.147 * l1)] {
        assert!(rel_close(got, want, 0.015, 0.0), "dy/dθ: {got} vs {want}");
    }
}

/// The spec crate's pin-to-pin lengths (what `limits: from_cylinder` is derived from) are
/// the model's, on every built-in machine, over a whole turn of each joint.
#[test]
fn the_validators_cylinder_lengths_are_the_models() {
    use excavator_model::cylinders::CylinderMap;
    for name in ["pc05", "mini", "large"] {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("../../machine-specs/{name}.yaml"));
        let spec = excavator_spec::load(&path, name).unwrap_or_else(|d| panic!("{d}")).spec;
        for (joint, cylinder) in spec.linkage.joints.iter().zip(&spec.cylinders) {
            let map = CylinderMap::new(cylinder, joint);
            for i in 0..720 {
                let q = -std::f64::consts::PI + f64::from(i) * std::f64::consts::PI / 360.0;
                if let Some(length) = excavator_spec::geometry::pin_to_pin_length(cylinder, joint, q) {
                    assert!((length - map.length(q)).abs() < 1e-12, "{name} {:?} at {q}: {length}", cylinder.joint);
                } else {
                    assert!(!map.four_bar_pose(q).closes, "{name} {:?} at {q}", cylinder.joint);
                }
            }
        }
    }
}
