//! A machine's CAN layout as a codec: frames to signal values in SI and back.
//!
//! Two implementations: [`LayoutCodec`], built at run time from any validated spec's
//! layout (for `--spec`), and [`Generated`], the code the compiler generated for a machine
//! (its `can::Layout`, for `--machine`). Both give the same answers bit for bit — the same raw ranges (the
//! declared range rounded to whole counts), the same rounding when encoding (half away
//! from zero), the same scaling — which `tests/codecs.rs` checks on random frames.
//! Values are addressed by message index (in the spec's order) and signal index (in the
//! message's order).

use std::fmt;
use std::marker::PhantomData;

use excavator_control::can::{CanError, MessageSet};

use excavator_ir::can::signal_bits;
use excavator_ir::ir::{CanLayout, Signal};

use crate::frame::Frame;

/// The most signals a classic frame can carry (64 one-bit signals).
pub const MAX_SIGNALS: usize = 64;

/// A decoded frame: which message, and its signals' values in SI.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Decoded {
    pub message: usize,
    pub count: usize,
    pub values: [f64; MAX_SIGNALS],
}

impl Decoded {
    pub fn new(message: usize) -> Decoded {
        Decoded { message, count: 0, values: [0.0; MAX_SIGNALS] }
    }

    pub fn values(&self) -> &[f64] {
        &self.values[..self.count]
    }
}

/// Why a frame does not decode.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum DecodeError {
    /// No message of the layout has this identifier.
    UnknownId {
        id: u32,
        extended: bool,
    },
    WrongLength {
        message: usize,
        expected: usize,
        got: usize,
    },
    /// A raw value outside the signal's declared range; `value` is what it would mean.
    OutOfRange {
        message: usize,
        signal: usize,
        value: f64,
    },
}

/// Why values do not encode.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum EncodeError {
    NoSuchMessage {
        message: usize,
    },
    WrongCount {
        message: usize,
        expected: usize,
        got: usize,
    },
    /// Outside the declared range, or not a number.
    OutOfRange {
        message: usize,
        signal: usize,
        value: f64,
    },
}

/// A layout's frames ⇄ values.
pub trait Codec {
    fn layout(&self) -> &CanLayout;
    fn decode(&self, frame: &Frame) -> Result<Decoded, DecodeError>;
    fn encode(&self, message: usize, values: &[f64]) -> Result<Frame, EncodeError>;

    /// The message with this identifier.
    fn message_index(&self, id: u32, extended: bool) -> Option<usize> {
        self.layout().messages.iter().position(|m| m.id == id && m.extended == extended)
    }
}

/// Messages for the errors of a layout's codec.
pub struct Explain<'a, E>(pub &'a CanLayout, pub E);

impl<E> Explain<'_, E> {
    fn message(&self, m: usize) -> &str {
        self.0.messages.get(m).map_or("?", |m| m.name.as_str())
    }

    /// `message.signal: value <what> [min, max]`.
    fn out_of_range(
        &self,
        f: &mut fmt::Formatter<'_>,
        message: usize,
        signal: usize,
        value: f64,
        what: &str,
    ) -> fmt::Result {
        match self.0.messages.get(message).and_then(|m| m.signals.get(signal)) {
            Some(s) => write!(f, "{}.{}: {value} {what} [{}, {}]", self.message(message), s.name, s.min, s.max),
            None => write!(f, "{}: signal {signal}: {value} {what}", self.message(message)),
        }
    }
}

impl fmt::Display for Explain<'_, DecodeError> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.1 {
            DecodeError::UnknownId { id, extended } => {
                write!(f, "no message has the {} ID 0x{id:X}", if extended { "extended" } else { "standard" })
            }
            DecodeError::WrongLength { message, expected, got } => {
                write!(f, "{}: expected {expected} data bytes, got {got}", self.message(message))
            }
            DecodeError::OutOfRange { message, signal, value } => {
                self.out_of_range(f, message, signal, value, "is outside the declared range")
            }
        }
    }
}

impl fmt::Display for Explain<'_, EncodeError> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.1 {
            EncodeError::NoSuchMessage { message } => write!(f, "the layout has no message {message}"),
            EncodeError::WrongCount { message, expected, got } => {
                write!(f, "{}: {expected} signals, {got} values given", self.message(message))
            }
            EncodeError::OutOfRange { message, signal, value } => {
                self.out_of_range(f, message, signal, value, "cannot be sent, declared range")
            }
        }
    }
}

