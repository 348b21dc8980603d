//! Baseline (b): hybrid position/force control (Raibert & Craig's split, the approach the
//! paper's introduction contrasts with impedance control). In free space it is a
//! Cartesian computed-torque PD controller; when its contact detector fires it switches
//! the selected axes to force control of the set-point F_r, and back on release.
//!
//! Free space: u = Ĥ(ẍ_r + K_d ė + K_p e) + Ĉ_xẋ + Ĝ_x + F̂_e.
//! In contact, on a force axis i: u_i = Ĝ_x,i − F_r,i − k_I ∫(F_r + F̂_e)_i dt − k_v ẋ_i
//! (at rest, u − F_e = G_x, so u = G_x − F_r makes the tip push with F_r).
//! Joint torques ÃF = Jᵀu (eq. 10).
//!
//! Contact detection: |F̂_e| (its force part) above `contact_threshold` enters contact,
//! below `release_threshold` leaves it.

use nalgebra::Vector3;

use crate::arm::{ArmState, Flags, JointCommand, TipReference, joint_rates};
use crate::arm_controller::OuterLaw;
use crate::gains::{HybridGains, PositionGains};
use crate::machine::Machine;
use crate::math::sqrt;

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HybridLaw {
    gains: HybridGains,
    kp: f64,
    kd: f64,
    sample_time: f64,
    /// Whether the detector is in its contact state.
    pub in_contact: bool,
    force_integral: Vector3<f64>,
    last_joint_reference: Option<Vector3<f64>>,
}

impl HybridLaw {
    pub fn new(gains: HybridGains, position: PositionGains, sample_time: f64) -> HybridLaw {
        let w = position.natural_frequency;
        HybridLaw {
            gains,
            kp: w * w,
            kd: 2.0 * position.damping_ratio * w,
            sample_time,
            in_contact: false,
            force_integral: Vector3::zeros(),
            last_joint_reference: None,
        }
    }

    /// The contact detector, with hysteresis.
    fn detect(&mut self, tip_force: &Vector3<f64>) {
        let magnitude = sqrt(tip_force[0] * tip_force[0] + tip_force[1] * tip_force[1]);
        if !self.in_contact && magnitude > self.gains.contact_threshold {
            self.in_contact = true;
            self.force_integral = Vector3::zeros();
        } else if self.in_contact && magnitude < self.gains.release_threshold {
            self.in_contact = false;
        }
    }
}

impl OuterLaw for HybridLaw {
    fn reset(&mut self) {
        self.in_contact = false;
        self.force_integral = Vector3::zeros();
        self.last_joint_reference = None;
    }

    fn command<M: Machine>(&mut self, m: &M, state: &ArmState, r: &TipReference, flags: &mut Flags) -> JointCommand {
        let (q, qd) = (&state.joint_angles, &state.joint_velocities);
        self.detect(&state.tip_force);
        flags.in_contact = self.in_contact;
        let (x, j) = (state.terms.tip, state.terms.jacobian);
        let xd = j * qd;
        let cart = state.terms.cartesian_dynamics();
        let a = r.acceleration + (r.velocity - xd) * self.kd + (r.pose - x) * self.kp;
        let mut u = cart.inertia * a + cart.coriolis * xd + cart.gravity + state.tip_force;
        // The cylinders' position reference: the tip reference on position axes, the tip's
        // own position on force axes (so that position and force loops do not fight).
        let mut target = *r;
        if self.in_contact {
            let e_f = r.force + state.tip_force;
            for i in 0..3 {
                if self.gains.force_axes[i] {
                    self.force_integral[i] += e_f[i] * self.sample_time;
                    u[i] = cart.gravity[i]
                        - r.force[i]
                        - self.gains.force_integral_gain * self.force_integral[i]
                        - self.gains.force_damping * xd[i];
                    target.pose[i] = x[i];
                    target.velocity[i] = 0.0;
                    target.acceleration[i] = 0.0;
                }
            }
        }
        let torque = j.transpose() * u;
        let position = match m.inverse_kinematics(&target.pose) {
            Ok(q_c) => q_c,
            Err(_) => {
                flags.reference_unreachable = true;
                self.last_joint_reference.unwrap_or(*q)
            }
        };
        self.last_joint_reference = Some(position);
        let (velocity, acceleration, singular_c) = joint_rates(m, &position, &target.velocity, &target.acceleration);
        flags.singular_pose |= singular_c;
        JointCommand { torque, position, velocity, acceleration }
    }
}
