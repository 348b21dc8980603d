//! Names that become code. The machine's name is a crate, a module path and (in
//! UpperCamelCase) the generated type; each CAN message's name is a Rust type (in
//! UpperCamelCase) and a DBC symbol; each signal's name is a struct field, a DBC symbol and a
//! column of `excavator replay`'s CSV. These are the only rules for them: the validator
//! (`excavator check`, `excavator::machine!`) refuses a name that breaks one, with the reason,
//! and the emitter, `excavator new` and the DBC writer spell every name with the functions
//! here, so that what `check` accepts compiles and what it refuses never gets that far.
//!
//! A name is never renamed behind the user's back: a signal called `type` is the field
//! `r#type` (the same field, written raw), the DBC symbol `type` and the column `type [..]`.

/// The longest machine, message or signal name: crates.io's limit for a crate's name (cargo
/// warns above it), which the machine's name is; for messages and signals long enough for
/// any name a person types, short enough that messages quoting it stay readable (Vector's
/// DBC tools keep names of more than 32 characters in an extra attribute; cantools reads
/// them either way).
pub const MAX_NAME_LENGTH: usize = 64;

/// Rust's keywords (2024 edition: strict, reserved and `gen`), and `Self`.
pub const RUST_KEYWORDS: &[&str] = &[
    "as", "async", "await", "break", "const", "continue", "crate", "dyn", "else", "enum", "extern", "false", "fn",
    "for", "gen", "if", "impl", "in", "let", "loop", "match", "mod", "move", "mut", "pub", "ref", "return", "self",
    "Self", "static", "struct", "super", "trait", "true", "type", "unsafe", "use", "where", "while", "abstract",
    "become", "box", "do", "final", "macro", "override", "priv", "try", "typeof", "unsized", "virtual", "yield",
];

/// The crates every build links: a machine crate must not be called like one.
pub const STANDARD_CRATES: &[&str] = &["std", "core", "alloc", "proc_macro", "test"];

/// Keywords that cannot be raw identifiers (`r#self` is an error), so no field can be
/// called so; `_` is no name at all.
const NOT_RAW: &[&str] = &["self", "Self", "super", "crate", "_"];

/// The type-namespace names of Rust's prelude (core's and std's, 2024 edition) and its
/// derive macros. The generated modules use some unqualified (`Result`, `Ok`, `Option`),
/// and a type of the same name would shadow them — in the generated code and in the module
/// that invokes `machine!`.
pub const PRELUDE: &[&str] = &[
    "AsMut",
    "AsRef",
    "AsyncFn",
    "AsyncFnMut",
    "AsyncFnOnce",
    "Box",
    "Clone",
    "Copy",
    "Debug",
    "Default",
    "DoubleEndedIterator",
    "Drop",
    "Eq",
    "Err",
    "ExactSizeIterator",
    "Extend",
    "Fn",
    "FnMut",
    "FnOnce",
    "From",
    "FromIterator",
    "Future",
    "Hash",
    "Into",
    "IntoFuture",
    "IntoIterator",
    "Iterator",
    "None",
    "Ok",
    "Option",
    "Ord",
    "PartialEq",
    "PartialOrd",
    "Result",
    "Send",
    "Sized",
    "Some",
    "String",
    "Sync",
    "ToOwned",
    "ToString",
    "TryFrom",
    "TryInto",
    "Unpin",
    "Vec",
];

/// The names the generated code puts or imports beside the machine's type: the `machine`
/// module's imports from `excavator`, the `controller` module's types, and the generated
/// tests' imports. (`excavator-emit`'s tests check that its output uses no other.)
pub const MACHINE_CODE_NAMES: &[&str] = &[
    "Absolute",
    "Controller",
    "CylinderParameters",
    "ForceModel",
    "HybridController",
    "HydraulicParameters",
    "HydraulicsFunctions",
    "KinematicsError",
    "Links",
    "Machine",
    "Matrix3",
    "Parameters",
    "PositionController",
    "Rates",
    "Relative",
    "SelfTests",
    "Terms",
    "Vector3",
];

/// The names the generated `can` module puts beside the message types.
pub const CAN_MODULE_NAMES: &[&str] = &["CanError", "Layout", "Message"];

