//! Software in the loop: the PC and the virtual machine on the virtual bus, in simulated
//! time, exchanging nothing but CAN frames. One axis sample of the machine is: sensors
//! and status frames (the machine), the controller sample if one is due (the PC), then
//! set-points in, cylinder controllers and plant (the machine) — the order of the
//! in-process cascade, so that a fault-free run differs from
//! `excavator_sim::scenario::simulate` only by the CAN scalings' quantisation (and by
//! what the bus does not carry: see [`PcNode::step`](excavator_can::pc::PcNode::step) on valve
//! saturation).
//!
//! Faults come in three ways: a [`FaultInjector`] on the wire (drop, delay, corrupt),
//! frames a third node sends at given times ([`Injection`]), and events of the world
//! (SIGINT at the PC, the machine's e-stop button).

use std::io::Write;

use excavator_control::ControllerKind;
use excavator_control::{Machine, TipReference, Vector3};
use excavator_sim::plant::PlantError;
use excavator_sim::scenario::{Scenario, ScenarioError, prepare};
use excavator_sim::tasks::Phase;
use excavator_spec::ir::MachineSpec;

use crate::machine::{Hold, MachineCounters, MachineNode};
use crate::virtual_bus::{FaultInjector, VirtualBus};
use excavator_can::bus::CanBus;
use excavator_can::candump::CandumpWriter;
use excavator_can::codec::Codec;
use excavator_can::frame::{Frame, Micros, micros};
use excavator_can::meter::BusMeter;
use excavator_can::pc::{AnyLaw, DEFAULT_TIMEOUT_SAMPLES, PcConfig, PcCounters, PcNode, PcStatus, Trip};
use excavator_can::realtime::SAFE_STATE_SAMPLES;
use excavator_can::record::{EventLog, EventSink, Recorder, Source};
use excavator_can::stop::{Signal, StopFlag};

/// A frame a third node puts on the bus at a given time.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Injection {
    pub time: Micros,
    pub frame: Frame,
}

/// How a SIL run deviates from a plain one.
pub struct SilOptions {
    /// N of both watchdogs.
    pub timeout_samples: u32,
    pub faults: Option<Box<dyn FaultInjector>>,
    /// Sorted by time.
    pub injections: Vec<Injection>,
    /// SIGINT reaches the PC at this time.
    pub interrupt_at: Option<Micros>,
    /// Raised by the signal handlers of `excavator sil`: the PC goes to the safe state and
    /// the run ends [`SAFE_STATE_SAMPLES`] controller samples later, as a real-time run does.
    pub stop: Option<StopFlag>,
    /// Where every event goes as it happens (the `.events` file), if anywhere.
    pub events: Option<EventSink>,
    /// The machine's e-stop button is pressed at this time.
    pub estop_at: Option<Micros>,
    /// The candump log, and the interface name written in it.
    pub log: Option<Box<dyn Write>>,
    pub interface: String,
    /// Changes the tip reference the PC is given at a time (s): a test's way to feed the
    /// controller a NaN.
    pub reference_hook: Option<Box<dyn Fn(f64, TipReference) -> TipReference>>,
    /// Frames each receive queue of the virtual bus holds.
    pub queue_capacity: usize,
}

impl Default for SilOptions {
    fn default() -> Self {
        SilOptions {
            timeout_samples: DEFAULT_TIMEOUT_SAMPLES,
            faults: None,
            injections: Vec::new(),
            interrupt_at: None,
            stop: None,
            events: None,
            estop_at: None,
            log: None,
            interface: "virtual".into(),
            reference_hook: None,
            queue_capacity: 256,
        }
    }
}

/// One axis sample of a SIL run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SilSample {
    pub time: f64,
    pub phase: Phase,
    pub reference: TipReference,
    /// The plant's true tip pose and joint angles at the start of the sample.
    pub tip: Vector3<f64>,
    pub joint_angles: Vector3<f64>,
    pub cylinder_positions: Vector3<f64>,
    pub ram_forces: [f64; 3],
    /// The valve voltages applied during the sample.
    pub voltages: [f64; 3],
    pub hold: Option<Hold>,
    /// Whether the PC ran this sample and what it did.
    pub pc: Option<PcState>,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PcState {
    Running,
    Waiting,
    Safe,
}

