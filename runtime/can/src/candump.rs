//! candump logs (can-utils `candump -l`, replayed by `canplayer`): one frame a line,
//! `(seconds.micros) interface ID#DATA`, e.g. `(1700000000.010000) can0 181#E803A00F0010F600`.
//! Standard identifiers have 3 hex digits, extended ones 8. A direction flag after the
//! frame (` R` or ` T`, from `candump -x` or python-can) is accepted and ignored.
//!
//! Reading reports every malformed line as `file:line: message` and goes on; remote and
//! CAN FD frames are reported too (this runtime uses classic data frames only). Identifier
//! and data are strict hexadecimal (no sign, no spaces). Lines are bounded
//! ([`MAX_LINE_BYTES`]) and so is the log ([`MAX_LOG_BYTES`]); a line that is too long or
//! not text (binary junk) is one malformed line, and the lines after it are read.

use std::io::{self, BufRead, Write};

use crate::bus::{BusError, CanBus};
use crate::frame::{Frame, Micros, Received, Timestamp};
use crate::lines::{BoundedLines, Line, quote};

/// Writes frames as candump lines.
pub struct CandumpWriter<W: Write> {
    out: W,
    interface: String,
}

impl<W: Write> CandumpWriter<W> {
    /// `interface` names the bus in every line (`vcan0`, `virtual`); spaces are not allowed
    /// in it and become `_`.
    pub fn new(out: W, interface: &str) -> CandumpWriter<W> {
        let interface =
            if interface.is_empty() { "can".to_owned() } else { interface.replace(char::is_whitespace, "_") };
        CandumpWriter { out, interface }
    }

    pub fn write(&mut self, r: &Received) -> io::Result<()> {
        writeln!(self.out, "({}) {} {}", Timestamp(r.time), self.interface, r.frame)
    }

    pub fn flush(&mut self) -> io::Result<()> {
        self.out.flush()
    }
}

/// One frame of a log.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct LogRecord {
    /// 1-based.
    pub line: usize,
    pub time: Micros,
    /// Index into [`Log::interfaces`].
    pub interface: usize,
    pub frame: Frame,
}

/// A malformed line.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct LogError {
    pub line: usize,
    pub message: String,
}

/// The longest line a log may have, bytes. A classic frame's line is under 70 (an
/// interface name has at most 15 bytes on Linux); anything this long is not a candump line.
pub const MAX_LINE_BYTES: usize = 1024;

/// The largest log read, bytes: 256 MiB, some 7 million frames (about two and a half hours
/// of the PC05's bus, 810 frames a second at 36 bytes a line). A longer log can be split
/// at any line (`split -l`) and each part replayed.
pub const MAX_LOG_BYTES: u64 = 256 * 1024 * 1024;

/// A log read: its frames in the order of the file, its malformed lines, and the
/// interfaces its frames came from.
#[derive(Clone, Debug, Default)]
pub struct Log {
    pub records: Vec<LogRecord>,
    pub errors: Vec<LogError>,
    /// The lines read (blank ones included).
    pub lines: usize,
    /// Each interface named in the log, in order of first appearance, with its frames.
    pub interfaces: Vec<(String, usize)>,
    /// Reading stopped at [`MAX_LOG_BYTES`] with more to read.
    pub truncated: bool,
}

/// Frames whose time is earlier than that of a frame before them in the file.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct OutOfOrder {
    pub frames: usize,
    /// The first: its line and time, and the line and time of the latest frame before it.
    pub first: Option<(usize, Micros, usize, Micros)>,
}

impl Log {
    /// Counts the frames that are earlier than a frame before them, then sorts the frames by
    /// time (a stable sort: frames of the same instant keep their order in the file).
    /// A real-time log has a few such frames (a received frame's kernel timestamp can
    /// precede a frame sent just before it was read); a reversed or spliced log has many.
    pub fn sort_by_time(&mut self) -> OutOfOrder {
        let mut out = OutOfOrder::default();
        let mut latest: Option<(usize, Micros)> = None;
        for r in &self.records {
            match latest {
                Some((line, t)) if r.time < t => {
                    out.frames += 1;
                    out.first.get_or_insert((r.line, r.time, line, t));
                }
                _ => latest = Some((r.line, r.time)),
            }
        }
        if out.frames > 0 {
            self.records.sort_by_key(|r| r.time);
        }
        out
    }

    /// The name of a record's interface.
    pub fn interface_of(&self, r: &LogRecord) -> &str {
        self.interfaces.get(r.interface).map_or("", |(name, _)| name.as_str())
    }

