//! The built-in machines' generated CAN codecs behind the [`Codec`] trait, so that
//! `--machine pc05` runs on the code the compiler generated (one struct per message, the
//! bit layout unrolled) and `--spec` on the [`LayoutCodec`](excavator_can::codec::LayoutCodec); the
//! runtime around them is the same.
//!
//! The generated crate has no trait over its messages, so each machine's adapter lists its
//! message types and their fields in signal order (one line per message below). The
//! agreement test with the layout codec (`tests/codecs.rs`) catches an adapter that does
//! not match its spec. (The emitter could generate `values()`/`from_values()` per message
//! and make this adapter generic.)

use excavator_spec::ir::CanLayout;
use excavator_spec::{Diagnostics, LoadedSpec, SourceFile};

use excavator_can::codec::{Codec, DecodeError, Decoded, EncodeError};
use excavator_can::frame::Frame;

/// The PC05 spec the generated crate was compiled from.
pub const PC05_SPEC: &str = include_str!("../../../machine-specs/pc05.yaml");
pub const PC05_PATH: &str = "machine-specs/pc05.yaml";

/// Loads and validates the built-in PC05 spec.
pub fn pc05_spec() -> Result<LoadedSpec, Diagnostics> {
    excavator_spec::load_source(SourceFile::in_memory(PC05_PATH, PC05_PATH, PC05_SPEC))
}

fn message_index(layout: &CanLayout, name: &str) -> usize {
    layout.messages.iter().position(|m| m.name == name).unwrap_or(usize::MAX)
}

fn signal_index(layout: &CanLayout, message: usize, name: &str) -> usize {
    layout.messages.get(message).and_then(|m| m.signals.iter().position(|s| s.name == name)).unwrap_or(usize::MAX)
}

fn from_can_error(layout: &CanLayout, e: excavator::can::CanError) -> DecodeError {
    use excavator::can::CanError;
    match e {
        CanError::UnknownId { id, extended } => DecodeError::UnknownId { id, extended },
        CanError::WrongLength { message, expected, got } => {
            DecodeError::WrongLength { message: message_index(layout, message), expected, got }
        }
        CanError::OutOfRange { message, signal, value, .. } => {
            let m = message_index(layout, message);
            DecodeError::OutOfRange { message: m, signal: signal_index(layout, m, signal), value }
        }
    }
}

fn to_encode_error(layout: &CanLayout, message: usize, e: excavator::can::CanError) -> EncodeError {
    match from_can_error(layout, e) {
        DecodeError::OutOfRange { message, signal, value } => EncodeError::OutOfRange { message, signal, value },
        _ => EncodeError::NoSuchMessage { message },
    }
}

macro_rules! count {
    () => { 0usize };
    ($x:ident $($rest:ident)*) => { 1usize + count!($($rest)*) };
}