/// Everything a SIL run produced.
pub struct SilRun {
    pub samples: Vec<SilSample>,
    pub axis_sample_time: f64,
    pub controller_sample_time: f64,
    /// The simulated time the run covered, s: `requested` unless the plant stopped early.
    pub duration: f64,
    /// The run's length as asked (the scenario's or the task's), s.
    pub requested: f64,
    pub pc: PcCounters,
    pub machine: MachineCounters,
    pub trip: Option<Trip>,
    /// The PC's, the machine's and the injector's events, in time order: the first of each
    /// (see [`MEMORY_EVENTS`](excavator_can::record::MEMORY_EVENTS)); all of them went to
    /// [`SilOptions::events`].
    pub events: EventLog,
    /// The signal that ended the run early, if one did.
    pub stopped_by: Option<Signal>,
    pub meter: BusMeter,
    pub bitrate: f64,
    /// The validator's prediction (worst-case stuffing, every message at its cycle time).
    pub predicted_load: f64,
    /// Frames lost to full receive queues (PC, machine, injector) and the delay line.
    pub overruns: (Vec<u64>, u64),
    /// The log's first write error.
    pub log_error: Option<std::io::Error>,
    /// Why the plant stopped early, if it did.
    pub plant_error: Option<PlantError>,
    /// The fault injector, handed back to be asked what it did.
    pub faults: Option<Box<dyn FaultInjector>>,
}

impl SilRun {
    /// The first sample at or after `time` µs whose valves were all zero.
    pub fn valves_zero_from(&self, time: Micros) -> Option<&SilSample> {
        self.samples.iter().find(|s| micros(s.time) >= time && s.voltages == [0.0; 3])
    }

    /// Measured bus load over the time the run covered: (actual stuffing, worst-case
    /// stuffing); `None` for a run of no samples.
    pub fn measured_load(&self) -> Option<(f64, f64)> {
        self.meter.load(self.duration, self.bitrate)
    }
}

/// Why a SIL run could not start.
#[derive(Debug)]
pub enum SilError {
    Scenario(ScenarioError),
    /// The layout does not fit this runtime (what is missing).
    Layout(Vec<String>),
    Controller(String),
}

impl std::fmt::Display for SilError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            SilError::Scenario(e) => write!(f, "{e}"),
            SilError::Layout(problems) => write!(f, "the CAN layout does not fit: {}", problems.join("; ")),
            SilError::Controller(m) => write!(f, "{m}"),
        }
    }
}

impl std::error::Error for SilError {}

