//! The few machine-independent helpers generated code calls, in `no_std` form.

/// x rounded half away from zero.
#[inline]
pub fn round(x: f64) -> f64 {
    libm::round(x)
}

/// How far x lies outside [lower, upper]; 0 inside.
#[inline]
pub fn distance_to_range(x: f64, lower: f64, upper: f64) -> f64 {
    if x < lower {
        lower - x
    } else if x > upper {
        x - upper
    } else {
        0.0
    }
}

/// The angle `theta` shifted by whole turns into [lower, upper] if possible, otherwise the
/// shift that lands nearest to the range: the turn nearest the range's middle, or one
/// either side of it (the first of equals).
#[inline]
pub fn wrap_into(theta: f64, lower: f64, upper: f64) -> f64 {
    let tau = core::f64::consts::TAU;
    let turns = round((0.5 * (lower + upper) - theta) / tau);
    let centre = theta + turns * tau;
    let mut best = centre;
    let mut gap = distance_to_range(centre, lower, upper);
    for candidate in [centre - tau, centre + tau] {
        let d = distance_to_range(candidate, lower, upper);
        if d < gap {
            best = candidate;
            gap = d;
        }
    }
    best
}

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
