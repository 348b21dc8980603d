//! The `no_std` core of the excavator controller compiler.
//!
//! [`Machine`] is what a machine is to the controllers, the simulator and the tests: its
//! kinematics, dynamics and cylinder geometry as functions of the joint angles, and its
//! constants. Two kinds of types implement it: the reference model (built from a spec at
//! run time, for checks, the plant simulator and as the test oracle), and the zero-sized
//! types the `excavator::machine!` macro generates for each machine (fast, unrolled).
//!
//! Everything here is fixed-size and allocation-free. Notation and equation numbers are
//! those of Ha, Nguyen, Rye & Durrant-Whyte (2000); frames and signs are those of
//! `docs/conventions.md`.

#![no_std]
#![cfg_attr(not(test), warn(clippy::unwrap_used, clippy::expect_used, clippy::panic))]

pub mod arm;
pub mod arm_controller;
pub mod axis;
pub mod can;
pub mod cascade;
pub mod contact_observer;
pub mod cylinder_control;
pub mod gains;
pub mod hybrid;
pub mod hydraulics;
pub mod impedance;
pub mod machine;
pub mod math;
pub mod observer;
pub mod parameters;
pub mod payload;
pub mod position;
pub mod weight_tare;

pub use arm::{ArmState, Flags, JointCommand, TipReference};
pub use cascade::{
    Cascade, ControllerKind, HybridCascade, ImpedanceCascade, OuterLaw, Output, PositionCascade, Sensors,
};
pub use gains::{
    ControllerGains, HybridGains, HydraulicGains, ImpedanceGains, ObserverGains, PositionGains, WeightTareGains,
};
pub use machine::{CartesianDynamics, KinematicsError, Machine, Terms};
pub use nalgebra::{Matrix3, Vector3};
pub use parameters::{CylinderParameters, HydraulicParameters, Parameters};
