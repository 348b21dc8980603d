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
use crate::geometry::RangeHint;
use crate::ir::{Joint, JointGeometry, LinkInertia, Linkage, LinkageSource, Mat3, Vec2};
use crate::raw::RawLinkage;
use crate::source::{SourceFile, read_source};
use crate::units::Dimension;
use crate::validate::context::{Context, join, num};
use crate::validate::linkage::inertia_tensor_problem;

/// Angles below this count as zero when checking that a URDF is planar (exporters write
/// round-off such as 1e-17).
const PLANAR_TOLERANCE: f64 = 1e-9;

/// A joint range to be derived from the joint's cylinder once the cylinders are read
/// (`linkage.limits.<joint>: from_cylinder`).
#[derive(Clone, Debug)]
pub struct DerivedRange {
    pub joint: Joint,
    /// The stroke kept free at each end, m.
    pub margin: f64,
    /// Which of the intervals inside the stroke.
    pub hint: crate::geometry::RangeHint,
    /// The YAML path of the `from_cylinder` entry.
    pub path: String,
}

/// What the sidecar says of one joint's range.
enum RangeChoice {
    /// The URDF's `<limit>`.
    Urdf,
    Given(f64, f64),
    /// With the angle the range should contain, if the sidecar gives one.
    FromCylinder(Option<f64>),
    /// The sidecar's entry is invalid (reported).
    Invalid,
}

/// The stroke kept free at each end of a range `from_cylinder` when the sidecar gives no
/// `limit_margin`, m: the 5 mm the built-in machines' limits keep.
pub const DEFAULT_LIMIT_MARGIN: f64 = 0.005;

