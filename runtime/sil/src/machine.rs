//! The machine on the bus: the plant simulator with the PC05's sensors, and the axis
//! controllers of the paper's machine (§5.1) — observers and cylinder controllers every
//! axis sample, following the set-points that arrive over CAN — answering as the real
//! machine's axis controllers would: status frames out at their cycle times, set-point and
//! enable frames in.
//!
//! An axis sample is two calls, so that a driver can run the PC between them:
//! [`MachineNode::sense`] reads the sensors, updates the observers and sends the status
//! frames that are due; [`MachineNode::actuate`] takes the frames that arrived, applies
//! the set-points, runs the cylinder controllers and advances the plant one axis sample.
//! In software-in-the-loop the PC answers in between, within the same axis sample (as the
//! in-process cascade does); over a real bus its set-points arrive by the next one.
//!
//! The axis side's own watchdog commands every valve to zero while the axis enable is 0,
//! while any cylinder's set-points or the enable are stale (not received for N controller
//! samples), and, latched, after an e-stop frame.

use excavator_control::axis::{AxisControllers, AxisOutput, Setpoint};
use excavator_control::{ControllerGains, Machine, Sensors};
use excavator_sim::plant::{Plant, PlantError};
use excavator_sim::rng::Rng;
use excavator_sim::sensors::SensorModel;
use excavator_sim::tasks::{Phase, Task};
use excavator_spec::ir::{Direction, SignalKind};

use excavator_can::bus::CanBus;
use excavator_can::bus::MAX_FRAMES_PER_SAMPLE;
use excavator_can::codec::{Codec, MAX_SIGNALS};
use excavator_can::frame::{Micros, micros};
use excavator_can::pc::timeout_us;
use excavator_can::record::{EventLog, Source, clip, decode_or_count, encode_and_send, next_frame};
use excavator_can::roles::{Roles, setpoint_fields};

/// Counts of what the machine received and did.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct MachineCounters {
    pub axis_samples: u64,
    pub frames: u64,
    pub bad_frames: u64,
    pub unknown_ids: u64,
    pub bus_errors: u64,
    /// Sensor values clipped to their signal's declared range (a saturated transducer).
    pub clamped: u64,
    /// Axis samples with the valves held at zero by the axis watchdog.
    pub safe_samples: u64,
    pub frames_sent: u64,
    /// Sensor frames not sent because a value was not a number.
    pub unsent: u64,
}

/// Why the valves are held at zero.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Hold {
    /// No set-points yet.
    NotStarted,
    Disabled,
    Stale,
    EmergencyStop,
    /// The machine node was asked to stop (a signal): latched.
    Stopped,
}

impl Hold {
    pub fn word(self) -> &'static str {
        match self {
            Hold::NotStarted => "not_started",
            Hold::Disabled => "disabled",
            Hold::Stale => "stale_setpoints",
            Hold::EmergencyStop => "emergency_stop",
            Hold::Stopped => "stopped",
        }
    }
}

/// One axis sample of the machine.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Actuation {
    /// The valve voltages applied, V.
    pub voltages: [f64; 3],
    /// Why they are zero, if the watchdog holds them.
    pub hold: Option<Hold>,
    pub axis: AxisOutput,
}

pub struct MachineNode<P, A, C> {
    pub plant: Plant<P>,
    sensor_model: SensorModel,
    rng: Rng,
    axis_machine: A,
    pub axes: AxisControllers,
    codec: C,
    roles: Roles,
    axis_period: Micros,
    timeout: Micros,
    next_send: Vec<Micros>,
    /// Per cylinder: the last set-point and when it arrived.
    setpoints: [Option<(Setpoint, Micros)>; 3],
    /// The axis enable and when it arrived.
    enable: Option<(bool, Micros)>,
    estop_heard: bool,
    /// The machine's own e-stop button (see [`MachineNode::press_estop`]).
    estop_pressed: bool,
    /// Asked to stop (see [`MachineNode::stop`]).
    stopped: bool,
    sensors: Option<Sensors>,
    hold: Option<Hold>,
    /// The environment's script (when to dump the bucket): the simulator's world, not
    /// information the controller has.
    world: Option<Task>,
    pub counters: MachineCounters,
    pub events: EventLog,
}