    /// Keeps only the frames of interface `name`; how many frames were dropped.
    pub fn keep_interface(&mut self, name: &str) -> usize {
        let Some(k) = self.interfaces.iter().position(|(n, _)| n == name) else {
            let dropped = self.records.len();
            self.records.clear();
            return dropped;
        };
        let before = self.records.len();
        self.records.retain(|r| r.interface == k);
        before - self.records.len()
    }
}

fn is_hex(s: &str) -> bool {
    !s.is_empty() && s.bytes().all(|b| b.is_ascii_hexdigit())
}

fn parse_time(s: &str) -> Result<Micros, String> {
    let inner = s
        .strip_prefix('(')
        .and_then(|x| x.strip_suffix(')'))
        .ok_or_else(|| format!("expected a timestamp (seconds.micros) in parentheses, got {}", quote(s)))?;
    let q = quote(s);
    let (sec, frac) = inner.split_once('.').ok_or_else(|| format!("the timestamp {q} has no fractional part"))?;
    if sec.is_empty() || !sec.bytes().all(|b| b.is_ascii_digit()) {
        return Err(format!("the timestamp {q} does not start with whole seconds"));
    }
    if frac.len() != 6 || !frac.bytes().all(|b| b.is_ascii_digit()) {
        return Err(format!("the timestamp {q} must have exactly six fractional digits (microseconds)"));
    }
    let sec: u64 = sec.parse().map_err(|_| format!("the timestamp {q} is too large"))?;
    let micros: u64 = frac.parse().map_err(|_| format!("the timestamp {q} is malformed"))?;
    sec.checked_mul(1_000_000)
        .and_then(|x| x.checked_add(micros))
        .ok_or_else(|| format!("the timestamp {q} is too large"))
}

fn parse_frame(s: &str) -> Result<Frame, String> {
    let q = quote(s);
    let (id, data) = s.split_once('#').ok_or_else(|| format!("expected ID#DATA, got {q}"))?;
    if data.starts_with('#') {
        return Err(format!("{q} is a CAN FD frame; this runtime uses classic CAN frames only"));
    }
    if data.starts_with('R') || data.starts_with('r') {
        return Err(format!("{q} is a remote frame; this runtime uses data frames only"));
    }
    // Only the digits 0-9 and a-f/A-F: from_str_radix alone would take a sign ("+1"), and
    // slicing a field with a non-ASCII character in it by bytes would split the character.
    if !is_hex(id) {
        return Err(format!("the identifier {} is not hexadecimal (0-9, A-F only)", quote(id)));
    }
    let extended = match id.len() {
        3 => false,
        8 => true,
        n => {
            return Err(format!(
                "the identifier {} has {n} hex digits; candump writes 3 (standard) or 8 (extended)",
                quote(id)
            ));
        }
    };
    let id = u32::from_str_radix(id, 16).map_err(|_| format!("the identifier {} is not hexadecimal", quote(id)))?;
    if !data.is_empty() && !is_hex(data) {
        return Err(format!("the data {} is not hexadecimal (0-9, A-F only)", quote(data)));
    }
    if data.len() % 2 != 0 {
        return Err(format!("the data {} has an odd number of hex digits", quote(data)));
    }
    let n = data.len() / 2;
    if n > 8 {
        return Err(format!("{n} data bytes in {q}; a classic CAN frame carries at most 8"));
    }
    let mut bytes = [0u8; 8];
    for (i, pair) in data.as_bytes().chunks_exact(2).enumerate() {
        let digit = |b: u8| (b as char).to_digit(16).unwrap_or(0) as u8;
        bytes[i] = digit(pair[0]) << 4 | digit(pair[1]);
    }
    Frame::new(id, extended, &bytes[..n]).map_err(|e| format!("{q}: {e}"))
}

/// One line: its time, interface and frame; `None` for a blank line.
pub fn parse_line(line: &str) -> Result<Option<(Micros, &str, Frame)>, String> {
    let line = line.trim_end_matches(['\r', '\n']);
    if line.trim().is_empty() {
        return Ok(None);
    }
    let mut fields = line.split_whitespace();
    let (Some(time), Some(interface), Some(frame)) = (fields.next(), fields.next(), fields.next()) else {
        return Err(format!("expected \"(seconds.micros) interface ID#DATA\", got {}", quote(line)));
    };
    match fields.next() {
        None | Some("R") | Some("T") => {}
        Some(other) => return Err(format!("unexpected {} after the frame", quote(other))),
    }
    if let Some(other) = fields.next() {
        return Err(format!("unexpected {} after the frame", quote(other)));
    }
    Ok(Some((parse_time(time)?, interface, parse_frame(frame)?)))
}

