//! Small plants for the control laws' tests: one electrohydraulic cylinder (eq. 25 with a
//! lumped mass), and the PC05 arm as rigid bodies with ideal torque actuators.

#![allow(dead_code)]

use excavator_control::hydraulics::{pressure_rates, ram_force};
use excavator_control::{ControllerGains, CylinderParameters, HydraulicParameters, Machine, Parameters};
use excavator_model::ReferenceModel;
use nalgebra::Vector3;

pub fn pc05() -> (ReferenceModel, Parameters, ControllerGains) {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../machine-specs/pc05.yaml");
    let spec = excavator_spec::load(&root, "pc05.yaml").unwrap_or_else(|d| panic!("{d}")).spec;
    let model = ReferenceModel::new(&spec);
    let p = *model.parameters();
    (model, p, excavator_model::controller_gains(&spec))
}

/// A cylinder driving a lumped mass against a load: eq. 25 with the valve of eq. 24.
#[derive(Clone, Copy, Debug)]
pub struct CylinderPlant {
    pub c: CylinderParameters,
    pub h: HydraulicParameters,
    /// The moving mass, kg.
    pub mass: f64,
    /// External load force opposing extension, N.
    pub load: f64,
    pub y: f64,
    pub v: f64,
    pub p1: f64,
    pub p2: f64,
}

impl CylinderPlant {
    /// At rest at `y`, with the chamber pressures that hold `load` (rod side at a quarter
    /// of the supply pressure).
    pub fn at_rest(c: CylinderParameters, h: HydraulicParameters, mass: f64, load: f64, y: f64) -> Self {
        let p2 = 0.25 * h.supply_pressure;
        let p1 = (load + c.annulus_area * p2) / c.head_area;
        CylinderPlant { c, h, mass, load, y, v: 0.0, p1, p2 }
    }

    pub fn force(&self) -> f64 {
        ram_force(&self.c, self.p1, self.p2)
    }

    fn derivative(&self, s: [f64; 4], u: f64) -> [f64; 4] {
        let [y, v, p1, p2] = s;
        let friction = self.c.viscous_friction * v;
        let a = (ram_force(&self.c, p1, p2) - self.load - friction) / self.mass;
        let (p1d, p2d) = pressure_rates(&self.c, &self.h, y, v, p1, p2, u);
        [v, a, p1d, p2d]
    }

    /// Advances by `dt` with RK4 and the valve command `u` held.
    pub fn step(&mut self, u: f64, dt: f64) {
        let s = [self.y, self.v, self.p1, self.p2];
        let add =
            |a: [f64; 4], b: [f64; 4], k: f64| [a[0] + k * b[0], a[1] + k * b[1], a[2] + k * b[2], a[3] + k * b[3]];
        let k1 = self.derivative(s, u);
        let k2 = self.derivative(add(s, k1, dt / 2.0), u);
        let k3 = self.derivative(add(s, k2, dt / 2.0), u);
        let k4 = self.derivative(add(s, k3, dt), u);
        let n = [0, 1, 2, 3].map(|i| s[i] + dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]));
        [self.y, self.v, self.p1, self.p2] = n;
    }
}

/// The arm as rigid bodies driven by ideal joint torques, with a constant generalised force
/// F_e exerted by the tip on the environment (eq. 1: D θ̈ + Cθ̇ + G = τ − JᵀF_e).
pub struct ArmPlant<'a> {
    pub model: &'a ReferenceModel,
    pub q: Vector3<f64>,
    pub qd: Vector3<f64>,
    pub tip_load: Vector3<f64>,
}

impl ArmPlant<'_> {
    fn acceleration(&self, q: &Vector3<f64>, qd: &Vector3<f64>, tau: &Vector3<f64>) -> Vector3<f64> {
        let t = tau - self.model.load_torques(q, &self.tip_load);
        self.model.forward_dynamics(q, qd, &t).unwrap_or_else(|| panic!("D not positive definite at {q}"))
    }

    pub fn step(&mut self, tau: &Vector3<f64>, dt: f64) {
        let (q, qd) = (self.q, self.qd);
        let k1 = (qd, self.acceleration(&q, &qd, tau));
        let k2 = (qd + k1.1 * (dt / 2.0), self.acceleration(&(q + k1.0 * (dt / 2.0)), &(qd + k1.1 * (dt / 2.0)), tau));
        let k3 = (qd + k2.1 * (dt / 2.0), self.acceleration(&(q + k2.0 * (dt / 2.0)), &(qd + k2.1 * (dt / 2.0)), tau));
        let k4 = (qd + k3.1 * dt, self.acceleration(&(q + k3.0 * dt), &(qd + k3.1 * dt), tau));
        self.q += (k1.0 + k2.0 * 2.0 + k3.0 * 2.0 + k4.0) * (dt / 6.0);
        self.qd += (k1.1 + k2.1 * 2.0 + k3.1 * 2.0 + k4.1) * (dt / 6.0);
    }
}