/// Reads the URDF the YAML names and builds the planar linkage from it, with the ranges
/// still to be derived from the cylinders.
pub fn linkage(
    cx: &mut Context,
    raw: &RawLinkage,
    path: &str,
    files: &mut Vec<PathBuf>,
) -> Option<(Linkage, Vec<DerivedRange>)> {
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
    let base_height = crate::validate::linkage::base_height(cx, raw, path);
    let (ranges, margin) = range_choices(cx, raw, path);
    let inertias = sidecar_inertias(cx, raw, path);

    let yaml_dir = cx.source.path.parent().map(Path::to_path_buf).unwrap_or_default();
    let display_dir = Path::new(&cx.source.display).parent().map(Path::to_path_buf).unwrap_or_default();
    let file_path = yaml_dir.join(&written);
    let display = normalize(&display_dir.join(&written));
    let in_memory = cx.companions.iter().find(|c| normalize(&c.path) == normalize(&file_path));
    let file = match in_memory {
        Some(c) => Ok(SourceFile { display: display.clone(), ..c.clone() }),
        None => read_source(&file_path, &display),
    };
    let source = match file {
        Ok(s) => s,
        Err(e) => {
            cx.error(&urdf_path, format!("cannot use the URDF {display}: {}", e.message));
            return None;
        }
    };
    files.push(file_path.clone());
    let (doc, robot) = match read(&source) {
        Ok(read) => read,
        Err(d) => {
            cx.push(d);
            return None;
        }
    };
    let elements = Elements::index(&doc);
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

    // A non-finite number first, where it is written: nothing computed from one could be
    // reported sensibly. The tip's fixed joints count; inertials the sidecar replaces do not.
    let mut read_joints = vec![boom.name.as_str(), arm.name.as_str(), bucket.name.as_str()];
    if let Some(t) = &tip_name {
        read_joints.extend(fixed_joints_above(&robot, t, &bucket.child.link));
    }
    let read_links: Vec<&str> = [boom, arm, bucket]
        .iter()
        .zip(&inertias)
        .filter(|(_, s)| matches!(s, Sidecar::Absent))
        .map(|(j, _)| j.child.link.as_str())
        .collect();
    let non_finite = crate::urdf_numbers::non_finite(&doc, &source, &read_joints, &read_links);
    if !non_finite.is_empty() {
        for d in non_finite {
            cx.push(d);
        }
        return None;
    }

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
    let chain = [boom, arm, bucket];
    let geometries: Vec<Option<JointGeometry>> = Joint::ALL
        .iter()
        .map(|&joint| u.joint_geometry(cx, chain[joint.index()], joint, &ranges[joint.index()]))
        .collect();
    let links: Vec<Option<(LinkInertia, Option<String>)>> = Joint::ALL
        .iter()
        .map(|&joint| match &inertias[joint.index()] {
            Sidecar::Given(l) => Some((l.clone(), Some(join(&join(path, "inertias"), joint.key())))),
            Sidecar::Invalid => None,
            Sidecar::Absent => u.link_inertia(cx, &chain[joint.index()].child.link, joint).map(|l| (l, None)),
        })
        .collect();
    let tip = tip_name.as_ref().and_then(|t| u.tip(cx, &tip_path, &bucket.child.link, t));
    let bucket_size = crate::validate::linkage::bucket(cx, raw, path);
    if chain_ok && let Some(tip_link) = &tip_name {
        ignored_elements(cx, &doc, &source, [boom, arm, bucket], tip_link, &robot);
    }
    if !chain_ok {
        return None;
    }
    // The plausibility of the inertias and of the ground, from the URDF's origins, so that
    // they are reported with the other problems even when a range or an inertial is not.
    // (Not from an origin refused as implausible: its problem is reported, not its inertia's.)
    let length =
        |j: &urdf_rs::Joint| origin_problems(&j.origin).is_empty().then(|| j.origin.xyz[0].hypot(j.origin.xyz[2]));
    let lengths = [length(chain[1]), length(chain[2]), Some(tip.map_or(0.0, |t| t[0].hypot(t[1])))];
    let mut ok = true;
    for joint in Joint::ALL {
        let (Some((link, given_at)), Some(length)) = (&links[joint.index()], lengths[joint.index()]) else { continue };
        if let Some(problem) = crate::validate::linkage::placeholder_inertia(link, length) {
            ok = false;
            let key = join(&join(path, "inertias"), joint.key());
            match given_at {
                Some(at) => cx.error(&join(at, "pitch_inertia"), problem),
                None => cx.push(u.at_link(
                    &chain[joint.index()].child.link,
                    format!("{problem}: a placeholder? give the link's mass properties in the sidecar as {key}"),
                )),
            }
        }
    }
    if let Some(h) = base_height
        && let Some(problem) = crate::validate::linkage::boom_foot_problem(boom.origin.xyz[2] + h, h)
    {
        ok = false;
        if raw.base_height.is_some() {
            cx.error(&join(path, "base_height"), problem);
        } else {
            cx.push(u.at_joint(boom, problem));
        }
    }
    let mut joints: [JointGeometry; 3] = geometries.into_iter().collect::<Option<Vec<_>>>()?.try_into().ok()?;
    let links: [(LinkInertia, Option<String>); 3] = links.into_iter().collect::<Option<Vec<_>>>()?.try_into().ok()?;
    let (tip, base_height, margin) = (tip?, base_height?, margin?);
    joints[0].origin[1] += base_height;
    let derived = Joint::ALL
        .into_iter()
        .filter_map(|joint| {
            let RangeChoice::FromCylinder(near) = ranges[joint.index()] else { return None };
            // Without an angle, the URDF's own limits pick the interval when they are not
            // placeholders.
            let limit = &chain[joint.index()].limit;
            let hint = match near {
                Some(a) => RangeHint::Near(a),
                None if limit.lower < limit.upper && limit.upper - limit.lower <= std::f64::consts::TAU => {
                    RangeHint::Overlapping(limit.lower, limit.upper)
                }
                None => RangeHint::Only,
            };
            Some(DerivedRange { joint, margin, hint, path: join(&join(path, "limits"), joint.key()) })
        })
        .collect();
    let linkage = Linkage {
        source: LinkageSource::Urdf { written, path: file_path },
        body_names: [
            boom.parent.link.clone(),
            boom.child.link.clone(),
            arm.child.link.clone(),
            bucket.child.link.clone(),
        ],
        joint_names: [boom.name.clone(), arm.name.clone(), bucket.name.clone()],
        joints,
        links: links.map(|(l, _)| l),
        tip,
        bucket: bucket_size?,
        base_height,
    };
    ok.then_some((linkage, derived))
}

/// The fixed joints from the link `tip` up to `bucket_link` (empty when there is no such
/// path; the tip's reader says so).
fn fixed_joints_above<'a>(robot: &'a urdf_rs::Robot, tip: &str, bucket_link: &str) -> Vec<&'a str> {
    let mut out = Vec::new();
    let mut at = tip;
    for _ in 0..robot.joints.len() {
        if at == bucket_link {
            break;
        }
        let Some(j) = robot.joints.iter().find(|j| j.child.link == at) else { break };
        out.push(j.name.as_str());
        at = j.parent.link.as_str();
    }
    out
}

