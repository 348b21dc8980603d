//! The plant: the arm's rigid-body dynamics (eq. 1), three electrohydraulic cylinders
//! (eq. 25, corrected, with the flow switching of eq. 26 and the valve of eq. 24), friction,
//! end stops, soil and payload.
//!
//! Integration: symplectic (semi-implicit) Euler with a fixed step chosen from the stiffest
//! mode, the oil column at the end of the stroke (see [`Plant::stable_step`]): velocities
//! are advanced with the forces of the current state, then pressures and angles with the
//! new velocities, which keeps the oil-spring oscillation stable and non-dissipative; each
//! chamber's valve pressure feedback and each cylinder's friction near standstill are
//! taken linearly implicitly (stable at any step), and the valve flows use the spool's
//! mean position over the step (exact for the first-order spool lag of a held command).
//! The rigid-body terms (D, Cθ̇, G, J, the moment arms) change with the pose, slowly next to
//! the hydraulics; they are re-evaluated every `rigid_body_period` (2 ms) at the pose
//! predicted for the middle of that period and held in between, with the cylinder
//! positions and the tip pose updated to first order from there.
//!
//! The soil is rigid-plastic with an elastic start (a Prandtl element): the tip drags an
//! anchor through the soil by a spring, and the anchor moves (the soil is cut) only when
//! the spring force reaches the resistance F_t of eq. 2 (or of the FEE). The reaction thus
//! points against the cutting motion while cutting, holds the bucket when it stops, and
//! never flips sign with a velocity that crosses zero, which a resistance opposing the
//! instantaneous velocity would do (a Coulomb-like relay the controllers then fight).

use excavator_control::math::{exp, sin_cos};
use excavator_control::{Machine, Matrix3, Parameters, Vector3};

use crate::soil::{Ground, Soil};

/// Integration and contact settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlantConfig {
    /// The longest integration step, s (a scenario sets [`Plant::stable_step`]'s).
    pub step: f64,
    /// How long one evaluation of the rigid-body terms is held, s (rounded to whole
    /// steps, at least one). Evaluated at the middle of the period, the held terms cost
    /// less accuracy at 2 ms than the 1 ms step does (docs/results.md §4).
    pub rigid_body_period: f64,
    /// Below this pressure drop the valve's orifice flow is laminar (linear in Δp), Pa:
    /// the turbulent √Δp of eq. 25 has an infinite slope at zero, which no fixed step
    /// survives.
    pub orifice_transition: f64,
    /// The smoothing velocity of the Coulomb friction's sign, m/s.
    pub friction_smoothing: f64,
    /// How far the soil deforms elastically before it fails and flows at the full
    /// resistance F_t, m.
    pub soil_elastic_displacement: f64,
    /// The soil's elastic range dissipates as a damper in parallel with its spring, with
    /// this time constant (damping / stiffness), s.
    pub soil_damping_time: f64,
}

impl Default for PlantConfig {
    fn default() -> Self {
        PlantConfig {
            step: 1e-3,
            rigid_body_period: 2e-3,
            orifice_transition: 1e5,
            friction_smoothing: 1e-3,
            soil_elastic_displacement: 1e-2,
            soil_damping_time: 2e-2,
        }
    }
}

/// The bucket as the soil sees it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BucketGeometry {
    /// m.
    pub width: f64,
    /// m³.
    pub capacity: f64,
    /// The payload's centre of mass in the bucket frame relative to the tip, m.
    pub payload_offset: [f64; 2],
    /// The angle of the pin-to-tip line in the bucket frame, rad (0 where the frame's x
    /// axis runs to the tip): the line's absolute angle is θ_O4 + this.
    pub tip_angle: f64,
}

/// The state the integrator advances.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlantState {
    pub time: f64,
    pub q: Vector3<f64>,
    pub qd: Vector3<f64>,
    /// P₁, P₂, Pa.
    pub p1: [f64; 3],
    pub p2: [f64; 3],
    /// The spool positions as equivalent valve voltages, V (eq. 24, with the spool lag).
    pub spool: [f64; 3],
    /// Soil in the bucket, kg.
    pub payload: f64,
    /// Where the soil's elastic spring is anchored, (x, z), m; `None` out of the soil.
    pub soil_anchor: Option<[f64; 2]>,
}

/// What the soil does at one instant.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Contact {
    /// Depth of cut h, m (0 out of the soil).
    pub depth: f64,
    /// F_t, F_n, N.
    pub tangential: f64,
    pub normal: f64,
    /// F_e, the generalised force the tip exerts on the soil.
    pub load: [f64; 3],
}

