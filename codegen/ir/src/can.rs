//! Facts about a CAN layout that validation, the summary and the code emitter share: which
//! bits a signal occupies, what its raw integer can represent, and the bus load.

use crate::ir::{ByteOrder, CanLayout, CanMessage, Signal};

/// The bit positions a signal occupies, numbered byte·8 + bit (bit 0 = least significant),
/// from the least significant bit of the value upwards; `None` when the signal leaves a
/// frame of `frame_bytes` bytes.
pub fn signal_bits(start_bit: u16, length: u16, order: ByteOrder, frame_bytes: u8) -> Option<Vec<u16>> {
    let limit = u16::from(frame_bytes) * 8;
    let mut bits = Vec::with_capacity(usize::from(length));
    match order {
        ByteOrder::LittleEndian => {
            for k in 0..length {
                let b = start_bit.checked_add(k)?;
                if b >= limit {
                    return None;
                }
                bits.push(b);
            }
        }
        ByteOrder::BigEndian => {
            // DBC sawtooth numbering: the start bit is the most significant bit; the next
            // lower bit is one to the right, wrapping to bit 7 of the next byte.
            let mut b = start_bit;
            for k in 0..length {
                if b >= limit {
                    return None;
                }
                bits.push(b);
                if k + 1 < length {
                    b = if b.is_multiple_of(8) { b.checked_add(15)? } else { b - 1 };
                }
            }
            bits.reverse();
        }
    }
    Some(bits)
}

/// The raw integer range of a signal: [0, 2ⁿ − 1] or [−2ⁿ⁻¹, 2ⁿ⁻¹ − 1].
pub fn raw_range(length: u16, signed: bool) -> (f64, f64) {
    let n = i32::from(length);
    if signed { (-(2f64.powi(n - 1)), 2f64.powi(n - 1) - 1.0) } else { (0.0, 2f64.powi(n) - 1.0) }
}

/// The physical range a signal's scaling can represent.
pub fn representable_range(s: &Signal) -> (f64, f64) {
    let (lo, hi) = raw_range(s.length, s.signed);
    let (a, b) = (s.offset + s.scale * lo, s.offset + s.scale * hi);
    if a <= b { (a, b) } else { (b, a) }
}

/// Bits on the wire for one frame with `bytes` data bytes, with worst-case bit stuffing
/// (Davis, Burns, Bril & Lukkien, "Controller Area Network (CAN) schedulability analysis",
/// Real-Time Systems 35, 2007, eq. 1), including the 3-bit interframe space.
pub fn frame_bits(bytes: u8, extended: bool) -> u32 {
    let data = 8 * u32::from(bytes);
    if extended { 67 + data + (54 + data - 1) / 4 } else { 47 + data + (34 + data - 1) / 4 }
}

/// Bits per second a message puts on the bus.
pub fn message_bit_rate(m: &CanMessage) -> f64 {
    f64::from(frame_bits(m.length, m.extended)) / m.cycle_time
}

/// The fraction of the bus the layout uses at its bitrate (worst-case stuffing).
pub fn bus_load(layout: &CanLayout) -> f64 {
    layout.messages.iter().map(message_bit_rate).sum::<f64>() / layout.bitrate
}

/// The bus load the validator accepts.
pub const MAX_BUS_LOAD: f64 = 0.70;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn intel_bits_run_upwards() {
        assert_eq!(signal_bits(4, 8, ByteOrder::LittleEndian, 2), Some((4..12).collect()));
        assert_eq!(signal_bits(60, 8, ByteOrder::LittleEndian, 8), None);
    }

    #[test]
    fn motorola_bits_follow_the_sawtooth() {
        // A 16-bit big-endian value with its MSB at bit 7 occupies bytes 0 and 1 whole.
        let bits = signal_bits(7, 16, ByteOrder::BigEndian, 2).unwrap();
        let mut sorted = bits.clone();
        sorted.sort();
        assert_eq!(sorted, (0..16).collect::<Vec<_>>());
        // LSB first: the least significant bit is bit 0 of byte 1 (= 8).
        assert_eq!(bits[0], 8);
        assert_eq!(bits[15], 7);
        assert_eq!(signal_bits(7, 16, ByteOrder::BigEndian, 1), None);
    }

    #[test]
    fn frame_lengths() {
        assert_eq!(frame_bits(8, false), 135);
        assert_eq!(frame_bits(0, false), 55);
        assert_eq!(frame_bits(8, true), 160);
    }
}
