//! The planar serial chain base → boom → arm → bucket: frames, forward kinematics, point
//! Jacobians and their derivatives, written for clarity (the generated code is where speed
//! comes from).
//!
//! Joint k turns body k about the y axis through its origin. Body frames: body k sits at
//! `origin[k]` in the frame of body k−1 (the base for k = 0), turned counterclockwise by
//! `offset[k] + sign[k]·θ_k`.

use excavator_spec::ir::Linkage;

use crate::planar::{Point, perp, point, rotate};

/// The constant geometry of the chain.
#[derive(Clone, Debug)]
pub struct Chain {
    pub origin: [Point; 3],
    pub offset: [f64; 3],
    pub sign: [f64; 3],
    pub tip: Point,
    pub mass: [f64; 3],
    /// Centres of mass in their body frames.
    pub com: [Point; 3],
    pub pitch_inertia: [f64; 3],
}

/// Where every frame is at one set of joint angles, in the base frame.
#[derive(Clone, Copy, Debug)]
pub struct Frames {
    /// The joint (body-frame origin) positions.
    pub joint: [Point; 3],
    /// The absolute angles of the body frames.
    pub angle: [f64; 3],
    pub tip: Point,
    pub com: [Point; 3],
}

impl Chain {
    pub fn new(l: &Linkage) -> Chain {
        Chain {
            origin: l.joints.each_ref().map(|j| point(j.origin)),
            offset: l.joints.each_ref().map(|j| j.angle_offset),
            sign: l.joints.each_ref().map(|j| j.axis_sign),
            tip: point(l.tip),
            mass: l.links.each_ref().map(|k| k.mass),
            com: l.links.each_ref().map(|k| point(k.centre_of_mass)),
            pitch_inertia: l.links.each_ref().map(|k| k.pitch_inertia),
        }
    }

    /// The angle of body k's frame relative to its parent's.
    pub fn relative_angle(&self, k: usize, theta: f64) -> f64 {
        self.offset[k] + self.sign[k] * theta
    }

    pub fn frames(&self, q: &[f64; 3]) -> Frames {
        let mut joint = [Point::zeros(); 3];
        let mut angle = [0.0; 3];
        let mut parent_angle = 0.0;
        let mut parent_origin = Point::zeros();
        for k in 0..3 {
            joint[k] = parent_origin + rotate(parent_angle, &self.origin[k]);
            angle[k] = parent_angle + self.relative_angle(k, q[k]);
            parent_angle = angle[k];
            parent_origin = joint[k];
        }
        let tip = joint[2] + rotate(angle[2], &self.tip);
        let com = [0, 1, 2].map(|k| joint[k] + rotate(angle[k], &self.com[k]));
        Frames { joint, angle, tip, com }
    }

    /// ∂X/∂θ_k for a point X fixed to body `body`: a rotation about joint k moves it along
    /// perp(X − p_k), if body k carries it.
    pub fn point_jacobian(&self, f: &Frames, x: &Point, body: usize) -> [Point; 3] {
        [0, 1, 2].map(|k| if k <= body { perp(&(x - f.joint[k])) * self.sign[k] } else { Point::zeros() })
    }

    /// ∂p_k/∂θ_m for joint position p_k (it moves with joints before it).
    fn joint_velocity_column(&self, f: &Frames, k: usize, m: usize) -> Point {
        if m < k { perp(&(f.joint[k] - f.joint[m])) * self.sign[m] } else { Point::zeros() }
    }

    /// ∂/∂θ_m of the point Jacobian of X (on body `body`).
    pub fn point_jacobian_derivative(&self, f: &Frames, x: &Point, body: usize, m: usize) -> [Point; 3] {
        let dx = if m <= body { perp(&(x - f.joint[m])) * self.sign[m] } else { Point::zeros() };
        [0, 1, 2].map(|k| {
            if k <= body { perp(&(dx - self.joint_velocity_column(f, k, m))) * self.sign[k] } else { Point::zeros() }
        })
    }

    /// ∂ω_body/∂θ̇_k: each joint up to the body turns it with its sign.
    pub fn angular_jacobian(&self, body: usize) -> [f64; 3] {
        [0, 1, 2].map(|k| if k <= body { self.sign[k] } else { 0.0 })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Two links of length 1 along x, joints at the origin: the textbook 2R arm.
    fn two_r() -> Chain {
        Chain {
            origin: [Point::zeros(), Point::new(1.0, 0.0), Point::new(1.0, 0.0)],
            offset: [0.0; 3],
            sign: [1.0; 3],
            tip: Point::new(0.5, 0.0),
            mass: [1.0; 3],
            com: [Point::new(0.5, 0.0); 3],
            pitch_inertia: [0.1; 3],
        }
    }

    #[test]
    fn straight_and_folded() {
        let c = two_r();
        let f = c.frames(&[0.0, 0.0, 0.0]);
        assert!((f.tip - Point::new(2.5, 0.0)).norm() < 1e-12);
        let f = c.frames(&[std::f64::consts::FRAC_PI_2, 0.0, std::f64::consts::FRAC_PI_2]);
        assert!((f.tip - Point::new(-0.5, 2.0)).norm() < 1e-12, "{}", f.tip);
    }
}
