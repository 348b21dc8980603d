//! The discontinuous observer of Section 4.2 (eqs. 29–31), one per cylinder: from the
//! measured piston position y and ram force w it estimates the piston velocity v̂ and the
//! disturbance force F̂_L (external load, gravity, friction).
//!
//! Model (eq. 29 with the missing 1/M restored, parameter notes §9.5):
//! ẏ = v, v̇ = (w − F_L)/M, Ḟ_L = 0. Observer, with e_y = ŷ − y and the sigmoid
//! injection σ = μ tanh(e_y/γ_e) of eq. 31:
//!
//! ```text
//! dŷ/dt   = v̂ − σ
//! dv̂/dt   = (w − F̂_L)/M + l₁σ
//! dF̂_L/dt = l₂Mσ
//! ```
//!
//! On the sliding manifold e_y = 0 the equivalent injection is σ = v̂ − v, and the
//! velocity and force errors obey s² − l₁s + l₂ = 0 (eq. 30).
//!
//! The injection is stiff (μ/γ_e = 500 1/s for the paper's gains) against a 10 ms sample
//! time, so each sample interval is integrated in substeps short enough for it. Between
//! two samples the measurements are interpolated linearly (a first-order hold): holding
//! them instead would let the injection pull ŷ onto a stale position and bias v̂ low by
//! a quarter at constant speed (paper-notes). The estimates therefore refer to the latest
//! sample instant.

use crate::gains::ObserverGains;
use crate::math::tanh;

/// The observer's state and tuning for one cylinder.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Observer {
    gains: ObserverGains,
    /// 1/γ_e: the injection's argument is a product, not a quotient, in the loop.
    inverse_gamma_e: f64,
    /// The cylinder's equivalent moving mass M, kg.
    mass: f64,
    /// Substeps per sample and their length, s.
    substeps: u32,
    dt: f64,
    /// ŷ, m.
    pub position: f64,
    /// v̂, m/s.
    pub velocity: f64,
    /// F̂_L, N.
    pub load_force: f64,
    /// The previous sample's measurements, for the interpolation.
    previous: Option<(f64, f64)>,
}

impl Observer {
    /// An observer for a cylinder of equivalent mass `mass`, sampled every `sample_time`.
    pub fn new(gains: ObserverGains, mass: f64, sample_time: f64) -> Observer {
        // The fastest rate in the loop: the injection's linear gain μ/γ_e, or the poles.
        let rate = (gains.mu / gains.gamma_e).max(gains.l1.abs()).max(crate::math::sqrt(gains.l2.abs()));
        // A quarter of a time constant per substep keeps explicit integration well inside its
        // stability limit and its error under a few tenths of a percent; at least one.
        let n = crate::math::ceil(4.0 * rate * sample_time);
        let substeps = if n.is_finite() && n >= 1.0 { n.min(1000.0) as u32 } else { 1 };
        Observer {
            gains,
            inverse_gamma_e: 1.0 / gains.gamma_e,
            mass,
            substeps,
            dt: sample_time / f64::from(substeps),
            position: 0.0,
            velocity: 0.0,
            load_force: 0.0,
            previous: None,
        }
    }

    /// Starts the estimate at a measured position, at rest, with the load equal to the
    /// measured force (the cylinder is assumed static).
    pub fn reset(&mut self, position: f64, force: f64) {
        self.position = position;
        self.velocity = 0.0;
        self.load_force = force;
        self.previous = None;
    }

    /// Sets M, kg (see [`crate::cylinder_control::CylinderController::set_moving_mass`]).
    pub fn set_mass(&mut self, mass: f64) {
        if mass.is_finite() && mass > 0.0 {
            self.mass = mass;
        }
    }

    pub fn substeps(&self) -> u32 {
        self.substeps
    }

    /// σ of eq. 31.
    #[inline]
    pub fn injection(&self, measured_position: f64) -> f64 {
        self.gains.mu * tanh((self.position - measured_position) * self.inverse_gamma_e)
    }

    /// One sample: the measured position y, m, and ram force w, N. Integrates the interval
    /// since the previous sample.
    #[inline]
    pub fn update(&mut self, measured_position: f64, measured_force: f64) {
        let Some(interval) = self.begin(measured_position, measured_force) else { return };
        // (An exclusive range: `1..=n` iterates with an extra test per step.)
        for k in 1..self.substeps + 1 {
            self.substep(k, &interval);
        }
    }

    /// [`Observer::update`] for several observers, their substeps taken in lockstep. Each
    /// substep waits on the one before it (through the injection's tanh and its division),
    /// so one observer's substeps run one after another however wide the processor; taken
    /// in lockstep, the others' fill the wait. Each observer's arithmetic is that of
    /// `update`, bit for bit.
    #[inline]
    pub fn update_each<const N: usize>(observers: &mut [Observer; N], positions: &[f64; N], forces: &[f64; N]) {
        let Some(substeps) = observers.first().map(|o| o.substeps) else { return };
        let lockstep = observers.iter().all(|o| o.substeps == substeps)
            && crate::math::all_finite(positions)
            && crate::math::all_finite(forces);
        if !lockstep {
            for i in 0..N {
                observers[i].update(positions[i], forces[i]);
            }
            return;
        }
        let intervals: [Option<Interval>; N] = core::array::from_fn(|i| observers[i].begin(positions[i], forces[i]));
        for k in 1..substeps + 1 {
            for i in 0..N {
                if let Some(interval) = &intervals[i] {
                    observers[i].substep(k, interval);
                }
            }
        }
    }

    /// Starts a sample's interval: `None` for a non-finite measurement (the estimate then
    /// stands, and the interval restarts from the next finite one).
    #[inline]
    fn begin(&mut self, measured_position: f64, measured_force: f64) -> Option<Interval> {
        if !(measured_position.is_finite() && measured_force.is_finite()) {
            return None;
        }
        let start = self.previous.unwrap_or((measured_position, measured_force));
        self.previous = Some((measured_position, measured_force));
        Some(Interval {
            start,
            end: (measured_position, measured_force),
            fraction: 1.0 / f64::from(self.substeps),
            inverse_mass: 1.0 / self.mass,
        })
    }

    /// Substep `k` (1 to `substeps`) of an interval.
    #[inline]
    fn substep(&mut self, k: u32, interval: &Interval) {
        let ObserverGains { l1, l2, .. } = self.gains;
        let Interval { start: (y0, w0), end: (y1, w1), fraction, inverse_mass } = *interval;
        // The measurements at the end of this substep, by linear interpolation.
        let f = f64::from(k) * fraction;
        let y = y0 + f * (y1 - y0);
        let w = w0 + f * (w1 - w0);
        let sigma = self.injection(y);
        let y_dot = self.velocity - sigma;
        let v_dot = (w - self.load_force) * inverse_mass + l1 * sigma;
        let f_dot = l2 * self.mass * sigma;
        self.position += self.dt * y_dot;
        self.velocity += self.dt * v_dot;
        self.load_force += self.dt * f_dot;
    }
}

/// One sample interval of an [`Observer`]: the measurements at its start and end, the
/// fraction of it a substep takes, and 1/M.
#[derive(Clone, Copy, Debug)]
struct Interval {
    start: (f64, f64),
    end: (f64, f64),
    fraction: f64,
    inverse_mass: f64,
}
