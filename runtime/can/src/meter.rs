//! Bus load as measured from the frames on the bus: the bits each frame takes on the wire,
//! with its actual stuff bits (computed from its identifier, DLC, data and CRC) and with the
//! worst-case stuffing the validator predicts with (`excavator_ir::can::frame_bits`).

use excavator_ir::can::frame_bits;

use crate::frame::{Frame, Micros};

/// The CRC-15 of ISO 11898-1 (polynomial 0x4599) over a bit sequence.
fn crc15(bits: &[bool]) -> u16 {
    let mut crc: u16 = 0;
    for &b in bits {
        let next = b ^ ((crc >> 14) & 1 == 1);
        crc = (crc << 1) & 0x7FFF;
        if next {
            crc ^= 0x4599;
        }
    }
    crc
}

fn push_bits(out: &mut [bool; 160], n: &mut usize, value: u32, width: u32) {
    for k in (0..width).rev() {
        out[*n] = (value >> k) & 1 == 1;
        *n += 1;
    }
}

/// The bits a data frame takes on the wire, stuff bits and the 3-bit interframe space
/// included.
pub fn wire_bits(frame: &Frame) -> u32 {
    let mut bits = [false; 160];
    let mut n = 0;
    let data = frame.data();
    // Start of frame, arbitration and control fields.
    push_bits(&mut bits, &mut n, 0, 1);
    if frame.is_extended() {
        push_bits(&mut bits, &mut n, frame.id() >> 18, 11);
        push_bits(&mut bits, &mut n, 0b11, 2); // SRR, IDE
        push_bits(&mut bits, &mut n, frame.id() & 0x3FFFF, 18);
        push_bits(&mut bits, &mut n, 0, 3); // RTR, r1, r0
    } else {
        push_bits(&mut bits, &mut n, frame.id(), 11);
        push_bits(&mut bits, &mut n, 0, 3); // RTR, IDE, r0
    }
    push_bits(&mut bits, &mut n, data.len() as u32, 4);
    for &b in data {
        push_bits(&mut bits, &mut n, u32::from(b), 8);
    }
    let crc = crc15(&bits[..n]);
    push_bits(&mut bits, &mut n, u32::from(crc), 15);
    // Stuffing: after five equal bits, one of the opposite value (which counts towards the
    // next run).
    let mut stuffed = 0;
    let mut run = 0;
    let mut last = None;
    for &b in &bits[..n] {
        if Some(b) == last {
            run += 1;
        } else {
            run = 1;
            last = Some(b);
        }
        if run == 5 {
            stuffed += 1;
            last = Some(!b);
            run = 1;
        }
    }
    // CRC delimiter, ACK slot and delimiter, end of frame (7), interframe space (3).
    n as u32 + stuffed + 13
}

/// Frames and bits seen on a bus.
#[derive(Clone, Debug, Default)]
pub struct BusMeter {
    pub frames: u64,
    /// With each frame's actual stuff bits.
    pub wire_bits: u64,
    /// With worst-case stuffing, as the validator predicts.
    pub worst_case_bits: u64,
    pub first: Option<Micros>,
    pub last: Option<Micros>,
    /// Frames per (identifier, extended).
    pub per_id: Vec<(u32, bool, u64)>,
}

impl BusMeter {
    pub fn record(&mut self, frame: &Frame, time: Micros) {
        self.frames += 1;
        self.wire_bits += u64::from(wire_bits(frame));
        self.worst_case_bits += u64::from(frame_bits(frame.data().len() as u8, frame.is_extended()));
        self.first.get_or_insert(time);
        self.last = Some(time);
        let key = (frame.id(), frame.is_extended());
        match self.per_id.iter_mut().find(|(id, ext, _)| (*id, *ext) == key) {
            Some(entry) => entry.2 += 1,
            None => self.per_id.push((key.0, key.1, 1)),
        }
    }

    /// The measured load over `duration` seconds at `bitrate` bit/s: (actual stuffing,
    /// worst-case stuffing). `duration` is the time the bus was actually watched (a run
    /// stopped early is measured over what it ran, not what was asked); `None` over no time,
    /// where a load is not a number.
    pub fn load(&self, duration: f64, bitrate: f64) -> Option<(f64, f64)> {
        let capacity = duration * bitrate;
        (capacity.is_finite() && capacity > 0.0)
            .then(|| (self.wire_bits as f64 / capacity, self.worst_case_bits as f64 / capacity))
    }

    pub fn frames_of(&self, id: u32, extended: bool) -> u64 {
        self.per_id.iter().find(|(i, e, _)| (*i, *e) == (id, extended)).map_or(0, |x| x.2)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stuffing_lies_between_none_and_the_worst_case() {
        for (len, ext) in [(0usize, false), (1, false), (8, false), (8, true), (3, true)] {
            for fill in [0x00u8, 0xFF, 0x55, 0x0F] {
                let id = if ext { 0x1234567 } else { 0x181 };
                let f = Frame::new(id, ext, &vec![fill; len]).unwrap();
                let bits = wire_bits(&f);
                let nominal = if ext { 64 + 8 * len as u32 + 3 } else { 44 + 8 * len as u32 + 3 };
                assert!(bits >= nominal, "{f}: {bits} < {nominal}");
                assert!(bits <= frame_bits(len as u8, ext), "{f}: {bits} > worst case");
            }
        }
    }

    #[test]
    fn a_known_frame_has_its_known_stuff_bits() {
        // ID 0x000, DLC 0: SOF, 11 zero ID bits, RTR, IDE, r0 and DLC 0000 are 19 zeros; their
        // CRC is 0, so 34 zeros run from SOF to the CRC's end: a stuff bit after every five
        // (the stuff bit is a one and starts a run of its own), 6 in all.
        let f = Frame::new(0, false, &[]).unwrap();
        assert_eq!(crc15(&[false; 19]), 0);
        assert_eq!(wire_bits(&f), 34 + 6 + 13);
        // Alternating runs of four after a stuff bit are the worst case: 0x0F bytes come close.
        assert!(frame_bits(0, false) >= wire_bits(&f));
    }

    #[test]
    fn the_crc_matches_a_reference_value() {
        // 0x4599 is x^15+x^14+x^10+x^8+x^7+x^4+x^3+1: one bit 1 then fourteen zeros shifts the
        // polynomial out once: crc(1) = 0x4599.
        assert_eq!(crc15(&[true]), 0x4599);
    }
}