impl<P: Machine, A: Machine, C: Codec> MachineNode<P, A, C> {
    /// `axis_machine` is the model the axis controllers run on (the generated code of a
    /// built-in machine, or the reference model); `timeout_samples` is N of the axis
    /// watchdog, in controller samples.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        plant: Plant<P>,
        sensor_model: SensorModel,
        seed: u64,
        axis_machine: A,
        gains: &ControllerGains,
        codec: C,
        timeout_samples: u32,
        world: Option<Task>,
    ) -> Result<Self, Vec<String>> {
        let roles = Roles::new(codec.layout())?;
        let axes = AxisControllers::new(&axis_machine, gains);
        let n = codec.layout().messages.len();
        Ok(MachineNode {
            plant,
            sensor_model,
            rng: Rng::new(seed),
            axes,
            axis_machine,
            codec,
            roles,
            axis_period: micros(gains.axis_sample_time),
            timeout: timeout_us(timeout_samples, gains.sample_time),
            next_send: vec![0; n],
            setpoints: [None; 3],
            enable: None,
            estop_heard: false,
            estop_pressed: false,
            stopped: false,
            sensors: None,
            hold: Some(Hold::NotStarted),
            world,
            counters: MachineCounters::default(),
            events: EventLog::default(),
        })
    }

    /// The machine's e-stop button: the valves go to zero at once (latched), and the e-stop
    /// message goes out at the next [`MachineNode::sense`] rather than at its next cycle.
    pub fn press_estop(&mut self, now: Micros) {
        if !self.estop_pressed {
            self.estop_pressed = true;
            self.events.push(now, Source::Machine, "estop_button", "pressed: valves to zero (latched)".into());
            if let Some((m, _)) = self.roles.emergency_stop {
                self.next_send[m] = now;
            }
        }
    }

    /// The node is going away (`sim-machine` got a signal): every valve to zero from this
    /// axis sample on, latched, so the plant is left still; `why` is logged.
    pub fn stop(&mut self, now: Micros, why: &str) {
        if !self.stopped {
            self.stopped = true;
            self.events.push(now, Source::Machine, "stopped", format!("{why}: valves to zero (latched)"));
        }
    }

    pub fn estop_pressed(&self) -> bool {
        self.estop_pressed
    }

    pub fn axis_sample_time(&self) -> Micros {
        self.axis_period
    }

    pub fn codec(&self) -> &C {
        &self.codec
    }

    /// The first half of an axis sample: sensors, observers, the status frames due.
    pub fn sense(&mut self, now: Micros, bus: &mut impl CanBus) {
        self.counters.axis_samples += 1;
        if self.counters.axis_samples == 1 {
            // The cycles start with the node (a wall-clock start is not a multiple of them).
            self.next_send.iter_mut().for_each(|t| *t = now);
        }
        let s = self.sensor_model.read(&self.plant, &mut self.rng);
        let p = *self.axis_machine.parameters();
        let readings = s.joint_angles.iter().chain(&s.head_pressures).chain(&s.rod_pressures);
        let forces_needed = (0..3).filter(|i| p.cylinders[*i].load_pin).map(|i| s.ram_forces[i]);
        let finite = readings.copied().chain(forces_needed).all(f64::is_finite);
        if finite {
            self.axes.observe(&self.axis_machine, &s);
        }
        self.sensors = finite.then_some(s);
        let layout = self.codec.layout();
        let mut mean_forces: Option<[f64; 3]> = None;
        for k in 0..self.roles.sensor_messages.len() {
            let m = self.roles.sensor_messages[k];
            if now < self.next_send[m] {
                continue;
            }
            let cycle = micros(layout.messages[m].cycle_time).max(1);
            // The next cycle after now (one step, however far behind: a wall-clock start).
            self.next_send[m] += (now - self.next_send[m]) / cycle * cycle + cycle;
            let signals = &layout.messages[m].signals;
            let mut values = [0.0; MAX_SIGNALS];
            let mut sendable = true;
            for (i, signal) in signals.iter().enumerate() {
                let v = match signal.kind {
                    SignalKind::JointAngle(j) => s.joint_angles[j.index()],
                    SignalKind::RamForce(j) => {
                        let means = *mean_forces.get_or_insert_with(|| self.axes.take_mean_forces());
                        means[j.index()]
                    }
                    SignalKind::PistonVelocity(j) => self.axes.velocities()[j.index()],
                    SignalKind::HeadPressure(j) => s.head_pressures[j.index()],
                    SignalKind::RodPressure(j) => s.rod_pressures[j.index()],
                    SignalKind::SupplyPressure => self.plant.supply_pressure,
                    SignalKind::SpoolPosition(j) => {
                        let c = &p.cylinders[j.index()];
                        let u = self.plant.state.spool[j.index()];
                        if u >= 0.0 {
                            u / c.voltage_max.abs().max(f64::MIN_POSITIVE)
                        } else {
                            -u / c.voltage_min.min(-f64::MIN_POSITIVE)
                        }
                    }
                    SignalKind::EmergencyStop => f64::from(u8::from(self.estop_pressed)),
                    _ => 0.0,
                };
                if !v.is_finite() {
                    sendable = false;
                    self.events.push(
                        now,
                        Source::Machine,
                        "not_a_number",
                        format!("{}.{} is {v}: frame not sent", layout.messages[m].name, signal.name),
                    );
                    break;
                }
                values[i] = clip(
                    v,
                    &layout.messages[m].name,
                    signal,
                    now,
                    Source::Machine,
                    &mut self.events,
                    &mut self.counters.clamped,
                );
            }
            if !sendable {
                self.counters.unsent += 1;
                continue;
            }
            let counts = (&mut self.counters.frames_sent, &mut self.counters.bus_errors);
            if let Err(text) = encode_and_send(
                &self.codec,
                bus,
                m,
                &values[..signals.len()],
                now,
                Source::Machine,
                &mut self.events,
                counts,
            ) {
                self.counters.unsent += 1;
                self.events.push(now, Source::Machine, "unsent", text);
            }
        }
    }

    fn receive(&mut self, now: Micros, bus: &mut impl CanBus) -> [bool; 3] {
        let mut fresh = [false; 3];
        let mut updated: [Setpoint; 3] = self.setpoints.map(|s| s.map_or(Setpoint::default(), |(s, _)| s));
        for _ in 0..MAX_FRAMES_PER_SAMPLE {
            let r = match next_frame(bus, now, Source::Machine, &mut self.events, &mut self.counters.bus_errors) {
                Ok(Some(r)) => r,
                Ok(None) => break,
                Err(e) => {
                    self.events.push(now, Source::Machine, "bus_error", e.to_string());
                    break;
                }
            };
            self.counters.frames += 1;
            let c = &mut self.counters;
            let Ok(d) = decode_or_count(
                &self.codec,
                &r,
                now,
                Source::Machine,
                &mut self.events,
                &mut c.unknown_ids,
                &mut c.bad_frames,
            ) else {
                continue;
            };
            let message = &self.codec.layout().messages[d.message];
            if message.direction == Direction::Sensor {
                // Another node's status or an e-stop: only the e-stop concerns the axes.
                if let Some((m, s)) = self.roles.emergency_stop
                    && m == d.message
                    && d.values[s] != 0.0
                    && !self.estop_heard
                {
                    self.estop_heard = true;
                    self.events.push(
                        now,
                        Source::Machine,
                        "emergency_stop",
                        format!("{}: valves to zero (latched)", r.frame),
                    );
                }
                continue;
            }
            for (s, &value) in d.values().iter().enumerate() {
                let slot = (d.message, s);
                if slot == self.roles.enable {
                    self.enable = Some((value != 0.0, r.time));
                }
                for (i, sp) in self.roles.setpoints.iter().enumerate() {
                    if let Some(k) = sp.field(slot) {
                        *setpoint_fields(&mut updated[i])[k] = value;
                        fresh[i] = true;
                    }
                }
            }
        }
        if fresh.iter().any(|f| *f) {
            // A cylinder whose set-point did not come this time keeps its old one, moved on
            // at its rates since it arrived (what the axis controller did meanwhile).
            let all = [0, 1, 2].map(|i| {
                if fresh[i] {
                    updated[i]
                } else {
                    match self.setpoints[i] {
                        Some((s, at)) => {
                            let dt = now.saturating_sub(at) as f64 * 1e-6;
                            Setpoint {
                                position: s.position + dt * (s.velocity + 0.5 * dt * s.acceleration),
                                velocity: s.velocity + dt * s.acceleration,
                                ..s
                            }
                        }
                        None => updated[i],
                    }
                }
            });
            self.axes.set_setpoints(&all);
            for i in 0..3 {
                if fresh[i] {
                    self.setpoints[i] = Some((updated[i], now));
                }
            }
        }
        fresh
    }

    /// Why the valves must be held at zero now, if they must.
    fn watchdog(&self, now: Micros) -> Option<Hold> {
        if self.stopped {
            return Some(Hold::Stopped);
        }
        if self.estop_heard || self.estop_pressed {
            return Some(Hold::EmergencyStop);
        }
        let stale = |at: Micros| now.saturating_sub(at) > self.timeout;
        match self.enable {
            None => return Some(Hold::NotStarted),
            Some((_, at)) if stale(at) => return Some(Hold::Stale),
            Some((false, _)) => return Some(Hold::Disabled),
            Some((true, _)) => {}
        }
        for s in &self.setpoints {
            match s {
                None => return Some(Hold::NotStarted),
                Some((_, at)) if stale(*at) => return Some(Hold::Stale),
                Some(_) => {}
            }
        }
        None
    }

    /// The second half of an axis sample: the frames that arrived, the watchdog, the
    /// cylinder controllers, and the plant advanced by one axis sample.
    pub fn actuate(&mut self, now: Micros, bus: &mut impl CanBus) -> Result<Actuation, PlantError> {
        self.receive(now, bus);
        let hold = self.watchdog(now);
        if hold != self.hold {
            let text = match hold {
                Some(h) => format!("valves held at zero ({})", h.word()),
                None => "valves follow the set-points".to_owned(),
            };
            self.events.push(now, Source::Machine, "axis_watchdog", text);
            self.hold = hold;
        }
        let mut axis = AxisOutput::default();
        if let Some(s) = &self.sensors {
            self.axes.control(s, &mut axis);
        }
        let voltages = if hold.is_some() || self.sensors.is_none() {
            self.counters.safe_samples += 1;
            [0.0; 3]
        } else {
            axis.voltages
        };
        let dt = self.axis_period as f64 * 1e-6;
        self.plant.advance(&voltages, dt)?;
        if let Some(task) = &self.world
            && task.reference(now as f64 * 1e-6).1 == Phase::Dumping
        {
            self.plant.dump(dt);
        }
        Ok(Actuation { voltages, hold, axis })
    }
}
