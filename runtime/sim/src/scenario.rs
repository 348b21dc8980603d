//! A simulation from a spec: the plant built from (a perturbed copy of) the spec, the
//! task planned for the machine, the soil, the sensors, and the controller of any
//! [`Machine`] — the generated code of a built-in machine, or the reference model of the
//! spec itself.

use excavator_control::{ControllerGains, Machine, Vector3};
use excavator_model::ReferenceModel;
use excavator_spec::ir::MachineSpec;

use crate::plant::{BucketGeometry, Plant, PlantConfig, PlantError};
use crate::run::{Controller, ControllerKind, Recording, run};
use crate::sensors::SensorModel;
use crate::soil::Soil;
use crate::tasks::{self, Task, TaskError};

/// Relative changes of the plant's parameters against the controller's spec (0.2 = +20 %),
/// to test the robustness the paper claims (its assumptions A1–A3: the controller knows
/// the model only approximately).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Perturbation {
    /// Link masses and the cylinders' equivalent moving masses.
    pub mass: f64,
    /// Link pitch inertias about their centres of mass.
    pub inertia: f64,
    /// Coulomb, breakaway and viscous friction of every cylinder.
    pub friction: f64,
    /// The oil's effective bulk modulus β_e.
    pub bulk_modulus: f64,
    /// Every servovalve's flow gain K.
    pub valve_gain: f64,
}

/// The largest change `--perturb` makes, %: robustness runs change parameters by tens of
/// per cent (docs/results.md's worst case is ±50 %).
pub const MAX_PERTURBATION_PERCENT: f64 = 1000.0;

/// The names `Perturbation::parse` accepts.
pub const PERTURBATION_NAMES: &[&str] = &["mass", "inertia", "friction", "bulk-modulus", "valve-gain"];

impl Perturbation {
    /// Parses `name=±N%` items separated by commas, e.g. `mass=+20%,valve-gain=-10%`.
    pub fn parse(text: &str) -> Result<Perturbation, String> {
        let mut p = Perturbation::default();
        for item in text.split(',').map(str::trim).filter(|s| !s.is_empty()) {
            let (name, value) =
                item.split_once('=').ok_or_else(|| format!("{item:?}: expected name=percent, e.g. mass=+20%"))?;
            let number = value
                .trim()
                .strip_suffix('%')
                .ok_or_else(|| format!("{item:?}: the change must be a percentage, e.g. {}=+20%", name.trim()))?;
            let percent: f64 = number.trim().parse().map_err(|_| format!("{item:?}: {number:?} is not a number"))?;
            // Above +1000 % (the parameter × 11) the plant is another machine, not a
            // perturbed one, and ×1e300 overflows its dynamics into a "singular inertia".
            if !percent.is_finite() || percent <= -100.0 || percent > MAX_PERTURBATION_PERCENT {
                return Err(format!(
                    "{item:?}: a change must be finite, above -100 % and at most +{} %",
                    excavator_spec::fmt::number(MAX_PERTURBATION_PERCENT)
                ));
            }
            let slot = match name.trim() {
                "mass" => &mut p.mass,
                "inertia" => &mut p.inertia,
                "friction" => &mut p.friction,
                "bulk-modulus" => &mut p.bulk_modulus,
                "valve-gain" => &mut p.valve_gain,
                other => {
                    return Err(format!(
                        "{other:?} is not a perturbable parameter (they are {})",
                        PERTURBATION_NAMES.join(", ")
                    ));
                }
            };
            *slot = percent / 100.0;
        }
        Ok(p)
    }

    pub fn is_none(&self) -> bool {
        *self == Perturbation::default()
    }

    /// The spec with its parameters changed.
    pub fn apply(&self, spec: &MachineSpec) -> MachineSpec {
        let mut s = spec.clone();
        for link in &mut s.linkage.links {
            link.mass *= 1.0 + self.mass;
            link.pitch_inertia *= 1.0 + self.inertia;
        }
        for c in &mut s.cylinders {
            c.moving_mass *= 1.0 + self.mass;
            c.friction.coulomb *= 1.0 + self.friction;
            c.friction.breakaway *= 1.0 + self.friction;
            c.friction.viscous *= 1.0 + self.friction;
            c.valve.flow_gain *= 1.0 + self.valve_gain;
        }
        s.hydraulics.bulk_modulus *= 1.0 + self.bulk_modulus;
        s
    }
}

impl std::fmt::Display for Perturbation {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        if self.is_none() {
            return write!(f, "none");
        }
        let items = [
            ("mass", self.mass),
            ("inertia", self.inertia),
            ("friction", self.friction),
            ("bulk-modulus", self.bulk_modulus),
            ("valve-gain", self.valve_gain),
        ];
        let parts: Vec<String> =
            items.iter().filter(|(_, v)| *v != 0.0).map(|(n, v)| format!("{n}={:+}%", v * 100.0)).collect();
        write!(f, "{}", parts.join(","))
    }
}

