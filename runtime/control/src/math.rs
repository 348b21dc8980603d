//! The floating-point functions `no_std` code needs (core has no `sqrt` or `sin`), in one
//! place: pure-Rust libm, the same results on every target.

#[inline]
pub fn sqrt(x: f64) -> f64 {
    libm::sqrt(x)
}

/// (sin x, cos x), bit for bit libm's `sincos` (fdlibm's kernels and argument reduction),
/// with the work for |x| ≤ 5π/4, where the joint angles and the linkage's angles lie, inline
/// at each of the generated code's call sites (about five a sample in the default run): the
/// calls into libm and its reduction cost some 6 of each call's 80 instructions, and two
/// inline calls overlap. Elsewhere (larger arguments, those so close to ±π/2 or ±π that
/// fdlibm reduces them in more rounds, tiny ones, NaN and infinities) it is libm's.
#[inline(always)]
pub fn sin_cos(x: f64) -> (f64, f64) {
    let high = (x.to_bits() >> 32) as u32 & 0x7fff_ffff;
    if (0x3e46_a09e..=0x3fe9_21fb).contains(&high) {
        // 2^-27·√2 ≤ |x| ≤ π/4: no reduction.
        return (kernel_sin(x, 0.0, false), kernel_cos(x, 0.0));
    }
    if high > 0x400f_6a7a || high & 0xf_ffff == 0x9_21fb || high < 0x3e46_a09e {
        return libm::sincos(x);
    }
    // π/4 < |x| ≤ 5π/4: x less one or two quarter turns, in fdlibm's two parts (85 bits).
    let half_turn = high > 0x4002_d97c;
    let (head, tail) = if half_turn { (2.0 * PIO2_HEAD, 2.0 * PIO2_TAIL) } else { (PIO2_HEAD, PIO2_TAIL) };
    let (head, tail) = if x < 0.0 { (-head, -tail) } else { (head, tail) };
    let z = x - head;
    let y0 = z - tail;
    let y1 = (z - y0) - tail;
    let (s, c) = (kernel_sin(y0, y1, true), kernel_cos(y0, y1));
    match (half_turn, x < 0.0) {
        (true, _) => (-s, -c),
        (false, false) => (c, -s),
        (false, true) => (-c, s),
    }
}

/// π/2 in fdlibm's two parts, by their bits: the first 33 bits, and the rest.
const PIO2_HEAD: f64 = f64::from_bits(0x3FF921FB_54400000);
const PIO2_TAIL: f64 = f64::from_bits(0x3DD0B461_1A626331);

/// fdlibm's `__kernel_sin` on [−π/4, π/4]: sin(x + y) for a reduced argument x with its
/// tail y (`with_tail`), a degree-13 odd polynomial.
#[inline(always)]
fn kernel_sin(x: f64, y: f64, with_tail: bool) -> f64 {
    const S: [f64; 6] = [
        -f64::from_bits(0x3FC55555_55555549),
        f64::from_bits(0x3F811111_1110F8A6),
        -f64::from_bits(0x3F2A01A0_19C161D5),
        f64::from_bits(0x3EC71DE3_57B1FE7D),
        -f64::from_bits(0x3E5AE5E6_8A2B9CEB),
        f64::from_bits(0x3DE5D93A_5ACFD57C),
    ];
    let z = x * x;
    let w = z * z;
    let r = S[1] + z * (S[2] + z * S[3]) + z * w * (S[4] + z * S[5]);
    let v = z * x;
    if with_tail { x - ((z * (0.5 * y - v * r) - y) - v * S[0]) } else { x + v * (S[0] + z * r) }
}

/// fdlibm's `__kernel_cos` on [−π/4, π/4]: cos(x + y), a degree-14 even polynomial.
#[inline(always)]
fn kernel_cos(x: f64, y: f64) -> f64 {
    const C: [f64; 6] = [
        f64::from_bits(0x3FA55555_5555554C),
        -f64::from_bits(0x3F56C16C_16C15177),
        f64::from_bits(0x3EFA01A0_19CB1590),
        -f64::from_bits(0x3E927E4F_809C52AD),
        f64::from_bits(0x3E21EE9E_BDB4B1C4),
        -f64::from_bits(0x3DA8FAE9_BE8838D4),
    ];
    let z = x * x;
    let w = z * z;
    let r = z * (C[0] + z * (C[1] + z * C[2])) + w * w * (C[3] + z * (C[4] + z * C[5]));
    let hz = 0.5 * z;
    let w = 1.0 - hz;
    w + (((1.0 - w) - hz) + (z * r - x * y))
}

#[inline]
pub fn exp(x: f64) -> f64 {
    libm::exp(x)
}

