//! The reference model against physics and against hand-derived formulas: energy is
//! conserved in free motion, and a planar 3R arm with point masses matches its textbook
//! D, C and G.

use excavator_control::Machine;
use excavator_model::ReferenceModel;
use excavator_spec::MachineSpec;
use excavator_spec::ir::{JointGeometry, LinkInertia};
use nalgebra::{Matrix3, Vector3};

fn pc05_spec() -> MachineSpec {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../machine-specs/pc05.yaml");
    excavator_spec::load(&root, "pc05.yaml").unwrap_or_else(|d| panic!("{d}")).spec
}

/// RK4 on (θ, θ̇) with no actuation and no friction.
fn free_motion_energy_drift(m: &ReferenceModel, dt: f64, seconds: f64) -> (f64, f64) {
    let mut q = Vector3::new(0.6, -1.2, -0.8);
    let mut qd = Vector3::zeros();
    let energy = |q: &Vector3<f64>, qd: &Vector3<f64>| m.kinetic_energy(q, qd) + m.potential_energy(q);
    let e0 = energy(&q, &qd);
    let acc = |q: &Vector3<f64>, qd: &Vector3<f64>| {
        m.forward_dynamics(q, qd, &Vector3::zeros()).unwrap_or_else(|| panic!("D not PD at {q}"))
    };
    let mut worst = 0.0f64;
    let mut swing = 0.0f64;
    for _ in 0..(seconds / dt).round() as usize {
        let (k1q, k1v) = (qd, acc(&q, &qd));
        let (k2q, k2v) = (qd + k1v * (dt / 2.0), acc(&(q + k1q * (dt / 2.0)), &(qd + k1v * (dt / 2.0))));
        let (k3q, k3v) = (qd + k2v * (dt / 2.0), acc(&(q + k2q * (dt / 2.0)), &(qd + k2v * (dt / 2.0))));
        let (k4q, k4v) = (qd + k3v * dt, acc(&(q + k3q * dt), &(qd + k3v * dt)));
        q += (k1q + k2q * 2.0 + k3q * 2.0 + k4q) * (dt / 6.0);
        qd += (k1v + k2v * 2.0 + k3v * 2.0 + k4v) * (dt / 6.0);
        worst = worst.max((energy(&q, &qd) - e0).abs());
        swing = swing.max(m.kinetic_energy(&q, &qd));
    }
    (worst, swing)
}

/// A free motion (gravity on, no friction, no actuation) conserves energy within the
/// integrator's tolerance over 10 s, and the error is the integrator's: it shrinks by the
/// fourth power of the step.
#[test]
fn free_motion_conserves_energy() {
    let m = ReferenceModel::new(&pc05_spec());
    let (drift, swing) = free_motion_energy_drift(&m, 1e-3, 10.0);
    assert!(swing > 100.0, "the arm should swing (peak kinetic energy {swing} J)");
    assert!(drift < 1e-6 * swing, "energy drifted by {drift} J over 10 s (peak kinetic energy {swing} J)");
    let (half, _) = free_motion_energy_drift(&m, 5e-4, 10.0);
    assert!(half < drift / 8.0, "halving the step took the drift from {drift} to {half} J");
}

/// Point masses m₁, m₂, m₃ at the ends of links of length l₁, l₂, l₃ (plus a small pitch
/// inertia each), all joints counterclockwise from the previous link, gravity −g along z.
struct PointMassArm {
    m: [f64; 3],
    l: [f64; 3],
    i: [f64; 3],
    g: f64,
}

impl PointMassArm {
    fn spec(&self) -> MachineSpec {
        let mut s = pc05_spec();
        let origins = [[0.0, 0.0], [self.l[0], 0.0], [self.l[1], 0.0]];
        for k in 0..3 {
            s.linkage.joints[k] =
                JointGeometry { origin: origins[k], angle_offset: 0.0, axis_sign: 1.0, lower: -3.0, upper: 3.0 };
            s.linkage.links[k] =
                LinkInertia { mass: self.m[k], centre_of_mass: [self.l[k], 0.0], pitch_inertia: self.i[k] };
        }
        s.linkage.tip = [self.l[2], 0.0];
        s.gravity = [0.0, -self.g];
        s
    }

