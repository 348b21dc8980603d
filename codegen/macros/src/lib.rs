//! `excavator::machine!("path/to/spec.yaml")`: the spec, checked, as code for that machine.
//! A shim over `excavator_emit::machine`; the path is relative to the invoking crate's
//! manifest directory (`EXCAVATOR_MANIFEST_DIR` overrides it, for trybuild, which builds
//! test cases in a directory of its own).

use proc_macro::TokenStream;

#[proc_macro]
pub fn machine(input: TokenStream) -> TokenStream {
    let lit = syn::parse_macro_input!(input as syn::LitStr);
    let dir = std::env::var_os("EXCAVATOR_MANIFEST_DIR").or_else(|| std::env::var_os("CARGO_MANIFEST_DIR"));
    match dir {
        Some(dir) => excavator_emit::machine(&lit, std::path::Path::new(&dir)).into(),
        None => syn::Error::new(lit.span(), "CARGO_MANIFEST_DIR is not set").to_compile_error().into(),
    }
}
