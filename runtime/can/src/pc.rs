//! The PC: every controller sample it takes the latest sensor frames, runs the arm
//! controller (the outer law and the contact-force estimate of `excavator-control`), and
//! sends each cylinder's set-points and the axis enable.
//!
//! Its watchdog puts the machine in the safe state — the axis enable cleared, so the axis
//! controllers command every valve to zero — in the same sample in which it notices:
//! a sensor message not heard for N samples, a frame with a bad length or an out-of-range
//! value, a value that is not a number (in a reference or a set-point), an e-stop frame,
//! a signal (SIGINT, SIGTERM, SIGHUP), or a failing bus. The safe state latches until the
//! program is restarted. Bad frames are counted and never used; frames with identifiers
//! the layout does not know are counted and ignored (another node's traffic is no fault).
//! Every event is logged with its cause.

use excavator_control::arm::{ArmState, Flags, JointCommand, TipReference};
use excavator_control::arm_controller::{ArmController, ArmDecision, ArmMeasurement, OuterLaw};
use excavator_control::axis::Setpoint;
use excavator_control::hybrid::HybridLaw;
use excavator_control::impedance::ImpedanceLaw;
use excavator_control::position::PositionLaw;
use excavator_control::{ControllerGains, ControllerKind, Machine};

use crate::bus::{CanBus, MAX_FRAMES_PER_SAMPLE};
use crate::codec::{Codec, MAX_SIGNALS};
use crate::frame::{Micros, micros};
use crate::record::{EventLog, Source, Unused, clip, decode_or_count, encode_and_send, next_frame};
use crate::roles::{Roles, Slot, setpoint_fields};
use crate::stop::{Signal, StopFlag};

/// Any of the three outer laws, chosen at run time.
#[derive(Clone, Copy, Debug)]
#[allow(clippy::large_enum_variant)]
pub enum AnyLaw {
    Impedance(ImpedanceLaw),
    Position(PositionLaw),
    Hybrid(HybridLaw),
}

impl AnyLaw {
    pub fn new(kind: ControllerKind, gains: &ControllerGains) -> Option<AnyLaw> {
        Some(match kind {
            ControllerKind::Impedance => AnyLaw::Impedance(ImpedanceLaw::new(gains.impedance, gains.sample_time)?),
            ControllerKind::Position => AnyLaw::Position(PositionLaw::new(gains.position)),
            ControllerKind::Hybrid => AnyLaw::Hybrid(HybridLaw::new(gains.hybrid, gains.position, gains.sample_time)),
        })
    }
}

impl OuterLaw for AnyLaw {
    fn reset(&mut self) {
        match self {
            AnyLaw::Impedance(l) => l.reset(),
            AnyLaw::Position(l) => l.reset(),
            AnyLaw::Hybrid(l) => l.reset(),
        }
    }

    fn command<M: Machine>(&mut self, m: &M, s: &ArmState, r: &TipReference, f: &mut Flags) -> JointCommand {
        match self {
            AnyLaw::Impedance(l) => l.command(m, s, r, f),
            AnyLaw::Position(l) => l.command(m, s, r, f),
            AnyLaw::Hybrid(l) => l.command(m, s, r, f),
        }
    }

    fn saturation_feedback(&mut self, saturated: bool) {
        match self {
            AnyLaw::Impedance(l) => l.saturation_feedback(saturated),
            AnyLaw::Position(l) => l.saturation_feedback(saturated),
            AnyLaw::Hybrid(l) => l.saturation_feedback(saturated),
        }
    }
}

/// Why the PC went to the safe state.
#[derive(Clone, Debug, PartialEq)]
pub enum Cause {
    /// A sensor message was not heard for `samples` controller samples.
    SilentSensor {
        message: String,
        samples: u32,
    },
    /// A frame that does not decode (wrong length, value out of range).
    BadFrame(String),
    /// A value that is not a number.
    NotANumber(String),
    EmergencyStop,
    /// A signal asked the run to stop (SIGINT, SIGTERM, SIGHUP).
    Interrupted(Signal),
    /// The bus failed.
    Bus(String),
}

impl std::fmt::Display for Cause {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Cause::SilentSensor { message, samples } => write!(f, "{message} not heard for {samples} samples"),
            Cause::BadFrame(m) => write!(f, "bad frame: {m}"),
            Cause::NotANumber(m) => write!(f, "not a number: {m}"),
            Cause::EmergencyStop => write!(f, "emergency stop frame"),
            Cause::Interrupted(s) => write!(f, "interrupted ({})", s.name()),
            Cause::Bus(m) => write!(f, "bus error: {m}"),
        }
    }
}