/// `linkage.limits` and `linkage.limit_margin`: what the sidecar says of each range.
fn range_choices(cx: &mut Context, raw: &RawLinkage, path: &str) -> ([RangeChoice; 3], Option<f64>) {
    let limits_path = join(path, "limits");
    let leaves =
        raw.limits.as_ref().map_or([None, None, None], |l| [l.boom.as_ref(), l.arm.as_ref(), l.bucket.as_ref()]);
    let choices = Joint::ALL.map(|joint| {
        let p = join(&limits_path, joint.key());
        match leaves[joint.index()] {
            None => RangeChoice::Urdf,
            Some(Value::String(s)) if s == "from_cylinder" => RangeChoice::FromCylinder(None),
            Some(Value::Mapping(m)) if m.len() == 1 && m.get("from_cylinder").is_some() => {
                let near =
                    cx.quantity_in(&join(&p, "from_cylinder"), m.get("from_cylinder"), &crate::plausible::JOINT_ANGLE);
                near.map_or(RangeChoice::Invalid, |a| RangeChoice::FromCylinder(Some(a)))
            }
            Some(leaf @ Value::Sequence(_)) => {
                let range = cx.quantities(&p, Some(leaf), [Dimension::ANGLE; 2], "[lower, upper] angles");
                let range = range.and_then(|ends| cx.plausible_items(&p, Some(leaf), ends, &crate::plausible::JOINT_ANGLE));
                match range.and_then(|[lo, hi]| crate::validate::linkage::range(cx, &p, lo, hi)) {
                    Some((lo, hi)) => RangeChoice::Given(lo, hi),
                    None => RangeChoice::Invalid,
                }
            }
            Some(other) => {
                cx.error(
                    &p,
                    format!(
                        "expected [lower, upper] angles (the joint's range), or from_cylinder (the range over which its cylinder stays inside its stroke) or {{ from_cylinder: ANGLE }} (that range around ANGLE); got {}",
                        crate::validate::context::written(other)
                    ),
                );
                RangeChoice::Invalid
            }
        }
    });
    let margin_path = join(path, "limit_margin");
    let margin = match &raw.limit_margin {
        None => Some(DEFAULT_LIMIT_MARGIN),
        Some(_) if !choices.iter().any(|c| matches!(c, RangeChoice::FromCylinder(_))) => {
            cx.error_at_key(&margin_path, "only with a range from_cylinder (it is the stroke kept free at each end)");
            None
        }
        Some(leaf) => cx.quantity_value(&margin_path, leaf, Dimension::LENGTH).and_then(|m| {
            if m >= 0.0 {
                cx.plausible(&margin_path, Some(leaf), m, &crate::plausible::LIMIT_MARGIN)
            } else {
                cx.error(&margin_path, format!("must not be negative (got {} m)", crate::fmt::number(m)));
                None
            }
        }),
    };
    (choices, margin)
}

/// What the sidecar says of one body's mass properties.
enum Sidecar<T> {
    Absent,
    Given(T),
    Invalid,
}

/// `linkage.inertias`: the bodies whose mass properties the sidecar gives.
fn sidecar_inertias(cx: &mut Context, raw: &RawLinkage, path: &str) -> [Sidecar<LinkInertia>; 3] {
    let Some(given) = &raw.inertias else {
        return [Sidecar::Absent, Sidecar::Absent, Sidecar::Absent];
    };
    let entries = [&given.boom, &given.arm, &given.bucket];
    Joint::ALL.map(|joint| match entries[joint.index()] {
        None => Sidecar::Absent,
        Some(e) => {
            let leaves = crate::validate::linkage::InertiaLeaves {
                mass: e.mass.as_ref(),
                centre_of_mass: e.centre_of_mass.as_ref(),
                pitch_inertia: e.pitch_inertia.as_ref(),
                inertia_tensor: e.inertia_tensor.as_ref(),
            };
            let p = join(&join(path, "inertias"), joint.key());
            match crate::validate::linkage::link_inertia(cx, &leaves, &p) {
                Some(l) => Sidecar::Given(l),
                None => Sidecar::Invalid,
            }
        }
    })
}

