//! The CAN runtime of the excavator controller compiler: the PC's software of the paper's
//! machine (§5.1, §5.3), which commanded the axis controllers over a 250 kbit/s bus every
//! 10 ms, for any machine the compiler knows.
//!
//! - [`bus::CanBus`], the seam, and its implementations: [`socketcan_bus::SocketCanBus`],
//!   [`virtual_bus::VirtualBus`] (in-process, fixed capacity, fault injection), and
//!   [`candump`] logs (writer and replay).
//! - [`codec::Codec`]: the spec's layout as frames ⇄ SI values, generated
//!   ([`builtin`]) or from the IR ([`codec::LayoutCodec`]); [`dbc`] writes it as a DBC file.
//! - [`pc::PcNode`] (the controller: the arm controller of `excavator-control` and the
//!   watchdog) and [`machine::MachineNode`] (the plant simulator and the axis controllers,
//!   answering as the machine would, with their own watchdog).
//! - [`sil`]: both on the virtual bus in simulated time; [`realtime`]: one or both against
//!   the wall clock, with deadline misses and jitter measured.

#![cfg_attr(not(test), warn(clippy::unwrap_used, clippy::expect_used, clippy::panic))]

pub mod builtin;
pub mod bus;
pub mod candump;
pub mod codec;
pub mod dbc;
pub mod faults;
pub mod frame;
pub mod machine;
pub mod meter;
pub mod pc;
pub mod realtime;
pub mod record;
pub mod roles;
pub mod sil;
pub mod socketcan_bus;
pub mod virtual_bus;
