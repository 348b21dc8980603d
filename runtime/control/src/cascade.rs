//! The control cascade for a three-cylinder machine, one call per sample: tip reference and
//! sensor readings in; three valve voltages and a diagnostics record out.
//!
//! ```text
//! sensors ─▶ y = f(θ), F ─▶ observers (eqs. 29–31) ─▶ v̂, F̂_L ─▶ θ̇ = v̂/(dy/dθ)
//!                                        │
//! tip reference ─▶ outer law (impedance, position or hybrid) ─▶ ÃF, θ_c
//!        ─▶ F_r = (J⁻ᵀÃ)⁻¹u (eq. 10), y_r = f(θ_c) ─▶ cylinder controllers (eqs. 32–41) ─▶ u_v
//! ```
//!
//! The outer law is the only part that differs between the paper's impedance controller
//! and the baselines, so the simulator can swap them and compare like with like.

use nalgebra::Vector3;

use crate::arm::{ArmState, Flags, JointCommand, TipReference, guarded_inverse};
use crate::contact_observer::ContactObserver;
use crate::cylinder_control::{CylinderCommand, CylinderController, CylinderReference, CylinderState};
use crate::gains::ControllerGains;
use crate::hybrid::HybridLaw;
use crate::impedance::ImpedanceLaw;
use crate::machine::Machine;
use crate::observer::Observer;
use crate::position::PositionLaw;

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

/// One sample of sensor readings, SI.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sensors {
    /// θ₂, θ₃, θ₄ from the joint encoders, rad.
    pub joint_angles: [f64; 3],
    /// Ram forces from the load pins, N (used for cylinders that have one).
    pub ram_forces: [f64; 3],
    /// P₁, Pa.
    pub head_pressures: [f64; 3],
    /// P₂, Pa.
    pub rod_pressures: [f64; 3],
}

/// Everything the cascade computed on the way, for logs, plots and the watchdog.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Diagnostics {
    /// x = L(θ).
    pub tip: Vector3<f64>,
    /// F̂_e.
    pub tip_force: Vector3<f64>,
    /// θ̇ as estimated.
    pub joint_velocities: Vector3<f64>,
    /// What the outer law asked of the joints.
    pub joint_command: JointCommand,
    /// Per cylinder: its references, its state (measured and estimated) and its command.
    pub references: [CylinderReference; 3],
    pub states: [CylinderState; 3],
    pub commands: [CylinderCommand; 3],
    pub flags: Flags,
}

/// The result of one sample.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Output {
    /// u_v per cylinder, V, always finite and inside each valve's range.
    pub valve_voltages: [f64; 3],
    pub diagnostics: Diagnostics,
}

/// The reflected equivalent mass is kept within this factor range of the spec's moving mass.
const MASS_RANGE: (f64, f64) = (0.05, 50.0);
/// Moment arms smaller than this (m/rad) are not divided by.
const MIN_MOMENT_ARM: f64 = 1e-4;
/// The step for d(dy/dθ)/dθ by central differences, rad.
const ARM_DERIVATIVE_STEP: f64 = 1e-5;

/// What the outer law decided at its last sample, held (and extrapolated) by the axis loops
/// until its next.
#[derive(Clone, Copy, Debug, PartialEq)]
struct OuterDecision {
    command: JointCommand,
    references: [CylinderReference; 3],
    tip_force: Vector3<f64>,
    flags: Flags,
}

/// The cascade: one outer law, three observers, three cylinder controllers.
///
/// Two rates, as on the paper's machine (§5.1): the outer law runs every controller sample
/// (the PC, 10 ms), the observers and cylinder controllers every axis sample (the digital
/// axis controllers). [`Cascade::step`] is called once per axis sample; between outer
/// samples the cylinder references are extrapolated from their rates.
#[derive(Clone, Copy, Debug)]
pub struct Cascade<L> {
    pub law: L,
    pub observers: [Observer; 3],
    pub cylinders: [CylinderController; 3],
    pub contact: ContactObserver,
    sample_time: f64,
    axis_sample_time: f64,
    /// Axis samples per outer sample.
    outer_period: u32,
    axis_samples: u32,
    decision: Option<OuterDecision>,
}

