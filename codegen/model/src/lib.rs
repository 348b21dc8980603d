//! The reference model: a machine's kinematics, dynamics and cylinder geometry computed from
//! any validated spec at run time.
//!
//! It has three jobs: the kinematic checks of the validator ([`checks`]), the plant of the
//! simulator, and the independent oracle that generated code is tested against. It is
//! written for clarity and correctness (general formulas over the chain, exact
//! derivatives), in fixed-size types, with no heap in its evaluation functions.

#![cfg_attr(not(test), warn(clippy::unwrap_used, clippy::expect_used, clippy::panic))]

pub mod chain;
pub mod checks;
pub mod cylinders;
pub mod dynamics;
pub mod identify;
pub mod ik;
pub mod planar;
pub mod regressor;
pub mod stability;
pub mod urdf_export;
pub mod working_range;

use excavator_control::{
    ControllerGains, CylinderParameters, HybridGains, HydraulicGains, HydraulicParameters, ImpedanceGains,
    KinematicsError, Machine, ObserverGains, Parameters, PositionGains, WeightTareGains,
};
use excavator_spec::MachineSpec;
use excavator_spec::ir::BoundaryLayer;
use nalgebra::{Matrix3, Vector3};

use chain::{Chain, Frames};
use cylinders::CylinderMap;
use ik::Limits;
use planar::{Point, point};

/// A machine built from its spec.
#[derive(Clone, Debug)]
pub struct ReferenceModel {
    pub chain: Chain,
    pub cylinders: [CylinderMap; 3],
    gravity: Point,
    limits: Limits,
    parameters: Parameters,
}

/// The control crate's constants for a validated spec.
pub fn parameters(spec: &MachineSpec) -> Parameters {
    let l = &spec.linkage;
    let h = &spec.hydraulics;
    Parameters {
        joint_lower: l.joints.each_ref().map(|j| j.lower),
        joint_upper: l.joints.each_ref().map(|j| j.upper),
        gravity: spec.gravity,
        cylinders: spec.cylinders.each_ref().map(|c| CylinderParameters {
            head_area: c.head_area(),
            annulus_area: c.annulus_area(),
            stroke: c.stroke,
            retracted_length: c.retracted_length,
            hose_volume: c.hose_volume,
            moving_mass: c.moving_mass,
            coulomb_friction: c.friction.coulomb,
            viscous_friction: c.friction.viscous,
            breakaway_friction: c.friction.breakaway,
            breakaway_velocity: c.friction.breakaway_velocity,
            load_pin: c.load_pin,
            flow_gain: c.valve.flow_gain,
            voltage_min: c.valve.voltage_min,
            voltage_max: c.valve.voltage_max,
            spool_time_constant: c.valve.spool_time_constant.unwrap_or(0.0),
        }),
        hydraulics: HydraulicParameters {
            supply_pressure: h.supply_pressure,
            tank_pressure: h.tank_pressure,
            relief_pressure: h.relief_pressure,
            bulk_modulus: h.bulk_modulus,
            internal_leakage: h.internal_leakage,
        },
    }
}

fn matrix(m: &excavator_spec::ir::Mat3) -> Matrix3<f64> {
    Matrix3::from_fn(|r, c| m[r][c])
}

/// The control crate's gains for a validated spec.
pub fn controller_gains(spec: &MachineSpec) -> ControllerGains {
    let c = &spec.controller;
    let (imp, hyd, obs) = (&c.impedance, &c.hydraulic, &c.observer);
    ControllerGains {
        sample_time: c.sample_time,
        axis_sample_time: c.axis_sample_time,
        impedance: ImpedanceGains {
            mass: matrix(&imp.mass),
            damping: matrix(&imp.damping),
            stiffness: matrix(&imp.stiffness),
            switching_gain: imp.switching_gain,
            tuning_gain_max: imp.tuning_gain_max,
            tuning_width: imp.tuning_width,
        },
        hydraulic: HydraulicGains {
            c1: hyd.c1,
            c2: hyd.c2,
            switching_gain: hyd.switching_gain,
            fuzzy_gain: hyd.fuzzy_gain,
            boundary_layer: match hyd.boundary_layer {
                BoundaryLayer::Sampled => None,
                BoundaryLayer::Fixed(phi) => Some(phi),
            },
            valve_gain_bound: c.uncertainty.valve_gain.1,
        },
        observer: ObserverGains { l1: obs.l1, l2: obs.l2, mu: obs.mu, gamma_e: obs.gamma_e },
        position: PositionGains {
            natural_frequency: c.position.natural_frequency,
            damping_ratio: c.position.damping_ratio,
        },
        hybrid: HybridGains {
            force_axes: c.hybrid.force_axes,
            contact_threshold: c.hybrid.contact_threshold,
            release_threshold: c.hybrid.release_threshold,
            force_integral_gain: c.hybrid.force_integral_gain,
            force_damping: c.hybrid.force_damping,
        },
        weight_tare: c.weight_tare.map(|duration| WeightTareGains { duration, bounds: c.uncertainty.moving_mass }),
    }
}

/// Every pin of the machine in the base frame at one pose (for plots and URDF export).
#[derive(Clone, Copy, Debug)]
pub struct PinPositions {
    /// Boom foot, arm pin, bucket pin.
    pub joints: [Point; 3],
    pub tip: Point,
    /// Each cylinder's base and rod-end pin.
    pub cylinder_ends: [(Point, Point); 3],
    /// The bucket four-bar's H and K, when the bucket cylinder drives one.
    pub four_bar: Option<(Point, Point)>,
}

fn vec3(q: &Vector3<f64>) -> [f64; 3] {
    [q[0], q[1], q[2]]
}