macro_rules! generated_codec {
    ($codec:ident, $krate:ident, $($ty:ident { $($field:ident),* $(,)? }),* $(,)?) => {
        /// The generated codec of the machine, addressed as its spec's layout.
        #[derive(Clone, Debug)]
        pub struct $codec {
            layout: CanLayout,
            /// Per message of the layout: which generated type encodes it.
            kinds: Vec<usize>,
        }

        impl $codec {
            /// `layout` must be the layout of the spec the crate was generated from.
            pub fn new(layout: &CanLayout) -> $codec {
                let names: &[&str] = &[$($krate::can::$ty::NAME),*];
                let kinds = layout.messages.iter().map(|m| names.iter().position(|n| *n == m.name).unwrap_or(usize::MAX)).collect();
                $codec { layout: layout.clone(), kinds }
            }
        }

        impl Codec for $codec {
            fn layout(&self) -> &CanLayout {
                &self.layout
            }

            fn decode(&self, frame: &Frame) -> Result<Decoded, DecodeError> {
                let message = $krate::can::decode(frame.id(), frame.is_extended(), frame.data())
                    .map_err(|e| from_can_error(&self.layout, e))?;
                match message {
                    $($krate::can::Message::$ty(m) => {
                        let values = [$(m.$field),*];
                        let mut out = Decoded::new(message_index(&self.layout, $krate::can::$ty::NAME));
                        out.values[..values.len()].copy_from_slice(&values);
                        out.count = values.len();
                        Ok(out)
                    })*
                }
            }

            fn encode(&self, message: usize, values: &[f64]) -> Result<Frame, EncodeError> {
                let Some(&kind) = self.kinds.get(message) else { return Err(EncodeError::NoSuchMessage { message }) };
                let mut k = 0usize;
                $(
                    if kind == k {
                        const N: usize = count!($($field)*);
                        let [$($field),*] = <[f64; N]>::try_from(values)
                            .map_err(|_| EncodeError::WrongCount { message, expected: N, got: values.len() })?;
                        let m = $krate::can::$ty { $($field),* };
                        let data = m.encode().map_err(|e| to_encode_error(&self.layout, message, e))?;
                        return Frame::new($krate::can::$ty::ID, $krate::can::$ty::EXTENDED, &data)
                            .map_err(|_| EncodeError::NoSuchMessage { message });
                    }
                    k += 1;
                )*
                let _ = k;
                Err(EncodeError::NoSuchMessage { message })
            }
        }
    };
}

generated_codec!(
    Pc05Codec,
    pc05,
    BoomStatus { boom_angle, boom_ram_force, boom_piston_velocity, boom_head_pressure },
    ArmStatus { arm_angle, arm_ram_force, arm_piston_velocity, arm_head_pressure },
    BucketStatus { bucket_angle, bucket_ram_force, bucket_piston_velocity, bucket_head_pressure },
    RodPressures { boom_rod_pressure, arm_rod_pressure, bucket_rod_pressure, supply },
    AxisCommand { enable },
    BoomSetpoint { boom_position_setpoint, boom_velocity_setpoint, boom_acceleration_setpoint, boom_force_setpoint },
    ArmSetpoint { arm_position_setpoint, arm_velocity_setpoint, arm_acceleration_setpoint, arm_force_setpoint },
    BucketSetpoint {
        bucket_position_setpoint,
        bucket_velocity_setpoint,
        bucket_acceleration_setpoint,
        bucket_force_setpoint,
    },
    EmergencyStop { stop },
);

/// The codec a machine runs on: generated for a built-in machine that has an adapter
/// here, the layout codec otherwise.
#[derive(Clone, Debug)]
pub enum AnyCodec {
    Pc05(Pc05Codec),
    Layout(excavator_can::codec::LayoutCodec),
}

impl AnyCodec {
    /// The generated codec of the built-in machine `name` if there is one, else the layout
    /// codec of `layout`.
    pub fn for_machine(name: Option<&str>, layout: &CanLayout) -> AnyCodec {
        match name {
            Some("pc05") => AnyCodec::Pc05(Pc05Codec::new(layout)),
            _ => AnyCodec::Layout(excavator_can::codec::LayoutCodec::new(layout)),
        }
    }

    /// Which one it is, for messages.
    pub fn describe(&self) -> &'static str {
        match self {
            AnyCodec::Pc05(_) => "the generated codec (pc05::can)",
            AnyCodec::Layout(_) => "the layout codec (from the spec)",
        }
    }
}

impl Codec for AnyCodec {
    fn layout(&self) -> &CanLayout {
        match self {
            AnyCodec::Pc05(c) => c.layout(),
            AnyCodec::Layout(c) => c.layout(),
        }
    }

    fn decode(&self, frame: &Frame) -> Result<Decoded, DecodeError> {
        match self {
            AnyCodec::Pc05(c) => c.decode(frame),
            AnyCodec::Layout(c) => c.decode(frame),
        }
    }

    fn encode(&self, message: usize, values: &[f64]) -> Result<Frame, EncodeError> {
        match self {
            AnyCodec::Pc05(c) => c.encode(message, values),
            AnyCodec::Layout(c) => c.encode(message, values),
        }
    }
}
