//! The three digital axis controllers of the paper's machine (§5.1): on each cylinder the
//! discontinuous observer (eqs. 29–31) and the electrohydraulic sliding controller
//! (eqs. 32–41), every axis sample, following the set-points the PC sends every controller
//! sample.
//!
//! A set-point is a piston position y_r, velocity v_r, acceleration v̇_r and ram force F_r.
//! Between set-points the position moves on at v_r and v̇_r, and the force
//! ramps from where it stands to the new F_r over one controller sample: a first-order hold
//! one sample late, which never overshoots (extrapolating the force instead doubled every
//! alternation of the outer law).

use crate::Sensors;
use crate::cylinder_control::{CylinderCommand, CylinderController, CylinderReference, CylinderState};
use crate::gains::ControllerGains;
use crate::machine::Machine;
use crate::observer::Observer;

/// The reflected equivalent mass is kept within this factor range of the spec's moving mass.
pub const MASS_RANGE: (f64, f64) = (0.05, 50.0);

/// What the PC asks of one cylinder.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Setpoint {
    /// y_r, m.
    pub position: f64,
    /// v_r, m/s.
    pub velocity: f64,
    /// v̇_r, m/s² (from the joint trajectory's acceleration: differencing v_r instead
    /// amplifies the outer law's noise a hundredfold at 10 ms).
    pub acceleration: f64,
    /// F_r, N.
    pub force: f64,
}

/// One axis sample's result.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct AxisOutput {
    /// u_v, V, finite and inside each valve's range.
    pub voltages: [f64; 3],
    pub references: [CylinderReference; 3],
    pub states: [CylinderState; 3],
    pub commands: [CylinderCommand; 3],
}

/// One axis sample's measurements, taken once for the observers and the controllers.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Measurement {
    /// y = f(θ) at the encoders' angles, m.
    pub positions: [f64; 3],
    /// F from the load pins or the chamber pressures (eq. 27), N.
    pub forces: [f64; 3],
    /// dy/dθ at the encoders' angles, m/rad.
    pub moment_arms: [f64; 3],
    /// The diagonal of D(θ) there, kg·m².
    pub joint_inertias: [f64; 3],
}

/// The pose-dependent part of a [`Measurement`] and the encoder angles it was taken at. The
/// encoders are quantised, so consecutive axis samples often read the same angles (69 % of
/// the default simulated run's samples), and y, dy/dθ and D(θ)'s diagonal are then the
/// same: [`AxisControllers::measure_reusing`] keeps the last one.
#[derive(Clone, Copy, Debug, PartialEq)]
struct PoseMeasurement {
    joint_angles: [f64; 3],
    positions: [f64; 3],
    moment_arms: [f64; 3],
    joint_inertias: [f64; 3],
}

/// The observers and cylinder controllers of the three axes.
#[derive(Clone, Copy, Debug)]
pub struct AxisControllers {
    pub observers: [Observer; 3],
    pub cylinders: [CylinderController; 3],
    sample_time: f64,
    controller_sample_time: f64,
    references: Option<[CylinderReference; 3]>,
    started: bool,
    /// Σ F over the axis samples since the last set-points, and their count: the PC gets the
    /// interval's mean ram force, not a snapshot that aliases the axis loops' fast forces.
    force_sum: [f64; 3],
    force_samples: u32,
    last_pose: Option<PoseMeasurement>,
    /// The last [`AxisControllers::observe`]'s measurement, for the sample's
    /// [`AxisControllers::control`].
    measured: Option<Measurement>,
}

impl AxisControllers {
    pub fn new<M: Machine>(m: &M, gains: &ControllerGains) -> AxisControllers {
        let p = m.parameters();
        let ta = gains.axis_sample_time;
        AxisControllers {
            observers: [0, 1, 2].map(|i| Observer::new(gains.observer, p.cylinders[i].moving_mass, ta)),
            cylinders: [0, 1, 2].map(|i| CylinderController::new(p.cylinders[i], p.hydraulics, &gains.hydraulic, ta)),
            sample_time: ta,
            controller_sample_time: gains.sample_time,
            references: None,
            started: false,
            force_sum: [0.0; 3],
            force_samples: 0,
            last_pose: None,
            measured: None,
        }
    }

    pub fn reset(&mut self) {
        self.references = None;
        self.started = false;
        self.force_sum = [0.0; 3];
        self.force_samples = 0;
        self.last_pose = None;
        self.measured = None;
    }

    /// The mean ram force since the last call (or, before any sample, zero), N; starts the
    /// next average.
    pub fn take_mean_forces(&mut self) -> [f64; 3] {
        let n = f64::from(self.force_samples.max(1));
        let mean = self.force_sum.map(|f| f / n);
        self.force_sum = [0.0; 3];
        self.force_samples = 0;
        mean
    }

    pub fn sample_time(&self) -> f64 {
        self.sample_time
    }

    /// The observers' piston velocities v̂, m/s.
    pub fn velocities(&self) -> [f64; 3] {
        self.observers.map(|o| o.velocity)
    }

    /// New set-points from the PC.
    pub fn set_setpoints(&mut self, setpoints: &[Setpoint; 3]) {
        let t = self.controller_sample_time;
        let previous = self.references;
        self.references = Some([0, 1, 2].map(|i| {
            let s = setpoints[i];
            match previous {
                Some(p) => CylinderReference {
                    position: s.position,
                    velocity: s.velocity,
                    acceleration: s.acceleration,
                    force: p[i].force,
                    force_rate: (s.force - p[i].force) / t,
                },
                None => CylinderReference {
                    position: s.position,
                    velocity: s.velocity,
                    acceleration: s.acceleration,
                    force: s.force,
                    force_rate: 0.0,
                },
            }
        }));
    }

