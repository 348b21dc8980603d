//! The excavator controller compiler, as a user's crate sees it: the `no_std` core
//! (`excavator-control`: the `Machine` trait, parameters, the cylinder equations) and the
//! `machine!` macro that turns a spec into code for one machine:
//!
//! ```
//! excavator::machine!("../../machine-specs/pc05.yaml");
//!
//! # fn main() {
//! use excavator::{Machine, Vector3};
//! let d = Pc05.inertia_matrix(&Vector3::new(0.5, -1.5, -1.0));
//! assert!(d[(0, 0)] > 0.0 && d == d.transpose());
//! let mut controller = Controller::new(); // the paper's impedance controller, the spec's gains
//! # let _ = &mut controller;
//! # }
//! ```
//!
//! (a machine crate's `src/lib.rs` is that one line, under `#![no_std]`: see
//! `generated/pc05`). The path is relative to the invoking crate's `Cargo.toml`. The macro checks the spec as
//! `excavator check` does; every problem becomes a compile error on the string literal.
//! A generated crate depends on `excavator` and `nalgebra`; its generated tests, one a check
//! of `excavator_tests::self_tests`, need `excavator-tests` as a dev-dependency.

#![no_std]
#![cfg_attr(not(test), warn(clippy::unwrap_used, clippy::expect_used, clippy::panic))]

/// The floating-point functions of the core; generated code takes them from `__private`, and
/// nothing else of a machine crate's needs them from here.
#[doc(hidden)]
pub use excavator_control::math;
pub use excavator_control::*;
pub use excavator_macros::machine;

mod controller;

pub use controller::{CompiledGains, FromCompiledGains, GeneratedController};

/// What only generated code uses (the emitter's helpers); not an API.
#[doc(hidden)]
#[path = "private.rs"]
pub mod __private;
