//! What an outer (arm-level) control law sees and produces, and the numerically guarded
//! linear algebra they share near singular poses.

use nalgebra::{Matrix3, Vector3};

use crate::machine::{CartesianDynamics, Machine};

/// The reference for the bucket tip: x_r, ẋ_r, ẍ_r (eq. 13) and the force set-point F_r:
/// the force the environment should exert on the tip, which −F_e follows when the
/// position is tracked (§3.1; zero in free space; paper-notes on eq. 13).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TipReference {
    pub pose: Vector3<f64>,
    pub velocity: Vector3<f64>,
    pub acceleration: Vector3<f64>,
    pub force: Vector3<f64>,
}

impl TipReference {
    /// Holding still at `pose` with no contact force.
    pub fn hold(pose: Vector3<f64>) -> TipReference {
        TipReference { pose, velocity: Vector3::zeros(), acceleration: Vector3::zeros(), force: Vector3::zeros() }
    }
}

/// The machine's terms at the measured pose, evaluated once per outer-law sample and shared
/// by the contact observer and the law: each evaluation of a machine function repeats its
/// sine–cosine pairs, and the outer law needs most terms more than once.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PoseTerms {
    /// x = L(θ).
    pub tip: Vector3<f64>,
    /// J(θ).
    pub jacobian: Matrix3<f64>,
    /// J⁻¹, or its damped form near a singularity ([`guarded_inverse`]).
    pub jacobian_inverse: Matrix3<f64>,
    /// Whether J was (nearly) singular.
    pub singular: bool,
    /// J̇(θ, θ̇).
    pub jacobian_derivative: Matrix3<f64>,
    /// D(θ).
    pub inertia: Matrix3<f64>,
    /// C(θ, θ̇).
    pub coriolis: Matrix3<f64>,
    /// G(θ).
    pub gravity: Vector3<f64>,
}

impl PoseTerms {
    pub fn new<M: Machine>(m: &M, q: &Vector3<f64>, qd: &Vector3<f64>) -> PoseTerms {
        let mut t = crate::machine::Terms::default();
        m.all_terms(q, qd, &mut t);
        let (jacobian_inverse, singular) = guarded_inverse(&t.jacobian);
        PoseTerms {
            tip: t.tip,
            jacobian: t.jacobian,
            jacobian_inverse,
            singular,
            jacobian_derivative: t.jacobian_derivative,
            inertia: t.inertia,
            coriolis: t.coriolis_matrix,
            gravity: t.gravity,
        }
    }

    /// H, C_x, G_x of eq. 6 with the guarded inverse of J.
    pub fn cartesian_dynamics(&self) -> CartesianDynamics {
        CartesianDynamics::from_joint_space(
            &self.jacobian_inverse,
            &self.inertia,
            &self.coriolis,
            &self.jacobian_derivative,
            &self.gravity,
        )
    }
}

/// The arm's state as the outer law sees it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ArmState {
    /// θ, measured, rad.
    pub joint_angles: Vector3<f64>,
    /// θ̇, from the observers' piston velocities through the moment arms, rad/s.
    pub joint_velocities: Vector3<f64>,
    /// F̂_e, the estimated generalised force the tip exerts on the environment (eq. 5; the
    /// soil's reaction on the tip is −F_e).
    pub tip_force: Vector3<f64>,
    /// The machine's terms at (θ, θ̇).
    pub terms: PoseTerms,
}

/// What the outer law asks of the joints: the torque τ = ÃF the cylinders should produce,
/// and the joint trajectory their positions should follow.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct JointCommand {
    pub torque: Vector3<f64>,
    pub position: Vector3<f64>,
    pub velocity: Vector3<f64>,
    pub acceleration: Vector3<f64>,
}

/// Why a sample's output is not the plain control law.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Flags {
    /// The tip Jacobian was (nearly) singular: a damped inverse was used.
    pub singular_pose: bool,
    /// The tip reference was out of reach or outside the joint limits: the last reachable
    /// joint reference is held.
    pub reference_unreachable: bool,
    /// A sensor value was not finite: the valves were commanded to zero.
    pub invalid_sensor: bool,
    /// A ram-force reference was clipped to what the cylinder can give at supply pressure.
    pub force_saturated: [bool; 3],
    /// A valve command was clipped to the valve's range.
    pub valve_saturated: [bool; 3],
    /// A moment arm was too small to convert torque into ram force reliably.
    pub small_moment_arm: [bool; 3],
    /// The hybrid controller's contact detector is in its contact state.
    pub in_contact: bool,
}

/// The condition number above which J counts as singular and is inverted with damping.
pub const SINGULAR_CONDITION: f64 = 1e6;

/// J⁻¹, or the damped least-squares inverse (JᵀJ + λ²I)⁻¹Jᵀ near a singularity, with a
/// flag saying which.
pub fn guarded_inverse(j: &Matrix3<f64>) -> (Matrix3<f64>, bool) {
    let scale = j.abs().max().max(f64::MIN_POSITIVE);
    let det = j.determinant();
    // |det| against the product of the column norms bounds the condition from below.
    let norms: f64 = (0..3).map(|c| j.column(c).norm()).product();
    let well_conditioned = det.is_finite() && norms > 0.0 && det.abs() > norms / SINGULAR_CONDITION;
    if well_conditioned && let Some(inv) = j.try_inverse() {
        return (inv, false);
    }
    let lambda = 1e-3 * scale;
    let jt = j.transpose();
    let damped = (jt * j + Matrix3::identity() * (lambda * lambda)).try_inverse().unwrap_or_else(Matrix3::zeros);
    (damped * jt, true)
}

/// H, C_x, G_x of eq. 6 with the guarded inverse of J, and whether J was singular.
pub fn cartesian_dynamics<M: Machine>(m: &M, q: &Vector3<f64>, qd: &Vector3<f64>) -> (CartesianDynamics, bool) {
    let terms = PoseTerms::new(m, q, qd);
    (terms.cartesian_dynamics(), terms.singular)
}

/// θ̇ and θ̈ of a Cartesian trajectory through the (guarded) inverse Jacobian at θ:
/// θ̇ = J⁻¹ẋ, θ̈ = J⁻¹(ẍ − J̇θ̇).
pub fn joint_rates<M: Machine>(
    m: &M,
    q: &Vector3<f64>,
    xd: &Vector3<f64>,
    xdd: &Vector3<f64>,
) -> (Vector3<f64>, Vector3<f64>, bool) {
    let (j_inv, singular) = guarded_inverse(&m.jacobian(q));
    let qd = j_inv * xd;
    let qdd = j_inv * (xdd - m.jacobian_derivative_times_velocity(q, &qd));
    (qd, qdd, singular)
}
