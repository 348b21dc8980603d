//! The few machine-independent helpers generated code calls, in `no_std` form.

pub use excavator_control::math::{distance_to_range, round, wrap_into};

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn angles_wrap_into_their_range() {
        let tau = core::f64::consts::TAU;
        assert!((wrap_into(0.5 + tau, 0.0, 1.0) - 0.5).abs() < 1e-12);
        assert!((wrap_into(-2.5 + tau, -2.6, -0.5) + 2.5).abs() < 1e-12);
        // Nothing lands inside: the nearest shift.
        assert!((wrap_into(3.0, 0.0, 1.0) - 3.0).abs() < 1e-12);
        assert!((wrap_into(-3.0 + tau, -2.76, 0.72) + 3.0).abs() < 1e-12);
        assert_eq!(distance_to_range(2.0, 0.0, 1.0), 1.0);
        assert_eq!(distance_to_range(-0.5, 0.0, 1.0), 0.5);
        assert_eq!(distance_to_range(0.5, 0.0, 1.0), 0.0);
        assert_eq!(round(2.5), 3.0);
        assert_eq!(round(-2.5), -3.0);
    }
}