/// Reads a log line by line: every line bounded ([`MAX_LINE_BYTES`]), the whole at most
/// [`MAX_LOG_BYTES`]; a line that is too long, not text or not a candump line is an error
/// with its number, and the lines after it are read all the same.
pub fn read_log(reader: impl BufRead) -> io::Result<Log> {
    let mut lines = BoundedLines::with_total(reader, MAX_LINE_BYTES, MAX_LOG_BYTES);
    let mut log = Log::default();
    while let Some((n, line)) = lines.next_line()? {
        let text = match line {
            Line::Text(t) => t,
            other => {
                let message = other.problem(MAX_LINE_BYTES).unwrap_or_default();
                log.errors.push(LogError { line: n, message });
                continue;
            }
        };
        match parse_line(&text) {
            Ok(Some((time, interface, frame))) => {
                let k = match log.interfaces.iter().position(|(name, _)| name == interface) {
                    Some(k) => k,
                    None => {
                        log.interfaces.push((interface.to_owned(), 0));
                        log.interfaces.len() - 1
                    }
                };
                log.interfaces[k].1 += 1;
                log.records.push(LogRecord { line: n, time, interface: k, frame });
            }
            Ok(None) => {}
            Err(message) => log.errors.push(LogError { line: n, message }),
        }
    }
    log.lines = lines.line_number();
    log.truncated = lines.truncated();
    Ok(log)
}

/// Every frame of a log in memory, and every malformed line.
pub fn parse_log(text: &str) -> (Vec<LogRecord>, Vec<LogError>) {
    // Reading from memory cannot fail.
    let log = read_log(text.as_bytes()).unwrap_or_default();
    (log.records, log.errors)
}

/// A log played back as a bus: [`CanBus::recv`] hands out the frames whose time has come
/// (see [`LogReplay::set_time`]; without it, all of them in order). Frames sent to it are
/// counted and dropped.
pub struct LogReplay {
    records: Vec<LogRecord>,
    next: usize,
    now: Option<Micros>,
    pub sent: u64,
}

impl LogReplay {
    pub fn new(records: Vec<LogRecord>) -> LogReplay {
        LogReplay { records, next: 0, now: None, sent: 0 }
    }

    /// From now on only frames logged at or before `now` are received.
    pub fn set_time(&mut self, now: Micros) {
        self.now = Some(now);
    }

    /// The record the last received frame came from.
    pub fn last_record(&self) -> Option<&LogRecord> {
        self.next.checked_sub(1).and_then(|i| self.records.get(i))
    }

    pub fn remaining(&self) -> usize {
        self.records.len() - self.next
    }
}

impl CanBus for LogReplay {
    fn send(&mut self, _frame: &Frame) -> Result<(), BusError> {
        self.sent += 1;
        Ok(())
    }

