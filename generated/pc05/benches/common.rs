//! What both benchmarks measure: one call of each function, the generated code against the
//! reference model, on the same inputs.

use excavator::{Machine, Matrix3, Vector3};
use excavator_model::ReferenceModel;

/// The reference model of the same spec.
pub fn reference() -> ReferenceModel {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../machine-specs/pc05.yaml");
    let loaded = excavator_spec::load(&path, "pc05.yaml").unwrap_or_else(|d| panic!("{d}"));
    ReferenceModel::new(&loaded.spec)
}

/// A working pose and joint velocity of the PC05 (boom up, arm and bucket in), rad, rad/s.
pub const Q: [f64; 3] = [0.5, -1.5, -1.0];
pub const QD: [f64; 3] = [0.1, -0.2, 0.3];

/// The functions benchmarked, by name.
pub const FUNCTIONS: [&str; 8] = [
    "inertia_matrix",
    "coriolis_vector",
    "gravity_vector",
    "jacobian_and_tip",
    "jacobian_derivative_times_velocity",
    "actuation_matrix",
    "inverse_kinematics",
    "all_terms",
];

/// One call of a benchmarked function, its result folded into one number so that nothing
/// is optimised away.
pub type Call<M> = fn(&M, &Vector3<f64>, &Vector3<f64>, &Vector3<f64>) -> f64;

fn first(a: Matrix3<f64>) -> f64 {
    a[(0, 0)] + a[(2, 1)]
}

/// The named function (chosen once, outside the measured loop).
pub fn function<M: Machine>(name: &str) -> Call<M> {
    match name {
        "inertia_matrix" => |m, q, _, _| first(m.inertia_matrix(q)),
        "coriolis_vector" => |m, q, qd, _| m.coriolis_vector(q, qd)[0],
        "gravity_vector" => |m, q, _, _| m.gravity_vector(q)[0],
        "jacobian_and_tip" => |m, q, _, _| first(m.jacobian(q)) + m.tip_pose(q)[0],
        "jacobian_derivative_times_velocity" => |m, q, qd, _| m.jacobian_derivative_times_velocity(q, qd)[0],
        "actuation_matrix" => |m, q, _, _| first(m.actuation_matrix(q)),
        "inverse_kinematics" => |m, _, _, x| m.inverse_kinematics(x).map_or(f64::NAN, |q| q[0]),
        _ => |m, q, qd, _| {
            let mut t = excavator::Terms::default();
            m.dynamics_terms(q, qd, &mut t);
            first(t.inertia)
                + t.coriolis[0]
                + t.gravity[0]
                + first(t.jacobian)
                + t.tip[0]
                + t.jacobian_derivative_times_velocity[0]
        },
    }
}