/// Energy flows, J, integrated over the run (for the bookkeeping test and the summary).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct EnergyLedger {
    /// Drawn from the supply, ∫P_S·Q_S dt.
    pub supply: f64,
    /// Returned to the tank, ∫P_T·Q_T dt.
    pub tank: f64,
    /// Lost across the valve lands, ∫Δp·Q dt.
    pub throttling: f64,
    /// Lost to internal leakage, ∫C_ip(P₁ − P₂)² dt.
    pub leakage: f64,
    /// Work of the oil on the pistons, ∫(A₁P₁ − A₂P₂)v dt.
    pub piston: f64,
    /// The compressibility term of eq. 25 with a moving piston, ∫V̇P²/(2β) dt.
    pub compressibility: f64,
    /// Removed by the relief valve and added by the tank-pressure floor (pressure clamps).
    pub clamps: f64,
    /// Lost to cylinder friction.
    pub friction: f64,
    /// Absorbed by the end stops' dampers.
    pub end_stops: f64,
    /// Done on the soil.
    pub soil: f64,
    /// The potential energy gained, ∫G·θ̇ dt.
    pub potential: f64,
}

/// The rigid-body terms held between refreshes.
#[derive(Clone, Copy, Debug)]
struct Frozen {
    q: Vector3<f64>,
    bias: Vector3<f64>,
    j: Matrix3<f64>,
    tip: Vector3<f64>,
    y: Vector3<f64>,
    arms: Vector3<f64>,
    /// Σ Gᵢθ̇ᵢ integrates to the potential energy; G without the Coriolis part.
    gravity: Vector3<f64>,
    d: Matrix3<f64>,
}

/// What a [`StepPlan`] depends on.
#[derive(Clone, Copy, Debug, PartialEq)]
struct PlanKey {
    duration: f64,
    step: f64,
    rigid_body_period: f64,
    spool_time_constants: [f64; 3],
}

/// One `advance`'s division into steps.
#[derive(Clone, Copy, Debug)]
struct StepPlan {
    steps: usize,
    /// The step, s.
    h: f64,
    /// The spool lag's discrete pole per valve for that step, 1 − e^{−h/τ}: the fraction of
    /// the way to a held command the spool moves in one step.
    lag: [f64; 3],
    /// The fraction it moves on average over the step, 1 − (τ/h)(1 − e^{−h/τ}).
    mean_lag: [f64; 3],
    /// Steps per rigid-body refresh, at least one (the terms are held for this many steps).
    refresh_every: f64,
}

/// Why the plant cannot continue.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum PlantError {
    /// The inertia matrix lost positive definiteness (a broken model).
    SingularInertia { time: f64 },
    /// A state became non-finite.
    Diverged { time: f64 },
}

impl std::fmt::Display for PlantError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            PlantError::SingularInertia { time } => write!(f, "the inertia matrix is singular at t = {time:.4} s"),
            PlantError::Diverged { time } => write!(f, "the plant diverged at t = {time:.4} s"),
        }
    }
}

impl std::error::Error for PlantError {}

/// The laminar–turbulent orifice root sgn(Δp)√|Δp| above the transition pressure drop,
/// linear below (`laminar` = 1/√transition), and its slope d/dΔp (positive).
fn orifice(dp: f64, transition: f64, laminar: f64) -> (f64, f64) {
    if dp.abs() >= transition {
        let root = dp.abs().sqrt();
        (dp.signum() * root, 0.5 / root)
    } else {
        (dp * laminar, laminar)
    }
}

/// The cofactors of a symmetric 3×3 matrix (the upper triangle of its adjugate, row by
/// row), its determinant, and whether it is positive definite (Sylvester: every leading
/// minor positive).
#[inline]
fn symmetric_cofactors(d: &Matrix3<f64>) -> ([f64; 6], f64, bool) {
    let (a, b, c) = (d[(0, 0)], d[(0, 1)], d[(0, 2)]);
    let (e, f, i) = (d[(1, 1)], d[(1, 2)], d[(2, 2)]);
    let cofactors = [e * i - f * f, c * f - b * i, b * f - c * e, a * i - c * c, b * c - a * f, a * e - b * b];
    let det = a * cofactors[0] + b * cofactors[1] + c * cofactors[2];
    (cofactors, det, a > 0.0 && cofactors[5] > 0.0 && det > 0.0 && det.is_finite())
}

/// The solution x of D·x = b for a symmetric 3×3 D if D is positive definite, by its
/// adjugate: a fifth of the cost of a general Cholesky factorisation, once per step.
#[inline]
fn spd_solve(d: &Matrix3<f64>, b: &Vector3<f64>) -> Option<Vector3<f64>> {
    let (m, det, positive) = symmetric_cofactors(d);
    positive.then(|| {
        let scale = 1.0 / det;
        Vector3::new(
            (m[0] * b[0] + m[1] * b[1] + m[2] * b[2]) * scale,
            (m[1] * b[0] + m[3] * b[1] + m[4] * b[2]) * scale,
            (m[2] * b[0] + m[4] * b[1] + m[5] * b[2]) * scale,
        )
    })
}

