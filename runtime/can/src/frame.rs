//! A classic CAN data frame (standard or extended identifier, 0–8 data bytes) and time on
//! the bus in microseconds.

use std::fmt;

/// Time on a bus, µs: since the Unix epoch for SocketCAN (kernel timestamps), since the
/// start of the run for the virtual bus (simulated time).
pub type Micros = u64;

/// The largest standard (11-bit) identifier.
pub const MAX_STANDARD_ID: u32 = 0x7FF;
/// The largest extended (29-bit) identifier.
pub const MAX_EXTENDED_ID: u32 = 0x1FFF_FFFF;

/// A classic CAN data frame.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Frame {
    id: u32,
    extended: bool,
    len: u8,
    data: [u8; 8],
}

/// Why bytes do not make a classic data frame.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FrameError {
    IdTooLarge { id: u32, extended: bool },
    TooLong { len: usize },
}

impl fmt::Display for FrameError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            FrameError::IdTooLarge { id, extended: false } => {
                write!(f, "the standard identifier 0x{id:X} exceeds 0x7FF (11 bits)")
            }
            FrameError::IdTooLarge { id, extended: true } => {
                write!(f, "the extended identifier 0x{id:X} exceeds 0x1FFFFFFF (29 bits)")
            }
            FrameError::TooLong { len } => write!(f, "{len} data bytes: a classic CAN frame carries at most 8"),
        }
    }
}

impl std::error::Error for FrameError {}

impl Frame {
    pub fn new(id: u32, extended: bool, data: &[u8]) -> Result<Frame, FrameError> {
        let max = if extended { MAX_EXTENDED_ID } else { MAX_STANDARD_ID };
        if id > max {
            return Err(FrameError::IdTooLarge { id, extended });
        }
        if data.len() > 8 {
            return Err(FrameError::TooLong { len: data.len() });
        }
        let mut bytes = [0u8; 8];
        bytes[..data.len()].copy_from_slice(data);
        Ok(Frame { id, extended, len: data.len() as u8, data: bytes })
    }

    pub fn id(&self) -> u32 {
        self.id
    }

    pub fn is_extended(&self) -> bool {
        self.extended
    }

    /// The data bytes (as many as the DLC says).
    pub fn data(&self) -> &[u8] {
        &self.data[..usize::from(self.len)]
    }

    /// The frame with its payload replaced (same identifier).
    pub fn with_data(&self, data: &[u8]) -> Result<Frame, FrameError> {
        Frame::new(self.id, self.extended, data)
    }
}

/// can-utils' notation: `181#0011223344556677`, extended identifiers with 8 hex digits.
impl fmt::Display for Frame {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.extended {
            write!(f, "{:08X}#", self.id)?;
        } else {
            write!(f, "{:03X}#", self.id)?;
        }
        for b in self.data() {
            write!(f, "{b:02X}")?;
        }
        Ok(())
    }
}

/// A frame and when it was on the bus.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Received {
    pub frame: Frame,
    pub time: Micros,
}

/// `sec.usec` with six fractional digits, as candump writes it.
pub struct Timestamp(pub Micros);

impl fmt::Display for Timestamp {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}.{:06}", self.0 / 1_000_000, self.0 % 1_000_000)
    }
}

/// Seconds as microseconds, rounded; negative and non-finite times are 0.
pub fn micros(seconds: f64) -> Micros {
    if seconds.is_finite() && seconds > 0.0 { (seconds * 1e6).round() as Micros } else { 0 }
}

/// Microseconds as seconds.
pub fn seconds(t: Micros) -> f64 {
    t as f64 * 1e-6
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frames_print_as_candump_does() {
        let f = Frame::new(0x181, false, &[0x01, 0xAB]).unwrap();
        assert_eq!(f.to_string(), "181#01AB");
        let e = Frame::new(0x0CF0_0400, true, &[]).unwrap();
        assert_eq!(e.to_string(), "0CF00400#");
        assert_eq!(Timestamp(1_700_000_000_010_000).to_string(), "1700000000.010000");
    }

    #[test]
    fn bad_frames_are_errors() {
        assert_eq!(Frame::new(0x800, false, &[]), Err(FrameError::IdTooLarge { id: 0x800, extended: false }));
        assert_eq!(Frame::new(0x2000_0000, true, &[]), Err(FrameError::IdTooLarge { id: 0x2000_0000, extended: true }));
        assert_eq!(Frame::new(1, false, &[0; 9]), Err(FrameError::TooLong { len: 9 }));
        assert!(Frame::new(0x7FF, false, &[0; 8]).is_ok());
    }
}
