//! What `excavator new --urdf` puts in the sidecar for a URDF written by others: where the
//! URDF's joint limits, link inertials or base frame are placeholders (±1e6 rad, 1e-6
//! kg·m², a base frame at the boom foot), the sidecar replaces them with the PC05's fitted to
//! this linkage, each marked PLACEHOLDER, so that the scaffold passes `excavator check` and
//! the URDF is never edited. The rules for "placeholder" are the validator's own.

use excavator_spec::ir::{LinkInertia, MachineSpec, Vec2};
use excavator_spec::validate::linkage::placeholder_inertia;

/// The sidecar entries a URDF needs; `None` where the URDF's own value is usable.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Overrides {
    /// m: the URDF's base frame is on or below the boom foot.
    pub base_height: Option<f64>,
    /// rad, per joint (boom, arm, bucket).
    pub limits: [Option<(f64, f64)>; 3],
    pub inertias: [Option<LinkInertia>; 3],
}

/// A joint of the chain as the planar model reads it.
struct PlanarJoint {
    origin: Vec2,
    offset: f64,
    sign: f64,
}

fn planar(j: &urdf_rs::Joint) -> PlanarJoint {
    // A URDF pitch turns x towards −z; a rotation about +y is clockwise seen from the left.
    PlanarJoint { origin: [j.origin.xyz[0], j.origin.xyz[2]], offset: -j.origin.rpy[1], sign: -j.axis.xyz[1].signum() }
}

fn angle(v: Vec2) -> f64 {
    v[1].atan2(v[0])
}

fn length(v: Vec2) -> f64 {
    v[0].hypot(v[1])
}

/// The tip in the bucket frame, through the fixed joints from the bucket link (the
/// validator's walk; a tip it cannot reach gives the origin and the validator's error).
pub fn tip_point(robot: &urdf_rs::Robot, bucket_link: &str, tip: &str) -> Vec2 {
    let mut at = tip.to_owned();
    let mut point: Vec2 = [0.0, 0.0];
    for _ in 0..=robot.joints.len() {
        if at == bucket_link {
            return point;
        }
        let Some(j) = robot.joints.iter().find(|j| j.child.link == at) else { break };
        let (s, c) = (-j.origin.rpy[1]).sin_cos();
        point = [j.origin.xyz[0] + c * point[0] - s * point[1], j.origin.xyz[2] + s * point[0] + c * point[1]];
        at = j.parent.link.clone();
    }
    [0.0, 0.0]
}

/// The overrides the chain `joints` (boom, arm, bucket) with the tip at `tip` (bucket frame)
/// needs, made from the prototype `proto` (the PC05).
///
/// Ranges are the prototype's measured between pin lines (each body's line from its joint to
/// the next joint, or to the tip for the bucket), so that they mean the same pose whatever
/// the URDF's link frames and axis signs; inertias are the prototype body's, scaled by the
/// ratio of the bodies' lengths (mass ×λ³, inertia ×λ⁵, the centre of mass turned with the
/// pin line); the base height puts the boom foot as high as the PC05's, scaled by the reach.
pub fn overrides(proto: &MachineSpec, robot: &urdf_rs::Robot, joints: [&urdf_rs::Joint; 3], tip: Vec2) -> Overrides {
    let target = joints.map(planar);
    let p = &proto.linkage;
    // Pin lines in each body's frame, and the body lengths.
    let target_line = [target[1].origin, target[2].origin, tip];
    let proto_line = [p.joints[1].origin, p.joints[2].origin, p.tip];
    let ratio: [f64; 3] = std::array::from_fn(|k| length(target_line[k]) / length(proto_line[k]));
    let reach = |lines: &[Vec2; 3]| lines.iter().map(|l| length(*l)).sum::<f64>();
    let lambda = reach(&target_line) / reach(&proto_line);
    let gamma = |lines: &[Vec2; 3], k: usize| if k == 0 { 0.0 } else { angle(lines[k - 1]) };
    let mut out = Overrides::default();
    for k in 0..3 {
        let limit = &joints[k].limit;
        let usable = limit.lower.is_finite()
            && limit.upper.is_finite()
            && limit.lower < limit.upper
            && limit.upper - limit.lower <= std::f64::consts::TAU;
        if !usable {
            let g = &p.joints[k];
            // ρ, the angle of this body's pin line to its parent's.
            let rho = [g.lower, g.upper]
                .map(|q| g.angle_offset + g.axis_sign * q + angle(proto_line[k]) - gamma(&proto_line, k));
            let theta =
                rho.map(|r| (r - angle(target_line[k]) + gamma(&target_line, k) - target[k].offset) / target[k].sign);
            let (lo, hi) = (theta[0].min(theta[1]), theta[0].max(theta[1]));
            out.limits[k] = Some(((lo * 1e4).ceil() / 1e4, (hi * 1e4).floor() / 1e4));
        }
        let link = robot.links.iter().find(|l| l.name == joints[k].child.link);
        let (inertia, problems) = match link {
            Some(l) => excavator_spec::urdf::planar_inertia(&l.inertial),
            None => continue,
        };
        if !problems.is_empty() || placeholder_inertia(&inertia, length(target_line[k])).is_some() {
            let b = &p.links[k];
            let turn = angle(target_line[k]) - angle(proto_line[k]);
            let (s, c) = turn.sin_cos();
            let com = b.centre_of_mass;
            let l = ratio[k];
            out.inertias[k] = Some(LinkInertia {
                mass: round4(b.mass * l.powi(3)),
                centre_of_mass: [round4(l * (c * com[0] - s * com[1])), round4(l * (s * com[0] + c * com[1]))],
                pitch_inertia: round4(b.pitch_inertia * l.powi(5)),
            });
        }
    }
    let boom_foot = target[0].origin[1];
    if boom_foot <= 0.0 {
        out.base_height = Some(round4(p.joints[0].origin[1] * lambda - boom_foot));
    }
    out
}

/// To four significant digits, as placeholders are written.
fn round4(x: f64) -> f64 {
    excavator_spec::fmt::number(x).parse().unwrap_or(x)
}