/// Everything a run is made of besides the machine.
#[derive(Clone, Debug, PartialEq)]
pub struct Scenario {
    /// One of [`tasks::TASKS`].
    pub task: String,
    pub controller: ControllerKind,
    /// The soil below the ground, or none (the ground is then not there at all).
    pub soil: Option<Soil>,
    /// The run's length, s; `None` is the task's own length.
    pub duration: Option<f64>,
    /// Seeds the sensor noise.
    pub seed: u64,
    pub sensors: SensorModel,
    pub perturbation: Perturbation,
    /// The plant's integration step, s; `None` is [`Plant::stable_step`] over the joint box.
    pub plant_step: Option<f64>,
    /// The plant's own spec when it is not the controller's (a `plant.yaml`, or the real
    /// machine's best description), perturbed in turn by `perturbation`.
    pub plant: Option<Box<MachineSpec>>,
}

impl Default for Scenario {
    /// The paper's experiment: digging sandy loam under impedance control.
    fn default() -> Self {
        Scenario {
            task: "dig".into(),
            controller: ControllerKind::Impedance,
            soil: crate::soil::preset("sandy-loam"),
            duration: None,
            seed: 1,
            sensors: SensorModel::default(),
            perturbation: Perturbation::default(),
            plant_step: None,
            plant: None,
        }
    }
}

/// Why a scenario could not run.
#[derive(Clone, Debug, PartialEq)]
pub enum ScenarioError {
    Task(TaskError),
    Plant(PlantError),
    /// The controller cannot be built from the spec's gains.
    Controller(String),
    /// The duration or the plant step is not a positive finite number.
    Settings(String),
}

impl std::fmt::Display for ScenarioError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ScenarioError::Task(e) => write!(f, "{e}"),
            ScenarioError::Plant(e) => write!(f, "{e}"),
            ScenarioError::Controller(m) | ScenarioError::Settings(m) => write!(f, "{m}"),
        }
    }
}

impl std::error::Error for ScenarioError {}

/// The most a run may record, bytes: a recording is kept in memory whole (for the
/// reports, which look back over it), and one that cannot be allocated would abort the
/// process instead of saying why.
pub const MAX_RECORDING_BYTES: usize = 4 << 30;

/// A run shorter than half an axis sample would take no sample at all.
fn takes_a_sample(duration: f64, sample_time: f64) -> Result<(), ScenarioError> {
    if (duration / sample_time).round() >= 1.0 {
        return Ok(());
    }
    Err(ScenarioError::Settings(format!(
        "the duration of {duration} s is shorter than half the {sample_time} s axis sample time: the run would take \
         no axis sample"
    )))
}

/// Whether the recording of a run of `duration` s, one `T` every `sample_time` s, fits in
/// [`MAX_RECORDING_BYTES`]: [`simulate`] (its [`crate::run::Sample`]s) and the CAN crate's
/// software-in-the-loop run (its own samples) ask before they record; a real-time run,
/// which records nothing in memory, does not.
pub fn recording_fits<T>(duration: f64, sample_time: f64) -> Result<(), ScenarioError> {
    let bytes_per_sample = std::mem::size_of::<T>();
    let samples = duration / sample_time;
    let limit = (MAX_RECORDING_BYTES / bytes_per_sample) as f64;
    if samples <= limit {
        return Ok(());
    }
    let gib = |bytes: f64| bytes / f64::from(1u32 << 30);
    // Four digits, in exponent form when large: a duration of 1e300 s is "1e300 s", not 300
    // digits (and its samples and GiB with it).
    let n = excavator_spec::fmt::number;
    Err(ScenarioError::Settings(format!(
        "the duration of {} s would record {} samples of {bytes_per_sample} bytes ({} GiB) at \
         the {} s axis sample time; a run records at most {} s ({} GiB)",
        n(duration),
        n(samples.round()),
        n(gib(samples * bytes_per_sample as f64)),
        n(sample_time),
        n((limit * sample_time).floor()),
        n(gib(MAX_RECORDING_BYTES as f64)),
    )))
}

/// A scenario made concrete for one machine, ready to run; `P` is the model the plant's
/// rigid-body terms come from.
pub struct Prepared<P = ReferenceModel> {
    pub task: Task,
    pub plant: Plant<P>,
    pub controller: Controller,
    pub gains: ControllerGains,
    pub duration: f64,
}

/// |boom| + |arm| + |tip|: the radius the task planner searches, m.
fn reach(model: &ReferenceModel) -> f64 {
    model.chain.origin[1].norm() + model.chain.origin[2].norm() + model.chain.tip.norm()
}

/// A grid of poses over the joint box (3 per joint) for the plant's step.
fn joint_box<M: Machine>(m: &M) -> Vec<Vector3<f64>> {
    let p = m.parameters();
    let at = |i: usize, j: usize| p.joint_lower[i] + (p.joint_upper[i] - p.joint_lower[i]) * (j as f64) / 2.0;
    (0..27).map(|k| Vector3::new(at(0, k % 3), at(1, (k / 3) % 3), at(2, k / 9))).collect()
}

/// Builds the plant, plans the task and builds the controller of `controller_machine`,
/// whose spec is `spec` (the plant's spec is `spec` perturbed).
pub fn prepare<C: Machine>(
    controller_machine: &C,
    spec: &MachineSpec,
    scenario: &Scenario,
) -> Result<Prepared, ScenarioError> {
    prepare_with(controller_machine, ReferenceModel::new(&plant_spec(spec, scenario)), spec, scenario)
}

