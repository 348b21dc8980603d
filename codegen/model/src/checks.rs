//! The kinematic half of the validator: checks that need the reference model. Each failure
//! names the spec location, the pose where it fails and the numbers.
//!
//! - every cylinder reaches its joint's whole range: its pin-to-pin length stays within
//!   [retracted, retracted + stroke] over the joint limits;
//! - no dead point: each moment arm keeps one sign and a useful size over the range, and
//!   the bucket four-bar closes, away from its toggle positions, over the whole range;
//! - the tip Jacobian is non-singular over the joint-limit box (sampled on a grid);
//! - the supply pressure holds the machine against gravity at the worst pose.

use std::fmt::Write;

use excavator_control::Machine;
use excavator_spec::fmt::{faithful, number as n, pair};
use excavator_spec::ir::Joint;
use excavator_spec::{Diagnostics, LoadedSpec};
use nalgebra::{Matrix3, Vector3};

use crate::ReferenceModel;
use crate::cylinders::MapKind;
use crate::planar::{Point, angle};
use crate::stability::{self, Corner, LoopDesign, Stability};

/// Samples per joint range for the one-joint checks.
pub const RANGE_SAMPLES: usize = 2001;
/// Grid points per joint for the joint-box checks (Jacobian, gravity).
pub const GRID_POINTS: usize = 21;
/// A moment arm under this fraction of its largest value over the range counts as a dead
/// point: the cylinder has lost its leverage on the joint.
pub const MIN_MOMENT_ARM_FRACTION: f64 = 0.05;
/// The four-bar's transmission angle (between H-link and bucket link at H) must stay this
/// far from 0° and 180°, deg.
pub const MIN_TRANSMISSION_ANGLE_DEG: f64 = 10.0;
/// The largest condition number of the normalised tip Jacobian (position rows divided by
/// the arm's reach) accepted in the joint-limit box.
pub const MAX_JACOBIAN_CONDITION: f64 = 1.0e3;

/// How far a cylinder stays from its ends over its joint's range.
#[derive(Clone, Copy, Debug)]
pub struct ReachMargin {
    /// Smallest clearance to the retracted end, m, and the joint angle where it occurs.
    pub retracted: (f64, f64),
    /// Smallest clearance to the extended end, m, and the joint angle.
    pub extended: (f64, f64),
}

#[derive(Clone, Copy, Debug)]
pub struct GravityMargin {
    /// The largest static ram force needed to hold the machine, N (signed: > 0 pushes).
    pub force: f64,
    /// What the cylinder can give in that direction at supply pressure, N.
    pub capacity: f64,
    /// The pose where it is needed, rad.
    pub pose: [f64; 3],
}

impl GravityMargin {
    /// capacity / force: > 1 holds.
    pub fn ratio(&self) -> f64 {
        if self.force == 0.0 { f64::INFINITY } else { self.capacity / self.force.abs() }
    }
}

/// The margins `excavator check` prints.
#[derive(Clone, Debug)]
pub struct Margins {
    pub reach: [ReachMargin; 3],
    /// Smallest and largest |dy/dθ| over each range, m/rad.
    pub moment_arm: [(f64, f64); 3],
    /// Smallest transmission angle of the four-bar, deg, where there is one.
    pub transmission_angle: Option<f64>,
    /// The worst normalised condition number of J on the grid, and its pose.
    pub jacobian_condition: (f64, [f64; 3]),
    pub gravity: [GravityMargin; 3],
    /// The cylinder loops' margins against the spec's uncertainty.
    pub stability: Stability,
}

fn deg(x: f64) -> String {
    format!("{} deg", n(x.to_degrees()))
}

fn pose_deg(q: &[f64; 3]) -> String {
    format!("(boom {}, arm {}, bucket {})", n(q[0].to_degrees()), n(q[1].to_degrees()), n(q[2].to_degrees()))
}

fn samples(lower: f64, upper: f64, n: usize) -> impl Iterator<Item = f64> {
    (0..n).map(move |i| lower + (upper - lower) * i as f64 / (n - 1) as f64)
}

