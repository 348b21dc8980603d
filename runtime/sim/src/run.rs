//! A closed-loop run: every sample, the sensors are read, the controller computes three
//! valve voltages, and the plant advances one sample time with them held.

use excavator_control::cascade::Output;
use excavator_control::{
    Cascade, ControllerGains, HybridCascade, ImpedanceCascade, Machine, PositionCascade, Sensors, TipReference, Vector3,
};

use crate::plant::{Contact, Plant, PlantError};
use crate::rng::Rng;
use crate::sensors::SensorModel;
use crate::tasks::{Phase, Task};

pub use excavator_control::ControllerKind;

/// One of the three cascades (each a few kilobytes of fixed-size state, kept inline so that
/// a run allocates nothing per step).
#[derive(Clone, Debug)]
#[allow(clippy::large_enum_variant)]
pub enum Controller {
    Impedance(ImpedanceCascade),
    Position(PositionCascade),
    Hybrid(HybridCascade),
}

impl Controller {
    pub fn new<M: Machine>(kind: ControllerKind, m: &M, gains: &ControllerGains) -> Option<Controller> {
        Some(match kind {
            ControllerKind::Impedance => Controller::Impedance(Cascade::impedance(m, gains)?),
            ControllerKind::Position => Controller::Position(Cascade::position(m, gains)),
            ControllerKind::Hybrid => Controller::Hybrid(Cascade::hybrid(m, gains)),
        })
    }

    pub fn step<M: Machine>(&mut self, m: &M, r: &TipReference, s: &excavator_control::Sensors) -> Output {
        let mut out = Output::default();
        self.step_into(m, r, s, &mut out);
        out
    }

    /// [`Controller::step`] into the caller's output (see [`Cascade::step_into`]).
    pub fn step_into<M: Machine>(&mut self, m: &M, r: &TipReference, s: &excavator_control::Sensors, out: &mut Output) {
        match self {
            Controller::Impedance(c) => c.step_into(m, r, s, out),
            Controller::Position(c) => c.step_into(m, r, s, out),
            Controller::Hybrid(c) => c.step_into(m, r, s, out),
        }
    }

    /// The impedance law's sliding variables s (eq. 14), zero for the baselines.
    #[inline]
    pub fn impedance_sliding(&self) -> Vector3<f64> {
        match self {
            Controller::Impedance(c) => c.arm.law.sliding,
            _ => Vector3::zeros(),
        }
    }

    pub fn kind(&self) -> ControllerKind {
        match self {
            Controller::Impedance(_) => ControllerKind::Impedance,
            Controller::Position(_) => ControllerKind::Position,
            Controller::Hybrid(_) => ControllerKind::Hybrid,
        }
    }
}

/// One recorded sample: the plant's state and what the controller decided (the parts of
/// its diagnostics the reports use, 170 of their 616 bytes: a run records 12 000 samples).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sample {
    pub time: f64,
    pub phase: Phase,
    pub reference: TipReference,
    /// The tip's true pose.
    pub tip: Vector3<f64>,
    pub joint_angles: Vector3<f64>,
    pub joint_velocities: Vector3<f64>,
    /// The controller's joint reference θ_c.
    pub joint_reference: Vector3<f64>,
    pub cylinder_positions: Vector3<f64>,
    pub cylinder_velocities: Vector3<f64>,
    /// The rod forces (what the load pins measure, before noise), N.
    pub ram_forces: [f64; 3],
    /// u_v, V, as sent to the valves.
    pub valve_voltages: [f64; 3],
    /// The cylinder controller's command was clipped to the valve's range.
    pub valve_saturated: [bool; 3],
    /// The axis controllers' references y_r, m, and F_r, N.
    pub cylinder_references: [f64; 3],
    pub ram_force_references: [f64; 3],
    /// The observers' v̂, m/s, and F̂_L, N (eqs. 29–31).
    pub velocity_estimates: [f64; 3],
    pub load_force_estimates: [f64; 3],
    /// The cylinder controllers' sliding surfaces S, m/s² (eq. 36, mass-normalised).
    pub cylinder_surfaces: [f64; 3],
    /// The outer law's F̂_e.
    pub tip_force_estimate: Vector3<f64>,
    pub sliding: Vector3<f64>,
    pub head_pressures: [f64; 3],
    pub rod_pressures: [f64; 3],
    /// What the sensors read this sample (quantised angles, noisy forces and pressures):
    /// the controller's inputs, and what identification from a log has to work with.
    pub readings: Sensors,
    pub contact: Contact,
    pub payload: f64,
    /// The controller's m̂_p, kg.
    pub payload_estimate: f64,
    pub supply_energy: f64,
}

