//! A candump log decoded with a machine's layout back into signals: one row per instant at
//! which frames arrived, each signal its latest value, as a CSV of `signal [unit]` columns.
//! Malformed lines and frames that do not decode are kept with their line, never used.

use std::fmt::Write as _;

use excavator_ir::ir::CanLayout;

use crate::bus::CanBus;
use crate::candump::{LogError, LogReplay, parse_log};
use crate::codec::{Codec, DecodeError, Explain};

/// A decoded log.
#[derive(Clone, Debug, Default)]
pub struct Replay {
    /// Every signal of the layout, as (message, signal) indices, in layout order.
    pub columns: Vec<(usize, usize)>,
    /// µs since the first frame, and each column's latest value then (`None` before the
    /// signal's first frame).
    pub rows: Vec<(u64, Vec<Option<f64>>)>,
    /// Frames read from the log.
    pub frames: usize,
    /// Lines that are not candump `-l` lines.
    pub malformed: Vec<LogError>,
    /// Frames that are not in the layout or do not decode, with their line and why.
    pub unused: Vec<LogError>,
}

/// Decodes the candump log `text` with `codec`, whose layout is `layout`.
pub fn decode<C: Codec>(text: &str, codec: &C, layout: &CanLayout) -> Replay {
    let (records, malformed) = parse_log(text);
    let columns: Vec<(usize, usize)> =
        layout.messages.iter().enumerate().flat_map(|(m, msg)| (0..msg.signals.len()).map(move |s| (m, s))).collect();
    let mut latest: Vec<Option<f64>> = vec![None; columns.len()];
    let mut out = Replay { frames: records.len(), malformed, ..Replay::default() };
    let start = records.first().map_or(0, |r| r.time);
    let mut log = LogReplay::new(records);
    while let Ok(Some(r)) = log.recv() {
        let line = log.last_record().map_or(0, |rec| rec.line);
        match codec.decode(&r.frame) {
            Ok(d) => {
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
                continue;
            }
        }
        let t = r.time.saturating_sub(start);
        match out.rows.last_mut() {
            Some((time, values)) if *time == t => values.clone_from(&latest),
            _ => out.rows.push((t, latest.clone())),
        }
    }
    out.columns = columns;
    out
}

impl Replay {
    /// The rows as CSV: `time [s]` then one `name [unit]` column per signal (`1` for a plain
    /// number), an empty field before a signal's first frame.
    pub fn csv(&self, layout: &CanLayout) -> String {
        let mut csv = String::from("time [s]");
        for &(m, s) in &self.columns {
            let signal = &layout.messages[m].signals[s];
            let unit = signal.kind.unit();
            let _ = write!(csv, ",{} [{}]", signal.name, if unit.is_empty() { "1" } else { unit });
        }
        csv.push('\n');
        for (t, values) in &self.rows {
            let _ = write!(csv, "{:.6}", *t as f64 * 1e-6);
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
}
