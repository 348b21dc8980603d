//! The CAN layout: unique IDs and names, signals inside their frames and not overlapping,
//! scalings able to represent their ranges, every sensor and command the controller needs,
//! and a bus load under the limit.

use std::collections::BTreeMap;

use serde_yaml::Value;

use super::context::{Context, item, join, num, written};
use crate::can::{MAX_BUS_LOAD, bus_load, representable_range, signal_bits};
use crate::fmt::pair;
use crate::ir::{AxisLoops, ByteOrder, CanLayout, CanMessage, Cylinder, Direction, Joint, Signal, SignalKind};
use crate::plausible::{self, Range};
use crate::raw::{RawCan, RawCanMessage, RawSignal};
use crate::units::Dimension;

pub fn can_layout(cx: &mut Context, raw: &RawCan, path: &str, cylinders: Option<&[Cylinder; 3]>) -> Option<CanLayout> {
    let bitrate_path = join(path, "bitrate");
    let bitrate = cx.positive_in(&bitrate_path, raw.bitrate.as_ref(), &plausible::BITRATE);
    let mp = join(path, "messages");
    let raw_messages = cx.required(&mp, raw.messages.as_ref(), "a list of messages")?;
    let mut messages = Vec::new();
    let mut ok = true;
    for (i, m) in raw_messages.iter().enumerate() {
        match message(cx, m, &item(&mp, i)) {
            Some(m) => messages.push(m),
            None => ok = false,
        }
    }
    if !ok {
        return None;
    }
    uniqueness(cx, &messages, &mp);
    let layout = CanLayout { bitrate: bitrate?, messages };
    if let Some(c) = cylinders {
        coverage(cx, &layout, path, c);
    }
    let load = bus_load(&layout);
    if load > MAX_BUS_LOAD {
        let (load, limit) = pair(100.0 * load, 100.0 * MAX_BUS_LOAD);
        cx.error(
            path,
            format!(
                "the bus load is {load} % at {} kbit/s (expected under {limit} %); lengthen cycle times or raise the bitrate",
                num(layout.bitrate / 1e3)
            ),
        );
    }
    Some(layout)
}

/// A message's or signal's name, checked by `rule` (a `crate::names` rule: what the name
/// becomes in the generated code, the DBC and the CSV).
fn name(
    cx: &mut Context,
    path: &str,
    leaf: Option<&Value>,
    what: &str,
    rule: fn(&str) -> Result<String, String>,
) -> Option<String> {
    let s = cx.string(path, leaf, what)?;
    match rule(&s) {
        Ok(_) => Some(s),
        Err(why) => {
            cx.error(path, why);
            None
        }
    }
}

fn message(cx: &mut Context, raw: &RawCanMessage, path: &str) -> Option<CanMessage> {
    let name = name(cx, &join(path, "name"), raw.name.as_ref(), "a message name", crate::names::message_type);
    let ext_path = join(path, "extended");
    let extended = match &raw.extended {
        None => Some(false),
        Some(e) => cx.boolean(&ext_path, Some(e)),
    };
    let id_max = if extended == Some(true) { 0x1FFF_FFFF } else { 0x7FF };
    let id = cx.integer(
        &join(path, "id"),
        raw.id.as_ref(),
        0,
        id_max,
        if extended == Some(true) { "a 29-bit identifier" } else { "an 11-bit identifier" },
    );
    let length = cx.integer(&join(path, "length"), raw.length.as_ref(), 0, 8, "the data length in bytes");
    let cycle_time = cx.positive_in(&join(path, "cycle_time"), raw.cycle_time.as_ref(), &plausible::CYCLE_TIME);
    let direction = cx.choice(
        &join(path, "direction"),
        raw.direction.as_ref(),
        &[("sensor", Direction::Sensor), ("command", Direction::Command)],
    );
    let sp = join(path, "signals");
    let raw_signals = cx.required(&sp, raw.signals.as_ref(), "a list of signals")?;
    let length = u8::try_from(length?).ok()?;
    let mut signals = Vec::new();
    let mut ok = true;
    for (i, s) in raw_signals.iter().enumerate() {
        match signal(cx, s, &item(&sp, i), length, direction) {
            Some(s) => signals.push(s),
            None => ok = false,
        }
    }
    if ok {
        overlaps(cx, &signals, &sp, length);
    }
    Some(CanMessage {
        name: name?,
        id: u32::try_from(id?).ok()?,
        extended: extended?,
        length,
        cycle_time: cycle_time?,
        direction: direction?,
        signals: ok.then_some(signals)?,
    })
}

