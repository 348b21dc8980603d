//! The CAN codec of every generated layout: a message's signals as a const table of their
//! bits, scaling and range ([`Signal`]), and the one `decode` and `encode` that walk it.
//! The generated `can` module holds only the tables and the typed messages around them, so
//! the bit arithmetic is written (and tested) once here rather than unrolled per message.
//! Decode and encode run at the bus's rate (every 10 ms), so the loops over bits cost nothing
//! that matters, and they give the same bits and values as the unrolled code did.

use crate::can::{CanError, MessageInfo};
use excavator_control::math::round;

/// The most signals a frame of 8 data bytes can carry (one bit each).
const MOST_SIGNALS: usize = 64;

/// How a signal's bits sit in the frame (the DBC's `@1` and `@0`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ByteOrder {
    /// Intel: the start bit is the least significant bit, the next bits count up.
    LittleEndian,
    /// Motorola: the start bit is the most significant bit, the next ones follow the DBC's
    /// sawtooth (down within a byte, then bit 7 of the next byte).
    BigEndian,
}

/// One signal of a message: where its raw integer sits and how it scales to SI.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Signal {
    pub start_bit: u16,
    /// Bits, 1 to 64.
    pub length: u16,
    pub byte_order: ByteOrder,
    pub signed: bool,
    /// SI per count: the value is `offset + scale × raw`.
    pub scale: f64,
    pub offset: f64,
    /// The declared range, SI.
    pub min: f64,
    pub max: f64,
}

/// A little-endian signal: start bit, length, signedness, scale, offset, min, max (a table
/// row that fits on one line, which a struct literal would not).
#[allow(clippy::too_many_arguments)]
pub const fn little_endian(
    start_bit: u16,
    length: u16,
    signed: bool,
    scale: f64,
    offset: f64,
    min: f64,
    max: f64,
) -> Signal {
    Signal { start_bit, length, byte_order: ByteOrder::LittleEndian, signed, scale, offset, min, max }
}

/// A big-endian signal, its arguments as [`little_endian`]'s.
#[allow(clippy::too_many_arguments)]
pub const fn big_endian(
    start_bit: u16,
    length: u16,
    signed: bool,
    scale: f64,
    offset: f64,
    min: f64,
    max: f64,
) -> Signal {
    Signal { start_bit, length, byte_order: ByteOrder::BigEndian, signed, scale, offset, min, max }
}

impl Signal {
    /// The byte and the bit within it of value bit `i` (0 the least significant).
    fn place(&self, i: u16) -> (usize, u16) {
        let at = match self.byte_order {
            ByteOrder::LittleEndian => self.start_bit + i,
            ByteOrder::BigEndian => {
                // Counted from the most significant bit in the order bits are sent (bit 7
                // of byte 0 first), the sawtooth is a straight run.
                let sent = (self.start_bit / 8) * 8 + (7 - self.start_bit % 8) + (self.length - 1 - i);
                (sent / 8) * 8 + (7 - sent % 8)
            }
        };
        (usize::from(at / 8), at % 8)
    }

    /// The signal's raw integer in `data` (sign-extended when signed).
    fn read(&self, data: &[u8]) -> i64 {
        let mut bits = 0u64;
        for i in 0..self.length {
            let (byte, bit) = self.place(i);
            bits |= u64::from((data[byte] >> bit) & 1) << i;
        }
        if self.signed {
            let unused = 64 - u32::from(self.length);
            ((bits << unused) as i64) >> unused
        } else {
            bits as i64
        }
    }

    /// `raw`'s low `length` bits or-ed into `data` (which starts at zero).
    fn write(&self, raw: i64, data: &mut [u8]) {
        for i in 0..self.length {
            let (byte, bit) = self.place(i);
            data[byte] |= (((raw >> i) & 1) as u8) << bit;
        }
    }

    /// The raw integers whose values lie in the declared range, to half a count.
    fn raw_range(&self) -> (i64, i64) {
        let a = round((self.min - self.offset) / self.scale);
        let b = round((self.max - self.offset) / self.scale);
        (a.min(b) as i64, a.max(b) as i64)
    }

    /// The value of a raw integer, SI. A zero offset is not added: `0.0 + -0.0` is `0.0`.
    fn value(&self, raw: i64) -> f64 {
        let scaled = self.scale * raw as f64;
        if self.offset == 0.0 { scaled } else { scaled + self.offset }
    }

