//! What can go wrong between a CAN frame and a generated message type.

use core::fmt;

/// Why a frame does not decode, or a message does not encode.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum CanError {
    /// The frame has the wrong number of data bytes.
    WrongLength { message: &'static str, expected: usize, got: usize },
    /// A signal's value lies outside its declared range (or is not a number), SI units.
    OutOfRange { message: &'static str, signal: &'static str, value: f64, min: f64, max: f64 },
    /// No message of the layout has this identifier.
    UnknownId { id: u32, extended: bool },
}

impl fmt::Display for CanError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            CanError::WrongLength { message, expected, got } => {
                write!(f, "{message}: expected {expected} data bytes, got {got}")
            }
            CanError::OutOfRange { message, signal, value, min, max } => {
                write!(f, "{message}.{signal}: {value} is outside the declared range [{min}, {max}]")
            }
            CanError::UnknownId { id, extended } => {
                write!(f, "no message has the {} ID 0x{id:X}", if extended { "extended" } else { "standard" })
            }
        }
    }
}

impl core::error::Error for CanError {}