/// Loads a spec and runs every check, structural and kinematic: what `excavator check`
/// and the proc-macro accept.
pub fn load_and_check(path: &std::path::Path, display: &str) -> Result<(LoadedSpec, Margins), Diagnostics> {
    let loaded = excavator_spec::load(path, display)?;
    let margins = validate(&loaded)?;
    Ok((loaded, margins))
}

/// The kinematic checks of a spec that passed the structural validation: its margins, or
/// every failure.
pub fn validate(loaded: &LoadedSpec) -> Result<Margins, Diagnostics> {
    let (margins, mut d) = check(loaded);
    d.sort();
    d.into_result(margins)
}

/// Runs every kinematic check on a spec that passed the structural validation.
pub fn check(loaded: &LoadedSpec) -> (Margins, Diagnostics) {
    let model = ReferenceModel::new(&loaded.spec);
    let mut d = Diagnostics::new();
    let mut reach = [ReachMargin { retracted: (0.0, 0.0), extended: (0.0, 0.0) }; 3];
    let mut arms = [(0.0, 0.0); 3];
    let mut transmission = None;
    for joint in Joint::ALL {
        let i = joint.index();
        let (r, a, t) = one_joint(loaded, &model, joint, &mut d);
        reach[i] = r;
        arms[i] = a;
        if t.is_some() {
            transmission = t;
        }
    }
    let jacobian_condition = jacobian(loaded, &model, &mut d);
    let gravity = gravity(loaded, &model, &mut d);
    let stability = loop_margins(loaded, &model, &mut d);
    if let Some(sheet) = &loaded.spec.datasheet {
        datasheet(loaded, &model, sheet, &mut d);
    }
    (Margins { reach, moment_arm: arms, transmission_angle: transmission, jacobian_condition, gravity, stability }, d)
}

