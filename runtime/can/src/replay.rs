//! A candump log decoded with a machine's layout back into signals: one row per instant at
//! which frames arrived, each signal its latest value, as a CSV of `signal [unit]` columns.
//! Malformed lines and frames that do not decode are kept with their line, never used.
//! Frames are replayed in time order: frames that go back in time are counted and sorted
//! (a reversed log is a log, not one row); a log of several interfaces is replayed one
//! interface at a time.

use std::fmt::Write as _;

use excavator_ir::ir::{CanLayout, SignalKind};

use crate::bus::CanBus;
use crate::candump::{Log, LogError, LogReplay, OutOfOrder, read_log};
use crate::codec::{Codec, DecodeError, Explain};

/// A decoded log.
#[derive(Clone, Debug, Default)]
pub struct Replay {
    /// Every signal of the layout, as (message, signal) indices, in layout order.
    pub columns: Vec<(usize, usize)>,
    /// µs since the first frame, and each column's latest value then (`None` before the
    /// signal's first frame). Only [`decode`] keeps them; [`decode_log`] hands each row to
    /// its caller instead.
    pub rows: Vec<(u64, Vec<Option<f64>>)>,
    /// How many rows there were.
    pub row_count: usize,
    /// Frames decoded (of the interface replayed).
    pub frames: usize,
    /// Lines that are not candump `-l` lines.
    pub malformed: Vec<LogError>,
    /// Frames that are not in the layout or do not decode, with their line and why.
    pub unused: Vec<LogError>,
    /// Frames earlier than a frame before them in the file: the frames were sorted by time.
    pub out_of_order: OutOfOrder,
    /// Frames of interfaces other than the one replayed (not used).
    pub other_interfaces: usize,
    /// The lines of the log.
    pub lines: usize,
}

/// Why a log cannot be replayed as asked.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum ReplayError {
    /// Frames from several interfaces and none chosen: two buses' frames in one time series
    /// would mix two machines (or a machine and its neighbours).
    SeveralInterfaces(Vec<(String, usize)>),
    /// The interface asked for has no frames in the log.
    NoSuchInterface { name: String, present: Vec<(String, usize)> },
}

fn interfaces_text(present: &[(String, usize)]) -> String {
    present
        .iter()
        .map(|(name, n)| format!("{name} ({n} frame{})", if *n == 1 { "" } else { "s" }))
        .collect::<Vec<_>>()
        .join(", ")
}

impl std::fmt::Display for ReplayError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ReplayError::SeveralInterfaces(present) => write!(
                f,
                "the log has frames from {} interfaces: {}; choose one with --interface",
                present.len(),
                interfaces_text(present)
            ),
            ReplayError::NoSuchInterface { name, present } if present.is_empty() => {
                write!(f, "--interface {name}: the log has no frames at all")
            }
            ReplayError::NoSuchInterface { name, present } => {
                write!(
                    f,
                    "--interface {name}: the log has no frames from it; its interfaces are {}",
                    interfaces_text(present)
                )
            }
        }
    }
}

impl std::error::Error for ReplayError {}

/// Chooses the frames to replay: those of `interface`, or, without one, of the log's only
/// interface. Then sorts them by time (see [`Log::sort_by_time`]). Returns the frames of
/// other interfaces that were dropped and what was out of order.
pub fn prepare(log: &mut Log, interface: Option<&str>) -> Result<(usize, OutOfOrder), ReplayError> {
    let dropped = match interface {
        Some(name) => {
            if !log.interfaces.iter().any(|(n, _)| n == name) {
                return Err(ReplayError::NoSuchInterface { name: name.to_owned(), present: log.interfaces.clone() });
            }
            log.keep_interface(name)
        }
        None if log.interfaces.len() > 1 => return Err(ReplayError::SeveralInterfaces(log.interfaces.clone())),
        None => 0,
    };
    Ok((dropped, log.sort_by_time()))
}

/// Every signal of `layout`, as (message, signal) indices, in layout order: the columns.
pub fn columns(layout: &CanLayout) -> Vec<(usize, usize)> {
    layout.messages.iter().enumerate().flat_map(|(m, msg)| (0..msg.signals.len()).map(move |s| (m, s))).collect()
}

