//! The [`Machine`] trait: a planar three-joint excavator arm (boom θ₂, arm θ₃, bucket θ₄ of
//! the paper; swing held at θ₁ = 0) driven by three hydraulic cylinders.

use core::fmt;

use nalgebra::{Matrix3, Vector3};

use crate::parameters::Parameters;

/// Why a pose or a cylinder position has no joint angles.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum KinematicsError {
    /// The wrist point (bucket pin) is farther from the boom foot than the boom and arm
    /// reach, or nearer than they can fold. Distances in m.
    OutOfReach { distance: f64, min: f64, max: f64 },
    /// The pose needs a joint angle outside the joint's limits. Angles in rad.
    OutsideJointLimits { joint: usize, angle: f64, lower: f64, upper: f64 },
    /// A cylinder position outside [0, stroke], m.
    OutsideStroke { cylinder: usize, position: f64, stroke: f64 },
    /// The cylinder length cannot be reached by its linkage (a four-bar that cannot close,
    /// or a two-pin triangle that cannot be formed).
    LinkageCannotClose { cylinder: usize, position: f64 },
    /// A non-finite input.
    NotFinite,
}

const JOINTS: [&str; 3] = ["boom", "arm", "bucket"];

impl fmt::Display for KinematicsError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            KinematicsError::OutOfReach { distance, min, max } => write!(
                f,
                "out of reach: the bucket pin would be {distance:.4} m from the boom foot; the boom and arm reach {min:.4} to {max:.4} m"
            ),
            KinematicsError::OutsideJointLimits { joint, angle, lower, upper } => write!(
                f,
                "outside the {} joint's limits: {:.2} deg is not in [{:.2}, {:.2}] deg",
                JOINTS.get(joint).unwrap_or(&"?"),
                angle.to_degrees(),
                lower.to_degrees(),
                upper.to_degrees()
            ),
            KinematicsError::OutsideStroke { cylinder, position, stroke } => write!(
                f,
                "the {} cylinder position {position:.4} m is outside its stroke [0, {stroke:.4}] m",
                JOINTS.get(cylinder).unwrap_or(&"?")
            ),
            KinematicsError::LinkageCannotClose { cylinder, position } => write!(
                f,
                "the {} cylinder's linkage cannot close at position {position:.4} m",
                JOINTS.get(cylinder).unwrap_or(&"?")
            ),
            KinematicsError::NotFinite => f.write_str("the input is not finite"),
        }
    }
}

/// The Cartesian-space dynamics of eq. 6 at one state.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CartesianDynamics {
    /// H = J⁻ᵀ D J⁻¹.
    pub inertia: Matrix3<f64>,
    /// C_x = J⁻ᵀ (C − D J⁻¹ J̇) J⁻¹ (eq. 6 with the missing dot restored).
    pub coriolis: Matrix3<f64>,
    /// G_x = J⁻ᵀ G.
    pub gravity: Vector3<f64>,
}

impl CartesianDynamics {
    /// H, C_x, G_x from J⁻¹ and the joint-space D, C, J̇ and G.
    pub fn from_joint_space(
        j_inv: &Matrix3<f64>,
        d: &Matrix3<f64>,
        c: &Matrix3<f64>,
        j_dot: &Matrix3<f64>,
        g: &Vector3<f64>,
    ) -> CartesianDynamics {
        let j_inv_t = j_inv.transpose();
        CartesianDynamics {
            inertia: j_inv_t * d * j_inv,
            coriolis: j_inv_t * (c - d * j_inv * j_dot) * j_inv,
            gravity: j_inv_t * g,
        }
    }
}

/// A machine's terms at one state, caller-owned and filled in place (Pinocchio's `Data`):
/// [`Machine::cylinder_terms`], [`Machine::axis_terms`], [`Machine::dynamics_terms`] and
/// [`Machine::all_terms`] each write the fields their docs name, from one set of sines and cosines in generated code,
/// and leave the others as they were.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Terms {
    /// y = f(θ), m.
    pub cylinder_positions: Vector3<f64>,
    /// dy/dθ, m/rad.
    pub moment_arms: Vector3<f64>,
    /// D(θ), kg·m².
    pub inertia: Matrix3<f64>,
    /// C(θ, θ̇)θ̇, N·m.
    pub coriolis: Vector3<f64>,
    /// C(θ, θ̇).
    pub coriolis_matrix: Matrix3<f64>,
    /// G(θ), N·m.
    pub gravity: Vector3<f64>,
    /// J(θ).
    pub jacobian: Matrix3<f64>,
    /// J̇(θ, θ̇).
    pub jacobian_derivative: Matrix3<f64>,
    /// x = L(θ) = [x₄, z₄, θ_O4].
    pub tip: Vector3<f64>,
    /// J̇(θ, θ̇)θ̇.
    pub jacobian_derivative_times_velocity: Vector3<f64>,
}