/// The DBC format's keywords, as cantools' tokenizer lists them
/// (`cantools/database/can/formats/dbc.py`, `Parser.tokenize`): a message or signal of one
/// of these names makes a DBC that cantools (and Vector's tools) cannot parse.
pub const DBC_KEYWORDS: &[&str] = &[
    "BA_",
    "BA_DEF_",
    "BA_DEF_DEF_",
    "BA_DEF_DEF_REL_",
    "BA_DEF_REL_",
    "BA_DEF_SGTYPE_",
    "BA_REL_",
    "BA_SGTYPE_",
    "BO_",
    "BO_TX_BU_",
    "BS_",
    "BU_",
    "BU_BO_REL_",
    "BU_EV_REL_",
    "BU_SG_REL_",
    "CAT_",
    "CAT_DEF_",
    "CM_",
    "ENVVAR_DATA_",
    "EV_",
    "EV_DATA_",
    "FILTER",
    "NS_",
    "NS_DESC_",
    "SG_",
    "SG_MUL_VAL_",
    "SGTYPE_",
    "SGTYPE_VAL_",
    "SIG_GROUP_",
    "SIG_TYPE_REF_",
    "SIG_VALTYPE_",
    "SIGTYPE_VALTYPE_",
    "VAL_",
    "VAL_TABLE_",
    "VERSION",
];

/// The first column of `excavator replay`'s CSV, `time [s]`: no signal may take its name.
pub const TIME_COLUMN: &str = "time";

/// `pc05` → `Pc05`, `boom_status` → `BoomStatus`: the parts between underscores, each with
/// its first letter in upper case.
pub fn upper_camel_case(name: &str) -> String {
    name.split('_')
        .filter(|part| !part.is_empty())
        .map(|part| {
            let mut chars = part.chars();
            chars.next().map(|c| c.to_ascii_uppercase().to_string() + chars.as_str()).unwrap_or_default()
        })
        .collect()
}

/// ASCII letters, digits and `_`, not starting with a digit: what the DBC format and Rust
/// both take as a symbol.
pub fn is_identifier(name: &str) -> bool {
    let mut chars = name.chars();
    chars.next().is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
}

/// The UpperCamelCase type a name gives, when it gives one: `None` when nothing is left
/// (`_`, `__`), when it starts with a digit (`_2nd`) or is `Self` (`self`).
pub fn type_name(name: &str) -> Option<String> {
    let camel = upper_camel_case(name);
    (is_identifier(&camel) && !RUST_KEYWORDS.contains(&camel.as_str())).then_some(camel)
}

/// Why the type `camel` may not stand beside the generated code's own names, if so.
fn shadows(camel: &str, own: &[&str], whose: &str) -> Option<String> {
    if PRELUDE.contains(&camel) {
        Some(format!("would name the generated type {camel}, which would shadow Rust's prelude {camel}"))
    } else if own.contains(&camel) {
        Some(format!("would name the generated type {camel}, which {whose} already uses"))
    } else {
        None
    }
}

/// Why `name` cannot be a machine's name, if so: a lower-case Rust identifier of at most
/// [`MAX_NAME_LENGTH`] characters that is no keyword and no standard crate (it names the
/// crate), whose type does not shadow a name the generated code uses.
pub fn machine_name_problem(name: &str) -> Option<String> {
    let mut chars = name.chars();
    let syntax = chars.next().is_some_and(|c| c.is_ascii_lowercase())
        && chars.all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '_');
    if !syntax {
        return Some(format!(
            "expected a lower-case Rust identifier such as pc05: a-z first, then a-z, 0-9 and _ (it names the generated crate; got {name:?})"
        ));
    }
    if name.len() > MAX_NAME_LENGTH {
        return Some(format!("at most {MAX_NAME_LENGTH} characters (got {})", name.len()));
    }
    if RUST_KEYWORDS.contains(&name) {
        return Some(format!("{name:?} is a Rust keyword (it names the generated crate)"));
    }
    if STANDARD_CRATES.contains(&name) {
        return Some(format!("{name:?} is the name of a standard crate (it names the generated crate)"));
    }
    let Some(camel) = type_name(name) else {
        return Some(format!("{name:?} gives no Rust type name"));
    };
    shadows(&camel, MACHINE_CODE_NAMES, "the generated code").map(|why| format!("{name:?} {why}"))
}

/// Why `name` cannot be a CAN message's or signal's name, whatever it becomes, if so.
fn symbol_problem(name: &str, what: &str) -> Option<String> {
    if !is_identifier(name) {
        return Some(format!("expected {what}: letters, digits and _, not starting with a digit (got {name:?})"));
    }
    if name.len() > MAX_NAME_LENGTH {
        return Some(format!("{what} has at most {MAX_NAME_LENGTH} characters (got {})", name.len()));
    }
    DBC_KEYWORDS
        .contains(&name)
        .then(|| format!("{name:?} is a DBC keyword: cantools and other DBC readers would take it for one"))
}