/// Decodes the frames of `log` (chosen and sorted by [`prepare`]) with `codec`, whose
/// layout is `layout`; each row goes to `row` as it is complete (µs since the first frame,
/// each column's latest value), so that a long log is never held as rows. The log's
/// malformed lines are moved into the result.
pub fn decode_log<C: Codec>(
    log: Log,
    codec: &C,
    layout: &CanLayout,
    mut row: impl FnMut(u64, &[Option<f64>]),
) -> Replay {
    let columns = columns(layout);
    let mut latest: Vec<Option<f64>> = vec![None; columns.len()];
    let mut out = Replay { frames: log.records.len(), malformed: log.errors, lines: log.lines, ..Replay::default() };
    let start = log.records.first().map_or(0, |r| r.time);
    let mut replay = LogReplay::new(log.records);
    // The row being filled: its time, once a frame of that instant decoded.
    let mut pending: Option<u64> = None;
    while let Ok(Some(r)) = replay.recv() {
        let line = replay.last_record().map_or(0, |rec| rec.line);
        let t = r.time.saturating_sub(start);
        match codec.decode(&r.frame) {
            Ok(d) => {
                if let Some(p) = pending
                    && p != t
                {
                    row(p, &latest);
                    out.row_count += 1;
                }
                pending = Some(t);
                for (k, &(m, s)) in columns.iter().enumerate() {
                    if m == d.message {
                        latest[k] = Some(d.values[s]);
                    }
                }
            }
            Err(e) => {
                let kind =
                    if matches!(e, DecodeError::UnknownId { .. }) { "not in the layout" } else { "does not decode" };
                out.unused
                    .push(LogError { line, message: format!("{} {kind}: {} (not used)", r.frame, Explain(layout, e)) });
            }
        }
    }
    if let Some(p) = pending {
        row(p, &latest);
        out.row_count += 1;
    }
    out.columns = columns;
    out
}

/// Decodes the candump log `text` with `codec`, whose layout is `layout`, keeping the rows:
/// for logs in memory. Frames of every interface are used, sorted by time.
pub fn decode<C: Codec>(text: &str, codec: &C, layout: &CanLayout) -> Replay {
    // Reading from memory cannot fail.
    let mut log = read_log(text.as_bytes()).unwrap_or_default();
    let out_of_order = log.sort_by_time();
    let mut rows = Vec::new();
    let mut r = decode_log(log, codec, layout, |t, v| rows.push((t, v.to_vec())));
    r.rows = rows;
    r.out_of_order = out_of_order;
    r
}

/// Signals picked by kind from a decoded log and sampled on a uniform grid, for analyses
/// that need a time series (identification): the grid's step is the longest cycle time of
/// the messages that carry them, so that every signal is fresh at every point, and each
/// point is half a step after the frames of its cycle, which hold the values the sender
/// sampled together.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Resampled {
    /// s since the log's first frame.
    pub time: Vec<f64>,
    /// Per kind asked for, its value at each time.
    pub values: Vec<Vec<f64>>,
}

/// [`Resampled`] from the rows of [`decode_log`] (or [`Replay::rows`]); an error names the
/// kind the layout or the log does not have.
pub fn resample(
    rows: &[(u64, Vec<Option<f64>>)],
    columns: &[(usize, usize)],
    layout: &CanLayout,
    kinds: &[SignalKind],
) -> Result<Resampled, String> {
    let mut picked = Vec::with_capacity(kinds.len());
    let mut step = 0.0f64;
    for kind in kinds {
        let k = columns
            .iter()
            .position(|&(m, s)| layout.messages[m].signals[s].kind == *kind)
            .ok_or_else(|| format!("the CAN layout has no signal that carries {}", kind.spec_name()))?;
        step = step.max(layout.messages[columns[k].0].cycle_time);
        picked.push(k);
    }
    let first = rows.iter().position(|(_, v)| picked.iter().all(|&k| v[k].is_some()));
    let Some(first) = first else {
        let missing = picked.iter().zip(kinds).find(|(k, _)| rows.iter().all(|(_, v)| v[**k].is_none()));
        return Err(match missing {
            Some((_, kind)) => format!("the log has no frame that carries {}", kind.spec_name()),
            None => "the log has no rows".into(),
        });
    };
    let step_us = (step * 1e6).round().max(1.0) as u64;
    let last = rows.last().map_or(0, |r| r.0);
    let mut out = Resampled { time: Vec::new(), values: vec![Vec::new(); kinds.len()] };
    let mut at = first;
    let mut t = rows[first].0 + step_us / 2;
    while t <= last {
        while at + 1 < rows.len() && rows[at + 1].0 <= t {
            at += 1;
        }
        out.time.push(t as f64 / 1e6);
        for (series, &k) in out.values.iter_mut().zip(&picked) {
            series.push(rows[at].1[k].unwrap_or(f64::NAN));
        }
        t += step_us;
    }
    Ok(out)
}

/// The CSV header: `time [s]` then one `name [unit]` column per signal (`1` for a plain
/// number), with its newline.
pub fn csv_header(layout: &CanLayout, columns: &[(usize, usize)]) -> String {
    let mut csv = String::from("time [s]");
    for &(m, s) in columns {
        let signal = &layout.messages[m].signals[s];
        let unit = signal.kind.unit();
        let _ = write!(csv, ",{} [{}]", signal.name, if unit.is_empty() { "1" } else { unit });
    }
    csv.push('\n');
    csv
}

/// One CSV row, appended to `csv`: the time, s, then each value (empty before a signal's
/// first frame), with its newline.
pub fn csv_row(csv: &mut String, t: u64, values: &[Option<f64>]) {
    let _ = write!(csv, "{}.{:06}", t / 1_000_000, t % 1_000_000);
    for v in values {
        match v {
            Some(v) => {
                let _ = write!(csv, ",{v}");
            }
            None => csv.push(','),
        }
    }
    csv.push('\n');
}

