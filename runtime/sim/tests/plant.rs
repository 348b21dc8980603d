//! The plant simulator on its own and in closed loop: reproducibility, energy bookkeeping,
//! abuse, and the integrator's convergence.

use std::path::Path;

use excavator_control::{Machine, Vector3};
use excavator_model::ReferenceModel;
use excavator_sim::plant::{Plant, PlantConfig};
use excavator_sim::run::{ControllerKind, run};
use excavator_sim::scenario::{self, Scenario};
use excavator_sim::soil::{self, Ground};
use excavator_spec::ir::MachineSpec;

fn pc05() -> MachineSpec {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../machine-specs/pc05.yaml");
    excavator_spec::load(&path, "machine-specs/pc05.yaml").unwrap_or_else(|d| panic!("{d}")).spec
}

fn finite_and_bounded(plant: &Plant<ReferenceModel>) {
    let h = plant.parameters.hydraulics;
    assert!(plant.state.q.iter().chain(plant.state.qd.iter()).all(|x| x.is_finite()), "{:?}", plant.state);
    for p in plant.state.p1.iter().chain(&plant.state.p2) {
        assert!((h.tank_pressure..=h.relief_pressure).contains(p), "pressure {p} Pa outside tank..relief");
    }
}

#[test]
fn a_run_is_reproducible_bit_for_bit_for_a_seed() {
    let spec = pc05();
    let model = ReferenceModel::new(&spec);
    let s = Scenario { duration: Some(4.0), ..Scenario::default() };
    let a = scenario::simulate(&model, &spec, &s, |_| {}).unwrap_or_else(|e| panic!("{e}"));
    let b = scenario::simulate(&model, &spec, &s, |_| {}).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(a.samples.len(), 4000);
    assert!(a.samples == b.samples, "two runs with seed 1 differ");
    let c = scenario::simulate(&model, &spec, &Scenario { seed: 2, ..s }, |_| {}).unwrap_or_else(|e| panic!("{e}"));
    assert!(a.samples != c.samples, "the seed does not reach the sensor noise");
}

/// On a free motion (no soil) every joule drawn from the supply is accounted for: the
/// valves' throttling, leakage, the oil's compression and the work on the pistons; and the
/// pistons' work goes into kinetic and potential energy, friction and the end stops.
#[test]
fn energy_is_accounted_for_on_a_free_motion() {
    let spec = pc05();
    let model = ReferenceModel::new(&spec);
    let s = Scenario { task: "free".into(), soil: None, ..Scenario::default() };
    let mut p = scenario::prepare(&model, &spec, &s).unwrap_or_else(|e| panic!("{e}"));
    let (oil0, kinetic0) = (p.plant.oil_energy(), p.plant.kinetic_energy());
    run(&model, &mut p.controller, &mut p.plant, &p.task, &s.sensors, &p.gains, p.duration, s.seed, |_| {})
        .unwrap_or_else(|e| panic!("{e}"));
    let e = p.plant.energy;
    let drawn = e.supply - e.tank;
    assert!(drawn > 1e3, "the motion took only {drawn} J");
    let oil = p.plant.oil_energy() - oil0;
    let hydraulic = drawn - (e.throttling + e.leakage + e.piston + oil - e.compressibility + e.clamps);
    let mechanical = e.piston - (p.plant.kinetic_energy() - kinetic0 + e.potential + e.friction + e.end_stops);
    eprintln!(
        "drawn {drawn:.1} J: throttling {:.1}, leakage {:.3}, piston {:.1}, Δoil {oil:.2}, compressibility {:.2}, \
         clamps {:.2}; residuals hydraulic {hydraulic:.3} J, mechanical {mechanical:.3} J",
        e.throttling, e.leakage, e.piston, e.compressibility, e.clamps
    );
    assert!(hydraulic.abs() < 1e-3 * drawn, "hydraulic residual {hydraulic} J of {drawn} J");
    assert!(mechanical.abs() < 1e-2 * e.piston.abs(), "mechanical residual {mechanical} J of {} J", e.piston);
}

