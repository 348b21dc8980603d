//! Fault tests on the virtual bus: for each fault, no panic; the watchdog acts exactly
//! when it should (predicted from what the fault injector did) and not otherwise; the
//! valves are at zero from the sample in which it acts; and every event is in the log.

use excavator_can::codec::{Codec, DecodeError};
use excavator_can::frame::{Frame, Micros, micros};
use excavator_can::pc::{Cause, timeout_us};
use excavator_sil::builtin::{pc05_codec, pc05_spec};
use excavator_sil::faults::{FaultKind, FaultPlan, Rule};
use excavator_sil::sil::{self, Injection, SilOptions, SilRun};
use excavator_sil::virtual_bus::Fault;
use excavator_sim::scenario::Scenario;
use excavator_spec::ir::{Direction, MachineSpec};

const N: u32 = 5;
/// The controller sample, µs.
const T: Micros = 10_000;

fn spec() -> MachineSpec {
    pc05_spec().unwrap().spec
}

fn run(seconds: f64, options: SilOptions) -> SilRun {
    let spec = spec();
    let codec = pc05_codec(&spec.can).unwrap();
    let scenario = Scenario { duration: Some(seconds), ..Scenario::default() };
    sil::run(&pc05::Pc05, &spec, &scenario, &codec, SilOptions { timeout_samples: N, ..options }).unwrap()
}

fn sensor_ids(spec: &MachineSpec) -> Vec<u32> {
    spec.can.messages.iter().filter(|m| m.direction == Direction::Sensor).map(|m| m.id).collect()
}

fn plan(run: &SilRun) -> &FaultPlan {
    run.faults.as_ref().and_then(|f| f.as_any().downcast_ref::<FaultPlan>()).unwrap()
}

/// The valves are zero from the trip's own axis sample to the end, and the trip and its
/// cause are in the events.
fn assert_safe_from_trip(run: &SilRun, word: &str) {
    let trip = run.trip.as_ref().unwrap();
    assert_eq!(trip.cause.word(), word, "{:?}", trip.cause);
    let after: Vec<_> = run.samples.iter().filter(|s| micros(s.time) >= trip.time).collect();
    assert!(!after.is_empty());
    assert!(after.iter().all(|s| s.voltages == [0.0; 3]), "valves not at zero after the trip");
    assert_eq!(micros(after[0].time), trip.time, "the valves reach zero in the trip's own sample");
    let logged = run.events.of_kind("safe_state").collect::<Vec<_>>();
    assert_eq!(logged.len(), 1, "{logged:?}");
    assert_eq!(logged[0].time, trip.time);
    assert!(logged[0].detail.contains(word), "{}", logged[0].detail);
    assert!(run.events.of_kind("axis_watchdog").any(|e| e.time == trip.time && e.detail.contains("disabled")));
}

/// When the PC's watchdog should trip for silence, from the frames the injector let
/// through (and when).
fn predicted_silence_trip(run: &SilRun, spec: &MachineSpec) -> Option<Micros> {
    let plan = plan(run);
    let mut delivered: Vec<(Micros, u32)> = Vec::new();
    for &(t, f) in &plan.offered {
        match plan.records.iter().find(|r| r.time == t && r.frame == f).map(|r| r.result) {
            Some(Fault::Drop) => {}
            Some(Fault::Delay(d)) => delivered.push((t + d, f.id())),
            _ => delivered.push((t, f.id())),
        }
    }
    let end = micros(run.duration);
    let mut t = 0;
    while t < end {
        for m in spec.can.messages.iter().filter(|m| m.direction == Direction::Sensor) {
            let last =
                delivered.iter().filter(|(at, id)| *id == m.id && *at <= t).map(|(at, _)| *at).max().unwrap_or(0);
            if t - last > timeout_us(N, m.cycle_time.max(0.01)) {
                return Some(t);
            }
        }
        t += T;
    }
    None
}

#[test]
fn a_clean_run_never_trips() {
    let r = run(3.0, SilOptions::default());
    assert!(r.trip.is_none());
    assert_eq!((r.pc.bad_frames, r.pc.unknown_ids, r.machine.bad_frames, r.machine.safe_samples), (0, 0, 0, 0));
    assert!(r.events.of_kind("safe_state").next().is_none());
}

