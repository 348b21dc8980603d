//! Joint ↔ cylinder maps y = f(θ), θ = f⁻¹(y) and the moment arms dy/dθ, both directions
//! in closed form: the law of cosines for a two-pin cylinder, two circle intersections
//! for the bucket's four-bar.
//!
//! All geometry is expressed in the frame of the joint's parent body, relative to nothing
//! else, so each map depends on its own joint angle only.

use excavator_control::KinematicsError;
use excavator_spec::ir::{Assembly, Body, Cylinder, CylinderLinkage, Joint, JointGeometry};

use crate::planar::{Point, angle, circle_intersection, cross, perp, point, rotate, wrap_into};

/// One cylinder's linkage, ready to evaluate.
#[derive(Clone, Debug)]
pub struct CylinderMap {
    pub joint: usize,
    /// The joint's origin in the parent frame, and its angle law.
    origin: Point,
    offset: f64,
    sign: f64,
    lower: f64,
    upper: f64,
    pub retracted_length: f64,
    pub stroke: f64,
    pub kind: MapKind,
}

#[derive(Clone, Debug)]
pub enum MapKind {
    /// |R(α)v − u| with u the parent pin relative to the joint (parent frame) and v the
    /// child pin (child frame). `branch` is the sign of sin φ over the joint range, φ the
    /// angle between u and R(α)v.
    TwoPin { u: Point, v: Point, branch: f64 },
    /// Cylinder from G to H; H joins the H-link (pivot J, length r_jh) and the bucket link
    /// (length r_hk) to K, a point of the child body.
    FourBar {
        g: Point,
        j: Point,
        k_child: Point,
        r_jh: f64,
        r_hk: f64,
        /// Side of H relative to J → K (+1 left).
        side: f64,
        /// For the inverse: side of H relative to G → J, and of K relative to L → H.
        inverse_side_h: f64,
        inverse_side_k: f64,
    },
}

/// The state of a four-bar at one angle.
#[derive(Clone, Copy, Debug)]
pub struct FourBarPose {
    pub h: Point,
    pub k: Point,
    /// Whether the H-link and bucket link can meet at all.
    pub closes: bool,
}

/// A point on `body` in the frame of the joint's parent, at relative angle `alpha`.
fn in_parent_frame(body: Body, at: [f64; 2], joint: Joint, origin: &Point, alpha: f64) -> Point {
    if body == joint.parent() { point(at) } else { origin + rotate(alpha, &point(at)) }
}

impl CylinderMap {
    pub fn new(c: &Cylinder, g: &JointGeometry) -> CylinderMap {
        let origin = point(g.origin);
        let joint = c.joint;
        let mid = 0.5 * (g.lower + g.upper);
        let mut map = CylinderMap {
            joint: joint.index(),
            origin,
            offset: g.angle_offset,
            sign: g.axis_sign,
            lower: g.lower,
            upper: g.upper,
            retracted_length: c.retracted_length,
            stroke: c.stroke,
            kind: MapKind::TwoPin { u: Point::zeros(), v: Point::zeros(), branch: 1.0 },
        };
        map.kind = match &c.linkage {
            CylinderLinkage::TwoPin { base, rod } => {
                let (parent, child) = if base.body == joint.parent() { (base, rod) } else { (rod, base) };
                let u = point(parent.at) - origin;
                let v = point(child.at);
                let phi = map.relative_angle(mid) + angle(&v) - angle(&u);
                MapKind::TwoPin { u, v, branch: phi.sin().signum() }
            }
            CylinderLinkage::FourBar(f) => {
                let side = match f.assembly {
                    Assembly::Left => 1.0,
                    Assembly::Right => -1.0,
                };
                let g_pin = in_parent_frame(f.base.body, f.base.at, joint, &origin, 0.0);
                let j = point(f.h_link_pivot.at);
                let mut kind = MapKind::FourBar {
                    g: g_pin,
                    j,
                    k_child: point(f.bucket_link_pin.at),
                    r_jh: f.h_link_length,
                    r_hk: f.bucket_link_length,
                    side,
                    inverse_side_h: 1.0,
                    inverse_side_k: 1.0,
                };
                let probe = CylinderMap { kind: kind.clone(), ..map.clone() };
                let pose = probe.four_bar_pose(mid);
                if let MapKind::FourBar { inverse_side_h, inverse_side_k, .. } = &mut kind {
                    *inverse_side_h = cross(&(j - g_pin), &(pose.h - g_pin)).signum();
                    *inverse_side_k = cross(&(pose.h - origin), &(pose.k - origin)).signum();
                }
                kind
            }
        };
        map
    }

