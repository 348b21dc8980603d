//! Nothing this crate exports allocates — the generated functions (on good input and on the
//! error paths), the CAN codec and the controllers — under a counting global allocator; the
//! tests are `excavator_tests::generated_allocation_tests!`, the same for every machine, and
//! one more on the PC05's named messages with values, their quantisation and their errors.

use excavator_tests::allocations::allocations;
use pc05::can::{self, ArmStatus, AxisCommand, BoomSetpoint, BoomStatus, BucketStatus, EmergencyStop, RodPressures};

excavator_tests::generated_allocation_tests! { pc05, Pc05 }

#[test]
fn the_named_can_messages_encode_and_decode_without_allocating() {
    let (n, ok) = allocations(|| {
        let mut ok = 0;
        for _ in 0..100 {
            let commands = BoomSetpoint {
                boom_position_setpoint: 0.15,
                boom_velocity_setpoint: -0.2,
                boom_acceleration_setpoint: 0.5,
                boom_force_setpoint: 12_000.0,
            };
            let data = commands.encode();
            ok += usize::from(data.is_ok());
            // The round trip is exact up to the scaling's quantum.
            ok += usize::from(data.and_then(|d| BoomSetpoint::decode(&d)).is_ok_and(|back| {
                (back.boom_position_setpoint - commands.boom_position_setpoint).abs() <= 1e-5
                    && (back.boom_velocity_setpoint - commands.boom_velocity_setpoint).abs() <= 1e-4
                    && (back.boom_acceleration_setpoint - commands.boom_acceleration_setpoint).abs() <= 1e-3
                    && (back.boom_force_setpoint - commands.boom_force_setpoint).abs() <= 2.0
            }));
            ok += usize::from(BoomSetpoint { boom_force_setpoint: f64::NAN, ..commands }.encode().is_err());
            ok += usize::from(BoomStatus::decode(&[0; 3]).is_err());
            ok += usize::from(ArmStatus::decode(&[0; 8]).is_ok() && BucketStatus::decode(&[0; 8]).is_ok());
            ok += usize::from(RodPressures::decode(&[0; 8]).is_ok() && EmergencyStop::decode(&[1]).is_ok());
            ok += usize::from(AxisCommand { enable: 1.0 }.encode().is_ok());
            ok += usize::from(can::decode(0x7ff, false, &[]).is_err());
            ok += usize::from(can::Message::EmergencyStop(EmergencyStop { stop: 1.0 }).encode().is_ok());
        }
        ok
    });
    assert_eq!(n, 0, "the generated CAN codec allocated {n} times");
    assert_eq!(ok, 900);
}
