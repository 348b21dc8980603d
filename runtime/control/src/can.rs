//! A machine's CAN layout as the compiler generates it: what can go wrong between a frame
//! and a message ([`CanError`]), and the messages addressed by their index in the spec's order
//! ([`MessageSet`]), so that a runtime can take any generated layout without an adapter
//! written per machine.

use core::fmt;

/// Why a frame does not decode, or a message does not encode.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum CanError {
    /// The frame has the wrong number of data bytes.
    WrongLength {
        message: &'static str,
        expected: usize,
        got: usize,
    },
    /// A signal's value lies outside its declared range (or is not a number), SI units.
    OutOfRange {
        message: &'static str,
        signal: &'static str,
        value: f64,
        min: f64,
        max: f64,
    },
    /// No message of the layout has this identifier.
    UnknownId {
        id: u32,
        extended: bool,
    },
    /// Values for a message by index: no message has that index, or the values are not one
    /// per signal.
    NoSuchMessage {
        index: usize,
    },
    WrongCount {
        message: &'static str,
        expected: usize,
        got: usize,
    },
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
            CanError::NoSuchMessage { index } => write!(f, "the layout has no message {index}"),
            CanError::WrongCount { message, expected, got } => {
                write!(f, "{message}: expected {expected} signal values, got {got}")
            }
        }
    }
}

impl core::error::Error for CanError {}

/// One message of a generated layout.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MessageInfo {
    pub name: &'static str,
    pub id: u32,
    pub extended: bool,
    /// Data bytes.
    pub length: usize,
    /// The signals' names, in the spec's order (the order of values below).
    pub signals: &'static [&'static str],
}

/// A machine's generated CAN layout, every message by its index in the spec's order and
/// its signals' values in SI in the spec's order: what `excavator-can`'s codec runs on.
pub trait MessageSet {
    const MESSAGES: &'static [MessageInfo];

    /// Decodes the frame `id`, `extended`, `data` into `values` (at least as long as the
    /// message's signals); the message's index.
    fn decode_values(id: u32, extended: bool, data: &[u8], values: &mut [f64]) -> Result<usize, CanError>;

    /// Encodes message `index` from one value per signal into `data`; the number of bytes.
    fn encode_values(index: usize, values: &[f64], data: &mut [u8; 8]) -> Result<usize, CanError>;
}

/// A generated machine type's layout.
pub trait CanMachine {
    type Messages: MessageSet;
}