#[test]
fn dropping_a_fifth_of_the_sensor_frames_trips_exactly_when_n_in_a_row_are_lost() {
    let spec = spec();
    let mut outcomes = Vec::new();
    for seed in [1, 2, 3, 4] {
        let rules = vec![Rule::always(&sensor_ids(&spec), FaultKind::Drop { probability: 0.2 })];
        let r = run(4.0, SilOptions { faults: Some(Box::new(FaultPlan::new(rules, seed))), ..SilOptions::default() });
        let dropped = plan(&r).records.len();
        let offered = plan(&r).offered.iter().filter(|(_, f)| sensor_ids(&spec).contains(&f.id())).count();
        let share = dropped as f64 / offered as f64;
        assert!((0.17..0.23).contains(&share), "dropped {share}");
        let predicted = predicted_silence_trip(&r, &spec);
        assert_eq!(r.trip.as_ref().map(|t| t.time), predicted, "seed {seed}");
        if predicted.is_some() {
            assert_safe_from_trip(&r, "silent_sensor");
        } else {
            // The PC waits until it has heard every sensor (the e-stop message comes every
            // 100 ms, and may be lost at the start); once the valves follow the set-points,
            // they always do.
            let engaged: Vec<_> = r.samples.iter().skip_while(|s| s.hold.is_some()).collect();
            assert!(engaged.len() > r.samples.len() * 9 / 10);
            assert!(engaged.iter().all(|s| s.hold.is_none()));
        }
        assert_eq!(r.events.of_kind("fault").count(), dropped, "every drop is in the log");
        eprintln!("seed {seed}: {dropped} of {offered} sensor frames dropped, trip at {predicted:?} µs");
        outcomes.push(predicted.is_some());
    }
    // Both branches are exercised: some seeds lose N frames in a row, some do not.
    assert!(outcomes.contains(&true) && outcomes.contains(&false), "{outcomes:?}");
}

#[test]
fn silencing_one_sensor_trips_n_samples_later() {
    let spec = spec();
    let rules = vec![Rule::between(&[0x182], 2_000_000, Micros::MAX, FaultKind::Silence)];
    let r = run(3.0, SilOptions { faults: Some(Box::new(FaultPlan::new(rules, 1))), ..SilOptions::default() });
    // The last arm_status was at 1.990 s; N = 5 samples later is 2.040 s.
    assert_eq!(r.trip.as_ref().map(|t| t.time), Some(2_040_000));
    assert_eq!(predicted_silence_trip(&r, &spec), Some(2_040_000));
    assert!(
        matches!(&r.trip.as_ref().unwrap().cause, Cause::SilentSensor { message, samples: 5 } if message == "arm_status")
    );
    assert_safe_from_trip(&r, "silent_sensor");
}

#[test]
fn frames_delayed_by_two_samples_do_not_trip_the_watchdog() {
    let spec = spec();
    let window = (2_000_000, 2_500_000);
    let rules = vec![Rule::between(&sensor_ids(&spec), window.0, window.1, FaultKind::Delay { by: 2 * T })];
    let r = run(3.5, SilOptions { faults: Some(Box::new(FaultPlan::new(rules, 1))), ..SilOptions::default() });
    assert!(r.trip.is_none(), "{:?}", r.trip);
    assert_eq!(predicted_silence_trip(&r, &spec), None);
    assert_eq!(r.machine.safe_samples, 0);
    assert_eq!(r.events.of_kind("fault").count(), plan(&r).records.len());
    assert!(plan(&r).records.len() >= 50 * 4);
    // The arm keeps following its reference through the half second of stale data.
    let clean = run(3.5, SilOptions::default());
    let worst = r.samples.iter().zip(&clean.samples).map(|(a, b)| (a.tip - b.tip).norm()).fold(0.0, f64::max);
    assert!(worst < 0.02, "the delay moved the tip {worst} m from the clean run");
    eprintln!("the delay moved the tip at most {:.2} mm from the clean run", worst * 1e3);
}

#[test]
fn delayed_set_points_do_not_trip_the_axis_watchdog() {
    let spec = spec();
    let commands: Vec<u32> =
        spec.can.messages.iter().filter(|m| m.direction == Direction::Command).map(|m| m.id).collect();
    let rules = vec![Rule::between(&commands, 2_000_000, 2_300_000, FaultKind::Delay { by: 2 * T })];
    let r = run(3.0, SilOptions { faults: Some(Box::new(FaultPlan::new(rules, 1))), ..SilOptions::default() });
    assert!(r.trip.is_none());
    assert_eq!(r.machine.safe_samples, 0);
}

