//! The real-time loop on the virtual bus against the wall clock (a short run): every
//! sample runs and is measured. Timing is reported, not asserted (the machine running the
//! tests may be loaded).

use excavator_can::builtin::{Pc05Codec, pc05_spec};
use excavator_can::machine::MachineNode;
use excavator_can::pc::{AnyLaw, PcConfig, PcNode};
use excavator_can::realtime::{End, run_both};
use excavator_can::record::Recorder;
use excavator_can::virtual_bus::VirtualBus;
use excavator_sim::scenario::{Scenario, prepare};

#[test]
fn the_real_time_loop_runs_every_sample_and_measures_it() {
    let spec = pc05_spec().unwrap().spec;
    let scenario = Scenario::default();
    let p = prepare(&pc05::Pc05, &spec, &scenario).unwrap();
    let codec = Pc05Codec::new(&spec.can);
    let law = AnyLaw::new(scenario.controller, &p.gains).unwrap();
    let mut pc = PcNode::new(pc05::Pc05, law, &p.gains, codec.clone(), PcConfig::default()).unwrap();
    let mut machine =
        MachineNode::new(p.plant, scenario.sensors, 1, pc05::Pc05, &p.gains, codec, 5, Some(p.task.clone())).unwrap();
    let bus = VirtualBus::new(256);
    bus.set_recorder(Recorder::new(None));
    let reference = |t: f64| p.task.reference(t).0;
    let (pc_timing, tick, end) = run_both(&mut pc, &mut machine, &bus, &reference, 0.2);
    assert_eq!(end, End::Done);
    assert_eq!((pc_timing.samples, tick.samples), (20, 200));
    assert_eq!((pc_timing.lateness.count, pc_timing.compute.count, tick.compute.count), (20, 20, 200));
    assert!(pc.trip().is_none(), "{:?}", pc.trip());
    let frames = bus.take_recorder().map_or(0, |r| r.meter.frames);
    // 20 controller samples of 5 sensor frames (the e-stop every 10th) and 4 commands.
    assert_eq!(frames, 20 * 4 + 2 + 20 * 4);
    eprintln!("{}\n{}", pc_timing.report("controller"), tick.report("axis sample"));
}
