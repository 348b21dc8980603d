//! `expanded.rs` is the macro's expansion of this crate's spec: reviewers read the generated
//! code there, so it must not go stale. `UPDATE_SNAPSHOTS=1` rewrites it.

/// The literal `src/lib.rs` gives the macro.
const SPEC: &str = "../../machine-specs/large.yaml";

#[test]
fn the_checked_in_expansion_is_current() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    excavator_tests::generated::check_expansion(dir, SPEC).unwrap_or_else(|e| panic!("{e}"));
}
