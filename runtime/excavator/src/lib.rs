//! The excavator controller compiler, as a user's crate sees it: the `no_std` core
//! (`excavator-control`: the `Machine` trait, parameters, the cylinder equations) and the
//! `machine!` macro that turns a spec into code for one machine:
//!
//! ```ignore
//! #![no_std]
//! excavator::machine!("../../machine-specs/pc05.yaml");
//! ```
//!
//! The path is relative to the invoking crate's `Cargo.toml`. The macro checks the spec as
//! `excavator check` does; every problem becomes a compile error on the string literal.
//! A generated crate depends on `excavator` and `nalgebra`; its generated tests also need
//! `excavator-model` and `excavator-spec` as dev-dependencies.

#![no_std]
#![cfg_attr(not(test), warn(clippy::unwrap_used, clippy::expect_used, clippy::panic))]

pub use excavator_control::*;
pub use excavator_macros::machine;

pub mod can;
pub mod support;