/// Everything a run produced.
#[derive(Clone, Debug)]
pub struct Recording {
    pub controller: ControllerKind,
    pub task: &'static str,
    /// One sample per axis sample.
    pub samples: Vec<Sample>,
    /// The axis sample time (the recording's step), s.
    pub sample_time: f64,
    /// The controller's (outer law's) sample time, s.
    pub controller_sample_time: f64,
    pub plant_step: f64,
}

/// Runs `task` for `duration` seconds. The sensors are read and the controller stepped
/// every axis sample; the outer law runs inside the controller at its own sample time.
#[allow(clippy::too_many_arguments)]
pub fn run<C: Machine, P: Machine>(
    controller_machine: &C,
    controller: &mut Controller,
    plant: &mut Plant<P>,
    task: &Task,
    sensors: &SensorModel,
    gains: &ControllerGains,
    duration: f64,
    seed: u64,
    mut progress: impl FnMut(f64),
) -> Result<Recording, PlantError> {
    let mut rng = Rng::new(seed);
    let sample_time = gains.axis_sample_time;
    let n = (duration / sample_time).round() as usize;
    // Reserved once for the whole run: the loop allocates nothing after this.
    let mut samples = Vec::with_capacity(n);
    let mut output = Output::default();
    for k in 0..n {
        let time = k as f64 * sample_time;
        let (mut reference, phase) = task.reference(time);
        if controller.kind() == ControllerKind::Hybrid && phase == Phase::Digging {
            reference.force = task.contact_force;
        }
        let ram_forces = plant.rod_forces();
        let readings = sensors.read_with_forces(plant, &ram_forces, &mut rng);
        controller.step_into(controller_machine, &reference, &readings, &mut output);
        let d = &output.diagnostics;
        samples.push(Sample {
            time,
            phase,
            reference,
            tip: plant.tip(),
            joint_angles: plant.state.q,
            joint_velocities: plant.state.qd,
            joint_reference: d.joint_command.position,
            cylinder_positions: plant.cylinder_positions(),
            cylinder_velocities: plant.cylinder_velocities(),
            ram_forces,
            valve_voltages: output.valve_voltages,
            valve_saturated: d.flags.valve_saturated,
            cylinder_references: d.axes.references.map(|r| r.position),
            ram_force_references: d.axes.references.map(|r| r.force),
            velocity_estimates: d.axes.states.map(|x| x.velocity),
            load_force_estimates: d.axes.states.map(|x| x.load_force),
            cylinder_surfaces: d.axes.commands.map(|c| c.surface),
            tip_force_estimate: d.tip_force,
            sliding: controller.impedance_sliding(),
            head_pressures: plant.state.p1,
            rod_pressures: plant.state.p2,
            readings,
            contact: plant.contact(),
            payload: plant.state.payload,
            payload_estimate: d.payload,
            supply_energy: plant.energy.supply - plant.energy.tank,
        });
        plant.advance(&output.valve_voltages, sample_time)?;
        if phase == Phase::Dumping {
            plant.dump(sample_time);
        }
        if k % 1000 == 0 {
            progress(time / duration);
        }
    }
    Ok(Recording {
        controller: controller.kind(),
        task: task.name,
        samples,
        sample_time,
        controller_sample_time: gains.sample_time,
        plant_step: plant.steps_in(sample_time).1,
    })
}
