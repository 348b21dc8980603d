//! Rust names for the spec's names: the machine type, message types, signal fields, spelt
//! by the rules of `excavator_spec::names` (which the validator enforces), so that a spec
//! `check` accepts never expands to code that does not compile.

use proc_macro2::{Ident, Span};

pub use excavator_spec::names::upper_camel_case;

/// The message type of a message name, or why there is none.
pub fn message_type(name: &str) -> Result<Ident, String> {
    excavator_spec::names::message_type(name).map(|t| Ident::new(&t, Span::call_site()))
}

/// The machine type of a machine name, or why there is none.
pub fn machine_type(name: &str) -> Result<Ident, String> {
    if let Some(why) = excavator_spec::names::machine_name_problem(name) {
        return Err(why);
    }
    excavator_spec::names::type_name(name)
        .map(|t| Ident::new(&t, Span::call_site()))
        .ok_or_else(|| format!("{name:?} gives no Rust type name"))
}

/// The field of a signal (a keyword as a raw identifier: `type` is `r#type`), or why there
/// is none.
pub fn signal_field(name: &str) -> Result<Ident, String> {
    let field = excavator_spec::names::signal_field(name)?;
    Ok(match field.strip_prefix("r#") {
        Some(raw) => Ident::new_raw(raw, Span::call_site()),
        None => Ident::new(&field, Span::call_site()),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names() {
        assert_eq!(machine_type("pc05").map(|i| i.to_string()), Ok("Pc05".into()));
        assert_eq!(message_type("boom_status").map(|i| i.to_string()), Ok("BoomStatus".into()));
        assert!(message_type("_").is_err());
        assert!(machine_type("self").is_err());
        assert_eq!(signal_field("type").map(|i| i.to_string()), Ok("r#type".into()));
        assert_eq!(signal_field("boom_angle").map(|i| i.to_string()), Ok("boom_angle".into()));
        assert!(signal_field("self").is_err());
    }
}
