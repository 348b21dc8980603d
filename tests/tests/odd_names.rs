//! Class 3 of issue 18, names that become code: a spec whose machine, messages and signals
//! carry every kind of odd name `excavator check` accepts (keywords, the generated code's
//! locals and functions, prelude and primitive names) expands to code that compiles, with
//! its generated self-tests, and whose types and fields are the spec's names.

mod odd {
    excavator::machine!("corpus/names/odd_names.yaml");
}

use excavator_tests::{ODD_NAMES_SPEC, check_snapshot, odd_names_spec, workspace_root};

#[test]
fn the_odd_names_spec_is_the_pc05_renamed() {
    let root = workspace_root();
    let pc05 = std::fs::read_to_string(root.join("machine-specs/pc05.yaml")).unwrap_or_else(|e| panic!("{e}"));
    let text = odd_names_spec(&pc05).unwrap_or_else(|e| panic!("{e}"));
    check_snapshot(&root.join(ODD_NAMES_SPEC), &text).unwrap_or_else(|e| panic!("{e}"));
}

#[test]
fn odd_names_are_the_types_and_fields_of_the_expansion() {
    use odd::can;
    assert_eq!(odd::OddNames2::NAME, "odd__names_2_");
    // A keyword is the same field, raw; every other name is itself.
    let m = can::Type { r#struct: 0.5, data: -2.0, values: 0.25, Ok: 4e5 };
    let back = can::Type::decode(&m.encode().unwrap_or_else(|e| panic!("{e}"))).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(back, m);
    assert_eq!(can::Type::SIGNALS, ["struct", "data", "values", "Ok"]);
    assert_eq!(can::Match::SIGNALS, ["None", "Some", "Err", "put_bytes"]);
    assert_eq!(can::F64::SIGNALS, ["signal_values", "message", "signals", "raw"]);
    let f = can::Frame { value: 1e5, checks: 2e5, u64: 3e5, Layout: 4e5 };
    let bytes = f.encode().unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(can::decode(can::Frame::ID, false, &bytes), Ok(can::Message::Frame(f)));
    let s = can::PutBytes { CanError: 0.1, Message: 0.0, self_: 1.0, r#fn: 10.0 };
    assert_eq!(can::PutBytes::decode(&s.encode().unwrap_or_else(|e| panic!("{e}"))), Ok(s));
    assert_eq!(can::U8 { Self_: 1.0 }.encode(), Ok([1]));
    assert_eq!(can::Can::SIGNALS, ["async", "gen", "NAME", "ID"]);
    assert_eq!(can::Decode::SIGNALS, ["decode_layout_0", "encode", "index", "extended"]);
    assert_eq!(can::GeneratedTests::SIGNALS, ["Default"]);
}
