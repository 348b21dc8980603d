//! The linkage read from a URDF (urdf-rs), for machines whose geometry and mass properties
//! already live in one. The YAML names the file, its boom, arm and bucket joints and its
//! tip frame; cylinders, hydraulics, gains and CAN stay in the YAML and name URDF links.
//!
//! urdf-rs reports no positions and checks no physics (it takes a negative mass), so the
//! file is also parsed with roxmltree: for XML errors with a line and column, and to place
//! every diagnostic on the URDF element it concerns.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use serde_yaml::Value;

use crate::diagnostics::{Diagnostic, Location};
use crate::ir::{Joint, JointGeometry, LinkInertia, Linkage, LinkageSource, Mat3, Vec2};
use crate::raw::RawLinkage;
use crate::source::{SourceFile, read_source};
use crate::validate::context::{Context, join, num};
use crate::validate::linkage::inertia_tensor_problem;

/// Angles below this count as zero when checking that a URDF is planar (exporters write
/// round-off such as 1e-17).
const PLANAR_TOLERANCE: f64 = 1e-9;

/// Reads the URDF the YAML names and builds the planar linkage from it.
pub fn linkage(cx: &mut Context, raw: &RawLinkage, path: &str, files: &mut Vec<PathBuf>) -> Option<Linkage> {
    for (field, present) in [
        ("boom", raw.boom.is_some()),
        ("arm", raw.arm.is_some()),
        ("bucket", raw.bucket.is_some()),
        ("tip", raw.tip.is_some()),
    ] {
        if present {
            cx.error_at_key(
                &join(path, field),
                "not allowed with urdf: the URDF gives the linkage (name its tip link in tip_frame instead)",
            );
        }
    }
    let urdf_path = join(path, "urdf");
    let written = cx.string(&urdf_path, raw.urdf.as_ref(), "the URDF file, relative to this YAML file")?;
    let joints_path = join(path, "joints");
    let names = cx.required(&joints_path, raw.joints.as_ref(), "the URDF's boom, arm and bucket joint names");
    let names = names.map(|n| [n.boom.clone(), n.arm.clone(), n.bucket.clone()]);
    let tip_path = join(path, "tip_frame");
    let tip_name = cx.string(&tip_path, raw.tip_frame.as_ref(), "the URDF link of the bucket tip");

    let yaml_dir = cx.source.path.parent().map(Path::to_path_buf).unwrap_or_default();
    let display_dir = Path::new(&cx.source.display).parent().map(Path::to_path_buf).unwrap_or_default();
    let file_path = yaml_dir.join(&written);
    let display = normalize(&display_dir.join(&written));
    let in_memory = cx.companions.iter().find(|c| normalize(&c.path) == normalize(&file_path));
    let read = match in_memory {
        Some(c) => Ok(SourceFile { display: display.clone(), ..c.clone() }),
        None => read_source(&file_path, &display),
    };
    let source = match read {
        Ok(s) => s,
        Err(e) => {
            cx.error(&urdf_path, format!("cannot use the URDF {display}: {}", e.message));
            return None;
        }
    };
    files.push(file_path.clone());
    let doc = match roxmltree::Document::parse(&source.text) {
        Ok(d) => d,
        Err(e) => {
            let p = e.pos();
            cx.push(source.error(
                Location { line: p.row as usize, column: p.col as usize },
                "",
                format!("not well-formed XML: {}", strip_xml_position(&e.to_string())),
            ));
            return None;
        }
    };
    let elements = Elements::index(&doc);
    let robot = match urdf_rs::read_from_string(&source.text) {
        Ok(r) => r,
        Err(e) => {
            cx.push(source.error(elements.robot, "robot", format!("not a valid URDF: {e}")));
            return None;
        }
    };
    let u = Urdf { source: &source, robot: &robot, elements: &elements };

    // The three joints, by name.
    let mut chosen = Vec::new();
    for (joint, name) in Joint::ALL.into_iter().zip(names.iter().flatten()) {
        let np = join(&joints_path, joint.key());
        let Some(name) = leaf_name(cx, &np, name.as_ref(), "a URDF joint name") else {
            continue;
        };
        match robot.joints.iter().find(|j| j.name == name) {
            Some(j) => chosen.push(j),
            None => {
                let all: Vec<&str> = robot.joints.iter().map(|j| j.name.as_str()).collect();
                cx.error(&np, format!("{display} has no joint called {name:?} (its joints are {})", list(&all)));
            }
        }
    }
    let [boom, arm, bucket]: [&urdf_rs::Joint; 3] = chosen.try_into().ok()?;

    // They must form the chain base → boom → arm → bucket.
    let mut chain_ok = true;
    for (a, b) in [(boom, arm), (arm, bucket)] {
        if a.child.link != b.parent.link {
            chain_ok = false;
            cx.push(u.at_joint(
                b,
                format!(
                    "must be mounted on {}, the link that {} moves (got parent {})",
                    a.child.link, a.name, b.parent.link
                ),
            ));
        }
    }
    let geometries: Vec<Option<JointGeometry>> = [boom, arm, bucket].iter().map(|j| u.joint_geometry(cx, j)).collect();
    let links: Vec<Option<LinkInertia>> =
        [boom, arm, bucket].iter().map(|j| u.link_inertia(cx, &j.child.link)).collect();
    let tip = tip_name.and_then(|t| u.tip(cx, &tip_path, &bucket.child.link, &t));
    let bucket_size = crate::validate::linkage::bucket(cx, raw, path);
    if !chain_ok {
        return None;
    }
    let joints: [JointGeometry; 3] = geometries.into_iter().collect::<Option<Vec<_>>>()?.try_into().ok()?;
    let links: [LinkInertia; 3] = links.into_iter().collect::<Option<Vec<_>>>()?.try_into().ok()?;
    Some(Linkage {
        source: LinkageSource::Urdf { written, path: file_path },
        body_names: [
            boom.parent.link.clone(),
            boom.child.link.clone(),
            arm.child.link.clone(),
            bucket.child.link.clone(),
        ],
        joint_names: [boom.name.clone(), arm.name.clone(), bucket.name.clone()],
        joints,
        links,
        tip: tip?,
        bucket: bucket_size?,
    })
}

