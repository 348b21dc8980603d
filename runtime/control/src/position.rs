//! Baseline (a): the "pure position controller" the paper compares against (§5.2, after
//! its Refs. [2, 4]): joint-space computed-torque PD on the joint trajectory that inverse
//! kinematics makes of the tip reference. Contact forces are a disturbance to reject: the
//! estimated load torque T̂_L = JᵀF̂_e is added, so the arm holds its path against the soil
//! as a hydraulic position servo does, instead of yielding to it with the PD's compliance.
//!
//! τ = D(θ)(θ̈_r + K_d(θ̇_r − θ̇) + K_p(θ_r − θ)) + C(θ, θ̇)θ̇ + G(θ) + T̂_L,
//! K_p = ω², K_d = 2ζω.

use nalgebra::Vector3;

use crate::arm::{ArmState, Flags, JointCommand, TipReference, joint_rates};
use crate::arm_controller::OuterLaw;
use crate::gains::PositionGains;
use crate::machine::Machine;

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PositionLaw {
    kp: f64,
    kd: f64,
    last_joint_reference: Option<Vector3<f64>>,
}

impl PositionLaw {
    pub fn new(gains: PositionGains) -> PositionLaw {
        let w = gains.natural_frequency;
        PositionLaw { kp: w * w, kd: 2.0 * gains.damping_ratio * w, last_joint_reference: None }
    }
}

/// θ_r, θ̇_r, θ̈_r of a tip reference, holding the last reachable θ_r when it is not.
pub fn joint_reference<M: Machine>(
    m: &M,
    r: &TipReference,
    last: &mut Option<Vector3<f64>>,
    fallback: &Vector3<f64>,
    flags: &mut Flags,
) -> (Vector3<f64>, Vector3<f64>, Vector3<f64>) {
    let q_r = match m.inverse_kinematics(&r.pose) {
        Ok(q) => q,
        Err(_) => {
            flags.reference_unreachable = true;
            last.unwrap_or(*fallback)
        }
    };
    *last = Some(q_r);
    let (qd_r, qdd_r, singular) = joint_rates(m, &q_r, &r.velocity, &r.acceleration);
    flags.singular_pose |= singular;
    (q_r, qd_r, qdd_r)
}

impl OuterLaw for PositionLaw {
    fn reset(&mut self) {
        self.last_joint_reference = None;
    }

    fn command<M: Machine>(&mut self, m: &M, state: &ArmState, r: &TipReference, flags: &mut Flags) -> JointCommand {
        let (q, qd) = (&state.joint_angles, &state.joint_velocities);
        let (q_r, qd_r, qdd_r) = joint_reference(m, r, &mut self.last_joint_reference, q, flags);
        let a = qdd_r + (qd_r - qd) * self.kd + (q_r - q) * self.kp;
        // τ = D a + Cθ̇ + G + JᵀF̂_e
        let t = &state.terms;
        let load = t.jacobian.transpose() * state.tip_force;
        let torque = t.inertia * a + t.coriolis * qd + t.gravity + load;
        JointCommand { torque, position: q_r, velocity: qd_r, acceleration: qdd_r }
    }
}
