//! D(θ), C(θ, θ̇) from Christoffel symbols, G(θ), and the energies, from the chain's
//! centre-of-mass Jacobians: D = Σ mᵢ J_vᵢᵀ J_vᵢ + Iᵢ J_ωᵢᵀ J_ωᵢ.

use nalgebra::{Matrix3, Vector3};

use crate::chain::{Chain, Frames};
use crate::planar::Point;

fn dot_columns(a: &[Point; 3], b: &[Point; 3]) -> Matrix3<f64> {
    Matrix3::from_fn(|r, c| a[r].dot(&b[c]))
}

pub fn inertia_matrix(chain: &Chain, f: &Frames) -> Matrix3<f64> {
    let mut d = Matrix3::zeros();
    for i in 0..3 {
        let jv = chain.point_jacobian(f, &f.com[i], i);
        let jw = Vector3::from(chain.angular_jacobian(i));
        d += dot_columns(&jv, &jv) * chain.mass[i] + jw * jw.transpose() * chain.pitch_inertia[i];
    }
    d
}

/// ∂D/∂θ_m for m = 0, 1, 2 (exact, from the derivatives of the point Jacobians).
pub fn inertia_matrix_derivatives(chain: &Chain, f: &Frames) -> [Matrix3<f64>; 3] {
    [0, 1, 2].map(|m| {
        let mut dd = Matrix3::zeros();
        for i in 0..3 {
            let jv = chain.point_jacobian(f, &f.com[i], i);
            let djv = chain.point_jacobian_derivative(f, &f.com[i], i, m);
            let cross = dot_columns(&djv, &jv);
            dd += (cross + cross.transpose()) * chain.mass[i];
        }
        dd
    })
}

/// C_kj = Σ_m c_kjm θ̇_m with the Christoffel symbols
/// c_kjm = ½ (∂D_kj/∂θ_m + ∂D_km/∂θ_j − ∂D_jm/∂θ_k).
pub fn coriolis_matrix(chain: &Chain, f: &Frames, qd: &Vector3<f64>) -> Matrix3<f64> {
    let dd = inertia_matrix_derivatives(chain, f);
    Matrix3::from_fn(|k, j| (0..3).map(|m| 0.5 * (dd[m][(k, j)] + dd[j][(k, m)] - dd[k][(j, m)]) * qd[m]).sum())
}

/// G = ∂V/∂θ = −Σ mᵢ J_vᵢᵀ g.
pub fn gravity_vector(chain: &Chain, f: &Frames, g: &Point) -> Vector3<f64> {
    let mut out = Vector3::zeros();
    for i in 0..3 {
        let jv = chain.point_jacobian(f, &f.com[i], i);
        for k in 0..3 {
            out[k] -= chain.mass[i] * jv[k].dot(g);
        }
    }
    out
}

/// V = −Σ mᵢ gᵀ cᵢ, J (zero with every centre of mass at the base origin).
pub fn potential_energy(chain: &Chain, f: &Frames, g: &Point) -> f64 {
    -(0..3).map(|i| chain.mass[i] * g.dot(&f.com[i])).sum::<f64>()
}

/// T = ½ θ̇ᵀ D θ̇, J.
pub fn kinetic_energy(d: &Matrix3<f64>, qd: &Vector3<f64>) -> f64 {
    0.5 * qd.dot(&(d * qd))
}
