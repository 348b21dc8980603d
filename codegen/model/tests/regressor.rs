//! The regressor of the links' inertial parameters (Newton–Euler about each joint) against
//! the dynamics of the Christoffel symbols: Y(θ, θ̇, θ̈)·π = D(θ)θ̈ + C(θ, θ̇)θ̇ + G(θ) at
//! random states inside the joint limits, on the built-in machines and on zoo machines whose
//! axis signs, angle offsets and frames differ from theirs.

use excavator_control::Machine;
use excavator_model::ReferenceModel;
use excavator_model::regressor::sample_states;
use nalgebra::Vector3;

fn model(path: &str) -> ReferenceModel {
    let full = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..").join(path);
    let loaded = excavator_spec::load(&full, path).unwrap_or_else(|d| panic!("{d}"));
    ReferenceModel::new(&loaded.spec)
}

#[test]
fn the_regressor_times_the_parameters_is_the_dynamics() {
    let specs = [
        "machine-specs/pc05.yaml",
        "machine-specs/mini.yaml",
        "machine-specs/large.yaml",
        "tests/zoo/specs/seed_03.yaml",
        "tests/zoo/specs/seed_09.yaml",
        "tests/zoo/specs/seed_14.yaml",
    ];
    let mut worst = 0.0f64;
    for path in specs {
        let m = model(path);
        let pi = m.inertial_parameters();
        for (q, qd, qdd) in sample_states(&m, 200, 7) {
            let dynamics = m.inertia_matrix(&q) * qdd + m.coriolis_matrix(&q, &qd) * qd + m.gravity_vector(&q);
            let linear = m.regressor(&q, &qd, &qdd) * pi;
            let scale = dynamics.norm().max(m.gravity_vector(&q).norm());
            let error = (linear - dynamics).norm() / scale;
            worst = worst.max(error);
            assert!(error < 1e-12, "{path} at q {q:?}, qd {qd:?}, qdd {qdd:?}: Yπ {linear:?} against {dynamics:?}");
        }
    }
    eprintln!("worst relative difference {worst:e}");
}

#[test]
fn each_parameter_moves_the_torques_it_should() {
    // A link's parameters act on its own joint and those before it. Its mass alone sits at
    // its joint, so it moves only the joints before it: the boom's mass, at the fixed boom
    // foot, moves nothing, and the bucket's, at the bucket pin, not the bucket.
    let m = model("machine-specs/pc05.yaml");
    let q = Vector3::new(0.3, -1.2, -0.8);
    let y = m.regressor(&q, &Vector3::new(0.2, -0.4, 0.6), &Vector3::new(1.0, -0.5, 0.3));
    for link in 0..3 {
        for p in 0..4 {
            for joint in 0..3 {
                let acts = joint <= link && !(p == 0 && joint == link);
                assert_eq!(y[(joint, 4 * link + p)] != 0.0, acts, "link {link} parameter {p} on joint {joint}: {y}");
            }
        }
    }
}

/// The base parameters: nine for a planar three-link chain under gravity, Y_B·π_B = Y·π at
/// states they were not found on, and what G leaves out (its null space) moves no torque.
#[test]
fn the_base_parameters_explain_every_torque_and_leave_out_only_what_moves_none() {
    use excavator_model::regressor::base_parameters;
    for path in ["machine-specs/pc05.yaml", "machine-specs/large.yaml", "tests/zoo/specs/seed_09.yaml"] {
        let m = model(path);
        let base = base_parameters(&m);
        assert_eq!(base.columns.len(), 9, "{path}: {:?}", base.columns);
        let pi = m.inertial_parameters();
        let pi_base = base.grouping * pi;
        // The masses are the ones left out, grouped into the other links' parameters.
        assert!(base.columns.iter().all(|c| c % 4 != 0), "{path}: a mass kept: {:?}", base.columns);
        let svd = base.grouping.svd(false, true);
        let v_t = svd.v_t.unwrap_or_else(|| panic!("no V"));
        for (q, qd, qdd) in sample_states(&m, 50, 99) {
            let y = m.regressor(&q, &qd, &qdd);
            let full = y * pi;
            let y_base = nalgebra::SMatrix::<f64, 3, 12>::from_fn(|r, c| {
                if c < base.columns.len() { y[(r, base.columns[c])] } else { 0.0 }
            });
            let scale = full.norm().max(1.0);
            assert!((y_base * pi_base - full).norm() < 1e-9 * scale, "{path}: {} against {full}", y_base * pi_base);
            // Each direction G does not see.
            for (k, sigma) in svd.singular_values.iter().enumerate() {
                if *sigma < 1e-9 * svd.singular_values.max() {
                    let direction = v_t.row(k).transpose();
                    let moved = (y * direction).norm();
                    assert!(moved < 1e-9 * y.norm(), "{path}: a direction G leaves out moves the torques by {moved}");
                }
            }
        }
    }
}