/// The plant over a machine model `M` (the reference model of the plant's own, possibly
/// perturbed, spec).
#[derive(Clone, Debug)]
pub struct Plant<M> {
    pub machine: M,
    pub parameters: Parameters,
    pub config: PlantConfig,
    pub state: PlantState,
    pub ground: Ground,
    pub soil: Option<Soil>,
    pub bucket: Option<BucketGeometry>,
    pub energy: EnergyLedger,
    /// The supply pressure now (it may drop), Pa.
    pub supply_pressure: f64,
    /// End-stop spring and damper per cylinder.
    stops: [(f64, f64); 3],
    frozen: Frozen,
    steps_since_refresh: usize,
    last_contact: Contact,
    /// The last [`Plant::advance`]'s division into steps, and what it was made for.
    plan_cache: Option<(PlanKey, StepPlan)>,
}

impl<M: Machine> Plant<M> {
    /// At rest at joint angles `q`, each cylinder's pressures holding it against gravity
    /// (rod side at a quarter of the supply pressure).
    pub fn at_rest(machine: M, config: PlantConfig, q: Vector3<f64>) -> Result<Plant<M>, PlantError> {
        let parameters = *machine.parameters();
        let h = parameters.hydraulics;
        let stops = parameters.cylinders.map(|c| {
            // As stiff as the oil column at the end of the stroke, critically damped for
            // the cylinder's equivalent mass: no faster mode than the hydraulics already has.
            let k = h.bulk_modulus * c.head_area * c.head_area / c.hose_volume;
            (k, 2.0 * (k * c.moving_mass).sqrt())
        });
        let g = machine.gravity_vector(&q);
        let arms = machine.moment_arms(&q);
        let mut p1 = [0.0; 3];
        let mut p2 = [0.0; 3];
        for i in 0..3 {
            let c = &parameters.cylinders[i];
            p2[i] = 0.25 * h.supply_pressure;
            let force = if arms[i] == 0.0 { 0.0 } else { g[i] / arms[i] };
            p1[i] = ((force + c.annulus_area * p2[i]) / c.head_area).clamp(h.tank_pressure, h.relief_pressure);
        }
        let state =
            PlantState { time: 0.0, q, qd: Vector3::zeros(), p1, p2, spool: [0.0; 3], payload: 0.0, soil_anchor: None };
        let frozen = Frozen {
            q,
            bias: Vector3::zeros(),
            j: Matrix3::identity(),
            tip: Vector3::zeros(),
            y: Vector3::zeros(),
            arms,
            gravity: Vector3::zeros(),
            d: Matrix3::identity(),
        };
        let mut plant = Plant {
            machine,
            parameters,
            config,
            state,
            ground: Ground::flat(0.0),
            soil: None,
            bucket: None,
            energy: EnergyLedger::default(),
            supply_pressure: h.supply_pressure,
            stops,
            frozen,
            steps_since_refresh: 0,
            last_contact: Contact::default(),
            plan_cache: None,
        };
        plant.refresh(0.0)?;
        Ok(plant)
    }

    /// A step for the oil column at the end of the stroke, its fastest mode ω over `poses`
    /// (with the smallest inertia the cylinder sees there): ωh = 0.5, 12.6 steps per period,
    /// at most 1 ms. Symplectic Euler keeps that oscillation's amplitude (it is stable up to
    /// ωh = 2) and puts its frequency (ωh)²/24 = 1 % high; the stiffer terms around it (the
    /// valve's pressure feedback, the friction near standstill) are taken implicitly, and
    /// the valve flow with the spool's mean over the step. Halving the step changes the
    /// closed-loop results less than changing the noise seed does (docs/results.md §4).
    pub fn stable_step(machine: &M, poses: &[Vector3<f64>]) -> f64 {
        let p = machine.parameters();
        let h = &p.hydraulics;
        let mut fastest = 0.0f64;
        for q in poses {
            let d = machine.inertia_matrix(q);
            let arms = machine.moment_arms(q);
            for (i, c) in p.cylinders.iter().enumerate() {
                let stiffness = h.bulk_modulus
                    * (c.head_area * c.head_area / c.hose_volume
                        + c.annulus_area * c.annulus_area / (c.annulus_area * c.stroke + c.hose_volume));
                let mass = d[(i, i)] / (arms[i] * arms[i]).max(1e-12);
                fastest = fastest.max((stiffness / mass).sqrt());
            }
        }
        if fastest > 0.0 { (0.5 / fastest).clamp(1e-5, 1e-3) } else { 1e-3 }
    }

    /// The tip pose now (first order from the last refresh).
    pub fn tip(&self) -> Vector3<f64> {
        self.frozen.tip + self.frozen.j * (self.state.q - self.frozen.q)
    }

