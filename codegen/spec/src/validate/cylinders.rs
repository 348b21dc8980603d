//! Cylinders and the linkages that turn their strokes into joint motion.

use serde_yaml::Value;

use super::context::{Context, join, num, written};
use super::hydraulics::valve;
use crate::fmt::pair;
use crate::ir::{Assembly, Body, Cylinder, CylinderLinkage, FourBar, Friction, Joint, Linkage, Pin, Valve};
use crate::plausible;
use crate::raw::{RawCylinder, RawCylinders, RawFourBar, RawFriction, RawPin};
use crate::units::Dimension;

pub fn cylinders(
    cx: &mut Context,
    raw: &RawCylinders,
    path: &str,
    linkage: Option<&Linkage>,
    default_valve: Option<&Valve>,
) -> Option<[Cylinder; 3]> {
    let mut out = Vec::new();
    for (joint, c) in Joint::ALL.into_iter().zip([&raw.boom, &raw.arm, &raw.bucket]) {
        let p = join(path, joint.key());
        let Some(c) = cx.required(&p, c.as_ref(), "the cylinder's pins, sizes and friction") else {
            continue;
        };
        if let Some(c) = cylinder(cx, c, &p, joint, linkage, default_valve) {
            out.push(c);
        }
    }
    out.try_into().ok()
}

fn cylinder(
    cx: &mut Context,
    raw: &RawCylinder,
    path: &str,
    joint: Joint,
    linkage: Option<&Linkage>,
    default_valve: Option<&Valve>,
) -> Option<Cylinder> {
    let geometry = cylinder_linkage(cx, raw, path, joint, linkage);
    let bore_path = join(path, "bore");
    let bore = cx.positive_in(&bore_path, raw.bore.as_ref(), &plausible::BORE);
    let rod = cx.positive_in(&join(path, "rod_diameter"), raw.rod_diameter.as_ref(), &plausible::ROD_DIAMETER);
    if let (Some(b), Some(r)) = (bore, rod)
        && r >= b
    {
        let (rod, bore) = pair(r * 1e3, b * 1e3);
        cx.error(
            &join(path, "rod_diameter"),
            format!(
                "the rod must be thinner than the bore (got rod {rod} mm; bore {bore} mm): the annulus area A2 would be {}",
                if r == b { "zero" } else { "negative" }
            ),
        );
    }
    let stroke_path = join(path, "stroke");
    let stroke = cx.positive_in(&stroke_path, raw.stroke.as_ref(), &plausible::STROKE);
    let retracted_path = join(path, "retracted_length");
    let retracted = cx.positive_in(&retracted_path, raw.retracted_length.as_ref(), &plausible::RETRACTED_LENGTH);
    if let (Some(s), Some(l)) = (stroke, retracted)
        && l <= s
    {
        let (l, s) = pair(l, s);
        cx.error(
            &retracted_path,
            format!("a cylinder's retracted pin-to-pin length must exceed its stroke (got {l} m; stroke {s} m)"),
        );
    }
    let hose = cx.positive_in(&join(path, "hose_volume"), raw.hose_volume.as_ref(), &plausible::HOSE_VOLUME);
    let mass = cx.positive_in(&join(path, "moving_mass"), raw.moving_mass.as_ref(), &plausible::MOVING_MASS);
    let friction_path = join(path, "friction");
    let friction = cx
        .required(&friction_path, raw.friction.as_ref(), "coulomb and viscous friction")
        .and_then(|f| self::friction(cx, f, &friction_path));
    let load_pin = cx.boolean(&join(path, "load_pin"), raw.load_pin.as_ref());
    let valve = match &raw.valve {
        Some(v) => valve(cx, v, &join(path, "valve")),
        None => default_valve.cloned(),
    };
    // Pins on the base are written in the frame the linkage is given in; the IR's base frame
    // is on the ground, `base_height` below it.
    let lift = linkage.map_or(0.0, |l| l.base_height);
    let geometry = geometry.map(|g| match g {
        CylinderLinkage::TwoPin { base, rod } => {
            let on_ground = |p: Pin| if p.body == Body::Base { Pin { at: [p.at[0], p.at[1] + lift], ..p } } else { p };
            CylinderLinkage::TwoPin { base: on_ground(base), rod: on_ground(rod) }
        }
        four_bar => four_bar,
    });
    Some(Cylinder {
        joint,
        linkage: geometry?,
        bore: bore?,
        rod_diameter: rod.filter(|r| *r < bore.unwrap_or(0.0))?,
        stroke: stroke?,
        retracted_length: retracted.filter(|l| *l > stroke.unwrap_or(f64::INFINITY))?,
        hose_volume: hose?,
        moving_mass: mass?,
        friction: friction?,
        load_pin: load_pin?,
        valve: valve?,
    })
}

