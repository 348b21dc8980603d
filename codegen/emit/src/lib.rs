//! The code emitter of the excavator controller compiler: a validated machine spec in,
//! the machine's Rust code out, as a `proc_macro2::TokenStream`.
//!
//! The output is what `excavator::machine!` expands to: a zero-sized type implementing
//! `excavator::Machine` with straight-line closed forms (three sine–cosine pairs, every
//! other angle by angle addition, the machine's numbers folded into the coefficients of D,
//! C and G, see [`trig`]), per-cylinder maps and hydraulics, the CAN codec of the layout,
//! and a `#[cfg(test)]` module that checks all of it against the reference model.
//!
//! This crate is a plain library (proc-macro2, quote, syn), so emission is tested without a
//! compiler round trip; `excavator-macros` is the thin proc-macro shim over [`machine`].

#![cfg_attr(not(test), warn(clippy::unwrap_used, clippy::expect_used, clippy::panic))]

mod can;
mod chain;
mod constants;
mod cylinders;
pub mod expr;
mod ik;
mod machine;
pub mod names;
mod selftest;
pub mod trig;

use std::path::Path;

use excavator_model::ReferenceModel;
use excavator_spec::{Diagnostics, LoadedSpec, MachineSpec};
use proc_macro2::{Ident, TokenStream};
use quote::quote;

/// What the parts of the emitter share.
pub struct Context<'a> {
    pub spec: &'a MachineSpec,
    /// The reference model's form of the geometry (chain origins, cylinder maps with their
    /// branches and assembly sides): the conventions the emitted code must share with it.
    pub model: ReferenceModel,
}

/// The generated type's name for a machine name (`pc05` → `Pc05`), or why there is none.
pub fn type_name(loaded: &LoadedSpec) -> Result<Ident, Diagnostics> {
    let name = &loaded.spec.name;
    let Some(ident) = names::type_ident(name) else {
        return Err(loaded.diagnostic("machine.name", format!("{name:?} gives no Rust type name")).into());
    };
    let text = ident.to_string();
    if machine::IMPORTED.contains(&text.as_str()) {
        return Err(loaded
            .diagnostic(
                "machine.name",
                format!("{name:?} would name the generated type {text}, which the generated code already uses for excavator::{text}"),
            )
            .into());
    }
    Ok(ident)
}

/// The code for a spec that passed `excavator_model::checks::load_and_check`.
/// `spec_path` is the spec's path relative to the manifest directory of the crate that
/// compiles the code (what the macro was given): the generated tests load the spec from
/// there to build the reference model.
pub fn emit(loaded: &LoadedSpec, spec_path: &str) -> Result<TokenStream, Diagnostics> {
    let name = type_name(loaded);
    let can = can::module(loaded);
    let (name, can) = match (name, can) {
        (Ok(n), Ok(c)) => (n, c),
        (n, c) => {
            let mut d = Diagnostics::new();
            for e in [n.err(), c.err()].into_iter().flatten() {
                d.extend(e);
            }
            return Err(d);
        }
    };
    let cx = Context { spec: &loaded.spec, model: ReferenceModel::new(&loaded.spec) };
    let machine = machine::module(&cx, &name);
    let tests = selftest::module(&cx, &name, spec_path);
    Ok(quote! {
        #machine
        #can
        pub use machine::#name;
        #tests
    })
}

/// The expansion of `excavator::machine!(lit)` with the spec path resolved against
/// `manifest_dir`: the code, with every file the spec read pulled in by `include_bytes!`
/// (so cargo rebuilds when one changes), or every problem as a `compile_error!` on the
/// literal, each `file:line:col: yaml.path: message`.
pub fn machine(lit: &syn::LitStr, manifest_dir: &Path) -> TokenStream {
    let written = lit.value();
    let path = manifest_dir.join(&written);
    let result = excavator_model::checks::load_and_check(&path, &written)
        .and_then(|(loaded, _margins)| Ok((emit(&loaded, &written)?, loaded)));
    let (code, loaded) = match result {
        Ok(ok) => ok,
        Err(diagnostics) => return compile_errors(lit, &diagnostics),
    };
    let mut includes = Vec::new();
    for file in &loaded.files {
        match file.to_str() {
            Some(p) => includes.push(quote!(
                const _: &[u8] = ::core::include_bytes!(#p);
            )),
            None => {
                let message = format!("{}: the path is not UTF-8, so include_bytes! cannot track it", file.display());
                return syn::Error::new(lit.span(), message).to_compile_error();
            }
        }
    }
    quote!(#code #(#includes)*)
}

/// Every diagnostic as a `compile_error!` on the literal's span.
fn compile_errors(lit: &syn::LitStr, diagnostics: &Diagnostics) -> TokenStream {
    let mut all: Option<syn::Error> = None;
    for d in diagnostics.iter() {
        let e = syn::Error::new(lit.span(), d.to_string());
        match &mut all {
            Some(a) => a.combine(e),
            None => all = Some(e),
        }
    }
    all.unwrap_or_else(|| syn::Error::new(lit.span(), "the spec is invalid")).to_compile_error()
}

/// The code formatted as a Rust file (prettyplease), with a header saying where it came from.
pub fn pretty(tokens: &TokenStream, spec_path: &str) -> Result<String, syn::Error> {
    let file: syn::File = syn::parse2(tokens.clone())?;
    Ok(format!(
        "// The expansion of `excavator::machine!({spec_path:?})`, as `excavator expand {spec_path}`\n// prints it (without the include_bytes! lines that make cargo track the spec). Generated: do not edit.\n\n{}",
        prettyplease::unparse(&file)
    ))
}
