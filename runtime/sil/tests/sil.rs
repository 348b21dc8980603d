//! Software in the loop against the in-process simulation: the PC and the virtual machine
//! exchange only CAN frames, and the digging run matches `excavator simulate`'s to within
//! what the CAN scalings' quantisation moves it.

use excavator_can::candump::parse_log;
use excavator_can::codec::{Codec, LayoutCodec};
use excavator_model::ReferenceModel;
use excavator_sil::builtin::{pc05_codec, pc05_spec};
use excavator_sil::sil::{self, SilOptions, SilRun};
use excavator_sim::run::Recording;
use excavator_sim::scenario::{Scenario, simulate};

/// (max, RMS) of the tip's distance between the two runs in the x–z plane, m.
fn tip_difference(sil: &SilRun, rec: &Recording) -> (f64, f64) {
    let d: Vec<f64> =
        sil.samples.iter().zip(&rec.samples).map(|(a, b)| (a.tip - b.tip).fixed_rows::<2>(0).norm()).collect();
    let max = d.iter().copied().fold(0.0, f64::max);
    (max, (d.iter().map(|x| x * x).sum::<f64>() / d.len() as f64).sqrt())
}

#[test]
fn a_sil_dig_matches_the_in_process_run_to_the_quantisation() {
    let spec = pc05_spec().unwrap().spec;
    let codec = pc05_codec(&spec.can).unwrap();
    let scenario = Scenario::default();
    let sil = sil::run(&pc05::Pc05, &spec, &scenario, &codec, SilOptions::default()).unwrap();
    let rec = simulate(&pc05::Pc05, &spec, &scenario, |_| {}).unwrap();
    assert_eq!(sil.samples.len(), rec.samples.len());
    assert!(sil.trip.is_none() && sil.plant_error.is_none());
    assert_eq!(sil.pc.samples, 1200);
    assert_eq!((sil.pc.bad_frames, sil.pc.unknown_ids, sil.pc.clamped, sil.machine.clamped), (0, 0, 0, 0));
    // What the bus does not carry: the valves' saturation, which the in-process cascade
    // feeds back to the outer law's anti-windup. On this run the valves never saturate, so
    // the two exchange the same information.
    assert!(rec.samples.iter().all(|s| !s.valve_saturated.iter().any(|x| *x)));

    let (max, rms) = tip_difference(&sil, &rec);
    // The scalings: 1e-4 rad per joint angle (0.33 mm at the PC05's 3.3 m reach), 2 N of
    // ram force, 1e-4 m/s of piston velocity, 1e-5 m of position set-point. A change of the
    // sensor noise's seed alone moves the tip by more (see the next test).
    assert!(max < 3e-3 && rms < 1e-3, "tip differs by {max} m (max), {rms} m (RMS)");
    eprintln!("SIL vs in-process: tip max {:.3} mm, RMS {:.3} mm", max * 1e3, rms * 1e3);
}

#[test]
fn the_sil_difference_is_below_the_sensor_noise_effect() {
    let spec = pc05_spec().unwrap().spec;
    let codec = pc05_codec(&spec.can).unwrap();
    let scenario = Scenario { duration: Some(6.0), ..Scenario::default() };
    let sil = sil::run(&pc05::Pc05, &spec, &scenario, &codec, SilOptions::default()).unwrap();
    let rec = simulate(&pc05::Pc05, &spec, &scenario, |_| {}).unwrap();
    let other_seed = simulate(&pc05::Pc05, &spec, &Scenario { seed: 2, ..scenario.clone() }, |_| {}).unwrap();
    let (sil_max, sil_rms) = tip_difference(&sil, &rec);
    let noise: Vec<f64> =
        rec.samples.iter().zip(&other_seed.samples).map(|(a, b)| (a.tip - b.tip).fixed_rows::<2>(0).norm()).collect();
    let noise_rms = (noise.iter().map(|x| x * x).sum::<f64>() / noise.len() as f64).sqrt();
    assert!(sil_rms < noise_rms, "SIL {sil_rms} m RMS vs another noise seed {noise_rms} m");
    eprintln!(
        "SIL max {:.3} mm RMS {:.3} mm; another seed RMS {:.3} mm",
        sil_max * 1e3,
        sil_rms * 1e3,
        noise_rms * 1e3
    );
}

