//! `excavator dbc`'s output parses with the can-dbc crate and decodes frames exactly as the
//! generated decoder does.

use std::sync::LazyLock;

use can_dbc::{ByteOrder, Dbc, MessageId, NumericValue, ValueType};
use excavator_can::codec::Codec;
use excavator_can::dbc::{dbc, identifier};
use excavator_can::frame::Frame;
use excavator_sil::builtin::{pc05_codec, pc05_spec};
use excavator_spec::ir::MachineSpec;
use proptest::prelude::*;

fn number(v: &NumericValue) -> f64 {
    match *v {
        NumericValue::Uint(u) => u as f64,
        NumericValue::Int(i) => i as f64,
        NumericValue::Double(d) => d,
    }
}

/// A signal's physical value from the DBC alone (raw · factor + offset), as DBC tools
/// decode.
fn decode_with_dbc(s: &can_dbc::Signal, data: &[u8]) -> f64 {
    let bit = |b: u64| u64::from((data[(b / 8) as usize] >> (b % 8)) & 1);
    let mut raw: u64 = 0;
    match s.byte_order {
        ByteOrder::LittleEndian => {
            for k in 0..s.size {
                raw |= bit(s.start_bit + k) << k;
            }
        }
        ByteOrder::BigEndian => {
            // From the most significant bit down the sawtooth.
            let mut b = s.start_bit;
            for k in (0..s.size).rev() {
                raw |= bit(b) << k;
                b = if b.is_multiple_of(8) { b + 15 } else { b - 1 };
            }
        }
    }
    let value = match s.value_type {
        ValueType::Signed if s.size < 64 => (((raw << (64 - s.size)) as i64) >> (64 - s.size)) as f64,
        ValueType::Signed => raw as i64 as f64,
        ValueType::Unsigned => raw as f64,
    };
    if s.offset == 0.0 { s.factor * value } else { s.offset + s.factor * value }
}

#[test]
fn the_dbc_describes_the_layout() {
    let spec = pc05_spec().unwrap().spec;
    let text = dbc(&spec);
    let parsed = Dbc::try_from(text.as_str()).unwrap();
    assert_eq!(parsed.messages.len(), spec.can.messages.len());
    for (m, d) in spec.can.messages.iter().zip(&parsed.messages) {
        assert_eq!(d.id, MessageId::Standard(m.id as u16));
        assert_eq!(d.name, identifier(&m.name));
        assert_eq!(d.size, u64::from(m.length));
        assert_eq!(d.signals.len(), m.signals.len());
        for (s, ds) in m.signals.iter().zip(&d.signals) {
            assert_eq!(ds.name, s.name);
            assert_eq!((ds.start_bit, ds.size), (u64::from(s.start_bit), u64::from(s.length)));
            assert_eq!((ds.factor, ds.offset), (s.scale, s.offset), "{}", s.name);
            assert_eq!((number(&ds.min), number(&ds.max)), (s.min, s.max), "{}", s.name);
            assert_eq!(ds.unit, s.kind.unit());
        }
    }
    assert!(text.contains("BA_ \"GenMsgCycleTime\" BO_ 128 100;"), "{text}");
    assert!(text.contains("BA_ \"Baudrate\" 250000;"));
}

#[test]
fn every_machine_spec_gives_a_dbc_that_parses() {
    let root = excavator_tests::workspace_root().join("machine-specs");
    let mut n = 0;
    for entry in std::fs::read_dir(&root).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "yaml") {
            let display = path.display().to_string();
            let loaded = excavator_spec::load(&path, &display).unwrap_or_else(|e| panic!("{display}: {e}"));
            let out = dbc(&loaded.spec);
            let parsed = Dbc::try_from(out.as_str()).unwrap_or_else(|e| panic!("{display}: {e:?}"));
            assert_eq!(parsed.messages.len(), loaded.spec.can.messages.len());
            n += 1;
        }
    }
    assert!(n >= 3, "only {n} specs");
}

/// Names that become code (issue 18, class 3): the spec with every odd name `check`
/// accepts (keywords, the generated code's own names) gives a DBC that parses, with every
/// message and signal under the spec's own name.
#[test]
fn odd_names_are_dbc_symbols_as_written() {
    let path = excavator_tests::workspace_root().join(excavator_tests::ODD_NAMES_SPEC);
    let loaded = excavator_spec::load(&path, "odd_names.yaml").unwrap_or_else(|e| panic!("{e}"));
    let text = dbc(&loaded.spec);
    let parsed = Dbc::try_from(text.as_str()).unwrap_or_else(|e| panic!("{e:?}"));
    let written: Vec<(&str, Vec<&str>)> = loaded
        .spec
        .can
        .messages
        .iter()
        .map(|m| (m.name.as_str(), m.signals.iter().map(|s| s.name.as_str()).collect()))
        .collect();
    let read: Vec<(&str, Vec<&str>)> = parsed
        .messages
        .iter()
        .map(|m| (m.name.as_str(), m.signals.iter().map(|s| s.name.as_str()).collect()))
        .collect();
    assert_eq!(read, written);
    assert!(written.iter().any(|(m, s)| *m == "type" && s.contains(&"struct")), "{written:?}");
}

static PARSED: LazyLock<(MachineSpec, Dbc)> = LazyLock::new(|| {
    let spec = pc05_spec().unwrap().spec;
    let parsed = Dbc::try_from(dbc(&spec).as_str()).unwrap();
    (spec, parsed)
});

proptest! {
    #![proptest_config(ProptestConfig::with_cases(1000))]

    #[test]
    fn the_dbc_decodes_frames_as_the_generated_decoder(message in 0usize..9, bytes in prop::collection::vec(any::<u8>(), 8)) {
        let (spec, parsed) = &*PARSED;
        let m = &spec.can.messages[message];
        let data = &bytes[..usize::from(m.length)];
        let frame = Frame::new(m.id, m.extended, data).unwrap();
        let d = &parsed.messages[message];
        let from_dbc: Vec<f64> = d.signals.iter().map(|s| decode_with_dbc(s, data)).collect();
        match pc05_codec(&spec.can).unwrap().decode(&frame) {
            Ok(decoded) => prop_assert_eq!(decoded.values(), &from_dbc[..]),
            // Outside the declared range the generated decoder refuses the frame; the DBC
            // still gives the number, and it is the one the error reports.
            Err(excavator_can::codec::DecodeError::OutOfRange { signal, value, .. }) => {
                prop_assert_eq!(value, from_dbc[signal]);
                let s = &d.signals[signal];
                prop_assert!(value < number(&s.min) || value > number(&s.max));
            }
            Err(e) => prop_assert!(false, "{e:?}"),
        }
    }
}
