//! The text of a spec as the scaffold (and the machine zoo) writes it: numbers to four
//! digits, strings quoted, comments aligned, the valve and CAN sections.

use std::fmt::Write as _;

use excavator_spec::ir::{MachineSpec, Valve, round_sig};

/// A YAML string (JSON's double-quoted strings are YAML's).
pub fn quoted(s: &str) -> String {
    serde_json::to_string(s).unwrap_or_else(|_| format!("{s:?}"))
}

/// A number to 4 significant digits, in Rust's shortest form.
pub fn n4(x: f64) -> String {
    format!("{}", round_sig(x))
}

/// Rounds up to 1, 1.2, 1.5, 2, 2.5, 3, 4, 5, 6 or 8 times a power of ten.
pub fn nice_up(x: f64) -> f64 {
    if !(x.is_finite() && x > 0.0) {
        return 1.0;
    }
    let decade = 10f64.powf(x.log10().floor());
    for m in [1.0, 1.2, 1.5, 2.0, 2.5, 3.0, 4.0, 5.0, 6.0, 8.0, 10.0] {
        if m * decade >= x * (1.0 - 1e-12) {
            return m * decade;
        }
    }
    10.0 * decade
}

/// Lines written `text\u{1}comment` as `text`, padded to `column`, `# comment`.
pub fn align(text: &str, column: usize) -> String {
    let mut out = String::with_capacity(text.len() + 4096);
    for line in text.split_inclusive('\n') {
        match line.split_once('\u{1}') {
            Some((value, comment)) => {
                let width = value.chars().count();
                out.push_str(value);
                out.push_str(&" ".repeat(if width < column { column - width } else { 2 }));
                out.push_str("# ");
                out.push_str(comment);
            }
            None => out.push_str(line),
        }
    }
    out
}

/// A valve's entries under `header` (its comment `label`): rated flow, pressure drop and
/// voltage as a datasheet gives them, or the flow gain.
pub fn valve(o: &mut String, header: &str, v: &Valve, label: &str) {
    let pad = " ".repeat(header.len() - header.trim_start().len() + 2);
    let _ = writeln!(o, "{header}\u{1}{label}");
    match &v.rating {
        Some(r) => {
            let _ = writeln!(o, "{pad}rated_flow: {} L/min", round_sig(r.flow * 60_000.0));
            let _ = writeln!(o, "{pad}rated_pressure_drop: {} bar", round_sig(r.pressure_drop / 1e5));
            let _ = writeln!(o, "{pad}rated_voltage: {} V", round_sig(r.voltage));
        }
        None => {
            let _ = writeln!(o, "{pad}flow_gain: {} m^3/(s V Pa^0.5)", v.flow_gain);
        }
    }
    let _ = writeln!(o, "{pad}voltage_range: [{} V, {} V]", round_sig(v.voltage_min), round_sig(v.voltage_max));
    if let Some(t) = v.spool_time_constant {
        let _ = writeln!(o, "{pad}spool_time_constant: {} ms", round_sig(t * 1e3));
    }
}