    /// The cylinder positions now.
    pub fn cylinder_positions(&self) -> Vector3<f64> {
        self.frozen.y + self.frozen.arms.component_mul(&(self.state.q - self.frozen.q))
    }

    pub fn cylinder_velocities(&self) -> Vector3<f64> {
        self.frozen.arms.component_mul(&self.state.qd)
    }

    pub fn contact(&self) -> Contact {
        self.last_contact
    }

    /// The force each rod transmits to its pin (what a load pin measures): the oil's force
    /// less the piston's friction, plus an end stop's.
    #[inline]
    pub fn rod_forces(&self) -> [f64; 3] {
        let y = self.cylinder_positions();
        let v = self.cylinder_velocities();
        let mut forces = [0.0; 3];
        for (i, f) in forces.iter_mut().enumerate() {
            let c = &self.parameters.cylinders[i];
            *f = c.head_area * self.state.p1[i] - c.annulus_area * self.state.p2[i] - self.friction(i, v[i])
                + self.end_stop(i, y[i], v[i]);
        }
        forces
    }

    /// Mechanical energy: ½θ̇ᵀDθ̇ plus the potential, J (potential up to a constant: the
    /// integral of G·dθ since the start, kept in `potential`).
    pub fn kinetic_energy(&self) -> f64 {
        0.5 * self.state.qd.dot(&(self.frozen.d * self.state.qd))
    }

    /// Evaluates the rigid-body terms to be held for the next `hold` seconds, at the pose
    /// the arm is predicted to pass through in the middle of that time, q + θ̇·hold/2:
    /// the terms held are then those of the interval's midpoint, not of its start, and
    /// holding them is second order in `hold` instead of first.
    fn refresh(&mut self, hold: f64) -> Result<(), PlantError> {
        let m = &self.machine;
        let qd = self.state.qd;
        let q = self.state.q + qd * (0.5 * hold);
        let mut terms = excavator_control::Terms::default();
        m.dynamics_terms(&q, &qd, &mut terms);
        let mut d = terms.inertia;
        let mut bias = terms.coriolis + terms.gravity;
        let mut gravity = terms.gravity;
        if let (Some(b), true) = (&self.bucket, self.state.payload > 0.0) {
            // The payload as a point mass fixed in the bucket: p = tip + R(ψ)r, so
            // J_p = J_tip + perp(R(ψ)r)·j_ψ and J̇_pθ̇ = J̇_tipθ̇ − R(ψ)r·ψ̇².
            let mass = self.state.payload;
            let psi = terms.tip[2];
            let (s, c) = sin_cos(psi);
            let r =
                [c * b.payload_offset[0] - s * b.payload_offset[1], s * b.payload_offset[0] + c * b.payload_offset[1]];
            let j = &terms.jacobian;
            let jp = Matrix3::from_fn(|row, col| match row {
                0 => j[(0, col)] - r[1] * j[(2, col)],
                1 => j[(1, col)] + r[0] * j[(2, col)],
                _ => 0.0,
            });
            let psi_dot = (j.row(2) * qd)[0];
            let drift = Vector3::new(
                terms.jacobian_derivative_times_velocity[0] - r[0] * psi_dot * psi_dot,
                terms.jacobian_derivative_times_velocity[1] - r[1] * psi_dot * psi_dot,
                0.0,
            );
            let g = self.parameters.gravity;
            let weight = Vector3::new(g[0], g[1], 0.0) * mass;
            d += jp.transpose() * jp * mass;
            let gp = -(jp.transpose() * weight);
            gravity += gp;
            bias += jp.transpose() * drift * mass + gp;
        }
        if !symmetric_cofactors(&d).2 {
            return Err(PlantError::SingularInertia { time: self.state.time });
        }
        self.frozen = Frozen {
            q,
            bias,
            j: terms.jacobian,
            tip: terms.tip,
            y: terms.cylinder_positions,
            arms: terms.moment_arms,
            gravity,
            d,
        };
        self.steps_since_refresh = 0;
        Ok(())
    }

    /// Coulomb friction with a Stribeck peak at breakaway, and viscous friction, N.
    #[inline]
    fn friction(&self, i: usize, v: f64) -> f64 {
        self.friction_and_damping(i, v).0
    }

    /// The friction at piston velocity `v`, N, and the non-negative part of its slope
    /// against `v`, N·s/m: the smoothed Coulomb sign's and the viscous term's (the Stribeck
    /// decay's slope is negative and small, and stays explicit).
    #[inline]
    fn friction_and_damping(&self, i: usize, v: f64) -> (f64, f64) {
        let c = &self.parameters.cylinders[i];
        let stribeck = (c.breakaway_friction - c.coulomb_friction) * exp(-v.abs() / c.breakaway_velocity);
        let smoothing = self.config.friction_smoothing * self.config.friction_smoothing;
        let inverse_root = 1.0 / (v * v + smoothing).sqrt();
        let coulomb = c.coulomb_friction + stribeck;
        let damping = coulomb * smoothing * inverse_root * inverse_root * inverse_root + c.viscous_friction;
        (coulomb * v * inverse_root + c.viscous_friction * v, damping)
    }

