//! The `excite` task identifies a plant the controller does not know (every link 20 %
//! heavier): the base parameters fitted to the simulated run's joint states and joint
//! torques give the plant's D(θ) and G(θ) to within 3 % (relative Frobenius norm over 100
//! poses inside the limits), where the spec's own are 17 % off; from the rod forces (the
//! load pins' reading, which carries no friction) and from the chamber pressures (which
//! carry the cylinders' friction, then identified to within 10 % of the plant's smoothed
//! Coulomb and viscous friction). The states and pressures are the plant's, before sensor
//! noise.

use std::path::Path;

use excavator_control::{Machine, Vector3};
use excavator_model::ReferenceModel;
use excavator_model::identify::{Sample, identify};
use excavator_model::regressor::{BaseParameters, sample_states};
use excavator_sim::scenario::{Perturbation, Scenario, simulate};

/// D(θ) and G(θ) from base parameters: D's columns are Y_B(θ, 0, e_j)·π_B, G is Y_B(θ, 0, 0)·π_B.
fn dynamics(
    m: &ReferenceModel,
    base: &BaseParameters,
    pi_b: &[f64],
    q: &Vector3<f64>,
) -> ([Vector3<f64>; 3], Vector3<f64>) {
    let torque = |qdd: Vector3<f64>| {
        let y = m.regressor(q, &Vector3::zeros(), &qdd);
        Vector3::from_fn(|i, _| base.columns.iter().zip(pi_b).map(|(&c, p)| y[(i, c)] * p).sum())
    };
    let g = torque(Vector3::zeros());
    ([0, 1, 2].map(|j| torque(Vector3::from_fn(|i, _| f64::from(u8::from(i == j)))) - g), g)
}

/// The PC05 plant 20 % heavier on the excite task, without soil.
fn excitation_run() -> (excavator_spec::MachineSpec, ReferenceModel, excavator_sim::run::Recording, Perturbation) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../machine-specs/pc05.yaml");
    let spec = excavator_spec::load(&path, "pc05.yaml").unwrap_or_else(|d| panic!("{d}")).spec;
    let model = ReferenceModel::new(&spec);
    let heavier = Perturbation { mass: 0.2, inertia: 0.2, ..Perturbation::default() };
    let scenario = Scenario { task: "excite".into(), soil: None, perturbation: heavier, ..Scenario::default() };
    let rec = simulate(&model, &spec, &scenario, |_| {}).unwrap_or_else(|e| panic!("{e}"));
    (spec, model, rec, heavier)
}

/// Every tenth sample after the opening hold, θ̈ by central differences of the plant's θ̇,
/// and the joint torques of `ram_force(sample, cylinder)` through the moment arms.
fn samples(
    model: &ReferenceModel,
    rec: &excavator_sim::run::Recording,
    ram_force: impl Fn(&excavator_sim::run::Sample, usize) -> f64,
) -> Vec<Sample> {
    let (s, dt) = (&rec.samples, rec.sample_time);
    (1..s.len() - 1)
        .step_by(10)
        .filter(|&k| s[k].time > 1.5)
        .map(|k| {
            let q = s[k].joint_angles;
            let arms = model.moment_arms(&q);
            Sample::new(
                q,
                s[k].joint_velocities,
                (s[k + 1].joint_velocities - s[k - 1].joint_velocities) / (2.0 * dt),
                Vector3::from_fn(|i, _| arms[i] * ram_force(&s[k], i)),
            )
        })
        .collect()
}

/// The worst relative errors over 100 poses of the identified D and G, and of the spec's D.
fn errors(model: &ReferenceModel, plant: &ReferenceModel, base: &BaseParameters, pi_b: &[f64]) -> (f64, f64, f64) {
    let mut worst = (0.0f64, 0.0f64, 0.0f64);
    for (q, _, _) in sample_states(model, 100, 3) {
        let (d, g) = dynamics(model, base, pi_b, &q);
        let (d_plant, g_plant) = (plant.inertia_matrix(&q), plant.gravity_vector(&q));
        let d_error = (0..3).map(|j| (d[j] - d_plant.column(j)).norm_squared()).sum::<f64>().sqrt() / d_plant.norm();
        let g_error = (g - g_plant).norm() / g_plant.norm();
        let spec_error = (model.inertia_matrix(&q) - d_plant).norm() / d_plant.norm();
        worst = (worst.0.max(d_error), worst.1.max(g_error), worst.2.max(spec_error));
    }
    worst
}

