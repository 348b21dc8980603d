//! Identification on noise-free data recovers the plant's base parameters and friction to
//! 1e-6, and a log that does not move a joint is refused with a message naming it. The
//! torques come from the plant's Christoffel dynamics (D, C, G) and an exact Coulomb and
//! viscous friction; the identification uses the nominal spec's regressor structure.

use excavator_control::Machine;
use excavator_model::ReferenceModel;
use excavator_model::identify::{IdentifyError, Sample, identify, physical, unknown_name};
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
            Sample::new(q, qd, qdd, torque)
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

/// The largest relative difference of D and G over 50 poses.
fn dynamics_difference(a: &ReferenceModel, b: &ReferenceModel) -> f64 {
    sample_states(a, 50, 9)
        .iter()
        .map(|(q, _, _)| {
            let d = (a.inertia_matrix(q) - b.inertia_matrix(q)).norm() / b.inertia_matrix(q).norm();
            d.max((a.gravity_vector(q) - b.gravity_vector(q)).norm() / b.gravity_vector(q).norm())
        })
        .fold(0.0, f64::max)
}

#[test]
fn the_identified_base_parameters_make_a_rigid_body_chain_with_the_plants_dynamics() {
    let nominal = spec("machine-specs/pc05.yaml");
    let mut heavier = nominal.clone();
    for link in &mut heavier.linkage.links {
        link.mass *= 1.2;
        link.pitch_inertia *= 1.2;
    }
    let (model, plant) = (ReferenceModel::new(&nominal), ReferenceModel::new(&heavier));
    let id = identify(&model, &samples(&plant, &sample_states(&plant, 400, 5))).unwrap_or_else(|e| panic!("{e}"));
    // The masses come from the prior; the plant's own stay as they are, a prior far too
    // light is raised to stay a rigid body (the nominal one is, for the boom: it carries the
    // arm's and the bucket's missing 20 %, grouped into its first moment).
    for (prior_scale, expect_raised) in [(1.2, false), (0.2, true), (1.0, true)] {
        let mut prior = nominal.linkage.links.clone();
        for l in &mut prior {
            l.mass *= prior_scale;
        }
        let p = physical(&id.base, &id.estimate, &prior).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(!p.raised.is_empty(), expect_raised, "{:?}", p.raised);
        for (k, l) in p.links.iter().enumerate() {
            assert!(l.mass > 0.0 && l.pitch_inertia > 0.0, "link {k}: {l:?}");
            if !expect_raised {
                assert_eq!(l.mass, prior[k].mass, "the masses are not identifiable and stay the prior's");
            }
        }
        let mut fitted = nominal.clone();
        fitted.linkage.links = p.links;
        let difference = dynamics_difference(&ReferenceModel::new(&fitted), &plant);
        assert!(difference < 1e-6, "prior ×{prior_scale}: D or G off by {difference}");
    }
}

#[test]
fn base_parameters_no_rigid_body_has_are_refused_naming_the_link() {
    let nominal = spec("machine-specs/pc05.yaml");
    let model = ReferenceModel::new(&nominal);
    let base = base_parameters(&model);
    let mut pi_b: Vec<f64> =
        (base.grouping * model.inertial_parameters()).iter().take(base.columns.len()).copied().collect();
    // The bucket's J_O is the base parameter of its own column.
    let j_bucket = base.columns.iter().position(|&c| c == 11).expect("the bucket's J_O is a base parameter");
    pi_b[j_bucket] = -1.0;
    let e = physical(&base, &pi_b, &nominal.linkage.links).unwrap_err();
    assert!(e.contains("bucket's inertia about its joint came out -1"), "{e}");
}
