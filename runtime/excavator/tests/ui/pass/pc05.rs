//! The PC05 spec compiles, outside the workspace's own crates, into a type that implements
//! the `Machine` trait and a CAN codec. (That it builds under `#![no_std]` is the `pc05`
//! crate's job: a binary would need a panic handler.)

excavator::machine!("../../machine-specs/pc05.yaml");

use excavator::{Machine, Vector3};

fn main() {
    let q = Vector3::new(0.5, -1.5, -1.0);
    let x = Pc05.tip_pose(&q);
    assert!(Pc05.inverse_kinematics(&x).is_ok());
    assert!(can::BoomSetpoint::decode(&[0; 8]).is_ok());
}
