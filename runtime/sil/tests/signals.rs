//! Signals and the safe state in the virtual machine's loops and in SIL: a stop request
//! (SIGINT, SIGTERM, SIGHUP) holds the valves at zero and ends the run through the safe
//! state; events stream to their sink as they happen, memory holds a bounded number.

mod common;

use std::io::{self, Write};
use std::sync::{Arc, Mutex};

use excavator_can::frame::Frame;
use excavator_can::realtime::{End, SAFE_STATE_SAMPLES};
use excavator_can::record::{EventSink, MEMORY_EVENTS};
use excavator_can::stop::{Signal, StopFlag};
use excavator_sil::builtin::{pc05_codec, pc05_spec};
use excavator_sil::realtime::run_machine;
use excavator_sil::sil::{self, Injection, SilOptions, SilRun};
use excavator_sil::virtual_bus::VirtualBus;
use excavator_sim::scenario::Scenario;

/// A file stand-in the test reads while the sink holds it.
#[derive(Clone, Default)]
struct Shared(Arc<Mutex<Vec<u8>>>);

impl Write for Shared {
    fn write(&mut self, data: &[u8]) -> io::Result<usize> {
        self.0.lock().map_err(|_| io::Error::other("poisoned"))?.extend_from_slice(data);
        Ok(data.len())
    }
    fn flush(&mut self) -> io::Result<()> {
        Ok(())
    }
}

impl Shared {
    fn text(&self) -> String {
        String::from_utf8_lossy(&self.0.lock().unwrap()).into_owned()
    }
}

fn sil_run(seconds: f64, options: SilOptions) -> SilRun {
    let spec = pc05_spec().unwrap().spec;
    let codec = pc05_codec(&spec.can).unwrap();
    let scenario = Scenario { duration: Some(seconds), ..Scenario::default() };
    sil::run(&pc05::Pc05, &spec, &scenario, &codec, options).unwrap()
}

#[test]
fn signals_the_virtual_machine_alone_holds_its_valves_at_zero_and_stops() {
    for signal in Signal::ALL {
        let (_, mut machine, _) = common::nodes();
        let bus = VirtualBus::new(256);
        let mut end = bus.endpoint();
        let stop = StopFlag::default();
        stop.raise(signal);
        let (timing, why) = run_machine(&mut machine, &mut end, 5.0, &stop);
        assert_eq!(why, End::Stopped(format!("interrupted ({})", signal.name())));
        assert_eq!(timing.samples, SAFE_STATE_SAMPLES, "it ends a few samples after the request");
        assert_eq!(machine.counters.safe_samples, timing.samples, "every sample had its valves at zero");
        assert!(machine.events.of_kind("stopped").any(|e| e.detail.contains(signal.name())));
        assert!(machine.events.of_kind("axis_watchdog").any(|e| e.detail == "valves held at zero (stopped)"));
    }
}

#[test]
fn signals_sil_ends_through_the_safe_state_and_streams_its_events() {
    let file = Shared::default();
    let stop = StopFlag::default();
    stop.raise(Signal::Terminate);
    let options =
        SilOptions { stop: Some(stop), events: Some(EventSink::new(Box::new(file.clone()))), ..SilOptions::default() };
    let r = sil_run(10.0, options);
    assert_eq!(r.stopped_by, Some(Signal::Terminate));
    assert_eq!(r.trip.as_ref().map(|t| t.cause.to_string()), Some("interrupted (SIGTERM)".into()));
    assert!(r.samples.len() < 1000, "{} axis samples: the run did not end early", r.samples.len());
    assert!(r.samples.iter().all(|s| s.voltages == [0.0; 3]), "the valves moved after the request");
    let text = file.text();
    assert!(text.contains("pc safe_state: interrupted (SIGTERM) (interrupted); axis enable cleared"), "{text}");
    assert_eq!(text.lines().count(), r.events.events.len(), "the sink has every event, the memory too here");
}

#[test]
fn signals_a_bus_full_of_unknown_frames_costs_disk_not_memory() {
    let file = Shared::default();
    let unknown = Frame::new(0x555, false, &[1, 2, 3]).unwrap();
    // More unknown frames than memory keeps, at most what a sample's receive takes.
    let injections: Vec<Injection> =
        (0..(MEMORY_EVENTS as u64 + 500)).map(|k| Injection { time: 100_000 + k * 1_000, frame: unknown }).collect();
    let n = injections.len();
    let options = SilOptions {
        injections,
        events: Some(EventSink::new(Box::new(file.clone()))),
        queue_capacity: 1 << 16,
        ..SilOptions::default()
    };
    let r = sil_run(6.0, options);
    assert_eq!(r.pc.unknown_ids + r.machine.unknown_ids, 2 * n as u64);
    let in_memory = r.events.of_kind("unknown_id").count();
    assert!(in_memory <= 2 * MEMORY_EVENTS, "{in_memory} unknown-ID events in memory");
    assert!(r.events.not_kept > 0);
    let on_disk = file.text().lines().filter(|l| l.contains(" unknown_id: ")).count();
    assert_eq!(on_disk, 2 * n, "every unknown frame of both nodes is in the events file");
}
