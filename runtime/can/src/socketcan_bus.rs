//! SocketCAN (Linux): classic frames on a raw CAN socket, non-blocking, with the kernel's
//! receive timestamps. On other systems [`SocketCanBus::open`] reports that SocketCAN is
//! not available.

use crate::bus::{BusError, CanBus};
use crate::frame::{Frame, Received};

#[cfg(target_os = "linux")]
mod imp {
    use std::io;
    use std::time::UNIX_EPOCH;

    use socketcan::{CanFrame, CanSocket, EmbeddedFrame, ExtendedId, Id, Socket, SocketOptions, StandardId};

    use super::*;

    pub struct SocketCanBus {
        socket: CanSocket,
        interface: String,
    }

    impl SocketCanBus {
        pub fn open(interface: &str) -> Result<SocketCanBus, BusError> {
            let socket = CanSocket::open(interface)
                .map_err(|error| BusError::Io { doing: "opening the CAN interface", error })?;
            socket
                .set_nonblocking(true)
                .map_err(|error| BusError::Io { doing: "making the socket non-blocking", error })?;
            socket
                .set_recv_timestamp(true)
                .map_err(|error| BusError::Io { doing: "asking for kernel receive timestamps", error })?;
            Ok(SocketCanBus { socket, interface: interface.to_owned() })
        }

        pub fn interface(&self) -> &str {
            &self.interface
        }
    }

    fn to_socketcan(frame: &Frame) -> Option<CanFrame> {
        let id: Id = if frame.is_extended() {
            Id::Extended(ExtendedId::new(frame.id())?)
        } else {
            Id::Standard(StandardId::new(u16::try_from(frame.id()).ok()?)?)
        };
        CanFrame::new(id, frame.data())
    }

    impl CanBus for SocketCanBus {
        fn send(&mut self, frame: &Frame) -> Result<(), BusError> {
            let f = to_socketcan(frame).ok_or(BusError::NotADataFrame { id: frame.id(), what: "malformed frame" })?;
            match self.socket.write_frame(&f) {
                Ok(()) => Ok(()),
                Err(e) if e.kind() == io::ErrorKind::WouldBlock => Err(BusError::TransmitQueueFull),
                Err(error) => Err(BusError::Io { doing: "sending a frame", error }),
            }
        }

        fn recv(&mut self) -> Result<Option<Received>, BusError> {
            match self.socket.read_frame_with_timestamp() {
                Ok((f, at)) => {
                    let time = at.duration_since(UNIX_EPOCH).map_or(0, |d| d.as_micros() as u64);
                    let id = match f.id() {
                        Id::Standard(s) => u32::from(s.as_raw()),
                        Id::Extended(e) => e.as_raw(),
                    };
                    match f {
                        CanFrame::Data(_) => {
                            let frame = Frame::new(id, f.is_extended(), f.data())
                                .map_err(|_| BusError::NotADataFrame { id, what: "malformed frame" })?;
                            Ok(Some(Received { frame, time }))
                        }
                        CanFrame::Remote(_) => Err(BusError::NotADataFrame { id, what: "remote frame" }),
                        CanFrame::Error(_) => Err(BusError::NotADataFrame { id, what: "error frame" }),
                    }
                }
                Err(e) if e.kind() == io::ErrorKind::WouldBlock => Ok(None),
                Err(error) => Err(BusError::Io { doing: "receiving a frame", error }),
            }
        }
    }
}

#[cfg(not(target_os = "linux"))]
mod imp {
    use super::*;

    pub struct SocketCanBus {
        never: std::convert::Infallible,
    }

    impl SocketCanBus {
        pub fn open(_interface: &str) -> Result<SocketCanBus, BusError> {
            Err(BusError::Io {
                doing: "opening the CAN interface",
                error: std::io::Error::new(std::io::ErrorKind::Unsupported, "SocketCAN exists on Linux only"),
            })
        }

        pub fn interface(&self) -> &str {
            match self.never {}
        }
    }

    impl CanBus for SocketCanBus {
        fn send(&mut self, _: &Frame) -> Result<(), BusError> {
            match self.never {}
        }
        fn recv(&mut self) -> Result<Option<Received>, BusError> {
            match self.never {}
        }
    }
}

pub use imp::SocketCanBus;