/// The raw integers whose physical values lie in the declared range (to half a count),
/// as the generated decoder checks them.
pub fn raw_bounds(s: &Signal) -> (i64, i64) {
    let a = ((s.min - s.offset) / s.scale).round();
    let b = ((s.max - s.offset) / s.scale).round();
    (a.min(b) as i64, a.max(b) as i64)
}

/// The physical value of a raw count, as the generated code computes it.
pub fn physical(s: &Signal, raw: i64) -> f64 {
    if s.offset == 0.0 { s.scale * raw as f64 } else { s.offset + s.scale * raw as f64 }
}

/// The value the receiver will see for `value` (its quantisation), or `None` if it
/// cannot be sent.
pub fn quantise(s: &Signal, value: f64) -> Option<f64> {
    if !(s.min..=s.max).contains(&value) {
        return None;
    }
    let shifted = if s.offset == 0.0 { value } else { value - s.offset };
    Some(physical(s, (shifted / s.scale).round() as i64))
}

#[derive(Clone, Debug)]
struct SignalCodec {
    /// Frame bit positions from the value's least significant bit up.
    bits: Vec<u16>,
    signed: bool,
    raw: (i64, i64),
}

#[derive(Clone, Debug)]
struct MessageCodec {
    signals: Vec<SignalCodec>,
}

/// The codec of any layout, from the spec's IR: what `--spec` runs on.
#[derive(Clone, Debug)]
pub struct LayoutCodec {
    layout: CanLayout,
    messages: Vec<MessageCodec>,
}

impl LayoutCodec {
    /// The codec of a validated layout (the validator guarantees every signal fits its
    /// frame; one that does not gets no bits and reads as 0).
    pub fn new(layout: &CanLayout) -> LayoutCodec {
        let messages = layout
            .messages
            .iter()
            .map(|m| MessageCodec {
                signals: m
                    .signals
                    .iter()
                    .map(|s| SignalCodec {
                        bits: signal_bits(s.start_bit, s.length, s.byte_order, m.length).unwrap_or_default(),
                        signed: s.signed,
                        raw: raw_bounds(s),
                    })
                    .collect(),
            })
            .collect();
        LayoutCodec { layout: layout.clone(), messages }
    }
}

impl Codec for LayoutCodec {
    fn layout(&self) -> &CanLayout {
        &self.layout
    }

    fn decode(&self, frame: &Frame) -> Result<Decoded, DecodeError> {
        let Some(index) = self.message_index(frame.id(), frame.is_extended()) else {
            return Err(DecodeError::UnknownId { id: frame.id(), extended: frame.is_extended() });
        };
        let m = &self.layout.messages[index];
        let data = frame.data();
        if data.len() != usize::from(m.length) {
            return Err(DecodeError::WrongLength { message: index, expected: usize::from(m.length), got: data.len() });
        }
        let mut out = Decoded::new(index);
        for (k, (s, c)) in m.signals.iter().zip(&self.messages[index].signals).enumerate().take(MAX_SIGNALS) {
            let mut raw: u64 = 0;
            for (i, &b) in c.bits.iter().enumerate() {
                let bit = (data[usize::from(b / 8)] >> (b % 8)) & 1;
                raw |= u64::from(bit) << i;
            }
            let n = c.bits.len() as u32;
            let raw = if c.signed && n > 0 && n < 64 { ((raw << (64 - n)) as i64) >> (64 - n) } else { raw as i64 };
            let value = physical(s, raw);
            if !(c.raw.0..=c.raw.1).contains(&raw) {
                return Err(DecodeError::OutOfRange { message: index, signal: k, value });
            }
            out.values[k] = value;
            out.count = k + 1;
        }
        Ok(out)
    }