impl Default for Terms {
    /// Zeros; inline, so that the zeros a fill overwrites (or nobody reads) cost nothing.
    #[inline]
    fn default() -> Terms {
        let (v, m) = (Vector3::zeros(), Matrix3::zeros());
        Terms {
            cylinder_positions: v,
            moment_arms: v,
            inertia: m,
            coriolis: v,
            coriolis_matrix: m,
            gravity: v,
            jacobian: m,
            jacobian_derivative: m,
            tip: v,
            jacobian_derivative_times_velocity: v,
        }
    }
}

/// A machine as controllers, the simulator and the tests see it. All functions are pure,
/// fixed-size and allocation-free. Joint vectors are [θ₂, θ₃, θ₄] (rad), Cartesian vectors
/// [x₄, z₄, θ_O4] (m, m, rad), cylinder vectors [y_boom, y_arm, y_bucket] (m).
pub trait Machine {
    /// The machine's constants.
    fn parameters(&self) -> &Parameters;

    /// x = L(θ): the bucket tip O₄ and the bucket's orientation θ_O4 in the base frame.
    fn tip_pose(&self, q: &Vector3<f64>) -> Vector3<f64>;

    /// J(θ) of eq. 4: ẋ = J θ̇.
    fn jacobian(&self, q: &Vector3<f64>) -> Matrix3<f64>;

    /// J̇(θ, θ̇).
    fn jacobian_derivative(&self, q: &Vector3<f64>, qd: &Vector3<f64>) -> Matrix3<f64>;

    /// θ = L⁻¹(x), the closed-form planar solution within the joint limits.
    fn inverse_kinematics(&self, x: &Vector3<f64>) -> Result<Vector3<f64>, KinematicsError>;

    /// D(θ), the joint-space inertia matrix of eq. 1, kg·m².
    fn inertia_matrix(&self, q: &Vector3<f64>) -> Matrix3<f64>;

    /// C(θ, θ̇) from the Christoffel symbols of D, so that Ḋ − 2C is skew-symmetric (eq. 11).
    fn coriolis_matrix(&self, q: &Vector3<f64>, qd: &Vector3<f64>) -> Matrix3<f64>;

    /// G(θ), N·m: the gradient of the potential energy.
    fn gravity_vector(&self, q: &Vector3<f64>) -> Vector3<f64>;

    /// y = f(θ): cylinder positions, m (0 = retracted).
    fn cylinder_positions(&self, q: &Vector3<f64>) -> Vector3<f64>;

    /// θ = f⁻¹(y), in closed form.
    fn joint_angles(&self, y: &Vector3<f64>) -> Result<Vector3<f64>, KinematicsError>;

    /// dy/dθ of each cylinder with respect to its own joint, m/rad.
    fn moment_arms(&self, q: &Vector3<f64>) -> Vector3<f64>;

    /// Fills `out.cylinder_positions` and `out.moment_arms` (generated code shares their
    /// sines, cosines and pin geometry).
    fn cylinder_terms(&self, q: &Vector3<f64>, out: &mut Terms) {
        out.cylinder_positions = self.cylinder_positions(q);
        out.moment_arms = self.moment_arms(q);
    }

    /// Fills y, dy/dθ and D: what the axis controllers need every sample (the masses
    /// D_ii/(dy/dθ)² reflected to the cylinders).
    fn axis_terms(&self, q: &Vector3<f64>, out: &mut Terms) {
        self.cylinder_terms(q, out);
        out.inertia = self.inertia_matrix(q);
    }

    /// Fills every field but the two matrices of velocity (C and J̇): y, dy/dθ, D, Cθ̇, G,
    /// J, x and J̇θ̇, what the plant needs each step.
    fn dynamics_terms(&self, q: &Vector3<f64>, qd: &Vector3<f64>, out: &mut Terms) {
        self.axis_terms(q, out);
        out.coriolis = self.coriolis_vector(q, qd);
        out.gravity = self.gravity_vector(q);
        out.jacobian = self.jacobian(q);
        out.tip = self.tip_pose(q);
        out.jacobian_derivative_times_velocity = self.jacobian_derivative_times_velocity(q, qd);
    }