/// Runs `scenario` with `controller_machine` as the PC's and the axis controllers' model
/// and the plant of `spec`, over the virtual bus with `codec` on both ends.
pub fn run<M: Machine + Clone, C: Codec + Clone>(
    controller_machine: &M,
    spec: &MachineSpec,
    scenario: &Scenario,
    codec: &C,
    mut options: SilOptions,
) -> Result<SilRun, SilError> {
    let prepared = prepare(controller_machine, spec, scenario).map_err(SilError::Scenario)?;
    let gains = prepared.gains;
    excavator_sim::scenario::recording_fits::<SilSample>(prepared.duration, gains.axis_sample_time)
        .map_err(SilError::Scenario)?;
    let task = prepared.task;
    let law = AnyLaw::new(scenario.controller, &gains)
        .ok_or_else(|| SilError::Controller("the target impedance's M_t is singular".into()))?;
    let interrupt = options.stop.take().unwrap_or_default();
    let config = PcConfig { timeout_samples: options.timeout_samples, interrupt: Some(interrupt.clone()) };
    let stream = || options.events.clone().map(EventLog::streaming).unwrap_or_default();
    let mut pc =
        PcNode::new(controller_machine.clone(), law, &gains, codec.clone(), config).map_err(SilError::Layout)?;
    pc.events = stream();
    let mut machine = MachineNode::new(
        prepared.plant,
        scenario.sensors,
        scenario.seed,
        controller_machine.clone(),
        &gains,
        codec.clone(),
        options.timeout_samples,
        Some(task.clone()),
    )
    .map_err(SilError::Layout)?;
    machine.events = stream();

    let bus = VirtualBus::new(options.queue_capacity);
    let mut pc_end = bus.endpoint();
    let mut machine_end = bus.endpoint();
    let mut injector_end = bus.endpoint();
    let log = options.log.take().map(|out| CandumpWriter::new(out, &options.interface));
    bus.set_recorder(Recorder::new(log));
    if let Some(f) = options.faults.take() {
        bus.set_faults(f);
    }

    let ta = machine.axis_sample_time().max(1);
    let outer = ((gains.sample_time / gains.axis_sample_time).round() as u64).max(1);
    let n = (prepared.duration / gains.axis_sample_time).round() as u64;
    let mut samples = Vec::with_capacity(n as usize);
    let mut injector_events = stream();
    let mut next_injection = 0;
    let mut plant_error = None;
    let mut stopped_for = 0;
    let mut stopped_by = None;
    for k in 0..n {
        let now = k * ta;
        let time = now as f64 * 1e-6;
        bus.set_time(now);
        if options.interrupt_at.is_some_and(|t| now >= t) && interrupt.raised().is_none() {
            interrupt.raise(Signal::Interrupt);
        }
        if options.estop_at.is_some_and(|t| now >= t) {
            machine.press_estop(now);
        }
        let tip = machine.plant.tip();
        let joint_angles = machine.plant.state.q;
        let cylinder_positions = machine.plant.cylinder_positions();
        let ram_forces = machine.plant.rod_forces();
        machine.sense(now, &mut machine_end);
        while let Some(inj) = options.injections.get(next_injection).filter(|i| i.time <= now) {
            injector_events.push(now, Source::Injector, "injected", format!("{}", inj.frame));
            let _ = injector_end.send(&inj.frame);
            next_injection += 1;
        }
        let (mut reference, phase) = task.reference(time);
        if scenario.controller == ControllerKind::Hybrid && phase == Phase::Digging {
            reference.force = task.contact_force;
        }
        if let Some(hook) = &options.reference_hook {
            reference = hook(time, reference);
        }
        let pc_state = if k % outer == 0 {
            if options.interrupt_at.is_none()
                && let Some(signal) = interrupt.raised()
            {
                // A signal from outside (not the scripted one): end as a real-time run does.
                stopped_for += 1;
                if stopped_for > SAFE_STATE_SAMPLES {
                    stopped_by = Some(signal);
                    break;
                }
            }
            Some(match pc.step(now, &reference, &mut pc_end) {
                PcStatus::Running(_) => PcState::Running,
                PcStatus::Waiting => PcState::Waiting,
                PcStatus::Safe => PcState::Safe,
            })
        } else {
            None
        };
        // The injector hears everything and reads nothing.
        while let Ok(Some(_)) = injector_end.recv() {}
        let act = match machine.actuate(now, &mut machine_end) {
            Ok(a) => a,
            Err(e) => {
                plant_error = Some(e);
                break;
            }
        };
        samples.push(SilSample {
            time,
            phase,
            reference,
            tip,
            joint_angles,
            cylinder_positions,
            ram_forces,
            voltages: act.voltages,
            hold: act.hold,
            pc: pc_state,
        });
    }
    let mut recorder = bus.take_recorder();
    let log_error = recorder.as_mut().and_then(|r| r.finish().err());
    let meter = recorder.map(|r| r.meter).unwrap_or_default();
    let faults = bus.take_faults();
    if let Some(f) = &faults {
        // The injector reports what it did at the end: into the sink after the rest.
        f.events().into_iter().for_each(|e| injector_events.keep(e));
    }
    let mut events = std::mem::take(&mut pc.events);
    for e in machine.events.events.into_iter().chain(injector_events.events) {
        events.events.push(e);
    }
    events.not_kept += machine.events.not_kept + injector_events.not_kept;
    events.events.sort_by_key(|e| e.time);
    let covered = samples.len() as f64 * gains.axis_sample_time;
    Ok(SilRun {
        samples,
        axis_sample_time: gains.axis_sample_time,
        controller_sample_time: gains.sample_time,
        duration: covered,
        requested: prepared.duration,
        pc: pc.counters,
        machine: machine.counters,
        trip: pc.trip().cloned(),
        events,
        stopped_by,
        meter,
        bitrate: spec.can.bitrate,
        predicted_load: excavator_spec::can::bus_load(&spec.can),
        overruns: bus.overruns(),
        log_error,
        plant_error,
        faults,
    })
}
