//! The sliding-mode impedance controller of Section 3 (eqs. 12–23) as an outer law.
//!
//! Target impedance (eq. 12): M_t ë_P + B_t ė_P + K_t e_P = e_F with e_P = x_r − x and
//! e_F = F_r + F_e (eq. 13, F_r an independent set-point; paper-notes). Sliding functions
//! (eqs. 14–15): s = ẋ − ẋ_s with
//! ẋ_s = ẋ_r + M_t⁻¹B_t e_P + M_t⁻¹K_t ∫e_P − M_t⁻¹∫e_F. Control (eqs. 18–23):
//! u = Ĥẍ_s + Ĉ_xẋ_s + Ĝ_x + F̂_e − Q sgn(s) − K(s)s, K_i = K_i,max(1 − e^(−|s_i|/δ_i)),
//! and the joint torque ÃF = Jᵀu (eq. 10).
//!
//! The cylinders also need motion references. Their position follows the *compliant*
//! reference x_c = x_r − e_c, where e_c is the target impedance (eq. 12) driven by the
//! measured e_F: the pose the impedance asks for. Their velocity is the sliding reference
//! ẋ_s of eq. 15 itself, so that each cylinder's velocity error is s mapped to its piston:
//! the cylinder loops' sliding modes (eqs. 36–41, at the axis rate) drive s to zero, which
//! the tuning term K(s)s of eq. 21 alone, at the paper's gains, does not (paper-notes,
//! "eq. 14: the cylinders close the loop on s").
//!
//! While the cylinders saturate, the integrals are held and the impulse M_t s they could not
//! deliver is written off ∫e_F, so that s restarts from zero when they can follow again
//! instead of winding up against an end stop or a valve's limit.

use nalgebra::{Matrix3, Vector3};

use crate::arm::{ArmState, Flags, JointCommand, TipReference, joint_rates};
use crate::arm_controller::OuterLaw;
use crate::gains::ImpedanceGains;
use crate::machine::Machine;
use crate::math::exp;

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ImpedanceLaw {
    gains: ImpedanceGains,
    sample_time: f64,
    m_inv: Matrix3<f64>,
    m_inv_b: Matrix3<f64>,
    m_inv_k: Matrix3<f64>,
    /// (M_t + B_tT + K_tT²)⁻¹ for the backward-Euler step of the target impedance.
    implicit_step: Matrix3<f64>,
    /// ∫e_P dτ.
    pub position_integral: Vector3<f64>,
    /// ∫e_F dτ.
    pub force_integral: Vector3<f64>,
    /// e_c, ė_c: the target impedance's own displacement from x_r.
    compliance: Vector3<f64>,
    compliance_rate: Vector3<f64>,
    /// s of the last sample.
    pub sliding: Vector3<f64>,
    last_joint_reference: Option<Vector3<f64>>,
    /// The cylinders saturated last sample: hold the integrals and write s off (anti-windup).
    hold_integrals: bool,
}

fn sgn(x: f64) -> f64 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else {
        0.0
    }
}

impl ImpedanceLaw {
    /// `None` when M_t or the implicit step matrix cannot be inverted (validation rules
    /// out both for a checked spec).
    pub fn new(gains: ImpedanceGains, sample_time: f64) -> Option<ImpedanceLaw> {
        let (m_inv, implicit_step) = Self::inverses(&gains, sample_time)?;
        Some(Self::with_inverses(gains, sample_time, m_inv, implicit_step))
    }

    /// M_t⁻¹ and the implicit step's (M_t + B_tT + K_tT²)⁻¹, the two inverses the law
    /// needs; `None` if either matrix is singular. Generated code computes them when the
    /// spec is compiled and builds the law with [`ImpedanceLaw::with_inverses`].
    pub fn inverses(gains: &ImpedanceGains, sample_time: f64) -> Option<(Matrix3<f64>, Matrix3<f64>)> {
        let t = sample_time;
        Some((gains.mass.try_inverse()?, (gains.mass + gains.damping * t + gains.stiffness * (t * t)).try_inverse()?))
    }

    /// The law from its gains and the [`ImpedanceLaw::inverses`] of them, computed beforehand.
    pub fn with_inverses(
        gains: ImpedanceGains,
        sample_time: f64,
        m_inv: Matrix3<f64>,
        implicit_step: Matrix3<f64>,
    ) -> ImpedanceLaw {
        ImpedanceLaw {
            gains,
            sample_time,
            m_inv,
            m_inv_b: m_inv * gains.damping,
            m_inv_k: m_inv * gains.stiffness,
            implicit_step,
            position_integral: Vector3::zeros(),
            force_integral: Vector3::zeros(),
            compliance: Vector3::zeros(),
            compliance_rate: Vector3::zeros(),
            sliding: Vector3::zeros(),
            last_joint_reference: None,
            hold_integrals: false,
        }
    }