/// Reach, dead points and four-bar closure over one joint's range.
fn one_joint(
    loaded: &LoadedSpec,
    model: &ReferenceModel,
    joint: Joint,
    d: &mut Diagnostics,
) -> (ReachMargin, (f64, f64), Option<f64>) {
    let i = joint.index();
    let name = joint.key();
    let path = format!("cylinders.{name}");
    let map = &model.cylinders[i];
    let (lower, upper) = (model.limits().lower[i], model.limits().upper[i]);
    let mut margin = ReachMargin { retracted: (f64::INFINITY, lower), extended: (f64::INFINITY, lower) };
    let (mut min_arm, mut max_arm) = (f64::INFINITY, 0.0f64);
    let mut min_arm_at = lower;
    let mut sign_change = None;
    let mut previous_arm: Option<(f64, f64)> = None;
    let mut open_at = None;
    let mut min_transmission = f64::INFINITY;
    let mut min_transmission_at = lower;
    for theta in samples(lower, upper, RANGE_SAMPLES) {
        let y = map.position(theta);
        if y < margin.retracted.0 {
            margin.retracted = (y, theta);
        }
        if map.stroke - y < margin.extended.0 {
            margin.extended = (map.stroke - y, theta);
        }
        let arm = map.moment_arm(theta);
        if arm.abs() < min_arm {
            (min_arm, min_arm_at) = (arm.abs(), theta);
        }
        max_arm = max_arm.max(arm.abs());
        if let Some((p, at)) = previous_arm
            && sign_change.is_none()
            && p.signum() != arm.signum()
        {
            sign_change = Some(0.5 * (at + theta));
        }
        previous_arm = Some((arm, theta));
        if let MapKind::FourBar { j, .. } = &map.kind {
            let pose = map.four_bar_pose(theta);
            if !pose.closes && open_at.is_none() {
                open_at = Some((theta, (pose.k - j).norm()));
            }
            let mu = (angle(&(j - pose.h)) - angle(&(pose.k - pose.h))).sin().abs().asin().to_degrees();
            if mu < min_transmission {
                (min_transmission, min_transmission_at) = (mu, theta);
            }
        }
    }
    let limit_name = |theta: f64| {
        if theta == lower {
            format!("at the lower joint limit ({})", deg(lower))
        } else if theta == upper {
            format!("at the upper joint limit ({})", deg(upper))
        } else {
            format!("at {} (inside the joint range)", deg(theta))
        }
    };
    if margin.retracted.0 < 0.0 {
        let (y, at) = margin.retracted;
        let (length, retracted) = pair(y + map.retracted_length, map.retracted_length);
        d.push(loaded.diagnostic(
            &format!("{path}.retracted_length"),
            format!(
                "the {name} cylinder cannot reach its joint's whole range: {} the pin-to-pin length is {length} m, {} mm shorter than the retracted length {retracted} m",
                limit_name(at),
                n(-y * 1e3)
            ),
        ));
    }
    if margin.extended.0 < 0.0 {
        let (gap, at) = margin.extended;
        let (length, extended) = pair(map.retracted_length + map.stroke - gap, map.retracted_length + map.stroke);
        d.push(loaded.diagnostic(
            &format!("{path}.stroke"),
            format!(
                "the {name} cylinder cannot reach its joint's whole range: {} the pin-to-pin length is {length} m, {} mm longer than retracted length + stroke = {extended} m",
                limit_name(at),
                n(-gap * 1e3)
            ),
        ));
    }
    let mut transmission = None;
    if let MapKind::FourBar { r_jh, r_hk, .. } = &map.kind {
        if let Some((at, jk)) = open_at {
            let (jk, sum) = pair(jk, r_jh + r_hk);
            d.push(loaded.diagnostic(
                &format!("{path}.four_bar"),
                format!(
                    "the four-bar cannot close at {}: the H-link pivot and the bucket-link pin are {jk} m apart, more than |JH| + |HK| = {sum} m or less than their difference",
                    deg(at)
                ),
            ));
        } else if min_transmission < MIN_TRANSMISSION_ANGLE_DEG {
            let (angle, limit) = pair(min_transmission, MIN_TRANSMISSION_ANGLE_DEG);
            d.push(loaded.diagnostic(
                &format!("{path}.four_bar"),
                format!(
                    "the four-bar comes within {angle} deg of a toggle position at {} (the angle between H-link and bucket link must stay {limit} deg from 0 and 180 deg)",
                    deg(min_transmission_at)
                ),
            ));
        }
        transmission = Some(min_transmission);
    }
    if let Some(at) = sign_change {
        // Half a sample inside the range at the least: printed inside it.
        let [at, lower, upper] =
            faithful([at, lower, upper].map(f64::to_degrees), |[at, lower, upper]| lower < at && at < upper);
        d.push(loaded.diagnostic(
            &path,
            format!(
                "dead point: the {name} cylinder's moment arm changes sign near {at} deg, inside the joint range [{lower} deg, {upper} deg]"
            ),
        ));
    } else if min_arm < MIN_MOMENT_ARM_FRACTION * max_arm {
        let [min, max] = faithful([min_arm * 1e3, max_arm * 1e3], |[a, b]| a < MIN_MOMENT_ARM_FRACTION * b);
        d.push(loaded.diagnostic(
            &path,
            format!(
                "near a dead point: the {name} cylinder's moment arm drops to {min} mm/rad at {}, under {} % of its largest value {max} mm/rad",
                deg(min_arm_at),
                n(100.0 * MIN_MOMENT_ARM_FRACTION)
            ),
        ));
    }
    (margin, (min_arm, max_arm), transmission)
}

fn grid(model: &ReferenceModel) -> impl Iterator<Item = [f64; 3]> + '_ {
    let l = model.limits();
    samples(l.lower[0], l.upper[0], GRID_POINTS).flat_map(move |a| {
        samples(l.lower[1], l.upper[1], GRID_POINTS)
            .flat_map(move |b| samples(l.lower[2], l.upper[2], GRID_POINTS).map(move |c| [a, b, c]))
    })
}

/// The arm's reach, for normalising the position rows of J.
fn reach(model: &ReferenceModel) -> f64 {
    let c = &model.chain;
    c.origin[1].norm() + c.origin[2].norm() + c.tip.norm()
}

fn condition(j: &Matrix3<f64>) -> f64 {
    let s = j.singular_values();
    let (max, min) = (s.max(), s.min());
    if min == 0.0 { f64::INFINITY } else { max / min }
}

