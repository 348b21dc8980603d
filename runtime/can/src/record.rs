//! What a run leaves behind: every frame on the bus as a candump log, the bus load, and
//! every event (watchdog trips, bad frames, injected faults) with its time and cause.

use std::fmt;
use std::io::{self, Write};

use excavator_ir::ir::Signal;

use crate::bus::MAX_FRAMES_PER_SAMPLE;
use crate::bus::{BusError, CanBus};
use crate::candump::CandumpWriter;
use crate::codec::{Codec, DecodeError, Decoded, Explain};
use crate::frame::{Micros, Received, Timestamp};
use crate::meter::BusMeter;

/// Logs and meters every frame it is shown.
pub struct Recorder {
    log: Option<CandumpWriter<Box<dyn Write>>>,
    pub meter: BusMeter,
    error: Option<io::Error>,
}

impl Recorder {
    pub fn new(log: Option<CandumpWriter<Box<dyn Write>>>) -> Recorder {
        Recorder { log, meter: BusMeter::default(), error: None }
    }

    pub fn record(&mut self, r: &Received) {
        self.meter.record(&r.frame, r.time);
        if self.error.is_none()
            && let Some(log) = &mut self.log
            && let Err(e) = log.write(r)
        {
            self.error = Some(e);
        }
    }

    /// Flushes the log; the first write error of the run, if any.
    pub fn finish(&mut self) -> io::Result<()> {
        if let Some(e) = self.error.take() {
            return Err(e);
        }
        match &mut self.log {
            Some(log) => log.flush(),
            None => Ok(()),
        }
    }
}

/// Who noticed an event.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Source {
    Pc,
    Machine,
    /// The fault injector of a test or of `excavator sil --fault`.
    Injector,
}

impl Source {
    pub fn name(self) -> &'static str {
        match self {
            Source::Pc => "pc",
            Source::Machine => "machine",
            Source::Injector => "injector",
        }
    }
}

/// One line of the events log.
#[derive(Clone, Debug, PartialEq)]
pub struct Event {
    pub time: Micros,
    pub source: Source,
    /// A short, stable word for tests and tools: `safe_state`, `bad_frame`, `unknown_id`,
    /// `clamped`, `dropped`, …
    pub kind: &'static str,
    pub detail: String,
}

impl fmt::Display for Event {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "({}) {} {}: {}", Timestamp(self.time), self.source.name(), self.kind, self.detail)
    }
}

/// The run's events, in order.
#[derive(Clone, Debug, Default)]
pub struct EventLog {
    pub events: Vec<Event>,
}

impl EventLog {
    pub fn push(&mut self, time: Micros, source: Source, kind: &'static str, detail: String) {
        self.events.push(Event { time, source, kind, detail });
    }

    pub fn of_kind<'a>(&'a self, kind: &'a str) -> impl Iterator<Item = &'a Event> + 'a {
        self.events.iter().filter(move |e| e.kind == kind)
    }

    pub fn write_to(&self, mut out: impl Write) -> io::Result<()> {
        for e in &self.events {
            writeln!(out, "{e}")?;
        }
        out.flush()
    }
}

/// `value` clipped to the signal's declared range (never wrapped); a clip is counted and
/// logged.
#[allow(clippy::too_many_arguments)]
pub fn clip(
    value: f64,
    message: &str,
    signal: &Signal,
    now: Micros,
    source: Source,
    events: &mut EventLog,
    clamped: &mut u64,
) -> f64 {
    let c = value.clamp(signal.min, signal.max);
    if c != value {
        *clamped += 1;
        events.push(now, source, "clamped", format!("{message}.{}: {value} sent as {c}", signal.name));
    }
    c
}

/// Encodes message `m` and sends it, counting the frame in `sent` or a failed send in
/// `failed` (logged); a message that does not encode is returned as text.
#[allow(clippy::too_many_arguments)]
pub fn encode_and_send(
    codec: &impl Codec,
    bus: &mut impl CanBus,
    m: usize,
    values: &[f64],
    now: Micros,
    source: Source,
    events: &mut EventLog,
    (sent, failed): (&mut u64, &mut u64),
) -> Result<(), String> {
    let frame = codec.encode(m, values).map_err(|e| Explain(codec.layout(), e).to_string())?;
    match bus.send(&frame) {
        Ok(()) => *sent += 1,
        Err(e) => {
            *failed += 1;
            events.push(now, source, "send_failed", e.to_string());
        }
    }
    Ok(())
}

/// The next data frame waiting on the bus. Remote, error and FD frames are counted in
/// `bus_errors`, logged and skipped (at most [`MAX_FRAMES_PER_SAMPLE`] of them); `Err` is
/// a failing bus (counted too).
pub fn next_frame(
    bus: &mut impl CanBus,
    now: Micros,
    source: Source,
    events: &mut EventLog,
    bus_errors: &mut u64,
) -> Result<Option<Received>, BusError> {
    for _ in 0..MAX_FRAMES_PER_SAMPLE {
        match bus.recv() {
            Ok(r) => return Ok(r),
            Err(e @ BusError::NotADataFrame { .. }) => {
                *bus_errors += 1;
                events.push(now, source, "bus_error", e.to_string());
            }
            Err(e) => {
                *bus_errors += 1;
                return Err(e);
            }
        }
    }
    Ok(None)
}

/// Why a received frame is not used.
#[derive(Clone, Debug, PartialEq)]
pub enum Unused {
    /// Its identifier is not in the layout (another node's traffic).
    Unknown(String),
    /// A known message with a wrong length or an out-of-range value.
    Bad(String),
}

/// Decodes a received frame; one that does not decode is counted (`unknown` or `bad`),
/// logged (`unknown_id`, `bad_frame`), and returned as why it is not used.
#[allow(clippy::too_many_arguments)]
pub fn decode_or_count(
    codec: &impl Codec,
    r: &Received,
    now: Micros,
    source: Source,
    events: &mut EventLog,
    unknown: &mut u64,
    bad: &mut u64,
) -> Result<Decoded, Unused> {
    codec.decode(&r.frame).map_err(|e| {
        let text = format!("{} ({})", r.frame, Explain(codec.layout(), e));
        if let DecodeError::UnknownId { .. } = e {
            *unknown += 1;
            events.push(now, source, "unknown_id", text.clone());
            Unused::Unknown(text)
        } else {
            *bad += 1;
            events.push(now, source, "bad_frame", format!("{text}; not used"));
            Unused::Bad(text)
        }
    })
}
