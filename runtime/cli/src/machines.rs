//! `excavator machines`: the machines whose generated code this tool is built with.

use std::io::Write;

use crate::Failure;

/// (name, description, spec) of each built-in machine.
pub const BUILT_IN: &[(&str, &str, &str)] = &[(pc05::Pc05::NAME, pc05::Pc05::DESCRIPTION, "machine-specs/pc05.yaml")];

/// The names, for messages.
pub fn names() -> String {
    let names: Vec<&str> = BUILT_IN.iter().map(|(n, _, _)| *n).collect();
    format!("the built-in machines are {}", names.join(", "))
}

pub fn list() -> Result<(), Failure> {
    let mut out = std::io::stdout().lock();
    for (name, description, spec) in BUILT_IN {
        writeln!(out, "{name}\t{spec}\t{description}").map_err(Failure::Output)?;
    }
    Ok(())
}
