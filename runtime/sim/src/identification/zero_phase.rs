//! Zero-phase low-pass filtering and differentiation. A second-order Butterworth section
//! is run forwards and then backwards over the whole log (as MATLAB's and SciPy's
//! `filtfilt`): the two passes' phase shifts cancel, so the filtered signal does not lag,
//! and its gain is |H|², 4th-order roll-off with −6 dB at the cutoff. θ̇ and θ̈ are central
//! differences of the filtered angles. The joint torques go through the same filter, so
//! that both sides of τ = Y(θ, θ̇, θ̈)·π see the same attenuation of what the excitation
//! does not contain (encoder quantisation, the oil column's ringing).

/// Coefficients of one Butterworth low-pass biquad (bilinear transform, prewarped).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LowPass {
    b: [f64; 3],
    a: [f64; 2],
}

impl LowPass {
    /// Cutoff `cutoff` Hz at sample time `dt` s; `None` unless the cutoff is below Nyquist.
    pub fn new(cutoff: f64, dt: f64) -> Option<LowPass> {
        if !(cutoff > 0.0 && dt > 0.0 && cutoff * dt < 0.5) {
            return None;
        }
        let k = (std::f64::consts::PI * cutoff * dt).tan();
        let q = std::f64::consts::FRAC_1_SQRT_2;
        let norm = 1.0 / (1.0 + k / q + k * k);
        let b0 = k * k * norm;
        Some(LowPass { b: [b0, 2.0 * b0, b0], a: [2.0 * (k * k - 1.0) * norm, (1.0 - k / q + k * k) * norm] })
    }

    /// One pass over `x` in place, starting at rest at its first value (so that a signal
    /// that does not start at zero has no start-up transient).
    fn pass(&self, x: &mut [f64]) {
        let Some(&x0) = x.first() else { return };
        // Direct form II transposed, its state at the steady state of input x0.
        let (mut z1, mut z2) = (x0 * (1.0 - self.b[0]), x0 * (self.b[2] - self.a[1]));
        for v in x.iter_mut() {
            let input = *v;
            let out = self.b[0] * input + z1;
            z1 = self.b[1] * input - self.a[0] * out + z2;
            z2 = self.b[2] * input - self.a[1] * out;
            *v = out;
        }
    }

    /// Forwards, then backwards: zero phase.
    pub fn filtfilt(&self, x: &mut [f64]) {
        self.pass(x);
        x.reverse();
        self.pass(x);
        x.reverse();
    }
}

/// The filtered signal's value, first and second derivative at sample `k` (central
/// differences; 0 < k < len − 1).
pub fn derivatives(x: &[f64], k: usize, dt: f64) -> [f64; 3] {
    [x[k], (x[k + 1] - x[k - 1]) / (2.0 * dt), (x[k + 1] - 2.0 * x[k] + x[k - 1]) / (dt * dt)]
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sine(f: f64, dt: f64, n: usize) -> Vec<f64> {
        (0..n).map(|k| (std::f64::consts::TAU * f * k as f64 * dt).sin()).collect()
    }

    #[test]
    fn a_slow_sine_passes_without_lag_and_a_fast_one_is_removed() {
        let dt = 0.01;
        let filter = LowPass::new(4.0, dt).unwrap();
        let mut slow = sine(0.5, dt, 2000);
        filter.filtfilt(&mut slow);
        let ideal = sine(0.5, dt, 2000);
        // Away from the ends, the 0.5 Hz sine is itself to within the filter's |H|² there.
        let worst = (300..1700).map(|k| (slow[k] - ideal[k]).abs()).fold(0.0, f64::max);
        assert!(worst < 1e-3, "{worst}");
        let mut fast = sine(20.0, dt, 2000);
        filter.filtfilt(&mut fast);
        let left = (300..1700).map(|k| fast[k].abs()).fold(0.0, f64::max);
        assert!(left < 0.01, "{left}");
    }

    #[test]
    fn the_derivatives_of_a_filtered_parabola_are_its_own() {
        let dt = 0.01;
        let mut x: Vec<f64> = (0..1000).map(|k| 0.3 * (k as f64 * dt).powi(2)).collect();
        LowPass::new(4.0, dt).unwrap().filtfilt(&mut x);
        let [_, v, a] = derivatives(&x, 500, dt);
        assert!((v - 0.6 * 5.0).abs() < 1e-3 && (a - 0.6).abs() < 1e-3, "{v} {a}");
    }

    #[test]
    fn a_cutoff_at_or_above_nyquist_is_refused() {
        assert!(LowPass::new(50.0, 0.01).is_none());
        assert!(LowPass::new(0.0, 0.01).is_none());
        assert!(LowPass::new(f64::NAN, 0.01).is_none());
    }
}
