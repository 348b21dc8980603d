//! A machine's constants, as plain `Copy` data that generated code can write as a `const`.

/// One hydraulic cylinder and its valve (eqs. 24–27), in SI units.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CylinderParameters {
    /// A₁, head-side piston area, m².
    pub head_area: f64,
    /// A₂, rod-side annulus area, m².
    pub annulus_area: f64,
    /// L, the full stroke, m (y runs from 0 to L).
    pub stroke: f64,
    /// Pin-to-pin length at y = 0, m.
    pub retracted_length: f64,
    /// V_h, hose volume per chamber, m³.
    pub hose_volume: f64,
    /// M, the controller's nominal equivalent moving mass, kg.
    pub moving_mass: f64,
    /// Coulomb friction, N.
    pub coulomb_friction: f64,
    /// Viscous friction, N·s/m.
    pub viscous_friction: f64,
    /// Breakaway (static) friction, N.
    pub breakaway_friction: f64,
    /// Stribeck velocity scale, m/s.
    pub breakaway_velocity: f64,
    /// Whether a load pin measures the ram force.
    pub load_pin: bool,
    /// K of eq. 25, m³/(s·V·√Pa).
    pub flow_gain: f64,
    /// Valve command range, V.
    pub voltage_min: f64,
    pub voltage_max: f64,
    /// First-order spool lag, s; 0 for none (the paper's x_v = K_v u_v).
    pub spool_time_constant: f64,
}

/// The hydraulic circuit, in SI units.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HydraulicParameters {
    /// P_S, Pa.
    pub supply_pressure: f64,
    /// Pa.
    pub tank_pressure: f64,
    /// Pa.
    pub relief_pressure: f64,
    /// β_e, Pa.
    pub bulk_modulus: f64,
    /// C_ip, m³/(s·Pa).
    pub internal_leakage: f64,
}

/// Everything constant about a machine that is not a function of its pose.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Parameters {
    /// Joint limits θ_min, θ_max of boom, arm, bucket, rad.
    pub joint_lower: [f64; 3],
    pub joint_upper: [f64; 3],
    /// Gravity (g_x, g_z) in the base frame, m/s².
    pub gravity: [f64; 2],
    pub cylinders: [CylinderParameters; 3],
    pub hydraulics: HydraulicParameters,
}
