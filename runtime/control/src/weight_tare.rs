//! The weight tare: the arm's weight calibrated at rest, so that a machine heavier or
//! lighter than its spec does not read its own weight as a contact force.
//!
//! The contact observer estimates the load torque T̂_L against the spec's gravity G(θ); on
//! a machine whose moving masses are α times the spec's, T̂_L carries (α − 1)G(θ) even in
//! free space, and through F̂_e = J⁻ᵀT̂_L (eq. 7) the target impedance yields to it (on the
//! PC05 at α = 1.3, about 570 N and a 57 mm sag before any contact). For the tare's
//! duration after a reset the bucket is taken to hang free: every load the observer reads
//! is weight. Over the second half of it (the first lets the observer settle) α is fitted by
//! least squares, α − 1 = Σ Gᵀ T̂_L / Σ GᵀG, and clipped to the spec's moving-mass bounds
//! (`controller.uncertainty.moving_mass`); from then on the law's model has αG and the
//! contact estimate is T̂_L − (α − 1)G.
//!
//! Either way the joint torque the law asks for is the same: it uses G + T̂_L, split between
//! its model's weight and its contact estimate. The tare only decides which part the target
//! impedance complies with. One scale for all links is exact for a machine whose masses
//! are all off by the same ratio (the placeholder masses of a new spec); a payload or a
//! single wrong link leaves the part of its weight that αG does not fit in the estimate.

use nalgebra::Vector3;

use crate::gains::WeightTareGains;

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WeightTare {
    /// Controller samples the tare lasts; 0 when off.
    samples: u32,
    /// α's bounds, from the moving-mass uncertainty.
    bounds: (f64, f64),
    /// Samples since the reset.
    elapsed: u32,
    /// Σ Gᵀ T̂_L, N²m².
    weight_times_load: f64,
    /// Σ GᵀG, N²m².
    weight_squared: f64,
    /// α, once fitted.
    scale: Option<f64>,
}

impl WeightTare {
    /// The tare for `gains` at the outer law's `sample_time`; off for `None`.
    pub fn new(gains: Option<WeightTareGains>, sample_time: f64) -> WeightTare {
        let (samples, bounds) = match gains {
            Some(g) if g.duration > 0.0 && sample_time > 0.0 => {
                (crate::math::round(g.duration / sample_time).max(2.0) as u32, g.bounds)
            }
            _ => (0, (1.0, 1.0)),
        };
        WeightTare { samples, bounds, elapsed: 0, weight_times_load: 0.0, weight_squared: 0.0, scale: None }
    }

    pub fn reset(&mut self) {
        *self = WeightTare { elapsed: 0, weight_times_load: 0.0, weight_squared: 0.0, scale: None, ..*self };
    }

    /// α: 1 while the tare runs (and when it is off).
    pub fn scale(&self) -> f64 {
        self.scale.unwrap_or(1.0)
    }

    /// Whether the tare is still running (its estimate of the contact force is zero).
    pub fn running(&self) -> bool {
        self.samples > 0 && self.scale.is_none()
    }

    /// One controller sample with the observer's T̂_L and the spec's G(θ), N·m; returns the
    /// contact part of the load torque and the weight the law's model should have.
    pub fn split(&mut self, load_torque: Vector3<f64>, gravity: Vector3<f64>) -> (Vector3<f64>, Vector3<f64>) {
        if !self.running() {
            let excess = self.scale() - 1.0;
            return (load_torque - gravity * excess, gravity * self.scale());
        }
        self.elapsed += 1;
        if self.elapsed > self.samples / 2 {
            self.weight_times_load += gravity.dot(&load_torque);
            self.weight_squared += gravity.dot(&gravity);
        }
        if self.elapsed >= self.samples {
            let fitted = 1.0 + self.weight_times_load / self.weight_squared;
            // A machine without weight (GᵀG = 0) or a non-finite sum keeps the spec's.
            let (lo, hi) = self.bounds;
            // max then min rather than clamp, which panics on bounds out of order.
            self.scale = Some(if fitted.is_finite() { fitted.max(lo).min(hi) } else { 1.0 });
        }
        (Vector3::zeros(), gravity + load_torque)
    }
}