fn jacobian(loaded: &LoadedSpec, model: &ReferenceModel, d: &mut Diagnostics) -> (f64, [f64; 3]) {
    let scale = Matrix3::from_diagonal(&Vector3::new(1.0 / reach(model), 1.0 / reach(model), 1.0));
    let mut worst = (0.0, [0.0; 3]);
    let mut det_sign = None;
    let mut flips = None;
    for q in grid(model) {
        let j = scale * model.jacobian(&Vector3::from(q));
        let c = condition(&j);
        if c > worst.0 {
            worst = (c, q);
        }
        let s = j.determinant().signum();
        match det_sign {
            None => det_sign = Some(s),
            Some(first) if first != s && flips.is_none() => flips = Some(q),
            _ => {}
        }
    }
    if let Some(q) = flips {
        d.push(loaded.diagnostic(
            "linkage",
            format!(
                "the tip Jacobian is singular inside the joint-limit box: det J changes sign between the grid's first pose and {} (the boom and arm line up); narrow the arm's range",
                pose_deg(&q)
            ),
        ));
    } else if worst.0 > MAX_JACOBIAN_CONDITION {
        let (condition, limit) = pair(worst.0, MAX_JACOBIAN_CONDITION);
        d.push(loaded.diagnostic(
            "linkage",
            format!(
                "the tip Jacobian is nearly singular at {}: condition number {condition} (position rows normalised by the reach; expected at most {limit})",
                pose_deg(&worst.1)
            ),
        ));
    }
    worst
}

fn gravity(loaded: &LoadedSpec, model: &ReferenceModel, d: &mut Diagnostics) -> [GravityMargin; 3] {
    let p = model.parameters();
    let h = &p.hydraulics;
    let mut worst = [GravityMargin { force: 0.0, capacity: f64::INFINITY, pose: [0.0; 3] }; 3];
    for q in grid(model) {
        let qv = Vector3::from(q);
        let g = model.gravity_vector(&qv);
        let arm = model.moment_arms(&qv);
        for i in 0..3 {
            let c = &p.cylinders[i];
            // τ = Ã F must balance G: F = G / (dy/dθ).
            let force = if arm[i] == 0.0 { f64::INFINITY } else { g[i] / arm[i] };
            let capacity = if force >= 0.0 {
                c.head_area * h.supply_pressure - c.annulus_area * h.tank_pressure
            } else {
                c.annulus_area * h.supply_pressure - c.head_area * h.tank_pressure
            };
            let m = GravityMargin { force, capacity, pose: q };
            if m.ratio() < worst[i].ratio() {
                worst[i] = m;
            }
        }
    }
    for (i, m) in worst.iter().enumerate() {
        if m.ratio() < 1.0 {
            let name = Joint::ALL[i].key();
            let (verb, area) = if m.force >= 0.0 { ("push", "A1") } else { ("pull", "A2") };
            let (force, capacity) = pair(m.force.abs() / 1e3, m.capacity / 1e3);
            d.push(loaded.diagnostic(
                "hydraulics.supply_pressure",
                format!(
                    "the supply pressure cannot hold the machine against gravity: at {} the {name} cylinder must {verb} {force} kN, more than {area}·P_S = {capacity} kN",
                    pose_deg(&m.pose)
                ),
            ));
        }
    }
    worst
}