/// Warns of every element the model does not read, with its position: geometry, materials
/// and simulator tags, links and joints off the chain, the base's and the tip's inertials,
/// joint dynamics. Visuals and collisions, one warning per kind.
fn ignored_elements(
    cx: &mut Context,
    doc: &roxmltree::Document,
    source: &SourceFile,
    chain: [&urdf_rs::Joint; 3],
    tip_link: &str,
    robot: &urdf_rs::Robot,
) {
    let pos = |n: roxmltree::Node| {
        let p = doc.text_pos_at(n.range().start);
        Location { line: p.row as usize, column: p.col as usize }
    };
    // The links and joints the model reads: the chain, and the fixed joints from the
    // bucket link down to the tip.
    let mut used_links: Vec<&str> = vec![chain[0].parent.link.as_str()];
    used_links.extend(chain.iter().map(|j| j.child.link.as_str()));
    let mut used_joints: Vec<&str> = chain.iter().map(|j| j.name.as_str()).collect();
    let mut tip_links: Vec<&str> = Vec::new();
    let mut at = tip_link;
    for _ in 0..robot.joints.len() {
        if at == chain[2].child.link {
            break;
        }
        let Some(j) = robot.joints.iter().find(|j| j.child.link == at) else { break };
        tip_links.push(at);
        used_joints.push(j.name.as_str());
        at = j.parent.link.as_str();
    }
    let base = chain[0].parent.link.as_str();
    let chain_names = format!("{base} → {} → {} → {}", chain[0].child.link, chain[1].child.link, chain[2].child.link);
    let mut geometry: Vec<(String, Location)> = Vec::new();
    let mut warn = |location: Location, element: String, message: String| {
        cx.warnings.push(source.error(location, element, message));
    };
    for n in doc.root_element().children().filter(roxmltree::Node::is_element) {
        let tag = n.tag_name().name();
        let name = n.attribute("name").unwrap_or("");
        let inertials = n.children().filter(|c| c.has_tag_name("inertial")).chain((tag == "inertial").then_some(n));
        let mass = inertials
            .flat_map(|i| i.children().filter(|c| c.has_tag_name("mass")))
            .find_map(|m| m.attribute("value").and_then(|v| v.trim().parse::<f64>().ok()))
            .filter(|m| *m > 0.0);
        let lost = |m: Option<f64>| {
            m.map_or(String::new(), |m| format!(" (its {} kg are not in the model)", crate::fmt::number(m)))
        };
        match tag {
            "link" if !used_links.contains(&name) && !tip_links.contains(&name) => {
                warn(pos(n), format!("link {name}"), format!("ignored: not on the chain {chain_names}{}", lost(mass)))
            }
            "link" => {
                for c in n.children().filter(roxmltree::Node::is_element) {
                    match c.tag_name().name() {
                        "visual" | "collision" => geometry.push((c.tag_name().name().to_owned(), pos(c))),
                        "inertial" if name == base => warn(
                            pos(c),
                            format!("link {name}"),
                            "<inertial> ignored: the base does not move, so its mass does not enter the model".into(),
                        ),
                        "inertial" if tip_links.contains(&name) => warn(
                            pos(c),
                            format!("link {name}"),
                            format!(
                                "<inertial> ignored: the tip frame is a point of the bucket{} — add it to the bucket's",
                                lost(mass)
                            ),
                        ),
                        "inertial" => {}
                        other => warn(pos(c), format!("link {name}"), format!("<{other}> ignored")),
                    }
                }
            }
            "joint" if !used_joints.contains(&name) => {
                warn(pos(n), format!("joint {name}"), format!("ignored: not on the chain {chain_names}"))
            }
            "joint" => {
                for c in n.children().filter(roxmltree::Node::is_element) {
                    match c.tag_name().name() {
                        "origin" | "parent" | "child" | "axis" | "limit" => {}
                        "dynamics" => warn(
                            pos(c),
                            format!("joint {name}"),
                            "<dynamics> ignored: friction is the cylinders' (cylinders.<joint>.friction)".into(),
                        ),
                        other => warn(pos(c), format!("joint {name}"), format!("<{other}> ignored")),
                    }
                }
            }
            "inertial" => warn(
                pos(n),
                "robot".into(),
                format!("<inertial> outside any link ignored{}: URDF inertials belong inside a <link>", lost(mass)),
            ),
            other => warn(pos(n), "robot".into(), format!("<{other}> ignored: the model reads only links and joints")),
        }
    }
    for kind in ["visual", "collision"] {
        let at: Vec<&Location> = geometry.iter().filter(|(k, _)| k == kind).map(|(_, l)| l).collect();
        if let Some(first) = at.first() {
            let lines: Vec<String> = at[1..].iter().map(|l| l.line.to_string()).collect();
            let more = match lines.len() {
                0 => String::new(),
                1 => format!(" (here and at line {})", lines[0]),
                _ => format!(" (here and at lines {})", lines.join(", ")),
            };
            warn(**first, String::new(), format!("<{kind}> ignored{more}: geometry does not enter the model"));
        }
    }
}