fn friction(cx: &mut Context, raw: &RawFriction, path: &str) -> Option<Friction> {
    let coulomb = cx.non_negative_in(&join(path, "coulomb"), raw.coulomb.as_ref(), &plausible::FRICTION_FORCE);
    let viscous = cx.non_negative_in(&join(path, "viscous"), raw.viscous.as_ref(), &plausible::VISCOUS_FRICTION);
    let bp = join(path, "breakaway");
    let breakaway = cx.optional_in(&bp, raw.breakaway.as_ref(), &plausible::FRICTION_FORCE);
    let vp = join(path, "breakaway_velocity");
    let velocity = cx.optional_quantity(&vp, raw.breakaway_velocity.as_ref(), Dimension::VELOCITY);
    let coulomb = coulomb?;
    let breakaway = breakaway.unwrap_or(coulomb);
    if breakaway < coulomb {
        let (b, c) = pair(breakaway, coulomb);
        cx.error(&bp, format!("the breakaway force must be at least the Coulomb force (got {b} N; Coulomb {c} N)"));
        return None;
    }
    let velocity = match velocity {
        Some(v) if v > 0.0 => cx.plausible(&vp, raw.breakaway_velocity.as_ref(), v, &plausible::BREAKAWAY_VELOCITY)?,
        Some(v) => {
            cx.error(&vp, format!("must be positive (got {} m/s; expected a velocity > 0)", num(v)));
            return None;
        }
        // Without a Stribeck drop the velocity scale has no effect; any positive value does.
        None if breakaway == coulomb => 1.0,
        None => {
            cx.error(&vp, "missing (expected a velocity: the breakaway force exceeds the Coulomb force, so the Stribeck velocity scale is needed)");
            return None;
        }
    };
    Some(Friction { coulomb, viscous: viscous?, breakaway, breakaway_velocity: velocity })
}

fn cylinder_linkage(
    cx: &mut Context,
    raw: &RawCylinder,
    path: &str,
    joint: Joint,
    linkage: Option<&Linkage>,
) -> Option<CylinderLinkage> {
    let names = linkage.map(|l| l.body_names.clone());
    let base = pin(cx, raw.base_pin.as_ref(), &join(path, "base_pin"), names.as_ref());
    match (&raw.rod_pin, &raw.four_bar) {
        (Some(r), None) => {
            let rod_path = join(path, "rod_pin");
            let rod = pin(cx, Some(r), &rod_path, names.as_ref());
            let (base, rod) = (base?, rod?);
            let bodies = [joint.parent(), joint.child()];
            let names = names?;
            if base.body == rod.body || !bodies.contains(&base.body) || !bodies.contains(&rod.body) {
                cx.error(
                    path,
                    format!(
                        "the pins of a two-pin cylinder must sit on the two bodies the {} joint connects ({} and {}); got {} and {}",
                        joint.key(),
                        names[joint.parent().index()],
                        names[joint.child().index()],
                        names[base.body.index()],
                        names[rod.body.index()],
                    ),
                );
                return None;
            }
            Some(CylinderLinkage::TwoPin { base, rod })
        }
        (None, Some(f)) => {
            let fp = join(path, "four_bar");
            four_bar(cx, f, &fp, joint, base, names.as_ref()).map(CylinderLinkage::FourBar)
        }
        (Some(_), Some(_)) => {
            cx.error(path, "give rod_pin (a two-pin cylinder) or four_bar (a cylinder driving an H-link), not both");
            None
        }
        (None, None) => {
            cx.error(path, "missing rod_pin (a two-pin cylinder) or four_bar (a cylinder driving an H-link)");
            None
        }
    }
}

fn four_bar(
    cx: &mut Context,
    raw: &RawFourBar,
    path: &str,
    joint: Joint,
    base: Option<Pin>,
    names: Option<&[String; 4]>,
) -> Option<FourBar> {
    let pivot_path = join(path, "h_link_pivot");
    let pivot = pin(cx, raw.h_link_pivot.as_ref(), &pivot_path, names);
    let pin_path = join(path, "bucket_link_pin");
    let bucket_pin = pin(cx, raw.bucket_link_pin.as_ref(), &pin_path, names);
    let h_len = cx.positive_in(&join(path, "h_link_length"), raw.h_link_length.as_ref(), &plausible::LINK_LENGTH);
    let b_len =
        cx.positive_in(&join(path, "bucket_link_length"), raw.bucket_link_length.as_ref(), &plausible::LINK_LENGTH);
    let assembly = cx.choice(
        &join(path, "assembly"),
        raw.assembly.as_ref(),
        &[("left", Assembly::Left), ("right", Assembly::Right)],
    );
    let names = names?;
    let mut on = |p: Option<Pin>, body: Body, p_path: &str, role: &str| -> Option<Pin> {
        let p = p?;
        if p.body != body {
            cx.error(
                p_path,
                format!(
                    "the {role} must sit on {} (the body the {} joint is mounted on{}); got {}",
                    names[body.index()],
                    joint.key(),
                    if body == joint.child() { "'s child" } else { "" },
                    names[p.body.index()]
                ),
            );
            return None;
        }
        Some(p)
    };
    let base = on(base, joint.parent(), &path.replace(".four_bar", ".base_pin"), "cylinder base pin");
    let pivot = on(pivot, joint.parent(), &pivot_path, "H-link pivot");
    let bucket_pin = on(bucket_pin, joint.child(), &pin_path, "bucket-link pin");
    Some(FourBar {
        base: base?,
        h_link_pivot: pivot?,
        h_link_length: h_len?,
        bucket_link_pin: bucket_pin?,
        bucket_link_length: b_len?,
        assembly: assembly?,
    })
}

fn pin(cx: &mut Context, raw: Option<&RawPin>, path: &str, names: Option<&[String; 4]>) -> Option<Pin> {
    let raw = cx.required(path, raw, "a pin { link, at: [x, z] }")?;
    let link_path = join(path, "link");
    let name = cx.string(&link_path, raw.link.as_ref(), "the name of the body the pin is on");
    let at = cx.point(&join(path, "at"), raw.at.as_ref());
    let names = names?;
    let name = name?;
    let body = match names.iter().position(|n| *n == name) {
        Some(i) => Body::ALL[i],
        None => {
            cx.error(
                &link_path,
                format!("no body is called {} (the bodies are {})", written(&Value::String(name)), names.join(", ")),
            );
            return None;
        }
    };
    Some(Pin { body, at: at? })
}
