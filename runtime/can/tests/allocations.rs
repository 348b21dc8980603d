//! The bus loop allocates nothing per frame: once running, an axis sample of the machine
//! node, a controller sample of the PC, the virtual bus, the codec and the log writer make
//! no heap allocation.

use excavator_can::builtin::{Pc05Codec, pc05_spec};
use excavator_can::candump::CandumpWriter;
use excavator_can::machine::MachineNode;
use excavator_can::pc::{AnyLaw, PcConfig, PcNode};
use excavator_can::record::Recorder;
use excavator_can::virtual_bus::VirtualBus;
use excavator_sim::scenario::{Scenario, prepare};
use excavator_tests::allocations::{Counting, allocations};

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn the_sil_loop_does_not_allocate() {
    let spec = pc05_spec().unwrap().spec;
    let scenario = Scenario::default();
    let p = prepare(&pc05::Pc05, &spec, &scenario).unwrap();
    let codec = Pc05Codec::new(&spec.can);
    let law = AnyLaw::new(scenario.controller, &p.gains).unwrap();
    let mut pc = PcNode::new(pc05::Pc05, law, &p.gains, codec.clone(), PcConfig::default()).unwrap();
    let mut machine =
        MachineNode::new(p.plant, scenario.sensors, 1, pc05::Pc05, &p.gains, codec, 5, Some(p.task.clone())).unwrap();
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
            pc.step(now, &p.task.reference(now as f64 * 1e-6).0, &mut pc_end);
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
