//! The bus loop allocates nothing per frame: once running, an axis sample of the machine
//! node, a controller sample of the PC, the virtual bus, the codec and the log writer make
//! no heap allocation.

mod common;

use excavator_can::candump::CandumpWriter;
use excavator_can::record::Recorder;
use excavator_sil::virtual_bus::VirtualBus;
use excavator_tests::allocations::{Counting, allocations};

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn the_sil_loop_does_not_allocate() {
    let (mut pc, mut machine, task) = common::nodes();
    let bus = VirtualBus::new(64);
    let (mut pc_end, mut machine_end) = (bus.endpoint(), bus.endpoint());
    let log: Box<dyn std::io::Write> = Box::new(std::io::BufWriter::new(std::io::sink()));
    bus.set_recorder(Recorder::new(Some(CandumpWriter::new(log, "virtual"))));
    let ta = machine.axis_sample_time();
    let mut step = |k: u64| {
        let now = k * ta;
        bus.set_time(now);
        machine.sense(now, &mut machine_end);
        if k.is_multiple_of(10) {
            pc.step(now, &task.reference(now as f64 * 1e-6).0, &mut pc_end);
        }
        machine.actuate(now, &mut machine_end).unwrap()
    };
    // Warm up: the first frame of each identifier enters the bus meter's table.
    for k in 0..200 {
        step(k);
    }
    let (n, _) = allocations(|| (200..2200).map(&mut step).last());
    assert_eq!(n, 0, "2000 axis samples (200 controller samples, 1000 frames) allocated {n} times");
}
