//! The PC's half of the cascade (paper §5.1, §5.3): every controller sample, from the joint
//! angles, the ram forces and the axis controllers' piston velocities, the outer law
//! (impedance, position or hybrid) computes the joint torques and joint trajectory, and they
//! become one set-point per cylinder: F_r = (J⁻ᵀÃ)⁻¹u (eq. 10), y_r = f(θ_c), v_r = (dy/dθ)θ̇_c.

use nalgebra::Vector3;

use crate::arm::{ArmState, Flags, JointCommand, PoseTerms, TipReference};
use crate::axis::Setpoint;
use crate::contact_observer::ContactObserver;
use crate::gains::ControllerGains;
use crate::machine::Machine;
use crate::payload::PayloadEstimator;
use crate::weight_tare::WeightTare;

/// Moment arms smaller than this (m/rad) are not divided by.
pub const MIN_MOMENT_ARM: f64 = 1e-4;
/// The step for d(dy/dθ)/dθ by central differences, rad.
const ARM_DERIVATIVE_STEP: f64 = 1e-5;

/// d²y/dθ² of each cylinder at `q`, by central differences of the moment arms. Each
/// cylinder's length depends on its own joint only (Ã is diagonal), so one evaluation with
/// every joint moved at once gives all three differences.
fn moment_arm_slopes<M: Machine>(m: &M, q: &Vector3<f64>) -> [f64; 3] {
    let step = Vector3::repeat(ARM_DERIVATIVE_STEP);
    let (ahead, behind) = (m.moment_arms(&(q + step)), m.moment_arms(&(q - step)));
    [0, 1, 2].map(|i| (ahead[i] - behind[i]) / (2.0 * ARM_DERIVATIVE_STEP))
}

/// What the PC reads each controller sample.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ArmMeasurement {
    /// θ, rad.
    pub joint_angles: [f64; 3],
    /// F, N (load pins, or A₁P₁ − A₂P₂), averaged over the last controller sample.
    pub ram_forces: [f64; 3],
    /// v̂ from the axis controllers' observers, m/s.
    pub piston_velocities: [f64; 3],
}

/// One controller sample's decision.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ArmDecision {
    pub setpoints: [Setpoint; 3],
    pub command: JointCommand,
    /// x = L(θ) at the measured angles.
    pub tip: Vector3<f64>,
    /// θ̇ as estimated.
    pub joint_velocities: Vector3<f64>,
    /// F̂_e.
    pub tip_force: Vector3<f64>,
    /// m̂_p, kg.
    pub payload: f64,
    pub flags: Flags,
}

/// The outer law and the contact-force estimate.
#[derive(Clone, Copy, Debug)]
pub struct ArmController<L> {
    pub law: L,
    pub contact: ContactObserver,
    /// Which part of the observed load is the arm's own weight.
    pub weight: WeightTare,
    /// The bucket's payload, from what of F̂_e is weight.
    pub payload: PayloadEstimator,
}

/// An arm-level control law: from the tip reference and the arm's state, the joint torque
/// the cylinders should produce and the joint trajectory they should follow.
pub trait OuterLaw {
    fn reset(&mut self);
    fn command<M: Machine>(
        &mut self,
        m: &M,
        state: &ArmState,
        reference: &TipReference,
        flags: &mut Flags,
    ) -> JointCommand;
    /// Told after each sample whether the cylinders saturated (for anti-windup).
    fn saturation_feedback(&mut self, _saturated: bool) {}
}

impl<L: OuterLaw> ArmController<L> {
    pub fn new(law: L, gains: &ControllerGains) -> ArmController<L> {
        ArmController {
            law,
            // The contact-force estimate is as fast as the cylinders' sliding surfaces
            // (√c₁, the magnitude of the poles of eq. 37): faster, it reads the observers'
            // velocity lag as load and feeds the ram forces back on themselves.
            contact: ContactObserver::new(crate::math::sqrt(gains.hydraulic.c1.abs()), gains.sample_time),
            weight: WeightTare::new(gains.weight_tare, gains.sample_time),
            payload: PayloadEstimator::new(gains.sample_time),
        }
    }

