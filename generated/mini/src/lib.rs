//! The machine of `machine-specs/mini.yaml` (Mini): its kinematics, dynamics, cylinder
//! maps, hydraulics and CAN codec, generated at build time. `expanded.rs` beside this
//! crate's manifest is the expansion, for reading; `Mini::DESCRIPTION` says what it is.

#![no_std]

excavator::machine!("../../machine-specs/mini.yaml");
