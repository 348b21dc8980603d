//! The Komatsu PC05-7 of `machine-specs/pc05.yaml`: its kinematics, dynamics, cylinder maps,
//! hydraulics and CAN codec, generated at build time. `expanded.rs` beside this crate's
//! manifest is the expansion, for reading.

#![no_std]

excavator::machine!("../../machine-specs/pc05.yaml");
