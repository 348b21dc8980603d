//! Software in the loop for the CAN runtime: everything that puts a simulated machine on
//! the other side of the bus from the deployable controller (`excavator-can`).
//!
//! - [`machine::MachineNode`]: the plant simulator and the axis controllers, answering as
//!   the machine would, with their own watchdog.
//! - [`virtual_bus::VirtualBus`]: an in-process bus of fixed capacity, with [`faults`]
//!   injected into it.
//! - [`sil`]: the PC node and the machine node on the virtual bus in simulated time;
//!   [`realtime`]: the machine node against the wall clock, alone or beside the PC;
//!   [`session`]: the real-time session of `run` and `sim-machine` around those loops.
//! - [`builtin`]: the built-in PC05's generated codec behind `excavator-can`'s `Codec`.

#![cfg_attr(not(test), warn(clippy::unwrap_used, clippy::expect_used, clippy::panic))]

pub mod builtin;
pub mod faults;
pub mod machine;
pub mod realtime;
pub mod session;
pub mod sil;
pub mod virtual_bus;