fn signal_kind(cx: &mut Context, path: &str, leaf: Option<&Value>) -> Option<SignalKind> {
    type PerJoint = fn(Joint) -> SignalKind;
    const PER_JOINT: &[(&str, PerJoint)] = &[
        ("joint_angle", SignalKind::JointAngle),
        ("ram_force", SignalKind::RamForce),
        ("head_pressure", SignalKind::HeadPressure),
        ("rod_pressure", SignalKind::RodPressure),
        ("spool_position", SignalKind::SpoolPosition),
        ("valve_voltage", SignalKind::ValveVoltage),
        ("piston_velocity", SignalKind::PistonVelocity),
        ("position_setpoint", SignalKind::PositionSetpoint),
        ("velocity_setpoint", SignalKind::VelocitySetpoint),
        ("acceleration_setpoint", SignalKind::AccelerationSetpoint),
        ("force_setpoint", SignalKind::ForceSetpoint),
    ];
    let expected = "joint_angle, ram_force, head_pressure, rod_pressure, spool_position, valve_voltage, piston_velocity, position_setpoint, velocity_setpoint, acceleration_setpoint or force_setpoint followed by .boom, .arm or .bucket; supply_pressure; emergency_stop; or axis_enable";
    let s = cx.string(path, leaf, expected)?;
    let kind = match s.as_str() {
        "supply_pressure" => Some(SignalKind::SupplyPressure),
        "emergency_stop" => Some(SignalKind::EmergencyStop),
        "axis_enable" => Some(SignalKind::AxisEnable),
        _ => s.split_once('.').and_then(|(q, j)| {
            let joint = Joint::ALL.into_iter().find(|x| x.key() == j)?;
            PER_JOINT.iter().find(|(n, _)| *n == q).map(|(_, f)| f(joint))
        }),
    };
    if kind.is_none() {
        cx.error(path, format!("expected {expected} (got {s:?})"));
    }
    kind
}

/// Where what a signal carries plausibly lies (its dimension the range's).
fn range_of(kind: SignalKind) -> Range {
    match kind {
        SignalKind::JointAngle(_) => plausible::SIGNAL_ANGLE,
        SignalKind::RamForce(_) | SignalKind::ForceSetpoint(_) => plausible::SIGNAL_FORCE,
        SignalKind::HeadPressure(_) | SignalKind::RodPressure(_) | SignalKind::SupplyPressure => {
            plausible::SIGNAL_PRESSURE
        }
        SignalKind::SpoolPosition(_) | SignalKind::EmergencyStop | SignalKind::AxisEnable => plausible::SIGNAL_PLAIN,
        SignalKind::ValveVoltage(_) => plausible::VALVE_VOLTAGE,
        SignalKind::PistonVelocity(_) | SignalKind::VelocitySetpoint(_) => plausible::SIGNAL_VELOCITY,
        SignalKind::PositionSetpoint(_) => plausible::SIGNAL_POSITION,
        SignalKind::AccelerationSetpoint(_) => plausible::SIGNAL_ACCELERATION,
    }
}

