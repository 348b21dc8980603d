//! The working-range diagram a datasheet draws (issue 19): the side view with the ground
//! line, the envelope of the bucket tip, the machine at its poses of greatest reach, depth
//! and height, and a dimension line for each ISO 7135 figure labelled with its value.

use excavator_control::Vector3;
use excavator_model::ReferenceModel;
use excavator_model::working_range::{Figure as RangeFigure, WorkingRange, working_range};

use super::plots::{Figure, Panel, Series};

/// Angular bins of the envelope around the boom foot.
const ENVELOPE_BINS: usize = 360;
/// Grid points a joint the envelope is sampled on.
const ENVELOPE_GRID: usize = 61;

/// The outer envelope of the tip over the joint box, as a closed polyline: of a grid of
/// poses, the tip farthest from the boom foot in each direction (towards the machine that
/// is the arm curled back, not the inner edge of the reachable region).
pub fn envelope(model: &ReferenceModel) -> Vec<(f64, f64)> {
    let l = model.limits();
    let foot = model.pin_positions(&Vector3::from(l.lower)).joints[0];
    let mut far: Vec<Option<(f64, (f64, f64))>> = vec![None; ENVELOPE_BINS];
    let at = |i: usize, k: usize| l.lower[i] + (l.upper[i] - l.lower[i]) * k as f64 / (ENVELOPE_GRID - 1) as f64;
    for a in 0..ENVELOPE_GRID {
        for b in 0..ENVELOPE_GRID {
            for c in 0..ENVELOPE_GRID {
                let t = excavator_control::Machine::tip_pose(model, &Vector3::new(at(0, a), at(1, b), at(2, c)));
                let (dx, dz) = (t[0] - foot[0], t[1] - foot[1]);
                let angle = dz.atan2(dx).rem_euclid(std::f64::consts::TAU);
                let bin = ((angle / std::f64::consts::TAU * ENVELOPE_BINS as f64) as usize).min(ENVELOPE_BINS - 1);
                let r = dx.hypot(dz);
                if far[bin].is_none_or(|(best, _)| r > best) {
                    far[bin] = Some((r, (t[0], t[1])));
                }
            }
        }
    }
    let mut points: Vec<(f64, f64)> = far.into_iter().flatten().map(|(_, p)| p).collect();
    if let Some(&first) = points.first() {
        points.push(first);
    }
    points
}

/// The machine at pose `q` as polylines: the links (boom foot, arm pin, bucket pin, tip)
/// and each cylinder from pin to pin.
fn machine_at(model: &ReferenceModel, q: [f64; 3]) -> Vec<Vec<(f64, f64)>> {
    let p = model.pin_positions(&Vector3::from(q));
    let pt = |v: excavator_model::planar::Point| (v[0], v[1]);
    let mut lines = vec![vec![pt(p.joints[0]), pt(p.joints[1]), pt(p.joints[2]), pt(p.tip)]];
    for (a, b) in p.cylinder_ends {
        lines.push(vec![pt(a), pt(b)]);
    }
    if let Some((h, k)) = p.four_bar {
        lines.push(vec![pt(p.cylinder_ends[2].1), pt(h), pt(k)]);
    }
    lines
}

fn line(label: String, points: Vec<(f64, f64)>, reference: bool) -> Series {
    Series { label, points, reference }
}

/// The diagram of a machine, with its figures (`range`, from [`working_range`]).
pub fn diagram(model: &ReferenceModel, name: &str, range: &WorkingRange) -> Figure {
    let envelope = envelope(model);
    let (x_min, x_max) = envelope.iter().fold((0.0f64, 0.0f64), |(a, b), p| (a.min(p.0), b.max(p.0)));
    // The machine first, so that the figures' lines are drawn over it.
    let mut series = Vec::new();
    for f in [range.max_digging_reach, range.max_digging_depth, range.max_cutting_height] {
        for part in machine_at(model, f.pose) {
            series.push(line(String::new(), part, false));
        }
    }
    series.extend([
        line("ground".into(), vec![(x_min.min(-0.5), 0.0), (x_max * 1.05, 0.0)], false),
        line("outer envelope of the bucket tip".into(), envelope, false),
    ]);
    let tip = |f: &RangeFigure| {
        let t = excavator_control::Machine::tip_pose(model, &Vector3::from(f.pose));
        (t[0], t[1])
    };
    let m = |what: &str, v: f64| format!("{what} {v:.2} m");
    let reach = tip(&range.max_digging_reach);
    series.push(line(m("max digging reach", range.max_digging_reach.value), vec![(0.0, reach.1), reach], true));
    let ground = range.max_reach_at_ground.value;
    series.push(line(m("max reach at ground", ground), vec![(0.0, 0.0), (ground, 0.0)], true));
    for (what, f) in [
        ("max digging depth", range.max_digging_depth),
        ("max cutting height", range.max_cutting_height),
        ("max dumping height", range.max_dumping_height),
    ] {
        let (x, z) = tip(&f);
        series.push(line(m(what, f.value), vec![(x, 0.0), (x, z)], true));
    }
    if let Some(f) = range.max_vertical_wall_depth {
        let (x, z) = tip(&f);
        series.push(line(m("max vertical wall depth", f.value), vec![(x, 0.0), (x, z)], true));
    }
    Figure {
        name: "working_range",
        title: format!("{name}: working range (ISO 7135's terms, at the bucket tip)"),
        panels: vec![Panel {
            title: "side view, base frame on the ground (x from the swing axis)".into(),
            x_label: "x [m]".into(),
            y_label: "z [m]".into(),
            series,
            equal_axes: true,
        }],
    }
}

/// The diagram with the model's own figures.
pub fn diagram_of(model: &ReferenceModel, name: &str) -> Figure {
    diagram(model, name, &working_range(model))
}