    fn recv(&mut self) -> Result<Option<Received>, BusError> {
        let Some(r) = self.records.get(self.next) else { return Ok(None) };
        if self.now.is_some_and(|now| r.time > now) {
            return Ok(None);
        }
        self.next += 1;
        Ok(Some(Received { frame: r.frame, time: r.time }))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn written_lines_parse_back() {
        let mut out = Vec::new();
        let mut w = CandumpWriter::new(&mut out, "vcan0");
        let frames = [
            Received { frame: Frame::new(0x181, false, &[1, 2, 3, 4, 5, 6, 7, 8]).unwrap(), time: 10_000 },
            Received { frame: Frame::new(0x0CF0_0400, true, &[0xFC]).unwrap(), time: 1_700_000_000_000_001 },
            Received { frame: Frame::new(0x080, false, &[]).unwrap(), time: 0 },
        ];
        for f in &frames {
            w.write(f).unwrap();
        }
        let text = String::from_utf8(out).unwrap();
        assert_eq!(text.lines().next(), Some("(0.010000) vcan0 181#0102030405060708"));
        let log = read_log(text.as_bytes()).unwrap();
        assert!(log.errors.is_empty(), "{:?}", log.errors);
        let back: Vec<Received> = log.records.iter().map(|r| Received { frame: r.frame, time: r.time }).collect();
        assert_eq!(back, frames);
        assert!(log.records.iter().all(|r| log.interface_of(r) == "vcan0"));
        assert_eq!(log.interfaces, [("vcan0".to_owned(), 3)]);
    }

    #[test]
    fn malformed_lines_are_reported_with_their_numbers() {
        let text = "(0.000000) can0 181#00\n\
                    garbage\n\
                    (1.5) can0 181#00\n\
                    (0.010000) can0 1810#00\n\
                    (0.010000) can0 181#0\n\
                    (0.010000) can0 181#R\n\
                    (0.010000) can0 181##100\n\
                    (0.010000) can0 181#000000000000000000\n\
                    (0.010000) can0 800#00\n\
                    (0.010000) can0 181#ZZ\n\
                    \n\
                    (0.020000) can0 181#01 R\n\
                    (0.020000) can0 181#01 X\n";
        let (records, errors) = parse_log(text);
        assert_eq!(records.iter().map(|r| r.line).collect::<Vec<_>>(), [1, 12]);
        let lines: Vec<usize> = errors.iter().map(|e| e.line).collect();
        assert_eq!(lines, [2, 3, 4, 5, 6, 7, 8, 9, 10, 13]);
        let text_of = |l: usize| errors.iter().find(|e| e.line == l).map(|e| e.message.clone()).unwrap_or_default();
        assert!(text_of(3).contains("six fractional digits"), "{}", text_of(3));
        assert!(text_of(4).contains("3 (standard) or 8 (extended)"), "{}", text_of(4));
        assert!(text_of(6).contains("remote frame"), "{}", text_of(6));
        assert!(text_of(7).contains("CAN FD"), "{}", text_of(7));
        assert!(text_of(8).contains("at most 8"), "{}", text_of(8));
        assert!(text_of(9).contains("exceeds 0x7FF"), "{}", text_of(9));
    }

    /// Class 1 (readers) of issue 18: a non-ASCII character in a field, a sign, a huge
    /// line and binary junk are each one malformed line; the lines around them are used.
    #[test]
    fn readers_hostile_fields_and_lines_are_malformed_lines_not_panics() {
        let mut text = String::from("(0.000000) can0 200#0\u{e9}1\n");
        text.push_str("(0.000000) can0 200#+1\n");
        text.push_str("(0.000000) can0 +20#01\n");
        text.push_str("(0.000000) can0 2\u{e9}#01\n");
        text.push_str("(0.000000) can0 200#-1\n");
        text.push_str(&format!("(0.000000) can0 200#{}\n", "0".repeat(100_000)));
        text.push_str("(0.010000) can0 200#01\n");
        let mut bytes = text.into_bytes();
        bytes.extend_from_slice(b"\x00\xff\xfe(0.02\n(0.020000) can0 200#00\n");
        let log = read_log(&bytes[..]).unwrap();
        assert_eq!(log.records.iter().map(|r| r.line).collect::<Vec<_>>(), [7, 9]);
        assert_eq!(log.errors.iter().map(|e| e.line).collect::<Vec<_>>(), [1, 2, 3, 4, 5, 6, 8]);
        let text_of = |l: usize| log.errors.iter().find(|e| e.line == l).map(|e| e.message.clone()).unwrap_or_default();
        for l in [1, 2, 3, 4, 5] {
            assert!(text_of(l).contains("is not hexadecimal (0-9, A-F only)"), "{l}: {}", text_of(l));
        }
        assert!(text_of(6).contains("more than the 1024 a line may have"), "{}", text_of(6));
        assert!(text_of(6).len() < 300, "the long line is quoted whole: {} bytes", text_of(6).len());
        assert!(text_of(8).contains("not UTF-8 text"), "{}", text_of(8));
        assert_eq!(log.lines, 9);
    }

    /// Class 6 (logs and replay) of issue 18: frames that go back in time are counted and
    /// sorted, and frames are kept per interface.
    #[test]
    fn logs_backwards_time_is_counted_and_sorted() {
        let text = "(2.000000) can0 181#01\n(1.000000) can1 182#02\n(1.500000) can0 183#03\n(3.000000) can0 184#04\n";
        let mut log = read_log(text.as_bytes()).unwrap();
        assert_eq!(log.interfaces, [("can0".to_owned(), 3), ("can1".to_owned(), 1)]);
        let o = log.sort_by_time();
        assert_eq!(o, OutOfOrder { frames: 2, first: Some((2, 1_000_000, 1, 2_000_000)) });
        assert_eq!(log.records.iter().map(|r| r.line).collect::<Vec<_>>(), [2, 3, 1, 4]);
        assert_eq!(log.sort_by_time().frames, 0);
        assert_eq!(log.keep_interface("can0"), 1);
        assert_eq!(log.records.iter().map(|r| r.line).collect::<Vec<_>>(), [3, 1, 4]);
        assert_eq!(log.keep_interface("can7"), 3);
    }

    #[test]
    fn a_replay_hands_out_frames_when_their_time_comes() {
        let (records, _) = parse_log("(0.000000) can0 181#00\n(0.010000) can0 182#00\n");
        let mut replay = LogReplay::new(records);
        replay.set_time(5_000);
        assert_eq!(replay.recv().unwrap().map(|r| r.frame.id()), Some(0x181));
        assert_eq!(replay.recv().unwrap(), None);
        replay.set_time(10_000);
        assert_eq!(replay.recv().unwrap().map(|r| r.frame.id()), Some(0x182));
        assert_eq!(replay.last_record().map(|r| r.line), Some(2));
        assert_eq!(replay.remaining(), 0);
    }
}