#[test]
fn the_layout_codec_runs_the_same_sil_as_the_generated_one() {
    // `--spec` runs on the reference model and the layout codec; with the generated
    // machine and its codec swapped for them, the run is the same to rounding.
    let spec = pc05_spec().unwrap().spec;
    let scenario = Scenario { duration: Some(3.0), ..Scenario::default() };
    let generated =
        sil::run(&pc05::Pc05, &spec, &scenario, &pc05_codec(&spec.can).unwrap(), SilOptions::default()).unwrap();
    let runtime = sil::run(&pc05::Pc05, &spec, &scenario, &LayoutCodec::new(&spec.can), SilOptions::default()).unwrap();
    assert_eq!(generated.samples, runtime.samples, "the two codecs give the same frames");
    let reference = ReferenceModel::new(&spec);
    let model = sil::run(&reference, &spec, &scenario, &LayoutCodec::new(&spec.can), SilOptions::default()).unwrap();
    let worst = generated.samples.iter().zip(&model.samples).map(|(a, b)| (a.tip - b.tip).norm()).fold(0.0, f64::max);
    assert!(worst < 5e-3, "reference model vs generated code: {worst} m");
}

#[test]
fn the_bus_load_measured_is_the_validators_prediction() {
    let spec = pc05_spec().unwrap().spec;
    let codec = LayoutCodec::new(&spec.can);
    let scenario = Scenario { duration: Some(2.0), ..Scenario::default() };
    let run = sil::run(&pc05::Pc05, &spec, &scenario, &codec, SilOptions::default()).unwrap();
    let (actual, worst) = run.measured_load().unwrap();
    // Every message at its cycle time, with worst-case stuffing, is the prediction.
    assert!((worst - run.predicted_load).abs() < 1e-9, "{worst} vs {}", run.predicted_load);
    // Real payloads need fewer stuff bits.
    assert!(actual < worst && actual > 0.8 * worst, "{actual}");
    for m in &spec.can.messages {
        let expected = (2.0 / m.cycle_time).round() as u64;
        assert_eq!(run.meter.frames_of(m.id, m.extended), expected, "{}", m.name);
    }
}

/// A writer tests can read back.
#[derive(Clone)]
struct SharedBuf(std::rc::Rc<std::cell::RefCell<Vec<u8>>>);

impl std::io::Write for SharedBuf {
    fn write(&mut self, b: &[u8]) -> std::io::Result<usize> {
        self.0.borrow_mut().extend_from_slice(b);
        Ok(b.len())
    }
    fn flush(&mut self) -> std::io::Result<()> {
        Ok(())
    }
}

#[test]
fn the_candump_log_has_every_frame_and_reads_back_with_socketcans_parser() {
    let spec = pc05_spec().unwrap().spec;
    let codec = pc05_codec(&spec.can).unwrap();
    let scenario = Scenario { duration: Some(1.0), ..Scenario::default() };
    let buf = SharedBuf(Default::default());
    let options = SilOptions { log: Some(Box::new(buf.clone())), interface: "vcan0".into(), ..SilOptions::default() };
    let run = sil::run(&pc05::Pc05, &spec, &scenario, &codec, options).unwrap();
    let text = String::from_utf8(buf.0.borrow().clone()).unwrap();
    let (records, errors) = parse_log(&text);
    assert!(errors.is_empty());
    assert_eq!(records.len() as u64, run.meter.frames);
    assert_eq!(records[0].time, 0);
    assert!(records.iter().all(|r| codec.decode(&r.frame).is_ok()));
    #[cfg(target_os = "linux")]
    {
        let mut reader = socketcan::dump::Reader::from_reader(text.as_bytes());
        let mut n = 0;
        while let Some(rec) = reader.next_record().unwrap() {
            let ours = &records[n];
            assert_eq!(rec.t_us, ours.time);
            assert_eq!(rec.device, "vcan0");
            use socketcan::EmbeddedFrame;
            assert_eq!(rec.frame.data(), ours.frame.data());
            n += 1;
        }
        assert_eq!(n, records.len());
    }
}
