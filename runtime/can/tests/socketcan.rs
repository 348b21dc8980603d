//! SocketCAN on a virtual CAN interface (`vcan0`, or the one named by `EXCAVATOR_VCAN`).
//! These tests need a kernel with AF_CAN and a vcan interface (`ip link add dev vcan0 type
//! vcan && ip link set up vcan0`); where there is none they print why they were skipped
//! and pass.

use std::io::Write;

use excavator_can::bus::CanBus;
use excavator_can::frame::Frame;
use excavator_can::socketcan_bus::SocketCanBus;

fn interface() -> String {
    std::env::var("EXCAVATOR_VCAN").unwrap_or_else(|_| "vcan0".into())
}

/// Two sockets on the interface, or why not.
fn open_pair() -> Result<(SocketCanBus, SocketCanBus), String> {
    let iface = interface();
    let a = SocketCanBus::open(&iface).map_err(|e| format!("{iface}: {e}"))?;
    let b = SocketCanBus::open(&iface).map_err(|e| format!("{iface}: {e}"))?;
    Ok((a, b))
}

#[test]
fn an_unknown_interface_is_a_clear_error() {
    let e = SocketCanBus::open("no-such-can9").err().map(|e| e.to_string()).unwrap_or_default();
    assert!(e.starts_with("opening the CAN interface: "), "{e}");
}

#[test]
fn frames_cross_a_vcan_interface_with_kernel_timestamps() {
    let (mut a, mut b) = match open_pair() {
        Ok(p) => p,
        Err(why) => {
            // Straight to the process's stderr, past the test harness's capture, so that the
            // skip shows in every test run's output.
            let _ = writeln!(
                std::io::stderr(),
                "SKIPPED frames_cross_a_vcan_interface_with_kernel_timestamps: no vcan interface ({why})"
            );
            return;
        }
    };
    assert_eq!(b.recv().unwrap(), None, "non-blocking: nothing waiting");
    let frames =
        [Frame::new(0x181, false, &[1, 2, 3, 4, 5, 6, 7, 8]).unwrap(), Frame::new(0x18FF_0001, true, &[9]).unwrap()];
    for f in &frames {
        a.send(f).unwrap();
    }
    let start = std::time::Instant::now();
    let mut got = Vec::new();
    while got.len() < frames.len() && start.elapsed().as_secs() < 2 {
        if let Some(r) = b.recv().unwrap() {
            got.push(r);
        }
    }
    assert_eq!(got.iter().map(|r| r.frame).collect::<Vec<_>>(), frames);
    let now = std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).unwrap().as_micros() as u64;
    assert!(got.iter().all(|r| r.time <= now && now - r.time < 5_000_000), "kernel timestamps are recent");
}