impl Cause {
    /// A stable word for the cause.
    pub fn word(&self) -> &'static str {
        match self {
            Cause::SilentSensor { .. } => "silent_sensor",
            Cause::BadFrame(_) => "bad_frame",
            Cause::NotANumber(_) => "not_a_number",
            Cause::EmergencyStop => "emergency_stop",
            Cause::Interrupted(_) => "interrupted",
            Cause::Bus(_) => "bus_error",
        }
    }
}

/// The latched safe state.
#[derive(Clone, Debug, PartialEq)]
pub struct Trip {
    pub time: Micros,
    pub cause: Cause,
}

/// Counts of what the PC received and did.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct PcCounters {
    pub samples: u64,
    pub frames: u64,
    /// Frames that did not decode (wrong length, out of range): never used.
    pub bad_frames: u64,
    /// Frames with an identifier the layout does not have.
    pub unknown_ids: u64,
    /// Command frames another node sent (the PC is the only commander).
    pub foreign_commands: u64,
    /// Remote, error or FD frames, and failed sends.
    pub bus_errors: u64,
    /// Set-point values clipped to their signal's declared range.
    pub clamped: u64,
    pub frames_sent: u64,
}

/// What one sample did.
#[derive(Clone, Copy, Debug, PartialEq)]
#[allow(clippy::large_enum_variant)]
pub enum PcStatus {
    /// Set-points sent.
    Running(ArmDecision),
    /// Not every sensor has been heard yet: enable 0 sent.
    Waiting,
    /// In the safe state: enable 0 sent.
    Safe,
}

pub struct PcConfig {
    /// N: a sensor message not heard for N controller samples (or N of its own cycles, if
    /// slower) trips the watchdog.
    pub timeout_samples: u32,
    /// Raised by a signal handler (SIGINT, SIGTERM, SIGHUP).
    pub interrupt: Option<StopFlag>,
}

impl Default for PcConfig {
    fn default() -> Self {
        PcConfig { timeout_samples: DEFAULT_TIMEOUT_SAMPLES, interrupt: None }
    }
}

/// N of the watchdogs, controller samples: 50 ms at the PC05's 10 ms.
pub const DEFAULT_TIMEOUT_SAMPLES: u32 = 5;

/// How old (µs) a message of cycle `cycle` s may be before N cycles count as missed: N
/// cycles less half a cycle, so that arrival jitter of up to half a cycle neither trips
/// the watchdog early nor late.
pub fn timeout_us(n: u32, cycle: f64) -> Micros {
    micros((f64::from(n) - 0.5).max(0.5) * cycle)
}

/// The smallest N with which the watchdogs can hold on a bus without faults, and why it is
/// that, from the layout's cycle times and the controller sample `sample_time` (s).
///
/// A message is late when its age exceeds (N − ½)·max(cycle, T) (see [`timeout_us`]), and a
/// message heard once a cycle is a whole cycle old just before its next frame: N must give
/// (N − ½)·max(cycle, T) ≥ cycle for every sensor message. The axis controllers hear the
/// set-points once a controller sample T and check them every axis sample against
/// (N − ½)·T, which needs N ≥ 2 in the same way. With N = 1 every message is late half a
/// cycle after each of its frames: the run always trips (on the slowest message first,
/// the 100 ms e-stop message of the built-in machines).
pub fn minimum_timeout_samples(layout: &excavator_ir::ir::CanLayout, sample_time: f64) -> (u32, String) {
    let t = sample_time * 1e3;
    let mut n = 2;
    let mut reason = format!(
        "the axis controllers hear the set-points once a controller sample ({t} ms), so they are {t} ms old just before each new one, and N = 1 counts them late after {} ms",
        t / 2.0
    );
    // The sensor message that needs the largest N; of equals, the slowest.
    let worst = layout
        .messages
        .iter()
        .filter(|m| m.direction == excavator_ir::ir::Direction::Sensor)
        .map(|m| {
            // The smallest whole N with (N − ½)·max(cycle, T) ≥ cycle.
            let need = (0.5 + m.cycle_time / m.cycle_time.max(sample_time) - 1e-9).ceil().max(1.0) as u32;
            (need, m.cycle_time, m.name.as_str())
        })
        .max_by(|a, b| a.0.cmp(&b.0).then(a.1.total_cmp(&b.1)));
    if let Some((need, cycle, name)) = worst
        && need >= n
    {
        n = need;
        let c = cycle * 1e3;
        reason = format!(
            "a message counts as late when it is older than (N - 1/2) of its cycle, and {name} (cycle {c} ms) is {c} ms old just before each of its frames"
        );
    }
    (n, reason)
}