/// The PC05's CAN layout with ranges for this machine: forces up to A1 at the relief
/// pressure, positions over the longest stroke, pressures above the relief pressure, joint
/// angles over the joint limits (`excavator new`'s rules, with the angles' for limits past ±3 rad).
/// The PC05's CAN layout with ranges for machine `s` (forces up to A1 at the relief
/// pressure, positions over the longest stroke, pressures above the relief pressure, joint
/// angles over the limits), its section comment `label`.
pub fn can_section(o: &mut String, s: &MachineSpec, label: &str) {
    let relief = s.hydraulics.relief_pressure;
    let force = nice_up(1.1 * s.cylinders.iter().map(|c| c.head_area() * relief).fold(0.0, f64::max));
    let force_scale = nice_up(force / 32_000.0);
    let stroke = nice_up(1.2 * s.cylinders.iter().map(|c| c.stroke).fold(0.0, f64::max));
    let stroke_scale = nice_up(stroke / 65_000.0);
    let pressure = nice_up(1.2 * relief / 1e5);
    let pressure_scale = nice_up(pressure / 65_000.0);
    let widest = s.linkage.joints.iter().map(|j| j.lower.abs().max(j.upper.abs())).fold(0.0, f64::max);
    let angle = (((widest + 0.05) * 10.0).ceil() / 10.0).max(3.0);
    let angle_scale = if angle <= 3.2 { 0.0001 } else { 0.0002 };
    let kn = |f: f64| format!("{} kN", n4(f / 1e3));
    let _ = write!(
        o,
        "
can:\u{1}{label}
  bitrate: 250 kbit/s
  # Ranges: ±{} covers A1 at the relief pressure on the largest cylinder; positions 0-{} m the
  # longest stroke; joint angles ±{angle} rad the joint limits.
  messages:
",
        kn(force),
        n4(stroke)
    );
    let signal = |name: &str, carries: &str, start: u32, signed: bool, scale: &str, range: &str| {
        format!(
            "        - {{ name: {name}, carries: {carries}, start_bit: {start}, length: 16, byte_order: little_endian, signed: {signed}, scale: {scale}, range: {range} }}\n"
        )
    };
    let force_range = format!("[-{}, {}]", kn(force), kn(force));
    let force_scale = format!("{} N", n4(force_scale));
    let pressure_range = format!("[0 bar, {} bar]", n4(pressure));
    let pressure_scale = format!("{} bar", n4(pressure_scale));
    let message = |o: &mut String, name: &str, id: u32, length: u32, cycle: &str, direction: &str| {
        let _ = write!(
            o,
            "    - name: {name}\n      id: 0x{id:03x}\n      length: {length}\n      cycle_time: {cycle}\n      direction: {direction}\n      signals:\n"
        );
    };
    for (k, axis) in ["boom", "arm", "bucket"].iter().enumerate() {
        message(o, &format!("{axis}_status"), 0x181 + k as u32, 8, "10 ms", "sensor");
        o.push_str(&signal(
            &format!("{axis}_angle"),
            &format!("joint_angle.{axis}"),
            0,
            true,
            &format!("{angle_scale} rad"),
            &format!("[-{angle} rad, {angle} rad]"),
        ));
        o.push_str(&signal(
            &format!("{axis}_ram_force"),
            &format!("ram_force.{axis}"),
            16,
            true,
            &force_scale,
            &force_range,
        ));
        o.push_str(&signal(
            &format!("{axis}_piston_velocity"),
            &format!("piston_velocity.{axis}"),
            32,
            true,
            "0.0001 m/s",
            "[-3 m/s, 3 m/s]",
        ));
        o.push_str(&signal(
            &format!("{axis}_head_pressure"),
            &format!("head_pressure.{axis}"),
            48,
            false,
            &pressure_scale,
            &pressure_range,
        ));
    }
    message(o, "rod_pressures", 0x184, 8, "10 ms", "sensor");
    for (k, axis) in ["boom", "arm", "bucket"].iter().enumerate() {
        o.push_str(&signal(
            &format!("{axis}_rod_pressure"),
            &format!("rod_pressure.{axis}"),
            16 * k as u32,
            false,
            &pressure_scale,
            &pressure_range,
        ));
    }
    o.push_str(&signal("supply", "supply_pressure", 48, false, &pressure_scale, &pressure_range));
    message(o, "axis_command", 0x200, 1, "10 ms", "command");
    o.push_str(
        "        - { name: enable, carries: axis_enable, start_bit: 0, length: 1, byte_order: little_endian, signed: false, scale: 1, range: [0, 1] }\n",
    );
    for (k, axis) in ["boom", "arm", "bucket"].iter().enumerate() {
        message(o, &format!("{axis}_setpoint"), 0x201 + k as u32, 8, "10 ms", "command");
        o.push_str(&signal(
            &format!("{axis}_position_setpoint"),
            &format!("position_setpoint.{axis}"),
            0,
            false,
            &format!("{} m", n4(stroke_scale)),
            &format!("[0 m, {} m]", n4(stroke)),
        ));
        o.push_str(&signal(
            &format!("{axis}_velocity_setpoint"),
            &format!("velocity_setpoint.{axis}"),
            16,
            true,
            "0.0001 m/s",
            "[-3 m/s, 3 m/s]",
        ));
        o.push_str(&signal(
            &format!("{axis}_acceleration_setpoint"),
            &format!("acceleration_setpoint.{axis}"),
            32,
            true,
            "0.001 m/s^2",
            "[-30 m/s^2, 30 m/s^2]",
        ));
        o.push_str(&signal(
            &format!("{axis}_force_setpoint"),
            &format!("force_setpoint.{axis}"),
            48,
            true,
            &force_scale,
            &force_range,
        ));
    }
    message(o, "emergency_stop", 0x080, 1, "100 ms", "sensor");
    o.push_str(
        "        - { name: stop, carries: emergency_stop, start_bit: 0, length: 1, byte_order: little_endian, signed: false, scale: 1, range: [0, 1] }\n",
    );
}
