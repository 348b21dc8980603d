//! candump logs (can-utils `candump -l`, replayed by `canplayer`): one frame a line,
//! `(seconds.micros) interface ID#DATA`, e.g. `(1700000000.010000) can0 181#E803A00F0010F600`.
//! Standard identifiers have 3 hex digits, extended ones 8. A direction flag after the
//! frame (` R` or ` T`, from `candump -x` or python-can) is accepted and ignored.
//!
//! Reading reports every malformed line as `file:line: message` and goes on; remote and
//! CAN FD frames are reported too (this runtime uses classic data frames only).

use std::io::{self, Write};

use crate::bus::{BusError, CanBus};
use crate::frame::{Frame, Micros, Received, Timestamp};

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

/// One line of a log.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct LogRecord {
    /// 1-based.
    pub line: usize,
    pub time: Micros,
    pub interface: String,
    pub frame: Frame,
}

/// A malformed line.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct LogError {
    pub line: usize,
    pub message: String,
}

fn parse_time(s: &str) -> Result<Micros, String> {
    let inner = s
        .strip_prefix('(')
        .and_then(|x| x.strip_suffix(')'))
        .ok_or_else(|| format!("expected a timestamp (seconds.micros) in parentheses, got {s:?}"))?;
    let (sec, frac) = inner.split_once('.').ok_or_else(|| format!("the timestamp {s} has no fractional part"))?;
    if sec.is_empty() || !sec.bytes().all(|b| b.is_ascii_digit()) {
        return Err(format!("the timestamp {s} does not start with whole seconds"));
    }
    if frac.len() != 6 || !frac.bytes().all(|b| b.is_ascii_digit()) {
        return Err(format!("the timestamp {s} must have exactly six fractional digits (microseconds)"));
    }
    let sec: u64 = sec.parse().map_err(|_| format!("the timestamp {s} is too large"))?;
    let micros: u64 = frac.parse().map_err(|_| format!("the timestamp {s} is malformed"))?;
    sec.checked_mul(1_000_000)
        .and_then(|x| x.checked_add(micros))
        .ok_or_else(|| format!("the timestamp {s} is too large"))
}

fn parse_frame(s: &str) -> Result<Frame, String> {
    let (id, data) = s.split_once('#').ok_or_else(|| format!("expected ID#DATA, got {s:?}"))?;
    if data.starts_with('#') {
        return Err(format!("{s} is a CAN FD frame; this runtime uses classic CAN frames only"));
    }
    if data.starts_with('R') || data.starts_with('r') {
        return Err(format!("{s} is a remote frame; this runtime uses data frames only"));
    }
    let extended = match id.len() {
        3 => false,
        8 => true,
        n => {
            return Err(format!(
                "the identifier {id:?} has {n} hex digits; candump writes 3 (standard) or 8 (extended)"
            ));
        }
    };
    let id = u32::from_str_radix(id, 16).map_err(|_| format!("the identifier {id:?} is not hexadecimal"))?;
    if data.len() % 2 != 0 {
        return Err(format!("the data {data:?} has an odd number of hex digits"));
    }
    let mut bytes = [0u8; 8];
    let n = data.len() / 2;
    if n > 8 {
        return Err(format!("{n} data bytes in {s}; a classic CAN frame carries at most 8"));
    }
    for i in 0..n {
        bytes[i] = u8::from_str_radix(&data[2 * i..2 * i + 2], 16)
            .map_err(|_| format!("the data {data:?} is not hexadecimal"))?;
    }
    Frame::new(id, extended, &bytes[..n]).map_err(|e| format!("{s}: {e}"))
}

/// One line; `None` for a blank line.
pub fn parse_line(line: &str) -> Result<Option<(Micros, String, Frame)>, String> {
    let line = line.trim_end_matches(['\r', '\n']);
    if line.trim().is_empty() {
        return Ok(None);
    }
    let mut fields = line.split_whitespace();
    let (Some(time), Some(interface), Some(frame)) = (fields.next(), fields.next(), fields.next()) else {
        return Err(format!("expected \"(seconds.micros) interface ID#DATA\", got {line:?}"));
    };
    match fields.next() {
        None | Some("R") | Some("T") => {}
        Some(other) => return Err(format!("unexpected {other:?} after the frame")),
    }
    if let Some(other) = fields.next() {
        return Err(format!("unexpected {other:?} after the frame"));
    }
    Ok(Some((parse_time(time)?, interface.to_owned(), parse_frame(frame)?)))
}

/// Every frame of a log, and every malformed line.
pub fn parse_log(text: &str) -> (Vec<LogRecord>, Vec<LogError>) {
    let mut records = Vec::new();
    let mut errors = Vec::new();
    for (i, line) in text.lines().enumerate() {
        match parse_line(line) {
            Ok(Some((time, interface, frame))) => records.push(LogRecord { line: i + 1, time, interface, frame }),
            Ok(None) => {}
            Err(message) => errors.push(LogError { line: i + 1, message }),
        }
    }
    (records, errors)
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
        let (records, errors) = parse_log(&text);
        assert!(errors.is_empty(), "{errors:?}");
        let back: Vec<Received> = records.iter().map(|r| Received { frame: r.frame, time: r.time }).collect();
        assert_eq!(back, frames);
        assert!(records.iter().all(|r| r.interface == "vcan0"));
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