/// The paper's controller.
pub type ImpedanceCascade = Cascade<ImpedanceLaw>;
/// Baseline (a).
pub type PositionCascade = Cascade<PositionLaw>;
/// Baseline (b).
pub type HybridCascade = Cascade<HybridLaw>;

impl<L: OuterLaw> Cascade<L> {
    pub fn with_law<M: Machine>(m: &M, gains: &ControllerGains, law: L) -> Self {
        let p = m.parameters();
        let ta = gains.axis_sample_time;
        let ratio = gains.sample_time / ta;
        let outer_period = if ratio.is_finite() && ratio >= 1.0 { crate::math::round(ratio) as u32 } else { 1 };
        Cascade {
            law,
            observers: [0, 1, 2].map(|i| Observer::new(gains.observer, p.cylinders[i].moving_mass, ta)),
            cylinders: [0, 1, 2].map(|i| CylinderController::new(p.cylinders[i], p.hydraulics, &gains.hydraulic, ta)),
            // The contact-force estimate is as fast as the cylinders' sliding surfaces
            // (√c₁, the magnitude of the poles of eq. 37): faster, it reads the observers'
            // velocity lag as load and feeds the ram forces back on themselves.
            contact: ContactObserver::new(crate::math::sqrt(gains.hydraulic.c1.abs()), ta),
            sample_time: gains.sample_time,
            axis_sample_time: ta,
            outer_period,
            axis_samples: 0,
            decision: None,
        }
    }

    /// Axis samples per controller sample.
    pub fn outer_period(&self) -> u32 {
        self.outer_period
    }

    /// The axis sample time, s: how often [`Cascade::step`] is to be called.
    pub fn axis_sample_time(&self) -> f64 {
        self.axis_sample_time
    }

    /// Forgets all state: the next sample starts the observers from its measurements.
    pub fn reset(&mut self) {
        self.law.reset();
        self.contact.reset();
        self.decision = None;
        self.axis_samples = 0;
    }

    /// The valves' safe state.
    fn safe_output(tip: Vector3<f64>, flags: Flags) -> Output {
        let zero = Vector3::zeros();
        Output {
            valve_voltages: [0.0; 3],
            diagnostics: Diagnostics {
                tip,
                tip_force: zero,
                joint_velocities: zero,
                joint_command: JointCommand { torque: zero, position: zero, velocity: zero, acceleration: zero },
                references: [CylinderReference::default(); 3],
                states: [CylinderState::default(); 3],
                commands: [CylinderCommand::default(); 3],
                flags,
            },
        }
    }

