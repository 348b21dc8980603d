//! The floating-point functions the `no_std` crates need (core has no `sqrt`, `sin` or
//! `exp`), in one place. The transcendental ones are the `libm` crate's: pure Rust, so a
//! run gives the same results on every target, whatever the platform's C library. `tanh`
//! is ours (below), and the rest are small helpers on top.

/// √x (`libm::sqrt`).
#[inline]
pub fn sqrt(x: f64) -> f64 {
    libm::sqrt(x)
}

/// (sin x, cos x) (`libm::sincos`).
#[inline]
pub fn sin_cos(x: f64) -> (f64, f64) {
    libm::sincos(x)
}

/// e^x (`libm::exp`).
#[inline]
pub fn exp(x: f64) -> f64 {
    libm::exp(x)
}

/// atan2(y, x) (`libm::atan2`).
#[inline]
pub fn atan2(y: f64, x: f64) -> f64 {
    libm::atan2(y, x)
}

/// arccos x (`libm::acos`).
#[inline]
pub fn acos(x: f64) -> f64 {
    libm::acos(x)
}

/// The smallest whole number ≥ x (`libm::ceil`).
#[inline]
pub fn ceil(x: f64) -> f64 {
    libm::ceil(x)
}

/// x rounded to the nearest whole number, half away from zero (`libm::round`).
#[inline]
pub fn round(x: f64) -> f64 {
    libm::round(x)
}

/// tanh, for the observers' injection (eq. 31) and the fuzzy term (eq. 41), ten of them
/// per axis sample: ours, because libm's goes through `expm1` in every branch and takes
/// about twice as long; within 3 ulp of libm's (tested). Below |x| = 0.55, where
/// (1 − e^{−2|x|}) would cancel, the [9/8] Padé approximant of Lambert's continued fraction
/// (truncation error under 1e-18 there); above, (1 − e)/(1 + e) with e = e^{−2|x|} ≤ 1/3;
/// beyond 19.5 tanh is ±1 to double precision.
#[inline]
pub fn tanh(x: f64) -> f64 {
    let a = x.abs();
    if a <= 0.55 {
        let x2 = x * x;
        let numerator = 2_027_025.0 + x2 * (270_270.0 + x2 * (6930.0 + x2 * 36.0));
        let denominator = 2_027_025.0 + x2 * (945_945.0 + x2 * (51_975.0 + x2 * (630.0 + x2)));
        x * numerator / denominator
    } else if a < 19.5 {
        let e = libm::exp(-2.0 * a);
        libm::copysign((1.0 - e) / (1.0 + e), x)
    } else if a.is_nan() {
        x
    } else {
        libm::copysign(1.0, x)
    }
}

/// Whether every value is finite, testing them all rather than stopping at the first that
/// is not: no branch between the tests, for the checks every sample makes of values that
/// are almost always finite.
#[inline]
pub fn all_finite(xs: &[f64]) -> bool {
    xs.iter().fold(true, |finite, x| finite & x.is_finite())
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
    fn all_finite_finds_a_non_finite_value_anywhere() {
        assert!(all_finite(&[]));
        assert!(all_finite(&[0.0, -0.0, f64::MAX, f64::MIN_POSITIVE, -1e300]));
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            for at in 0..5 {
                let mut xs = [1.0, -2.0, 3.0, 0.0, 5.0];
                xs[at] = bad;
                assert!(!all_finite(&xs), "{bad} at {at}");
            }
        }
    }

    /// The distance in units in the last place of `b`.
    fn ulps(a: f64, b: f64) -> f64 {
        if a == b { 0.0 } else { ((a - b) / (b.abs().max(f64::MIN_POSITIVE) * f64::EPSILON)).abs() }
    }

    /// A xorshift64 stream of test arguments from a seed.
    struct Draws(u64);

    impl Draws {
        /// The next state's bits, and a uniform draw from [0, 1) made of them.
        fn next(&mut self) -> (u64, f64) {
            self.0 ^= self.0 << 13;
            self.0 ^= self.0 >> 7;
            self.0 ^= self.0 << 17;
            (self.0, (self.0 >> 11) as f64 / (1u64 << 53) as f64)
        }
    }

    #[test]
    fn tanh_is_within_three_ulp_of_libm_everywhere() {
        let mut draws = Draws(0x2545_F491_4F6C_DD1D);
        let mut worst = (0.0, 0.0);
        for k in 0..2_000_000u32 {
            let (state, u) = draws.next();
            // Uniform over ±30, and over ±0.6 around the branch, and down to 1e-300.
            let x = match k % 3 {
                0 => 60.0 * u - 30.0,
                1 => 1.2 * u - 0.6,
                _ => libm::pow(10.0, -300.0 * u) * if state & 1 == 0 { 1.0 } else { -1.0 },
            };
            let e = ulps(tanh(x), libm::tanh(x));
            if e > worst.0 {
                worst = (e, x);
            }
        }
        assert!(worst.0 <= 3.0, "{} ulp at x = {}", worst.0, worst.1);
        for x in [0.0, -0.0, 0.55, -0.55, 19.5, -19.5, 1e300, -1e300, f64::INFINITY, f64::NEG_INFINITY] {
            assert!(ulps(tanh(x), libm::tanh(x)) <= 3.0, "x = {x}");
        }
        assert!(tanh(f64::NAN).is_nan());
        assert_eq!(tanh(-0.0).to_bits(), (-0.0f64).to_bits());
    }
}
