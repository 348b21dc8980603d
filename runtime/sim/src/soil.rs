//! The ground and the soil's resistance to the bucket.
//!
//! While the tip is below the ground, the soil resists with a tangential force F_t against
//! the cutting motion and a normal force F_n = ψF_t (eq. 3) at a right angle to it. F_t
//! comes from one of two models:
//! - the paper's eq. 2, F_t = k₁bh, with the specific digging force k₁, the bucket width b
//!   and the depth of cut h;
//! - the Fundamental Earthmoving Equation (Reece 1964, McKyes 1985) for a flat tool of
//!   width w at depth d and rake angle α:
//!   F = w(γd²N_γ + c·d·N_c + q·d·N_q + c_a·d·N_a), the N-factors from the failure-plane
//!   angle β that minimises F (passive failure).
//!
//! Soil cut by the bucket fills it (payload), up to its heaped capacity.

use std::f64::consts::PI;

/// The ground surface z(x) in the base frame: piecewise linear through its points, flat
/// beyond the ends.
#[derive(Clone, Debug, PartialEq)]
pub struct Ground {
    points: Vec<(f64, f64)>,
}

impl Ground {
    pub fn flat(z: f64) -> Ground {
        Ground { points: vec![(0.0, z)] }
    }

    /// Through `points` (x, z), sorted by x; `None` if empty or not finite.
    pub fn profile(mut points: Vec<(f64, f64)>) -> Option<Ground> {
        if points.is_empty() || points.iter().any(|(x, z)| !x.is_finite() || !z.is_finite()) {
            return None;
        }
        points.sort_by(|a, b| a.0.total_cmp(&b.0));
        Some(Ground { points })
    }

    #[inline]
    pub fn height(&self, x: f64) -> f64 {
        let p = &self.points;
        let first = p[0];
        let last = p[p.len() - 1];
        if x <= first.0 {
            return first.1;
        }
        if x >= last.0 {
            return last.1;
        }
        let i = p.partition_point(|q| q.0 <= x);
        let (a, b) = (p[i - 1], p[i]);
        a.1 + (b.1 - a.1) * (x - a.0) / (b.0 - a.0)
    }
}

/// How F_t is computed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ResistanceModel {
    /// Eq. 2: F_t = k₁bh; k₁ in N/m².
    SpecificDiggingForce { k1: f64 },
    /// The Fundamental Earthmoving Equation.
    Fundamental {
        /// γ, N/m³.
        unit_weight: f64,
        /// c, Pa.
        cohesion: f64,
        /// φ, rad.
        friction_angle: f64,
        /// δ, rad.
        tool_friction_angle: f64,
        /// c_a, Pa.
        adhesion: f64,
        /// q, Pa.
        surcharge: f64,
    },
}

/// A soil: its resistance model, the normal/tangential ratio ψ of eq. 3, and its density
/// (for the payload).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Soil {
    pub name: &'static str,
    pub model: ResistanceModel,
    /// ψ = F_n/F_t, 0.1–0.45 (eq. 3).
    pub psi: f64,
    /// kg/m³.
    pub density: f64,
}

fn deg(d: f64) -> f64 {
    d * PI / 180.0
}

/// The named soils. Sources: the parameter notes §6 (k₁ and FEE inputs for sandy loam,
/// Wong's table of c and φ for the clay, and textbook values for gravel); every number not
/// in the notes is an engineering estimate.
pub const PRESETS: &[Soil] = &[
    // k₁ = 5e4 N/m²: EST from the paper's 3.4 kN for a 0.2 m cut with a 0.30 m bucket
    // (notes §6.1). ψ = 0.3: EST, the middle of eq. 3's 0.1–0.45. 1700 kg/m³: notes §6.3.
    Soil { name: "sandy-loam", model: ResistanceModel::SpecificDiggingForce { k1: 5.0e4 }, psi: 0.3, density: 1700.0 },
    // The FEE with the notes' sandy-loam defaults (§6.3): γ 17 kN/m³, c 5 kPa, φ 30°,
    // δ 20°, c_a 0, q 0.
    Soil {
        name: "sandy-loam-fee",
        model: ResistanceModel::Fundamental {
            unit_weight: 17e3,
            cohesion: 5e3,
            friction_angle: std::f64::consts::FRAC_PI_6,
            tool_friction_angle: std::f64::consts::PI / 9.0,
            adhesion: 0.0,
            surcharge: 0.0,
        },
        psi: 0.3,
        density: 1700.0,
    },
    // A firm clay: k₁ = 1.5e5 N/m², EST within the notes' 2e4–4e5 range (§6.1) towards
    // "hard clay"; 1900 kg/m³ EST.
    Soil { name: "clay", model: ResistanceModel::SpecificDiggingForce { k1: 1.5e5 }, psi: 0.35, density: 1900.0 },
    // A gravel: k₁ = 1.0e5 N/m², EST; 1800 kg/m³ EST.
    Soil { name: "gravel", model: ResistanceModel::SpecificDiggingForce { k1: 1.0e5 }, psi: 0.25, density: 1800.0 },
];

