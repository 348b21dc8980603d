//! The floating-point functions `no_std` code needs (core has no `sqrt` or `sin`), in one
//! place: pure-Rust libm, the same results on every target.

#[inline]
pub fn sqrt(x: f64) -> f64 {
    libm::sqrt(x)
}

#[inline]
pub fn sin_cos(x: f64) -> (f64, f64) {
    libm::sincos(x)
}

#[inline]
pub fn exp(x: f64) -> f64 {
    libm::exp(x)
}

#[inline]
pub fn tanh(x: f64) -> f64 {
    libm::tanh(x)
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
