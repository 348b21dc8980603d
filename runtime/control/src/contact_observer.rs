//! The estimate F̂_e of the force the tip exerts on the environment, from the ram forces,
//! by a generalised-momentum observer (De Luca & Mattone, 2003): the paper takes F̂_e as
//! measured (eq. 7); the load pins measure ram forces, which also carry the arm's own
//! inertia, gravity and Coriolis forces.
//!
//! With p = D(θ)θ̇, eq. 1 gives ṗ = ÃF + Cᵀθ̇ − G − T_L (using Ḋ = C + Cᵀ). The residual
//! r = K_o(p − ∫(ÃF + Cᵀθ̇ − G + r)dt) obeys ṙ = K_o(−T_L − r): a first-order filter of the
//! load torque with bandwidth K_o, with no acceleration needed. Then F̂_e = J⁻ᵀT̂_L.
//!
//! A quasi-static estimate J⁻ᵀ(ÃF − Cθ̇ − G) would read the arm's own inertial force Dθ̈
//! as contact: fed into eq. 19 it cancels the arm's inertia, a positive acceleration
//! feedback that makes the loop oscillate.

use nalgebra::Vector3;

use crate::arm::PoseTerms;

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactObserver {
    /// K_o, 1/s.
    bandwidth: f64,
    sample_time: f64,
    integral: Vector3<f64>,
    initial_momentum: Option<Vector3<f64>>,
    /// r; T̂_L = −r.
    residual: Vector3<f64>,
}

impl ContactObserver {
    pub fn new(bandwidth: f64, sample_time: f64) -> ContactObserver {
        ContactObserver {
            bandwidth,
            sample_time,
            integral: Vector3::zeros(),
            initial_momentum: None,
            residual: Vector3::zeros(),
        }
    }

    pub fn reset(&mut self) {
        self.integral = Vector3::zeros();
        self.initial_momentum = None;
        self.residual = Vector3::zeros();
    }

    /// One sample with the machine's terms at the joint state, θ̇, and the joint torques of
    /// the ram forces, ÃF;
    /// returns T̂_L, the estimated load torques.
    pub fn update(&mut self, terms: &PoseTerms, qd: &Vector3<f64>, actuation_torque: &Vector3<f64>) -> Vector3<f64> {
        let momentum = terms.inertia * qd;
        let p0 = *self.initial_momentum.get_or_insert(momentum);
        let driving = actuation_torque + terms.coriolis.transpose() * qd - terms.gravity + self.residual;
        self.integral += driving * self.sample_time;
        self.residual = (momentum - self.integral - p0) * self.bandwidth;
        -self.residual
    }
}
