//! The dynamics as linear in the links' inertial parameters (issue 22): τ = Y(θ, θ̇, θ̈)·π,
//! the first step to identifying a machine's masses from its logs.
//!
//! Per link k, π_k = (m, h_x, h_z, J_O): the mass, its first moment h = m·c about the link's
//! joint in the link frame, and the pitch inertia about the joint, J_O = I_c + m|c|². Y is
//! derived by Newton–Euler about each link's joint O, independently of the Christoffel
//! symbols of [`crate::dynamics`]: with a_O the joint's acceleration, ω and α the link's
//! angular velocity and acceleration and h' = R(φ)h,
//!
//! F = m(a_O − g) + α·perp(h') − ω²h',   n_O = h' × (a_O − g) + J_O·α,
//!
//! and τ = J_Oᵀ F + J_ωᵀ n_O, which is linear in (m, h, J_O). These twelve parameters are
//! not all identifiable from joint torques (the base parameters are combinations of them);
//! the regressor here is the full one.

use nalgebra::{SMatrix, SVector, Vector3};

use crate::chain::{Chain, Frames};
use crate::planar::{Point, cross, perp, rotate};

/// Inertial parameters per link: m, h_x, h_z, J_O.
pub const PER_LINK: usize = 4;
/// π for the three links, boom first.
pub type InertialParameters = SVector<f64, 12>;
/// Y, N·m per unit of each parameter.
pub type Regressor = SMatrix<f64, 3, 12>;

/// The chain's π.
pub fn parameters(chain: &Chain) -> InertialParameters {
    let mut pi = InertialParameters::zeros();
    for k in 0..3 {
        let (m, c) = (chain.mass[k], chain.com[k]);
        pi[PER_LINK * k] = m;
        pi[PER_LINK * k + 1] = m * c.x;
        pi[PER_LINK * k + 2] = m * c.y;
        pi[PER_LINK * k + 3] = chain.pitch_inertia[k] + m * c.norm_squared();
    }
    pi
}

/// Y(θ, θ̇, θ̈) at the frames `f` of θ, with gravity `g` (m/s² in the base frame).
pub fn regressor(chain: &Chain, f: &Frames, g: &Point, qd: &Vector3<f64>, qdd: &Vector3<f64>) -> Regressor {
    let mut y = Regressor::zeros();
    for k in 0..3 {
        let origin = f.joint[k];
        let jv = chain.point_jacobian(f, &origin, k);
        let jw = chain.angular_jacobian(k);
        // a_O = J θ̈ + J̇ θ̇, J̇ = Σ_m ∂J/∂θ_m θ̇_m.
        let mut a = Point::zeros();
        for j in 0..3 {
            a += jv[j] * qdd[j];
        }
        for m in 0..3 {
            let djv = chain.point_jacobian_derivative(f, &origin, k, m);
            for j in 0..3 {
                a += djv[j] * (qd[j] * qd[m]);
            }
        }
        let omega: f64 = (0..3).map(|j| jw[j] * qd[j]).sum();
        let alpha: f64 = (0..3).map(|j| jw[j] * qdd[j]).sum();
        let a_g = a - g;
        // τ of a force F at the joint and a moment n about it.
        let column = |force: Point, moment: f64| Vector3::from_fn(|j, _| jv[j].dot(&force) + jw[j] * moment);
        let h = |e: Point| rotate(f.angle[k], &e);
        let first_moment = |e: Point| {
            let h = h(e);
            column(perp(&h) * alpha - h * (omega * omega), cross(&h, &a_g))
        };
        let cols = [
            column(a_g, 0.0),
            first_moment(Point::new(1.0, 0.0)),
            first_moment(Point::new(0.0, 1.0)),
            column(Point::zeros(), alpha),
        ];
        for (i, c) in cols.iter().enumerate() {
            y.set_column(PER_LINK * k + i, c);
        }
    }
    y
}
