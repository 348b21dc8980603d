//! Identification on noise-free data recovers the plant's base parameters and friction to
//! 1e-6, and a log that does not move a joint is refused with a message naming it. The
//! torques come from the plant's Christoffel dynamics (D, C, G) and an exact Coulomb and
//! viscous friction; the identification uses the nominal spec's regressor structure.

use excavator_control::Machine;
use excavator_model::ReferenceModel;
use excavator_model::identify::{IdentifyError, Sample, identify, unknown_name};
use excavator_model::regressor::{base_parameters, sample_states};
use nalgebra::Vector3;

fn spec(path: &str) -> excavator_spec::MachineSpec {
    let full = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..").join(path);
    excavator_spec::load(&full, path).unwrap_or_else(|d| panic!("{d}")).spec
}

/// (Coulomb N, viscous N·s/m) per cylinder of the test plant.
const FRICTION: [(f64, f64); 3] = [(300.0, 2500.0), (200.0, 2000.0), (150.0, 1500.0)];

fn samples(plant: &ReferenceModel, states: &[(Vector3<f64>, Vector3<f64>, Vector3<f64>)]) -> Vec<Sample> {
    states
        .iter()
        .map(|&(q, qd, qdd)| {
            let arms = plant.moment_arms(&q);
            let friction = Vector3::from_fn(|i, _| {
                let v = arms[i] * qd[i];
                arms[i] * (FRICTION[i].0 * v.signum() + FRICTION[i].1 * v)
            });
            let torque = plant.inertia_matrix(&q) * qdd
                + plant.coriolis_matrix(&q, &qd) * qd
                + plant.gravity_vector(&q)
                + friction;
            Sample { q, qd, qdd, torque }
        })
        .collect()
}

#[test]
fn noise_free_data_give_the_plants_parameters_to_1e_6() {
    let nominal = spec("machine-specs/pc05.yaml");
    // The plant: every link 20 % heavier and its centre of mass moved 2 cm.
    let mut heavier = nominal.clone();
    for link in &mut heavier.linkage.links {
        link.mass *= 1.2;
        link.pitch_inertia *= 1.2;
        link.centre_of_mass[0] += 0.02;
    }
    let (model, plant) = (ReferenceModel::new(&nominal), ReferenceModel::new(&heavier));
    let data = samples(&plant, &sample_states(&plant, 400, 5));
    let id = identify(&model, &data).unwrap_or_else(|e| panic!("{e}"));
    let base = base_parameters(&model);
    let truth = base.grouping * plant.inertial_parameters();
    let r = base.columns.len();
    for k in 0..r {
        let error = (id.estimate[k] - truth[k]).abs() / truth[k].abs().max(1e-3);
        assert!(error < 1e-6, "{}: {} against {}", unknown_name(&base, k), id.estimate[k], truth[k]);
    }
    for i in 0..3 {
        for (k, expected) in [(r + 2 * i, FRICTION[i].0), (r + 2 * i + 1, FRICTION[i].1)] {
            assert!(
                (id.estimate[k] - expected).abs() < 1e-6 * expected,
                "{}: {}",
                unknown_name(&base, k),
                id.estimate[k]
            );
        }
    }
    assert!(id.condition_number < 1e4, "condition number {}", id.condition_number);
    eprintln!("condition number {:.1}, residual {:?} N m", id.condition_number, id.residual_rms);
}

#[test]
fn a_log_that_does_not_move_the_bucket_is_refused_naming_it() {
    let nominal = spec("machine-specs/pc05.yaml");
    let model = ReferenceModel::new(&nominal);
    let still: Vec<_> = sample_states(&model, 400, 6)
        .into_iter()
        .map(|(mut q, mut qd, mut qdd)| {
            q[2] = -0.5;
            qd[2] = 0.0;
            qdd[2] = 0.0;
            (q, qd, qdd)
        })
        .collect();
    match identify(&model, &samples(&model, &still)) {
        Ok(id) => panic!("identified a still bucket: condition number {}", id.condition_number),
        Err(e @ IdentifyError::NotExcited { .. }) => {
            let text = e.to_string();
            assert!(text.contains("bucket"), "{text}");
            eprintln!("{text}");
        }
        Err(e) => panic!("{e}"),
    }
    match identify(&model, &samples(&model, &sample_states(&model, 5, 1))) {
        Err(IdentifyError::TooFewSamples { samples: 5, .. }) => {}
        other => panic!("{other:?}"),
    }
}
