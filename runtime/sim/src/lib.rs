//! The plant simulator of the excavator controller compiler: the arm as rigid bodies
//! (from the reference model, possibly of a perturbed spec), three electrohydraulic
//! cylinders, soil and sensors; and the paper's experiments run end to end against any
//! controller of the control crate.

#![cfg_attr(not(test), warn(clippy::unwrap_used, clippy::expect_used, clippy::panic))]

pub mod identification;
pub mod plant;
pub mod plant_spec;
pub mod report;
pub mod rng;
pub mod run;
pub mod scenario;
pub mod sensors;
pub mod soil;
pub mod tasks;
