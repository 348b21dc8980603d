//! The electrohydraulic cylinder of Section 4.1: the chamber-pressure dynamics of eq. 25
//! (with the leakage sign corrected) and the coefficients of its force form, eq. 28 (with
//! the spurious A₁ in a₂₂ and b₂ removed). See `docs/paper-notes.md`.

use crate::math::sqrt;
use crate::parameters::{CylinderParameters, HydraulicParameters};

/// sgn(Δp)·√|Δp|: the orifice law's root, protected against a pressure drop that has
/// turned negative (P₁ > P_S under an external load, parameter notes §9.10).
pub fn signed_sqrt(dp: f64) -> f64 {
    if dp >= 0.0 { sqrt(dp) } else { -sqrt(-dp) }
}

/// F = A₁P₁ − A₂P₂ (eq. 27), N.
pub fn ram_force(c: &CylinderParameters, p1: f64, p2: f64) -> f64 {
    c.head_area * p1 - c.annulus_area * p2
}

/// Chamber volumes V₁ = A₁y + V_h and V₂ = A₂(L − y) + V_h, m³.
pub fn chamber_volumes(c: &CylinderParameters, y: f64) -> (f64, f64) {
    (c.head_area * y + c.hose_volume, c.annulus_area * (c.stroke - y) + c.hose_volume)
}

/// The valve flows (Q₁ into the head side, Q₂ out of the rod side), m³/s, for the spool
/// command `u` in volts (eqs. 24–26: s(x_v) may be evaluated on u since K_v > 0).
pub fn valve_flows(c: &CylinderParameters, h: &HydraulicParameters, u: f64, p1: f64, p2: f64) -> (f64, f64) {
    // For u < 0, k < 0: both flows change sign (head side → tank, supply → rod side).
    let k = c.flow_gain * u;
    let (head, rod) = orifice_roots(h, p1, p2, u);
    (k * head, k * rod)
}

/// Ṗ₁, Ṗ₂ of eq. 25, Pa/s, with the rod side *gaining* the leakage C_ip(P₁ − P₂) that
/// the head side loses (the printed sign is a typo, parameter notes §9.1).
pub fn pressure_rates(
    c: &CylinderParameters,
    h: &HydraulicParameters,
    y: f64,
    v: f64,
    p1: f64,
    p2: f64,
    u: f64,
) -> (f64, f64) {
    let (v1, v2) = chamber_volumes(c, y);
    let (q1, q2) = valve_flows(c, h, u, p1, p2);
    let leak = h.internal_leakage * (p1 - p2);
    let p1_dot = h.bulk_modulus / v1 * (q1 - leak - c.head_area * v);
    let p2_dot = -h.bulk_modulus / v2 * (q2 - leak - c.annulus_area * v);
    (p1_dot, p2_dot)
}

/// The coefficients of eq. 28 at one state: Ḟ = a₁₂v + a₁₃F + a₁₄P₁ + b₁u and
/// Ṗ₁ = a₂₂v + a₂₃F + a₂₄P₁ + b₂u.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ForceModel {
    pub a12: f64,
    pub a13: f64,
    pub a14: f64,
    pub a22: f64,
    pub a23: f64,
    pub a24: f64,
    pub b1: f64,
    pub b2: f64,
}

/// Eq. 28, corrected: a₂₂ = −A₁β_e/V₁ and b₂ = β_eK/V₁[…] (no extra A₁). `u` only selects
/// the flow direction (eq. 26). Inline: the cylinder controller uses four of the eight
/// coefficients, and the rest then cost nothing.
#[inline]
pub fn force_model(c: &CylinderParameters, h: &HydraulicParameters, y: f64, p1: f64, p2: f64, u: f64) -> ForceModel {
    let (a1, a2, beta) = (c.head_area, c.annulus_area, h.bulk_modulus);
    let (r1, r2) = reciprocal_volumes(c, y);
    let roots = orifice_roots(h, p1, p2, u);
    let leakage = beta * h.internal_leakage;
    let a13 = -(a1 / a2 * r1 + r2) * leakage;
    let a23 = -(r1 / a2) * leakage;
    ForceModel {
        a12: -(a1 * a1 * r1 + a2 * a2 * r2) * beta,
        a13,
        a14: a13 * (a2 - a1),
        a22: -a1 * beta * r1,
        a23,
        a24: a23 * (a2 - a1),
        b1: b1_of(c, h, (r1, r2), roots),
        b2: beta * c.flow_gain * r1 * roots.0,
    }
}

/// b₁ of eq. 28 alone, for the flow direction of `u` (the a-coefficients do not depend on
/// it: the cylinder controller tries the other direction with this).
#[inline]
pub fn valve_gain(c: &CylinderParameters, h: &HydraulicParameters, y: f64, p1: f64, p2: f64, u: f64) -> f64 {
    b1_of(c, h, reciprocal_volumes(c, y), orifice_roots(h, p1, p2, u))
}

