//! The planar linkage written out in YAML: joints, mass properties, the bucket tip.

use serde_yaml::Value;

use super::context::{Context, join, written};
use super::matrix;
use crate::ir::{Bucket, Joint, JointGeometry, LinkInertia, Linkage, LinkageSource, Mat3};
use crate::raw::{RawBody, RawJoint, RawLinkage};
use crate::units::Dimension;

const TWO_PI: f64 = 2.0 * std::f64::consts::PI;

pub fn linkage(cx: &mut Context, raw: &RawLinkage, path: &str) -> Option<Linkage> {
    let bodies = [&raw.boom, &raw.arm, &raw.bucket];
    let mut joints = Vec::new();
    let mut links = Vec::new();
    for (joint, body) in Joint::ALL.into_iter().zip(bodies) {
        let p = join(path, joint.key());
        let Some(body) = cx.required(&p, body.as_ref(), "the body's joint and mass properties") else {
            continue;
        };
        let j = joint_geometry(cx, body.joint.as_ref(), &join(&p, "joint"), joint);
        let l = link_inertia(cx, body, &p);
        if let (Some(j), Some(l)) = (j, l) {
            joints.push(j);
            links.push(l);
        }
    }
    let tip_path = join(path, "tip");
    let tip = cx.point(&tip_path, raw.tip.as_ref());
    if let Some(t) = tip
        && t[0].hypot(t[1]) == 0.0
    {
        cx.error(&tip_path, "the bucket tip coincides with the bucket joint (expected a point away from it)");
    }
    let bucket = bucket(cx, raw, path);
    let joints: [JointGeometry; 3] = joints.try_into().ok()?;
    let links: [LinkInertia; 3] = links.try_into().ok()?;
    Some(Linkage {
        source: LinkageSource::Yaml,
        body_names: ["base", "boom", "arm", "bucket"].map(String::from),
        joint_names: Joint::ALL.map(|j| j.key().to_owned()),
        joints,
        links,
        tip: tip?,
        bucket: bucket?,
    })
}

/// The optional bucket width and capacity: both or neither. `None` when invalid
/// (reported), `Some(None)` when absent.
pub fn bucket(cx: &mut Context, raw: &RawLinkage, path: &str) -> Option<Option<Bucket>> {
    match (&raw.bucket_width, &raw.bucket_capacity) {
        (None, None) => Some(None),
        (w, c) if w.is_some() && c.is_some() => {
            let width = cx.positive(&join(path, "bucket_width"), w.as_ref(), Dimension::LENGTH);
            let capacity = cx.positive(&join(path, "bucket_capacity"), c.as_ref(), Dimension::VOLUME);
            Some(Some(Bucket { width: width?, capacity: capacity? }))
        }
        _ => {
            cx.error(path, "give both bucket_width and bucket_capacity, or neither");
            None
        }
    }
}

fn joint_geometry(cx: &mut Context, raw: Option<&RawJoint>, path: &str, joint: Joint) -> Option<JointGeometry> {
    let raw = cx.required(path, raw, "origin, axis, lower and upper")?;
    let origin_path = join(path, "origin");
    let origin = cx.point(&origin_path, raw.origin.as_ref());
    if let Some(o) = origin
        && joint != Joint::Boom
        && o[0].hypot(o[1]) == 0.0
    {
        cx.error(
            &origin_path,
            format!(
                "the {} joint coincides with the {} joint: the {} would have zero length",
                joint.key(),
                Joint::ALL[joint.index() - 1].key(),
                Joint::ALL[joint.index() - 1].key()
            ),
        );
    }
    let angle_offset = cx.optional_quantity(&join(path, "angle_offset"), raw.angle_offset.as_ref(), Dimension::ANGLE);
    let axis_sign = axis(cx, &join(path, "axis"), raw.axis.as_ref());
    let lower = cx.quantity(&join(path, "lower"), raw.lower.as_ref(), Dimension::ANGLE);
    let upper = cx.quantity(&join(path, "upper"), raw.upper.as_ref(), Dimension::ANGLE);
    let (lower, upper) = limits(cx, path, lower?, upper?)?;
    Some(JointGeometry {
        origin: origin?,
        angle_offset: angle_offset.unwrap_or(0.0),
        axis_sign: axis_sign?,
        lower,
        upper,
    })
}