pub fn preset(name: &str) -> Option<Soil> {
    PRESETS.iter().find(|s| s.name == name).copied()
}

pub fn preset_names() -> Vec<&'static str> {
    PRESETS.iter().map(|s| s.name).collect()
}

/// The FEE's N-factors at failure-plane angle β for rake α, soil friction φ and tool
/// friction δ (McKyes 1985, flat wide tool).
fn n_factors(alpha: f64, beta: f64, phi: f64, delta: f64) -> Option<[f64; 4]> {
    let cot = |x: f64| x.cos() / x.sin();
    let denominator = (alpha + delta).cos() + (alpha + delta).sin() * cot(beta + phi);
    if denominator.is_nan() || denominator <= 1e-9 {
        return None;
    }
    let n_gamma = (cot(alpha) + cot(beta)) / (2.0 * denominator);
    let n_c = (1.0 + cot(beta) * cot(beta + phi)) / denominator;
    let n_q = (cot(alpha) + cot(beta)) / denominator;
    let n_a = (1.0 - cot(alpha) * cot(beta + phi)) / denominator;
    Some([n_gamma, n_c, n_q, n_a])
}

impl Soil {
    /// Whether the resistance depends on the rake angle (the FEE does, eq. 2 does not).
    pub fn uses_rake(&self) -> bool {
        matches!(self.model, ResistanceModel::Fundamental { .. })
    }

    /// F_t for a cut of depth `h` (m) by a bucket of width `width` (m) with rake angle
    /// `rake` (rad, used by the FEE only), N.
    #[inline]
    pub fn tangential_force(&self, h: f64, width: f64, rake: f64) -> f64 {
        if h <= 0.0 {
            return 0.0;
        }
        match self.model {
            ResistanceModel::SpecificDiggingForce { k1 } => k1 * width * h,
            ResistanceModel::Fundamental {
                unit_weight,
                cohesion,
                friction_angle,
                tool_friction_angle,
                adhesion,
                surcharge,
            } => {
                // The FEE is for rake angles away from 0 and 90°.
                let alpha = rake.clamp(deg(10.0), deg(80.0));
                let force = |beta: f64| {
                    n_factors(alpha, beta, friction_angle, tool_friction_angle).map(|[ng, nc, nq, na]| {
                        width * (unit_weight * h * h * ng + cohesion * h * nc + surcharge * h * nq + adhesion * h * na)
                    })
                };
                // The soil fails along the plane that needs the least force.
                let mut best = f64::INFINITY;
                for k in 1..=170 {
                    let beta = deg(0.5 * f64::from(k));
                    if let Some(f) = force(beta)
                        && f > 0.0
                        && f < best
                    {
                        best = f;
                    }
                }
                if best.is_finite() { best } else { 0.0 }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The paper's figure: a 0.2 m cut of sandy loam with the PC05 bucket takes about 3.4 kN
    /// (§5.2). Eq. 2 with the preset's k₁ and a 0.30 m bucket gives 3.0 kN.
    #[test]
    fn sandy_loam_takes_about_the_papers_digging_force() {
        let s = preset("sandy-loam").unwrap_or_else(|| panic!("preset"));
        let f = s.tangential_force(0.2, 0.30, 0.8);
        assert!((f - 3000.0).abs() < 1e-9, "{f}");
    }

    /// The notes' sanity check (§6.3): the FEE gives 0.6–2 kN for d = 0.2 m, w = 0.3 m.
    #[test]
    fn the_fee_lands_in_the_notes_range() {
        let s = preset("sandy-loam-fee").unwrap_or_else(|| panic!("preset"));
        for rake in [30.0, 45.0, 60.0] {
            let f = s.tangential_force(0.2, 0.3, deg(rake));
            assert!((600.0..=2000.0).contains(&f), "rake {rake}: {f} N");
        }
        // Deeper cuts take more force.
        assert!(s.tangential_force(0.3, 0.3, deg(45.0)) > s.tangential_force(0.2, 0.3, deg(45.0)));
    }

    #[test]
    fn ground_profiles_interpolate() {
        let g = Ground::profile(vec![(1.0, 0.0), (2.0, -0.5)]).unwrap_or_else(|| panic!("profile"));
        assert_eq!(g.height(0.0), 0.0);
        assert_eq!(g.height(1.5), -0.25);
        assert_eq!(g.height(3.0), -0.5);
        assert!(Ground::profile(vec![]).is_none());
        assert_eq!(Ground::flat(0.2).height(7.0), 0.2);
    }
}