#[test]
fn flipped_bits_trip_the_watchdog_at_the_first_frame_that_does_not_decode() {
    let spec = spec();
    let codec = pc05_codec(&spec.can).unwrap();
    for seed in [1, 7] {
        let rules = vec![Rule::always(&sensor_ids(&spec), FaultKind::FlipBit { probability: 0.03 })];
        let r = run(4.0, SilOptions { faults: Some(Box::new(FaultPlan::new(rules, seed))), ..SilOptions::default() });
        let flips = &plan(&r).records;
        let corrupted = |rec: &excavator_sil::faults::FaultRecord| match rec.result {
            Fault::Replace(f) => Some(f),
            _ => None,
        };
        // What the PC must act on: a frame that does not decode, or one that decodes to an
        // e-stop (a flipped stop bit cannot be told from a real one).
        let first_bad = flips.iter().find(|rec| corrupted(rec).is_some_and(|f| codec.decode(&f).is_err()));
        let first_stop = flips.iter().find(|rec| {
            corrupted(rec).is_some_and(|f| f.id() == 0x080 && codec.decode(&f).is_ok_and(|d| d.values[0] != 0.0))
        });
        let expected = [first_bad, first_stop].into_iter().flatten().map(|rec| rec.time).min();
        assert!(expected.is_some(), "seed {seed}: no flip the watchdog must see");
        assert_eq!(r.trip.as_ref().map(|t| t.time), expected, "seed {seed}");
        let undetectable = flips.iter().filter(|rec| expected.is_some_and(|t| rec.time < t)).count();
        assert!(undetectable > 0, "some flips decode to plausible values and cannot be detected");
        let word = if first_bad.map(|b| b.time) == expected { "bad_frame" } else { "emergency_stop" };
        assert_safe_from_trip(&r, word);
        assert_eq!(r.events.of_kind("fault").count(), flips.len());
        let undecodable = flips.iter().filter(|rec| corrupted(rec).is_some_and(|f| codec.decode(&f).is_err())).count();
        assert_eq!(r.pc.bad_frames, undecodable as u64, "every undecodable frame is counted");
        let cause = r.trip.as_ref().map(|t| format!("{:?}", t.cause));
        eprintln!("seed {seed}: {} flips, {undetectable} before the trip at {expected:?} µs: {cause:?}", flips.len());
    }
}

#[test]
fn a_wrong_length_trips_the_watchdog_and_is_never_used() {
    let rules = vec![Rule::between(&[0x183], 2_500_000, 2_500_001, FaultKind::Length { bytes: 7 })];
    let r = run(3.0, SilOptions { faults: Some(Box::new(FaultPlan::new(rules, 1))), ..SilOptions::default() });
    assert_eq!(r.trip.as_ref().map(|t| t.time), Some(2_500_000));
    assert!(
        matches!(&r.trip.as_ref().unwrap().cause, Cause::BadFrame(m) if m.contains("expected 8 data bytes, got 7"))
    );
    assert_eq!(r.pc.bad_frames, 1);
    assert_safe_from_trip(&r, "bad_frame");
}

#[test]
fn a_wrong_length_command_is_counted_by_the_machine_and_not_used() {
    let rules = vec![Rule::between(&[0x202], 2_500_000, 2_500_001, FaultKind::Length { bytes: 3 })];
    let r = run(3.0, SilOptions { faults: Some(Box::new(FaultPlan::new(rules, 1))), ..SilOptions::default() });
    assert!(r.trip.is_none());
    assert_eq!(r.machine.bad_frames, 1);
    assert_eq!(r.machine.safe_samples, 0, "one lost set-point is within the axis watchdog's N");
    assert!(r.events.of_kind("bad_frame").any(|e| e.time == 2_500_000 && e.detail.contains("not used")));
}

#[test]
fn out_of_range_values_trip_the_watchdog() {
    // boom_angle raw 0x7FFF = 3.2767 rad, outside [-3, 3] rad.
    let bad = Frame::new(0x181, false, &[0xFF, 0x7F, 0, 0, 0, 0, 0, 0]).unwrap();
    let r =
        run(3.0, SilOptions { injections: vec![Injection { time: 2_200_000, frame: bad }], ..SilOptions::default() });
    assert_eq!(r.trip.as_ref().map(|t| t.time), Some(2_200_000));
    assert!(matches!(&r.trip.as_ref().unwrap().cause, Cause::BadFrame(m) if m.contains("boom_angle")));
    assert_safe_from_trip(&r, "bad_frame");
}

