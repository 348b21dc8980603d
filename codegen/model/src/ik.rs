//! θ = L⁻¹(x): the closed-form inverse kinematics of the planar 3R chain.
//!
//! The bucket orientation θ_O4 fixes the wrist (the bucket pin) p₂ = O₄ − R(θ_O4)·tip;
//! the boom and arm then form a triangle with the boom foot, solved by the law of
//! cosines. Of its two solutions ("elbow up/down") the one inside the joint limits is
//! taken; when both are, the one on the machine's own side (the branch of the arm's
//! mid-range angle).

use excavator_control::KinematicsError;
use nalgebra::Vector3;

use crate::chain::Chain;
use crate::planar::{Point, angle, distance_to_range, rotate, wrap_into};

/// Joint limits, rad.
#[derive(Clone, Copy, Debug)]
pub struct Limits {
    pub lower: [f64; 3],
    pub upper: [f64; 3],
}

/// The arm triangle's branch, sign of sin(β + γ₂ − γ₁) (see `solve`), at an arm angle.
pub fn elbow_branch(chain: &Chain, arm_angle: f64) -> f64 {
    let beta = chain.relative_angle(1, arm_angle);
    (beta + angle(&chain.origin[2]) - angle(&chain.origin[1])).sin().signum()
}

pub fn inverse_kinematics(chain: &Chain, limits: &Limits, x: &Vector3<f64>) -> Result<Vector3<f64>, KinematicsError> {
    if !x.iter().all(|v| v.is_finite()) {
        return Err(KinematicsError::NotFinite);
    }
    let psi = x[2];
    let wrist = Point::new(x[0], x[1]) - rotate(psi, &chain.tip);
    let w = wrist - chain.origin[0];
    let (o1, o2) = (chain.origin[1], chain.origin[2]);
    let (l1, l2, r) = (o1.norm(), o2.norm(), w.norm());
    let (min, max) = ((l1 - l2).abs(), l1 + l2);
    // cos(β + γ₂ − γ₁) = (|w|² − |o₁|² − |o₂|²) / (2|o₁||o₂|)
    let c = (r * r - l1 * l1 - l2 * l2) / (2.0 * l1 * l2);
    if !(-1.0..=1.0).contains(&c) {
        return Err(KinematicsError::OutOfReach { distance: r, min, max });
    }
    let (g1, g2) = (angle(&o1), angle(&o2));
    let preferred = elbow_branch(chain, 0.5 * (limits.lower[1] + limits.upper[1]));
    let mut best: Option<(f64, Vector3<f64>)> = None;
    for branch in [preferred, -preferred] {
        let beta = g1 - g2 + branch * c.acos();
        let v = o1 + rotate(beta, &o2);
        let a0 = angle(&w) - angle(&v);
        let a1 = a0 + beta;
        let relative = [a0, beta, psi - a1];
        let mut q = Vector3::zeros();
        let mut violation = 0.0;
        for k in 0..3 {
            let theta = chain.sign[k] * (relative[k] - chain.offset[k]);
            q[k] = wrap_into(theta, limits.lower[k], limits.upper[k]);
            violation += distance_to_range(q[k], limits.lower[k], limits.upper[k]);
        }
        if violation == 0.0 {
            return Ok(q);
        }
        if best.is_none_or(|(v, _)| violation < v) {
            best = Some((violation, q));
        }
    }
    let (_, q) = best.ok_or(KinematicsError::NotFinite)?;
    let k = (0..3)
        .max_by(|a, b| {
            distance_to_range(q[*a], limits.lower[*a], limits.upper[*a]).total_cmp(&distance_to_range(
                q[*b],
                limits.lower[*b],
                limits.upper[*b],
            ))
        })
        .unwrap_or(0);
    Err(KinematicsError::OutsideJointLimits { joint: k, angle: q[k], lower: limits.lower[k], upper: limits.upper[k] })
}