    fn out_of_range(&self, message: &MessageInfo, k: usize, value: f64) -> CanError {
        CanError::OutOfRange { message: message.name, signal: message.signals[k], value, min: self.min, max: self.max }
    }
}

/// The values of `signals` from `data`, into `values` (one per signal), scaled to SI and
/// checked against their ranges; `values` is left as it was on an error.
fn decode_into(message: &MessageInfo, signals: &[Signal], data: &[u8], values: &mut [f64]) -> Result<(), CanError> {
    if data.len() != message.length {
        return Err(CanError::WrongLength { message: message.name, expected: message.length, got: data.len() });
    }
    let mut decoded = [0.0; MOST_SIGNALS];
    for (k, s) in signals.iter().enumerate() {
        let raw = s.read(data);
        let (lo, hi) = s.raw_range();
        if !(lo..=hi).contains(&raw) {
            return Err(s.out_of_range(message, k, s.value(raw)));
        }
        decoded[k] = s.value(raw);
    }
    for (v, d) in values.iter_mut().zip(&decoded[..signals.len()]) {
        *v = *d;
    }
    Ok(())
}

/// The data bytes of `values` (one per signal) into the start of `data`; a value outside
/// its declared range (or not a number) is an error, never a wrapped or saturated value.
fn encode_into(message: &MessageInfo, signals: &[Signal], values: &[f64], data: &mut [u8]) -> Result<(), CanError> {
    for (k, (s, &value)) in signals.iter().zip(values).enumerate() {
        if !(s.min..=s.max).contains(&value) {
            return Err(s.out_of_range(message, k, value));
        }
        s.write(round((value - s.offset) / s.scale) as i64, data);
    }
    Ok(())
}

/// A message's signals from its data bytes, scaled to SI and checked against their ranges.
pub fn decode<const N: usize>(message: &MessageInfo, signals: &[Signal; N], data: &[u8]) -> Result<[f64; N], CanError> {
    let mut values = [0.0; N];
    decode_into(message, signals, data, &mut values)?;
    Ok(values)
}

/// A message's data bytes from one value per signal.
pub fn encode<const N: usize, const LENGTH: usize>(
    message: &MessageInfo,
    signals: &[Signal; N],
    values: [f64; N],
) -> Result<[u8; LENGTH], CanError> {
    let mut data = [0u8; LENGTH];
    encode_into(message, signals, &values, &mut data)?;
    Ok(data)
}

/// One message of a layout, for the codec by index ([`decode_values`], [`encode_values`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Message {
    pub info: MessageInfo,
    pub signals: &'static [Signal],
}

/// A row of a layout's table of messages, which fits on one line.
pub const fn message(info: MessageInfo, signals: &'static [Signal]) -> Message {
    Message { info, signals }
}

/// The messages' `MessageInfo`, for `MessageSet::MESSAGES`: the table of messages is the
/// one list of them.
pub const fn infos<const N: usize>(messages: &[Message; N]) -> [MessageInfo; N] {
    let none = MessageInfo { name: "", id: 0, extended: false, length: 0, signals: &[] };
    let mut infos = [none; N];
    let mut i = 0;
    while i < N {
        infos[i] = messages[i].info;
        i += 1;
    }
    infos
}

/// `MessageSet::decode_values` of a layout: the frame decoded by the message with its
/// identifier into `values` (at least as long as its signals); the message's index.
pub fn decode_values(
    messages: &[Message],
    id: u32,
    extended: bool,
    data: &[u8],
    values: &mut [f64],
) -> Result<usize, CanError> {
    let index = messages
        .iter()
        .position(|m| m.info.id == id && m.info.extended == extended)
        .ok_or(CanError::UnknownId { id, extended })?;
    let m = &messages[index];
    decode_into(&m.info, m.signals, data, values)?;
    Ok(index)
}

/// `MessageSet::encode_values` of a layout: message `index` from one value per signal into
/// `data`; the number of bytes.
pub fn encode_values(
    messages: &[Message],
    index: usize,
    values: &[f64],
    data: &mut [u8; 8],
) -> Result<usize, CanError> {
    let m = messages.get(index).ok_or(CanError::NoSuchMessage { index })?;
    if values.len() != m.signals.len() {
        return Err(CanError::WrongCount { message: m.info.name, expected: m.signals.len(), got: values.len() });
    }
    let mut bytes = [0u8; 8];
    encode_into(&m.info, m.signals, values, &mut bytes[..m.info.length])?;
    data[..m.info.length].copy_from_slice(&bytes[..m.info.length]);
    Ok(m.info.length)
}