    /// The end stop's force on the piston, N (pushing back into the stroke, never pulling).
    fn end_stop(&self, i: usize, y: f64, v: f64) -> f64 {
        let (k, damping) = self.stops[i];
        let stroke = self.parameters.cylinders[i].stroke;
        if y < 0.0 {
            (-k * y - damping * v).max(0.0)
        } else if y > stroke {
            (-k * (y - stroke) - damping * v).min(0.0)
        } else {
            0.0
        }
    }

    /// The soil's action at tip pose `x` moving at `xd`, the new anchor, and the soil cut
    /// this step, m (the anchor's travel).
    fn soil_contact(&self, x: &Vector3<f64>, xd: &Vector3<f64>) -> (Contact, Option<[f64; 2]>, f64) {
        let (Some(soil), Some(bucket)) = (&self.soil, &self.bucket) else { return (Contact::default(), None, 0.0) };
        let depth = self.ground.height(x[0]) - x[1];
        if depth <= 0.0 {
            return (Contact::default(), None, 0.0);
        }
        let tip = [x[0], x[1]];
        let anchor = self.state.soil_anchor.unwrap_or(tip);
        let stretch = [tip[0] - anchor[0], tip[1] - anchor[1]];
        let length = (stretch[0] * stretch[0] + stretch[1] * stretch[1]).sqrt();
        // The resistance is the same in every direction of cut: the direction is that of the
        // stretch, as a unit vector (cos, sin); at zero stretch, along the bucket.
        let line = x[2] + bucket.tip_angle;
        let direction =
            if length > 0.0 { (stretch[0] / length, stretch[1] / length) } else { (line.cos(), line.sin()) };
        // The rake angle (for the FEE only) is that of the bucket's pin-to-tip line
        // against the cut.
        let rake = if !soil.uses_rake() {
            0.0
        } else if length > 0.0 {
            let back = (-line.cos(), -line.sin());
            (-(back.0 * direction.0 + back.1 * direction.1)).clamp(-1.0, 1.0).acos()
        } else {
            0.8
        };
        let limit = soil.tangential_force(depth, bucket.width, rake);
        let elastic = self.config.soil_elastic_displacement;
        let stiffness = limit / elastic;
        // Plastic flow: the anchor follows the tip once the spring would exceed the limit.
        let (anchor, cut) = if length > elastic {
            let k = (length - elastic) / length;
            ([anchor[0] + k * stretch[0], anchor[1] + k * stretch[1]], length - elastic)
        } else {
            (anchor, 0.0)
        };
        let elastic_stretch = [tip[0] - anchor[0], tip[1] - anchor[1]];
        let stretched = (elastic_stretch[0] * elastic_stretch[0] + elastic_stretch[1] * elastic_stretch[1]).sqrt();
        // The damper acts on the stretching rate while the soil is elastic; in plastic flow
        // the spring is at its limit and the flow itself dissipates.
        let rate = if cut == 0.0 && stretched > 0.0 {
            (xd[0] * elastic_stretch[0] + xd[1] * elastic_stretch[1]) / stretched
        } else {
            0.0
        };
        let tangential = (stiffness * (stretched + self.config.soil_damping_time * rate)).clamp(0.0, limit);
        let normal = soil.psi * tangential;
        let load = excavator_control::machine::soil_load(tangential, normal, direction);
        (Contact { depth, tangential, normal, load: [load[0], load[1], load[2]] }, Some(anchor), cut)
    }

    /// How [`Plant::advance`] divides `duration`, the same for every sample of a run: kept
    /// with the duration and the settings it was made for (the step, the refresh period, the
    /// spool time constants; all public, so they are compared, not assumed).
    fn step_plan(&mut self, duration: f64) -> StepPlan {
        let key = PlanKey {
            duration,
            step: self.config.step,
            rigid_body_period: self.config.rigid_body_period,
            spool_time_constants: self.parameters.cylinders.map(|c| c.spool_time_constant),
        };
        match self.plan_cache {
            Some((cached, plan)) if cached == key => plan,
            _ => {
                let (steps, h) = self.steps_in(duration);
                // Per valve, the fraction moved by the step's end and on average over it.
                let lags = key.spool_time_constants.map(|t| {
                    if t > 0.0 {
                        let moved = 1.0 - (-h / t).exp();
                        (moved, 1.0 - t / h * moved)
                    } else {
                        (1.0, 1.0)
                    }
                });
                let plan = StepPlan {
                    steps,
                    h,
                    lag: lags.map(|l| l.0),
                    mean_lag: lags.map(|l| l.1),
                    refresh_every: (self.config.rigid_body_period / h).round().max(1.0),
                };
                self.plan_cache = Some((key, plan));
                plan
            }
        }
    }

