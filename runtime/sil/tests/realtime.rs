//! The real-time loop on the virtual bus against the wall clock (a short run): every
//! sample runs and is measured. Timing is reported, not asserted (the machine running the
//! tests may be loaded).

mod common;

use excavator_can::realtime::End;
use excavator_can::record::Recorder;
use excavator_sil::realtime::run_both;
use excavator_sil::virtual_bus::VirtualBus;

#[test]
fn the_real_time_loop_runs_every_sample_and_measures_it() {
    let (mut pc, mut machine, task) = common::nodes();
    let bus = VirtualBus::new(256);
    bus.set_recorder(Recorder::new(None));
    let reference = |t: f64| task.reference(t).0;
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