fn signal(
    cx: &mut Context,
    raw: &RawSignal,
    path: &str,
    frame_bytes: u8,
    direction: Option<Direction>,
) -> Option<Signal> {
    let name = name(cx, &join(path, "name"), raw.name.as_ref(), "a signal name", crate::names::signal_field);
    let carries_path = join(path, "carries");
    let kind = signal_kind(cx, &carries_path, raw.carries.as_ref());
    if let (Some(k), Some(d)) = (kind, direction)
        && k.direction() != d
    {
        let (want, got) = match k.direction() {
            Direction::Sensor => ("sensor", "command"),
            Direction::Command => ("command", "sensor"),
        };
        cx.error(&carries_path, format!("{} belongs in a {want} message, not a {got} message", k.spec_name()));
    }
    let start = cx.integer(&join(path, "start_bit"), raw.start_bit.as_ref(), 0, 63, "the start bit");
    let length = cx.integer(&join(path, "length"), raw.length.as_ref(), 1, 64, "the length in bits");
    let order = cx.choice(
        &join(path, "byte_order"),
        raw.byte_order.as_ref(),
        &[("little_endian", ByteOrder::LittleEndian), ("big_endian", ByteOrder::BigEndian)],
    );
    let signed = cx.boolean(&join(path, "signed"), raw.signed.as_ref());
    let carried = kind.map(range_of);
    let dim = carried.map_or(Dimension::NONE, |r| r.dimension);
    let scale_path = join(path, "scale");
    let scale = cx.quantity(&scale_path, raw.scale.as_ref(), dim);
    if scale == Some(0.0) {
        cx.error(&scale_path, "the scale must not be zero (every raw value would read as the offset)");
    }
    let offset = match &raw.offset {
        None => Some(0.0),
        Some(o) => cx.quantity_value(&join(path, "offset"), o, dim),
    };
    let range_path = join(path, "range");
    let range = cx.quantities(&range_path, raw.range.as_ref(), [dim; 2], "the physical range [min, max]");
    let (start, length, order) = (u16::try_from(start?).ok()?, u16::try_from(length?).ok()?, order?);
    if signal_bits(start, length, order, frame_bytes).is_none() {
        cx.error(
            path,
            format!(
                "the signal (start bit {start}, {length} bit{}, {}) does not fit in the {frame_bytes}-byte frame",
                if length == 1 { "" } else { "s" },
                match order {
                    ByteOrder::LittleEndian => "little-endian",
                    ByteOrder::BigEndian => "big-endian",
                }
            ),
        );
        return None;
    }
    let [min, max] = range?;
    if min >= max {
        cx.error(
            &range_path,
            format!("the range must have min < max (got {})", raw.range.as_ref().map(written).unwrap_or_default()),
        );
        return None;
    }
    // What the signal carries bounds its range, its offset and (by the range) its scale, so
    // that no number on the bus, in the code or in the DBC is astronomic.
    let carried = carried?;
    let ends = cx.plausible_items(&range_path, raw.range.as_ref(), [min, max], &carried);
    let offset_path = join(path, "offset");
    let offset = offset.and_then(|o| cx.plausible(&offset_path, raw.offset.as_ref(), o, &carried));
    let [min, max] = ends?;
    if let Some(s) = scale
        && s.abs() > max - min
    {
        let (s, span) = pair(s.abs(), max - min);
        let unit = kind.map_or("", SignalKind::unit);
        let (s, span) = if unit.is_empty() { (s, span) } else { (format!("{s} {unit}"), format!("{span} {unit}")) };
        cx.error(&scale_path, format!("the scale {s} is more than the whole range ({span}): one count would span it"));
        return None;
    }
    let s = Signal {
        name: name?,
        kind: kind?,
        start_bit: start,
        length,
        byte_order: order,
        signed: signed?,
        scale: scale.filter(|s| *s != 0.0)?,
        offset: offset?,
        min,
        max,
    };
    let (lo, hi) = representable_range(&s);
    let tol = 1e-9 * (lo.abs() + hi.abs());
    if min < lo - tol || max > hi + tol {
        // The represented ends are scaled raw integers: printed as exactly as the check
        // reads them ([-32768, 32767], not [-32770, 32770]), and the declared range with the
        // same digits, which keep it outside.
        let [lo, hi, min, max] = crate::fmt::faithful([lo, hi, min, max], |[l, h, min, max]| {
            (l - lo).abs() <= tol && (h - hi).abs() <= tol && (min < l - tol || max > h + tol)
        });
        cx.error(
            &range_path,
            format!(
                "a {}-bit {} signal with scale {} and offset {} represents [{lo}, {hi}] {}, which does not cover the declared range [{min}, {max}]",
                length,
                if s.signed { "signed" } else { "unsigned" },
                num(s.scale),
                num(s.offset),
                s.kind.unit(),
            ),
        );
    }
    Some(s)
}

fn overlaps(cx: &mut Context, signals: &[Signal], path: &str, frame_bytes: u8) {
    let mut owner: BTreeMap<u16, usize> = BTreeMap::new();
    for (i, s) in signals.iter().enumerate() {
        let bits = signal_bits(s.start_bit, s.length, s.byte_order, frame_bytes).unwrap_or_default();
        if let Some((b, j)) = bits.iter().find_map(|b| owner.get(b).map(|j| (*b, *j))) {
            cx.error(&item(path, i), format!("signal {} overlaps signal {} at bit {b}", s.name, signals[j].name));
            continue;
        }
        for b in bits {
            owner.insert(b, i);
        }
    }
}

