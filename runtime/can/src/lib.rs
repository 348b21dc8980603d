//! The CAN runtime of the excavator controller compiler: the PC's software of the paper's
//! machine (§5.1, §5.3), which commanded the axis controllers over a 250 kbit/s bus every
//! 10 ms, for any machine the compiler knows.
//!
//! This is the deployable part: it links no simulator and no plotting. The virtual machine,
//! the in-process bus, fault injection and software in the loop are `excavator-sil`.
//!
//! - [`bus::CanBus`], the seam, and its implementation [`socketcan_bus::SocketCanBus`], and
//!   [`candump`] logs (writer and replay); [`replay`] decodes a log back into signals;
//!   [`lines`] reads line-oriented input with every line bounded.
//! - [`codec::Codec`]: the spec's layout as frames ⇄ SI values ([`codec::LayoutCodec`] from
//!   the IR); [`dbc`] writes it as a DBC file.
//! - [`pc::PcNode`]: the controller (the arm controller of `excavator-control` and the
//!   watchdog); [`realtime::run_pc`] runs it against the wall clock, with deadline misses
//!   and jitter measured.

#![cfg_attr(not(test), warn(clippy::unwrap_used, clippy::expect_used, clippy::panic))]

pub mod bus;
pub mod candump;
pub mod codec;
pub mod dbc;
pub mod frame;
pub mod lines;
pub mod meter;
pub mod pc;
pub mod realtime;
pub mod record;
pub mod replay;
pub mod roles;
pub mod socketcan_bus;
pub mod stop;
pub mod whole_lines;