/// +1 or −1.
fn axis(cx: &mut Context, path: &str, leaf: Option<&Value>) -> Option<f64> {
    let leaf = cx.required(path, leaf, "+1 or -1")?;
    match leaf.as_i64() {
        Some(1) => Some(1.0),
        Some(-1) => Some(-1.0),
        _ => {
            cx.error(
                path,
                format!("expected +1 (a positive angle turns the link counterclockwise) or -1 (got {})", written(leaf)),
            );
            None
        }
    }
}

/// Joint limits must bound a range shorter than a full turn.
pub fn limits(cx: &mut Context, path: &str, lower: f64, upper: f64) -> Option<(f64, f64)> {
    if lower >= upper {
        cx.error(
            &join(path, "lower"),
            format!(
                "the lower limit must be below the upper limit (got lower {}; upper {})",
                angle(lower),
                angle(upper)
            ),
        );
        return None;
    }
    if upper - lower > TWO_PI {
        cx.error(
            &join(path, "upper"),
            format!(
                "the joint range spans more than a full turn (got {}; expected at most 360 deg)",
                angle(upper - lower)
            ),
        );
        return None;
    }
    Some((lower, upper))
}

fn link_inertia(cx: &mut Context, raw: &RawBody, path: &str) -> Option<LinkInertia> {
    let mass = cx.positive(&join(path, "mass"), raw.mass.as_ref(), Dimension::MASS);
    let com = cx.point(&join(path, "centre_of_mass"), raw.centre_of_mass.as_ref());
    let pitch = match (&raw.pitch_inertia, &raw.inertia_tensor) {
        (Some(p), None) => cx.positive(&join(path, "pitch_inertia"), Some(p), Dimension::INERTIA),
        (None, Some(t)) => {
            let tp = join(path, "inertia_tensor");
            let m = tensor(cx, &tp, t)?;
            check_inertia_tensor(cx, &tp, &m).then_some(m[1][1])
        }
        (Some(_), Some(_)) => {
            cx.error(path, "give pitch_inertia or inertia_tensor, not both");
            None
        }
        (None, None) => {
            cx.error(path, "missing pitch_inertia (kg m^2 about the centre of mass) or inertia_tensor");
            None
        }
    };
    Some(LinkInertia { mass: mass?, centre_of_mass: com?, pitch_inertia: pitch? })
}

fn tensor(cx: &mut Context, path: &str, leaf: &Value) -> Option<Mat3> {
    let what = "a 3x3 inertia tensor [[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]] about the centre of mass";
    let Value::Sequence(rows) = leaf else {
        cx.error(path, format!("expected {what} (got {})", written(leaf)));
        return None;
    };
    if rows.len() != 3 {
        cx.error(path, format!("expected {what} (got {} rows)", rows.len()));
        return None;
    }
    let mut m = [[0.0; 3]; 3];
    let mut ok = true;
    for (i, row) in rows.iter().enumerate() {
        let rp = format!("{path}[{i}]");
        match cx.quantities(&rp, Some(row), [Dimension::INERTIA; 3], "a row of 3 moments of inertia") {
            Some(r) => m[i] = r,
            None => ok = false,
        }
    }
    ok.then_some(m)
}

/// Inertia tensors must be symmetric, positive definite and obey the triangle inequality.
pub fn check_inertia_tensor(cx: &mut Context, path: &str, m: &Mat3) -> bool {
    if let Some(problem) = inertia_tensor_problem(m) {
        cx.error(path, problem);
        return false;
    }
    true
}

/// What is physically wrong with an inertia tensor, if anything.
pub fn inertia_tensor_problem(m: &Mat3) -> Option<String> {
    if !matrix::is_symmetric(m) {
        return Some(format!("the inertia tensor is not symmetric (got {m:?})"));
    }
    if !matrix::is_positive_definite(m) {
        let e = matrix::symmetric_eigenvalues(m);
        return Some(format!(
            "the inertia tensor is not positive definite (principal moments {} kg m^2; expected all > 0)",
            fmt3(e)
        ));
    }
    if !matrix::satisfies_triangle_inequality(m) {
        let e = matrix::symmetric_eigenvalues(m);
        return Some(format!(
            "the principal moments {} kg m^2 violate the triangle inequality (expected I1 + I2 >= I3)",
            fmt3(e)
        ));
    }
    None
}

fn fmt3(e: [f64; 3]) -> String {
    format!("[{}, {}, {}]", crate::ir::round_sig(e[0]), crate::ir::round_sig(e[1]), crate::ir::round_sig(e[2]))
}

/// An angle for messages: degrees, as specs usually write them, and radians.
pub fn angle(rad: f64) -> String {
    format!("{} deg = {} rad", crate::ir::round_sig(rad.to_degrees()), crate::ir::round_sig(rad))
}
