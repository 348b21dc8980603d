//! The URDF `--urdf` names: read by the spec crate's one reader, its boom–arm–bucket chain
//! and tip found, its joints listed for the user.

use std::path::Path;

use excavator_spec::ir::MachineSpec;

use crate::Failure;
use crate::overrides::Overrides;

/// A URDF as `--urdf` gave it, and the joints `new` chose from it.
pub(crate) struct UrdfSource {
    pub(crate) display: String,
    pub(crate) text: String,
    /// The boom, arm and bucket joints.
    pub(crate) joints: [String; 3],
    /// The base, boom, arm and bucket links.
    pub(crate) links: [String; 4],
    pub(crate) tip: String,
    /// One line per joint of the URDF, the chosen ones marked.
    pub(crate) listing: Vec<String>,
    pub(crate) robot: urdf_rs::Robot,
}

impl UrdfSource {
    /// The sidecar entries that replace this URDF's placeholders, made from `proto`.
    pub(crate) fn overrides(&self, proto: &MachineSpec) -> Overrides {
        let chain: Vec<&urdf_rs::Joint> =
            self.joints.iter().filter_map(|n| self.robot.joints.iter().find(|j| &j.name == n)).collect();
        let Ok(chain) = <[&urdf_rs::Joint; 3]>::try_from(chain) else { return Overrides::default() };
        let tip = crate::overrides::tip_point(&self.robot, &self.links[3], &self.tip);
        crate::overrides::overrides(proto, &self.robot, chain, tip)
    }
}

pub(crate) fn is_planar_revolute(j: &urdf_rs::Joint) -> bool {
    let a = j.axis.xyz;
    let norm = (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
    matches!(j.joint_type, urdf_rs::JointType::Revolute)
        && norm > 0.0
        && (a[1].abs() / norm - 1.0).abs() < 1e-9
        && a[0].abs() / norm < 1e-6
        && a[2].abs() / norm < 1e-6
}

pub(crate) fn read_urdf(path: &Path) -> Result<UrdfSource, Failure> {
    let display = path.to_string_lossy().into_owned();
    match std::fs::metadata(path) {
        Err(e) => return Err(Failure::Usage(format!("{display}: cannot read the URDF: {e}"))),
        Ok(m) if m.is_dir() => return Err(Failure::Usage(format!("{display}: is a directory, not a URDF file"))),
        Ok(m) if !m.is_file() => {
            return Err(Failure::Usage(format!(
                "{display}: is not a regular file (a device, a pipe or a socket), so it has no end to read to: give a URDF file"
            )));
        }
        Ok(_) => {}
    }
    let source = excavator_spec::source::read_source(path, &display).map_err(|d| Failure::Usage(d.to_string()))?;
    let robot = excavator_spec::urdf::read(&source).map_err(|d| Failure::Usage(d.to_string()))?.1;
    let text = source.text;
    let describe = |j: &urdf_rs::Joint| {
        let a = j.axis.xyz;
        let kind = format!("{:?}", j.joint_type).to_lowercase();
        let motion = match j.joint_type {
            urdf_rs::JointType::Fixed => String::new(),
            urdf_rs::JointType::Revolute => {
                format!(", axis ({}, {}, {}), limits [{}, {}] rad", a[0], a[1], a[2], j.limit.lower, j.limit.upper)
            }
            urdf_rs::JointType::Prismatic => {
                format!(", axis ({}, {}, {}), limits [{}, {}] m", a[0], a[1], a[2], j.limit.lower, j.limit.upper)
            }
            _ => format!(", axis ({}, {}, {})", a[0], a[1], a[2]),
        };
        format!("{}: {kind}, {} -> {}{motion}", j.name, j.parent.link, j.child.link)
    };
    // The first chain of three revolute joints about ±y, in document order.
    let planar: Vec<&urdf_rs::Joint> = robot.joints.iter().filter(|j| is_planar_revolute(j)).collect();
    let after = |j: &urdf_rs::Joint| planar.iter().copied().find(|k| k.parent.link == j.child.link);
    let chain = planar.iter().copied().find_map(|boom| {
        let arm = after(boom)?;
        let bucket = after(arm)?;
        Some([boom, arm, bucket])
    });
    let all: Vec<String> = robot.joints.iter().map(describe).collect();
    let Some([boom, arm, bucket]) = chain else {
        return Err(Failure::Usage(format!(
            "{display}: no boom, arm and bucket: expected a chain of three revolute joints about the y axis (0 ±1 0), each mounted on the link the one before moves (docs/conventions.md); its joints are:\n  {}",
            if all.is_empty() { "(none)".to_owned() } else { all.join("\n  ") }
        )));
    };
    // The tip: a link hanging from the bucket link by fixed joints; one called *tip* first,
    // else the one farthest from the bucket link.
    let mut fixed: Vec<(&str, f64)> = Vec::new();
    let mut frontier = vec![(bucket.child.link.as_str(), [0.0f64; 3])];
    while let Some((link, at)) = frontier.pop() {
        for j in
            robot.joints.iter().filter(|j| j.parent.link == link && matches!(j.joint_type, urdf_rs::JointType::Fixed))
        {
            let o = j.origin.xyz;
            let here = [at[0] + o[0], at[1] + o[1], at[2] + o[2]];
            fixed.push((j.child.link.as_str(), (here[0] * here[0] + here[2] * here[2]).sqrt()));
            if fixed.len() < robot.joints.len() {
                frontier.push((j.child.link.as_str(), here));
            }
        }
    }
    let tip = fixed
        .iter()
        .find(|(l, _)| l.to_lowercase().contains("tip"))
        .or_else(|| fixed.iter().max_by(|a, b| a.1.total_cmp(&b.1)))
        .map(|(l, _)| (*l).to_owned())
        .ok_or_else(|| {
            Failure::Usage(format!(
                "{display}: the bucket link {} has no link fixed to it to be the bucket tip: add one at the cutting edge, e.g. <link name=\"bucket_tip\"/> and <joint name=\"tip_joint\" type=\"fixed\"> from {} with the tip as its origin",
                bucket.child.link, bucket.child.link
            ))
        })?;
    let roles = [(boom, "boom"), (arm, "arm"), (bucket, "bucket")];
    let listing = robot
        .joints
        .iter()
        .map(|j| {
            let role = roles.iter().find(|(r, _)| r.name == j.name).map(|(_, n)| format!("  <- the {n} joint"));
            let tip_role = (j.child.link == tip).then(|| format!("  <- {tip} is the bucket tip"));
            format!("{}{}", describe(j), role.or(tip_role).unwrap_or_default())
        })
        .collect();
    Ok(UrdfSource {
        display,
        joints: [boom.name.clone(), arm.name.clone(), bucket.name.clone()],
        links: [boom.parent.link.clone(), boom.child.link.clone(), arm.child.link.clone(), bucket.child.link.clone()],
        tip,
        listing,
        text,
        robot,
    })
}
