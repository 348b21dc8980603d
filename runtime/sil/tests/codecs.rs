//! The generated codec of the PC05 and the layout codec built from its spec agree on every
//! frame and every value; no frame makes a decoder panic; a frame that does not decode is
//! counted by the PC and never used.

use excavator_can::bus::CanBus;
use excavator_can::codec::{Codec, DecodeError, LayoutCodec, quantise};
use excavator_can::frame::Frame;
use excavator_can::pc::{AnyLaw, PcConfig, PcNode};
use excavator_control::TipReference;
use excavator_sil::builtin::{pc05_codec, pc05_spec};
use excavator_sil::virtual_bus::VirtualBus;
use excavator_sim::run::ControllerKind;
use std::sync::LazyLock;

use excavator_spec::ir::{CanLayout, MachineSpec};
use proptest::prelude::*;

static SPEC: LazyLock<MachineSpec> = LazyLock::new(|| pc05_spec().unwrap().spec);

fn layout() -> CanLayout {
    SPEC.can.clone()
}

/// Any identifier, half the time one of the layout's (so that payloads get decoded).
fn any_frame() -> impl Strategy<Value = Frame> {
    let ids: Vec<u32> = layout().messages.iter().map(|m| m.id).collect();
    (
        prop::bool::ANY,
        0u32..=0x1FFF_FFFF,
        prop::sample::select(ids),
        prop::bool::ANY,
        prop::collection::vec(any::<u8>(), 0..=8),
    )
        .prop_map(|(extended, raw, known, pick_known, data)| {
            let (id, extended) = if pick_known {
                (known, false)
            } else if extended {
                (raw, true)
            } else {
                (raw & 0x7FF, false)
            };
            Frame::new(id, extended, &data).unwrap()
        })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    #[test]
    fn both_decoders_agree_on_any_frame(frame in any_frame()) {
        let l = layout();
        let generated = pc05_codec(&l).unwrap().decode(&frame);
        let runtime = LayoutCodec::new(&l).decode(&frame);
        prop_assert_eq!(generated, runtime);
    }

    #[test]
    fn both_encoders_agree_and_quantise_to_half_a_count(message in 0usize..9, fractions in prop::collection::vec(-0.1f64..1.1, 4), nan in prop::bool::weighted(0.05)) {
        let l = layout();
        let m = &l.messages[message];
        let mut values: Vec<f64> = m.signals.iter().zip(&fractions).map(|(s, f)| s.min + f * (s.max - s.min)).collect();
        if nan {
            values[0] = f64::NAN;
        }
        let generated = pc05_codec(&l).unwrap().encode(message, &values);
        let runtime = LayoutCodec::new(&l).encode(message, &values);
        match (&generated, &runtime) {
            (Ok(a), Ok(b)) => prop_assert_eq!(a, b),
            (Err(a), Err(b)) => prop_assert_eq!(format!("{a:?}"), format!("{b:?}")),
            _ => prop_assert!(false, "{generated:?} vs {runtime:?}"),
        }
        if let Ok(frame) = generated {
            let back = LayoutCodec::new(&l).decode(&frame).unwrap();
            for (k, s) in m.signals.iter().enumerate() {
                prop_assert_eq!(Some(back.values[k]), quantise(s, values[k]));
                prop_assert!((back.values[k] - values[k]).abs() <= 0.5 * s.scale * (1.0 + 1e-9));
            }
        } else {
            prop_assert!(values.iter().zip(&m.signals).any(|(v, s)| !(s.min..=s.max).contains(v)));
        }
    }

    /// The PC takes a frame that does not decode as a count and an event, and its values
    /// never reach the controller; a frame that decodes updates what the controller sees.
    #[test]
    fn a_frame_that_fails_to_decode_is_counted_not_used(frame in any_frame()) {
        let spec = &*SPEC;
        let gains = excavator_model::controller_gains(spec);
        let law = AnyLaw::new(ControllerKind::Impedance, &gains).unwrap();
        let codec = LayoutCodec::new(&spec.can);
        let mut pc = PcNode::new(pc05::Pc05, law, &gains, codec.clone(), PcConfig::default()).unwrap();
        let bus = VirtualBus::new(16);
        let (mut pc_end, mut other) = (bus.endpoint(), bus.endpoint());
        let before: Vec<Vec<f64>> = (0..spec.can.messages.len()).map(|m| pc.latest(m).to_vec()).collect();
        other.send(&frame).unwrap();
        pc.step(0, &TipReference::hold(Default::default()), &mut pc_end);
        let after: Vec<Vec<f64>> = (0..spec.can.messages.len()).map(|m| pc.latest(m).to_vec()).collect();
        match codec.decode(&frame) {
            Ok(d) if spec.can.messages[d.message].direction == excavator_spec::ir::Direction::Sensor => {
                prop_assert_eq!(&after[d.message][..], d.values());
                prop_assert_eq!(pc.counters.bad_frames + pc.counters.unknown_ids, 0);
            }
            Ok(_) => {
                prop_assert_eq!(&after, &before);
                prop_assert_eq!(pc.counters.foreign_commands, 1);
            }
            Err(DecodeError::UnknownId { .. }) => {
                prop_assert_eq!(&after, &before);
                prop_assert_eq!((pc.counters.unknown_ids, pc.counters.bad_frames), (1, 0));
                prop_assert!(pc.trip().is_none());
            }
            Err(_) => {
                prop_assert_eq!(&after, &before);
                prop_assert_eq!((pc.counters.unknown_ids, pc.counters.bad_frames), (0, 1));
                prop_assert_eq!(pc.trip().map(|t| t.cause.word()), Some("bad_frame"));
            }
        }
        let used = matches!(codec.decode(&frame), Ok(d) if spec.can.messages[d.message].direction == excavator_spec::ir::Direction::Sensor);
        prop_assert!(used || !pc.events.events.is_empty(), "every frame not used is an event");
    }
}

#[test]
fn every_layout_message_round_trips_through_both_codecs_at_its_range_ends() {
    let l = layout();
    let (g, r) = (pc05_codec(&l).unwrap(), LayoutCodec::new(&l));
    for (i, m) in l.messages.iter().enumerate() {
        for pick in [0.0, 1.0, 0.5] {
            let values: Vec<f64> = m.signals.iter().map(|s| s.min + pick * (s.max - s.min)).collect();
            let (a, b) = (g.encode(i, &values).unwrap(), r.encode(i, &values).unwrap());
            assert_eq!(a, b, "{}", m.name);
            assert_eq!(g.decode(&a).unwrap(), r.decode(&a).unwrap());
        }
        assert_eq!(g.encode(i, &[]).unwrap_err(), r.encode(i, &[]).unwrap_err());
    }
}

/// The one adapter behind every generated codec checks that the layout it is given is the
/// one the code was generated from, message by message.
#[test]
fn a_generated_codec_refuses_a_layout_it_was_not_generated_from() {
    let mut l = layout();
    assert!(pc05_codec(&l).is_ok());
    l.messages[3].signals[1].name = "renamed".into();
    let e = pc05_codec(&l).err().unwrap_or_default();
    assert!(e.contains("rod_pressures"), "{e}");
    l.messages.pop();
    let e = pc05_codec(&l).err().unwrap_or_default();
    assert!(e.contains("has 9 messages, the layout 8"), "{e}");
}