/// The cylinder loops, linearised over the stroke, the reflected masses and the corners of
/// `controller.uncertainty` ([`stability`]): every corner must be stable, and a fixed
/// boundary layer must be wide enough that the switching terms move S by at most itself
/// per sample for the strongest valve and the lightest reflected mass (else S overshoots
/// zero every sample: chattering; paper-notes on eqs. 40–41).
fn loop_margins(loaded: &LoadedSpec, model: &ReferenceModel, d: &mut Diagnostics) -> Stability {
    let c = &loaded.spec.controller;
    let gains = crate::controller_gains(&loaded.spec);
    let design = LoopDesign::new(&gains.hydraulic, &gains.observer, c.axis_sample_time);
    let margins = stability::margins(model, &design, &c.uncertainty);
    let hp = "controller.hydraulic.boundary_layer";
    for j in Joint::ALL {
        let m = &margins.cylinders[j.index()];
        if m.worst_pole_radius >= 1.0 {
            let (r, one) = pair(m.worst_pole_radius, 1.0);
            d.push(loaded.diagnostic(
                hp,
                format!(
                    "the {} cylinder's loop is unstable inside controller.uncertainty: pole radius {r} (expected below {one}) at {} with {}; {}",
                    j.key(),
                    corner_text(&m.worst_corner),
                    point_text(&m.worst_point),
                    match c.hydraulic.boundary_layer {
                        excavator_spec::ir::BoundaryLayer::Sampled => "the sampled layer is deadbeat only for a valve that follows its command within the sample: fix a wider layer (m/s^2), or narrow the uncertainty",
                        excavator_spec::ir::BoundaryLayer::Fixed(_) => "widen the boundary layer, or narrow the uncertainty",
                    }
                ),
            ));
        }
    }
    if let excavator_spec::ir::BoundaryLayer::Fixed(phi) = c.hydraulic.boundary_layer {
        let p = model.parameters();
        let points = stability::operating_points(model);
        for j in Joint::ALL {
            let cyl = &p.cylinders[j.index()];
            let per_volt = points[j.index()]
                .iter()
                .map(|pt| stability::largest_valve_gain(cyl, &p.hydraulics, pt.stroke) / pt.mass)
                .fold(0.0, f64::max)
                * c.uncertainty.valve_gain.1
                * c.axis_sample_time;
            let gain = per_volt * (c.hydraulic.switching_gain + c.hydraulic.fuzzy_gain) / phi;
            if gain > 1.0 {
                let (gain, one) = pair(gain, 1.0);
                let (phi, least) = pair(phi, per_volt * (c.hydraulic.switching_gain + c.hydraulic.fuzzy_gain));
                d.push(loaded.diagnostic(
                    hp,
                    format!(
                        "the boundary layer {phi} m/s^2 is too thin for the {} ms axis sample time: at the lightest reflected mass and {}x the valve gain (controller.uncertainty), the {} cylinder's switching terms would move S by {gain} times itself per sample (expected at most {one}); use at least {least} m/s^2, or `sampled`",
                        n(c.axis_sample_time * 1e3),
                        n(c.uncertainty.valve_gain.1),
                        j.key()
                    ),
                ));
            }
        }
    }
    margins
}

fn corner_text(c: &Corner) -> String {
    format!("valve gain x{}, bulk modulus x{}, moving mass x{}", n(c.valve_gain), n(c.bulk_modulus), n(c.moving_mass))
}

fn point_text(p: &stability::OperatingPoint) -> String {
    format!("stroke {} mm and reflected mass {} kg", n(p.stroke * 1e3), n(p.mass))
}

/// The margins as the summary lines of `excavator check`.
pub fn summary(m: &Margins) -> String {
    let mut s = String::new();
    let _ = write_summary(&mut s, m);
    s
}

fn write_summary(s: &mut String, m: &Margins) -> std::fmt::Result {
    writeln!(s, "kinematic margins")?;
    for j in Joint::ALL {
        let i = j.index();
        let r = &m.reach[i];
        let (min_arm, max_arm) = m.moment_arm[i];
        writeln!(
            s,
            "  {:<7} stroke margin {} mm retracted (at {}), {} mm extended (at {}); moment arm {}-{} mm/rad",
            j.key(),
            n(r.retracted.0 * 1e3),
            deg(r.retracted.1),
            n(r.extended.0 * 1e3),
            deg(r.extended.1),
            n(min_arm * 1e3),
            n(max_arm * 1e3)
        )?;
    }
    if let Some(t) = m.transmission_angle {
        writeln!(s, "  bucket four-bar: smallest transmission angle {} deg", n(t))?;
    }
    let (c, q) = m.jacobian_condition;
    let (c, limit) = pair(c, MAX_JACOBIAN_CONDITION);
    writeln!(s, "  tip Jacobian: worst condition number {c} at {} (limit {limit})", pose_deg(&q))?;
    for j in Joint::ALL {
        let g = &m.gravity[j.index()];
        // What it needs against what it has, and the margin against 1: told apart when close.
        let (force, capacity) = pair(g.force.abs() / 1e3, g.capacity / 1e3);
        writeln!(
            s,
            "  gravity: the {} cylinder needs at most {force} kN of {capacity} kN available ({}x margin) at {}",
            j.key(),
            pair(g.ratio(), 1.0).0,
            pose_deg(&g.pose)
        )?;
    }
    writeln!(
        s,
        "cylinder loop margins (linearised with the observer at the axis sample, over the stroke, the reflected mass and controller.uncertainty)"
    )?;
    for j in Joint::ALL {
        let c = &m.stability.cylinders[j.index()];
        let limit = match c.valve_gain_limit {
            Some(g) => format!("loses stability at {}x the valve gain", n(g)),
            None => format!("stable up to {}x the valve gain", n(stability::VALVE_GAIN_SEARCH_MAX)),
        };
        writeln!(
            s,
            "  {:<7} oil column {}-{} rad/s; {limit}; worst pole radius {} at {} with {}",
            j.key(),
            n(c.oil_column.0),
            n(c.oil_column.1),
            faithful_radius(c.worst_pole_radius),
            corner_text(&c.worst_corner),
            point_text(&c.worst_point)
        )?;
    }
    Ok(())
}