    pub fn reset(&mut self) {
        self.law.reset();
        self.contact.reset();
        self.weight.reset();
        self.payload.reset();
    }

    /// θ̇ = v̂/(dy/dθ), with small moment arms flagged and bounded.
    fn joint_velocities(arms: &Vector3<f64>, v: &[f64; 3], flags: &mut Flags) -> ([f64; 3], Vector3<f64>) {
        let arm = [0, 1, 2].map(|i| {
            let a = arms[i];
            if a.abs() < MIN_MOMENT_ARM {
                flags.small_moment_arm[i] = true;
                MIN_MOMENT_ARM.copysign(if a == 0.0 { 1.0 } else { a })
            } else {
                a
            }
        });
        (arm, Vector3::from_fn(|i, _| v[i] / arm[i]))
    }

    /// One controller sample.
    pub fn step<M: Machine>(&mut self, m: &M, reference: &TipReference, measured: &ArmMeasurement) -> ArmDecision {
        let arms = m.moment_arms(&Vector3::from(measured.joint_angles));
        self.step_with_moment_arms(m, reference, measured, &arms)
    }

    /// [`ArmController::step`] with dy/dθ at the measured angles already evaluated (the
    /// cascade has them from the axis controllers' measurement of the same sample).
    pub fn step_with_moment_arms<M: Machine>(
        &mut self,
        m: &M,
        reference: &TipReference,
        measured: &ArmMeasurement,
        moment_arms: &Vector3<f64>,
    ) -> ArmDecision {
        let p = m.parameters();
        let mut flags = Flags::default();
        let q = Vector3::from(measured.joint_angles);
        let (arm, qd) = Self::joint_velocities(moment_arms, &measured.piston_velocities, &mut flags);
        // T̂_L from the momentum observer on the ram forces' torques ÃF, split by the weight
        // tare into the arm's weight (the law's G) and the contact load; F̂_e = J⁻ᵀ of the latter.
        let joint_torque = Vector3::from_fn(|i, _| arm[i] * measured.ram_forces[i]);
        let mut terms = PoseTerms::new(m, &q, &qd);
        let observed = self.contact.update(&terms, &qd, &joint_torque);
        let (load_torque, weight) = self.weight.split(observed, terms.gravity);
        terms.gravity = weight;
        flags.singular_pose |= terms.singular;
        let tip_force = terms.jacobian_inverse.transpose() * load_torque;
        let payload = self.payload.update(&tip_force, p.gravity);
        let state = ArmState { joint_angles: q, joint_velocities: qd, tip_force, terms };
        let command = self.law.command(m, &state, reference, &mut flags);

        // eq. 10 for the force, the cylinder map for the position.
        let mut at_command = crate::machine::Terms::default();
        m.cylinder_terms(&command.position, &mut at_command);
        let (y_c, arms_c) = (at_command.cylinder_positions, at_command.moment_arms);
        let slopes = moment_arm_slopes(m, &command.position);
        let h = &p.hydraulics;
        let setpoints = [0, 1, 2].map(|i| {
            let c = &p.cylinders[i];
            let push = c.head_area * h.supply_pressure - c.annulus_area * h.tank_pressure;
            let pull = c.annulus_area * h.supply_pressure - c.head_area * h.tank_pressure;
            let f = command.torque[i] / arm[i];
            let force = f.clamp(-pull, push);
            flags.force_saturated[i] = force != f;
            // v_r = (dy/dθ)θ̇_c, v̇_r = (dy/dθ)θ̈_c + (d²y/dθ²)θ̇_c².
            let (w, wd) = (command.velocity[i], command.acceleration[i]);
            Setpoint {
                position: y_c[i],
                velocity: arms_c[i] * w,
                acceleration: arms_c[i] * wd + slopes[i] * w * w,
                force,
            }
        });
        ArmDecision { setpoints, command, tip: state.terms.tip, joint_velocities: qd, tip_force, payload, flags }
    }
}