/// The spec the plant is made from: the scenario's plant, or the controller's, perturbed.
pub fn plant_spec(spec: &MachineSpec, scenario: &Scenario) -> MachineSpec {
    scenario.perturbation.apply(scenario.plant.as_deref().unwrap_or(spec))
}

/// As [`prepare`], with the plant's rigid-body terms from `plant_model`, which must be a
/// model of [`plant_spec`].
pub fn prepare_with<C: Machine, P: Machine>(
    controller_machine: &C,
    plant_model: P,
    spec: &MachineSpec,
    scenario: &Scenario,
) -> Result<Prepared<P>, ScenarioError> {
    let gains = excavator_model::controller_gains(spec);
    // The soil's expected reaction at the planned depth (eqs. 2–3), the hybrid
    // controller's force set-point: F_t against the drag (+x, the tip moves towards the
    // machine) and F_n = ψF_t pushing the bucket up.
    let width = spec.linkage.bucket.as_ref().map_or(0.0, |b| b.width);
    let shape = tasks::Shape::of(spec, reach(&ReferenceModel::new(spec)));
    let planned =
        tasks::plan(&scenario.task, controller_machine, shape, Vector3::zeros()).map_err(ScenarioError::Task)?;
    let contact_force = scenario.soil.map_or(Vector3::zeros(), |soil| {
        let ft = soil.tangential_force(planned.depth, width, std::f64::consts::FRAC_PI_4);
        Vector3::new(ft, soil.psi * ft, 0.0)
    });
    let task = Task { contact_force, ..planned };
    let duration = scenario.duration.unwrap_or_else(|| task.duration());
    if !(duration.is_finite() && duration > 0.0) {
        return Err(ScenarioError::Settings(format!(
            "the duration must be a positive number of seconds (got {duration})"
        )));
    }
    takes_a_sample(duration, gains.axis_sample_time)?;
    let step = match scenario.plant_step {
        Some(step) if step.is_finite() && step > 0.0 => step,
        Some(step) => {
            return Err(ScenarioError::Settings(format!("the plant step must be a positive time (got {step} s)")));
        }
        None => Plant::stable_step(&plant_model, &joint_box(&plant_model)),
    };
    let config = PlantConfig { step, ..PlantConfig::default() };
    let start = controller_machine
        .inverse_kinematics(&task.reference(0.0).0.pose)
        .map_err(|e| ScenarioError::Task(TaskError { task: task.name, message: format!("the start pose: {e}") }))?;
    let mut plant = Plant::at_rest(plant_model, config, start).map_err(ScenarioError::Plant)?;
    plant.soil = scenario.soil;
    let plant_linkage = &scenario.plant.as_deref().unwrap_or(spec).linkage;
    plant.bucket = plant_linkage.bucket.as_ref().map(|b| {
        let com = plant_linkage.links[2].centre_of_mass;
        let tip = plant_linkage.tip;
        BucketGeometry {
            width: b.width,
            capacity: b.capacity,
            payload_offset: [com[0] - tip[0], com[1] - tip[1]],
            tip_angle: tip[1].atan2(tip[0]),
        }
    });
    let controller = Controller::new(scenario.controller, controller_machine, &gains).ok_or_else(|| {
        ScenarioError::Controller(format!(
            "the {} controller cannot be built: the target impedance's M_t is singular",
            scenario.controller.name()
        ))
    })?;
    Ok(Prepared { task, plant, controller, gains, duration })
}

/// Prepares and runs a scenario; `progress` is called now and then with the fraction done.
///
/// Without a perturbation or a plant spec of its own the plant's rigid-body terms come
/// from `controller_machine` itself — for a built-in machine its generated code, which its
/// generated tests hold to the reference model within 1e-10 and which is an order of
/// magnitude faster; otherwise from the reference model of [`plant_spec`].
pub fn simulate<C: Machine + Clone>(
    controller_machine: &C,
    spec: &MachineSpec,
    scenario: &Scenario,
    progress: impl FnMut(f64),
) -> Result<Recording, ScenarioError> {
    if scenario.perturbation.is_none() && scenario.plant.is_none() {
        let p = prepare_with(controller_machine, controller_machine.clone(), spec, scenario)?;
        run_prepared(controller_machine, p, scenario, progress)
    } else {
        run_prepared(controller_machine, prepare(controller_machine, spec, scenario)?, scenario, progress)
    }
}

fn run_prepared<C: Machine, P: Machine>(
    controller_machine: &C,
    mut p: Prepared<P>,
    scenario: &Scenario,
    progress: impl FnMut(f64),
) -> Result<Recording, ScenarioError> {
    recording_fits::<crate::run::Sample>(p.duration, p.gains.axis_sample_time)?;
    run(
        controller_machine,
        &mut p.controller,
        &mut p.plant,
        &p.task,
        &scenario.sensors,
        &p.gains,
        p.duration,
        scenario.seed,
        progress,
    )
    .map_err(ScenarioError::Plant)
}
