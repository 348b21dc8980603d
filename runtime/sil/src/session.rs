//! The real-time session of `run` and `sim-machine`: the controller, the virtual machine or
//! both (on the in-process bus), against the wall clock, with every frame recorded as a
//! candump log and what happened reported. The task comes from the simulator's planner,
//! so this lives beside the virtual machine rather than in the deployable crate.

use excavator_can::codec::Codec;
use excavator_can::frame::Timestamp;
use excavator_can::pc::{AnyLaw, PcConfig, PcNode};
use excavator_can::realtime::{self, End, Recorded, Timing};
use excavator_can::record::{EventLog, EventSink, Recorder};
use excavator_can::socketcan_bus::SocketCanBus;
use excavator_can::stop::StopFlag;
use excavator_control::{ControllerKind, Machine, TipReference};
use excavator_sim::scenario::{self, Prepared, Scenario, ScenarioError};
use excavator_spec::ir::MachineSpec;

use crate::builtin::AnyCodec;
use crate::machine::MachineNode;
use crate::virtual_bus::VirtualBus;

/// Which node runs on a real bus.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Side {
    /// The controller (`run`).
    Pc,
    /// The virtual machine (`sim-machine`).
    Machine,
}

/// Why a session could not run.
#[derive(Debug)]
pub enum SessionError {
    /// The scenario does not fit the machine (its task, its settings).
    Scenario(ScenarioError),
    /// The controller or the layout cannot be built.
    Run(String),
    /// The candump log could not be written.
    Output(std::io::Error),
}

pub struct Realtime<'a> {
    pub spec: &'a MachineSpec,
    pub scenario: &'a Scenario,
    pub codec: AnyCodec,
    /// `None`: both nodes on the in-process virtual bus.
    pub bus: Option<SocketCanBus>,
    pub recorder: Recorder,
    /// Where every event goes as it happens (the `.events` file), if anywhere.
    pub events: Option<EventSink>,
    /// Raised by the signal handlers: the run ends through the safe state.
    pub interrupt: StopFlag,
    pub side: Side,
    /// The watchdog's silence limit, controller samples.
    pub timeout: u32,
}

pub struct RealtimeReport {
    /// What to tell the user: timing, counters, the bus load.
    pub text: String,
    pub end: End,
    /// Both nodes' events, by time: the first of each node's (see
    /// [`MEMORY_EVENTS`](excavator_can::record::MEMORY_EVENTS)); all of them went to the sink.
    pub events: EventLog,
}