    /// The measured piston positions and ram forces: y = f(θ), F from the load pin or the
    /// chamber pressures (eq. 27); and the moment arms at the measured pose.
    pub fn measure<M: Machine>(m: &M, sensors: &Sensors) -> Measurement {
        Self::with_forces(m, sensors, &Self::measure_pose(m, &sensors.joint_angles))
    }

    /// [`AxisControllers::measure`], with the pose-dependent part taken over from the last
    /// call when the encoders read the same angles (bit for bit the same result).
    fn measure_reusing<M: Machine>(&mut self, m: &M, sensors: &Sensors) -> Measurement {
        let pose = match self.last_pose {
            Some(last) if last.joint_angles == sensors.joint_angles => last,
            _ => {
                let pose = Self::measure_pose(m, &sensors.joint_angles);
                self.last_pose = Some(pose);
                pose
            }
        };
        Self::with_forces(m, sensors, &pose)
    }

    fn measure_pose<M: Machine>(m: &M, joint_angles: &[f64; 3]) -> PoseMeasurement {
        let mut t = crate::machine::Terms::default();
        m.axis_terms(&nalgebra::Vector3::from(*joint_angles), &mut t);
        let (y, arms, d) = (t.cylinder_positions, t.moment_arms, t.inertia);
        PoseMeasurement {
            joint_angles: *joint_angles,
            positions: y.into(),
            moment_arms: arms.into(),
            joint_inertias: [d[(0, 0)], d[(1, 1)], d[(2, 2)]],
        }
    }

    fn with_forces<M: Machine>(m: &M, sensors: &Sensors, pose: &PoseMeasurement) -> Measurement {
        let p = m.parameters();
        // A loop, not `[0, 1, 2].map`, whose `try_map` the compiler left a call.
        let mut forces = [0.0; 3];
        for (i, force) in forces.iter_mut().enumerate() {
            let c = &p.cylinders[i];
            *force = if c.load_pin {
                sensors.ram_forces[i]
            } else {
                c.head_area * sensors.head_pressures[i] - c.annulus_area * sensors.rod_pressures[i]
            };
        }
        Measurement {
            positions: pose.positions,
            forces,
            moment_arms: pose.moment_arms,
            joint_inertias: pose.joint_inertias,
        }
    }

    /// The first half of an axis sample: the sample's measurement (kept for
    /// [`AxisControllers::control`], and returned: the cascade's outer law takes its moment
    /// arms), the equivalent masses from the pose, and one observer update.
    pub fn observe<M: Machine>(&mut self, m: &M, sensors: &Sensors) -> Measurement {
        let measured = self.measure_reusing(m, sensors);
        self.measured = Some(measured);
        self.update_observers(m, &measured);
        measured
    }

    fn update_observers<M: Machine>(&mut self, m: &M, measured: &Measurement) {
        let p = m.parameters();
        let Measurement { positions: y, forces: force, moment_arms: arms, joint_inertias: d } = *measured;
        if !self.started {
            for i in 0..3 {
                self.observers[i].reset(y[i], force[i]);
            }
            self.started = true;
        }
        // M of eq. 25 is the arm's inertia reflected through the moment arm, D_ii/(dy/dθ)²,
        // which changes twentyfold over the bucket's range; the spec's moving mass bounds it.
        for i in 0..3 {
            let nominal = p.cylinders[i].moving_mass;
            let reflected = d[i] / (arms[i] * arms[i]).max(f64::MIN_POSITIVE);
            let mass = reflected.clamp(MASS_RANGE.0 * nominal, MASS_RANGE.1 * nominal);
            self.observers[i].set_mass(mass);
            self.cylinders[i].set_moving_mass(mass);
            self.force_sum[i] += force[i];
        }
        Observer::update_each(&mut self.observers, &y, &force);
        self.force_samples += 1;
    }

    /// The second half of an axis sample: the valve commands for the current set-points
    /// (moved on since they arrived), from the last [`AxisControllers::observe`]'s
    /// measurement, into `out`. Without set-points or a measurement yet, the valves stay
    /// closed.
    #[inline]
    pub fn control(&mut self, sensors: &Sensors, out: &mut AxisOutput) {
        let AxisOutput { voltages, references, states, commands } = out;
        let (Some(measured), Some(current)) = (self.measured, self.references.as_mut()) else {
            *voltages = [0.0; 3];
            *references = Default::default();
            *states = Default::default();
            *commands = Default::default();
            return;
        };
        let Measurement { positions: y, forces: force, .. } = measured;
        *references = *current;
        for i in 0..3 {
            states[i] = CylinderState {
                position: y[i],
                force: force[i],
                head_pressure: sensors.head_pressures[i],
                rod_pressure: sensors.rod_pressures[i],
                velocity: self.observers[i].velocity,
                load_force: self.observers[i].load_force,
            };
            commands[i] = self.cylinders[i].control(&current[i], &states[i]);
            voltages[i] = commands[i].voltage;
        }
        // The references move on until the next set-points.
        let ta = self.sample_time;
        for r in current.iter_mut() {
            r.position += ta * (r.velocity + 0.5 * ta * r.acceleration);
            r.velocity += ta * r.acceleration;
            r.force += ta * r.force_rate;
        }
    }
}