fn at_rest(spec: &MachineSpec) -> Plant<ReferenceModel> {
    let model = ReferenceModel::new(spec);
    let p = model.parameters();
    let mid = Vector3::from_fn(|i, _| 0.5 * (p.joint_lower[i] + p.joint_upper[i]));
    let step = Plant::stable_step(&model, &[mid]);
    Plant::at_rest(model, PlantConfig { step, ..PlantConfig::default() }, mid).unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn full_valve_voltage_into_the_end_stops_stays_finite() {
    let spec = pc05();
    for u in [10.0, -10.0] {
        let mut plant = at_rest(&spec);
        for _ in 0..3000 {
            plant.advance(&[u; 3], 1e-3).unwrap_or_else(|e| panic!("u = {u} V: {e}"));
        }
        finite_and_bounded(&plant);
        let y = plant.cylinder_positions();
        for (i, c) in plant.parameters.cylinders.iter().enumerate() {
            // Pushed against a stop as stiff as the oil column, the piston goes only
            // millimetres past the end of its stroke.
            assert!(y[i] > -5e-3 && y[i] < c.stroke + 5e-3, "u = {u} V: cylinder {i} at {} m", y[i]);
            let at_stop = if u > 0.0 { c.stroke - y[i] } else { y[i] };
            assert!(at_stop < 0.01, "u = {u} V: cylinder {i} did not reach its end stop ({} m)", y[i]);
        }
    }
}

#[test]
fn a_buried_bucket_stays_finite() {
    let spec = pc05();
    let mut plant = at_rest(&spec);
    // The ground a metre above the tip, in clay, the valves driving the bucket deeper.
    plant.ground = Ground::flat(plant.tip()[1] + 1.0);
    plant.soil = soil::preset("clay");
    plant.bucket = Some(excavator_sim::plant::BucketGeometry {
        width: 0.3,
        capacity: 0.025,
        payload_offset: [0.0; 2],
        tip_angle: 0.0,
    });
    for k in 0..3000 {
        let u = if k % 1000 < 500 { [10.0, -10.0, 10.0] } else { [-10.0, 10.0, -10.0] };
        plant.advance(&u, 1e-3).unwrap_or_else(|e| panic!("{e}"));
    }
    finite_and_bounded(&plant);
    assert!(plant.contact().depth > 0.5, "the bucket is not buried: {:?}", plant.contact());
}

/// The dump phase empties a bucket out of the soil (a full load per second) and leaves a
/// buried one full.
#[test]
fn only_a_bucket_out_of_the_soil_empties() {
    let spec = pc05();
    let mut plant = at_rest(&spec);
    plant.soil = soil::preset("sandy-loam");
    let bucket =
        excavator_sim::plant::BucketGeometry { width: 0.3, capacity: 0.025, payload_offset: [0.0; 2], tip_angle: 0.0 };
    plant.bucket = Some(bucket);
    let full = bucket.capacity * plant.soil.map_or(0.0, |s| s.density);
    // Buried: the ground a metre above the tip.
    plant.ground = Ground::flat(plant.tip()[1] + 1.0);
    plant.state.payload = full;
    plant.advance(&[0.0; 3], 1e-3).unwrap_or_else(|e| panic!("{e}"));
    assert!(plant.contact().depth > 0.5);
    let before = plant.state.payload;
    plant.dump(0.5);
    assert_eq!(plant.state.payload, before, "a buried bucket lost its load");
    // In the air: the ground a metre below the tip.
    plant.ground = Ground::flat(plant.tip()[1] - 1.0);
    plant.advance(&[0.0; 3], 1e-3).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(plant.contact().depth, 0.0);
    plant.dump(0.5);
    assert!((plant.state.payload - (before - 0.5 * full)).abs() < 1e-9, "{} left of {before}", plant.state.payload);
    plant.dump(1.0);
    assert_eq!(plant.state.payload, 0.0);
}

#[test]
fn a_supply_pressure_drop_to_zero_in_closed_loop_stays_finite() {
    let spec = pc05();
    let model = ReferenceModel::new(&spec);
    let s = Scenario { controller: ControllerKind::Impedance, duration: Some(3.0), ..Scenario::default() };
    let mut p = scenario::prepare(&model, &spec, &s).unwrap_or_else(|e| panic!("{e}"));
    run(&model, &mut p.controller, &mut p.plant, &p.task, &s.sensors, &p.gains, 3.0, 1, |_| {})
        .unwrap_or_else(|e| panic!("{e}"));
    p.plant.supply_pressure = 0.0;
    let rec = run(&model, &mut p.controller, &mut p.plant, &p.task, &s.sensors, &p.gains, 3.0, 2, |_| {})
        .unwrap_or_else(|e| panic!("{e}"));
    finite_and_bounded(&p.plant);
    assert!(rec.samples.iter().all(|x| x.valve_voltages.iter().all(|u| u.is_finite())));
    // Without supply the arm cannot hold itself up: the cylinders drain and it sinks.
    let last = rec.samples.last().map(|x| x.joint_angles).unwrap_or_default();
    assert!(last[0] < rec.samples[0].joint_angles[0], "the boom did not sink without supply pressure");
}

/// The integrator converges at least at first order: each halving of the step takes a
/// quarter or more of the error away (against a run at a sixteenth of the step, the
/// rigid-body terms held for the default period in all of them), on an open-loop motion
/// that swings all three cylinders; and holding the terms for that period, evaluated at its
/// midpoint, adds less error than the step makes.
#[test]
fn the_integrator_converges_when_the_step_is_halved() {
    let spec = pc05();
    let motion_refreshed = |step: f64, rigid_body_period: f64| {
        let mut plant = at_rest(&spec);
        plant.config.step = step;
        plant.config.rigid_body_period = rigid_body_period;
        for k in 0..1500 {
            let t = k as f64 * 1e-3;
            let u = [0, 1, 2].map(|i| 3.0 * (std::f64::consts::TAU * 0.8 * t + i as f64).sin());
            plant.advance(&u, 1e-3).unwrap_or_else(|e| panic!("{e}"));
        }
        (plant.state.q, plant.state.p1[1])
    };
    let period = PlantConfig::default().rigid_body_period;
    let motion = |step: f64| motion_refreshed(step, period);
    // The step of the default run, as `advance` divides the 1 ms sample into whole steps.
    let model = ReferenceModel::new(&spec);
    let h =
        scenario::prepare(&model, &spec, &Scenario::default()).unwrap_or_else(|e| panic!("{e}")).plant.steps_in(1e-3).1;
    let (q_ref, p_ref) = motion(h / 16.0);
    let errors: Vec<(f64, f64)> = [1.0, 2.0, 4.0]
        .iter()
        .map(|d| {
            let (q, p) = motion(h / d);
            ((q - q_ref).norm(), (p - p_ref).abs())
        })
        .collect();
    eprintln!("step h, h/2, h/4 (h = {h} s): |Δθ| and |ΔP₁| of the arm against h/16: {errors:?}");
    // At least first order in both: each halving takes a quarter of the error or more
    // away (the angles, whose error at the default step also has a second-order part from
    // the spool's mean position, converge faster at first).
    for w in errors.windows(2) {
        let (angle, pressure) = (w[1].0 / w[0].0, w[1].1 / w[0].1);
        assert!((0.05..0.75).contains(&angle), "halving the step changed the angle error by {angle}: {errors:?}");
        assert!(
            (0.05..0.75).contains(&pressure),
            "halving the step changed the pressure error by {pressure}: {errors:?}"
        );
    }
    assert!(errors[0].0 < 1e-4, "at the default step the angles are off by {} rad", errors[0].0);
    // The rigid-body terms held for their period: the default step and period against
    // h/16 with the terms refreshed every step.
    let (q_fine, p_fine) = motion_refreshed(h / 16.0, h / 16.0);
    let (q, p) = motion(h);
    let (held, held_pressure) = ((q - q_fine).norm(), (p - p_fine).abs());
    eprintln!("held for {period} s: |Δθ| {held:e} rad, |ΔP₁| {held_pressure} Pa against h/16 refreshed every step");
    assert!(
        held < 2.0 * errors[0].0,
        "with the terms held for {period} s the angles are off by {held} rad: {errors:?}"
    );
}

/// A recording that could not be allocated would abort the process: a run longer than
/// `MAX_RECORDING_BYTES` holds is refused with the reason before it starts, one just inside
/// it fits; and a run too short to take one axis sample is refused when it is prepared.
#[test]
fn a_run_too_long_to_record_is_refused_with_the_reason() {
    let spec = pc05();
    let model = ReferenceModel::new(&spec);
    let limit = (scenario::MAX_RECORDING_BYTES / std::mem::size_of::<excavator_sim::run::Sample>()) as f64 * 1e-3;
    assert!(scenario::recording_fits::<excavator_sim::run::Sample>(limit.floor(), 1e-3).is_ok());
    let outside = Scenario { duration: Some(limit.ceil()), ..Scenario::default() };
    // Prepared (a real-time run records nothing in memory), but not simulated.
    assert!(scenario::prepare(&model, &spec, &outside).is_ok());
    match scenario::simulate(&model, &spec, &outside, |_| {}) {
        Err(scenario::ScenarioError::Settings(m)) => assert!(m.contains("would record"), "{m}"),
        Err(e) => panic!("refused for another reason: {e}"),
        Ok(_) => panic!("a {} s run was simulated", limit.ceil()),
    }
    let nothing = Scenario { duration: Some(4e-4), ..Scenario::default() };
    assert!(matches!(scenario::prepare(&model, &spec, &nothing), Err(scenario::ScenarioError::Settings(_))));
    assert!(scenario::prepare(&model, &spec, &Scenario { duration: Some(6e-4), ..Scenario::default() }).is_ok());
}

/// The closed loop at the default step against a quarter of it, on the default digging
/// run: every summary measure, averaged over noise seeds 1–3, moves less between the two
/// steps than it moves between noise seeds 1–5 at the default step (or a floor for
/// measures the seed hardly moves: 1 % of the value, and 5 % for the two measures of
/// high-frequency content, the valve RMS voltage and the oscillation measure, which follow
/// sub-sample timing). The average matters: a run at another step is in effect another
/// noise draw, and since the cylinders follow the sliding reference (issue 25) one seed's
/// hydraulic energy moves by 1.3 % between the steps where the mean over six seeds moves by
/// 0.5 % and the seeds spread it by 1 %. This is what fails when a stiff term is left
/// explicit at the 1 ms step (with the friction near standstill explicit, the arm's peak
/// acceleration after contact moved by half as much again as the seeds move it) or the
/// valve's flow leads its spool lag (with the spool's end-of-step position instead of its
/// mean, the boom valve's RMS voltage moves by 0.030 V against the seeds' 0.018).
#[test]
fn a_quarter_of_the_step_moves_the_closed_loop_less_than_the_noise_seed_does() {
    use excavator_sim::report::metrics::{Summary, summarize};
    let spec = pc05();
    // The fine run also refreshes the rigid-body terms at every one of its steps.
    let run = |seed: u64, fine: bool| {
        let s = Scenario { seed, ..Scenario::default() };
        let mut p = scenario::prepare_with(&pc05::Pc05, pc05::Pc05, &spec, &s).unwrap_or_else(|e| panic!("{e}"));
        if fine {
            p.plant.config.step /= 4.0;
            p.plant.config.rigid_body_period = p.plant.config.step;
        }
        let rec =
            run(&pc05::Pc05, &mut p.controller, &mut p.plant, &p.task, &s.sensors, &p.gains, p.duration, seed, |_| {});
        summarize(&rec.unwrap_or_else(|e| panic!("{e}")))
    };
    let measures = |s: &Summary| {
        let t = s.transient.unwrap_or_else(|| panic!("the tip never entered the soil"));
        let mut m = vec![
            ("in-soil RMS tip error", s.contact.rms),
            ("free-motion RMS tip error", s.free.rms),
            ("hydraulic energy", s.hydraulic_energy),
            ("peak soil force", s.peak_digging_force),
        ];
        for i in 0..3 {
            m.push(("valve RMS voltage", s.valve_rms[i]));
            m.push(("peak joint acceleration after contact", t.peak_joint_acceleration[i]));
            m.push(("oscillation after contact", t.oscillation[i]));
            m.push(("peak ram force after contact", t.peak_ram_force[i]));
        }
        m
    };
    const HIGH_FREQUENCY: [&str; 2] = ["valve RMS voltage", "oscillation after contact"];
    const AVERAGED: usize = 3;
    let seeds: Vec<_> = (1..=5).map(|seed| measures(&run(seed, false))).collect();
    let fine: Vec<_> = (1..=AVERAGED as u64).map(|seed| measures(&run(seed, true))).collect();
    let mean = |runs: &[Vec<(&str, f64)>], k: usize| runs.iter().map(|m| m[k].1).sum::<f64>() / runs.len() as f64;
    let mut failures = Vec::new();
    for (k, (name, _)) in fine[0].iter().enumerate() {
        let across = seeds.iter().map(|m| m[k].1);
        let spread = across.clone().fold(f64::MIN, f64::max) - across.fold(f64::MAX, f64::min);
        let (coarse, value) = (mean(&seeds[..AVERAGED], k), mean(&fine, k));
        let moved = (value - coarse).abs();
        eprintln!(
            "{name} [{k}]: {coarse:.4} at h, {value:.4} at h/4 (mean of {AVERAGED} seeds); seeds spread {spread:.4}"
        );
        let floor = if HIGH_FREQUENCY.contains(name) { 0.05 } else { 0.01 };
        if moved > spread.max(floor * value.abs()) {
            failures.push(format!(
                "{name} [{k}] moved by {moved} from the default step to a quarter of it, more than the seeds' {spread}"
            ));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
