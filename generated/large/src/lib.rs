//! The machine of `machine-specs/large.yaml` (Large): its kinematics, dynamics, cylinder
//! maps, hydraulics and CAN codec, generated at build time. `expanded.rs` beside this
//! crate's manifest is the expansion, for reading; `Large::DESCRIPTION` says what it is.

#![no_std]

excavator::machine!("../../machine-specs/large.yaml");
