//! The `excite` task identifies a plant the controller does not know (every link 20 %
//! heavier): the base parameters fitted to the simulated run's joint states and rod forces
//! (the load pins' reading before noise) give the plant's D(θ) and G(θ) to within 3 %
//! (relative Frobenius norm over 100 poses inside the limits), where the spec's own are
//! 20 % off. The rod forces carry no cylinder friction, so the friction estimates are not
//! judged here.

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

#[test]
fn an_excitation_run_identifies_a_heavier_plant() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../machine-specs/pc05.yaml");
    let spec = excavator_spec::load(&path, "pc05.yaml").unwrap_or_else(|d| panic!("{d}")).spec;
    let model = ReferenceModel::new(&spec);
    let heavier = Perturbation { mass: 0.2, inertia: 0.2, ..Perturbation::default() };
    let scenario = Scenario { task: "excite".into(), soil: None, perturbation: heavier, ..Scenario::default() };
    let rec = simulate(&model, &spec, &scenario, |_| {}).unwrap_or_else(|e| panic!("{e}"));
    let s = &rec.samples;
    let dt = rec.sample_time;
    // Every tenth sample after the opening hold; θ̈ by central differences of the plant's θ̇.
    let samples: Vec<Sample> = (1..s.len() - 1)
        .step_by(10)
        .filter(|&k| s[k].time > 1.5)
        .map(|k| {
            let q = s[k].joint_angles;
            let arms = model.moment_arms(&q);
            Sample {
                q,
                qd: s[k].joint_velocities,
                qdd: (s[k + 1].joint_velocities - s[k - 1].joint_velocities) / (2.0 * dt),
                torque: Vector3::from_fn(|i, _| arms[i] * s[k].ram_forces[i]),
            }
        })
        .collect();
    let id = identify(&model, &samples).unwrap_or_else(|e| panic!("{e}"));
    let plant = ReferenceModel::new(&heavier.apply(&spec));
    let mut worst = (0.0f64, 0.0f64, 0.0f64);
    for (q, _, _) in sample_states(&model, 100, 3) {
        let (d, g) = dynamics(&model, &id.base, &id.estimate, &q);
        let (d_plant, g_plant) = (plant.inertia_matrix(&q), plant.gravity_vector(&q));
        let d_error = (0..3).map(|j| (d[j] - d_plant.column(j)).norm_squared()).sum::<f64>().sqrt() / d_plant.norm();
        let g_error = (g - g_plant).norm() / g_plant.norm();
        let spec_error = (model.inertia_matrix(&q) - d_plant).norm() / d_plant.norm();
        worst = (worst.0.max(d_error), worst.1.max(g_error), worst.2.max(spec_error));
    }
    eprintln!(
        "condition number {:.1}; worst relative error of D {:.4}, of G {:.4}; the spec's D {:.4}",
        id.condition_number, worst.0, worst.1, worst.2
    );
    assert!(worst.0 < 0.03 && worst.1 < 0.03, "D {} and G {} off", worst.0, worst.1);
    assert!(worst.2 > 0.15, "the spec is not off: {}", worst.2);
}
