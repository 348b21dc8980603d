//! The seam between the control software and a CAN bus: send a frame, take the next
//! received one, never block. SocketCAN, the in-process virtual bus and a candump log
//! replay implement it.

use std::fmt;
use std::io;

use crate::frame::{Frame, Received};

/// Why a bus operation failed.
#[derive(Debug)]
pub enum BusError {
    /// The operating system's error (SocketCAN), with what was being done.
    Io { doing: &'static str, error: io::Error },
    /// The transmit queue is full: the frame was not sent.
    TransmitQueueFull,
    /// A frame that is not a classic data frame (remote, error or CAN FD), received and
    /// not used.
    NotADataFrame { id: u32, what: &'static str },
}

impl fmt::Display for BusError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            BusError::Io { doing, error } => write!(f, "{doing}: {error}"),
            BusError::TransmitQueueFull => write!(f, "the transmit queue is full; the frame was not sent"),
            BusError::NotADataFrame { id, what } => write!(f, "received a {what} (ID 0x{id:X}), not a data frame"),
        }
    }
}

impl std::error::Error for BusError {}

/// A CAN bus as one node sees it.
/// Frames taken from the bus per sample at most (a babbling node cannot stall the loop).
pub const MAX_FRAMES_PER_SAMPLE: usize = 256;

pub trait CanBus {
    /// Puts a frame on the bus (or in the transmit queue); never blocks.
    fn send(&mut self, frame: &Frame) -> Result<(), BusError>;
    /// The next frame received from the other nodes, if one is waiting; never blocks.
    fn recv(&mut self) -> Result<Option<Received>, BusError>;
}

impl<B: CanBus + ?Sized> CanBus for &mut B {
    fn send(&mut self, frame: &Frame) -> Result<(), BusError> {
        (**self).send(frame)
    }
    fn recv(&mut self) -> Result<Option<Received>, BusError> {
        (**self).recv()
    }
}