    /// The textbook D(θ).
    fn d(&self, q: &Vector3<f64>) -> Matrix3<f64> {
        let ([m1, m2, m3], [l1, l2, l3], [i1, i2, i3]) = (self.m, self.l, self.i);
        let (c2, c3, c23) = (q[1].cos(), q[2].cos(), (q[1] + q[2]).cos());
        let d11 = m1 * l1 * l1
            + m2 * (l1 * l1 + l2 * l2 + 2.0 * l1 * l2 * c2)
            + m3 * (l1 * l1 + l2 * l2 + l3 * l3 + 2.0 * l1 * l2 * c2 + 2.0 * l1 * l3 * c23 + 2.0 * l2 * l3 * c3)
            + i1
            + i2
            + i3;
        let d12 = m2 * (l2 * l2 + l1 * l2 * c2)
            + m3 * (l2 * l2 + l3 * l3 + l1 * l2 * c2 + l1 * l3 * c23 + 2.0 * l2 * l3 * c3)
            + i2
            + i3;
        let d13 = m3 * (l3 * l3 + l1 * l3 * c23 + l2 * l3 * c3) + i3;
        let d22 = m2 * l2 * l2 + m3 * (l2 * l2 + l3 * l3 + 2.0 * l2 * l3 * c3) + i2 + i3;
        let d23 = m3 * (l3 * l3 + l2 * l3 * c3) + i3;
        let d33 = m3 * l3 * l3 + i3;
        Matrix3::new(d11, d12, d13, d12, d22, d23, d13, d23, d33)
    }

    /// ∂D/∂θ_k, differentiated by hand.
    fn d_derivative(&self, q: &Vector3<f64>, k: usize) -> Matrix3<f64> {
        let ([_, m2, m3], [l1, l2, l3]) = (self.m, self.l);
        let (s2, s3, s23) = (q[1].sin(), q[2].sin(), (q[1] + q[2]).sin());
        match k {
            0 => Matrix3::zeros(),
            1 => {
                let a11 = -2.0 * m2 * l1 * l2 * s2 - 2.0 * m3 * (l1 * l2 * s2 + l1 * l3 * s23);
                let a12 = -m2 * l1 * l2 * s2 - m3 * (l1 * l2 * s2 + l1 * l3 * s23);
                let a13 = -m3 * l1 * l3 * s23;
                Matrix3::new(a11, a12, a13, a12, 0.0, 0.0, a13, 0.0, 0.0)
            }
            _ => {
                let a11 = -2.0 * m3 * (l1 * l3 * s23 + l2 * l3 * s3);
                let a12 = -m3 * (l1 * l3 * s23 + 2.0 * l2 * l3 * s3);
                let a13 = -m3 * (l1 * l3 * s23 + l2 * l3 * s3);
                let a22 = -2.0 * m3 * l2 * l3 * s3;
                let a23 = -m3 * l2 * l3 * s3;
                Matrix3::new(a11, a12, a13, a12, a22, a23, a13, a23, 0.0)
            }
        }
    }

    fn c(&self, q: &Vector3<f64>, qd: &Vector3<f64>) -> Matrix3<f64> {
        let dd = [self.d_derivative(q, 0), self.d_derivative(q, 1), self.d_derivative(q, 2)];
        Matrix3::from_fn(|k, j| (0..3).map(|m| 0.5 * (dd[m][(k, j)] + dd[j][(k, m)] - dd[k][(j, m)]) * qd[m]).sum())
    }

    fn gravity(&self, q: &Vector3<f64>) -> Vector3<f64> {
        let ([m1, m2, m3], [l1, l2, l3], g) = (self.m, self.l, self.g);
        let (c1, c12, c123) = (q[0].cos(), (q[0] + q[1]).cos(), (q[0] + q[1] + q[2]).cos());
        Vector3::new(
            g * (m1 * l1 * c1 + m2 * (l1 * c1 + l2 * c12) + m3 * (l1 * c1 + l2 * c12 + l3 * c123)),
            g * (m2 * l2 * c12 + m3 * (l2 * c12 + l3 * c123)),
            g * m3 * l3 * c123,
        )
    }
}

#[test]
fn a_point_mass_arm_matches_its_closed_form() {
    let arm = PointMassArm { m: [12.0, 7.5, 3.25], l: [1.7, 0.9, 0.45], i: [1e-3, 2e-3, 3e-3], g: 9.81 };
    let model = ReferenceModel::new(&arm.spec());
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * a.abs().max(b.abs()).max(1.0);
    for (i, q) in
        [[0.3, -1.1, 0.7], [-0.4, 2.0, -2.5], [1.2, 0.1, 0.0], [0.0, 0.0, 0.0], [2.9, -2.9, 1.5]].iter().enumerate()
    {
        let q = Vector3::from(*q);
        let qd = Vector3::new(0.7, -1.3, 2.1) * (i as f64 + 1.0);
        let (d, c, g) = (model.inertia_matrix(&q), model.coriolis_matrix(&q, &qd), model.gravity_vector(&q));
        let (d0, c0, g0) = (arm.d(&q), arm.c(&q, &qd), arm.gravity(&q));
        for r in 0..3 {
            assert!(close(g[r], g0[r]), "G at {q}: {g} vs {g0}");
            for k in 0..3 {
                assert!(close(d[(r, k)], d0[(r, k)]), "D at {q}: {d} vs {d0}");
                assert!(close(c[(r, k)], c0[(r, k)]), "C at {q}: {c} vs {c0}");
            }
        }
    }
}
