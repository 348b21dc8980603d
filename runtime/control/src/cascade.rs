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

use crate::arm::{Flags, JointCommand, TipReference};
pub use crate::arm_controller::OuterLaw;
use crate::arm_controller::{ArmController, ArmDecision, ArmMeasurement};
use crate::axis::{AxisControllers, AxisOutput};

use crate::gains::ControllerGains;
use crate::hybrid::HybridLaw;
use crate::impedance::ImpedanceLaw;
use crate::machine::Machine;
use crate::position::PositionLaw;

/// Which outer law runs: the paper's impedance law or one of the baselines it is judged
/// against.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ControllerKind {
    Impedance,
    Position,
    Hybrid,
}

impl ControllerKind {
    pub const ALL: [ControllerKind; 3] = [ControllerKind::Impedance, ControllerKind::Position, ControllerKind::Hybrid];

    pub fn name(self) -> &'static str {
        match self {
            ControllerKind::Impedance => "impedance",
            ControllerKind::Position => "position",
            ControllerKind::Hybrid => "hybrid",
        }
    }

    pub fn parse(s: &str) -> Option<ControllerKind> {
        ControllerKind::ALL.into_iter().find(|k| k.name() == s)
    }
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
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Diagnostics {
    /// x = L(θ) at the last outer-law sample's measured angles.
    pub tip: Vector3<f64>,
    /// F̂_e.
    pub tip_force: Vector3<f64>,
    /// m̂_p, kg (meaningful with the bucket out of the soil).
    pub payload: f64,
    /// θ̇ as estimated.
    pub joint_velocities: Vector3<f64>,
    /// What the outer law asked of the joints.
    pub joint_command: JointCommand,
    /// Per cylinder: its references, its state (measured and estimated), its command and
    /// valve voltage, as the axis controllers wrote them.
    pub axes: AxisOutput,
    pub flags: Flags,
}

/// The result of one sample (the default is the valves' safe state, with no flag).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Output {
    /// u_v per cylinder, V, always finite and inside each valve's range.
    pub valve_voltages: [f64; 3],
    pub diagnostics: Diagnostics,
}

/// The cascade: the PC's arm controller and the three axis controllers in one process.
///
/// Two rates, as on the paper's machine (§5.1): the outer law runs every controller sample
/// (the PC, 10 ms), the observers and cylinder controllers every axis sample (the digital
/// axis controllers). [`Cascade::step`] is called once per axis sample. Over CAN the two
/// halves run on either side of the bus, exchanging exactly the [`ArmMeasurement`]s and
/// [`Setpoint`]s passed here.
#[derive(Clone, Copy, Debug)]
pub struct Cascade<L> {
    pub arm: ArmController<L>,
    pub axes: AxisControllers,
    /// Axis samples per controller sample.
    outer_period: u32,
    axis_samples: u32,
    last: Option<ArmDecision>,
}

/// The paper's controller.
pub type ImpedanceCascade = Cascade<ImpedanceLaw>;
/// Baseline (a).
pub type PositionCascade = Cascade<PositionLaw>;
/// Baseline (b).
pub type HybridCascade = Cascade<HybridLaw>;

impl<L: OuterLaw> Cascade<L> {
    pub fn with_law<M: Machine>(m: &M, gains: &ControllerGains, law: L) -> Self {
        let ratio = gains.sample_time / gains.axis_sample_time;
        let outer_period = if ratio.is_finite() && ratio >= 1.0 { crate::math::round(ratio) as u32 } else { 1 };
        Cascade {
            arm: ArmController::new(law, gains),
            axes: AxisControllers::new(m, gains),
            outer_period,
            axis_samples: 0,
            last: None,
        }
    }

    /// Axis samples per controller sample.
    pub fn outer_period(&self) -> u32 {
        self.outer_period
    }

    /// The axis sample time, s: how often [`Cascade::step`] is to be called.
    pub fn axis_sample_time(&self) -> f64 {
        self.axes.sample_time()
    }

    /// Forgets all state: the next sample starts the observers from its measurements.
    pub fn reset(&mut self) {
        self.arm.reset();
        self.axes.reset();
        self.axis_samples = 0;
        self.last = None;
    }

    /// The valves' safe state.
    fn safe_output(flags: Flags) -> Output {
        Output { diagnostics: Diagnostics { flags, ..Diagnostics::default() }, ..Output::default() }
    }

    /// One axis sample: the arm controller runs on every `outer_period`-th call.
    pub fn step<M: Machine>(&mut self, m: &M, reference: &TipReference, sensors: &Sensors) -> Output {
        let mut out = Output::default();
        self.step_into(m, reference, sensors, &mut out);
        out
    }

    /// [`Cascade::step`], writing into the caller's `out` (a loop keeps one: returned by
    /// value, the 616-byte output was copied on its way out, a twentieth of a simulated
    /// sample). Every field of `out` is written.
    pub fn step_into<M: Machine>(&mut self, m: &M, reference: &TipReference, sensors: &Sensors, out: &mut Output) {
        let p = m.parameters();
        // Every value tested, without a branch between the tests (`math::all_finite`): as one
        // chain of seven iterators this check took about 400 instructions a sample, nearly as
        // much as the three observers.
        let finite = crate::math::all_finite;
        let forces_finite =
            (0..3).fold(true, |ok, i| ok & (!p.cylinders[i].load_pin | sensors.ram_forces[i].is_finite()));
        let readings_finite = finite(&sensors.joint_angles)
            & finite(&sensors.head_pressures)
            & finite(&sensors.rod_pressures)
            & forces_finite;
        let reference_finite = finite(reference.pose.as_slice())
            & finite(reference.velocity.as_slice())
            & finite(reference.acceleration.as_slice())
            & finite(reference.force.as_slice());
        if !(readings_finite && reference_finite) {
            *out = Self::safe_output(Flags { invalid_sensor: true, ..Flags::default() });
            return;
        }
        let measured = self.axes.observe(m, sensors);
        let outer_due = self.last.is_none() || self.axis_samples.is_multiple_of(self.outer_period);
        self.axis_samples = self.axis_samples.wrapping_add(1);
        if outer_due {
            let arm_measured = ArmMeasurement {
                joint_angles: sensors.joint_angles,
                ram_forces: self.axes.take_mean_forces(),
                piston_velocities: self.axes.velocities(),
            };
            // The moment arms at these very angles, from the axis controllers' measurement
            // (the PC of the CAN split evaluates its own).
            let arms = Vector3::from(measured.moment_arms);
            let decision = self.arm.step_with_moment_arms(m, reference, &arm_measured, &arms);
            self.axes.set_setpoints(&decision.setpoints);
            self.last = Some(decision);
        }
        let d = &mut out.diagnostics;
        self.axes.control(sensors, &mut d.axes);
        out.valve_voltages = d.axes.voltages;
        let Some(decision) = &self.last else {
            *out = Self::safe_output(Flags::default());
            return;
        };
        let mut flags = decision.flags;
        for i in 0..3 {
            flags.valve_saturated[i] = d.axes.commands[i].saturated;
        }
        let saturated = flags.force_saturated.iter().any(|s| *s) || flags.valve_saturated.iter().any(|s| *s);
        self.arm.law.saturation_feedback(saturated);
        d.tip = decision.tip;
        d.tip_force = decision.tip_force;
        d.payload = decision.payload;
        d.joint_velocities = decision.joint_velocities;
        d.joint_command = decision.command;
        d.flags = flags;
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