    /// One axis sample: the outer law runs on every `outer_period`-th call.
    pub fn step<M: Machine>(&mut self, m: &M, reference: &TipReference, sensors: &Sensors) -> Output {
        let p = *m.parameters();
        let mut flags = Flags::default();
        let readings = sensors.joint_angles.iter().chain(&sensors.head_pressures).chain(&sensors.rod_pressures);
        let forces_needed = (0..3).filter(|i| p.cylinders[*i].load_pin).map(|i| sensors.ram_forces[i]);
        let refs =
            reference.pose.iter().chain(&reference.velocity).chain(&reference.acceleration).chain(&reference.force);
        if !readings.copied().chain(forces_needed).chain(refs.copied()).all(f64::is_finite) {
            flags.invalid_sensor = true;
            return Self::safe_output(Vector3::zeros(), flags);
        }
        let q = Vector3::from(sensors.joint_angles);
        let y = m.cylinder_positions(&q);
        let arms = m.moment_arms(&q);
        // F from the load pin, or from the chamber pressures (eq. 27).
        let force: [f64; 3] = [0, 1, 2].map(|i| {
            let c = &p.cylinders[i];
            if c.load_pin {
                sensors.ram_forces[i]
            } else {
                c.head_area * sensors.head_pressures[i] - c.annulus_area * sensors.rod_pressures[i]
            }
        });
        if self.decision.is_none() {
            for i in 0..3 {
                self.observers[i].reset(y[i], force[i]);
            }
        }
        // M of eq. 25 is the arm's inertia reflected through the moment arm, D_ii/(dy/dθ)²,
        // which changes twentyfold over the bucket's range; the spec's moving mass bounds it.
        let d = m.inertia_matrix(&q);
        for i in 0..3 {
            let nominal = p.cylinders[i].moving_mass;
            let reflected = d[(i, i)] / (arms[i] * arms[i]).max(f64::MIN_POSITIVE);
            let mass = reflected.clamp(MASS_RANGE.0 * nominal, MASS_RANGE.1 * nominal);
            self.observers[i].set_mass(mass);
            self.cylinders[i].set_moving_mass(mass);
            self.observers[i].update(y[i], force[i]);
        }
        let safe_arm = |i: usize, a: f64, flags: &mut Flags| {
            if a.abs() < MIN_MOMENT_ARM {
                flags.small_moment_arm[i] = true;
                MIN_MOMENT_ARM.copysign(if a == 0.0 { 1.0 } else { a })
            } else {
                a
            }
        };
        let arm = [0, 1, 2].map(|i| safe_arm(i, arms[i], &mut flags));
        let qd = Vector3::from_fn(|i, _| self.observers[i].velocity / arm[i]);
        // T̂_L from the momentum observer on the ram forces' torques ÃF, every axis sample.
        let joint_torque = Vector3::from_fn(|i, _| arm[i] * force[i]);
        let load_torque = self.contact.update(m, &q, &qd, &joint_torque);

        let outer_due = self.decision.is_none() || self.axis_samples.is_multiple_of(self.outer_period);
        self.axis_samples = self.axis_samples.wrapping_add(1);
        let decision = match (outer_due, self.decision) {
            (false, Some(mut held)) => {
                // Between outer samples: the references move on at their rates.
                let ta = self.axis_sample_time;
                for r in held.references.iter_mut() {
                    r.position += ta * (r.velocity + 0.5 * ta * r.acceleration);
                    r.velocity += ta * r.acceleration;
                    r.force += ta * r.force_rate;
                }
                held
            }
            _ => self.outer_sample(m, reference, &q, &qd, &load_torque, &arm, flags),
        };
        self.decision = Some(decision);
        flags.singular_pose |= decision.flags.singular_pose;
        flags.reference_unreachable |= decision.flags.reference_unreachable;
        flags.force_saturated = decision.flags.force_saturated;
        flags.in_contact = decision.flags.in_contact;
        for i in 0..3 {
            flags.small_moment_arm[i] |= decision.flags.small_moment_arm[i];
        }

        let mut states = [CylinderState::default(); 3];
        let mut commands = [CylinderCommand::default(); 3];
        let mut voltages = [0.0; 3];
        for i in 0..3 {
            states[i] = CylinderState {
                position: y[i],
                force: force[i],
                head_pressure: sensors.head_pressures[i],
                rod_pressure: sensors.rod_pressures[i],
                velocity: self.observers[i].velocity,
                load_force: self.observers[i].load_force,
            };
            commands[i] = self.cylinders[i].control(&decision.references[i], &states[i]);
            voltages[i] = commands[i].voltage;
            flags.valve_saturated[i] = commands[i].saturated;
        }
        let saturated = flags.force_saturated.iter().chain(&flags.valve_saturated).any(|s| *s);
        self.law.saturation_feedback(saturated);
        Output {
            valve_voltages: voltages,
            diagnostics: Diagnostics {
                tip: m.tip_pose(&q),
                tip_force: decision.tip_force,
                joint_velocities: qd,
                joint_command: decision.command,
                references: decision.references,
                states,
                commands,
                flags,
            },
        }
    }