/// The Rust type of a CAN message, or why the name gives none.
pub fn message_type(name: &str) -> Result<String, String> {
    if let Some(why) = symbol_problem(name, "a message name") {
        return Err(why);
    }
    let Some(camel) = type_name(name) else {
        return Err(format!("the message name {name:?} gives no Rust type name"));
    };
    match shadows(&camel, CAN_MODULE_NAMES, "the generated CAN module") {
        Some(why) => Err(format!("the message name {name:?} {why}")),
        None => Ok(camel),
    }
}

/// The Rust field of a signal (`type` is `r#type`: the same field, written raw), or why
/// the name gives none.
pub fn signal_field(name: &str) -> Result<String, String> {
    if let Some(why) = symbol_problem(name, "a signal name") {
        return Err(why);
    }
    if NOT_RAW.contains(&name) {
        return Err(format!("{name:?} cannot be a Rust field name, not even as a raw identifier"));
    }
    if name == TIME_COLUMN {
        return Err(format!(
            "{name:?} is the first column of excavator replay's CSV (time [s]); name the signal for what it carries"
        ));
    }
    Ok(if RUST_KEYWORDS.contains(&name) { format!("r#{name}") } else { name.to_owned() })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_become_types_in_upper_camel_case() {
        assert_eq!(upper_camel_case("pc05"), "Pc05");
        assert_eq!(upper_camel_case("my__digger_2"), "MyDigger2");
        assert_eq!(type_name("boom_status").as_deref(), Some("BoomStatus"));
        for none in ["_", "__", "_2nd", "self", "Self", "_self"] {
            assert_eq!(type_name(none), None, "{none}");
        }
    }

    #[test]
    fn machine_names_are_crates_and_types() {
        for good in ["pc05", "digger", "my_digger_2", "d", "machine2", "self_test"] {
            assert_eq!(machine_name_problem(good), None, "{good}");
        }
        for (bad, why) in [
            ("PC-05", "lower-case Rust identifier"),
            ("1digger", "lower-case Rust identifier"),
            ("", "lower-case Rust identifier"),
            ("type", "Rust keyword"),
            ("gen", "Rust keyword"),
            ("std", "standard crate"),
            ("vector3", "Vector3, which the generated code already uses"),
            ("controller", "Controller, which the generated code already uses"),
            ("self_tests", "SelfTests, which the generated code already uses"),
            ("result", "shadow Rust's prelude Result"),
            ("option", "shadow Rust's prelude Option"),
            ("ok", "shadow Rust's prelude Ok"),
        ] {
            let got = machine_name_problem(bad).unwrap_or_default();
            assert!(got.contains(why), "{bad}: {got}");
        }
        assert!(machine_name_problem(&"a".repeat(65)).is_some_and(|w| w.contains("at most 64")));
        assert_eq!(machine_name_problem(&"a".repeat(64)), None);
    }

    #[test]
    fn message_names_are_types_and_dbc_symbols() {
        assert_eq!(message_type("boom_status"), Ok("BoomStatus".into()));
        assert_eq!(message_type("type"), Ok("Type".into()));
        assert_eq!(message_type("Layout_2"), Ok("Layout2".into()));
        for (bad, why) in [
            ("layout", "the generated CAN module already uses"),
            ("can_error", "the generated CAN module already uses"),
            ("result", "prelude Result"),
            ("_", "gives no Rust type name"),
            ("self", "gives no Rust type name"),
            ("BO_", "DBC keyword"),
            ("VERSION", "DBC keyword"),
            ("2nd", "letters, digits and _"),
        ] {
            let got = message_type(bad).err().unwrap_or_default();
            assert!(got.contains(why), "{bad}: {got}");
        }
    }

    #[test]
    fn signal_names_are_fields_dbc_symbols_and_columns() {
        assert_eq!(signal_field("boom_angle"), Ok("boom_angle".into()));
        assert_eq!(signal_field("type"), Ok("r#type".into()));
        assert_eq!(signal_field("gen"), Ok("r#gen".into()));
        for ok in ["data", "values", "Ok", "None", "put_bytes", "Layout", "f64", "checks"] {
            assert_eq!(signal_field(ok), Ok(ok.to_owned()));
        }
        for (bad, why) in [
            ("self", "not even as a raw identifier"),
            ("_", "not even as a raw identifier"),
            ("time", "first column"),
            ("SG_", "DBC keyword"),
            ("a-b", "letters, digits and _"),
        ] {
            let got = signal_field(bad).err().unwrap_or_default();
            assert!(got.contains(why), "{bad}: {got}");
        }
    }
}
