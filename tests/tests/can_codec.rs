//! The generated code's CAN codec (`excavator::__private::codec`) places every bit where the
//! validator's bit arithmetic (`excavator_spec::can::signal_bits`, which the DBC and bus-load
//! figures use) says it is: every start bit, length and byte order of an 8-byte frame. No
//! built-in machine has a big-endian signal, so their self-tests alone would not see the
//! sawtooth.

use excavator::__private::codec;
use excavator::can::MessageInfo;
use excavator_spec::can::signal_bits;
use excavator_spec::ir::ByteOrder;

const INFO: MessageInfo = MessageInfo { name: "m", id: 1, extended: false, length: 8, signals: &["s"] };

#[test]
fn each_value_bit_sits_where_the_spec_puts_it() {
    let mut checked = 0;
    for order in [ByteOrder::LittleEndian, ByteOrder::BigEndian] {
        // Up to 62 bits: 2^i is then a value the raw i64 holds without saturating.
        for length in 1..=62u16 {
            for start in 0..64u16 {
                let Some(bits) = signal_bits(start, length, order, 8) else { continue };
                let max = 2f64.powi(i32::from(length)) - 1.0;
                let signal = match order {
                    ByteOrder::LittleEndian => codec::little_endian(start, length, false, 1.0, 0.0, 0.0, max),
                    ByteOrder::BigEndian => codec::big_endian(start, length, false, 1.0, 0.0, 0.0, max),
                };
                for (i, &at) in bits.iter().enumerate() {
                    let value = 2f64.powi(i as i32);
                    let data: [u8; 8] = codec::encode(&INFO, &[signal], [value]).unwrap_or_else(|e| panic!("{e}"));
                    let mut expected = [0u8; 8];
                    expected[usize::from(at / 8)] = 1 << (at % 8);
                    assert_eq!(data, expected, "{order:?} {start}|{length}, value bit {i}");
                    assert_eq!(codec::decode(&INFO, &[signal], &data), Ok([value]));
                    checked += 1;
                }
            }
        }
    }
    assert!(checked > 10_000, "{checked}");
}