    /// How [`Plant::advance`] divides `duration`: into whole steps no longer than the
    /// configured one (less a rounding tolerance), and their length, s.
    pub fn steps_in(&self, duration: f64) -> (usize, f64) {
        let n = (duration / self.config.step * (1.0 - 1e-9)).ceil().max(1.0) as usize;
        (n, duration / n as f64)
    }

    /// Advances by `duration` with the valve commands `u` (V) held.
    pub fn advance(&mut self, u: &[f64; 3], duration: f64) -> Result<(), PlantError> {
        let plan = self.step_plan(duration);
        for _ in 0..plan.steps {
            self.step(u, &plan)?;
        }
        Ok(())
    }

    /// One step of `h` seconds; the rigid-body terms are refreshed first once they are
    /// `refresh_every` steps old.
    fn step(&mut self, u: &[f64; 3], plan: &StepPlan) -> Result<(), PlantError> {
        let h = plan.h;
        if self.steps_since_refresh as f64 >= plan.refresh_every {
            self.refresh(plan.h * plan.refresh_every)?;
        }
        self.steps_since_refresh += 1;
        let p = &self.parameters;
        let hy = &p.hydraulics;
        let supply = self.supply_pressure;
        let transition = self.config.orifice_transition;
        let laminar = 1.0 / transition.sqrt();
        let half_compliance = 0.5 / hy.bulk_modulus;
        let fz = &self.frozen;
        let dq = self.state.q - fz.q;
        let y = fz.y + fz.arms.component_mul(&dq);
        let tip = fz.tip + fz.j * dq;
        let (contact, anchor, cut) = self.soil_contact(&tip, &(fz.j * self.state.qd));
        self.state.soil_anchor = anchor;
        self.last_contact = contact;

        // Valves (eq. 24 with a first-order spool lag, exact for the held command). The
        // flows of the step use the spool's mean position over it: with the spool's
        // position at the step's end instead, the valve would lead its lag by about h/2,
        // which at h = 1 ms is an eighth of the 4 ms lag and shows in the axis loops.
        let mut spool = [0.0; 3];
        for i in 0..3 {
            let c = &p.cylinders[i];
            let command = u[i].clamp(c.voltage_min, c.voltage_max);
            let start = self.state.spool[i];
            (spool[i], self.state.spool[i]) = if c.spool_time_constant > 0.0 {
                (start + (command - start) * plan.mean_lag[i], start + (command - start) * plan.lag[i])
            } else {
                (command, command)
            };
        }

        // Forces on the pistons, then the joints (eq. 1).
        let v_old = fz.arms.component_mul(&self.state.qd);
        let mut piston = [0.0; 3];
        let mut friction = [0.0; 3];
        let mut damping = [0.0; 3];
        let mut stop = [0.0; 3];
        let mut tau = Vector3::zeros();
        // The friction's velocity dependence is taken linearly implicitly: its slope near
        // zero velocity (the smoothed Coulomb sign's, F_C/ε) times h over the cylinder's
        // mass exceeds 2 at a millisecond's step, and explicitly the friction would then
        // chatter from step to step around a standstill. With c = ∂F/∂v per cylinder and
        // the moment arms a, (D + h·diag(a²c))·Δθ̇ = h·(τ − bias − Jᵀ F_e).
        let mut m = fz.d;
        for i in 0..3 {
            let c = &p.cylinders[i];
            piston[i] = c.head_area * self.state.p1[i] - c.annulus_area * self.state.p2[i];
            (friction[i], damping[i]) = self.friction_and_damping(i, v_old[i]);
            stop[i] = self.end_stop(i, y[i], v_old[i]);
            tau[i] = fz.arms[i] * (piston[i] - friction[i] + stop[i]);
            m[(i, i)] += h * fz.arms[i] * fz.arms[i] * damping[i];
        }
        let load = Vector3::from(contact.load);
        let dqd = spd_solve(&m, &((tau - fz.bias - fz.j.transpose() * load) * h))
            .ok_or(PlantError::SingularInertia { time: self.state.time })?;
        let qd_new = self.state.qd + dqd;
        let v = fz.arms.component_mul(&qd_new);
        // The friction the step applied.
        for i in 0..3 {
            friction[i] += damping[i] * (v[i] - v_old[i]);
        }

        // Chamber pressures (eq. 25, corrected) with the new velocity.
        for i in 0..3 {
            let c = &p.cylinders[i];
            let (p1, p2) = (self.state.p1[i], self.state.p2[i]);
            let x = spool[i];
            let k = c.flow_gain * x;
            // Each land's flow and its slope against its own chamber's pressure: the
            // valve's pressure feedback, stiff near a chamber at supply or tank pressure.
            let (head_land, rod_land) =
                if x >= 0.0 { (supply - p1, p2 - hy.tank_pressure) } else { (p1 - hy.tank_pressure, supply - p2) };
            let ((r1, slope1), (r2, slope2)) =
                (orifice(head_land, transition, laminar), orifice(rod_land, transition, laminar));
            let (q1, q2) = (k * r1, k * r2);
            let leak = hy.internal_leakage * (p1 - p2);
            let yi = y[i].clamp(0.0, c.stroke);
            let (v1, v2) = (c.head_area * yi + c.hose_volume, c.annulus_area * (c.stroke - yi) + c.hose_volume);
            // Linearly implicit in each chamber's own pressure (the flow at the new pressure
            // to first order): unconditionally stable for the valve's pressure feedback,
            // whose rate |k|·β/(2V√Δp) exceeds 2/h near the end of the stroke; the oil
            // column's coupling to the piston stays symplectic.
            // With g = hβ/V: ΔP = g·(net inflow)/(1 + g·s) = hβ·(net inflow)/(V + hβ·s).
            let h_beta = h * hy.bulk_modulus;
            let (s1, s2) = (k.abs() * slope1, k.abs() * slope2);
            let dp1 = h_beta * (q1 - leak - c.head_area * v[i]) / (v1 + h_beta * s1);
            let dp2 = -h_beta * (q2 - leak - c.annulus_area * v[i]) / (v2 + h_beta * s2);
            // The flows the step used: Q₁ falls as P₁ rises, Q₂ (out of the rod side) grows.
            let (q1, q2) = (q1 - s1 * dp1, q2 + s2 * dp2);
            let (throttle, from_supply, to_tank) = if x >= 0.0 {
                (head_land * q1 + rod_land * q2, q1, q2)
            } else {
                (-(head_land * q1 + rod_land * q2), -q2, -q1)
            };
            let (p1_new, p2_new) = (p1 + dp1, p2 + dp2);
            let (c1, c2) = (
                p1_new.clamp(hy.tank_pressure, hy.relief_pressure),
                p2_new.clamp(hy.tank_pressure, hy.relief_pressure),
            );
            let e = &mut self.energy;
            e.supply += h * supply * from_supply;
            e.tank += h * hy.tank_pressure * to_tank;
            e.throttling += h * throttle;
            e.leakage += h * leak * (p1 - p2);
            e.piston += h * piston[i] * v[i];
            // d/dt(VP²/2β) = P(Q − leak − V̇) + V̇P²/(2β) on each chamber.
            e.compressibility += h * (c.head_area * v[i] * p1 * p1 - c.annulus_area * v[i] * p2 * p2) * half_compliance;
            if (c1, c2) != (p1_new, p2_new) {
                // Zero (exactly) unless a pressure was clamped, which it rarely is.
                e.clamps += (v1 * (p1_new * p1_new - c1 * c1) + v2 * (p2_new * p2_new - c2 * c2)) * half_compliance;
            }
            e.friction += h * friction[i] * v[i];
            e.end_stops -= h * stop[i] * v[i];
            self.state.p1[i] = c1;
            self.state.p2[i] = c2;
        }
        self.energy.soil += h * load.dot(&(fz.j * qd_new));
        self.energy.potential += h * fz.gravity.dot(&qd_new);
        self.state.qd = qd_new;
        self.state.q += qd_new * h;
        self.state.time += h;
        if let (Some(b), Some(soil)) = (&self.bucket, &self.soil) {
            // The soil cut this step fills the bucket: width × depth × length of cut.
            let fill = soil.density * b.width * contact.depth * cut;
            self.state.payload = (self.state.payload + fill).min(b.capacity * soil.density);
        }
        let finite = excavator_control::math::all_finite;
        let finite = finite(self.state.q.as_slice())
            & finite(self.state.qd.as_slice())
            & finite(&self.state.p1)
            & finite(&self.state.p2);
        if finite { Ok(()) } else { Err(PlantError::Diverged { time: self.state.time }) }
    }