    /// Fills every field: the dynamics terms and C and J̇ besides, what the outer law needs
    /// at the measured pose (eq. 6). Generated code takes them all from one set of sines and
    /// cosines, bit for bit the separate methods' values.
    fn all_terms(&self, q: &Vector3<f64>, qd: &Vector3<f64>, out: &mut Terms) {
        self.dynamics_terms(q, qd, out);
        out.coriolis_matrix = self.coriolis_matrix(q, qd);
        out.jacobian_derivative = self.jacobian_derivative(q, qd);
    }

    /// C(θ, θ̇)θ̇.
    fn coriolis_vector(&self, q: &Vector3<f64>, qd: &Vector3<f64>) -> Vector3<f64> {
        self.coriolis_matrix(q, qd) * qd
    }

    /// J̇(θ, θ̇)θ̇, the drift term of ẍ = Jθ̈ + J̇θ̇.
    fn jacobian_derivative_times_velocity(&self, q: &Vector3<f64>, qd: &Vector3<f64>) -> Vector3<f64> {
        self.jacobian_derivative(q, qd) * qd
    }

    /// Ã(θ) of eq. 1: joint torques τ = Ã F from ram forces F. Each cylinder drives only
    /// its own joint, and by virtual work τᵢ = Fᵢ dyᵢ/dθᵢ, so Ã is diagonal.
    fn actuation_matrix(&self, q: &Vector3<f64>) -> Matrix3<f64> {
        Matrix3::from_diagonal(&self.moment_arms(q))
    }

    /// τ = D θ̈ + C θ̇ + G.
    fn inverse_dynamics(&self, q: &Vector3<f64>, qd: &Vector3<f64>, qdd: &Vector3<f64>) -> Vector3<f64> {
        self.inertia_matrix(q) * qdd + self.coriolis_vector(q, qd) + self.gravity_vector(q)
    }

    /// θ̈ = D⁻¹(τ − C θ̇ − G); `None` if D is not positive definite (a broken model).
    fn forward_dynamics(&self, q: &Vector3<f64>, qd: &Vector3<f64>, tau: &Vector3<f64>) -> Option<Vector3<f64>> {
        let rhs = tau - self.coriolis_vector(q, qd) - self.gravity_vector(q);
        self.inertia_matrix(q).cholesky().map(|c| c.solve(&rhs))
    }

    /// H, C_x, G_x of eq. 6; `None` at a singular pose. From [`Machine::all_terms`], so
    /// generated code takes them from one set of sines and cosines.
    fn cartesian_dynamics(&self, q: &Vector3<f64>, qd: &Vector3<f64>) -> Option<CartesianDynamics> {
        let mut t = Terms::default();
        self.all_terms(q, qd, &mut t);
        let j_inv = t.jacobian.try_inverse()?;
        Some(CartesianDynamics::from_joint_space(
            &j_inv,
            &t.inertia,
            &t.coriolis_matrix,
            &t.jacobian_derivative,
            &t.gravity,
        ))
    }

    /// T_L = Jᵀ F_e (eqs. 1 and 5): the joint load torques of the generalised force F_e =
    /// [F_x, F_z, M_y] that the tip exerts on the environment (the negative of the soil's
    /// reaction on the tip; see [`soil_load`]). Eq. 1 subtracts T_L from ÃF.
    fn load_torques(&self, q: &Vector3<f64>, f_e: &Vector3<f64>) -> Vector3<f64> {
        self.jacobian(q).transpose() * f_e
    }
}

/// The paper's F_e for a cut: the generalised force the tip exerts on the soil, the
/// negative of the soil's reaction on the tip. The reaction has the tangential force F_t
/// (eq. 2) against the cutting direction and the normal force F_n = ψF_t (eq. 3) at a
/// right angle to it, on the side that pushes the tip up out of the soil.
/// `(c, s)` is the unit vector (cos, sin) of the tip's motion through the soil (its angle
/// counterclockwise from +x). Both act at O₄, so they exert no moment about it.
pub fn soil_load(tangential: f64, normal: f64, (c, s): (f64, f64)) -> Vector3<f64> {
    // The unit normal with a non-negative z component.
    let (nx, nz) = if c <= 0.0 { (s, -c) } else { (-s, c) };
    // Reaction R = −F_t(c, s) + F_n(nx, nz); F_e = −R.
    Vector3::new(tangential * c - normal * nx, tangential * s - normal * nz, 0.0)
}