pub struct PcNode<M, C> {
    machine: M,
    controller: ArmController<AnyLaw>,
    codec: C,
    roles: Roles,
    /// The command messages, the one with the axis enable last (set-points never lag
    /// behind the enable).
    send_order: Vec<usize>,
    sample_time: f64,
    config: PcConfig,
    latest: Vec<[f64; MAX_SIGNALS]>,
    heard: Vec<Option<Micros>>,
    timeouts: Vec<Micros>,
    start: Option<Micros>,
    trip: Option<Trip>,
    pub counters: PcCounters,
    pub events: EventLog,
    /// The last set-points sent.
    pub last_setpoints: [Setpoint; 3],
}

impl<M: Machine, C: Codec> PcNode<M, C> {
    pub fn new(
        machine: M,
        law: AnyLaw,
        gains: &ControllerGains,
        codec: C,
        config: PcConfig,
    ) -> Result<Self, Vec<String>> {
        let roles = Roles::new(codec.layout())?;
        let n = codec.layout().messages.len();
        let timeouts = codec
            .layout()
            .messages
            .iter()
            .map(|m| timeout_us(config.timeout_samples, m.cycle_time.max(gains.sample_time)))
            .collect();
        let enable = roles.enable.0;
        let mut send_order: Vec<usize> = roles.command_messages.iter().copied().filter(|&m| m != enable).collect();
        send_order.push(enable);
        Ok(PcNode {
            send_order,
            controller: ArmController::new(law, gains),
            machine,
            codec,
            roles,
            sample_time: gains.sample_time,
            config,
            latest: vec![[0.0; MAX_SIGNALS]; n],
            heard: vec![None; n],
            timeouts,
            start: None,
            trip: None,
            counters: PcCounters::default(),
            events: EventLog::default(),
            last_setpoints: [Setpoint::default(); 3],
        })
    }

    /// The values last received of a message (zero until heard): what the controller uses.
    pub fn latest(&self, message: usize) -> &[f64] {
        let n = self.codec.layout().messages.get(message).map_or(0, |m| m.signals.len());
        self.latest.get(message).map_or(&[], |v| &v[..n])
    }

    pub fn trip(&self) -> Option<&Trip> {
        self.trip.as_ref()
    }

    pub fn sample_time(&self) -> f64 {
        self.sample_time
    }

    pub fn codec(&self) -> &C {
        &self.codec
    }

    fn go_safe(&mut self, now: Micros, cause: Cause) {
        if self.trip.is_none() {
            self.events.push(
                now,
                Source::Pc,
                "safe_state",
                format!("{} ({}); axis enable cleared", cause, cause.word()),
            );
            self.trip = Some(Trip { time: now, cause });
        }
    }

    fn value(&self, (m, s): Slot) -> f64 {
        self.latest[m][s]
    }

    /// Takes every waiting frame.
    fn receive(&mut self, now: Micros, bus: &mut impl CanBus) {
        let layout_name = |c: &C, m: usize| c.layout().messages[m].name.clone();
        for _ in 0..MAX_FRAMES_PER_SAMPLE {
            let r = match next_frame(bus, now, Source::Pc, &mut self.events, &mut self.counters.bus_errors) {
                Ok(Some(r)) => r,
                Ok(None) => break,
                Err(e) => {
                    self.go_safe(now, Cause::Bus(e.to_string()));
                    break;
                }
            };
            self.counters.frames += 1;
            let c = &mut self.counters;
            let d = match decode_or_count(
                &self.codec,
                &r,
                now,
                Source::Pc,
                &mut self.events,
                &mut c.unknown_ids,
                &mut c.bad_frames,
            ) {
                Ok(d) => d,
                Err(Unused::Unknown(_)) => continue,
                Err(Unused::Bad(text)) => {
                    self.go_safe(now, Cause::BadFrame(text));
                    continue;
                }
            };
            let message = &self.codec.layout().messages[d.message];
            if message.direction != excavator_ir::ir::Direction::Sensor {
                self.counters.foreign_commands += 1;
                self.events.push(now, Source::Pc, "foreign_command", format!("{} {}", message.name, r.frame));
                continue;
            }
            self.latest[d.message][..d.count].copy_from_slice(d.values());
            self.heard[d.message] = Some(r.time.max(self.heard[d.message].unwrap_or(0)));
            if let Some((m, s)) = self.roles.emergency_stop
                && m == d.message
                && d.values[s] != 0.0
            {
                self.events.push(
                    now,
                    Source::Pc,
                    "emergency_stop",
                    format!("{} {}", layout_name(&self.codec, m), r.frame),
                );
                self.go_safe(now, Cause::EmergencyStop);
            }
        }
    }

