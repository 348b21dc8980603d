//! The discontinuous observer of Section 4.2 (eqs. 29–31), one per cylinder: from the
//! measured piston position y and ram force w it estimates the piston velocity v̂ and the
//! disturbance force F̂_L (external load, gravity, friction).
//!
//! Model (eq. 29 with the missing 1/M restored, parameter notes §9.5):
//! ẏ = v, v̇ = (w − F_L)/M, Ḟ_L = 0. Observer, with e_y = ŷ − y and the sigmoid
//! injection σ = μ tanh(e_y/γ_e) of eq. 31:
//!
//! ```text
//! dŷ/dt   = v̂ − σ
//! dv̂/dt   = (w − F̂_L)/M + l₁σ
//! dF̂_L/dt = l₂Mσ
//! ```
//!
//! On the sliding manifold e_y = 0 the equivalent injection is σ = v̂ − v, and the
//! velocity and force errors obey s² − l₁s + l₂ = 0 (eq. 30).
//!
//! The injection is stiff (μ/γ_e = 500 1/s for the paper's gains) against a 10 ms sample
//! time, so each sample interval is integrated in substeps short enough for it. Between
//! two samples the measurements are interpolated linearly (a first-order hold): holding
//! them instead would let the injection pull ŷ onto a stale position and bias v̂ low by
//! a quarter at constant speed (paper-notes). The estimates therefore refer to the latest
//! sample instant.

use crate::gains::ObserverGains;
use crate::math::tanh;

/// The observer's state and tuning for one cylinder.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Observer {
    gains: ObserverGains,
    /// 1/γ_e: the injection's argument is a product, not a quotient, in the loop.
    inverse_gamma_e: f64,
    /// The cylinder's equivalent moving mass M, kg.
    mass: f64,
    /// Substeps per sample and their length, s.
    substeps: u32,
    dt: f64,
    /// ŷ, m.
    pub position: f64,
    /// v̂, m/s.
    pub velocity: f64,
    /// F̂_L, N.
    pub load_force: f64,
    /// The previous sample's measurements, for the interpolation.
    previous: Option<(f64, f64)>,
}

impl Observer {
    /// An observer for a cylinder of equivalent mass `mass`, sampled every `sample_time`.
    pub fn new(gains: ObserverGains, mass: f64, sample_time: f64) -> Observer {
        // The fastest rate in the loop: the injection's linear gain μ/γ_e, or the poles.
        let rate = (gains.mu / gains.gamma_e).max(gains.l1.abs()).max(crate::math::sqrt(gains.l2.abs()));
        // A quarter of a time constant per substep keeps explicit integration well inside its
        // stability limit and its error under a few tenths of a percent; at least one.
        let n = crate::math::ceil(4.0 * rate * sample_time);
        let substeps = if n.is_finite() && n >= 1.0 { n.min(1000.0) as u32 } else { 1 };
        Observer {
            gains,
            inverse_gamma_e: 1.0 / gains.gamma_e,
            mass,
            substeps,
            dt: sample_time / f64::from(substeps),
            position: 0.0,
            velocity: 0.0,
            load_force: 0.0,
            previous: None,
        }
    }

    /// Starts the estimate at a measured position, at rest, with the load equal to the
    /// measured force (the cylinder is assumed static).
    pub fn reset(&mut self, position: f64, force: f64) {
        self.position = position;
        self.velocity = 0.0;
        self.load_force = force;
        self.previous = None;
    }

    /// Sets M, kg (see [`crate::cylinder_control::CylinderController::set_moving_mass`]).
    pub fn set_mass(&mut self, mass: f64) {
        if mass.is_finite() && mass > 0.0 {
            self.mass = mass;
        }
    }

    pub fn substeps(&self) -> u32 {
        self.substeps
    }

    /// σ of eq. 31.
    #[inline]
    pub fn injection(&self, measured_position: f64) -> f64 {
        self.gains.mu * tanh((self.position - measured_position) * self.inverse_gamma_e)
    }

    /// One sample: the measured position y, m, and ram force w, N. Integrates the interval
    /// since the previous sample.
    #[inline]
    pub fn update(&mut self, measured_position: f64, measured_force: f64) {
        if !(measured_position.is_finite() && measured_force.is_finite()) {
            return;
        }
        let (y0, w0) = self.previous.unwrap_or((measured_position, measured_force));
        self.previous = Some((measured_position, measured_force));
        let ObserverGains { l1, l2, .. } = self.gains;
        let fraction = 1.0 / f64::from(self.substeps);
        let inverse_mass = 1.0 / self.mass;
        // (An exclusive range: `1..=n` iterates with an extra test per step.)
        for k in 1..self.substeps + 1 {
            // The measurements at the end of this substep, by linear interpolation.
            let f = f64::from(k) * fraction;
            let y = y0 + f * (measured_position - y0);
            let w = w0 + f * (measured_force - w0);
            let sigma = self.injection(y);
            let y_dot = self.velocity - sigma;
            let v_dot = (w - self.load_force) * inverse_mass + l1 * sigma;
            let f_dot = l2 * self.mass * sigma;
            self.position += self.dt * y_dot;
            self.velocity += self.dt * v_dot;
            self.load_force += self.dt * f_dot;
        }
    }
}