/// `a/b/../c` → `a/c`, lexically, with forward slashes: for the file names in messages.
fn normalize(p: &Path) -> String {
    let mut parts: Vec<String> = Vec::new();
    for c in p.components() {
        match c {
            std::path::Component::CurDir => {}
            std::path::Component::ParentDir if parts.last().is_some_and(|l| l != "..") => {
                parts.pop();
            }
            other => parts.push(other.as_os_str().to_string_lossy().into_owned()),
        }
    }
    parts.join("/").replacen("//", "/", 1)
}

/// roxmltree ends its messages with " at ROW:COL"; the diagnostic already starts with it.
fn strip_xml_position(message: &str) -> String {
    match message.rsplit_once(" at ") {
        Some((head, tail)) if tail.split(':').all(|n| !n.is_empty() && n.bytes().all(|b| b.is_ascii_digit())) => {
            head.to_owned()
        }
        _ => message.to_owned(),
    }
}

fn leaf_name(cx: &mut Context, path: &str, leaf: Option<&Value>, what: &str) -> Option<String> {
    cx.string(path, leaf, what)
}

fn list(names: &[&str]) -> String {
    if names.is_empty() { "none".into() } else { names.join(", ") }
}

/// Where each link and joint element starts, and whether a link has an `<inertial>`.
struct Elements {
    robot: Location,
    links: HashMap<String, (Location, bool)>,
    joints: HashMap<String, Location>,
}