    /// The sensor message that has been silent too long, if any.
    fn silent(&self, now: Micros) -> Option<usize> {
        let start = self.start.unwrap_or(now);
        self.roles.sensor_messages.iter().copied().find(|&m| {
            let since = self.heard[m].unwrap_or(start);
            now.saturating_sub(since) > self.timeouts[m]
        })
    }

    /// Sends the command messages; in the safe state only those with the axis enable, at 0.
    fn send_commands(&mut self, now: Micros, bus: &mut impl CanBus, enabled: bool, setpoints: &[Setpoint; 3]) {
        for k in 0..self.send_order.len() {
            let m = self.send_order[k];
            let has_enable = self.roles.enable.0 == m;
            if !enabled && !has_enable {
                continue;
            }
            let layout = self.codec.layout();
            let signals = &layout.messages[m].signals;
            let mut values = [0.0; MAX_SIGNALS];
            for (s, signal) in signals.iter().enumerate() {
                let slot = (m, s);
                let v = if slot == self.roles.enable {
                    if enabled { 1.0 } else { 0.0 }
                } else {
                    let mut fields = self.roles.setpoints.iter().zip(setpoints).filter_map(|(r, sp)| {
                        let mut sp = *sp;
                        r.field(slot).map(|k| *setpoint_fields(&mut sp)[k])
                    });
                    fields.next().unwrap_or(0.0)
                };
                values[s] = clip(
                    v,
                    &layout.messages[m].name,
                    signal,
                    now,
                    Source::Pc,
                    &mut self.events,
                    &mut self.counters.clamped,
                );
            }
            let counts = (&mut self.counters.frames_sent, &mut self.counters.bus_errors);
            if let Err(text) = encode_and_send(
                &self.codec,
                bus,
                m,
                &values[..signals.len()],
                now,
                Source::Pc,
                &mut self.events,
                counts,
            ) {
                self.go_safe(now, Cause::NotANumber(text));
            }
        }
    }

    /// One controller sample at time `now`.
    pub fn step(&mut self, now: Micros, reference: &TipReference, bus: &mut impl CanBus) -> PcStatus {
        self.counters.samples += 1;
        self.start.get_or_insert(now);
        self.receive(now, bus);
        if self.trip.is_none()
            && let Some(m) = self.silent(now)
        {
            let message = self.codec.layout().messages[m].name.clone();
            self.go_safe(now, Cause::SilentSensor { message, samples: self.config.timeout_samples });
        }
        if self.trip.is_none()
            && let Some(signal) = self.config.interrupt.as_ref().and_then(StopFlag::raised)
        {
            self.go_safe(now, Cause::Interrupted(signal));
        }
        let hold = self.last_setpoints;
        if self.trip.is_some() {
            self.send_commands(now, bus, false, &hold);
            return PcStatus::Safe;
        }
        if self.roles.sensor_messages.iter().any(|&m| self.heard[m].is_none()) {
            self.send_commands(now, bus, false, &hold);
            return PcStatus::Waiting;
        }
        let measured = ArmMeasurement {
            joint_angles: self.roles.joint_angle.map(|s| self.value(s)),
            ram_forces: self.roles.ram_force.map(|s| self.value(s)),
            piston_velocities: self.roles.piston_velocity.map(|s| self.value(s)),
        };
        let r = reference;
        if !r.pose.iter().chain(&r.velocity).chain(&r.acceleration).chain(&r.force).all(|x| x.is_finite()) {
            self.go_safe(now, Cause::NotANumber("the tip reference".into()));
            self.send_commands(now, bus, false, &hold);
            return PcStatus::Safe;
        }
        let decision = self.controller.step(&self.machine, reference, &measured);
        // Over CAN the PC knows its own force saturation; the valves' saturation stays on
        // the machine (no signal carries it).
        self.controller.law.saturation_feedback(decision.flags.force_saturated.iter().any(|s| *s));
        let finite = decision
            .setpoints
            .iter()
            .all(|s| [s.position, s.velocity, s.acceleration, s.force].iter().all(|x| x.is_finite()));
        if !finite {
            self.go_safe(now, Cause::NotANumber("a set-point".into()));
            self.send_commands(now, bus, false, &hold);
            return PcStatus::Safe;
        }
        self.send_commands(now, bus, true, &decision.setpoints);
        if self.trip.is_some() {
            return PcStatus::Safe;
        }
        self.last_setpoints = decision.setpoints;
        PcStatus::Running(decision)
    }
}
