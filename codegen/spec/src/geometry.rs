//! The little planar geometry validation needs before there is a model: a cylinder's
//! pin-to-pin length at a joint angle, and the joint ranges over which a cylinder stays
//! inside its stroke (`linkage.limits.<joint>: from_cylinder`).
//!
//! The reference model (`excavator_model::cylinders`) is the authority on these maps; its
//! tests hold [`pin_to_pin_length`] to `CylinderMap::length` on every built-in machine.

use std::f64::consts::{PI, TAU};

use crate::ir::{Assembly, Cylinder, CylinderLinkage, JointGeometry, Vec2};

fn rotate(angle: f64, v: Vec2) -> Vec2 {
    let (s, c) = angle.sin_cos();
    [c * v[0] - s * v[1], s * v[0] + c * v[1]]
}

fn sub(a: Vec2, b: Vec2) -> Vec2 {
    [a[0] - b[0], a[1] - b[1]]
}

fn norm(a: Vec2) -> f64 {
    a[0].hypot(a[1])
}

/// The intersection of the circles (c1, r1) and (c2, r2) on the `side` (+1 left) of
/// c1 → c2, or `None` where they do not meet.
fn circle_intersection(c1: Vec2, r1: f64, c2: Vec2, r2: f64, side: f64) -> Option<Vec2> {
    let d = sub(c2, c1);
    let dist = norm(d);
    if dist == 0.0 {
        return None;
    }
    let e = [d[0] / dist, d[1] / dist];
    let a = (r1 * r1 - r2 * r2 + dist * dist) / (2.0 * dist);
    let h2 = r1 * r1 - a * a;
    if h2 < 0.0 {
        return None;
    }
    let h = side * h2.sqrt();
    Some([c1[0] + e[0] * a - e[1] * h, c1[1] + e[1] * a + e[0] * h])
}

/// The cylinder's pin-to-pin length at joint angle `theta` (rad), m, with every point in
/// the frame of the joint's parent body; `None` where a four-bar does not close.
pub fn pin_to_pin_length(cylinder: &Cylinder, joint: &JointGeometry, theta: f64) -> Option<f64> {
    let alpha = joint.angle_offset + joint.axis_sign * theta;
    let parent = cylinder.joint.parent();
    let in_parent = |body, at: Vec2| {
        if body == parent {
            at
        } else {
            let r = rotate(alpha, at);
            [joint.origin[0] + r[0], joint.origin[1] + r[1]]
        }
    };
    match &cylinder.linkage {
        CylinderLinkage::TwoPin { base, rod } => {
            Some(norm(sub(in_parent(rod.body, rod.at), in_parent(base.body, base.at))))
        }
        CylinderLinkage::FourBar(f) => {
            let side = match f.assembly {
                Assembly::Left => 1.0,
                Assembly::Right => -1.0,
            };
            let k = in_parent(f.bucket_link_pin.body, f.bucket_link_pin.at);
            let h = circle_intersection(f.h_link_pivot.at, f.h_link_length, k, f.bucket_link_length, side)?;
            Some(norm(sub(h, in_parent(f.base.body, f.base.at))))
        }
    }
}

/// Angles are searched on this grid before their ends are refined, rad (0.1 deg: no
/// cylinder's usable range is narrower).
const GRID_STEP: f64 = PI / 1800.0;
/// Derived limits are rounded inwards to 1/this rad (0.1 mrad), so that they print cleanly
/// and stay inside the stroke.
const ROUNDING_STEPS: f64 = 1e4;

/// What picks one of the angle intervals over which a cylinder stays inside its stroke (a
/// two-pin cylinder has two, mirror images about the line through its joint and its
/// parent pin, and the linkage alone cannot say which one the machine works in).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum RangeHint {
    /// The interval that contains this angle, or is nearest to it, rad.
    Near(f64),
    /// The interval that overlaps this range (a URDF's own limits), rad.
    Overlapping(f64, f64),
    /// The only interval there is.
    Only,
}