/// 1/V₁, 1/V₂: the controller evaluates eq. 28 every axis sample, with two divisions
/// instead of ten.
fn reciprocal_volumes(c: &CylinderParameters, y: f64) -> (f64, f64) {
    let (v1, v2) = chamber_volumes(c, y);
    (1.0 / v1, 1.0 / v2)
}

/// √Δp across the head-side and the rod-side land for the flow direction of `u` (eq. 26):
/// supply → head side and rod side → tank for u ≥ 0, the other lands for u < 0.
fn orifice_roots(h: &HydraulicParameters, p1: f64, p2: f64, u: f64) -> (f64, f64) {
    if u >= 0.0 {
        (signed_sqrt(h.supply_pressure - p1), signed_sqrt(p2 - h.tank_pressure))
    } else {
        (signed_sqrt(p1 - h.tank_pressure), signed_sqrt(h.supply_pressure - p2))
    }
}

fn b1_of(c: &CylinderParameters, h: &HydraulicParameters, (r1, r2): (f64, f64), (head, rod): (f64, f64)) -> f64 {
    h.bulk_modulus * c.flow_gain * (c.head_area * r1 * head + c.annulus_area * r2 * rod)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cylinder() -> (CylinderParameters, HydraulicParameters) {
        let bore: f64 = 0.055;
        let rod: f64 = 0.035;
        let c = CylinderParameters {
            head_area: core::f64::consts::FRAC_PI_4 * bore * bore,
            annulus_area: core::f64::consts::FRAC_PI_4 * (bore * bore - rod * rod),
            stroke: 0.46,
            retracted_length: 0.94,
            hose_volume: 1e-4,
            moving_mass: 1500.0,
            coulomb_friction: 200.0,
            viscous_friction: 2000.0,
            breakaway_friction: 240.0,
            breakaway_velocity: 0.01,
            load_pin: true,
            flow_gain: 1.8e-8,
            voltage_min: -10.0,
            voltage_max: 10.0,
            spool_time_constant: 0.0,
        };
        let h = HydraulicParameters {
            supply_pressure: 16e6,
            tank_pressure: 0.0,
            relief_pressure: 17.5e6,
            bulk_modulus: 1e9,
            internal_leakage: 5e-13,
        };
        (c, h)
    }

    /// Eq. 28 is eq. 25 rewritten with F as a state: both must give the same Ḟ and Ṗ₁.
    #[test]
    fn the_force_form_agrees_with_the_pressure_form() {
        let (c, h) = cylinder();
        for (y, v, p1, p2, u) in [
            (0.1, 0.05, 6e6, 3e6, 2.0),
            (0.3, -0.1, 2e6, 9e6, -4.0),
            (0.2, 0.0, 17e6, 1e6, 1.0),
            (0.05, 0.2, 5e5, 5e5, -0.5),
        ] {
            let (p1d, p2d) = pressure_rates(&c, &h, y, v, p1, p2, u);
            let f_dot = c.head_area * p1d - c.annulus_area * p2d;
            let m = force_model(&c, &h, y, p1, p2, u);
            let f = ram_force(&c, p1, p2);
            let f_dot_28 = m.a12 * v + m.a13 * f + m.a14 * p1 + m.b1 * u;
            let p1_dot_28 = m.a22 * v + m.a23 * f + m.a24 * p1 + m.b2 * u;
            assert!((f_dot - f_dot_28).abs() <= 1e-9 * f_dot.abs().max(1.0), "{f_dot} vs {f_dot_28}");
            assert!((p1d - p1_dot_28).abs() <= 1e-9 * p1d.abs().max(1.0), "{p1d} vs {p1_dot_28}");
        }
    }

    /// Leakage moves oil from the high-pressure to the low-pressure chamber.
    #[test]
    fn leakage_flows_from_high_to_low_pressure() {
        let (c, h) = cylinder();
        let (p1d, p2d) = pressure_rates(&c, &h, 0.2, 0.0, 10e6, 2e6, 0.0);
        assert!(p1d < 0.0 && p2d > 0.0, "{p1d} {p2d}");
    }

    #[test]
    fn a_positive_command_extends() {
        let (c, h) = cylinder();
        let (q1, q2) = valve_flows(&c, &h, 5.0, 5e6, 5e6);
        assert!(q1 > 0.0 && q2 > 0.0);
        let (p1d, p2d) = pressure_rates(&c, &h, 0.2, 0.0, 5e6, 5e6, 5.0);
        assert!(p1d > 0.0 && p2d < 0.0);
    }
}
