//! `view.html`: the run as a self-contained page (issue 24): the machine's side view to
//! scale, drawn from the spec's geometry at each recorded controller sample, with a time
//! slider, play and speed controls, plots with a shared cursor and the run's events. No
//! network: the page's script and styles are inline, and its content-security policy
//! forbids every request. The data are the recording's, the same samples as the CSV.

use std::fmt::Write as _;

use excavator_control::Machine;
use excavator_model::ReferenceModel;
use excavator_model::planar::Point;

use crate::report::csv::decimated;
use crate::report::metrics::summarize;
use crate::run::{Recording, Sample};
use crate::tasks::Phase;

/// The side view's canvas, px.
pub const SIDE_VIEW: (f64, f64) = (720.0, 480.0);
/// The share of the canvas the machine's extent fills.
const FILL: f64 = 0.9;

/// World (x, z) in m to the side view's pixels: x to the right, z up.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Transform {
    /// px/m.
    pub scale: f64,
    /// The pixel of the world's origin.
    pub origin: (f64, f64),
}

impl Transform {
    /// The transform that fits every point of `points` into a view of `size` px (a unit
    /// box about the origin when there are none).
    pub fn fitting_points<'a>(points: impl Iterator<Item = &'a Point>, size: (f64, f64)) -> Transform {
        let (mut min, mut max) = ((f64::INFINITY, f64::INFINITY), (f64::NEG_INFINITY, f64::NEG_INFINITY));
        for p in points {
            min = (min.0.min(p[0]), min.1.min(p[1]));
            max = (max.0.max(p[0]), max.1.max(p[1]));
        }
        if !min.0.is_finite() {
            (min, max) = ((-1.0, -1.0), (1.0, 1.0));
        }
        Transform::fitting_into(min, max, size)
    }

    /// The transform that fits the box `(x_min, z_min)`–`(x_max, z_max)` into a view of
    /// `(w, h)` px, centred, at [`FILL`] of it, with equal scales on both axes.
    pub fn fitting_into(min: (f64, f64), max: (f64, f64), (w, h): (f64, f64)) -> Transform {
        let span = ((max.0 - min.0).max(1e-3), (max.1 - min.1).max(1e-3));
        let scale = FILL * (w / span.0).min(h / span.1);
        let centre = ((min.0 + max.0) / 2.0, (min.1 + max.1) / 2.0);
        Transform { scale, origin: (w / 2.0 - scale * centre.0, h / 2.0 + scale * centre.1) }
    }

    /// The pixel of world point (x, z).
    pub fn pixel(&self, x: f64, z: f64) -> (f64, f64) {
        (self.origin.0 + self.scale * x, self.origin.1 - self.scale * z)
    }
}

/// Positions of one frame, m: boom foot, arm pin, bucket pin, tip, the cylinders' ends, the
/// four-bar's H and K (the bucket pin when there is none).
pub(crate) fn frame_points(model: &ReferenceModel, s: &Sample) -> Vec<Point> {
    let p = model.pin_positions(&s.joint_angles);
    let (h, k) = p.four_bar.unwrap_or((p.joints[2], p.joints[2]));
    let mut v = vec![p.joints[0], p.joints[1], p.joints[2], p.tip];
    for (a, b) in p.cylinder_ends {
        v.extend([a, b]);
    }
    v.extend([h, k]);
    v
}

/// Numbers as a JSON array, each rounded to `decimals`.
fn array(values: impl Iterator<Item = f64>, decimals: usize) -> String {
    let mut s = String::from("[");
    for (i, v) in values.enumerate() {
        if i > 0 {
            s.push(',');
        }
        if v.is_finite() {
            let _ = write!(s, "{v:.decimals$}");
            // "-0.000" and "0.000" as "0": a tenth of the bytes for a resting signal.
            if s.ends_with(&format!("{:.decimals$}", 0.0)) {
                let cut = s.len() - format!("{:.decimals$}", 0.0).len();
                let negative = s[..cut].ends_with('-');
                s.truncate(if negative { cut - 1 } else { cut });
                s.push('0');
            }
        } else {
            s.push_str("null");
        }
    }
    s.push(']');
    s
}

/// A JSON string.
fn string(text: &str) -> String {
    let mut s = String::from("\"");
    for c in text.chars() {
        match c {
            '"' => s.push_str("\\\""),
            '\\' => s.push_str("\\\\"),
            '<' => s.push_str("\\u003c"),
            c if (c as u32) < 0x20 => {
                let _ = write!(s, "\\u{:04x}", c as u32);
            }
            c => s.push(c),
        }
    }
    s.push('"');
    s
}

