//! Controller gains, as plain `Copy` data (generated code writes them as a `const`).
//! Cartesian axes are (x₄, z₄, θ_O4); see `docs/conventions.md` for units.

use nalgebra::Matrix3;

/// Section 3: the target impedance (eq. 12) and the sliding controller (eqs. 14–23).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ImpedanceGains {
    /// M_t.
    pub mass: Matrix3<f64>,
    /// B_t.
    pub damping: Matrix3<f64>,
    /// K_t.
    pub stiffness: Matrix3<f64>,
    /// Q = diag(Q_i), eq. 20.
    pub switching_gain: [f64; 3],
    /// K_i,max, eq. 23.
    pub tuning_gain_max: [f64; 3],
    /// δ_i, eq. 23, in the units of s_i.
    pub tuning_width: [f64; 3],
}

/// Section 4.3: the electrohydraulic sliding controller on the mass-normalised surface
/// S = e₃/M + c₂e₂ + c₁e₁ (paper-notes, eq. 37).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HydraulicGains {
    /// 1/s².
    pub c1: f64,
    /// 1/s.
    pub c2: f64,
    /// ρ_sw, V (eq. 40).
    pub switching_gain: f64,
    /// u_fm, V (eq. 41).
    pub fuzzy_gain: f64,
    /// Φ, the boundary layer of eqs. 40–41 in the units of S (m/s²); `None` for the
    /// sampled-data layer that [`crate::cylinder_control`] derives each sample from the
    /// valve gain b₁ (paper-notes on eqs. 40–41).
    pub boundary_layer: Option<f64>,
    /// ḡ ≥ 1, the largest ratio of the machine's valve gain to the model's that the loop
    /// must tolerate (`controller.uncertainty.valve_gain`): the oil-column term of the
    /// equivalent control and the sampled layer are designed for it (paper-notes, "the
    /// cylinder loops' margins").
    pub valve_gain_bound: f64,
}

/// Section 4.2: the discontinuous observer (eqs. 29–31).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ObserverGains {
    /// l₁, 1/s.
    pub l1: f64,
    /// l₂, 1/s².
    pub l2: f64,
    /// μ, m/s.
    pub mu: f64,
    /// γ_e, m.
    pub gamma_e: f64,
}

/// The "pure position controller" the paper compares against: joint-space computed-torque
/// PD, τ = D(θ̈_r + K_d ė + K_p e) + Cθ̇ + G, with K_p = ω², K_d = 2ζω on every joint.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PositionGains {
    /// ω, rad/s.
    pub natural_frequency: f64,
    /// ζ.
    pub damping_ratio: f64,
}

/// Hybrid position/force control: position control (as [`PositionGains`], in Cartesian
/// space) in free space; on contact, force control along `force_axes`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HybridGains {
    /// Which Cartesian axes switch to force control on contact.
    pub force_axes: [bool; 3],
    /// Contact is declared when the estimated tip force exceeds this, N.
    pub contact_threshold: f64,
    /// …and released when it falls below this, N (hysteresis).
    pub release_threshold: f64,
    /// Integral gain on the force error, 1/s.
    pub force_integral_gain: f64,
    /// Velocity damping on the force axes, N·s/m (N·m·s/rad for θ_O4).
    pub force_damping: f64,
}

/// The weight tare ([`crate::weight_tare`]): the arm's weight calibrated against the spec's
/// at rest after each reset.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WeightTareGains {
    /// How long after a reset the bucket hangs free, s.
    pub duration: f64,
    /// The least and greatest ratio of the machine's weight to the spec's that the tare
    /// accepts (`controller.uncertainty.moving_mass`).
    pub bounds: (f64, f64),
}

/// Everything a controller needs besides the machine.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ControllerGains {
    /// The outer law's sample time (the paper's PC: 10 ms), s.
    pub sample_time: f64,
    /// The observers' and cylinder controllers' sample time (the paper's digital axis
    /// controllers), s; a whole fraction of `sample_time`.
    pub axis_sample_time: f64,
    pub impedance: ImpedanceGains,
    pub hydraulic: HydraulicGains,
    pub observer: ObserverGains,
    pub position: PositionGains,
    pub hybrid: HybridGains,
    /// `None`: the spec's weights are taken as they are.
    pub weight_tare: Option<WeightTareGains>,
}
