//! Rust names for the spec's names: the machine type, message types, signal fields.

use proc_macro2::{Ident, Span};

/// `pc05` → `Pc05`, `boom_status` → `BoomStatus`; `None` when nothing usable is left.
pub fn upper_camel_case(name: &str) -> String {
    name.split('_')
        .filter(|part| !part.is_empty())
        .map(|part| {
            let mut chars = part.chars();
            chars.next().map(|c| c.to_ascii_uppercase().to_string() + chars.as_str()).unwrap_or_default()
        })
        .collect()
}

/// A type name, when `name` gives a valid one.
pub fn type_ident(name: &str) -> Option<Ident> {
    let camel = upper_camel_case(name);
    syn::parse_str::<Ident>(&camel).ok().filter(|_| camel != "Self")
}

/// A field name for a signal (already letters, digits and `_`): keywords become raw
/// identifiers, and the few words that cannot be raw get a trailing `_`.
pub fn field_ident(name: &str) -> Ident {
    if syn::parse_str::<Ident>(name).is_ok() {
        Ident::new(name, Span::call_site())
    } else if ["self", "Self", "super", "crate", "_"].contains(&name) || name.starts_with(|c: char| c.is_ascii_digit())
    {
        Ident::new(&format!("{name}_"), Span::call_site())
    } else {
        Ident::new_raw(name, Span::call_site())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names() {
        assert_eq!(upper_camel_case("pc05"), "Pc05");
        assert_eq!(upper_camel_case("my__digger_2"), "MyDigger2");
        assert!(type_ident("_").is_none());
        assert!(type_ident("self").is_none());
        assert_eq!(field_ident("type").to_string(), "r#type");
        assert_eq!(field_ident("self").to_string(), "self_");
        assert_eq!(field_ident("_").to_string(), "__");
        assert_eq!(field_ident("boom_angle").to_string(), "boom_angle");
    }
}
