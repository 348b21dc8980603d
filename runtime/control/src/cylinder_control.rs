//! The electrohydraulic sliding controller of Section 4.3 (eqs. 32–41), one per cylinder:
//! it tracks a ram-force reference F_r and a piston-position reference y_r together.
//!
//! Errors (eq. 32): e₁ = y − y_r, e₂ = v̂ − v_r, e₃ = F − F_r. The surface is the
//! mass-normalised S = e₃/M + c₂e₂ + c₁e₁ (paper-notes on eq. 37), on which
//! ë₁ + c₂ė₁ + c₁e₁ = 0 for any cylinder mass when F_r is dynamically consistent.
//!
//! Control (eq. 38): u_v = u_eq + u_sw + u_ft, with
//! - u_eq the equivalent control that makes Ṡ = 0 on the nominal model (eq. 39, re-derived
//!   for the normalised surface from eq. 28 with its corrections);
//! - u_sw = −ρ_sw sat(S/Φ) (eq. 40, with the relay smoothed inside the boundary layer);
//! - u_ft = −u_fm tanh(S/Φ) (eq. 41, with Φ in the units of S);
//!
//! saturated to the valve's voltage range.
//!
//! The axis sample T is short (1 ms on the built-in machines) but the hydraulic force
//! still responds within it (b₁T/M is tens of m/s² per volt), so a thin boundary layer
//! makes S jump across it every sample: the chattering the paper's fuzzy term was meant
//! to remove. Unless the spec fixes Φ, it is set each sample so that, inside the layer,
//! the switching and fuzzy terms remove S in one sample for the largest valve gain the
//! spec's uncertainty allows, ḡ: Φ = (b₁/M)·ḡT·(ρ_sw + u_fm). For ḡ = 1 that is deadbeat
//! on the model; a larger ḡ widens the layer so that no valve in the box overshoots S.
//!
//! The equivalent control cancels the oil column's a₁₂v — the flow that keeps the
//! chambers' pressures while the piston moves — only by 1/ḡ: a valve stronger than the
//! model over-cancels it, and the excess flow pushes the piston on in the direction it
//! moves, which takes damping out of the surface and, for an oil column as stiff as the
//! built-in machines', loses stability at a few per cent of valve-gain error (paper-notes,
//! "the cylinder loops' margins"; `excavator check` prints each loop's margin).

use crate::gains::HydraulicGains;
use crate::hydraulics::{force_model, valve_gain};
use crate::math::{all_finite, tanh};
use crate::parameters::{CylinderParameters, HydraulicParameters};

/// What the cylinder should do this sample.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct CylinderReference {
    /// y_r, m.
    pub position: f64,
    /// v_r, m/s.
    pub velocity: f64,
    /// v̇_r, m/s².
    pub acceleration: f64,
    /// F_r, N.
    pub force: f64,
    /// Ḟ_r, N/s.
    pub force_rate: f64,
}

/// What was measured (y from the joint encoder through f(θ), F from the load pin or the
/// chamber pressures) and estimated (v̂, F̂_L from the observer).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct CylinderState {
    /// y, m.
    pub position: f64,
    /// F, N.
    pub force: f64,
    /// P₁, Pa.
    pub head_pressure: f64,
    /// P₂, Pa.
    pub rod_pressure: f64,
    /// v̂, m/s.
    pub velocity: f64,
    /// F̂_L, N.
    pub load_force: f64,
}

/// One sample's command and what went into it.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct CylinderCommand {
    /// u_v, V, inside the valve range.
    pub voltage: f64,
    /// S, m/s².
    pub surface: f64,
    pub equivalent: f64,
    pub switching: f64,
    pub fuzzy: f64,
    /// The unsaturated command was outside the valve range.
    pub saturated: bool,
    /// A non-finite input or a vanishing valve gain: the command was forced to zero.
    pub degenerate: bool,
}

/// The sampled-data layer is at least this many standard deviations of the sample-to-sample
/// noise in S, so that measurement noise (the 12-bit encoders' quantisation, differentiated
/// by the observer) stays inside the layer instead of throwing the switching terms from
/// one limit to the other.
pub const NOISE_FLOOR: f64 = 3.0;
/// The averaging time of the noise estimate, s.
pub const NOISE_AVERAGING_TIME: f64 = 0.1;

/// The controller of one cylinder.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CylinderController {
    pub cylinder: CylinderParameters,
    pub hydraulics: HydraulicParameters,
    c1: f64,
    c2: f64,
    switching_gain: f64,
    fuzzy_gain: f64,
    boundary_layer: Option<f64>,
    /// ḡ of the module docs.
    valve_gain_bound: f64,
    sample_time: f64,
    /// The last S and the running mean of ½(ΔS)², the variance of its white noise.
    previous_surface: Option<f64>,
    surface_noise: f64,
}

/// sat(x) = x clamped to [−1, 1].
#[inline]
fn sat(x: f64) -> f64 {
    x.clamp(-1.0, 1.0)
}

impl CylinderController {
    pub fn new(
        cylinder: CylinderParameters,
        hydraulics: HydraulicParameters,
        gains: &HydraulicGains,
        sample_time: f64,
    ) -> Self {
        CylinderController {
            cylinder,
            hydraulics,
            c1: gains.c1,
            c2: gains.c2,
            switching_gain: gains.switching_gain,
            fuzzy_gain: gains.fuzzy_gain,
            boundary_layer: gains.boundary_layer,
            valve_gain_bound: gains.valve_gain_bound,
            sample_time,
            previous_surface: None,
            surface_noise: 0.0,
        }
    }

