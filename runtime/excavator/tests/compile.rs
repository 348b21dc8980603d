//! The macro as a user meets it: the PC05 spec compiles (`ui/pass`), and every bad spec is
//! a compile error that names each problem's file, line, column and YAML path on the
//! macro's string literal (`ui/fail`, with the compiler's output in the `.stderr` files;
//! `TRYBUILD=overwrite` rewrites them).

#![allow(unsafe_code)]

#[test]
fn specs_compile_or_fail_with_all_their_errors() {
    // trybuild builds the cases in a project of its own, so CARGO_MANIFEST_DIR would point
    // there; the spec paths in the cases are relative to this crate.
    // SAFETY: set before trybuild starts any process, and this test binary has no other
    // test that could read the environment concurrently.
    unsafe { std::env::set_var("EXCAVATOR_MANIFEST_DIR", env!("CARGO_MANIFEST_DIR")) };
    let t = trybuild::TestCases::new();
    t.pass("tests/ui/pass/*.rs");
    t.compile_fail("tests/ui/fail/*.rs");
}