    /// The oil's stored compression energy Σ VP²/(2β), J.
    pub fn oil_energy(&self) -> f64 {
        let p = &self.parameters;
        let y = self.cylinder_positions();
        (0..3)
            .map(|i| {
                let c = &p.cylinders[i];
                let yi = y[i].clamp(0.0, c.stroke);
                let (v1, v2) = (c.head_area * yi + c.hose_volume, c.annulus_area * (c.stroke - yi) + c.hose_volume);
                (v1 * self.state.p1[i].powi(2) + v2 * self.state.p2[i].powi(2)) / (2.0 * p.hydraulics.bulk_modulus)
            })
            .sum()
    }

    /// The gravity torque now (for the potential-energy integral).
    pub fn gravity_torque(&self) -> Vector3<f64> {
        self.frozen.gravity
    }

    /// The task's dump phase, for `dt` seconds: the bucket, turned over, empties a full
    /// load per second, but only out of the soil (a bucket still buried keeps its load).
    pub fn dump(&mut self, dt: f64) {
        if self.last_contact.depth > 0.0 {
            return;
        }
        let full = self.bucket.map_or(0.0, |b| b.capacity * self.soil.map_or(0.0, |s| s.density));
        self.state.payload = (self.state.payload - full * dt).max(0.0);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::Rng;

    /// The PC05's reference model and a pose inside its joint box.
    fn pc05_at_a_pose() -> (excavator_model::ReferenceModel, Vector3<f64>) {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../machine-specs/pc05.yaml");
        let spec = excavator_spec::load(&path, "pc05.yaml").unwrap_or_else(|d| panic!("{d}")).spec;
        (excavator_model::ReferenceModel::new(&spec), Vector3::new(0.5, -1.5, -1.0))
    }

    /// `advance` keeps its division into steps between calls; a change of the step, the
    /// refresh period or a spool time constant between calls is honoured: the plant ends
    /// bit for bit where the same plant with its kept division thrown away does, and not
    /// where the old settings lead.
    #[test]
    fn a_changed_step_or_spool_lag_between_samples_is_honoured() {
        let (model, q) = pc05_at_a_pose();
        let mut plant = Plant::at_rest(model, PlantConfig::default(), q).unwrap_or_else(|e| panic!("{e}"));
        let u = [2.0, -3.0, 4.0];
        plant.advance(&u, 1e-3).unwrap_or_else(|e| panic!("{e}"));
        let mut unchanged = plant.clone();
        plant.config.step = 2.5e-4;
        plant.config.rigid_body_period = 5e-4;
        plant.parameters.cylinders[1].spool_time_constant = 0.02;
        let mut rebuilt = plant.clone();
        rebuilt.plan_cache = None;
        for p in [&mut plant, &mut rebuilt, &mut unchanged] {
            p.advance(&u, 1e-3).unwrap_or_else(|e| panic!("{e}"));
        }
        assert_eq!(plant.state, rebuilt.state);
        assert_ne!(plant.state, unchanged.state);
        assert_eq!(plant.plan_cache.map(|(_, plan)| (plan.steps, plan.h)), Some((4, 2.5e-4)));
    }

    /// A refresh period shorter than the step holds the terms for one step, from that
    /// step's midpoint: the plant ends where one with the period equal to the step does.
    #[test]
    fn a_refresh_period_below_the_step_is_one_step() {
        let (model, q) = pc05_at_a_pose();
        let config = PlantConfig { step: 1e-3, ..PlantConfig::default() };
        let mut a = Plant::at_rest(model.clone(), PlantConfig { rigid_body_period: 1e-3, ..config }, q)
            .unwrap_or_else(|e| panic!("{e}"));
        let mut b = Plant::at_rest(model, PlantConfig { rigid_body_period: 0.0, ..config }, q)
            .unwrap_or_else(|e| panic!("{e}"));
        for k in 0..200 {
            let u = [3.0, -2.0, 4.0].map(|x| x * (k as f64 * 0.05).sin());
            a.advance(&u, 1e-3).unwrap_or_else(|e| panic!("{e}"));
            b.advance(&u, 1e-3).unwrap_or_else(|e| panic!("{e}"));
        }
        assert_eq!(a.state, b.state);
    }

    #[test]
    fn the_adjugate_solve_is_the_cholesky_solve_and_refuses_what_is_not_positive_definite() {
        let mut rng = Rng::new(3);
        for _ in 0..1000 {
            let a = Matrix3::from_fn(|_, _| rng.gaussian());
            let d = a * a.transpose() + Matrix3::identity() * 1e-3;
            let b = Vector3::from_fn(|_, _| rng.gaussian());
            let reference = d.cholesky().map(|c| c.solve(&b));
            let ours = spd_solve(&d, &b);
            let (Some(reference), Some(ours)) = (reference, ours) else { panic!("{d} was refused") };
            assert!((ours - reference).norm() <= 1e-9 * reference.norm().max(1.0), "{ours} vs {reference}");
        }
        let b = Vector3::new(1.0, 2.0, 3.0);
        let indefinite = Matrix3::new(1.0, 2.0, 0.0, 2.0, 1.0, 0.0, 0.0, 0.0, 1.0);
        assert!(spd_solve(&indefinite, &b).is_none());
        assert!(spd_solve(&(-Matrix3::<f64>::identity()), &b).is_none());
        assert!(spd_solve(&Matrix3::from_element(f64::NAN), &b).is_none());
        // Positive determinant, negative definite in the first two coordinates.
        assert!(spd_solve(&Matrix3::from_diagonal(&Vector3::new(-1.0, -1.0, 1.0)), &b).is_none());
    }
}