impl ReferenceModel {
    pub fn new(spec: &MachineSpec) -> ReferenceModel {
        let l = &spec.linkage;
        ReferenceModel {
            chain: Chain::new(l),
            cylinders: [0, 1, 2].map(|i| CylinderMap::new(&spec.cylinders[i], &l.joints[i])),
            gravity: point(spec.gravity),
            limits: Limits { lower: l.joints.each_ref().map(|j| j.lower), upper: l.joints.each_ref().map(|j| j.upper) },
            parameters: parameters(spec),
        }
    }

    pub fn frames(&self, q: &Vector3<f64>) -> Frames {
        self.chain.frames(&vec3(q))
    }

    pub fn limits(&self) -> &Limits {
        &self.limits
    }

    /// V(θ), J.
    pub fn potential_energy(&self, q: &Vector3<f64>) -> f64 {
        dynamics::potential_energy(&self.chain, &self.frames(q), &self.gravity)
    }

    /// T(θ, θ̇), J.
    pub fn kinetic_energy(&self, q: &Vector3<f64>, qd: &Vector3<f64>) -> f64 {
        dynamics::kinetic_energy(&self.inertia_matrix(q), qd)
    }

    /// π, the links' inertial parameters ([`regressor`]).
    pub fn inertial_parameters(&self) -> regressor::InertialParameters {
        regressor::parameters(&self.chain)
    }

    /// Y(θ, θ̇, θ̈) with τ = Y·π = D(θ)θ̈ + C(θ, θ̇)θ̇ + G(θ) ([`regressor`]).
    pub fn regressor(&self, q: &Vector3<f64>, qd: &Vector3<f64>, qdd: &Vector3<f64>) -> regressor::Regressor {
        regressor::regressor(&self.chain, &self.frames(q), &self.gravity, qd, qdd)
    }

    /// Every pin, in the base frame.
    pub fn pin_positions(&self, q: &Vector3<f64>) -> PinPositions {
        let f = self.frames(q);
        let parent_to_base = |joint: usize, p: Point| -> Point {
            if joint == 0 { p } else { f.joint[joint - 1] + planar::rotate(f.angle[joint - 1], &p) }
        };
        let mut ends = [(Point::zeros(), Point::zeros()); 3];
        let mut four_bar = None;
        for (i, m) in self.cylinders.iter().enumerate() {
            let alpha_child = |p: Point| -> Point { f.joint[i] + planar::rotate(f.angle[i], &p) };
            ends[i] = match &m.kind {
                // u is the parent pin relative to the joint, in the parent's frame.
                cylinders::MapKind::TwoPin { u, v, .. } => {
                    (f.joint[i] + planar::rotate(if i == 0 { 0.0 } else { f.angle[i - 1] }, u), alpha_child(*v))
                }
                cylinders::MapKind::FourBar { g, .. } => {
                    let p = m.four_bar_pose(q[i]);
                    four_bar = Some((parent_to_base(i, p.h), parent_to_base(i, p.k)));
                    (parent_to_base(i, *g), parent_to_base(i, p.h))
                }
            };
        }
        PinPositions { joints: f.joint, tip: f.tip, cylinder_ends: ends, four_bar }
    }
}

impl Machine for ReferenceModel {
    fn parameters(&self) -> &Parameters {
        &self.parameters
    }

    fn tip_pose(&self, q: &Vector3<f64>) -> Vector3<f64> {
        let f = self.frames(q);
        Vector3::new(f.tip.x, f.tip.y, f.angle[2])
    }

    fn jacobian(&self, q: &Vector3<f64>) -> Matrix3<f64> {
        let f = self.frames(q);
        let jv = self.chain.point_jacobian(&f, &f.tip, 2);
        let jw = self.chain.angular_jacobian(2);
        Matrix3::from_fn(|r, c| match r {
            0 => jv[c].x,
            1 => jv[c].y,
            _ => jw[c],
        })
    }

    fn jacobian_derivative(&self, q: &Vector3<f64>, qd: &Vector3<f64>) -> Matrix3<f64> {
        let f = self.frames(q);
        let mut out = Matrix3::zeros();
        for m in 0..3 {
            let d = self.chain.point_jacobian_derivative(&f, &f.tip, 2, m);
            for c in 0..3 {
                out[(0, c)] += d[c].x * qd[m];
                out[(1, c)] += d[c].y * qd[m];
            }
        }
        out
    }

    fn inverse_kinematics(&self, x: &Vector3<f64>) -> Result<Vector3<f64>, KinematicsError> {
        ik::inverse_kinematics(&self.chain, &self.limits, x)
    }

    fn inertia_matrix(&self, q: &Vector3<f64>) -> Matrix3<f64> {
        dynamics::inertia_matrix(&self.chain, &self.frames(q))
    }

    fn coriolis_matrix(&self, q: &Vector3<f64>, qd: &Vector3<f64>) -> Matrix3<f64> {
        dynamics::coriolis_matrix(&self.chain, &self.frames(q), qd)
    }

    fn gravity_vector(&self, q: &Vector3<f64>) -> Vector3<f64> {
        dynamics::gravity_vector(&self.chain, &self.frames(q), &self.gravity)
    }

    fn cylinder_positions(&self, q: &Vector3<f64>) -> Vector3<f64> {
        Vector3::from_fn(|i, _| self.cylinders[i].position(q[i]))
    }

    fn joint_angles(&self, y: &Vector3<f64>) -> Result<Vector3<f64>, KinematicsError> {
        let mut q = Vector3::zeros();
        for i in 0..3 {
            q[i] = self.cylinders[i].angle_at(y[i])?;
        }
        Ok(q)
    }

    fn moment_arms(&self, q: &Vector3<f64>) -> Vector3<f64> {
        Vector3::from_fn(|i, _| self.cylinders[i].moment_arm(q[i]))
    }
}
