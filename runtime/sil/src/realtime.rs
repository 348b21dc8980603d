//! The virtual machine's real-time loops, on `excavator-can`'s clock and measures: alone on
//! a bus (`sim-machine`), or beside the PC on the in-process bus on one thread (`run --can
//! virtual`).

use std::time::{Duration, Instant};

use excavator_can::bus::CanBus;
use excavator_can::codec::Codec;
use excavator_can::pc::PcNode;
use excavator_can::realtime::{End, SAFE_STATE_SAMPLES, Timing, epoch_us, wait_until};
use excavator_can::stop::StopFlag;
use excavator_control::{Machine, TipReference};

use crate::machine::MachineNode;
use crate::virtual_bus::VirtualBus;

/// The virtual machine alone: every axis sample, sense then actuate. A signal on `stop`
/// holds every valve at zero ([`MachineNode::stop`]) and ends the loop
/// [`SAFE_STATE_SAMPLES`] axis samples later, so that the status frames of the still plant
/// have gone out.
pub fn run_machine<P: Machine, A: Machine, C: Codec, B: CanBus>(
    machine: &mut MachineNode<P, A, C>,
    bus: &mut B,
    duration: f64,
    stop: &StopFlag,
) -> (Timing, End) {
    let ta = machine.axis_sample_time().max(1);
    let period = Duration::from_micros(ta);
    let mut timing = Timing { period_us: ta, ..Timing::default() };
    let start = Instant::now();
    let n = (duration * 1e6 / ta as f64).round() as u64;
    let mut stopped_for = 0;
    for k in 0..n {
        if let Some(signal) = stop.raised() {
            let why = format!("interrupted ({})", signal.name());
            if stopped_for == 0 {
                machine.stop(epoch_us(), &why);
            }
            stopped_for += 1;
            if stopped_for > SAFE_STATE_SAMPLES {
                return (timing, End::Stopped(why));
            }
        }
        let deadline = start + period * k as u32;
        timing.lateness.record(wait_until(deadline));
        let began = Instant::now();
        let now = epoch_us();
        machine.sense(now, bus);
        if let Err(e) = machine.actuate(now, bus) {
            return (timing, End::Failed(format!("the plant stopped: {e}")));
        }
        timing.compute.record(began.elapsed());
        timing.samples += 1;
        if Instant::now() > deadline + period {
            timing.misses += 1;
        }
    }
    (timing, End::Done)
}

/// Both on the virtual bus, in real time on one thread: each axis sample the machine
/// senses, the PC runs when due, the machine actuates. The bus clock is the schedule
/// (start + k·T_a, µs since the epoch); the PC's own timing is measured separately.
pub fn run_both<MP: Machine, P: Machine, A: Machine, C: Codec>(
    pc: &mut PcNode<MP, C>,
    machine: &mut MachineNode<P, A, C>,
    bus: &VirtualBus,
    reference: &dyn Fn(f64) -> TipReference,
    duration: f64,
) -> (Timing, Timing, End) {
    let mut pc_end = bus.endpoint();
    let mut machine_end = bus.endpoint();
    let ta = machine.axis_sample_time().max(1);
    let outer = ((pc.sample_time() * 1e6 / ta as f64).round() as u64).max(1);
    let period = Duration::from_micros(ta);
    let mut tick = Timing { period_us: ta, ..Timing::default() };
    let mut pc_timing = Timing { period_us: ta * outer, ..Timing::default() };
    let start = Instant::now();
    let epoch = epoch_us();
    let n = (duration * 1e6 / ta as f64).round() as u64;
    let mut safe_for = 0;
    for k in 0..n {
        let deadline = start + period * k as u32;
        let late = wait_until(deadline);
        tick.lateness.record(late);
        let began = Instant::now();
        let now = epoch + k * ta;
        bus.set_time(now);
        machine.sense(now, &mut machine_end);
        if k.is_multiple_of(outer) {
            pc_timing.lateness.record(late);
            let t = Instant::now();
            pc.step(now, &reference(k as f64 * ta as f64 * 1e-6), &mut pc_end);
            pc_timing.compute.record(t.elapsed());
            pc_timing.samples += 1;
            if Instant::now() > deadline + period * outer as u32 {
                pc_timing.misses += 1;
            }
            if pc.trip().is_some() {
                safe_for += 1;
                if safe_for > SAFE_STATE_SAMPLES {
                    let cause = pc.trip().map(|t| t.cause.to_string()).unwrap_or_default();
                    return (pc_timing, tick, End::Stopped(cause));
                }
            }
        }
        if let Err(e) = machine.actuate(now, &mut machine_end) {
            return (pc_timing, tick, End::Failed(format!("the plant stopped: {e}")));
        }
        tick.compute.record(began.elapsed());
        tick.samples += 1;
        if Instant::now() > deadline + period {
            tick.misses += 1;
        }
    }
    (pc_timing, tick, End::Done)
}
