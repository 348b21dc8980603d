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

/// The identifiable combinations of π: π_B = G·π, with τ = Y_B·π_B where Y_B is Y's
/// `columns`. Found by a rank-revealing selection over Y stacked at [`BASE_STATES`] states
/// (each column scaled to unit norm first, the parameters' units being unlike): columns are
/// taken in the order J_O, h_x, h_z of each link and then the masses, each kept when what
/// the kept ones do not explain of it exceeds [`BASE_TOLERANCE`]; each column left out is
/// expressed in the kept ones, which is how the masses group into the first moments and
/// inertias of the links before them.
#[derive(Clone, Debug, PartialEq)]
pub struct BaseParameters {
    /// The columns of Y (indices into π) that make Y_B.
    pub columns: Vec<usize>,
    /// G: row i (for i below `columns.len()`) makes the base parameter of `columns[i]`;
    /// the rows after them are zero.
    pub grouping: SMatrix<f64, 12, 12>,
}

/// States the base parameters are found over.
pub const BASE_STATES: usize = 40;
/// A column is independent of those kept when its unexplained part exceeds this, relative.
pub const BASE_TOLERANCE: f64 = 1e-8;

/// Y stacked at [`BASE_STATES`] states, as rows.
type Stacked = SMatrix<f64, { 3 * BASE_STATES }, 12>;

fn stacked(model: &crate::ReferenceModel, states: &[(Vector3<f64>, Vector3<f64>, Vector3<f64>)]) -> Box<Stacked> {
    let mut w = Box::new(Stacked::zeros());
    for (s, (q, qd, qdd)) in states.iter().take(BASE_STATES).enumerate() {
        w.fixed_view_mut::<3, 12>(3 * s, 0).copy_from(&model.regressor(q, qd, qdd));
    }
    w
}

/// Deterministic states inside the joint limits (a linear congruential sequence).
pub fn sample_states(
    model: &crate::ReferenceModel,
    n: usize,
    seed: u64,
) -> Vec<(Vector3<f64>, Vector3<f64>, Vector3<f64>)> {
    let mut x = seed;
    let mut unit = move || {
        x = x.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1_442_695_040_888_963_407);
        (x >> 11) as f64 / (1u64 << 53) as f64
    };
    let l = *model.limits();
    (0..n)
        .map(|_| {
            let q = Vector3::from_fn(|i, _| l.lower[i] + (l.upper[i] - l.lower[i]) * unit());
            let qd = Vector3::from_fn(|_, _| 2.0 * unit() - 1.0);
            let qdd = Vector3::from_fn(|_, _| 4.0 * unit() - 2.0);
            (q, qd, qdd)
        })
        .collect()
}

/// The base parameters of a model's chain ([`BaseParameters`]).
pub fn base_parameters(model: &crate::ReferenceModel) -> BaseParameters {
    let w = stacked(model, &sample_states(model, BASE_STATES, 1));
    let norms: Vec<f64> = (0..12).map(|j| w.column(j).norm()).collect();
    let order: Vec<usize> =
        (0..3).flat_map(|k| [3, 1, 2].map(|p| PER_LINK * k + p)).chain((0..3).map(|k| PER_LINK * k)).collect();
    // Gram–Schmidt over the scaled columns, twice for orthogonality.
    let mut basis: Vec<SVector<f64, { 3 * BASE_STATES }>> = Vec::new();
    let mut columns = Vec::new();
    for &j in &order {
        if norms[j] == 0.0 {
            continue;
        }
        let mut v = w.column(j) / norms[j];
        for _ in 0..2 {
            for b in &basis {
                v -= b * b.dot(&v);
            }
        }
        let left = v.norm();
        if left > BASE_TOLERANCE {
            basis.push(v / left);
            columns.push(j);
        }
    }
    // Every column in the kept ones: W = W_B·G, by least squares (exact where dependent).
    let r = columns.len();
    let mut grouping = SMatrix::<f64, 12, 12>::zeros();
    let kept = SMatrix::<f64, { 3 * BASE_STATES }, 12>::from_fn(|i, c| if c < r { w[(i, columns[c])] } else { 0.0 });
    let svd = kept.svd(true, true);
    if let Ok(g) = svd.solve(&*w, 1e-12 * svd.singular_values.max()) {
        grouping.copy_from(&g);
    }
    for i in r..12 {
        grouping.row_mut(i).fill(0.0);
    }
    BaseParameters { columns, grouping }
}
