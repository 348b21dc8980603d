//! The planar linkage written out in YAML: joints, mass properties, the bucket tip.

use serde_yaml::Value;

use super::context::{Context, join, written};
use super::matrix;
use crate::ir::{Bucket, Joint, JointGeometry, LinkInertia, Linkage, LinkageSource, Mat3};
use crate::plausible;
use crate::raw::{RawBody, RawJoint, RawLinkage};
use crate::units::Dimension;

const TWO_PI: f64 = 2.0 * std::f64::consts::PI;

pub fn linkage(cx: &mut Context, raw: &RawLinkage, path: &str) -> Option<Linkage> {
    for (field, present) in [
        ("limits", raw.limits.is_some()),
        ("limit_margin", raw.limit_margin.is_some()),
        ("inertias", raw.inertias.is_some()),
    ] {
        if present {
            cx.error_at_key(
                &join(path, field),
                "only with urdf, to replace what the URDF says (a YAML linkage gives each body's range and mass properties itself)",
            );
        }
    }
    let base_height = base_height(cx, raw, path);
    let bodies = [&raw.boom, &raw.arm, &raw.bucket];
    let mut joints = Vec::new();
    let mut links = Vec::new();
    for (joint, body) in Joint::ALL.into_iter().zip(bodies) {
        let p = join(path, joint.key());
        let Some(body) = cx.required(&p, body.as_ref(), "the body's joint and mass properties") else {
            continue;
        };
        let j = joint_geometry(cx, body.joint.as_ref(), &join(&p, "joint"), joint);
        let l = link_inertia(cx, &inertia_leaves(body), &p);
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
    let mut joints: [JointGeometry; 3] = joints.try_into().ok()?;
    let links: [LinkInertia; 3] = links.try_into().ok()?;
    let (tip, base_height) = (tip?, base_height?);
    let mut ok = true;
    for joint in Joint::ALL {
        let body = &bodies[joint.index()];
        let key =
            if body.as_ref().is_some_and(|b| b.inertia_tensor.is_some()) { "inertia_tensor" } else { "pitch_inertia" };
        if let Some(problem) = placeholder_inertia(&links[joint.index()], link_length(&joints, tip, joint)) {
            cx.error(
                &join(&join(path, joint.key()), key),
                format!("{problem}: a placeholder? give the {}'s own", joint.key()),
            );
            ok = false;
        }
    }
    joints[0].origin[1] += base_height;
    if let Some(problem) = boom_foot_problem(joints[0].origin[1], base_height) {
        let at = if raw.base_height.is_some() { join(path, "base_height") } else { join(path, "boom.joint.origin") };
        cx.error(&at, problem);
        ok = false;
    }
    ok.then_some(Linkage {
        source: LinkageSource::Yaml,
        body_names: ["base", "boom", "arm", "bucket"].map(String::from),
        joint_names: Joint::ALL.map(|j| j.key().to_owned()),
        joints,
        links,
        tip,
        bucket: bucket?,
        base_height,
    })
}

/// `linkage.base_height`, the height above the ground of the frame the linkage is given
/// in (0 when absent); `None` when invalid (reported).
pub fn base_height(cx: &mut Context, raw: &RawLinkage, path: &str) -> Option<f64> {
    let p = join(path, "base_height");
    match &raw.base_height {
        None => Some(0.0),
        Some(leaf) => {
            let h = cx.quantity_value(&p, leaf, Dimension::LENGTH)?;
            cx.plausible(&p, Some(leaf), h, &plausible::BASE_HEIGHT)
        }
    }
}

/// Why a boom foot at height `z` above the ground (the base frame raised by `base_height`)
/// is not an excavator's, naming the key that fixes it.
pub fn boom_foot_problem(z: f64, base_height: f64) -> Option<String> {
    (z <= 0.0).then(|| {
        let (placed, by) = if z == 0.0 { ("on", String::new()) } else { ("below", format!(" by {} m", crate::fmt::number(-z))) };
        let base = match base_height {
            h if h > 0.0 => format!("{} m above it", crate::fmt::number(h)),
            h if h < 0.0 => format!("{} m below it", crate::fmt::number(-h)),
            _ => "on it".to_owned(),
        };
        format!(
            "the boom foot pin lies {placed} the ground{by} (with the base frame {base}): the soil and the tasks take z = 0 for the ground, so if the base frame is at the boom foot or elsewhere above the ground, give its height as linkage.base_height"
        )
    })
}

/// The body's length for the plausibility of its inertia: from its joint to the next joint
/// (the tip for the bucket), m.
pub fn link_length(joints: &[JointGeometry; 3], tip: [f64; 2], joint: Joint) -> f64 {
    let to = match joint {
        Joint::Boom => joints[1].origin,
        Joint::Arm => joints[2].origin,
        Joint::Bucket => tip,
    };
    to[0].hypot(to[1])
}

/// A pitch inertia below this fraction of m·ℓ² is a placeholder: a slender rod has 1/12,
/// the most compact body a link could be (a solid disc of the link's length across) 1/16.
pub const PLACEHOLDER_INERTIA_FRACTION: f64 = 1e-4;

/// What makes a body's pitch inertia a placeholder (1e-6 kg m^2 for a link of tens of kg),
/// if anything.
pub fn placeholder_inertia(link: &LinkInertia, length: f64) -> Option<String> {
    let floor = PLACEHOLDER_INERTIA_FRACTION * link.mass * length * length;
    (link.pitch_inertia < floor).then(|| {
        format!(
            "the pitch inertia {} kg m^2 is implausibly small for a body of {} kg and {} m (a slender rod has {} kg m^2; expected at least {} kg m^2)",
            crate::fmt::number(link.pitch_inertia),
            crate::fmt::number(link.mass),
            crate::fmt::number(length),
            crate::fmt::number(link.mass * length * length / 12.0),
            crate::fmt::number(floor)
        )
    })
}

/// The optional bucket width and capacity: both or neither. `None` when invalid
/// (reported), `Some(None)` when absent.
pub fn bucket(cx: &mut Context, raw: &RawLinkage, path: &str) -> Option<Option<Bucket>> {
    match (&raw.bucket_width, &raw.bucket_capacity) {
        (None, None) => Some(None),
        (w, c) if w.is_some() && c.is_some() => {
            let width = cx.positive_in(&join(path, "bucket_width"), w.as_ref(), &plausible::BUCKET_WIDTH);
            let capacity = cx.positive_in(&join(path, "bucket_capacity"), c.as_ref(), &plausible::BUCKET_CAPACITY);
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
    let angle_offset = cx.optional_in(&join(path, "angle_offset"), raw.angle_offset.as_ref(), &plausible::JOINT_ANGLE);
    let axis_sign = axis(cx, &join(path, "axis"), raw.axis.as_ref());
    let lower = cx.quantity_in(&join(path, "lower"), raw.lower.as_ref(), &plausible::JOINT_ANGLE);
    let upper = cx.quantity_in(&join(path, "upper"), raw.upper.as_ref(), &plausible::JOINT_ANGLE);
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
    checked_range(cx, &join(path, "lower"), &join(path, "upper"), lower, upper)
}

/// A `[lower, upper]` range at `path`, checked as [`limits`] checks a joint's.
pub fn range(cx: &mut Context, path: &str, lower: f64, upper: f64) -> Option<(f64, f64)> {
    checked_range(cx, &super::context::item(path, 0), &super::context::item(path, 1), lower, upper)
}

fn checked_range(cx: &mut Context, lower_path: &str, upper_path: &str, lower: f64, upper: f64) -> Option<(f64, f64)> {
    if lower >= upper {
        let (lower, upper) = angle_pair(lower, upper);
        cx.error(
            lower_path,
            format!("the lower limit must be below the upper limit (got lower {lower}; upper {upper})"),
        );
        return None;
    }
    if upper - lower > TWO_PI {
        cx.error(
            upper_path,
            format!(
                "the joint range spans more than a full turn (got {}; expected at most 360 deg)",
                angle_pair(upper - lower, TWO_PI).0
            ),
        );
        return None;
    }
    Some((lower, upper))
}

/// The mass-property leaves of a body, or of a sidecar's `inertias` entry.
pub struct InertiaLeaves<'a> {
    pub mass: Option<&'a Value>,
    pub centre_of_mass: Option<&'a Value>,
    pub pitch_inertia: Option<&'a Value>,
    pub inertia_tensor: Option<&'a Value>,
}

fn inertia_leaves(b: &RawBody) -> InertiaLeaves<'_> {
    InertiaLeaves {
        mass: b.mass.as_ref(),
        centre_of_mass: b.centre_of_mass.as_ref(),
        pitch_inertia: b.pitch_inertia.as_ref(),
        inertia_tensor: b.inertia_tensor.as_ref(),
    }
}

pub fn link_inertia(cx: &mut Context, raw: &InertiaLeaves, path: &str) -> Option<LinkInertia> {
    let mass = cx.positive_in(&join(path, "mass"), raw.mass, &plausible::LINK_MASS);
    let com = cx.point(&join(path, "centre_of_mass"), raw.centre_of_mass);
    let pitch = match (raw.pitch_inertia, raw.inertia_tensor) {
        (Some(p), None) => cx.positive_in(&join(path, "pitch_inertia"), Some(p), &plausible::PITCH_INERTIA),
        (None, Some(t)) => {
            let tp = join(path, "inertia_tensor");
            let m = tensor(cx, &tp, t)?;
            if !check_inertia_tensor(cx, &tp, &m) {
                return None;
            }
            // I_yy is the one the model uses; the others are bounded by the triangle
            // inequality and positive definiteness once it is.
            cx.plausible(&tp, None, m[1][1], &plausible::PITCH_INERTIA)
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
        return Some(format!("the inertia tensor is not symmetric (got {})", crate::fmt::matrix(m)));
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
        // Printed with the digits that keep I1 + I2 short of I3.
        let [i1, i2, i3] = crate::fmt::faithful(e, |e| !matrix::triangle_holds(e));
        return Some(format!(
            "the principal moments [{i1}, {i2}, {i3}] kg m^2 violate the triangle inequality (expected I1 + I2 >= I3)"
        ));
    }
    None
}

fn fmt3(e: [f64; 3]) -> String {
    let n = crate::fmt::number;
    format!("[{}, {}, {}]", n(e[0]), n(e[1]), n(e[2]))
}

/// Two angles a message compares, each in degrees, as specs usually write them, and in
/// radians, with the digits to tell them apart in both units.
pub fn angle_pair(a: f64, b: f64) -> (String, String) {
    let (a_deg, b_deg) = crate::fmt::pair(a.to_degrees(), b.to_degrees());
    let (a_rad, b_rad) = crate::fmt::pair(a, b);
    (format!("{a_deg} deg = {a_rad} rad"), format!("{b_deg} deg = {b_rad} rad"))
}