#[test]
fn unknown_identifiers_are_counted_and_ignored() {
    let frames = [
        Frame::new(0x555, false, &[1, 2, 3]).unwrap(),
        Frame::new(0x18FF_0001, true, &[0; 8]).unwrap(),
        // The ID of a status message but extended: another message entirely.
        Frame::new(0x181, true, &[0; 8]).unwrap(),
    ];
    let injections =
        frames.iter().enumerate().map(|(i, &frame)| Injection { time: 2_000_000 + i as u64 * 10_000, frame }).collect();
    let r = run(3.0, SilOptions { injections, ..SilOptions::default() });
    assert!(r.trip.is_none());
    assert_eq!((r.pc.unknown_ids, r.machine.unknown_ids), (3, 3));
    assert_eq!(r.events.of_kind("unknown_id").count(), 6);
    assert_eq!(r.events.of_kind("injected").count(), 3);
    assert_eq!(r.machine.safe_samples, 0);
}

#[test]
fn an_emergency_stop_frame_stops_both_ends_in_its_sample() {
    let estop = Frame::new(0x080, false, &[1]).unwrap();
    let r =
        run(3.0, SilOptions { injections: vec![Injection { time: 2_345_000, frame: estop }], ..SilOptions::default() });
    // Sent between controller samples: the axis controllers zero the valves at once, the
    // PC clears the enable at its next sample.
    assert!(r.valves_zero_from(2_345_000).is_some_and(|s| micros(s.time) == 2_345_000));
    assert!(r.samples.iter().filter(|s| micros(s.time) >= 2_345_000).all(|s| s.voltages == [0.0; 3]));
    assert_eq!(r.trip.as_ref().map(|t| (t.time, t.cause.clone())), Some((2_350_000, Cause::EmergencyStop)));
    assert!(r.events.of_kind("emergency_stop").count() >= 2);
}

#[test]
fn the_machines_own_estop_button_reaches_the_pc() {
    let r = run(3.0, SilOptions { estop_at: Some(2_345_000), ..SilOptions::default() });
    assert!(r.samples.iter().filter(|s| micros(s.time) >= 2_345_000).all(|s| s.voltages == [0.0; 3]));
    assert_eq!(r.trip.as_ref().map(|t| (t.time, t.cause.clone())), Some((2_350_000, Cause::EmergencyStop)));
}

#[test]
fn sigint_puts_the_machine_in_the_safe_state_within_one_sample() {
    let r = run(3.0, SilOptions { interrupt_at: Some(2_000_000), ..SilOptions::default() });
    assert_eq!(r.trip.as_ref().map(|t| t.time), Some(2_000_000));
    assert_safe_from_trip(&r, "interrupted");
}

#[test]
fn a_nan_in_the_reference_puts_the_machine_in_the_safe_state() {
    let hook = |t: f64, mut r: excavator_control::TipReference| {
        if t >= 2.5 {
            r.pose[1] = f64::NAN;
        }
        r
    };
    let r = run(3.0, SilOptions { reference_hook: Some(Box::new(hook)), ..SilOptions::default() });
    assert_eq!(r.trip.as_ref().map(|t| t.time), Some(2_500_000));
    assert_safe_from_trip(&r, "not_a_number");
}

#[test]
fn a_decode_error_is_never_an_unknown_id_for_a_known_message() {
    // Guards the predicate the flip test relies on.
    let spec = spec();
    let codec = pc05_codec(&spec.can).unwrap();
    let f = Frame::new(0x181, false, &[0; 7]).unwrap();
    assert!(matches!(codec.decode(&f), Err(DecodeError::WrongLength { .. })));
}

/// Class 8 (summaries never mislead) of issue 18: the least N `minimum_timeout_samples`
/// derives from the cycle times holds a clean run, and one less trips every run (which is
/// why the command line refuses it).
#[test]
fn summaries_the_least_timeout_holds_and_one_less_always_trips() {
    let spec = spec();
    let codec = pc05_codec(&spec.can).unwrap();
    let (least, why) = excavator_can::pc::minimum_timeout_samples(&spec.can, spec.controller.sample_time);
    assert_eq!(least, 2, "{why}");
    assert!(why.contains("emergency_stop (cycle 100 ms)"), "{why}");
    let scenario = Scenario { duration: Some(2.0), ..Scenario::default() };
    for (n, trips) in [(least, false), (least - 1, true)] {
        let options = SilOptions { timeout_samples: n, ..SilOptions::default() };
        let run = sil::run(&pc05::Pc05, &spec, &scenario, &codec, options).unwrap();
        assert_eq!(run.trip.is_some(), trips, "N = {n}: {:?}", run.trip);
    }
}
