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
mod controller;
mod cylinders;
pub mod expr;
mod ik;
mod machine;
pub mod names;
mod regressor;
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

/// The generated type's name for a machine name (`pc05` → `Pc05`), or why there is none
/// (the validator's rule, `excavator_spec::names`: a spec that passed it has one).
pub fn type_name(loaded: &LoadedSpec) -> Result<Ident, Diagnostics> {
    names::machine_type(&loaded.spec.name).map_err(|why| loaded.diagnostic("machine.name", why).into())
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
    let controller = controller::module(&cx, loaded, &name)?;
    let tests = selftest::module(&cx, &name, spec_path);
    Ok(quote! {
        #machine
        #can
        #controller
        pub use machine::#name;
        impl ::excavator::can::CanMachine for machine::#name {
            type Messages = can::Layout;
        }
        pub use controller::{Controller, GAINS, HybridController, PositionController};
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

#[cfg(test)]
mod tests {
    use super::*;

    fn pc05() -> LoadedSpec {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../machine-specs/pc05.yaml");
        excavator_spec::load(&path, "machine-specs/pc05.yaml").unwrap_or_else(|d| panic!("{d}"))
    }

    fn messages(d: Diagnostics) -> Vec<String> {
        d.iter().map(ToString::to_string).collect()
    }

    #[test]
    fn a_machine_name_that_would_shadow_an_import_is_an_error() {
        let mut loaded = pc05();
        loaded.spec.name = "parameters".to_owned();
        let m = messages(emit(&loaded, "pc05.yaml").err().unwrap_or_default());
        assert_eq!(m.len(), 1, "{m:?}");
        assert!(m[0].starts_with("machine-specs/pc05.yaml:"), "{m:?}");
        assert!(m[0].contains(": machine.name: \"parameters\" would name the generated type Parameters"), "{m:?}");
    }

    #[test]
    fn a_machine_name_that_would_clash_with_a_controller_is_an_error() {
        for name in ["controller", "position_controller", "hybrid_controller"] {
            let mut loaded = pc05();
            loaded.spec.name = name.to_owned();
            let m = messages(emit(&loaded, "pc05.yaml").err().unwrap_or_default());
            assert_eq!(m.len(), 1, "{m:?}");
            assert!(m[0].contains("which the generated code already uses"), "{m:?}");
        }
    }

    /// The type names a machine or message may not take (`excavator_spec::names`) are all the
    /// type-namespace names the generated code declares or uses unqualified: a name outside
    /// them would let `check` pass a spec whose expansion does not compile.
    #[test]
    fn every_type_name_the_generated_code_uses_unqualified_is_reserved() {
        use excavator_spec::names::{CAN_MODULE_NAMES, MACHINE_CODE_NAMES, PRELUDE};
        fn walk(tokens: TokenStream, previous: &mut Option<proc_macro2::TokenTree>, out: &mut Vec<String>) {
            for t in tokens {
                if let proc_macro2::TokenTree::Group(g) = &t {
                    walk(g.stream(), &mut None, out);
                }
                let qualified = matches!(previous, Some(proc_macro2::TokenTree::Punct(p)) if p.as_char() == ':');
                if let proc_macro2::TokenTree::Ident(i) = &t {
                    let text = i.to_string();
                    let camel = text.starts_with(|c: char| c.is_ascii_uppercase()) && text.contains(char::is_lowercase);
                    if camel && !qualified {
                        out.push(text);
                    }
                }
                *previous = Some(t);
            }
        }
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../machine-specs");
        let mut specs = 0;
        for entry in std::fs::read_dir(&root).unwrap_or_else(|e| panic!("{e}")).flatten() {
            let path = entry.path();
            if path.extension().is_none_or(|x| x != "yaml") {
                continue;
            }
            specs += 1;
            let loaded = excavator_spec::load(&path, "spec.yaml").unwrap_or_else(|d| panic!("{d}"));
            let code = emit(&loaded, "spec.yaml").unwrap_or_else(|d| panic!("{d}"));
            let mut used = Vec::new();
            walk(code, &mut None, &mut used);
            let own: Vec<String> = std::iter::once(&loaded.spec.name)
                .chain(loaded.spec.can.messages.iter().map(|m| &m.name))
                .map(|n| names::upper_camel_case(n))
                .collect();
            // `Self`, and `CanMachine`'s associated type (not a name of any module).
            let allowed = ["Self", "Messages"];
            for name in used {
                assert!(
                    own.contains(&name)
                        || allowed.contains(&name.as_str())
                        || [PRELUDE, MACHINE_CODE_NAMES, CAN_MODULE_NAMES].iter().any(|l| l.contains(&name.as_str())),
                    "{}: the generated code uses {name} unqualified, but a machine or message may still be called so",
                    path.display()
                );
            }
        }
        assert!(specs >= 3, "only {specs} specs in {}", root.display());
    }

    #[test]
    fn singular_target_inertia_is_an_error_not_a_panic() {
        let mut loaded = pc05();
        loaded.spec.controller.impedance.mass = [[0.0; 3]; 3];
        let m = messages(emit(&loaded, "pc05.yaml").err().unwrap_or_default());
        assert_eq!(m.len(), 1, "{m:?}");
        assert!(m[0].contains("controller.impedance.mass: M_t"), "{m:?}");
    }

    #[test]
    fn message_names_that_give_one_type_are_an_error_with_the_others() {
        let mut loaded = pc05();
        loaded.spec.name = "self".to_owned();
        loaded.spec.can.messages[3].name = "boom__status".to_owned();
        loaded.spec.can.messages[4].name = "_".to_owned();
        let m = messages(emit(&loaded, "pc05.yaml").err().unwrap_or_default());
        assert_eq!(m.len(), 3, "{m:?}");
        assert!(m[0].contains("machine.name: \"self\" is a Rust keyword"), "{m:?}");
        assert!(
            m[1].contains(
                "can.messages[3].name: \"boom__status\" and \"boom_status\" would both be the Rust type BoomStatus"
            ),
            "{m:?}"
        );
        assert!(m[2].contains("can.messages[4].name: the message name \"_\" gives no Rust type name"), "{m:?}");
    }

    /// The defect that made `expr` a tree: with `axis: -1` on the bucket the inverse
    /// kinematics must negate ψ − a₃ as a whole. (The zoo compiles and runs such machines.)
    #[test]
    fn a_negative_axis_negates_the_whole_relative_angle() {
        let mut loaded = pc05();
        let bucket = &mut loaded.spec.linkage.joints[2];
        bucket.axis_sign = -1.0;
        (bucket.lower, bucket.upper) = (-bucket.upper, -bucket.lower);
        let code = emit(&loaded, "pc05.yaml").unwrap_or_else(|d| panic!("{d}"));
        let text = pretty(&code, "pc05.yaml").unwrap_or_else(|e| panic!("{e}"));
        assert!(
            text.contains("let q4 = wrap_into(-(psi - a3), "),
            "{}",
            &text[text.find("let q4").unwrap_or(0)..][..80]
        );
    }

    #[test]
    fn the_macro_reports_every_problem_on_the_literal() {
        let lit: syn::LitStr = syn::parse_quote!("tests/corpus/invalid/many_errors.yaml");
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
        let out = machine(&lit, &root).to_string();
        assert_eq!(out.matches("compile_error").count(), 4, "{out}");
        assert!(
            out.contains("tests/corpus/invalid/many_errors.yaml:51:11: linkage.bucket.mass: must be positive"),
            "{out}"
        );
    }

    #[test]
    fn the_macro_tracks_every_file_it_read() {
        let lit: syn::LitStr = syn::parse_quote!("machine-specs/pc05.yaml");
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
        let out = machine(&lit, &root).to_string();
        assert_eq!(out.matches("include_bytes").count(), 1, "{}", &out[..200]);
        assert!(out.contains("pub struct Pc05"));
        // A URDF linkage: the YAML and the URDF.
        let lit: syn::LitStr = syn::parse_quote!("tests/corpus/urdf/pc05_urdf.yaml");
        let out = machine(&lit, &root).to_string();
        assert_eq!(out.matches("include_bytes").count(), 2, "{}", &out[..200.min(out.len())]);
        assert!(out.contains("pc05.urdf"));
    }
}
