//! The generated crate's files besides its expansion: the pattern of `generated/mini`.

/// The generated crate's files (besides `expanded.rs`): the pattern of `generated/mini`.
pub fn crate_files(name: &str, type_name: &str) -> Vec<(&'static str, String)> {
    let fill = |t: &str| t.replace("{name}", name).replace("{Type}", type_name);
    vec![
        ("Cargo.toml", fill(CARGO_TOML)),
        ("src/lib.rs", fill(LIB_RS)),
        ("tests/expansion.rs", fill(EXPANSION_RS)),
        ("tests/allocations.rs", fill(ALLOCATIONS_RS)),
    ]
}

pub(crate) const CARGO_TOML: &str = r#"[package]
name = "{name}"
description = "The machine of machine-specs/{name}.yaml, compiled by excavator::machine!."
version.workspace = true
edition.workspace = true
rust-version.workspace = true
license.workspace = true
repository.workspace = true
authors.workspace = true
publish = false

[dependencies]
excavator.workspace = true
nalgebra.workspace = true

[dev-dependencies]
# The generated self-tests (excavator_tests::self_tests), the expansion snapshot and the
# allocation tests.
excavator-tests = { path = "../../tests" }

[lints]
workspace = true
"#;

pub(crate) const LIB_RS: &str = r#"//! The machine of `machine-specs/{name}.yaml` ({Type}): its kinematics, dynamics, cylinder
//! maps, hydraulics and CAN codec, generated at build time. `expanded.rs` beside this
//! crate's manifest is the expansion, for reading; `{Type}::DESCRIPTION` says what it is.

#![no_std]

excavator::machine!("../../machine-specs/{name}.yaml");
"#;

pub(crate) const EXPANSION_RS: &str = r#"//! `expanded.rs` is the macro's expansion of this crate's spec: reviewers read the generated
//! code there, so it must not go stale. `UPDATE_SNAPSHOTS=1` rewrites it.

/// The literal `src/lib.rs` gives the macro.
const SPEC: &str = "../../machine-specs/{name}.yaml";

#[test]
fn the_checked_in_expansion_is_current() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    excavator_tests::generated::check_expansion(dir, SPEC).unwrap_or_else(|e| panic!("{e}"));
}
"#;

pub(crate) const ALLOCATIONS_RS: &str = r#"//! Nothing this crate exports allocates — the generated functions (on good input and on the
//! error paths), the CAN codec and the controllers — under a counting global allocator; the
//! tests are `excavator_tests::generated_allocation_tests!`, the same for every machine.

excavator_tests::generated_allocation_tests! { {name}, {Type} }
"#;
