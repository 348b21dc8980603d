//! `expanded.rs` is the macro's expansion of this crate's spec: reviewers read the generated
//! code there, so it must not go stale. `UPDATE_SNAPSHOTS=1` rewrites it.

use std::path::Path;

/// The literal `src/lib.rs` gives the macro.
const SPEC: &str = "../../machine-specs/mini.yaml";

#[test]
fn the_checked_in_expansion_is_current() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"));
    let lib = std::fs::read_to_string(dir.join("src/lib.rs")).unwrap_or_else(|e| panic!("{e}"));
    assert!(lib.contains(&format!("excavator::machine!({SPEC:?});")), "src/lib.rs no longer expands {SPEC}");
    let (loaded, _) = excavator_model::checks::load_and_check(&dir.join(SPEC), SPEC).unwrap_or_else(|d| panic!("{d}"));
    let code = excavator_emit::emit(&loaded, SPEC).unwrap_or_else(|d| panic!("{d}"));
    let text = excavator_emit::pretty(&code, SPEC).unwrap_or_else(|e| panic!("{e}"));
    excavator_tests::check_snapshot(&dir.join("expanded.rs"), &text).unwrap_or_else(|e| panic!("{e}"));
}
