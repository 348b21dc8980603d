//! Raw spec → validated [`MachineSpec`], collecting every problem.

pub mod can;
pub mod context;
pub mod controller;
pub mod cylinders;
pub mod datasheet;
pub mod hydraulics;
pub mod linkage;
pub mod matrix;

use std::path::PathBuf;

use context::{Context, num};

use crate::ir::MachineSpec;
use crate::raw::{RawMachine, RawSpec};
use crate::units::Dimension;

/// Validates `raw`; diagnostics go to `cx`. `files` collects every further file read (a
/// URDF), so that the proc-macro can make cargo track it.
pub fn validate(cx: &mut Context, raw: &RawSpec, files: &mut Vec<PathBuf>) -> Option<MachineSpec> {
    let machine = cx.required("machine", raw.machine.as_ref(), "the machine section (name, description, gravity)");
    let machine = machine.and_then(|m| self::machine(cx, m));

    let linkage = cx.required("linkage", raw.linkage.as_ref(), "the linkage section").and_then(|l| {
        if l.urdf.is_some() || l.joints.is_some() || l.tip_frame.is_some() {
            crate::urdf::linkage(cx, l, "linkage", files)
        } else {
            linkage::linkage(cx, l, "linkage").map(|l| (l, Vec::new()))
        }
    });
    let (mut linkage, derived) = match linkage {
        Some((l, d)) => (Some(l), d),
        None => (None, Vec::new()),
    };

    let hydraulics_raw = cx.required("hydraulics", raw.hydraulics.as_ref(), "the hydraulics section");
    let hydraulics = hydraulics_raw.and_then(|h| hydraulics::hydraulics(cx, h, "hydraulics"));
    let default_valve = hydraulics_raw.and_then(|h| {
        cx.required("hydraulics.valve", h.valve.as_ref(), "the servovalve (flow gain or rating, voltage range)")
            .and_then(|v| hydraulics::valve(cx, v, "hydraulics.valve"))
    });

    let cylinders = cx
        .required("cylinders", raw.cylinders.as_ref(), "the cylinders section (boom, arm, bucket)")
        .and_then(|c| cylinders::cylinders(cx, c, "cylinders", linkage.as_ref(), default_valve.as_ref()));

    if let (Some(l), Some(c)) = (linkage.as_mut(), cylinders.as_ref()) {
        let mut ok = true;
        for d in &derived {
            let (joint, cylinder) = (&mut l.joints[d.joint.index()], &c[d.joint.index()]);
            match crate::geometry::range_within_stroke(cylinder, joint, d.margin, d.hint) {
                Ok((lower, upper)) => (joint.lower, joint.upper) = (lower, upper),
                Err(why) => {
                    cx.error(&d.path, format!("no range from the {} cylinder: {why}", d.joint.key()));
                    ok = false;
                }
            }
        }
        if !ok {
            linkage = None;
        }
    } else if !derived.is_empty() {
        // The ranges cannot be derived without the cylinders (their problems are reported).
        linkage = None;
    }

    if let (Some(c), Some(h)) = (cylinders.as_ref(), hydraulics.as_ref()) {
        friction_within_force(cx, c, h);
    }

    let valves: Vec<_> = match &cylinders {
        Some(c) => c.iter().map(|c| &c.valve).collect(),
        None => default_valve.iter().collect(),
    };
    let controller = cx
        .required("controller", raw.controller.as_ref(), "the controller section")
        .and_then(|c| controller::controller(cx, c, "controller", &valves));

    let can = cx
        .required("can", raw.can.as_ref(), "the CAN section (bitrate, messages)")
        .and_then(|c| can::can_layout(cx, c, "can", cylinders.as_ref()));

    // Some(None): given and invalid (reported); None: not given.
    let datasheet = raw.datasheet.as_ref().map(|d| datasheet::datasheet(cx, d, "datasheet"));

    let (name, description, gravity) = machine?;
    Some(MachineSpec {
        name,
        description,
        gravity,
        linkage: linkage?,
        cylinders: cylinders?,
        hydraulics: hydraulics?,
        controller: controller?,
        can: can?,
        datasheet: datasheet.map_or(Some(None), |d| d.map(Some))?,
    })
}

fn machine(cx: &mut Context, raw: &RawMachine) -> Option<(String, String, [f64; 2])> {
    let mut name = cx.string("machine.name", raw.name.as_ref(), "the machine's name, a Rust identifier such as pc05");
    if let Some(why) = name.as_deref().and_then(crate::names::machine_name_problem) {
        cx.error("machine.name", why);
        name = None;
    }
    let description = cx.string("machine.description", raw.description.as_ref(), "a one-line description");
    let g = cx.quantities(
        "machine.gravity",
        raw.gravity.as_ref(),
        [Dimension::ACCELERATION; 3],
        "the gravity vector [x, y, z] in the base frame, m/s^2",
    );
    if let Some([_, gy, _]) = g
        && gy != 0.0
    {
        cx.error(
            &context::item("machine.gravity", 1),
            format!(
                "the model is planar in x-z: a lateral gravity component would be lost (got y = {} m/s^2; expected 0)",
                num(gy)
            ),
        );
    }
    let [gx, gy, gz] = g?;
    // A lateral component is reported above; the rest only of a planar vector.
    let g = if gy == 0.0 { gravity(cx, [gx, gy, gz]) } else { None };
    Some((name?, description?, g?))
}

/// Gravity as it can be where an excavator works: pointing down (−z of the base frame, z up
/// as docs/conventions.md has it), of the Earth's magnitude, tilted no more than a machine
/// stands; (x, z) when so.
fn gravity(cx: &mut Context, [gx, gy, gz]: [f64; 3]) -> Option<[f64; 2]> {
    use crate::plausible::{GRAVITY, MAX_TILT_DEG};
    let path = "machine.gravity";
    if gz >= 0.0 {
        cx.error(
            &context::item(path, 2),
            format!(
                "gravity must point down, along -z of the base frame (got z = {} m/s^2; z is up, so a level machine has [0, 0, -9.81 m/s^2])",
                num(gz)
            ),
        );
        return None;
    }
    let magnitude = (gx * gx + gy * gy + gz * gz).sqrt();
    cx.plausible(path, None, magnitude, &GRAVITY)?;
    let tilt = gx.abs().atan2(-gz).to_degrees();
    if tilt > MAX_TILT_DEG {
        let (tilt, limit) = crate::fmt::pair(tilt, MAX_TILT_DEG);
        cx.error(
            path,
            format!("gravity tilts the base frame {tilt} deg from level (expected at most {limit} deg: a machine on a slope that steep would tip over)"),
        );
        return None;
    }
    Some([gx, gz])
}

/// A cylinder whose friction is at least what its head side pushes at the relief pressure
/// never moves: the friction of a datasheet is a few per cent of that force (notes §7).
fn friction_within_force(cx: &mut Context, cylinders: &[crate::ir::Cylinder; 3], h: &crate::ir::Hydraulics) {
    for c in cylinders {
        let force = c.head_area() * h.relief_pressure;
        if c.friction.breakaway >= force {
            let key = if c.friction.breakaway > c.friction.coulomb { "breakaway" } else { "coulomb" };
            let (friction, force) = crate::fmt::pair(c.friction.breakaway, force);
            cx.error(
                &format!("cylinders.{}.friction.{key}", c.joint.key()),
                format!(
                    "the friction {friction} N is at least the cylinder's force at the relief pressure ({force} N, A1 × relief): it would never move"
                ),
            );
        }
    }
}