impl Replay {
    /// The rows kept by [`decode`] as CSV (see [`csv_header`] and [`csv_row`]).
    pub fn csv(&self, layout: &CanLayout) -> String {
        let mut csv = csv_header(layout, &self.columns);
        for (t, values) in &self.rows {
            csv_row(&mut csv, *t, values);
        }
        csv
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::codec::LayoutCodec;

    fn pc05() -> CanLayout {
        let text = include_str!("../../../machine-specs/pc05.yaml");
        let source = excavator_spec::SourceFile::in_memory("pc05.yaml", "pc05.yaml", text);
        excavator_spec::load_source(source).unwrap_or_else(|d| panic!("{d}")).spec.can
    }

    #[test]
    fn a_log_becomes_rows_and_what_cannot_be_used_keeps_its_line() {
        let layout = pc05();
        let codec = LayoutCodec::new(&layout);
        // The enable (0x200) at two instants, a frame of no message, a line that is no frame.
        let log = "(1.000000) can0 200#01\n(1.000000) can0 7FF#00\nnot a candump line\n(1.010000) can0 200#00\n";
        let r = decode(log, &codec, &layout);
        assert_eq!((r.frames, r.rows.len()), (3, 2), "{r:?}");
        assert_eq!(r.malformed.iter().map(|e| e.line).collect::<Vec<_>>(), [3]);
        assert_eq!(r.unused.len(), 1);
        assert!(r.unused[0].line == 2 && r.unused[0].message.contains("not in the layout"), "{:?}", r.unused);
        let enable = r.columns.iter().position(|&(m, _)| layout.messages[m].name == "axis_command");
        let enable = enable.unwrap_or_else(|| panic!("no enable column"));
        assert_eq!((r.rows[0].1[enable], r.rows[1].1[enable]), (Some(1.0), Some(0.0)));
        let csv = r.csv(&layout);
        assert!(csv.starts_with("time [s],boom_angle [rad],"), "{csv}");
        assert!(csv.contains("\n0.010000,"), "{csv}");
    }

    /// Class 6 (logs and replay) of issue 18: a reversed log is three rows in time order,
    /// not one, and says how many frames went back; two interfaces need a choice.
    #[test]
    fn logs_a_reversed_log_is_sorted_and_interfaces_are_chosen() {
        let layout = pc05();
        let codec = LayoutCodec::new(&layout);
        let reversed = "(1.020000) can0 200#01\n(1.010000) can0 200#00\n(1.000000) can0 200#01\n";
        let r = decode(reversed, &codec, &layout);
        assert_eq!(r.rows.iter().map(|(t, _)| *t).collect::<Vec<_>>(), [0, 10_000, 20_000]);
        assert_eq!(r.out_of_order.frames, 2);
        assert_eq!(r.out_of_order.first, Some((2, 1_010_000, 1, 1_020_000)));

        let two = "(1.000000) can0 200#01\n(1.000000) can1 200#00\n(1.010000) can0 200#00\n";
        let mut log = read_log(two.as_bytes()).unwrap_or_default();
        let e = prepare(&mut log, None).err().map(|e| e.to_string()).unwrap_or_default();
        assert!(e.contains("2 interfaces: can0 (2 frames), can1 (1 frame); choose one with --interface"), "{e}");
        let e = prepare(&mut log, Some("can9")).err().map(|e| e.to_string()).unwrap_or_default();
        assert!(e.contains("--interface can9: the log has no frames from it"), "{e}");
        assert_eq!(prepare(&mut log, Some("can1")).ok().map(|p| p.0), Some(2));
        let mut rows = 0;
        let r = decode_log(log, &codec, &layout, |_, _| rows += 1);
        assert_eq!((r.frames, r.row_count, rows), (1, 1, 1));
    }

    #[test]
    fn signals_are_resampled_half_a_cycle_after_their_frames() {
        use excavator_ir::ir::Joint;
        let layout = pc05();
        let codec = LayoutCodec::new(&layout);
        // The boom status (0x181) at 0, 10 and 20 ms: angles 0.1, 0.2, 0.3 rad (1000 counts of 0.0001).
        let log = "(1.000000) can0 181#E803000000000000\n(1.010000) can0 181#D007000000000000\n(1.020000) can0 181#B80B000000000000\n(1.025000) can0 200#01\n";
        let r = decode(log, &codec, &layout);
        let s = resample(&r.rows, &r.columns, &layout, &[SignalKind::JointAngle(Joint::Boom)]).unwrap();
        assert_eq!(s.time, vec![0.005, 0.015, 0.025]);
        let angles: Vec<f64> = s.values[0].iter().map(|v| (v * 1e4).round() / 1e4).collect();
        assert_eq!(angles, vec![0.1, 0.2, 0.3]);
        let e = resample(&r.rows, &r.columns, &layout, &[SignalKind::RodPressure(Joint::Arm)]).unwrap_err();
        assert_eq!(e, "the log has no frame that carries rod_pressure.arm");
        let e = resample(&r.rows, &r.columns, &layout, &[SignalKind::SpoolPosition(Joint::Arm)]).unwrap_err();
        assert!(e.starts_with("the CAN layout has no signal that carries"), "{e}");
    }
}