#[test]
fn an_excitation_run_identifies_a_heavier_plant_from_rod_forces_and_from_pressures() {
    let (spec, model, rec, heavier) = excitation_run();
    let plant = ReferenceModel::new(&heavier.apply(&spec));
    let from_rods = identify(&model, &samples(&model, &rec, |s, i| s.ram_forces[i])).unwrap_or_else(|e| panic!("{e}"));
    let pressure_force = |s: &excavator_sim::run::Sample, i: usize| {
        let c = &model.parameters().cylinders[i];
        c.head_area * s.head_pressures[i] - c.annulus_area * s.rod_pressures[i]
    };
    let from_pressures = identify(&model, &samples(&model, &rec, pressure_force)).unwrap_or_else(|e| panic!("{e}"));
    for (what, id) in [("rod forces", &from_rods), ("pressures", &from_pressures)] {
        let (d, g, spec_d) = errors(&model, &plant, &id.base, &id.estimate);
        eprintln!(
            "{what}: condition number {:.1}; worst relative error of D {d:.4}, of G {g:.4}; the spec's D {spec_d:.4}",
            id.condition_number
        );
        assert!(d < 0.03 && g < 0.03, "{what}: D {d} and G {g} off");
        assert!(spec_d > 0.15, "the spec is not off: {spec_d}");
    }
    let r = from_pressures.base.columns.len();
    for (i, c) in spec.cylinders.iter().enumerate() {
        let (coulomb, viscous) = (from_pressures.estimate[r + 2 * i], from_pressures.estimate[r + 2 * i + 1]);
        eprintln!(
            "cylinder {i}: Coulomb {coulomb:.1} N against {}, viscous {viscous:.0} N s/m against {}",
            c.friction.coulomb, c.friction.viscous
        );
        assert!((coulomb / c.friction.coulomb - 1.0).abs() < 0.1, "cylinder {i}: Coulomb {coulomb} N");
        assert!((viscous / c.friction.viscous - 1.0).abs() < 0.1, "cylinder {i}: viscous {viscous} N s/m");
    }
}

/// The target, from the CSV a `simulate` run writes and its sensors' readings
/// (12-bit encoders, 0.2 bar of pressure noise), over three noise seeds: a plant 20 %
/// heavier with 50 % more friction than the spec, identified to within 3 % (D, G) and 10 %
/// (friction), its held-out torques predicted to within a few per cent.
#[test]
fn the_csv_of_a_noisy_excitation_run_identifies_the_plant() {
    use excavator_sim::identification::{Settings, identify_log, log::read_csv, score};
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../machine-specs/pc05.yaml");
    let spec = excavator_spec::load(&path, "pc05.yaml").unwrap_or_else(|d| panic!("{d}")).spec;
    let model = ReferenceModel::new(&spec);
    let p = Perturbation { mass: 0.2, inertia: 0.2, friction: 0.5, ..Perturbation::default() };
    let plant_spec = p.apply(&spec);
    for seed in [1, 2, 3] {
        let scenario = Scenario { task: "excite".into(), soil: None, perturbation: p, seed, ..Scenario::default() };
        let rec = simulate(&model, &spec, &scenario, |_| {}).unwrap_or_else(|e| panic!("{e}"));
        let mut csv = Vec::new();
        excavator_sim::report::csv::write(&rec, &mut csv).unwrap();
        let log = read_csv(std::str::from_utf8(&csv).unwrap(), "run.csv").unwrap_or_else(|e| panic!("{e}"));
        let report = identify_log(&model, &spec, &log, &Settings::default()).unwrap_or_else(|e| panic!("{e}"));
        let score = score(&spec, &report, &plant_spec);
        eprint!("seed {seed}: {}{}", report.describe("run.csv"), score.describe("the plant"));
        assert!(score.inertia < 0.03 && score.gravity < 0.03, "seed {seed}: {score:?}");
        assert!(score.spec_inertia > 0.15, "the spec is not off: {score:?}");
        for (i, (coulomb, viscous)) in score.friction.iter().enumerate() {
            assert!(coulomb.abs() < 0.1 && viscous.abs() < 0.1, "seed {seed}, cylinder {i}: {score:?}");
        }
        for i in 0..3 {
            let share = report.held_out_error[i] / report.held_out_torque[i];
            assert!(share < 0.05, "seed {seed}, joint {i}: held-out error {share}");
        }
    }
}

/// A log in which the bucket does not move is refused, naming the bucket and only it.
#[test]
fn a_log_without_bucket_motion_is_refused_naming_the_bucket() {
    use excavator_sim::identification::{Settings, identify_log, log::read_csv};
    let (spec, model, rec, _) = excitation_run();
    let mut csv = Vec::new();
    excavator_sim::report::csv::write(&rec, &mut csv).unwrap();
    let mut log = read_csv(std::str::from_utf8(&csv).unwrap(), "run.csv").unwrap_or_else(|e| panic!("{e}"));
    let held = log.joint_angles[0][2];
    for q in &mut log.joint_angles {
        q[2] = held;
    }
    let e = identify_log(&model, &spec, &log, &Settings::default()).unwrap_err().to_string();
    assert!(e.starts_with("the fitted part of the log does not move the bucket's piston"), "{e}");
    assert!(!e.contains("boom") && !e.contains("arm's"), "{e}");
}