/// One run's part of the page's data: its frames' points and signals.
fn run_data(
    model: &ReferenceModel,
    name: &str,
    frames: &[&Sample],
    points: &[Vec<Point>],
    events: &[String],
) -> String {
    let mut json = String::from("{");
    let _ = write!(json, "\"name\":{},", string(name));
    let count = points.first().map_or(0, Vec::len);
    let mut xs = Vec::new();
    for k in 0..count {
        xs.push(array(points.iter().map(|p| p[k][0]), 3));
        xs.push(array(points.iter().map(|p| p[k][1]), 3));
    }
    let _ = write!(json, "\"points\":[{}],", xs.join(","));
    let tip_ref = [0, 1].map(|i| array(frames.iter().map(|s| s.reference.pose[i]), 3));
    let _ = write!(json, "\"reference\":[{},{}],", tip_ref[0], tip_ref[1]);
    let stroke = model.parameters().cylinders.each_ref().map(|c| c.stroke);
    let fraction = [0, 1, 2].map(|i| array(frames.iter().map(|s| s.cylinder_positions[i] / stroke[i]), 3));
    let _ = write!(json, "\"stroke\":[{}],", fraction.join(","));
    let signal = |name: &str, unit: &str, f: &dyn Fn(&Sample) -> f64, d: usize| {
        format!(
            "{{\"name\":{},\"unit\":{},\"values\":{}}}",
            string(name),
            string(unit),
            array(frames.iter().map(|s| f(s)), d)
        )
    };
    let tip_error = |s: &Sample, i: usize| s.tip[i] - s.reference.pose[i];
    let cylinders = ["boom", "arm", "bucket"];
    let plots = [
        (
            "tip error",
            vec![signal("x", "mm", &|s| 1e3 * tip_error(s, 0), 1), signal("z", "mm", &|s| 1e3 * tip_error(s, 1), 1)],
        ),
        ("ram forces", (0..3).map(|i| signal(cylinders[i], "kN", &move |s| s.ram_forces[i] / 1e3, 2)).collect()),
        ("valve voltages", (0..3).map(|i| signal(cylinders[i], "V", &move |s| s.valve_voltages[i], 2)).collect()),
        (
            "head pressures",
            (0..3).map(|i| signal(cylinders[i], "bar", &move |s| s.head_pressures[i] / 1e5, 1)).collect(),
        ),
        (
            "sliding functions s",
            vec![
                signal("s_x", "m/s", &|s| s.sliding[0], 3),
                signal("s_z", "m/s", &|s| s.sliding[1], 3),
                signal("s_θ", "rad/s", &|s| s.sliding[2], 3),
            ],
        ),
        (
            "soil and estimate",
            vec![
                signal("F_t", "kN", &|s| s.contact.tangential / 1e3, 2),
                signal("F_n", "kN", &|s| s.contact.normal / 1e3, 2),
                signal("F̂_e,z", "kN", &|s| s.tip_force_estimate[1] / 1e3, 2),
            ],
        ),
    ];
    let plots: Vec<String> = plots
        .iter()
        .map(|(title, series)| format!("{{\"title\":{},\"series\":[{}]}}", string(title), series.join(",")))
        .collect();
    let _ = write!(json, "\"plots\":[{}],", plots.join(","));
    let _ = write!(json, "\"payload\":{},", array(frames.iter().map(|s| s.payload), 1));
    let _ = write!(json, "\"events\":[{}]}}", events.join(","));
    json
}

/// The page's data for `runs` (name, recording) of one task: the transform that fits every
/// run's machine, the first run's times, and each run's frames and signals, as JSON.
pub fn data(model: &ReferenceModel, runs: &[(&str, &Recording)], title: &str) -> (Transform, String) {
    let frames: Vec<Vec<&Sample>> = runs.iter().map(|(_, rec)| decimated(rec).collect()).collect();
    let points: Vec<Vec<Vec<Point>>> =
        frames.iter().map(|f| f.iter().map(|s| frame_points(model, s)).collect()).collect();
    let t = Transform::fitting_points(points.iter().flatten().flatten(), SIDE_VIEW);
    let mut json = String::from("{");
    let _ = write!(json, "\"title\":{},", string(title));
    let _ = write!(json, "\"scale\":{},\"origin\":[{},{}],", t.scale, t.origin.0, t.origin.1);
    let first: &[&Sample] = frames.first().map_or(&[], Vec::as_slice);
    let _ = write!(json, "\"time\":{},", array(first.iter().map(|s| s.time), 3));
    let parts: Vec<String> = runs
        .iter()
        .zip(&frames)
        .zip(&points)
        .map(|(((name, rec), f), p)| run_data(model, name, f, p, &events(rec, f)))
        .collect();
    let _ = write!(json, "\"runs\":[{}]}}", parts.join(","));
    (t, json)
}