    /// The compliant reference's displacement e_c = x_r − x_c.
    pub fn compliance(&self) -> Vector3<f64> {
        self.compliance
    }

    /// One backward-Euler step of M_t ë + B_t ė + K_t e = e_F; returns ë.
    fn step_target_impedance(&mut self, e_f: &Vector3<f64>) -> Vector3<f64> {
        let t = self.sample_time;
        let g = &self.gains;
        let acc = self.implicit_step
            * (e_f - g.damping * self.compliance_rate - g.stiffness * (self.compliance + self.compliance_rate * t));
        self.compliance_rate += acc * t;
        self.compliance += self.compliance_rate * t;
        acc
    }
}

impl OuterLaw for ImpedanceLaw {
    fn reset(&mut self) {
        self.position_integral = Vector3::zeros();
        self.force_integral = Vector3::zeros();
        self.compliance = Vector3::zeros();
        self.compliance_rate = Vector3::zeros();
        self.sliding = Vector3::zeros();
        self.last_joint_reference = None;
        self.hold_integrals = false;
    }

    fn command<M: Machine>(&mut self, m: &M, state: &ArmState, r: &TipReference, flags: &mut Flags) -> JointCommand {
        let (q, qd) = (&state.joint_angles, &state.joint_velocities);
        let t = self.sample_time;
        let (x, j) = (state.terms.tip, state.terms.jacobian);
        let xd = j * qd;
        // eq. 13
        let e_p = r.pose - x;
        let e_p_dot = r.velocity - xd;
        let e_f = r.force + state.tip_force;
        if !self.hold_integrals {
            self.position_integral += e_p * t;
            self.force_integral += e_f * t;
        }
        // eq. 15 and its time derivative
        let sliding_velocity = |law: &Self| {
            r.velocity + law.m_inv_b * e_p + law.m_inv_k * law.position_integral - law.m_inv * law.force_integral
        };
        let mut xd_s = sliding_velocity(self);
        if self.hold_integrals {
            // M_t s = −(M_tė_P + B_te_P + K_t∫e_P − ∫e_F): moving M_t s into ∫e_F zeroes s.
            self.force_integral -= self.gains.mass * (xd - xd_s);
            xd_s = sliding_velocity(self);
        }
        let xdd_s = r.acceleration + self.m_inv_b * e_p_dot + self.m_inv_k * e_p - self.m_inv * e_f;
        // eq. 14
        let s = xd - xd_s;
        self.sliding = s;
        // eq. 19, with the nominal dynamics of eq. 6
        let cart = state.terms.cartesian_dynamics();
        let u_hat = cart.inertia * xdd_s + cart.coriolis * xd_s + cart.gravity + state.tip_force;
        // eqs. 21–23
        let g = &self.gains;
        let u = Vector3::from_fn(|i, _| {
            let k = g.tuning_gain_max[i] * (1.0 - exp(-s[i].abs() / g.tuning_width[i]));
            u_hat[i] - g.switching_gain[i] * sgn(s[i]) - k * s[i]
        });
        // eq. 10: u = J⁻ᵀÃF, so ÃF = Jᵀu.
        let torque = j.transpose() * u;

        // The compliant reference for the cylinders' positions and accelerations, the
        // sliding reference for their velocities. ẍ_c, not ẍ_s: ẍ_s carries ė_P, the
        // observers' velocity noise, which as the cylinders' feed-forward (−Mc₂v̇_r of
        // eq. 39) shook the large machine's slow valves (paper-notes, eq. 14).
        let acc = self.step_target_impedance(&e_f);
        let x_c = r.pose - self.compliance;
        let xdd_c = r.acceleration - acc;
        let position = match m.inverse_kinematics(&x_c) {
            Ok(q_c) => q_c,
            Err(_) => {
                flags.reference_unreachable = true;
                self.last_joint_reference.unwrap_or(*q)
            }
        };
        self.last_joint_reference = Some(position);
        let (velocity, acceleration, singular_c) = joint_rates(m, &position, &xd_s, &xdd_c);
        flags.singular_pose |= singular_c;
        JointCommand { torque, position, velocity, acceleration }
    }

    fn saturation_feedback(&mut self, saturated: bool) {
        self.hold_integrals = saturated;
    }
}
