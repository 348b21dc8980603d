//! The bucket's payload, estimated on line (issue 22): the part of the contact estimate
//! F̂_e (eq. 7, after the weight tare) that pulls along gravity, as a mass,
//! m̂_p = Σ λᵏ (F̂_e·û)|g| / Σ λᵏ |g|² with û the unit vector up: an exponentially weighted
//! least-squares fit of F̂_e·û = m_p|g| (a recursive least-squares filter of one
//! parameter, forgetting with time constant [`PAYLOAD_TIME_CONSTANT`]).
//!
//! In the soil F̂_e is the soil's reaction and m̂_p means nothing; once the bucket is out
//! and held or moved slowly, F̂_e is the payload's weight and m̂_p converges to it within a
//! few time constants. The payload's acceleration is left out of the model: at the tasks'
//! speeds after a dig it is below a per cent of g.

use nalgebra::Vector3;

/// How far back the estimate remembers, s.
pub const PAYLOAD_TIME_CONSTANT: f64 = 0.5;

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PayloadEstimator {
    /// λ per controller sample.
    forgetting: f64,
    /// Σ λᵏ |g|², m²/s⁴.
    information: f64,
    /// Σ λᵏ (F̂_e·û)|g|, N·m/s².
    correlation: f64,
}

impl PayloadEstimator {
    /// For an outer law sampled every `sample_time` s.
    pub fn new(sample_time: f64) -> PayloadEstimator {
        let forgetting = if sample_time > 0.0 { crate::math::exp(-sample_time / PAYLOAD_TIME_CONSTANT) } else { 0.0 };
        PayloadEstimator { forgetting, information: 0.0, correlation: 0.0 }
    }

    pub fn reset(&mut self) {
        self.information = 0.0;
        self.correlation = 0.0;
    }

    /// One controller sample: F̂_e (N; its x and z) and gravity (m/s², x and z in the base
    /// frame). Returns the estimate, kg.
    pub fn update(&mut self, tip_force: &Vector3<f64>, gravity: [f64; 2]) -> f64 {
        let g = crate::math::sqrt(gravity[0] * gravity[0] + gravity[1] * gravity[1]);
        if g > 0.0 {
            let up = -(tip_force[0] * gravity[0] + tip_force[1] * gravity[1]) / g;
            self.information = self.forgetting * self.information + g * g;
            self.correlation = self.forgetting * self.correlation + up * g;
        }
        self.estimate()
    }

    /// m̂_p, kg; 0 before the first sample.
    pub fn estimate(&self) -> f64 {
        if self.information > 0.0 { self.correlation / self.information } else { 0.0 }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_steady_weight_is_read_as_its_mass_and_forgotten_at_the_time_constant() {
        let mut p = PayloadEstimator::new(0.01);
        let g = [0.0, -9.81];
        for _ in 0..300 {
            p.update(&Vector3::new(0.0, 42.5 * 9.81, 0.0), g);
        }
        assert!((p.estimate() - 42.5).abs() < 1e-9, "{}", p.estimate());
        // Emptied: after one time constant the old payload weighs e⁻¹ of the estimate.
        for _ in 0..50 {
            p.update(&Vector3::zeros(), g);
        }
        assert!((p.estimate() / 42.5 - (-1.0f64).exp()).abs() < 0.01, "{}", p.estimate());
        p.reset();
        assert_eq!(p.estimate(), 0.0);
    }
}