/// The run's events in time order: first contact, the phases' starts, saturations.
fn events(rec: &Recording, frames: &[&Sample]) -> Vec<String> {
    let mut found: Vec<(f64, &str)> = Vec::new();
    let mut event = |time: f64, text: &'static str| found.push((time, text));
    if let Some(t) = summarize(rec).transient {
        event(t.time, "first contact");
    }
    let mut last_phase = None;
    let mut saturated = false;
    for s in frames {
        if last_phase.is_some_and(|p| p != s.phase) {
            event(
                s.time,
                match s.phase {
                    Phase::Free => "free motion",
                    Phase::Digging => "digging",
                    Phase::Dumping => "dumping",
                },
            );
        }
        last_phase = Some(s.phase);
        let now = s.valve_saturated.iter().any(|v| *v);
        if now && !saturated {
            event(s.time, "a valve saturates");
        }
        saturated = now;
    }
    found.sort_by(|a, b| a.0.total_cmp(&b.0));
    found.into_iter().map(|(time, text)| format!("{{\"time\":{time:.3},\"text\":{}}}", string(text))).collect()
}

/// The page of one run or several (`compare`'s controllers, overlaid): the template with
/// the data in place.
pub fn html(model: &ReferenceModel, runs: &[(&str, &Recording)], title: &str) -> String {
    let (_, json) = data(model, runs, title);
    TEMPLATE.replace("/*DATA*/null", &json).replace("<!--TITLE-->", &title.replace('<', "&lt;"))
}

const TEMPLATE: &str = include_str!("view.html");

/// Where the page opened at `#t=time` draws the tip (in the side view, px) and the plots'
/// cursor (px from a plot's left edge): the first frame at or after `time`, as the page
/// picks it.
pub fn drawn_at(model: &ReferenceModel, rec: &Recording, time: f64) -> Option<((f64, f64), f64)> {
    let (t, _) = data(model, &[("", rec)], "");
    let frames: Vec<&Sample> = decimated(rec).collect();
    let n = frames.len();
    // The page compares the times as it has them, to the millisecond.
    let i = frames.iter().position(|s| (s.time * 1e3).round() / 1e3 >= time).unwrap_or(n.checked_sub(1)?);
    let tip = model.pin_positions(&frames[i].joint_angles).tip;
    let cursor = if n > 1 { (i as f64 / (n - 1) as f64) * (PLOT_WIDTH - 1.0) } else { 0.0 };
    Some((t.pixel(tip[0], tip[1]), cursor.round()))
}

/// A plot's canvas width, px (as the page makes them).
pub const PLOT_WIDTH: f64 = 360.0;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_transform_fits_the_box_with_z_up_and_equal_scales() {
        let t = Transform::fitting_into((-1.0, -2.0), (3.0, 2.0), SIDE_VIEW);
        let (w, h) = SIDE_VIEW;
        let (a, b) = (t.pixel(-1.0, -2.0), t.pixel(3.0, 2.0));
        for p in [a, b] {
            assert!((0.0..=w).contains(&p.0) && (0.0..=h).contains(&p.1), "{p:?}");
        }
        assert!(b.1 < a.1, "z up is the page's y down");
        // Both spans at one scale; the tighter one (4 m over 480 px) fills 90 %.
        assert!(((a.1 - b.1) - FILL * h).abs() < 1e-9);
        assert!(((b.0 - a.0) / 4.0 - (a.1 - b.1) / 4.0).abs() < 1e-9);
        let centre = t.pixel(1.0, 0.0);
        assert!((centre.0 - w / 2.0).abs() < 1e-9 && (centre.1 - h / 2.0).abs() < 1e-9);
    }

    #[test]
    fn arrays_round_and_shorten_zeros() {
        assert_eq!(array([1.23456, -0.0001, 0.0, f64::NAN].into_iter(), 3), "[1.235,0,0,null]");
        assert_eq!(string("a\"b<c\n"), "\"a\\\"b\\u003cc\\u000a\"");
    }
}
