//! The spec's CAN layout as a DBC file, so that standard tools (cantools, SavvyCAN,
//! CANalyzer, python-can) decode the bus.
//!
//! Two nodes: `PC` (the controller, `excavator run`) and `MACHINE` (the axis controllers and
//! sensors, `excavator sim-machine` or the real machine). Sensor messages go from MACHINE to
//! PC, command messages the other way. Units are SI (as decoded by the generated code);
//! each signal's comment says what it carries (`joint_angle.boom`); the cycle times are
//! `GenMsgCycleTime` attributes (ms) and the bitrate the `Baudrate` attribute.

use std::fmt::Write;

use excavator_ir::ir::{ByteOrder, Direction, MachineSpec};

/// The controller's node name.
pub const PC_NODE: &str = "PC";
/// The machine's node name.
pub const MACHINE_NODE: &str = "MACHINE";

/// A DBC identifier: letters, digits and `_`, not starting with a digit.
pub fn identifier(name: &str) -> String {
    let mut s: String = name.chars().map(|c| if c.is_ascii_alphanumeric() || c == '_' { c } else { '_' }).collect();
    if s.is_empty() || s.starts_with(|c: char| c.is_ascii_digit()) {
        s.insert(0, '_');
    }
    s
}

/// A number as DBC tools read it, exactly (the shortest digits that read back as `x`):
/// plainly while that is short (`0.00001`, `25000000`), with an exponent beyond (`1e-30`:
/// cantools and can-dbc read both), never hundreds of digits; `-0` as `0`.
fn number(x: f64) -> String {
    if x == 0.0 {
        return "0".to_owned();
    }
    let plain = format!("{x}");
    if plain.len() <= 24 { plain } else { format!("{x:e}") }
}

fn quoted(s: &str) -> String {
    s.replace('\\', "/").replace('"', "'")
}

/// The DBC identifier of a message: the frame's ID, with bit 31 set for extended IDs.
pub fn dbc_id(id: u32, extended: bool) -> u64 {
    if extended { u64::from(id) | 0x8000_0000 } else { u64::from(id) }
}

/// The layout of `spec` as DBC text.
pub fn dbc(spec: &MachineSpec) -> String {
    let layout = &spec.can;
    let mut out = String::new();
    let _ = writeln!(out, "VERSION \"\"\n");
    let _ = writeln!(out, "NS_ :\n    CM_\n    BA_DEF_\n    BA_\n    BA_DEF_DEF_\n");
    let _ = writeln!(out, "BS_:\n");
    let _ = writeln!(out, "BU_: {PC_NODE} {MACHINE_NODE}\n");
    for m in &layout.messages {
        let (from, to) = match m.direction {
            Direction::Sensor => (MACHINE_NODE, PC_NODE),
            Direction::Command => (PC_NODE, MACHINE_NODE),
        };
        let _ = writeln!(out, "BO_ {} {}: {} {from}", dbc_id(m.id, m.extended), identifier(&m.name), m.length);
        for s in &m.signals {
            let order = match s.byte_order {
                ByteOrder::LittleEndian => 1,
                ByteOrder::BigEndian => 0,
            };
            let _ = writeln!(
                out,
                " SG_ {} : {}|{}@{order}{} ({},{}) [{}|{}] \"{}\" {to}",
                identifier(&s.name),
                s.start_bit,
                s.length,
                if s.signed { '-' } else { '+' },
                number(s.scale),
                number(s.offset),
                number(s.min),
                number(s.max),
                s.kind.unit(),
            );
        }
        out.push('\n');
    }
    let _ = writeln!(out, "CM_ \"{}: {}\";", quoted(&spec.name), quoted(&spec.description));
    for m in &layout.messages {
        let id = dbc_id(m.id, m.extended);
        let direction = match m.direction {
            Direction::Sensor => "from the machine to the controller",
            Direction::Command => "from the controller to the machine",
        };
        let _ = writeln!(out, "CM_ BO_ {id} \"{}, every {} s, {direction}\";", quoted(&m.name), number(m.cycle_time));
        for s in &m.signals {
            let _ = writeln!(out, "CM_ SG_ {id} {} \"{}\";", identifier(&s.name), s.kind.spec_name());
        }
    }
    let _ = writeln!(out, "BA_DEF_ BO_ \"GenMsgCycleTime\" INT 0 65535;");
    let _ = writeln!(out, "BA_DEF_  \"Baudrate\" INT 1000 1000000;");
    let _ = writeln!(out, "BA_DEF_DEF_ \"GenMsgCycleTime\" 0;");
    let _ = writeln!(out, "BA_DEF_DEF_ \"Baudrate\" 250000;");
    let _ = writeln!(out, "BA_ \"Baudrate\" {};", layout.bitrate.round() as u64);
    for m in &layout.messages {
        let _ = writeln!(
            out,
            "BA_ \"GenMsgCycleTime\" BO_ {} {};",
            dbc_id(m.id, m.extended),
            (m.cycle_time * 1000.0).round() as u64
        );
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn identifiers_are_c_identifiers() {
        assert_eq!(identifier("boom_status"), "boom_status");
        assert_eq!(identifier("2nd-axis"), "_2nd_axis");
        assert_eq!(identifier(""), "_");
        assert_eq!(number(-0.0), "0");
        assert_eq!(number(1e-5), "0.00001");
        assert_eq!(number(2.5e7), "25000000");
        assert_eq!(number(1e-30), "1e-30");
        assert_eq!(number(-1.5e300), "-1.5e300");
        assert_eq!(number(0.1 + 0.2), "0.30000000000000004");
        assert_eq!(dbc_id(0x0CF0_0400, true), 2_364_539_904);
    }
}