    fn encode(&self, message: usize, values: &[f64]) -> Result<Frame, EncodeError> {
        let Some(m) = self.layout.messages.get(message) else { return Err(EncodeError::NoSuchMessage { message }) };
        if values.len() != m.signals.len() {
            return Err(EncodeError::WrongCount { message, expected: m.signals.len(), got: values.len() });
        }
        let mut data = [0u8; 8];
        for (k, ((s, c), &value)) in m.signals.iter().zip(&self.messages[message].signals).zip(values).enumerate() {
            if !(s.min..=s.max).contains(&value) {
                return Err(EncodeError::OutOfRange { message, signal: k, value });
            }
            let shifted = if s.offset == 0.0 { value } else { value - s.offset };
            let raw = (shifted / s.scale).round() as i64 as u64;
            for (i, &b) in c.bits.iter().enumerate() {
                if (raw >> i) & 1 == 1 {
                    data[usize::from(b / 8)] |= 1 << (b % 8);
                }
            }
        }
        Frame::new(m.id, m.extended, &data[..usize::from(m.length)]).map_err(|_| EncodeError::NoSuchMessage { message })
    }
}

/// The codec the compiler generated for a machine (`<machine>::can::Layout`), addressed by
/// the layout of the spec it was generated from: what `--machine` runs on. One adapter for
/// every generated machine; [`Generated::new`] checks that the two describe the same
/// messages.
#[derive(Clone, Debug)]
pub struct Generated<S> {
    layout: CanLayout,
    messages: PhantomData<S>,
}

impl<S: MessageSet> Generated<S> {
    /// The generated codec, if `layout` lists the messages it was generated for (names,
    /// identifiers, lengths, signals, in order); otherwise what differs.
    pub fn new(layout: &CanLayout) -> Result<Generated<S>, String> {
        let generated = S::MESSAGES;
        if generated.len() != layout.messages.len() {
            return Err(format!(
                "the generated codec has {} messages, the layout {}",
                generated.len(),
                layout.messages.len()
            ));
        }
        for (g, m) in generated.iter().zip(&layout.messages) {
            let signals: Vec<&str> = m.signals.iter().map(|s| s.name.as_str()).collect();
            if g.name != m.name
                || g.id != m.id
                || g.extended != m.extended
                || g.length != usize::from(m.length)
                || g.signals != signals.as_slice()
            {
                return Err(format!("the generated message {} is not the layout's {}", g.name, m.name));
            }
        }
        Ok(Generated { layout: layout.clone(), messages: PhantomData })
    }

    fn signal(message: usize, name: &str) -> usize {
        S::MESSAGES.get(message).and_then(|m| m.signals.iter().position(|s| *s == name)).unwrap_or(usize::MAX)
    }

    fn message(name: &str) -> usize {
        S::MESSAGES.iter().position(|m| m.name == name).unwrap_or(usize::MAX)
    }
}

impl<S: MessageSet> Codec for Generated<S> {
    fn layout(&self) -> &CanLayout {
        &self.layout
    }

    fn decode(&self, frame: &Frame) -> Result<Decoded, DecodeError> {
        let mut values = [0.0; MAX_SIGNALS];
        match S::decode_values(frame.id(), frame.is_extended(), frame.data(), &mut values) {
            Ok(message) => {
                let count = S::MESSAGES.get(message).map_or(0, |m| m.signals.len());
                Ok(Decoded { message, count, values })
            }
            Err(CanError::WrongLength { message, expected, got }) => {
                Err(DecodeError::WrongLength { message: Self::message(message), expected, got })
            }
            Err(CanError::OutOfRange { message, signal, value, .. }) => {
                let m = Self::message(message);
                Err(DecodeError::OutOfRange { message: m, signal: Self::signal(m, signal), value })
            }
            Err(_) => Err(DecodeError::UnknownId { id: frame.id(), extended: frame.is_extended() }),
        }
    }

    fn encode(&self, message: usize, values: &[f64]) -> Result<Frame, EncodeError> {
        let mut data = [0u8; 8];
        let length = S::encode_values(message, values, &mut data).map_err(|e| match e {
            CanError::WrongCount { expected, got, .. } => EncodeError::WrongCount { message, expected, got },
            CanError::OutOfRange { signal, value, .. } => {
                EncodeError::OutOfRange { message, signal: Self::signal(message, signal), value }
            }
            _ => EncodeError::NoSuchMessage { message },
        })?;
        let info = S::MESSAGES.get(message).ok_or(EncodeError::NoSuchMessage { message })?;
        Frame::new(info.id, info.extended, &data[..length]).map_err(|_| EncodeError::NoSuchMessage { message })
    }
}