    /// Sets M, the equivalent moving mass (the cascade reflects the arm's inertia through
    /// the moment arm every sample), kg.
    pub fn set_moving_mass(&mut self, mass: f64) {
        if mass.is_finite() && mass > 0.0 {
            self.cylinder.moving_mass = mass;
        }
    }

    /// Φ for a valve gain b₁: the spec's, or the sampled-data layer.
    pub fn boundary_layer(&self, b1: f64) -> f64 {
        self.layer_above(b1, NOISE_FLOOR * crate::math::sqrt(self.surface_noise))
    }

    /// [`CylinderController::boundary_layer`] with its noise floor, m/s², evaluated.
    fn layer_above(&self, b1: f64, noise_floor: f64) -> f64 {
        match self.boundary_layer {
            Some(phi) => phi,
            None => {
                let deadbeat = b1 / self.cylinder.moving_mass
                    * (self.valve_gain_bound * self.sample_time)
                    * (self.switching_gain + self.fuzzy_gain);
                deadbeat.max(noise_floor)
            }
        }
    }

    /// S = e₃/M + c₂e₂ + c₁e₁ (eq. 36, mass-normalised).
    pub fn sliding_surface(&self, r: &CylinderReference, s: &CylinderState) -> f64 {
        let e1 = s.position - r.position;
        let e2 = s.velocity - r.velocity;
        let e3 = s.force - r.force;
        e3 / self.cylinder.moving_mass + self.c2 * e2 + self.c1 * e1
    }

    /// u = û + u_sw + u_ft (eqs. 38–41) for the flow direction `sign` with valve gain b₁:
    /// (u, û, u_sw, u_ft), or `None` if b₁ vanishes or u points the other way.
    #[inline]
    fn command_for_direction(
        &self,
        sign: f64,
        b1: f64,
        drift: f64,
        surface: f64,
        noise_floor: f64,
    ) -> Option<(f64, f64, f64, f64)> {
        // A valve that cannot pass flow in this direction (a chamber at supply or tank
        // pressure) has no equivalent control.
        if b1 <= f64::EPSILON {
            return None;
        }
        let equivalent = -drift / b1;
        let phi = surface / self.layer_above(b1, noise_floor);
        // eqs. 40–41 (b₁ > 0, so sgn(φ) = sgn(S))
        let switching = -self.switching_gain * sat(phi);
        let fuzzy = -self.fuzzy_gain * tanh(phi);
        let u = equivalent + switching + fuzzy;
        (u * sign >= 0.0).then_some((u, equivalent, switching, fuzzy))
    }

    /// The estimated standard deviation of the noise in S, m/s².
    pub fn surface_noise(&self) -> f64 {
        crate::math::sqrt(self.surface_noise)
    }

    /// The valve command for one sample (eqs. 36–41).
    #[inline]
    pub fn control(&mut self, r: &CylinderReference, s: &CylinderState) -> CylinderCommand {
        let c = &self.cylinder;
        let (lo, hi) = (c.voltage_min, c.voltage_max);
        let inputs = [r.position, r.velocity, r.acceleration, r.force, r.force_rate];
        let states = [s.position, s.force, s.head_pressure, s.rod_pressure, s.velocity, s.load_force];
        if !(all_finite(&inputs) & all_finite(&states)) {
            return CylinderCommand { degenerate: true, ..CylinderCommand::default() };
        }
        let m = c.moving_mass;
        let surface = self.sliding_surface(r, s);
        if let Some(previous) = self.previous_surface {
            let d = surface - previous;
            let weight = (self.sample_time / NOISE_AVERAGING_TIME).min(1.0);
            self.surface_noise += weight * (0.5 * d * d - self.surface_noise);
        }
        self.previous_surface = Some(surface);
        // M·Ṡ = drift + b₁u, from eq. 28: Ḟ = a₁₂v + a₁₃F + a₁₄P₁ + b₁u and
        // v̇ = (F − F̂_L)/M. The a-coefficients do not depend on the flow direction; b₁
        // does (eq. 26), so the direction is found by trying both.
        let h = &self.hydraulics;
        let f = force_model(c, h, s.position, s.head_pressure, s.rod_pressure, 1.0);
        // The piston's motion squeezes the oil during the whole coming sample, and the oil
        // column is stiff (|a₁₂|/M puts the hydraulic resonance near the sample rate): the
        // flow term uses the velocity predicted for mid-sample.
        let v_mid = s.velocity + 0.5 * self.sample_time * (s.force - s.load_force) / m;
        let drift = f.a12 / self.valve_gain_bound * v_mid + f.a13 * s.force + f.a14 * s.head_pressure - r.force_rate
            + self.c2 * (s.force - s.load_force)
            - m * self.c2 * r.acceleration
            + m * self.c1 * (s.velocity - r.velocity);
        let noise_floor = NOISE_FLOOR * crate::math::sqrt(self.surface_noise);
        let chosen = self.command_for_direction(1.0, f.b1, drift, surface, noise_floor).or_else(|| {
            let b1 = valve_gain(c, h, s.position, s.head_pressure, s.rod_pressure, -1.0);
            self.command_for_direction(-1.0, b1, drift, surface, noise_floor)
        });
        let (u, equivalent, switching, fuzzy, degenerate) = match chosen {
            Some((u, eq, sw, ft)) if u.is_finite() => (u, eq, sw, ft, false),
            // Neither direction is consistent (or the gain vanished): the command sits at
            // the switch of eq. 26, which is zero.
            _ => (0.0, 0.0, 0.0, 0.0, true),
        };
        let voltage = u.clamp(lo, hi);
        CylinderCommand { voltage, surface, equivalent, switching, fuzzy, saturated: voltage != u, degenerate }
    }
}