/// A CAN frame of a message: its identifier, its data bytes in the first of eight, their
/// number.
pub fn frame(message: &MessageInfo, data: &[u8]) -> (u32, bool, [u8; 8], usize) {
    let mut frame = [0u8; 8];
    frame[..data.len()].copy_from_slice(data);
    (message.id, message.extended, frame, data.len())
}

#[cfg(test)]
mod tests {
    use super::*;

    const INFO: MessageInfo = MessageInfo { name: "m", id: 0x10, extended: false, length: 2, signals: &["a", "b"] };

    #[test]
    fn big_endian_bits_follow_the_sawtooth() {
        // MSB at bit 3 of byte 0, 12 bits: the top 4 value bits in byte 0 (bits 0..=3),
        // the low 8 in byte 1.
        let s = big_endian(3, 12, false, 1.0, 0.0, 0.0, 4095.0);
        assert_eq!(s.place(0), (1, 0));
        assert_eq!(s.place(7), (1, 7));
        assert_eq!(s.place(8), (0, 0));
        assert_eq!(s.place(11), (0, 3));
        assert_eq!(s.read(&[0x0A, 0xBC]), 0xABC);
        let mut data = [0u8; 2];
        s.write(0xABC, &mut data);
        assert_eq!(data, [0x0A, 0xBC]);
    }

    #[test]
    fn signed_values_round_trip_with_their_offset() {
        let signals = [little_endian(2, 5, true, 0.5, -1.0, -9.0, 6.5), big_endian(15, 4, false, 2.0, 0.0, 0.0, 28.0)];
        let data: [u8; 2] = encode(&INFO, &signals, [-8.5, 14.0]).unwrap_or_default();
        // -8.5 is raw -15 (0b10001 in 5 bits at bit 2); 14 is raw 7 in the top nibble of byte 1.
        assert_eq!(data, [0b0100_0100, 0x70]);
        assert_eq!(decode(&INFO, &signals, &data), Ok([-8.5, 14.0]));
        assert_eq!(
            encode::<2, 2>(&INFO, &signals, [7.0, 0.0]),
            Err(CanError::OutOfRange { message: "m", signal: "a", value: 7.0, min: -9.0, max: 6.5 })
        );
        assert_eq!(decode(&INFO, &signals, &[0; 3]), Err(CanError::WrongLength { message: "m", expected: 2, got: 3 }));
        // Raw 15 in the second signal is 30, past its range.
        assert_eq!(
            decode(&INFO, &signals, &[0, 0xF0]),
            Err(CanError::OutOfRange { message: "m", signal: "b", value: 30.0, min: 0.0, max: 28.0 })
        );
    }

    #[test]
    fn a_zero_offset_keeps_the_sign_of_zero() {
        let s = little_endian(0, 8, true, -1.0, 0.0, -10.0, 10.0);
        assert!(s.value(0).is_sign_negative());
        assert!(!little_endian(0, 8, true, -1.0, 1.0, -10.0, 10.0).value(1).is_sign_negative());
    }

    #[test]
    fn by_index_and_identifier() {
        const ONE: [Signal; 1] = [little_endian(0, 16, false, 1.0, 0.0, 0.0, 100.0)];
        let messages = [message(INFO, &ONE)];
        assert_eq!(infos(&messages), [INFO]);
        let mut data = [0u8; 8];
        assert_eq!(encode_values(&messages, 0, &[42.0], &mut data), Ok(2));
        assert_eq!(data[..2], [42, 0]);
        let mut values = [0.0; 3];
        assert_eq!(decode_values(&messages, 0x10, false, &data[..2], &mut values), Ok(0));
        assert_eq!(values, [42.0, 0.0, 0.0]);
        assert_eq!(
            decode_values(&messages, 0x10, true, &data[..2], &mut values),
            Err(CanError::UnknownId { id: 0x10, extended: true })
        );
        assert_eq!(encode_values(&messages, 1, &[], &mut data), Err(CanError::NoSuchMessage { index: 1 }));
        assert_eq!(
            encode_values(&messages, 0, &[1.0, 2.0], &mut data),
            Err(CanError::WrongCount { message: "m", expected: 1, got: 2 })
        );
    }
}