impl Realtime<'_> {
    /// Runs the job with `m`'s kinematics and dynamics for the controller (and the plant's
    /// rigid-body terms).
    pub fn go<M: Machine + Clone>(self, m: &M) -> Result<RealtimeReport, SessionError> {
        let Prepared { task, plant, gains, duration, .. } =
            scenario::prepare(m, self.spec, self.scenario).map_err(SessionError::Scenario)?;
        let law = AnyLaw::new(self.scenario.controller, &gains)
            .ok_or_else(|| SessionError::Run("the controller cannot be built from the spec's gains".into()))?;
        let layout_error = |p: Vec<String>| SessionError::Run(format!("the CAN layout does not fit: {}", p.join("; ")));
        let config = PcConfig { timeout_samples: self.timeout, interrupt: Some(self.interrupt.clone()) };
        let stream = || self.events.clone().map(EventLog::streaming).unwrap_or_default();
        let make_pc = |law| {
            let mut pc = PcNode::new(m.clone(), law, &gains, self.codec.clone(), config).map_err(layout_error)?;
            pc.events = stream();
            Ok(pc)
        };
        let make_machine = || {
            MachineNode::new(
                plant.clone(),
                self.scenario.sensors,
                self.scenario.seed,
                m.clone(),
                &gains,
                self.codec.clone(),
                self.timeout,
                Some(task.clone()),
            )
            .map(|mut machine| {
                machine.events = stream();
                machine
            })
            .map_err(layout_error)
        };
        let hybrid = self.scenario.controller == ControllerKind::Hybrid;
        let reference = |t: f64| -> TipReference {
            let (mut r, phase) = task.reference(t);
            if hybrid && phase == excavator_sim::tasks::Phase::Digging {
                r.force = task.contact_force;
            }
            r
        };
        let mut text = String::new();
        let mut events = EventLog::default();
        // The bus load is over the time the loop actually ran: SIGINT, the safe state or a
        // failed plant end it before `duration`.
        let began = std::time::Instant::now();
        let ran: f64;
        let (end, meter) = match (self.bus, self.side) {
            (None, _) => {
                let mut pc = make_pc(law)?;
                let mut machine = make_machine()?;
                let bus = VirtualBus::new(256);
                bus.set_recorder(self.recorder);
                let (pc_timing, tick, end) =
                    crate::realtime::run_both(&mut pc, &mut machine, &bus, &reference, duration);
                ran = began.elapsed().as_secs_f64();
                text.push_str(&format!(
                    "controller and virtual machine on the in-process virtual bus, in real time ({})\n",
                    self.codec.describe()
                ));
                text.push_str(&pc_timing.report("controller"));
                text.push('\n');
                text.push_str(&tick.report("axis sample (machine and controller)"));
                text.push('\n');
                text.push_str(&counters(&pc, Some(machine.counters)));
                events.events.extend(pc.events.events.iter().cloned());
                events.events.extend(machine.events.events.iter().cloned());
                (end, finish(&mut bus.take_recorder())?)
            }
            (Some(bus), Side::Pc) => {
                let mut pc = make_pc(law)?;
                let mut bus = Recorded { bus, recorder: self.recorder };
                let (timing, end) = realtime::run_pc(&mut pc, &mut bus, &reference, duration);
                ran = began.elapsed().as_secs_f64();
                text.push_str(&timing_line(&timing, "controller"));
                text.push_str(&counters(&pc, None));
                events = pc.events.clone();
                finish(&mut Some(bus.recorder)).map(|m| (end, m))?
            }
            (Some(bus), Side::Machine) => {
                let mut machine = make_machine()?;
                let mut bus = Recorded { bus, recorder: self.recorder };
                let (timing, end) = crate::realtime::run_machine(&mut machine, &mut bus, duration, &self.interrupt);
                ran = began.elapsed().as_secs_f64();
                text.push_str(&timing_line(&timing, "virtual machine"));
                text.push_str(&format!(
                    "machine: {} frames received, {} bad, {} unknown IDs; {} axis samples with the valves held at zero\n",
                    machine.counters.frames, machine.counters.bad_frames, machine.counters.unknown_ids, machine.counters.safe_samples
                ));
                events = machine.events.clone();
                finish(&mut Some(bus.recorder)).map(|m| (end, m))?
            }
        };
        if let Some(meter) = meter {
            let predicted = excavator_spec::can::bus_load(&self.spec.can) * 100.0;
            match meter.load(ran, self.spec.can.bitrate) {
                Some((actual, worst)) => text.push_str(&format!(
                    "bus load (frames this node saw) over the {ran:.2} s run: {:.1} % measured, {:.1} % worst-case stuffing; predicted {predicted:.1} %\n",
                    actual * 100.0,
                    worst * 100.0,
                )),
                None => text.push_str(&format!(
                    "bus load (frames this node saw): n/a (the run took no time); predicted {predicted:.1} %\n"
                )),
            }
        }
        events.events.sort_by_key(|e| e.time);
        Ok(RealtimeReport { text, end, events })
    }
}

fn timing_line(t: &Timing, what: &str) -> String {
    format!("{}\n", t.report(what))
}

/// Flushes a recorder; its meter.
fn finish(rec: &mut Option<Recorder>) -> Result<Option<excavator_can::meter::BusMeter>, SessionError> {
    match rec.take() {
        Some(mut r) => {
            r.finish().map_err(SessionError::Output)?;
            Ok(Some(r.meter))
        }
        None => Ok(None),
    }
}

/// The counters of the controller (and the machine, when it ran here) as text.
pub fn counters<M: Machine, C: Codec>(pc: &PcNode<M, C>, machine: Option<crate::machine::MachineCounters>) -> String {
    let c = pc.counters;
    let mut t = format!(
        "controller: {} samples, {} frames received ({} bad, {} unknown IDs, {} foreign commands), {} sent, {} set-points clamped\n",
        c.samples, c.frames, c.bad_frames, c.unknown_ids, c.foreign_commands, c.frames_sent, c.clamped
    );
    match pc.trip() {
        Some(trip) => t.push_str(&format!("watchdog: safe state at {} s: {}\n", Timestamp(trip.time), trip.cause)),
        None => t.push_str("watchdog: never tripped\n"),
    }
    if let Some(m) = machine {
        t.push_str(&format!(
            "machine: {} bad frames, {} axis samples with the valves held at zero\n",
            m.bad_frames, m.safe_samples
        ));
    }
    t
}
