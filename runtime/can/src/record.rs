//! What a run leaves behind: every frame on the bus as a candump log, the bus load, and
//! every event (watchdog trips, bad frames, injected faults) with its time and cause.

use std::fmt;
use std::io::{self, Write};
use std::sync::{Arc, Mutex};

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

/// Events a log keeps in memory (for the summary, tests and tools): the first of the
/// run. A busy bus can make many more (every unknown frame is one); those go only to the
/// [`EventSink`], so memory stays bounded however long the run.
pub const MEMORY_EVENTS: usize = 4096;

/// A node's events: the first [`MEMORY_EVENTS`] kept in memory, every one streamed to the
/// sink (the `.events` file) as it happens, when there is one.
#[derive(Clone, Debug, Default)]
pub struct EventLog {
    /// The first [`MEMORY_EVENTS`] events, in order.
    pub events: Vec<Event>,
    /// Events beyond those (in the sink only, if there is one).
    pub not_kept: u64,
    sink: Option<EventSink>,
}

impl EventLog {
    /// A log that streams every event to `sink` as well.
    pub fn streaming(sink: EventSink) -> EventLog {
        EventLog { sink: Some(sink), ..EventLog::default() }
    }

    pub fn push(&mut self, time: Micros, source: Source, kind: &'static str, detail: String) {
        self.keep(Event { time, source, kind, detail });
    }

    /// Adds an event made elsewhere (another node's, the fault injector's).
    pub fn keep(&mut self, event: Event) {
        if let Some(sink) = &self.sink {
            sink.write(&event);
        }
        if self.events.len() < MEMORY_EVENTS {
            self.events.push(event);
        } else {
            self.not_kept += 1;
        }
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

/// Where a run's events go as they happen, shared by its nodes: each event is written to
/// the file at once, as one whole line (the buffer holds that line only), so that a run
/// that is stopped or killed keeps every event up to its end, and the first write error is
/// kept for the end of the run.
#[derive(Clone)]
pub struct EventSink(Arc<Mutex<SinkState>>);

struct SinkState {
    out: Box<dyn Write + Send>,
    line: String,
    written: u64,
    error: Option<io::Error>,
}

impl fmt::Debug for EventSink {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("EventSink")
    }
}

impl EventSink {
    pub fn new(out: Box<dyn Write + Send>) -> EventSink {
        EventSink(Arc::new(Mutex::new(SinkState { out, line: String::new(), written: 0, error: None })))
    }

    fn write(&self, e: &Event) {
        let Ok(mut s) = self.0.lock() else { return };
        if s.error.is_some() {
            return;
        }
        let s = &mut *s;
        s.line.clear();
        use std::fmt::Write as _;
        let _ = writeln!(s.line, "{e}");
        match s.out.write_all(s.line.as_bytes()).and_then(|()| s.out.flush()) {
            Ok(()) => s.written += 1,
            Err(e) => s.error = Some(e),
        }
    }

    /// The events written, or the first write error of the run.
    pub fn finish(&self) -> io::Result<u64> {
        let mut s = self.0.lock().map_err(|_| io::Error::other("the events log's lock was poisoned"))?;
        if let Some(e) = s.error.take() {
            return Err(e);
        }
        s.out.flush()?;
        Ok(s.written)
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn signals_events_reach_the_sink_as_they_happen_and_memory_stays_bounded() {
        let path = std::env::temp_dir().join(format!("excavator-events-{}.events", std::process::id()));
        let on_disk = || std::fs::read_to_string(&path).unwrap();
        let sink = EventSink::new(Box::new(std::fs::File::create(&path).unwrap()));
        let (mut pc, mut machine) = (EventLog::streaming(sink.clone()), EventLog::streaming(sink.clone()));
        pc.push(1, Source::Pc, "safe_state", "interrupted (SIGTERM)".into());
        // On disk before the run ends: a kill after this keeps it.
        assert_eq!(on_disk(), "(0.000001) pc safe_state: interrupted (SIGTERM)\n");
        let n = MEMORY_EVENTS as u64 + 10;
        for k in 0..n {
            machine.push(2 + k, Source::Machine, "unknown_id", format!("frame {k}"));
        }
        assert_eq!(machine.events.len(), MEMORY_EVENTS);
        assert_eq!(machine.not_kept, 10);
        assert_eq!(sink.finish().unwrap(), n + 1);
        let text = on_disk();
        assert_eq!(text.lines().count() as u64, n + 1);
        assert!(text.ends_with(&format!("frame {}\n", n - 1)));
        let _ = std::fs::remove_file(&path);
    }

    /// A file on a full disk.
    struct Full;

    impl Write for Full {
        fn write(&mut self, _: &[u8]) -> io::Result<usize> {
            Err(io::Error::from(io::ErrorKind::StorageFull))
        }
        fn flush(&mut self) -> io::Result<()> {
            Ok(())
        }
    }

    #[test]
    fn outputs_the_first_write_error_of_the_events_is_kept_for_the_end() {
        let sink = EventSink::new(Box::new(Full));
        let mut log = EventLog::streaming(sink.clone());
        log.push(1, Source::Pc, "bad_frame", "x".into());
        log.push(2, Source::Pc, "bad_frame", "y".into());
        assert_eq!(log.events.len(), 2, "memory keeps them all the same");
        assert_eq!(sink.finish().map_err(|e| e.kind()), Err(io::ErrorKind::StorageFull));
    }
}