/// A pole radius close to 1 told apart from 1: its distance from the unit circle matters.
fn faithful_radius(r: f64) -> String {
    pair(r, 1.0).0
}

/// A point, for tests and messages.
pub fn fmt_point(p: &Point) -> String {
    format!("({}, {})", n(p.x), n(p.y))
}

/// Each figure of the spec's `datasheet:` against the linkage's: more than the tolerance off
/// is an error at the figure's key with both numbers and the pin coordinates the figure is
/// most sensitive to, the likely culprits.
fn datasheet(loaded: &LoadedSpec, model: &ReferenceModel, sheet: &excavator_spec::ir::Datasheet, d: &mut Diagnostics) {
    let wanted: Vec<_> = sheet.figures.iter().map(|(f, _)| *f).collect();
    // Only when a figure misses: moving each pin recomputes the sheet's figures.
    let mut sensitivities = None;
    for (k, &(figure, published)) in sheet.figures.iter().enumerate() {
        let (unit, scale) = if figure.is_force() { ("kN", 1e-3) } else { ("m", 1.0) };
        let path = format!("datasheet.{}", figure.key());
        let Some(c) = crate::working_range::figure(model, figure) else {
            d.push(loaded.diagnostic(
                &path,
                format!(
                    "the datasheet gives {} {unit}, but the linkage cannot reach the pose this figure needs inside its joint limits",
                    n(published * scale)
                ),
            ));
            continue;
        };
        let off = (c.value - published) / published;
        if off.abs() <= sheet.tolerance {
            continue;
        }
        let slopes =
            sensitivities.get_or_insert_with(|| crate::working_range::pin_sensitivities(&loaded.spec, &wanted));
        let mut ranked: Vec<(&str, f64)> =
            slopes.iter().filter_map(|(pin, s)| s[k].map(|slope| (pin.path.as_str(), slope))).collect();
        ranked.sort_by(|a, b| b.1.abs().total_cmp(&a.1.abs()));
        // Slopes per metre of pin, shown per millimetre: N/m as kN/mm, m/m as mm/mm.
        let (per, shown) = if figure.is_force() { ("kN/mm", 1e-6) } else { ("mm/mm", 1.0) };
        let culprits: Vec<String> =
            ranked.iter().take(CULPRITS).map(|(path, slope)| format!("{path} ({:+.2} {per})", slope * shown)).collect();
        d.push(loaded.diagnostic(
            &path,
            format!(
                "the linkage gives {} {unit} (at boom {}, arm {}, bucket {} deg), the datasheet {} {unit}: {} % off, beyond the tolerance of {} %; most sensitive to {}",
                n(c.value * scale),
                crate::working_range::degrees(c.pose[0]),
                crate::working_range::degrees(c.pose[1]),
                crate::working_range::degrees(c.pose[2]),
                n(published * scale),
                n(off * 100.0),
                n(sheet.tolerance * 100.0),
                culprits.join(", ")
            ),
        ));
    }
}

/// How many pin coordinates a missed datasheet figure names.
const CULPRITS: usize = 3;
