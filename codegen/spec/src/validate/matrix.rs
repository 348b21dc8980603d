//! Small 3×3 checks the spec rules need (the spec crate carries no linear-algebra
//! dependency: these are all closed forms).

use crate::ir::Mat3;

pub fn is_symmetric(m: &Mat3) -> bool {
    let scale = m.iter().flatten().fold(0.0f64, |a, x| a.max(x.abs())).max(f64::MIN_POSITIVE);
    (0..3).all(|i| (0..3).all(|j| (m[i][j] - m[j][i]).abs() <= 1e-9 * scale))
}

/// The leading principal minors; a symmetric matrix is positive definite iff all are > 0
/// (Sylvester's criterion).
pub fn leading_minors(m: &Mat3) -> [f64; 3] {
    let d1 = m[0][0];
    let d2 = m[0][0] * m[1][1] - m[0][1] * m[1][0];
    let d3 = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
        + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
    [d1, d2, d3]
}

pub fn is_positive_definite(m: &Mat3) -> bool {
    is_symmetric(m) && leading_minors(m).iter().all(|d| *d > 0.0)
}

/// Eigenvalues of a symmetric 3×3 matrix (closed form, ascending).
pub fn symmetric_eigenvalues(m: &Mat3) -> [f64; 3] {
    let p1 = m[0][1] * m[0][1] + m[0][2] * m[0][2] + m[1][2] * m[1][2];
    if p1 == 0.0 {
        let mut e = [m[0][0], m[1][1], m[2][2]];
        e.sort_by(f64::total_cmp);
        return e;
    }
    let q = (m[0][0] + m[1][1] + m[2][2]) / 3.0;
    let p2 = (m[0][0] - q).powi(2) + (m[1][1] - q).powi(2) + (m[2][2] - q).powi(2) + 2.0 * p1;
    let p = (p2 / 6.0).sqrt();
    let mut b = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            b[i][j] = (m[i][j] - if i == j { q } else { 0.0 }) / p;
        }
    }
    let r = (leading_minors(&b)[2] / 2.0).clamp(-1.0, 1.0);
    let phi = r.acos() / 3.0;
    let e1 = q + 2.0 * p * phi.cos();
    let e3 = q + 2.0 * p * (phi + 2.0 * std::f64::consts::PI / 3.0).cos();
    let e2 = 3.0 * q - e1 - e3;
    let mut e = [e1, e2, e3];
    e.sort_by(f64::total_cmp);
    e
}

/// The principal moments of an inertia tensor must obey I_a + I_b ≥ I_c for every
/// permutation (a physical body has no moment larger than the sum of the other two).
pub fn satisfies_triangle_inequality(m: &Mat3) -> bool {
    triangle_holds(symmetric_eigenvalues(m))
}

/// I1 + I2 >= I3 for principal moments in ascending order (to a part in a billion).
pub fn triangle_holds([a, b, c]: [f64; 3]) -> bool {
    let tol = 1e-9 * (a.abs() + b.abs() + c.abs());
    a + b >= c - tol
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn eigenvalues_of_a_known_matrix() {
        let m = [[2.0, 1.0, 0.0], [1.0, 2.0, 0.0], [0.0, 0.0, 5.0]];
        let e = symmetric_eigenvalues(&m);
        for (a, b) in e.iter().zip([1.0, 3.0, 5.0]) {
            assert!((a - b).abs() < 1e-12, "{e:?}");
        }
    }

    #[test]
    fn definiteness() {
        assert!(is_positive_definite(&[[1.0, 0.0, 0.0], [0.0, 2.0, 0.0], [0.0, 0.0, 3.0]]));
        assert!(!is_positive_definite(&[[1.0, 2.0, 0.0], [2.0, 1.0, 0.0], [0.0, 0.0, 3.0]]));
        assert!(!is_positive_definite(&[[1.0, 0.5, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]));
    }

    #[test]
    fn triangle_inequality() {
        assert!(satisfies_triangle_inequality(&[[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 2.0]]));
        assert!(!satisfies_triangle_inequality(&[[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 2.5]]));
    }
}