    fn relative_angle(&self, theta: f64) -> f64 {
        self.offset + self.sign * theta
    }

    /// The four-bar's moving pins at joint angle θ (parent frame).
    pub fn four_bar_pose(&self, theta: f64) -> FourBarPose {
        match &self.kind {
            MapKind::FourBar { j, k_child, r_jh, r_hk, side, .. } => {
                let k = self.origin + rotate(self.relative_angle(theta), k_child);
                let (h, closes) = circle_intersection(j, *r_jh, &k, *r_hk, *side);
                FourBarPose { h, k, closes }
            }
            MapKind::TwoPin { .. } => FourBarPose { h: Point::zeros(), k: Point::zeros(), closes: true },
        }
    }

    /// The pin-to-pin length, m.
    pub fn length(&self, theta: f64) -> f64 {
        match &self.kind {
            MapKind::TwoPin { u, v, .. } => (rotate(self.relative_angle(theta), v) - u).norm(),
            MapKind::FourBar { g, .. } => (self.four_bar_pose(theta).h - g).norm(),
        }
    }

    /// y = f(θ), m.
    pub fn position(&self, theta: f64) -> f64 {
        self.length(theta) - self.retracted_length
    }

    /// dy/dθ, m/rad.
    pub fn moment_arm(&self, theta: f64) -> f64 {
        match &self.kind {
            MapKind::TwoPin { u, v, .. } => {
                let rv = rotate(self.relative_angle(theta), v);
                let d = rv - u;
                // d/dθ (R(α)v) = sign·perp(R(α)v)
                d.dot(&perp(&rv)) * self.sign / d.norm()
            }
            MapKind::FourBar { g, j, .. } => {
                let p = self.four_bar_pose(theta);
                let dk = perp(&(p.k - self.origin)) * self.sign;
                let hk = p.h - p.k;
                let along = hk.dot(&perp(&(p.h - j)));
                // H turns about J at the rate that keeps |H − K| fixed.
                let omega_h = if along == 0.0 { 0.0 } else { hk.dot(&dk) / along };
                let dh = perp(&(p.h - j)) * omega_h;
                let gh = p.h - g;
                gh.dot(&dh) / gh.norm()
            }
        }
    }

    /// θ = f⁻¹(y), rad.
    pub fn angle_at(&self, y: f64) -> Result<f64, KinematicsError> {
        let cylinder = self.joint;
        if !y.is_finite() {
            return Err(KinematicsError::NotFinite);
        }
        if !(0.0..=self.stroke).contains(&y) {
            return Err(KinematicsError::OutsideStroke { cylinder, position: y, stroke: self.stroke });
        }
        let length = y + self.retracted_length;
        let alpha = match &self.kind {
            MapKind::TwoPin { u, v, branch } => {
                let (a, b) = (u.norm(), v.norm());
                let c = (a * a + b * b - length * length) / (2.0 * a * b);
                if !(-1.0..=1.0).contains(&c) {
                    return Err(KinematicsError::LinkageCannotClose { cylinder, position: y });
                }
                // ℓ² = |u|² + |v|² − 2|u||v|cos φ, φ = α + γ_v − γ_u.
                branch * c.acos() - angle(v) + angle(u)
            }
            MapKind::FourBar { g, j, k_child, r_jh, r_hk, inverse_side_h, inverse_side_k, .. } => {
                let (h, ok_h) = circle_intersection(g, length, j, *r_jh, *inverse_side_h);
                let r_lk = k_child.norm();
                let (k, ok_k) = circle_intersection(&h, *r_hk, &self.origin, r_lk, -*inverse_side_k);
                if !(ok_h && ok_k) {
                    return Err(KinematicsError::LinkageCannotClose { cylinder, position: y });
                }
                angle(&(k - self.origin)) - angle(k_child)
            }
        };
        Ok(wrap_into(self.sign * (alpha - self.offset), self.lower, self.upper))
    }
}