fn uniqueness(cx: &mut Context, messages: &[CanMessage], path: &str) {
    let mut ids: BTreeMap<(u32, bool), usize> = BTreeMap::new();
    let mut names: BTreeMap<&str, String> = BTreeMap::new();
    let mut kinds: BTreeMap<SignalKind, String> = BTreeMap::new();
    // Names that differ only in case or underscores can give one Rust type.
    let mut types: BTreeMap<String, (&str, String)> = BTreeMap::new();
    for (i, m) in messages.iter().enumerate() {
        let mp = item(path, i);
        if let Ok(t) = crate::names::message_type(&m.name) {
            match types.get(&t) {
                Some((other, first)) if *other != m.name => cx.error(
                    &join(&mp, "name"),
                    format!("{:?} and {other:?} (at {first}) would both be the Rust type {t}", m.name),
                ),
                Some(_) => {}
                None => {
                    types.insert(t, (&m.name, join(&mp, "name")));
                }
            }
        }
        if let Some(j) = ids.insert((m.id, m.extended), i) {
            cx.error(&join(&mp, "id"), format!("ID 0x{:X} is already used by message {}", m.id, messages[j].name));
        }
        if let Some(first) = names.insert(&m.name, mp.clone()) {
            cx.error(&join(&mp, "name"), format!("the message name {} is already used at {first}", m.name));
        }
        for (k, s) in m.signals.iter().enumerate() {
            let sp = item(&join(&mp, "signals"), k);
            if let Some(first) = names.insert(&s.name, sp.clone()) {
                cx.error(&join(&sp, "name"), format!("the name {} is already used at {first}", s.name));
            }
            if let Some(first) = kinds.insert(s.kind, sp.clone()) {
                cx.error(&join(&sp, "carries"), format!("{} is already carried by {first}", s.kind.spec_name()));
            }
        }
    }
}

/// What the bus must carry depends on where the cylinder loops run. On the PC it reads
/// every joint angle, both chamber pressures of each cylinder (eq. 28 needs them) and the
/// load pins where there are some, and sends every valve voltage. With the loops on the
/// machine's axis controllers (the paper's §5.1) it reads every joint angle, ram force and
/// piston velocity, and sends each cylinder's four set-points and the axis enable.
fn coverage(cx: &mut Context, layout: &CanLayout, path: &str, cylinders: &[Cylinder; 3]) {
    use SignalKind as K;
    let valves = Joint::ALL.iter().any(|j| layout.carries(K::ValveVoltage(*j)));
    let on_machine = layout.axis_loops() == AxisLoops::OnTheMachine;
    let mp = join(path, "messages");
    if valves && on_machine {
        cx.error(
            &mp,
            "the layout carries both valve voltages (the PC closes the cylinder loops) and set-points (the machine's axis controllers do); choose one",
        );
        return;
    }
    let mut missing = Vec::new();
    for c in cylinders {
        let j = c.joint;
        let need = if on_machine {
            vec![
                K::JointAngle(j),
                K::RamForce(j),
                K::PistonVelocity(j),
                K::PositionSetpoint(j),
                K::VelocitySetpoint(j),
                K::AccelerationSetpoint(j),
                K::ForceSetpoint(j),
            ]
        } else {
            let mut need = vec![K::JointAngle(j), K::HeadPressure(j), K::RodPressure(j), K::ValveVoltage(j)];
            if c.load_pin {
                need.push(K::RamForce(j));
            }
            need
        };
        missing.extend(need.into_iter().filter(|k| !layout.carries(*k)).map(SignalKind::spec_name));
    }
    if on_machine && !layout.carries(K::AxisEnable) {
        missing.push(K::AxisEnable.spec_name());
    }
    if !missing.is_empty() {
        let rule = if on_machine {
            "with the cylinder loops on the machine the PC needs every joint angle, ram force and piston velocity, and sends each cylinder's position, velocity, acceleration and force set-points and the axis enable"
        } else {
            "with the cylinder loops on the PC it needs every joint angle, both chamber pressures of each cylinder, the load pins it has, and every valve voltage"
        };
        cx.error(&mp, format!("no signal carries {} ({rule})", missing.join(", ")));
    }
}
