//! `datasheet:`: the manufacturer's working range and digging forces, with a tolerance
//! (issue 19). Only read here; `check` computes the figures from the linkage and compares.

use super::context::{Context, join, num, written};
use crate::ir::{Datasheet, DatasheetFigure};
use crate::raw::RawDatasheet;
use crate::units::Dimension;

/// A tolerance above this would accept a linkage half wrong.
pub const MAX_TOLERANCE: f64 = 0.5;

pub fn datasheet(cx: &mut Context, raw: &RawDatasheet, path: &str) -> Option<Datasheet> {
    let source = raw
        .source
        .as_ref()
        .and_then(|_| cx.string(&join(path, "source"), raw.source.as_ref(), "where the figures come from (free text)"));
    let mut figures = Vec::new();
    let mut ok = true;
    for f in DatasheetFigure::ALL {
        let Some(leaf) = raw.figure(f) else { continue };
        let dim = if f.is_force() { Dimension::FORCE } else { Dimension::LENGTH };
        match cx.positive(&join(path, f.key()), Some(leaf), dim) {
            Some(x) => figures.push((f, x)),
            None => ok = false,
        }
    }
    let tp = join(path, "tolerance");
    let tolerance = match &raw.tolerance {
        None => {
            cx.error(&tp, "missing: the largest relative difference accepted, such as \"3 %\"");
            None
        }
        Some(leaf) => cx.quantity(&tp, Some(leaf), Dimension::NONE).and_then(|t| {
            if t > 0.0 && t <= MAX_TOLERANCE {
                Some(t)
            } else {
                cx.error(
                    &tp,
                    format!(
                        "expected a relative difference above 0 and at most {} % (got {})",
                        num(MAX_TOLERANCE * 100.0),
                        written(leaf)
                    ),
                );
                None
            }
        }),
    };
    if figures.is_empty() && ok {
        cx.error(path, "gives no figure: expected at least one of max_digging_reach, max_reach_at_ground, max_digging_depth, max_vertical_wall_depth, max_cutting_height, max_dumping_height, bucket_digging_force, arm_digging_force");
        return None;
    }
    ok.then_some(())?;
    Some(Datasheet { source, tolerance: tolerance?, figures })
}
