//! What a run leaves behind: every frame on the bus as a candump log, the bus load, and
//! every event (watchdog trips, bad frames, injected faults) with its time and cause.

use std::fmt;
use std::io::{self, Write};

use crate::candump::CandumpWriter;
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
