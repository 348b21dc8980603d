//! The regressor of the links' inertial parameters (Newton–Euler about each joint) against
//! the dynamics of the Christoffel symbols: Y(θ, θ̇, θ̈)·π = D(θ)θ̈ + C(θ, θ̇)θ̇ + G(θ) at
//! random states inside the joint limits, on the built-in machines and on zoo machines whose
//! axis signs, angle offsets and frames differ from theirs.

use excavator_control::Machine;
use excavator_model::ReferenceModel;
use nalgebra::Vector3;

/// A small deterministic generator: the states are the same on every run.
struct Lcg(u64);

impl Lcg {
    fn unit(&mut self) -> f64 {
        self.0 = self.0.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1_442_695_040_888_963_407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

fn model(path: &str) -> ReferenceModel {
    let full = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..").join(path);
    let loaded = excavator_spec::load(&full, path).unwrap_or_else(|d| panic!("{d}"));
    ReferenceModel::new(&loaded.spec)
}

#[test]
fn the_regressor_times_the_parameters_is_the_dynamics() {
    let mut rng = Lcg(7);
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
        let l = *m.limits();
        for _ in 0..200 {
            let q = Vector3::from_fn(|i, _| l.lower[i] + (l.upper[i] - l.lower[i]) * rng.unit());
            let qd = Vector3::from_fn(|_, _| 2.0 * rng.unit() - 1.0);
            let qdd = Vector3::from_fn(|_, _| 4.0 * rng.unit() - 2.0);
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