/// The joint range over which the cylinder stays inside its stroke less `margin` at each
/// end, the interval `hint` picks, rounded inwards to 0.1 mrad; or why there is none, or
/// the candidates when the hint does not decide.
pub fn range_within_stroke(
    cylinder: &Cylinder,
    joint: &JointGeometry,
    margin: f64,
    hint: RangeHint,
) -> Result<(f64, f64), String> {
    let (lo, hi) = (cylinder.retracted_length + margin, cylinder.retracted_length + cylinder.stroke - margin);
    if lo >= hi {
        let [margin, stroke] = crate::fmt::faithful([margin, cylinder.stroke], |[m, s]| 2.0 * m >= s);
        return Err(format!("the margin leaves no stroke (margin {margin} m at each end of a {stroke} m stroke)"));
    }
    let inside = |theta: f64| pin_to_pin_length(cylinder, joint, theta).is_some_and(|l| (lo..=hi).contains(&l));
    // Two turns, so that every interval is found whole at least once.
    let n = (4.0 * PI / GRID_STEP).round() as i64;
    let grid = |i: i64| -2.0 * PI + i as f64 * GRID_STEP;
    let flags: Vec<bool> = (0..=n).map(|i| inside(grid(i))).collect();
    if flags.iter().all(|f| *f) {
        return Err("it stays inside its stroke over a whole turn: its pins do not move apart".into());
    }
    // Runs cut off by either end of the two turns have a whole copy a turn away.
    let mut runs: Vec<(f64, f64)> = Vec::new();
    let mut start: Option<usize> = None;
    for (i, &f) in flags.iter().enumerate() {
        match (f, start) {
            (true, None) => start = Some(i),
            (false, Some(s)) => {
                if s > 0 {
                    let (s, i) = (s as i64, i as i64);
                    runs.push((edge(&inside, grid(s - 1), grid(s)), edge(&inside, grid(i), grid(i - 1))));
                }
                start = None;
            }
            _ => {}
        }
    }
    let rad = |r: &(f64, f64)| {
        let n = crate::fmt::number;
        format!("[{}, {}] rad ({} to {} deg)", n(r.0), n(r.1), n(r.0.to_degrees()), n(r.1.to_degrees()))
    };
    // One copy of each interval, the one whose middle is nearest the zero pose.
    let mut distinct: Vec<(f64, f64)> = Vec::new();
    for r in &runs {
        let mid = 0.5 * (r.0 + r.1);
        match distinct.iter_mut().find(|d| ((0.5 * (d.0 + d.1) - mid).abs() - TAU).abs() < 1e-6) {
            Some(d) if mid.abs() < (0.5 * (d.0 + d.1)).abs() => *d = *r,
            Some(_) => {}
            None => distinct.push(*r),
        }
    }
    let listed = || distinct.iter().map(rad).collect::<Vec<_>>().join(" and ");
    let chosen = match hint {
        _ if distinct.is_empty() => {
            return Err(format!(
                "at no angle is its pin-to-pin length between {} m and {} m (the stroke less the margin)",
                crate::fmt::number(lo),
                crate::fmt::number(hi)
            ));
        }
        RangeHint::Only if distinct.len() == 1 => distinct[0],
        RangeHint::Only => {
            return Err(format!(
                "it stays inside its stroke over {}: say which the machine works in, with an angle inside it ({{ from_cylinder: ANGLE }})",
                listed()
            ));
        }
        RangeHint::Near(a) => {
            let distance =
                |r: &(f64, f64)| if r.0 <= a && a <= r.1 { 0.0 } else { (r.0 - a).abs().min((r.1 - a).abs()) };
            let mut by_distance = runs.clone();
            by_distance.sort_by(|x, y| distance(x).total_cmp(&distance(y)));
            by_distance[0]
        }
        RangeHint::Overlapping(a, b) => {
            let overlapping: Vec<(f64, f64)> = runs.iter().copied().filter(|r| r.0 < b && a < r.1).collect();
            match overlapping.as_slice() {
                [one] => *one,
                [] => {
                    return Err(format!(
                        "none of the ranges inside its stroke ({}) overlaps the URDF's limits [{}, {}] rad: give an angle inside the one the machine works in ({{ from_cylinder: ANGLE }})",
                        listed(),
                        crate::fmt::number(a),
                        crate::fmt::number(b)
                    ));
                }
                _ => {
                    return Err(format!(
                        "the URDF's limits [{}, {}] rad overlap more than one range inside its stroke ({}): give an angle inside the one the machine works in ({{ from_cylinder: ANGLE }})",
                        crate::fmt::number(a),
                        crate::fmt::number(b),
                        listed()
                    ));
                }
            }
        }
    };
    // Dividing by the power of ten (not multiplying by its inverse) gives the double
    // nearest the decimal, so that -0.4532 prints as -0.4532.
    let (a, b) =
        ((chosen.0 * ROUNDING_STEPS).ceil() / ROUNDING_STEPS, (chosen.1 * ROUNDING_STEPS).floor() / ROUNDING_STEPS);
    if a >= b {
        return Err(format!("the range inside its stroke, {}, is too narrow", rad(&chosen)));
    }
    Ok((a, b))
}

/// The boundary between `outside` and `inside` (one grid step apart), to 1e-12 rad.
fn edge(is_inside: &impl Fn(f64) -> bool, mut outside: f64, mut inside: f64) -> f64 {
    for _ in 0..60 {
        let mid = 0.5 * (outside + inside);
        if is_inside(mid) {
            inside = mid;
        } else {
            outside = mid;
        }
        if (inside - outside).abs() < 1e-12 {
            break;
        }
    }
    inside
}