/// The deepest nesting of elements a URDF may have. A URDF nests about 5 deep (robot, link,
/// visual, geometry, mesh; Gazebo extensions a few more); urdf-rs walks the tree
/// recursively, so some tens of thousands of levels would overflow the stack (of `check`,
/// `new --urdf` and the `machine!` macro alike). roxmltree itself parses without recursion.
pub const MAX_XML_DEPTH: usize = 64;

/// The first element nested deeper than [`MAX_XML_DEPTH`], and its depth (the root element
/// is 1). Without recursion: the nodes come in document order, each after its parent.
fn too_deep<'a, 'i>(doc: &'a roxmltree::Document<'i>) -> Option<(roxmltree::Node<'a, 'i>, usize)> {
    let mut depth: Vec<u32> = Vec::new();
    for node in doc.descendants() {
        let id = node.id().get_usize();
        if depth.len() <= id {
            depth.resize(id + 1, 0);
        }
        let parent = node.parent().map_or(0, |p| depth.get(p.id().get_usize()).copied().unwrap_or(0));
        let d = if node.is_element() { parent + 1 } else { parent };
        depth[id] = d;
        if d as usize > MAX_XML_DEPTH {
            return Some((node, d as usize));
        }
    }
    None
}

/// A URDF file read: well-formed XML (with positions, for diagnostics on its elements) whose
/// root is `<robot>` and which urdf-rs accepts; or the first reason it is not, positioned.
/// The one reader of URDFs: the linkage of a spec and `excavator new` both use it.
pub fn read(source: &SourceFile) -> Result<(roxmltree::Document<'_>, urdf_rs::Robot), Diagnostic> {
    let doc = roxmltree::Document::parse(&source.text).map_err(|e| {
        let p = e.pos();
        source.error(
            Location { line: p.row as usize, column: p.col as usize },
            "",
            format!("not well-formed XML: {}", strip_xml_position(&e.to_string())),
        )
    })?;
    if let Some((node, depth)) = too_deep(&doc) {
        let p = doc.text_pos_at(node.range().start);
        return Err(source.error(
            Location { line: p.row as usize, column: p.col as usize },
            "",
            format!(
                "elements nested {depth} deep here; a URDF needs about 5 levels (robot, link, visual, geometry, mesh) and this reader takes at most {MAX_XML_DEPTH}"
            ),
        ));
    }
    let root = doc.root_element();
    let p = doc.text_pos_at(root.range().start);
    let at = Location { line: p.row as usize, column: p.col as usize };
    if root.tag_name().name() != "robot" {
        return Err(source.error(
            at,
            "",
            format!("not a URDF: the root element is <{}>, expected <robot>", root.tag_name().name()),
        ));
    }
    let robot = urdf_rs::read_from_string(&source.text)
        .map_err(|e| source.error(at, "robot", format!("not a valid URDF: {e}")))?;
    Ok((doc, robot))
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

/// A URDF `<inertial>` as the planar model reads it (the mass, the centre of mass in x–z,
/// I_yy of the tensor turned into the link frame), and what is physically wrong with it.
pub fn planar_inertia(inertial: &urdf_rs::Inertial) -> (LinkInertia, Vec<String>) {
    let mass = inertial.mass.value;
    let mut problems = Vec::new();
    if !(mass > 0.0 && mass.is_finite()) {
        problems.push(format!("the mass must be positive (got {} kg)", num(mass)));
    }
    let i = &inertial.inertia;
    let tensor = [[i.ixx, i.ixy, i.ixz], [i.ixy, i.iyy, i.iyz], [i.ixz, i.iyz, i.izz]];
    let in_link = rotate_tensor(&rotation(&inertial.origin.rpy), &tensor);
    problems.extend(inertia_tensor_problem(&in_link));
    let xyz = &inertial.origin.xyz;
    if problems.is_empty() {
        use crate::plausible::{LINK_MASS, PITCH_INERTIA, problem};
        problems.extend(problem(mass, &LINK_MASS, None, false));
        problems.extend(problem(in_link[1][1], &PITCH_INERTIA, None, false).map(|why| format!("I_yy: {why}")));
    }
    problems.extend(origin_problems(&inertial.origin).into_iter().map(|why| format!("the centre of mass: {why}")));
    (LinkInertia { mass, centre_of_mass: [xyz[0], xyz[2]], pitch_inertia: in_link[1][1] }, problems)
}

/// What is implausible about an origin's x and z (the coordinates the planar model reads).
fn origin_problems(pose: &urdf_rs::Pose) -> Vec<String> {
    [("x", pose.xyz[0]), ("z", pose.xyz[2])]
        .into_iter()
        .filter_map(|(axis, v)| {
            crate::plausible::problem(v, &crate::plausible::COORDINATE, None, false)
                .map(|why| format!("<origin xyz> {axis}: {why}"))
        })
        .collect()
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

    fn joint_geometry(
        &self,
        cx: &mut Context,
        j: &urdf_rs::Joint,
        joint: Joint,
        range: &RangeChoice,
    ) -> Option<JointGeometry> {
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
            Ok(p) => {
                let mut problems = origin_problems(&j.origin);
                problems.extend(
                    crate::plausible::problem(p.1, &crate::plausible::JOINT_ANGLE, None, false)
                        .map(|why| format!("<origin rpy> pitch: {why}")),
                );
                for why in &problems {
                    cx.push(self.at_joint(j, why.clone()));
                }
                problems.is_empty().then_some(p)
            }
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
        let lim = match range {
            RangeChoice::Urdf => self.urdf_limits(cx, j, joint),
            RangeChoice::Given(lo, hi) => Some((*lo, *hi)),
            // Derived once the cylinders are read; NaN until then, so that nothing can use it.
            RangeChoice::FromCylinder(_) => Some((f64::NAN, f64::NAN)),
            RangeChoice::Invalid => None,
        };
        let ((origin, angle_offset), axis_sign, (lower, upper)) = (pose?, sign?, lim?);
        ok.then_some(JointGeometry { origin, angle_offset, axis_sign, lower, upper })
    }

    /// The joint's `<limit>` as a range, or what makes it unusable — a placeholder such as
    /// ±1e6 rad among them — with the sidecar key that replaces it.
    fn urdf_limits(&self, cx: &mut Context, j: &urdf_rs::Joint, joint: Joint) -> Option<(f64, f64)> {
        let (lo, hi) = (j.limit.lower, j.limit.upper);
        let problem = if !(lo.is_finite() && hi.is_finite()) {
            format!("needs finite limits (got lower {} upper {})", num(lo), num(hi))
        } else if lo >= hi {
            let (l, h) = crate::fmt::pair(lo, hi);
            format!("the lower limit must be below the upper limit (got lower {l} rad; upper {h} rad)")
        } else if hi - lo > 2.0 * std::f64::consts::PI {
            let span = crate::fmt::pair(hi - lo, 2.0 * std::f64::consts::PI).0;
            format!("the joint range spans more than a full turn (got {span} rad)")
        } else if let Some(why) =
            [lo, hi].iter().find_map(|x| crate::plausible::problem(*x, &crate::plausible::JOINT_ANGLE, None, false))
        {
            why
        } else {
            return Some((lo, hi));
        };
        let key = format!("linkage.limits.{}", joint.key());
        cx.push(self.at_joint(
            j,
            format!("{problem}: a placeholder? give the range in the sidecar as {key}: [lower, upper], or {key}: from_cylinder"),
        ));
        None
    }

    fn link_inertia(&self, cx: &mut Context, name: &str, joint: Joint) -> Option<LinkInertia> {
        let link = self.robot.links.iter().find(|l| l.name == name)?;
        let key = format!("linkage.inertias.{}", joint.key());
        if !self.elements.links.get(name).is_some_and(|(_, has)| *has) {
            cx.push(self.at_link(
                name,
                format!("has no <inertial> element (expected its mass, centre of mass and inertia; or give them in the sidecar as {key})"),
            ));
            return None;
        }
        let (inertia, problems) = planar_inertia(&link.inertial);
        for problem in &problems {
            cx.push(
                self.at_link(name, format!("{problem} (or give the link's mass properties in the sidecar as {key})")),
            );
        }
        problems.is_empty().then_some(inertia)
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
            if let Some(why) = origin_problems(&j.origin).into_iter().next() {
                cx.push(self.at_joint(j, why));
                return None;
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
