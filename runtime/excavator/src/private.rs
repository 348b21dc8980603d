//! What only the code `machine!` generates calls: the machine-independent helpers and the
//! bundles of sines, cosines and link vectors its inline helpers pass each other. Not an
//! API: hidden from the docs, and free to change with the emitter.

pub use excavator_control::math::{acos, atan2, distance_to_range, round, sin_cos, sqrt, wrap_into};

use excavator_control::KinematicsError;

/// The CAN codec the generated `can` modules run on.
#[path = "codec.rs"]
pub mod codec;

/// sin and cos of the relative angles α₃, α₄ and α₃ + α₄ (what D and C depend on).
#[derive(Clone, Copy, Debug)]
pub struct Relative {
    pub s3: f64,
    pub c3: f64,
    pub s4: f64,
    pub c4: f64,
    pub s34: f64,
    pub c34: f64,
}

impl Relative {
    /// The bundle from its fields in their order.
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    pub const fn new(s3: f64, c3: f64, s4: f64, c4: f64, s34: f64, c34: f64) -> Relative {
        Relative { s3, c3, s4, c4, s34, c34 }
    }
}

/// sin and cos of the absolute angles φ₂ = α₂, φ₂₃ = α₂ + α₃ and φ₂₃₄ = α₂ + α₃ + α₄ (what
/// the positions and G depend on).
#[derive(Clone, Copy, Debug)]
pub struct Absolute {
    pub s2: f64,
    pub c2: f64,
    pub s23: f64,
    pub c23: f64,
    pub s234: f64,
    pub c234: f64,
}

impl Absolute {
    /// The bundle from its fields in their order.
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    pub const fn new(s2: f64, c2: f64, s23: f64, c23: f64, s234: f64, c234: f64) -> Absolute {
        Absolute { s2, c2, s23, c23, s234, c234 }
    }
}

/// The link vectors O₂ − O₁, O₃ − O₂, O₄ − O₃ in the base frame and their partial sums
/// O₄ − O₂, O₄ − O₁, m.
#[derive(Clone, Copy, Debug)]
pub struct Links {
    pub x12: f64,
    pub z12: f64,
    pub x23: f64,
    pub z23: f64,
    pub x34: f64,
    pub z34: f64,
    pub x24: f64,
    pub z24: f64,
    pub x14: f64,
    pub z14: f64,
}

impl Links {
    /// The bundle from its fields in their order.
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    pub const fn new(
        x12: f64,
        z12: f64,
        x23: f64,
        z23: f64,
        x34: f64,
        z34: f64,
        x24: f64,
        z24: f64,
        x14: f64,
        z14: f64,
    ) -> Links {
        Links { x12, z12, x23, z23, x34, z34, x24, z24, x14, z14 }
    }
}

/// The absolute angular rates ω₂, ω₃, ω₄ (rad/s) and each link vector times its rate, with
/// their partial sums, m/s.
#[derive(Clone, Copy, Debug)]
pub struct Rates {
    pub w2: f64,
    pub w3: f64,
    pub w4: f64,
    pub wx12: f64,
    pub wz12: f64,
    pub wx23: f64,
    pub wz23: f64,
    pub wx34: f64,
    pub wz34: f64,
    pub wx24: f64,
    pub wz24: f64,
    pub wx14: f64,
    pub wz14: f64,
}

impl Rates {
    /// The bundle from its fields in their order.
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    pub const fn new(
        w2: f64,
        w3: f64,
        w4: f64,
        wx12: f64,
        wz12: f64,
        wx23: f64,
        wz23: f64,
        wx34: f64,
        wz34: f64,
        wx24: f64,
        wz24: f64,
        wx14: f64,
        wz14: f64,
    ) -> Rates {
        Rates { w2, w3, w4, wx12, wz12, wx23, wz23, wx34, wz34, wx24, wz24, wx14, wz14 }
    }
}

/// acos c, the angle of a two-pin cylinder's triangle whose cosine `c` the law of cosines
/// gives for its position `y`, or, when |c| > 1, that the linkage cannot close there.
#[inline(always)]
pub fn closing_angle(cylinder: usize, y: f64, c: f64) -> Result<f64, KinematicsError> {
    if !(-1.0..=1.0).contains(&c) {
        return Err(KinematicsError::LinkageCannotClose { cylinder, position: y });
    }
    Ok(acos(c))
}

/// The cylinder length for a position `y` of cylinder `cylinder` (`y + retracted`), or why
/// there is none: `y` not finite, or outside [0, stroke].
#[inline(always)]
pub fn cylinder_length(cylinder: usize, y: f64, stroke: f64, retracted: f64) -> Result<f64, KinematicsError> {
    if !y.is_finite() {
        return Err(KinematicsError::NotFinite);
    }
    if !(0.0..=stroke).contains(&y) {
        return Err(KinematicsError::OutsideStroke { cylinder, position: y, stroke });
    }
    Ok(y + retracted)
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

    #[test]
    fn a_linkage_closes_where_the_cosine_is_one_at_most() {
        assert_eq!(closing_angle(0, 0.1, 1.0), Ok(0.0));
        assert_eq!(closing_angle(1, 0.1, 1.5), Err(KinematicsError::LinkageCannotClose { cylinder: 1, position: 0.1 }));
    }

    #[test]
    fn a_cylinder_length_is_inside_the_stroke() {
        assert_eq!(cylinder_length(1, 0.2, 0.5, 1.0), Ok(1.2));
        assert_eq!(cylinder_length(1, f64::NAN, 0.5, 1.0), Err(KinematicsError::NotFinite));
        assert_eq!(
            cylinder_length(2, 0.6, 0.5, 1.0),
            Err(KinematicsError::OutsideStroke { cylinder: 2, position: 0.6, stroke: 0.5 })
        );
    }
}