    /// The outer law's sample: the joint command and the cylinder references it implies.
    #[allow(clippy::too_many_arguments)]
    fn outer_sample<M: Machine>(
        &mut self,
        m: &M,
        reference: &TipReference,
        q: &Vector3<f64>,
        qd: &Vector3<f64>,
        load_torque: &Vector3<f64>,
        arm: &[f64; 3],
        mut flags: Flags,
    ) -> OuterDecision {
        let p = *m.parameters();
        // F̂_e = J⁻ᵀT̂_L.
        let (j_inv, singular) = guarded_inverse(&m.jacobian(q));
        flags.singular_pose |= singular;
        let tip_force = j_inv.transpose() * load_torque;
        let state = ArmState { joint_angles: *q, joint_velocities: *qd, tip_force };
        let command = self.law.command(m, &state, reference, &mut flags);

        // Cylinder references: eq. 10 for the force, the cylinder map for the position.
        let y_c = m.cylinder_positions(&command.position);
        let arms_c = m.moment_arms(&command.position);
        let h = &p.hydraulics;
        let mut force_ref = [0.0; 3];
        for i in 0..3 {
            let c = &p.cylinders[i];
            let push = c.head_area * h.supply_pressure - c.annulus_area * h.tank_pressure;
            let pull = c.annulus_area * h.supply_pressure - c.head_area * h.tank_pressure;
            let f = command.torque[i] / arm[i];
            force_ref[i] = f.clamp(-pull, push);
            flags.force_saturated[i] = force_ref[i] != f;
        }
        // The force reference ramps from where it stands to the new value over the coming
        // outer sample (a first-order hold, one sample late): extrapolating the last step
        // instead would double every alternation of the outer law's output.
        let previous = match self.decision {
            Some(d) => d.references.map(|r| r.force),
            None => force_ref,
        };
        let mut references = [CylinderReference::default(); 3];
        for i in 0..3 {
            let mut ahead = command.position;
            ahead[i] += ARM_DERIVATIVE_STEP;
            let mut behind = command.position;
            behind[i] -= ARM_DERIVATIVE_STEP;
            let arm_slope = (m.moment_arms(&ahead)[i] - m.moment_arms(&behind)[i]) / (2.0 * ARM_DERIVATIVE_STEP);
            let (w, wd) = (command.velocity[i], command.acceleration[i]);
            references[i] = CylinderReference {
                position: y_c[i],
                // v_r = (dy/dθ)θ̇_c, v̇_r = (dy/dθ)θ̈_c + (d²y/dθ²)θ̇_c².
                velocity: arms_c[i] * w,
                acceleration: arms_c[i] * wd + arm_slope * w * w,
                force: previous[i],
                force_rate: (force_ref[i] - previous[i]) / self.sample_time,
            };
        }
        OuterDecision { command, references, tip_force, flags }
    }
}

impl ImpedanceCascade {
    /// The paper's controller for machine `m`; `None` if the impedance matrices cannot be
    /// inverted (ruled out for a validated spec).
    pub fn impedance<M: Machine>(m: &M, gains: &ControllerGains) -> Option<Self> {
        let law = ImpedanceLaw::new(gains.impedance, gains.sample_time)?;
        Some(Cascade::with_law(m, gains, law))
    }
}

impl PositionCascade {
    pub fn position<M: Machine>(m: &M, gains: &ControllerGains) -> Self {
        Cascade::with_law(m, gains, PositionLaw::new(gains.position))
    }
}

impl HybridCascade {
    pub fn hybrid<M: Machine>(m: &M, gains: &ControllerGains) -> Self {
        Cascade::with_law(m, gains, HybridLaw::new(gains.hybrid, gains.position, gains.sample_time))
    }
}