/// tanh, for the observers' injection (eq. 31) and the fuzzy term (eq. 41), which take
/// ten of them per axis sample: twice as fast as libm's, whose every branch goes through
/// `expm1`, and within 3 ulp of it (tested). Below |x| = 0.55, where (1 − e^{−2|x|})
/// would cancel, the [9/8] Padé approximant of Lambert's continued fraction (truncation
/// error under 1e-18 there); above, (1 − e)/(1 + e) with e = e^{−2|x|} ≤ 1/3; beyond 19.5
/// tanh is ±1 to double precision.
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

#[inline]
pub fn atan2(y: f64, x: f64) -> f64 {
    libm::atan2(y, x)
}

#[inline]
pub fn acos(x: f64) -> f64 {
    libm::acos(x)
}

#[inline]
pub fn ceil(x: f64) -> f64 {
    libm::ceil(x)
}

/// x rounded half away from zero, bit for bit libm's `round` (trunc(x + copysign(0.5 −
/// ε/4, x))) with the truncation an integer conversion, inline: libm's call took as long
/// as the rest of the inverse kinematics' angle wrapping (`wrap_into`).
#[inline]
pub fn round(x: f64) -> f64 {
    // From 2^52 on every double is an integer (and NaN and ±∞ are their own rounding).
    if x.abs() < 4_503_599_627_370_496.0 {
        let shifted = x + libm::copysign(0.5 - 0.25 * f64::EPSILON, x);
        libm::copysign(shifted as i64 as f64, x)
    } else {
        x
    }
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

    #[test]
    fn sin_cos_is_libms_bit_for_bit() {
        let mut state = 0x9E37_79B9_7F4A_7C15u64;
        let mut next = || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        let same = |x: f64| {
            let (s, c) = sin_cos(x);
            let (ls, lc) = libm::sincos(x);
            assert!(s.to_bits() == ls.to_bits() || (s.is_nan() && ls.is_nan()), "sin {x:e}: {s:e} against {ls:e}");
            assert!(c.to_bits() == lc.to_bits() || (c.is_nan() && lc.is_nan()), "cos {x:e}: {c:e} against {lc:e}");
        };
        for k in 0..3_000_000u32 {
            let u = next();
            same(match k % 4 {
                // Over ±4 rad, the inline range and a little past it; over ±30; near
                // the branch points; and down to 1e-300.
                0 => 8.0 * u - 4.0,
                1 => 60.0 * u - 30.0,
                2 => {
                    let at = [
                        core::f64::consts::FRAC_PI_4,
                        3.0 * core::f64::consts::FRAC_PI_4,
                        5.0 * core::f64::consts::FRAC_PI_4,
                    ];
                    at[(k / 4 % 3) as usize] * if k & 8 == 0 { 1.0 } else { -1.0 } * (1.0 + 1e-6 * (u - 0.5))
                }
                _ => libm::pow(10.0, -300.0 * u) * if k & 4 == 0 { 1.0 } else { -1.0 },
            });
        }
        let pi = core::f64::consts::PI;
        for x in [0.0, -0.0, pi / 4.0, pi / 2.0, -pi / 2.0, pi, -pi, 1.25 * pi, 1e300, f64::MIN_POSITIVE] {
            for x in [x, f64::from_bits(x.to_bits() + 1), f64::from_bits(x.to_bits().saturating_sub(1))] {
                same(x);
                same(-x);
            }
        }
        for x in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            same(x);
        }
    }

    #[test]
    fn round_is_libms_bit_for_bit() {
        let mut state = 0x2545_F491_4F6C_DD1Du64;
        let same = |x: f64| {
            let (r, l) = (round(x), libm::round(x));
            assert!(r.to_bits() == l.to_bits() || (r.is_nan() && l.is_nan()), "{x:e}: {r:e} against {l:e}");
        };
        for k in 0..1_000_000u32 {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            let u = (state >> 11) as f64 / (1u64 << 53) as f64;
            let sign = if state & 1 == 0 { 1.0 } else { -1.0 };
            same(
                sign * match k % 3 {
                    0 => 10.0 * u,
                    // Halves and their neighbours.
                    1 => f64::from_bits(((state >> 20) as f64 % 1000.0 + 0.5).to_bits() + (state >> 60) - 8),
                    _ => libm::pow(2.0, 60.0 * u),
                },
            );
        }
        for x in [0.0, 0.5, 0.499_999_999_999_999_94, 1.5, 2.5, 4_503_599_627_370_495.5, 4_503_599_627_370_496.0, 1e300]
        {
            same(x);
            same(-x);
        }
        for x in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY, f64::MIN_POSITIVE] {
            same(x);
            same(-x);
        }
    }

    #[test]
    fn tanh_is_within_three_ulp_of_libm_everywhere() {
        let mut state = 0x2545_F491_4F6C_DD1Du64;
        let mut worst = (0.0, 0.0);
        for k in 0..2_000_000u32 {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            let u = (state >> 11) as f64 / (1u64 << 53) as f64;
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