impl Elements {
    fn index(doc: &roxmltree::Document) -> Elements {
        let pos = |n: roxmltree::Node| {
            let p = doc.text_pos_at(n.range().start);
            Location { line: p.row as usize, column: p.col as usize }
        };
        let root = doc.root_element();
        let mut e = Elements { robot: pos(root), links: HashMap::new(), joints: HashMap::new() };
        for n in root.children().filter(roxmltree::Node::is_element) {
            let Some(name) = n.attribute("name") else {
                continue;
            };
            match n.tag_name().name() {
                "link" => {
                    let has_inertial = n.children().any(|c| c.has_tag_name("inertial"));
                    e.links.insert(name.to_owned(), (pos(n), has_inertial));
                }
                "joint" => {
                    e.joints.insert(name.to_owned(), pos(n));
                }
                _ => {}
            }
        }
        e
    }
}

struct Urdf<'a> {
    source: &'a SourceFile,
    robot: &'a urdf_rs::Robot,
    elements: &'a Elements,
}

/// R = Rz(yaw) Ry(pitch) Rx(roll), the URDF convention.
fn rotation(rpy: &[f64; 3]) -> Mat3 {
    let (sr, cr) = rpy[0].sin_cos();
    let (sp, cp) = rpy[1].sin_cos();
    let (sy, cy) = rpy[2].sin_cos();
    [
        [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
        [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
        [-sp, cp * sr, cp * cr],
    ]
}

fn rotate_tensor(r: &Mat3, i: &Mat3) -> Mat3 {
    let mut ri = [[0.0; 3]; 3];
    let mut out = [[0.0; 3]; 3];
    for a in 0..3 {
        for b in 0..3 {
            ri[a][b] = (0..3).map(|k| r[a][k] * i[k][b]).sum();
        }
    }
    for a in 0..3 {
        for b in 0..3 {
            out[a][b] = (0..3).map(|k| ri[a][k] * r[b][k]).sum();
        }
    }
    out
}

impl Urdf<'_> {
    fn at_joint(&self, j: &urdf_rs::Joint, message: String) -> Diagnostic {
        let at = self.elements.joints.get(&j.name).copied().unwrap_or(self.elements.robot);
        self.source.error(at, format!("joint {}", j.name), message)
    }

    fn at_link(&self, name: &str, message: String) -> Diagnostic {
        let at = self.elements.links.get(name).map_or(self.elements.robot, |(l, _)| *l);
        self.source.error(at, format!("link {name}"), message)
    }

    /// A pitch-only pose: (x, z) and the counterclockwise angle, or what is not planar.
    fn planar_pose(pose: &urdf_rs::Pose) -> Result<(Vec2, f64), String> {
        let [roll, pitch, yaw] = *pose.rpy;
        if roll.abs() > PLANAR_TOLERANCE || yaw.abs() > PLANAR_TOLERANCE {
            return Err(format!(
                "the origin rotates out of the x-z plane (rpy = {} {} {}; expected roll = yaw = 0)",
                num(roll),
                num(pitch),
                num(yaw)
            ));
        }
        // Ry(p) turns x towards −z: clockwise seen from the machine's left side.
        Ok(([pose.xyz[0], pose.xyz[2]], -pitch))
    }

    fn joint_geometry(&self, cx: &mut Context, j: &urdf_rs::Joint) -> Option<JointGeometry> {
        let mut ok = true;
        if j.joint_type != urdf_rs::JointType::Revolute {
            cx.push(
                self.at_joint(
                    j,
                    format!("must be a revolute joint with limits (got {:?})", j.joint_type).to_lowercase(),
                ),
            );
            ok = false;
        }
        let pose = match Self::planar_pose(&j.origin) {
            Ok(p) => Some(p),
            Err(why) => {
                cx.push(self.at_joint(j, why));
                None
            }
        };
        let [ax, ay, az] = *j.axis.xyz;
        let norm = (ax * ax + ay * ay + az * az).sqrt();
        let sign = if norm > 0.0 && (ax / norm).abs() < PLANAR_TOLERANCE && (az / norm).abs() < PLANAR_TOLERANCE {
            // A rotation about +y turns the child clockwise seen from the left side.
            Some(-ay.signum())
        } else {
            cx.push(self.at_joint(
                j,
                format!(
                    "the axis must be along ±y, normal to the digging plane (got {} {} {})",
                    num(ax),
                    num(ay),
                    num(az)
                ),
            ));
            None
        };
        let (lo, hi) = (j.limit.lower, j.limit.upper);
        let lim = if !(lo.is_finite() && hi.is_finite()) {
            cx.push(self.at_joint(j, format!("needs finite limits (got lower {} upper {})", num(lo), num(hi))));
            None
        } else if lo >= hi {
            cx.push(self.at_joint(
                j,
                format!(
                    "the lower limit must be below the upper limit (got lower {} rad; upper {} rad)",
                    num(lo),
                    num(hi)
                ),
            ));
            None
        } else {
            Some((lo, hi))
        };
        let ((origin, angle_offset), axis_sign, (lower, upper)) = (pose?, sign?, lim?);
        if upper - lower > 2.0 * std::f64::consts::PI {
            cx.push(
                self.at_joint(
                    j,
                    format!("the joint range spans more than a full turn (got {} rad)", num(upper - lower)),
                ),
            );
            return None;
        }
        ok.then_some(JointGeometry { origin, angle_offset, axis_sign, lower, upper })
    }

    fn link_inertia(&self, cx: &mut Context, name: &str) -> Option<LinkInertia> {
        let link = self.robot.links.iter().find(|l| l.name == name)?;
        if !self.elements.links.get(name).is_some_and(|(_, has)| *has) {
            cx.push(
                self.at_link(name, "has no <inertial> element (expected its mass, centre of mass and inertia)".into()),
            );
            return None;
        }
        let inertial = &link.inertial;
        let mass = inertial.mass.value;
        let mut ok = true;
        if !(mass > 0.0 && mass.is_finite()) {
            cx.push(self.at_link(name, format!("the mass must be positive (got {} kg)", num(mass))));
            ok = false;
        }
        let i = &inertial.inertia;
        let tensor = [[i.ixx, i.ixy, i.ixz], [i.ixy, i.iyy, i.iyz], [i.ixz, i.iyz, i.izz]];
        let in_link = rotate_tensor(&rotation(&inertial.origin.rpy), &tensor);
        if let Some(problem) = inertia_tensor_problem(&in_link) {
            cx.push(self.at_link(name, problem));
            ok = false;
        }
        let xyz = &inertial.origin.xyz;
        ok.then_some(LinkInertia { mass, centre_of_mass: [xyz[0], xyz[2]], pitch_inertia: in_link[1][1] })
    }

    /// The tip point in the bucket frame, following fixed joints from the bucket link.
    fn tip(&self, cx: &mut Context, yaml_path: &str, bucket_link: &str, tip: &str) -> Option<Vec2> {
        if !self.robot.links.iter().any(|l| l.name == tip) {
            let all: Vec<&str> = self.robot.links.iter().map(|l| l.name.as_str()).collect();
            cx.error(
                yaml_path,
                format!("{} has no link called {tip:?} (its links are {})", self.source.display, list(&all)),
            );
            return None;
        }
        // Walk up from the tip to the bucket link through fixed joints.
        let mut at = tip.to_owned();
        let mut point: Vec2 = [0.0, 0.0];
        for _ in 0..self.robot.joints.len() + 1 {
            if at == bucket_link {
                return Some(point);
            }
            let Some(j) = self.robot.joints.iter().find(|j| j.child.link == at) else {
                break;
            };
            if j.joint_type != urdf_rs::JointType::Fixed {
                break;
            }
            match Self::planar_pose(&j.origin) {
                Ok(([x, z], angle)) => {
                    let (s, c) = angle.sin_cos();
                    point = [x + c * point[0] - s * point[1], z + s * point[0] + c * point[1]];
                }
                Err(why) => {
                    cx.push(self.at_joint(j, why));
                    return None;
                }
            }
            at = j.parent.link.clone();
        }
        cx.error(
            yaml_path,
            format!(
                "the tip link {tip:?} must hang from the bucket link {bucket_link:?} by fixed joints in {}",
                self.source.display
            ),
        );
        None
    }
}
