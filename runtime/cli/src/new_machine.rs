//! `excavator new <name> [--urdf FILE]`: scaffolds a machine — its spec
//! `machine-specs/<name>.yaml` (and the URDF beside it), its crate `generated/<name>/`, and
//! its entry in the workspace's `members` — that passes `excavator check` from the start.
//!
//! Why a scaffold that passes the check rather than one with blanks to fill in: the crate
//! joins the workspace, and `excavator::machine!` turns every problem of its spec into a
//! compile error, so a spec with blanks would break `cargo build --workspace` and every test
//! until the last blank was filled. Instead every value the user must replace is a working
//! placeholder, marked `PLACEHOLDER` in the spec with how it was made; `excavator check` and
//! `excavator simulate` run on it at once, and each real value can be swapped in and checked
//! one at a time.
//!
//! The placeholders are the built-in PC05's (the paper's machine) fitted to the new linkage —
//! the linkage of the URDF, or without one the PC05's own: cylinder pins scaled with the
//! links and turned to the joint ranges, strokes from the pin-to-pin lengths over those
//! ranges, bores for the PC05's gravity margins, valves and gains by dynamic (Froude)
//! similarity. Nothing here knows any machine but the PC05 it starts from.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use excavator_control::Machine;
use excavator_model::ReferenceModel;
use excavator_model::checks::{self, Margins};
use excavator_spec::ir::{Body, CylinderLinkage, MachineSpec, Pin, Vec2, round_sig};
use excavator_spec::{Diagnostics, LoadedSpec, SourceFile};

use crate::Failure;
use crate::urdf_overrides::Overrides;

/// Crate names may have at most 64 characters (crates.io's limit; cargo warns above it).
const MAX_NAME_LENGTH: usize = 64;

/// Rust keywords (2024 edition, strict and reserved) and the crates every build links: a
/// machine name must be neither, since it names a crate and its modules.
const RESERVED: &[&str] = &[
    "as",
    "async",
    "await",
    "break",
    "const",
    "continue",
    "crate",
    "dyn",
    "else",
    "enum",
    "extern",
    "false",
    "fn",
    "for",
    "gen",
    "if",
    "impl",
    "in",
    "let",
    "loop",
    "match",
    "mod",
    "move",
    "mut",
    "pub",
    "ref",
    "return",
    "self",
    "static",
    "struct",
    "super",
    "trait",
    "true",
    "type",
    "unsafe",
    "use",
    "where",
    "while",
    "abstract",
    "become",
    "box",
    "do",
    "final",
    "macro",
    "override",
    "priv",
    "try",
    "typeof",
    "unsized",
    "virtual",
    "yield",
    "std",
    "core",
    "alloc",
    "proc_macro",
    "test",
];

/// Spare stroke at either end of a joint's range, as a fraction of the pin-to-pin length
/// change over the range (the PC05's 5 mm on its 0.36 m boom stroke is 1.4 %).
const STROKE_SPARE: f64 = 0.015;

/// Where the comments of the scaffolded spec start.
const COMMENT_COLUMN: usize = 40;

/// `excavator new`.
pub fn new_machine(name: &str, urdf: Option<&Path>) -> Result<(), Failure> {
    let cwd = std::env::current_dir().map_err(|e| Failure::Usage(format!("cannot read the current directory: {e}")))?;
    let root = workspace_root(&cwd)?;
    let manifest = read_text(&root.join("Cargo.toml"), "Cargo.toml")?;
    check_name(name, &root, &manifest)?;
    let member = format!("generated/{name}");
    let manifest = add_member(&manifest, &member).map_err(|m| Failure::Usage(format!("Cargo.toml: {m}")))?;
    let source = urdf.map(read_urdf).transpose()?;
    let scaffold = scaffold(name, &root, source.as_ref())?;

    let mut written = Vec::new();
    let mut write = |relative: &str, text: &str| -> Result<(), Failure> {
        let path = root.join(relative);
        if let Some(dir) = path.parent() {
            std::fs::create_dir_all(dir)
                .map_err(|e| Failure::Usage(format!("cannot create {}: {e}", dir.display())))?;
        }
        std::fs::write(&path, text).map_err(|e| {
            Failure::Usage(format!("cannot write {relative}: {e} (already written: {})", written.join(", ")))
        })?;
        written.push(relative.to_owned());
        Ok(())
    };
    write(&format!("machine-specs/{name}.yaml"), &scaffold.spec)?;
    if let Some(s) = &source {
        write(&format!("machine-specs/{name}.urdf"), &s.text)?;
    }
    for (path, text) in crate_files(name, &scaffold.type_name) {
        write(&format!("{member}/{path}"), &text)?;
    }
    write(&format!("{member}/expanded.rs"), &scaffold.expanded)?;
    write("Cargo.toml", &manifest)?;

    let mut out = String::new();
    let _ = writeln!(out, "created machine-specs/{name}.yaml: {}", scaffold.linkage_summary);
    if let Some(s) = &source {
        let _ = writeln!(out, "created machine-specs/{name}.urdf, a copy of {}; its joints:", s.display);
        for line in &s.listing {
            let _ = writeln!(out, "  {line}");
        }
    }
    let _ = writeln!(
        out,
        "created {member}/ (Cargo.toml, src/lib.rs, expanded.rs, tests/expansion.rs, tests/allocations.rs): the crate `{name}`, type {}",
        scaffold.type_name
    );
    let _ = writeln!(out, "added \"{member}\" to the workspace members in Cargo.toml");
    let _ = writeln!(
        out,
        "\nThe spec passes `excavator check`, but its cylinders, hydraulics, gains and CAN layout are placeholders\n\
         (the PC05's, fitted to this linkage: {}). Replace every value marked PLACEHOLDER in\n\
         machine-specs/{name}.yaml with your machine's, checking as you go:\n\
         \n  excavator check machine-specs/{name}.yaml\n  excavator simulate --spec machine-specs/{name}.yaml --out out/{name}\n  \
         cargo test -p {name}\n  cargo test -p excavator-tests --test machine_corpus",
        scaffold.scaling
    );
    if let Some(w) = &scaffold.warning {
        let _ = writeln!(out, "\nwarning: {w}");
    }
    print!("{out}");
    for w in &scaffold.ignored {
        eprintln!("warning: {w}");
    }
    Ok(())
}

fn read_text(path: &Path, display: &str) -> Result<String, Failure> {
    std::fs::read_to_string(path).map_err(|e| Failure::Usage(format!("cannot read {display}: {e}")))
}

/// The nearest directory at or above `from` with a Cargo.toml that has a `[workspace]` and
/// a `machine-specs/` directory: the repository.
fn workspace_root(from: &Path) -> Result<PathBuf, Failure> {
    for dir in from.ancestors() {
        let manifest = dir.join("Cargo.toml");
        if dir.join("machine-specs").is_dir()
            && std::fs::read_to_string(&manifest).is_ok_and(|t| t.lines().any(|l| l.trim() == "[workspace]"))
        {
            return Ok(dir.to_path_buf());
        }
    }
    Err(Failure::Usage(format!(
        "no excavator workspace here: no directory from {} upwards has a Cargo.toml with [workspace] and a machine-specs/ directory (run `excavator new` in your clone of the repository)",
        from.display()
    )))
}

/// The entries of the `members = [...]` array of a workspace manifest.
fn members(manifest: &str) -> Option<Vec<String>> {
    let start = manifest.find("members = [")? + "members = [".len();
    let end = start + manifest[start..].find(']')?;
    Some(
        manifest[start..end]
            .lines()
            .map(|l| l.split('#').next().unwrap_or_default())
            .flat_map(|l| l.split(','))
            .map(|s| s.trim().trim_matches('"').to_owned())
            .filter(|s| !s.is_empty())
            .collect(),
    )
}

/// The keys of `[workspace.dependencies]`.
fn workspace_dependencies(manifest: &str) -> Vec<String> {
    let mut inside = false;
    let mut keys = Vec::new();
    for line in manifest.lines() {
        let t = line.trim();
        if t.starts_with('[') {
            inside = t == "[workspace.dependencies]";
        } else if inside && let Some((key, _)) = t.split_once('=') {
            keys.push(key.trim().trim_matches('"').to_owned());
        }
    }
    keys
}

/// The `name` of a package manifest's `[package]`.
fn package_name(manifest: &str) -> Option<String> {
    let mut inside = false;
    for line in manifest.lines() {
        let t = line.trim();
        if t.starts_with('[') {
            inside = t == "[package]";
        } else if inside && let Some(rest) = t.strip_prefix("name") {
            return rest.trim_start().strip_prefix('=').map(|v| v.trim().trim_matches('"').to_owned());
        }
    }
    None
}

fn check_name(name: &str, root: &Path, manifest: &str) -> Result<(), Failure> {
    let bad = |why: String| {
        Failure::Usage(format!(
            "bad machine name {name:?}: {why} (the name is the spec's file name, the crate's name and, in UpperCamelCase, the generated type's)"
        ))
    };
    let mut chars = name.chars();
    let syntax = chars.next().is_some_and(|c| c.is_ascii_lowercase())
        && chars.all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '_');
    if !syntax {
        return Err(bad(
            "expected a lower-case Rust identifier such as digger or pc05: a-z first, then a-z, 0-9 and _".into(),
        ));
    }
    if name.len() > MAX_NAME_LENGTH {
        return Err(bad(format!("at most {MAX_NAME_LENGTH} characters (got {})", name.len())));
    }
    if RESERVED.contains(&name) {
        return Err(bad("it is a Rust keyword or the name of a standard crate".into()));
    }
    let taken = |other: &str| other == name || other.replace('-', "_") == name;
    if let Some(dep) = workspace_dependencies(manifest).iter().find(|d| taken(d)) {
        return Err(bad(format!(
            "the workspace already has a crate called {dep} (Cargo.toml [workspace.dependencies])"
        )));
    }
    let members = members(manifest)
        .ok_or_else(|| Failure::Usage("Cargo.toml has no `members = [...]` array in [workspace]".into()))?;
    for m in &members {
        if let Some(package) =
            std::fs::read_to_string(root.join(m).join("Cargo.toml")).ok().and_then(|t| package_name(&t))
            && taken(&package)
            && m != &format!("generated/{name}")
        {
            return Err(bad(format!("the workspace member {m} is already the package {package}")));
        }
    }
    let existing: Vec<String> =
        [format!("machine-specs/{name}.yaml"), format!("machine-specs/{name}.urdf"), format!("generated/{name}")]
            .into_iter()
            .filter(|p| root.join(p).exists())
            .chain(
                members
                    .iter()
                    .filter(|m| **m == format!("generated/{name}"))
                    .map(|m| format!("{m} in Cargo.toml's members")),
            )
            .collect();
    if !existing.is_empty() {
        return Err(Failure::Usage(format!(
            "a machine called {name:?} already exists ({}): pick another name, or remove it first",
            existing.join(", ")
        )));
    }
    Ok(())
}

/// `manifest` with `member` added to its `members` array: after the last `generated/`
/// entry of a multi-line array, else at its end.
fn add_member(manifest: &str, member: &str) -> Result<String, String> {
    let open = manifest.find("members = [").ok_or("no `members = [...]` array in [workspace]")? + "members = [".len();
    let close = open + manifest[open..].find(']').ok_or("the members array is not closed")?;
    let body = &manifest[open..close];
    let entry = format!("\"{member}\"");
    if !body.contains('\n') {
        let trimmed = body.trim_end();
        let sep = if trimmed.is_empty() || trimmed.ends_with(',') { "" } else { ", " };
        return Ok(format!("{}{trimmed}{sep}{entry}{}", &manifest[..open], &manifest[close..]));
    }
    let lines: Vec<&str> = body.split_inclusive('\n').collect();
    let anchor = lines.iter().rposition(|l| l.contains("\"generated/")).or_else(|| {
        // The last line with an entry.
        lines.iter().rposition(|l| l.contains('"'))
    });
    let indent = lines.iter().find(|l| l.contains('"')).map_or("    ", |l| &l[..l.len() - l.trim_start().len()]);
    let mut out = String::from(&manifest[..open]);
    match anchor {
        Some(i) => {
            for (k, l) in lines.iter().enumerate() {
                out.push_str(l);
                if k == i {
                    if !l.trim_end().ends_with(',') {
                        return Err(format!("cannot add {entry} after {:?}: it has no trailing comma", l.trim()));
                    }
                    out.push_str(&format!("{indent}{entry},\n"));
                }
            }
        }
        None => {
            out.push_str(body.trim_end_matches([' ', '\t']));
            out.push_str(&format!("{indent}{entry},\n"));
        }
    }
    out.push_str(&manifest[close..]);
    Ok(out)
}

/// A URDF as `--urdf` gave it, and the joints `new` chose from it.
struct UrdfSource {
    display: String,
    text: String,
    /// The boom, arm and bucket joints.
    joints: [String; 3],
    /// The base, boom, arm and bucket links.
    links: [String; 4],
    tip: String,
    /// One line per joint of the URDF, the chosen ones marked.
    listing: Vec<String>,
    robot: urdf_rs::Robot,
}

impl UrdfSource {
    /// The sidecar entries that replace this URDF's placeholders, made from `proto`.
    fn overrides(&self, proto: &MachineSpec) -> Overrides {
        let chain: Vec<&urdf_rs::Joint> =
            self.joints.iter().filter_map(|n| self.robot.joints.iter().find(|j| &j.name == n)).collect();
        let Ok(chain) = <[&urdf_rs::Joint; 3]>::try_from(chain) else { return Overrides::default() };
        let tip = crate::urdf_overrides::tip_point(&self.robot, &self.links[3], &self.tip);
        crate::urdf_overrides::overrides(proto, &self.robot, chain, tip)
    }
}

fn is_planar_revolute(j: &urdf_rs::Joint) -> bool {
    let a = j.axis.xyz;
    let norm = (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
    matches!(j.joint_type, urdf_rs::JointType::Revolute)
        && norm > 0.0
        && (a[1].abs() / norm - 1.0).abs() < 1e-9
        && a[0].abs() / norm < 1e-6
        && a[2].abs() / norm < 1e-6
}

fn read_urdf(path: &Path) -> Result<UrdfSource, Failure> {
    let display = path.to_string_lossy().into_owned();
    match std::fs::metadata(path) {
        Err(e) => return Err(Failure::Usage(format!("{display}: cannot read the URDF: {e}"))),
        Ok(m) if m.is_dir() => return Err(Failure::Usage(format!("{display}: is a directory, not a URDF file"))),
        Ok(_) => {}
    }
    let text = excavator_spec::source::read_source(path, &display).map_err(|d| Failure::Usage(d.to_string()))?.text;
    match roxmltree::Document::parse(&text) {
        Err(e) => {
            let p = e.pos();
            let message = e.to_string();
            let message = message.strip_suffix(&format!(" at {}:{}", p.row, p.col)).unwrap_or(&message);
            return Err(Failure::Usage(format!("{display}:{}:{}: not well-formed XML: {message}", p.row, p.col)));
        }
        Ok(doc) if doc.root_element().tag_name().name() != "robot" => {
            let root = doc.root_element();
            let p = doc.text_pos_at(root.range().start);
            return Err(Failure::Usage(format!(
                "{display}:{}:{}: not a URDF: the root element is <{}>, expected <robot>",
                p.row,
                p.col,
                root.tag_name().name()
            )));
        }
        Ok(_) => {}
    }
    let robot =
        urdf_rs::read_from_string(&text).map_err(|e| Failure::Usage(format!("{display}: not a valid URDF: {e}")))?;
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

/// What `new` writes, before it writes it.
struct Scaffold {
    spec: String,
    expanded: String,
    type_name: String,
    linkage_summary: String,
    scaling: String,
    warning: Option<String>,
    /// What the URDF says that the model ignores, with file:line.
    ignored: Vec<String>,
}

/// The sidecar entries that replace the URDF's placeholders (see `urdf_overrides`).
fn render_overrides(o: &mut String, v: &Overrides) {
    let ph = "PLACEHOLDER";
    if let Some(h) = v.base_height {
        let _ = writeln!(
            o,
            "  base_height: {} m\u{1}{ph}: the boom foot is not above the URDF's base frame, so that frame is not on the ground; the PC05's boom-foot height × λ",
            n4(h)
        );
    }
    let keys = ["boom", "arm", "bucket"];
    if v.limits.iter().any(Option::is_some) {
        let _ = writeln!(o, "  limits:\u{1}{ph}: the URDF's own limits are placeholders");
        for (k, range) in v.limits.iter().enumerate() {
            if let Some((lo, hi)) = range {
                let _ = writeln!(
                    o,
                    "    {}: [{lo} rad, {hi} rad]\u{1}{ph}: the PC05's range between pin lines; or from_cylinder",
                    keys[k]
                );
            }
        }
    }
    if v.inertias.iter().any(Option::is_some) {
        let _ = writeln!(o, "  inertias:\u{1}{ph}: the URDF's own inertials are placeholders");
        for (k, inertia) in v.inertias.iter().enumerate() {
            if let Some(l) = inertia {
                let _ = writeln!(
                    o,
                    "    {}: {{ mass: {} kg, centre_of_mass: [{} m, {} m], pitch_inertia: {} kg m^2 }}\u{1}{ph}: the PC05's {} scaled to this one's length",
                    keys[k], l.mass, l.centre_of_mass[0], l.centre_of_mass[1], l.pitch_inertia, keys[k]
                );
            }
        }
    }
}

/// A YAML string (JSON's double-quoted strings are YAML's).
fn quoted(s: &str) -> String {
    serde_json::to_string(s).unwrap_or_else(|_| format!("{s:?}"))
}

fn rotate(p: Vec2, angle: f64) -> Vec2 {
    let (s, c) = angle.sin_cos();
    [c * p[0] - s * p[1], s * p[0] + c * p[1]]
}

fn add(a: Vec2, b: Vec2) -> Vec2 {
    [a[0] + b[0], a[1] + b[1]]
}

fn sub(a: Vec2, b: Vec2) -> Vec2 {
    [a[0] - b[0], a[1] - b[1]]
}

fn scale(a: Vec2, k: f64) -> Vec2 {
    [a[0] * k, a[1] * k]
}

fn norm(a: Vec2) -> f64 {
    a[0].hypot(a[1])
}

/// The geometry of a linkage that the placement needs: for each link the direction φ of
/// its distal point (the next joint, or the tip) in its own frame and its length, and for
/// each joint the range of the angle between the parent's and the child's chord.
struct Chords {
    phi: [f64; 3],
    length: [f64; 3],
    range: [(f64, f64); 3],
}

impl Chords {
    fn of(spec: &MachineSpec) -> Chords {
        let l = &spec.linkage;
        let distal = [l.joints[1].origin, l.joints[2].origin, l.tip];
        let phi = distal.map(|p| p[1].atan2(p[0]));
        let length = distal.map(norm);
        let range = [0, 1, 2].map(|i| {
            let j = &l.joints[i];
            let parent = if i == 0 { 0.0 } else { phi[i - 1] };
            let rel = |theta: f64| j.angle_offset + j.axis_sign * theta + phi[i] - parent;
            let (a, b) = (rel(j.lower), rel(j.upper));
            (a.min(b), a.max(b))
        });
        Chords { phi, length, range }
    }

    fn centre(&self, i: usize) -> f64 {
        0.5 * (self.range[i].0 + self.range[i].1)
    }

    fn width(&self, i: usize) -> f64 {
        self.range[i].1 - self.range[i].0
    }

    fn reach(&self) -> f64 {
        self.length.iter().sum()
    }
}

/// The prototype's cylinder pins moved onto the target linkage: scaled by the boom length
/// (boom cylinder) or the arm length (arm cylinder, bucket cylinder and four-bar), in chord
/// coordinates relative to their joint, and the child link's pin turned by the difference of
/// the joint ranges' centres, so that over the target's range each cylinder sees the same
/// geometry as the prototype's over its own.
fn place_pins(proto: &MachineSpec, target: &MachineSpec) -> Result<[CylinderLinkage; 3], String> {
    let (p, t) = (Chords::of(proto), Chords::of(target));
    let (pj, tj) = (&proto.linkage.joints, &target.linkage.joints);
    let turn = [0, 1, 2].map(|i| t.centre(i) - p.centre(i));
    // The prototype's pin of `body` in the chord frame of the joint it belongs to, per
    // length of the link that scales it; and back for the target.
    let chord_phi = |c: &Chords, body: Body| match body {
        Body::Base => 0.0,
        b => c.phi[b.index() - 1],
    };
    let two_pin = |i: usize| -> Result<(Pin, Pin), String> {
        match &proto.cylinders[i].linkage {
            CylinderLinkage::TwoPin { base, rod } => Ok((*base, *rod)),
            CylinderLinkage::FourBar(_) => {
                Err(format!("the prototype's {} cylinder is not a two-pin cylinder", ["boom", "arm"][i]))
            }
        }
    };
    // Joint i's child frame is body i + 1; its origin is joints[i].origin in body i's frame.
    let from = |c: &Chords, joints: &[excavator_spec::ir::JointGeometry; 3], i: usize, pin: &Pin, by: f64| -> Vec2 {
        let local = if pin.body.index() == i + 1 { pin.at } else { sub(pin.at, joints[i].origin) };
        scale(rotate(local, -chord_phi(c, pin.body)), 1.0 / by)
    };
    let to = |i: usize, body: Body, rel: Vec2, by: f64| -> Vec2 {
        let chord = scale(rel, by);
        if body.index() == i + 1 {
            rotate(rotate(chord, -turn[i]), chord_phi(&t, body))
        } else {
            add(tj[i].origin, rotate(chord, chord_phi(&t, body)))
        }
    };
    let moved = |i: usize, pin: &Pin, by_proto: f64, by_target: f64| Pin {
        body: pin.body,
        at: to(i, pin.body, from(&p, pj, i, pin, by_proto), by_target),
    };
    let (boom_base, boom_rod) = two_pin(0)?;
    let (arm_base, arm_rod) = two_pin(1)?;
    let CylinderLinkage::FourBar(fb) = &proto.cylinders[2].linkage else {
        return Err("the prototype's bucket cylinder does not drive a four-bar".into());
    };
    let (lb, la) = ((p.length[0], t.length[0]), (p.length[1], t.length[1]));
    let k = la.1 / la.0;
    Ok([
        CylinderLinkage::TwoPin { base: moved(0, &boom_base, lb.0, lb.1), rod: moved(0, &boom_rod, lb.0, lb.1) },
        CylinderLinkage::TwoPin { base: moved(1, &arm_base, la.0, la.1), rod: moved(1, &arm_rod, la.0, la.1) },
        CylinderLinkage::FourBar(excavator_spec::ir::FourBar {
            base: moved(2, &fb.base, la.0, la.1),
            h_link_pivot: moved(2, &fb.h_link_pivot, la.0, la.1),
            h_link_length: fb.h_link_length * k,
            bucket_link_pin: moved(2, &fb.bucket_link_pin, la.0, la.1),
            bucket_link_length: fb.bucket_link_length * k,
            assembly: fb.assembly,
        }),
    ])
}

/// Everything the spec template needs.
#[derive(Clone, Debug)]
struct Values {
    lambda: f64,
    mu: f64,
    f: f64,
    spec: MachineSpec,
    /// How each number was made, for its comment.
    notes: Notes,
}

#[derive(Clone, Debug, Default)]
struct Notes {
    moving_mass_pose: [f64; 3],
    gravity_ratio: [f64; 3],
    turn_deg: [f64; 3],
}

/// Rounds up to 1, 1.2, 1.5, 2, 2.5, 3, 4, 5, 6 or 8 times a power of ten.
fn nice_up(x: f64) -> f64 {
    if !(x.is_finite() && x > 0.0) {
        return 1.0;
    }
    let decade = 10f64.powf(x.log10().floor());
    for m in [1.0, 1.2, 1.5, 2.0, 2.5, 3.0, 4.0, 5.0, 6.0, 8.0, 10.0] {
        if m * decade >= x * (1.0 - 1e-12) {
            return m * decade;
        }
    }
    10.0 * decade
}

fn floor_to(x: f64, step: f64) -> f64 {
    (x / step).floor() * step
}

fn ceil_to(x: f64, step: f64) -> f64 {
    (x / step).ceil() * step
}

/// Fits the prototype's cylinders, hydraulics and gains to `target` (a spec whose linkage is
/// the new machine's and whose other sections are the prototype's).
fn design(proto: &LoadedSpec, proto_margins: &Margins, target: &LoadedSpec) -> Result<Values, String> {
    let (p, t0) = (&proto.spec, &target.spec);
    let (pc, tc) = (Chords::of(p), Chords::of(t0));
    let lambda = tc.reach() / pc.reach();
    let mass = |s: &MachineSpec| s.linkage.links.iter().map(|l| l.mass).sum::<f64>();
    let mu = mass(t0) / mass(p);
    let f = 1.0 / lambda.sqrt();
    let mut s = t0.clone();
    let mut notes = Notes::default();
    let pins = place_pins(p, t0)?;
    for i in 0..3 {
        notes.turn_deg[i] = (tc.centre(i) - pc.centre(i)).to_degrees();
        s.cylinders[i].linkage = pins[i].clone();
    }
    // Strokes: the pin-to-pin lengths over each joint's range, with spare at both ends.
    for i in 0..3 {
        let g = &s.linkage.joints[i];
        let map = excavator_model::cylinders::CylinderMap::new(&s.cylinders[i], g);
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        let n = checks::RANGE_SAMPLES;
        for k in 0..n {
            let theta = g.lower + (g.upper - g.lower) * k as f64 / (n - 1) as f64;
            let length = map.length(theta);
            let closes = !matches!(map.kind, excavator_model::cylinders::MapKind::FourBar { .. })
                || map.four_bar_pose(theta).closes;
            if !(length.is_finite() && closes) {
                return Err(format!(
                    "the {} cylinder's linkage does not close at {:.1} deg",
                    ["boom", "arm", "bucket"][i],
                    theta.to_degrees()
                ));
            }
            lo = lo.min(length);
            hi = hi.max(length);
        }
        let spare = (STROKE_SPARE * (hi - lo)).max(1e-3);
        let c = &mut s.cylinders[i];
        c.retracted_length = floor_to(lo - spare, 1e-4);
        c.stroke = ceil_to(hi + spare - c.retracted_length, 1e-4);
    }
    // Bores for the prototype's gravity margins, with its rod/bore ratios.
    let probe = 0.1;
    for (i, c) in s.cylinders.iter_mut().enumerate() {
        let ratio = p.cylinders[i].rod_diameter / p.cylinders[i].bore;
        c.bore = probe;
        c.rod_diameter = ratio * probe;
    }
    let probed = LoadedSpec { spec: s.clone(), ..target.clone() };
    let (margins, _) = checks::check(&probed);
    for i in 0..3 {
        let want = proto_margins.gravity[i].ratio();
        let have = margins.gravity[i].ratio();
        let ratio = p.cylinders[i].rod_diameter / p.cylinders[i].bore;
        let bore = if have.is_finite() && want.is_finite() && have > 0.0 {
            probe * (want / have).sqrt()
        } else {
            p.cylinders[i].bore * lambda
        };
        let c = &mut s.cylinders[i];
        c.bore = ceil_to(bore.max(0.02), 1e-3);
        c.rod_diameter = (ratio * c.bore * 1e3).round() / 1e3;
        notes.gravity_ratio[i] = want;
    }
    // Equivalent moving masses at the middle of the joint box.
    let model = ReferenceModel::new(&s);
    let q = nalgebra::Vector3::from(std::array::from_fn::<f64, 3, _>(|i| {
        0.5 * (s.linkage.joints[i].lower + s.linkage.joints[i].upper)
    }));
    notes.moving_mass_pose = [q[0], q[1], q[2]];
    let d = model.inertia_matrix(&q);
    let arms = model.moment_arms(&q);
    for i in 0..3 {
        let m = d[(i, i)] / (arms[i] * arms[i]);
        if !(m.is_finite() && m > 0.0) {
            return Err(format!(
                "the {} cylinder has no moment arm at the middle of the joint ranges",
                ["boom", "arm", "bucket"][i]
            ));
        }
        s.cylinders[i].moving_mass = round_sig(m);
    }
    // Hoses, friction and valves by similarity.
    for i in 0..3 {
        let (pcyl, c) = (&p.cylinders[i], &mut s.cylinders[i]);
        let area = c.head_area() / pcyl.head_area();
        c.hose_volume = round_sig(pcyl.hose_volume * lambda.powi(3));
        c.friction.coulomb = round_sig(pcyl.friction.coulomb * area);
        c.friction.breakaway = round_sig(pcyl.friction.breakaway * area);
        c.friction.viscous = round_sig(pcyl.friction.viscous * area / lambda.sqrt());
        c.friction.breakaway_velocity = pcyl.friction.breakaway_velocity;
        c.load_pin = pcyl.load_pin;
        c.valve = pcyl.valve.clone();
        let flow = pcyl
            .valve
            .rating
            .as_ref()
            .map_or(pcyl.valve.flow_gain * pcyl.valve.voltage_max * (35e5f64).sqrt(), |r| r.flow);
        let flow = (flow * area * lambda.sqrt() * 60_000.0).round().max(1.0) / 60_000.0;
        let (drop, volts) =
            pcyl.valve.rating.as_ref().map_or((35e5, pcyl.valve.voltage_max), |r| (r.pressure_drop, r.voltage));
        c.valve.rating = Some(excavator_spec::ir::ValveRating { flow, pressure_drop: drop, voltage: volts });
        c.valve.flow_gain = flow / (volts * drop.sqrt());
    }
    s.hydraulics = p.hydraulics.clone();
    s.linkage.bucket = p.linkage.bucket.as_ref().map(|b| excavator_spec::ir::Bucket {
        width: round_sig(b.width * lambda),
        capacity: round_sig(b.capacity * lambda.powi(3)),
    });
    // Gains: the prototype's closed-loop dynamics, every frequency × f, masses × μ.
    let pg = &p.controller;
    let mut g = pg.clone();
    for k in 0..3 {
        let m = if k == 2 { mu * lambda * lambda } else { mu };
        g.impedance.mass[k][k] = round_sig(pg.impedance.mass[k][k] * m);
        g.impedance.damping[k][k] = round_sig(pg.impedance.damping[k][k] * m * f);
        g.impedance.stiffness[k][k] = round_sig(pg.impedance.stiffness[k][k] * m * f * f);
        g.impedance.switching_gain[k] = round_sig(pg.impedance.switching_gain[k] * m);
        g.impedance.tuning_gain_max[k] = round_sig(pg.impedance.tuning_gain_max[k] * m * f);
        g.impedance.tuning_width[k] = round_sig(pg.impedance.tuning_width[k] * if k == 2 { f } else { lambda * f });
    }
    g.hydraulic.c1 = round_sig(pg.hydraulic.c1 * f * f);
    g.hydraulic.c2 = round_sig(pg.hydraulic.c2 * f);
    g.observer.l1 = round_sig(pg.observer.l1 * f);
    g.observer.l2 = round_sig(pg.observer.l2 * f * f);
    g.observer.mu = round_sig(pg.observer.mu * lambda * f);
    g.observer.gamma_e = round_sig(pg.observer.gamma_e * lambda);
    g.position.natural_frequency = round_sig(pg.position.natural_frequency * f);
    g.hybrid.contact_threshold = round_sig(pg.hybrid.contact_threshold * mu);
    g.hybrid.release_threshold = round_sig(pg.hybrid.release_threshold * mu);
    g.hybrid.force_integral_gain = round_sig(pg.hybrid.force_integral_gain * f);
    g.hybrid.force_damping = g.impedance.damping[1][1];
    s.controller = g;
    Ok(Values { lambda, mu, f, spec: s, notes })
}

/// A length in mm to 0.1 mm.
fn mm(x: f64) -> String {
    format!("{} mm", (x * 1e4).round() / 10.0)
}

/// A number to 4 significant digits, in Rust's shortest form.
fn n4(x: f64) -> String {
    format!("{}", round_sig(x))
}

/// A pin position, m, to 0.1 mm.
fn at(p: Vec2) -> String {
    format!("[{} m, {} m]", (p[0] * 1e4).round() / 1e4, (p[1] * 1e4).round() / 1e4)
}

/// How the linkage section is written.
enum LinkageText<'a> {
    /// `urdf:` with the joints and tip chosen from it, and the sidecar entries that replace
    /// its placeholders.
    Urdf { file: String, source: &'a UrdfSource, overrides: Box<Overrides> },
    /// The prototype's own linkage section, verbatim.
    Yaml(&'a str),
}

/// The whole spec. `v.spec` holds the numbers; `body` the link names pins refer to.
fn render(name: &str, from: &str, linkage: &LinkageText, v: &Values, body: &[String; 4]) -> String {
    let s = &v.spec;
    let mut o = String::new();
    let ph = "PLACEHOLDER";
    let _ = writeln!(o, "# {name}: a machine spec scaffolded by `excavator new {name}{from}`.");
    let _ = writeln!(o, "#");
    match linkage {
        LinkageText::Urdf { file, source, .. } => {
            let _ = writeln!(
                o,
                "# The linkage is the URDF's: {file}, a copy of {}. Its joints (the boom, arm",
                source.display
            );
            let _ =
                writeln!(o, "# and bucket are the first chain of three revolute joints about ±y; the tip is a link");
            let _ = writeln!(o, "# fixed to the bucket link):");
            for line in &source.listing {
                let _ = writeln!(o, "#   {line}");
            }
        }
        LinkageText::Yaml(_) => {
            let _ = writeln!(
                o,
                "# The linkage is the PC05's (machine-specs/pc05.yaml), a {ph} like everything else: replace"
            );
            let _ =
                writeln!(o, "# it with your machine's joints, masses and inertias, or start again from a URDF with");
            let _ = writeln!(o, "# `excavator new <name> --urdf FILE`.");
        }
    }
    let text = format!(
        "#
# Every value marked {ph} is not your machine's: it is the built-in PC05's (the paper's
# machine, machine-specs/pc05.yaml) fitted to this linkage, so that the spec passes
# `excavator check` and the controller closes the loop in `excavator simulate` from the
# start. Replace each with your machine's value (datasheets, drawings, measurements) and run
# `excavator check machine-specs/{name}.yaml` after each change: it names every rule a value
# breaks and prints the margins. docs/conventions.md defines the frames, angles and signs.
#
# How the placeholders were made:
#   λ = {lambda} = reach {reach} m / the PC05's {preach} m (reach: boom + arm + bucket pin-to-tip lengths);
#   μ = {mu} = link masses {mass} kg / the PC05's {pmass} kg;
#   f = 1/√λ = {f}: dynamic (Froude) similarity, gravity-driven motion runs √λ times slower.
#   Cylinder pins: the PC05's, scaled by the boom length (boom cylinder) or the arm length (arm
#   and bucket cylinders, the four-bar), and turned about their joint by the difference between
#   the middle of this joint range and of the PC05's (boom {t0} deg, arm {t1} deg, bucket {t2} deg).
#   Strokes and retracted lengths: the pin-to-pin lengths over each joint's range, {spare} % of
#   the change spare at either end. Bores: each cylinder's gravity margin equal to the PC05's
#   (A·P_S over the largest static force; boom {g0}, arm {g1}, bucket {g2}), the PC05's rod/bore
#   ratios. Moving masses: D_ii/(∂l/∂θ_i)² at the middle of the joint ranges
#   ({q0}, {q1}, {q2}) deg. Hoses × λ³; friction × the head-area ratio (viscous also / √λ);
#   valves: the PC05's rated flow × head-area ratio × √λ (its piston speeds × √λ).
#   Gains: the PC05's closed-loop dynamics with every frequency × f: target impedance M_t × μ
#   (× μλ² on θ_O4), B_t × μf, K_t × μf² (ω_n × f, ζ kept); K_max × μf, δ × λf (× f on θ_O4);
#   surface poles × f; observer poles × f, μ × λf, γ_e × λ; baselines alike.
#   CAN: the PC05's layout, with ranges for this machine's forces, strokes and pressures.
",
        lambda = n4(v.lambda),
        reach = n4(Chords::of(s).reach()),
        preach = n4(Chords::of(s).reach() / v.lambda),
        mu = n4(v.mu),
        mass = n4(s.linkage.links.iter().map(|l| l.mass).sum::<f64>()),
        pmass = n4(s.linkage.links.iter().map(|l| l.mass).sum::<f64>() / v.mu),
        f = n4(v.f),
        t0 = n4(v.notes.turn_deg[0]),
        t1 = n4(v.notes.turn_deg[1]),
        t2 = n4(v.notes.turn_deg[2]),
        spare = STROKE_SPARE * 100.0,
        g0 = n4(v.notes.gravity_ratio[0]),
        g1 = n4(v.notes.gravity_ratio[1]),
        g2 = n4(v.notes.gravity_ratio[2]),
        q0 = n4(v.notes.moving_mass_pose[0].to_degrees()),
        q1 = n4(v.notes.moving_mass_pose[1].to_degrees()),
        q2 = n4(v.notes.moving_mass_pose[2].to_degrees()),
    );
    o.push_str(&text);
    let description = format!(
        "{name}, scaffolded by excavator new{from}: placeholder cylinders, hydraulics and gains (the PC05's, scaled by λ = {})",
        n4(v.lambda)
    );
    let _ = write!(
        o,
        "\nmachine:\n  name: {name}\n  description: {}\n  gravity: [0, 0, -9.81 m/s^2]\u{1}standard gravity, machine standing level\n\n",
        quoted(&description)
    );
    let bucket = s.linkage.bucket.as_ref();
    match linkage {
        LinkageText::Urdf { file, source, overrides } => {
            let j = &source.joints;
            let _ = writeln!(o, "linkage:");
            let _ = writeln!(o, "  urdf: {}", quoted(file));
            let _ = writeln!(
                o,
                "  joints: {{ boom: {}, arm: {}, bucket: {} }}",
                quoted(&j[0]),
                quoted(&j[1]),
                quoted(&j[2])
            );
            let _ = writeln!(o, "  tip_frame: {}", quoted(&source.tip));
            if let Some(b) = bucket {
                let _ = writeln!(o, "  bucket_width: {}\u{1}{ph}: the PC05's × λ", mm(b.width));
                let _ = writeln!(o, "  bucket_capacity: {} m^3\u{1}{ph}: the PC05's × λ³", n4(b.capacity));
            }
            render_overrides(&mut o, overrides);
        }
        LinkageText::Yaml(text) => {
            let _ = writeln!(o, "linkage:\u{1}{ph}: the PC05's linkage, comments and all");
            o.push_str(text);
            o.push('\n');
        }
    }
    let base_height = match linkage {
        LinkageText::Urdf { overrides, .. } => overrides.base_height.unwrap_or(0.0),
        LinkageText::Yaml(_) => 0.0,
    };
    let _ = writeln!(o, "\ncylinders:");
    for (i, c) in s.cylinders.iter().enumerate() {
        let key = ["boom", "arm", "bucket"][i];
        // Pins on the base are written in the URDF's base frame, `base_height` above the
        // model's (on the ground).
        let pin = |p: &Pin| {
            let z = if p.body == Body::Base { p.at[1] - base_height } else { p.at[1] };
            format!("{{ link: {}, at: {} }}", quoted(&body[p.body.index()]), at([p.at[0], z]))
        };
        let _ = writeln!(o, "  {key}:");
        match &c.linkage {
            CylinderLinkage::TwoPin { base, rod } => {
                let _ = writeln!(o, "    base_pin: {}\u{1}{ph}: the PC05's pin, scaled and turned (header)", pin(base));
                let _ = writeln!(o, "    rod_pin: {}\u{1}{ph}: as the base pin", pin(rod));
            }
            CylinderLinkage::FourBar(fb) => {
                let _ =
                    writeln!(o, "    base_pin: {}\u{1}{ph}: the PC05's pin, scaled and turned (header)", pin(&fb.base));
                let _ = writeln!(o, "    four_bar:");
                let _ = writeln!(o, "      h_link_pivot: {}\u{1}{ph}: as the base pin", pin(&fb.h_link_pivot));
                let _ = writeln!(
                    o,
                    "      h_link_length: {}\u{1}{ph}: the PC05's × the arm-length ratio",
                    mm(fb.h_link_length)
                );
                let _ = writeln!(o, "      bucket_link_pin: {}\u{1}{ph}: as the base pin", pin(&fb.bucket_link_pin));
                let _ =
                    writeln!(o, "      bucket_link_length: {}\u{1}{ph}: as h_link_length", mm(fb.bucket_link_length));
                let side = match fb.assembly {
                    excavator_spec::ir::Assembly::Left => "left",
                    excavator_spec::ir::Assembly::Right => "right",
                };
                let _ = writeln!(o, "      assembly: {side}\u{1}{ph}: the PC05's closure");
            }
        }
        let _ = writeln!(o, "    bore: {}\u{1}{ph}: the PC05's gravity margin (header)", mm(c.bore));
        let _ = writeln!(o, "    rod_diameter: {}\u{1}{ph}: the PC05's rod/bore ratio", mm(c.rod_diameter));
        let _ = writeln!(
            o,
            "    stroke: {}\u{1}{ph}: the pin-to-pin length change over the joint range, with spare",
            mm(c.stroke)
        );
        let _ = writeln!(
            o,
            "    retracted_length: {}\u{1}{ph}: the shortest pin-to-pin length over the range, less the spare",
            mm(c.retracted_length)
        );
        let _ = writeln!(o, "    hose_volume: {} L\u{1}{ph}: the PC05's × λ³", n4(c.hose_volume * 1e3));
        let _ = writeln!(
            o,
            "    moving_mass: {} kg\u{1}{ph}: D_ii/(∂l/∂θ_i)² at the middle of the ranges (header)",
            n4(c.moving_mass)
        );
        let _ = writeln!(o, "    friction:");
        let _ = writeln!(o, "      coulomb: {} N\u{1}{ph}: the PC05's × head-area ratio", n4(c.friction.coulomb));
        let _ =
            writeln!(o, "      viscous: {} N s/m\u{1}{ph}: the PC05's × head-area ratio / √λ", n4(c.friction.viscous));
        let _ = writeln!(o, "      breakaway: {} N\u{1}{ph}: as coulomb", n4(c.friction.breakaway));
        let _ = writeln!(o, "      breakaway_velocity: {} m/s\u{1}{ph}: the PC05's", n4(c.friction.breakaway_velocity));
        let _ = writeln!(o, "    load_pin: {}\u{1}{ph}: the PC05's (load pins at the rod eyes)", c.load_pin);
        render_valve(&mut o, "    valve:", &c.valve, "the PC05's rated flow × head-area ratio × √λ");
    }
    let h = &s.hydraulics;
    let bar = |p: f64| format!("{} bar", n4(p / 1e5));
    let _ = write!(
        o,
        "\nhydraulics:\u{1}{ph}: the PC05's (pressures do not scale)
  supply_pressure: {}
  tank_pressure: {}
  relief_pressure: {}
  bulk_modulus: {} GPa
  internal_leakage: {:e} m^3/(s Pa)
",
        bar(h.supply_pressure),
        bar(h.tank_pressure),
        bar(h.relief_pressure),
        n4(h.bulk_modulus / 1e9),
        round_sig(h.internal_leakage)
    );
    render_valve(&mut o, "  valve:", &s.cylinders[1].valve, "the default valve: the arm cylinder's");
    let c = &s.controller;
    let i = &c.impedance;
    let diag = |m: &[[f64; 3]; 3]| format!("[{}, {}, {}]", n4(m[0][0]), n4(m[1][1]), n4(m[2][2]));
    let three = |v: &[f64; 3]| format!("[{}, {}, {}]", n4(v[0]), n4(v[1]), n4(v[2]));
    let axes: Vec<&str> =
        ["x4", "z4", "theta_O4"].iter().zip(c.hybrid.force_axes).filter_map(|(a, on)| on.then_some(*a)).collect();
    let layer = match c.hydraulic.boundary_layer {
        excavator_spec::ir::BoundaryLayer::Sampled => "sampled".to_owned(),
        excavator_spec::ir::BoundaryLayer::Fixed(phi) => format!("{} m/s^2", n4(phi)),
    };
    let _ = write!(
        o,
        "
controller:\u{1}{ph}: the PC05's gains, scaled (header)
  sample_time: {} ms
  axis_sample_time: {} ms
  impedance:
    mass: {}\u{1}M_t, kg (x4, z4) and kg m^2 (θ_O4): × μ, × μλ² on θ_O4
    damping: {}\u{1}B_t: × μf
    stiffness: {}\u{1}K_t: × μf²
    switching_gain: {}
    tuning_gain_max: {}\u{1}× μf
    tuning_width: {}\u{1}× λf, × f on θ_O4
  hydraulic:
    surface: {{ c1: {}, c2: {} }}\u{1}poles × f
    switching_gain: {} V
    fuzzy_gain: {} V
    boundary_layer: {layer}
  observer:
    l1: {}\u{1}× f
    l2: {}\u{1}× f²
    mu: {} m/s\u{1}× λf
    gamma_e: {} m\u{1}× λ
  position:
    natural_frequency: {} rad/s\u{1}× f
    damping_ratio: {}
  hybrid:
    force_axes: [{}]
    contact_threshold: {} N\u{1}× μ
    release_threshold: {} N\u{1}× μ
    force_integral_gain: {} 1/s\u{1}× f
    force_damping: {} N s/m\u{1}B_t on z4
",
        n4(c.sample_time * 1e3),
        n4(c.axis_sample_time * 1e3),
        diag(&i.mass),
        diag(&i.damping),
        diag(&i.stiffness),
        three(&i.switching_gain),
        three(&i.tuning_gain_max),
        three(&i.tuning_width),
        n4(c.hydraulic.c1),
        n4(c.hydraulic.c2),
        n4(c.hydraulic.switching_gain),
        n4(c.hydraulic.fuzzy_gain),
        n4(c.observer.l1),
        n4(c.observer.l2),
        n4(c.observer.mu),
        n4(c.observer.gamma_e),
        n4(c.position.natural_frequency),
        n4(c.position.damping_ratio),
        axes.join(", "),
        n4(c.hybrid.contact_threshold),
        n4(c.hybrid.release_threshold),
        n4(c.hybrid.force_integral_gain),
        n4(c.hybrid.force_damping),
    );
    render_can(&mut o, s);
    align(&o)
}

/// Lines written `text\u{1}comment` as `text`, padded to a column, `# comment`.
fn align(text: &str) -> String {
    let mut out = String::with_capacity(text.len() + 1024);
    for line in text.split_inclusive('\n') {
        match line.split_once('\u{1}') {
            Some((value, comment)) => {
                let width = value.chars().count();
                out.push_str(value);
                out.push_str(&" ".repeat(if width < COMMENT_COLUMN { COMMENT_COLUMN - width } else { 2 }));
                out.push_str("# ");
                out.push_str(comment);
            }
            None => out.push_str(line),
        }
    }
    out
}

fn render_valve(o: &mut String, header: &str, v: &excavator_spec::ir::Valve, how: &str) {
    let pad = " ".repeat(header.len() - header.trim_start().len() + 2);
    let _ = writeln!(o, "{header}\u{1}PLACEHOLDER: {how}");
    match &v.rating {
        Some(r) => {
            let _ = writeln!(o, "{pad}rated_flow: {} L/min", n4(r.flow * 60_000.0));
            let _ = writeln!(o, "{pad}rated_pressure_drop: {} bar", n4(r.pressure_drop / 1e5));
            let _ = writeln!(o, "{pad}rated_voltage: {} V", n4(r.voltage));
        }
        None => {
            let _ = writeln!(o, "{pad}flow_gain: {} m^3/(s V Pa^0.5)", v.flow_gain);
        }
    }
    let _ = writeln!(o, "{pad}voltage_range: [{} V, {} V]", n4(v.voltage_min), n4(v.voltage_max));
    if let Some(t) = v.spool_time_constant {
        let _ = writeln!(o, "{pad}spool_time_constant: {} ms", n4(t * 1e3));
    }
}

/// The PC05's CAN layout with ranges for this machine: forces up to A1 at the relief
/// pressure, positions over the longest stroke, pressures above the relief pressure.
fn render_can(o: &mut String, s: &MachineSpec) {
    let relief = s.hydraulics.relief_pressure;
    let force = nice_up(1.1 * s.cylinders.iter().map(|c| c.head_area() * relief).fold(0.0, f64::max));
    let force_scale = nice_up(force / 32_000.0);
    let stroke = nice_up(1.2 * s.cylinders.iter().map(|c| c.stroke).fold(0.0, f64::max));
    let stroke_scale = nice_up(stroke / 65_000.0);
    let pressure = nice_up(1.2 * relief / 1e5);
    let pressure_scale = nice_up(pressure / 65_000.0);
    let angle = if s.linkage.joints.iter().any(|j| j.lower.abs() > 3.0 || j.upper.abs() > 3.0) { 3.2 } else { 3.0 };
    let kn = |f: f64| format!("{} kN", n4(f / 1e3));
    let _ = write!(
        o,
        "
can:\u{1}PLACEHOLDER: the PC05's layout; your machine's bus decides
  bitrate: 250 kbit/s
  # Ranges: ±{} covers A1 at the relief pressure on the largest cylinder; positions 0-{} m the longest stroke.
  messages:
",
        kn(force),
        n4(stroke)
    );
    let signal = |name: &str, carries: &str, start: u32, signed: bool, scale: &str, range: &str| {
        format!(
            "        - {{ name: {name}, carries: {carries}, start_bit: {start}, length: 16, byte_order: little_endian, signed: {signed}, scale: {scale}, range: {range} }}\n"
        )
    };
    let force_range = format!("[-{}, {}]", kn(force), kn(force));
    let force_scale = format!("{} N", n4(force_scale));
    let pressure_range = format!("[0 bar, {} bar]", n4(pressure));
    let pressure_scale = format!("{} bar", n4(pressure_scale));
    let message = |o: &mut String, name: &str, id: u32, length: u32, cycle: &str, direction: &str| {
        let _ = write!(
            o,
            "    - name: {name}\n      id: 0x{id:03x}\n      length: {length}\n      cycle_time: {cycle}\n      direction: {direction}\n      signals:\n"
        );
    };
    for (k, axis) in ["boom", "arm", "bucket"].iter().enumerate() {
        message(o, &format!("{axis}_status"), 0x181 + k as u32, 8, "10 ms", "sensor");
        o.push_str(&signal(
            &format!("{axis}_angle"),
            &format!("joint_angle.{axis}"),
            0,
            true,
            "0.0001 rad",
            &format!("[-{angle} rad, {angle} rad]"),
        ));
        o.push_str(&signal(
            &format!("{axis}_ram_force"),
            &format!("ram_force.{axis}"),
            16,
            true,
            &force_scale,
            &force_range,
        ));
        o.push_str(&signal(
            &format!("{axis}_piston_velocity"),
            &format!("piston_velocity.{axis}"),
            32,
            true,
            "0.0001 m/s",
            "[-3 m/s, 3 m/s]",
        ));
        o.push_str(&signal(
            &format!("{axis}_head_pressure"),
            &format!("head_pressure.{axis}"),
            48,
            false,
            &pressure_scale,
            &pressure_range,
        ));
    }
    message(o, "rod_pressures", 0x184, 8, "10 ms", "sensor");
    for (k, axis) in ["boom", "arm", "bucket"].iter().enumerate() {
        o.push_str(&signal(
            &format!("{axis}_rod_pressure"),
            &format!("rod_pressure.{axis}"),
            16 * k as u32,
            false,
            &pressure_scale,
            &pressure_range,
        ));
    }
    o.push_str(&signal("supply", "supply_pressure", 48, false, &pressure_scale, &pressure_range));
    message(o, "axis_command", 0x200, 1, "10 ms", "command");
    o.push_str(
        "        - { name: enable, carries: axis_enable, start_bit: 0, length: 1, byte_order: little_endian, signed: false, scale: 1, range: [0, 1] }\n",
    );
    for (k, axis) in ["boom", "arm", "bucket"].iter().enumerate() {
        message(o, &format!("{axis}_setpoint"), 0x201 + k as u32, 8, "10 ms", "command");
        o.push_str(&signal(
            &format!("{axis}_position_setpoint"),
            &format!("position_setpoint.{axis}"),
            0,
            false,
            &format!("{} m", n4(stroke_scale)),
            &format!("[0 m, {} m]", n4(stroke)),
        ));
        o.push_str(&signal(
            &format!("{axis}_velocity_setpoint"),
            &format!("velocity_setpoint.{axis}"),
            16,
            true,
            "0.0001 m/s",
            "[-3 m/s, 3 m/s]",
        ));
        o.push_str(&signal(
            &format!("{axis}_acceleration_setpoint"),
            &format!("acceleration_setpoint.{axis}"),
            32,
            true,
            "0.001 m/s^2",
            "[-30 m/s^2, 30 m/s^2]",
        ));
        o.push_str(&signal(
            &format!("{axis}_force_setpoint"),
            &format!("force_setpoint.{axis}"),
            48,
            true,
            &force_scale,
            &force_range,
        ));
    }
    message(o, "emergency_stop", 0x080, 1, "100 ms", "sensor");
    o.push_str(
        "        - { name: stop, carries: emergency_stop, start_bit: 0, length: 1, byte_order: little_endian, signed: false, scale: 1, range: [0, 1] }\n",
    );
}

/// The prototype's linkage section as written in its spec (between `linkage:` and
/// `cylinders:`).
fn yaml_linkage(proto_text: &str) -> Option<&str> {
    let start = proto_text.find("\nlinkage:\n")? + "\nlinkage:\n".len();
    let end = proto_text.find("\ncylinders:\n")?;
    Some(proto_text[start..end].trim_end_matches('\n'))
}

/// Loads a spec text as `machine-specs/<name>.yaml` of `root`, with the URDF beside it in
/// memory; diagnostics against the URDF copy name the user's file instead.
fn load(root: &Path, name: &str, text: &str, urdf: Option<&UrdfSource>) -> Result<LoadedSpec, Diagnostics> {
    let display = format!("machine-specs/{name}.yaml");
    let source = SourceFile::in_memory(display.clone(), root.join(&display), text);
    let companions: Vec<SourceFile> = urdf
        .iter()
        .map(|u| {
            SourceFile::in_memory(u.display.clone(), root.join(format!("machine-specs/{name}.urdf")), u.text.clone())
        })
        .collect();
    excavator_spec::load_source_with(source, &companions).map_err(|d| rename(d, name, urdf))
}

fn rename(d: Diagnostics, name: &str, urdf: Option<&UrdfSource>) -> Diagnostics {
    let copy = format!("machine-specs/{name}.urdf");
    let mut out = Diagnostics::new();
    for mut x in d {
        if let Some(u) = urdf
            && x.file == copy
        {
            x.file.clone_from(&u.display);
        }
        out.push(x);
    }
    out
}

fn scaffold(name: &str, root: &Path, urdf: Option<&UrdfSource>) -> Result<Scaffold, Failure> {
    let pc05 = crate::machines::find("pc05")?;
    let proto = pc05.load().map_err(|d| Failure::Internal(format!("the built-in PC05 does not load: {d}")))?;
    let proto_margins = checks::validate(&proto)
        .map_err(|d| Failure::Internal(format!("the built-in PC05 does not pass the check: {d}")))?;
    let proto_linkage =
        yaml_linkage(pc05.spec_text).ok_or_else(|| Failure::Internal("the PC05 spec has no linkage section".into()))?;
    let (linkage, body, from) = match urdf {
        Some(u) => (
            LinkageText::Urdf {
                file: format!("{name}.urdf"),
                source: u,
                overrides: Box::new(u.overrides(&proto.spec)),
            },
            u.links.clone(),
            format!(" --urdf {}", u.display),
        ),
        None => (LinkageText::Yaml(proto_linkage), proto.spec.linkage.body_names.clone(), String::new()),
    };
    // Pass 1: the new linkage with the prototype's everything else, to read the linkage.
    let unscaled = Values { lambda: 1.0, mu: 1.0, f: 1.0, spec: proto.spec.clone(), notes: Notes::default() };
    let first = render(name, &from, &linkage, &unscaled, &body);
    let target = load(root, name, &first, urdf).map_err(|d| match urdf {
        Some(u) => Failure::Usage(format!("{}: the URDF cannot be the machine's linkage:\n{d}", u.display)),
        None => Failure::Internal(format!("the scaffold of the PC05's linkage does not load:\n{d}")),
    })?;
    let values =
        design(&proto, &proto_margins, &target).map_err(|m| fit_failure(name, m, &proto.spec, &target.spec, urdf))?;
    let text = render(name, &from, &linkage, &values, &body);
    let loaded = load(root, name, &text, urdf)
        .map_err(|d| Failure::Internal(format!("the scaffold does not load (a bug of excavator new):\n{d}")))?;
    if let Err(d) = checks::validate(&loaded) {
        return Err(fit_failure(name, d.to_string(), &proto.spec, &loaded.spec, urdf));
    }
    let literal = format!("../../machine-specs/{name}.yaml");
    let type_name =
        excavator_emit::type_name(&loaded).map_err(|d| Failure::Usage(format!("bad machine name {name:?}: {d}")))?;
    let code = excavator_emit::emit(&loaded, &literal)
        .map_err(|d| Failure::Usage(format!("the scaffold does not compile:\n{d}")))?;
    let expanded = excavator_emit::pretty(&code, &literal)
        .map_err(|e| Failure::Internal(format!("the expansion does not parse: {e}")))?;
    // The simulator's dig task must fit, or the machine corpus test will say so.
    let model = ReferenceModel::new(&loaded.spec);
    let reach = Chords::of(&loaded.spec).reach();
    let shape = excavator_sim::tasks::Shape::of(&loaded.spec, reach);
    let warning = excavator_sim::tasks::plan("dig", &model, shape, nalgebra::Vector3::zeros()).err().map(|e| {
        format!(
            "{e}; the simulator digs at z = 0 of the base frame, which must be the ground (docs/conventions.md), so `excavator simulate` and the machine corpus test will fail until linkage.base_height in the sidecar says how high the URDF's base frame is above the ground"
        )
    });
    let linkage_summary = match urdf {
        Some(u) => format!(
            "the linkage from {name}.urdf (boom {}, arm {}, bucket {}, tip {}), everything else a placeholder",
            u.joints[0], u.joints[1], u.joints[2], u.tip
        ),
        None => "the PC05's linkage and everything else as placeholders".to_owned(),
    };
    Ok(Scaffold {
        spec: text,
        expanded,
        type_name: type_name.to_string(),
        linkage_summary,
        scaling: format!("λ = {}, μ = {}", n4(values.lambda), n4(values.mu)),
        warning,
        ignored: loaded.warnings.iter().map(ToString::to_string).collect(),
    })
}

/// The error for a linkage the prototype's cylinders cannot be fitted to.
fn fit_failure(
    name: &str,
    problems: String,
    proto: &MachineSpec,
    target: &MachineSpec,
    urdf: Option<&UrdfSource>,
) -> Failure {
    let (p, t) = (Chords::of(proto), Chords::of(target));
    let mut wide = String::new();
    for (i, joint) in ["boom", "arm", "bucket"].iter().enumerate() {
        if t.width(i) > p.width(i) * 1.05 {
            let _ = write!(
                wide,
                "\n  the {joint} joint's range is {:.1} deg wide, the PC05's {:.1} deg",
                t.width(i).to_degrees(),
                p.width(i).to_degrees()
            );
        }
    }
    let source = urdf.map_or("the linkage".to_owned(), |u| u.display.clone());
    Failure::Usage(format!(
        "{source}: the placeholder cylinders (the PC05's, fitted to each joint's range) do not fit this linkage, so nothing was written (the lines are those of the machine-specs/{name}.yaml it would have written):\n{}{}{}",
        problems.trim_end(),
        if wide.is_empty() { "" } else { "\nlikely because" },
        if wide.is_empty() {
            "\nnarrow the joint limits, or write the spec's cylinders yourself (machine-specs/mini.yaml is a URDF sidecar to start from)".to_owned()
        } else {
            format!(
                "{wide}\nnarrow those joint limits in the URDF to what the cylinders allow, or write the cylinders yourself (machine-specs/mini.yaml is a URDF sidecar to start from)"
            )
        }
    ))
}

/// The generated crate's files (besides `expanded.rs`): the pattern of `generated/mini`.
pub fn crate_files(name: &str, type_name: &str) -> Vec<(&'static str, String)> {
    let fill = |t: &str| t.replace("{name}", name).replace("{Type}", type_name);
    vec![
        ("Cargo.toml", fill(CARGO_TOML)),
        ("src/lib.rs", fill(LIB_RS)),
        ("tests/expansion.rs", fill(EXPANSION_RS)),
        ("tests/allocations.rs", fill(ALLOCATIONS_RS)),
    ]
}

const CARGO_TOML: &str = r#"[package]
name = "{name}"
description = "The machine of machine-specs/{name}.yaml, compiled by excavator::machine!."
version.workspace = true
edition.workspace = true
rust-version.workspace = true
license.workspace = true
repository.workspace = true
authors.workspace = true
publish = false

[dependencies]
excavator.workspace = true
nalgebra.workspace = true

[dev-dependencies]
# The generated self-tests (excavator_tests::self_tests), the expansion snapshot and the
# allocation tests.
excavator-tests = { path = "../../tests" }

[lints]
workspace = true
"#;

const LIB_RS: &str = r#"//! The machine of `machine-specs/{name}.yaml` ({Type}): its kinematics, dynamics, cylinder
//! maps, hydraulics and CAN codec, generated at build time. `expanded.rs` beside this
//! crate's manifest is the expansion, for reading; `{Type}::DESCRIPTION` says what it is.

#![no_std]

excavator::machine!("../../machine-specs/{name}.yaml");
"#;

const EXPANSION_RS: &str = r#"//! `expanded.rs` is the macro's expansion of this crate's spec: reviewers read the generated
//! code there, so it must not go stale. `UPDATE_SNAPSHOTS=1` rewrites it.

/// The literal `src/lib.rs` gives the macro.
const SPEC: &str = "../../machine-specs/{name}.yaml";

#[test]
fn the_checked_in_expansion_is_current() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    excavator_tests::generated::check_expansion(dir, SPEC).unwrap_or_else(|e| panic!("{e}"));
}
"#;

const ALLOCATIONS_RS: &str = r#"//! Nothing this crate exports allocates — the generated functions (on good input and on the
//! error paths), the CAN codec and the controllers — under a counting global allocator; the
//! tests are `excavator_tests::generated_allocation_tests!`, the same for every machine.

excavator_tests::generated_allocation_tests! { {name}, {Type} }
"#;

#[cfg(test)]
mod tests {
    use super::*;

    fn repository() -> PathBuf {
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
    }

    fn pc05() -> LoadedSpec {
        crate::machines::find("pc05")
            .and_then(|b| b.load().map_err(Failure::Invalid))
            .unwrap_or_else(|_| panic!("pc05"))
    }

    fn close(a: Vec2, b: Vec2) -> bool {
        (a[0] - b[0]).abs() < 1e-9 && (a[1] - b[1]).abs() < 1e-9
    }

    fn same_pins(a: &CylinderLinkage, b: &CylinderLinkage) -> bool {
        match (a, b) {
            (CylinderLinkage::TwoPin { base: a0, rod: a1 }, CylinderLinkage::TwoPin { base: b0, rod: b1 }) => {
                a0.body == b0.body && a1.body == b1.body && close(a0.at, b0.at) && close(a1.at, b1.at)
            }
            (CylinderLinkage::FourBar(a), CylinderLinkage::FourBar(b)) => {
                close(a.base.at, b.base.at)
                    && close(a.h_link_pivot.at, b.h_link_pivot.at)
                    && close(a.bucket_link_pin.at, b.bucket_link_pin.at)
                    && (a.h_link_length - b.h_link_length).abs() < 1e-12
                    && (a.bucket_link_length - b.bucket_link_length).abs() < 1e-12
                    && a.assembly == b.assembly
            }
            _ => false,
        }
    }

    #[test]
    fn the_crate_templates_are_the_checked_in_crates() {
        for (name, type_name) in [("mini", "Mini"), ("large", "Large")] {
            for (path, text) in crate_files(name, type_name) {
                let file = repository().join("generated").join(name).join(path);
                let actual = std::fs::read_to_string(&file).unwrap_or_else(|e| panic!("{}: {e}", file.display()));
                assert_eq!(text, actual, "{} is not what `excavator new {name}` writes", file.display());
            }
        }
    }

    /// `cargo fmt --check` passes on a scaffolded crate whatever its name (import order, line
    /// lengths): checked with the repository's rustfmt settings, as CI checks the workspace.
    #[test]
    fn the_crate_templates_are_formatted_for_any_name() {
        let dir = std::env::temp_dir().join(format!("excavator-new-fmt-{}", std::process::id()));
        for name in ["aardvark", "excavator_z", "zebra", "a_long_machine_name_for_the_line_lengths_of_the_template"] {
            let type_name = excavator_emit::names::upper_camel_case(name);
            for (path, text) in crate_files(name, &type_name).into_iter().filter(|(p, _)| p.ends_with(".rs")) {
                let file = dir.join(name).join(path);
                std::fs::create_dir_all(file.parent().unwrap_or(&dir)).unwrap_or_else(|e| panic!("{e}"));
                std::fs::write(&file, text).unwrap_or_else(|e| panic!("{e}"));
                let o = std::process::Command::new("rustfmt")
                    .args(["--check", "--edition", "2024", "--config-path"])
                    .arg(repository().join("rustfmt.toml"))
                    .arg(&file)
                    .output()
                    .unwrap_or_else(|e| panic!("cannot run rustfmt (CI runs cargo fmt, so it is installed): {e}"));
                assert!(o.status.success(), "{name}/{path} is not formatted:\n{}", String::from_utf8_lossy(&o.stdout));
            }
        }
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn fitted_to_its_own_linkage_the_pc05_keeps_its_pins() {
        let p = pc05();
        let pins = place_pins(&p.spec, &p.spec).unwrap_or_else(|e| panic!("{e}"));
        for i in 0..3 {
            assert!(same_pins(&pins[i], &p.spec.cylinders[i].linkage), "{i}: {:?}", pins[i]);
        }
    }

    /// The same machine described with the boom frame turned by ψ and the boom joint's axis
    /// reversed gets the same cylinders, written in its own frames.
    #[test]
    fn the_placement_does_not_depend_on_how_the_frames_are_chosen() {
        let p = pc05();
        let mut t = p.spec.clone();
        let psi = 0.4;
        let l = &mut t.linkage;
        let boom = l.joints[0].clone();
        l.joints[0].angle_offset = boom.angle_offset + psi;
        l.joints[0].axis_sign = -boom.axis_sign;
        (l.joints[0].lower, l.joints[0].upper) = (-boom.upper, -boom.lower);
        // Points fixed in the boom frame, in the turned frame's coordinates.
        l.joints[1].origin = rotate(l.joints[1].origin, -psi);
        l.links[0].centre_of_mass = rotate(l.links[0].centre_of_mass, -psi);
        l.joints[1].angle_offset -= psi;
        let pins = place_pins(&p.spec, &t).unwrap_or_else(|e| panic!("{e}"));
        let unturn =
            |pin: &Pin| Pin { body: pin.body, at: if pin.body == Body::Boom { rotate(pin.at, psi) } else { pin.at } };
        for i in 0..3 {
            let back = match &pins[i] {
                CylinderLinkage::TwoPin { base, rod } => {
                    CylinderLinkage::TwoPin { base: unturn(base), rod: unturn(rod) }
                }
                other => other.clone(),
            };
            assert!(same_pins(&back, &p.spec.cylinders[i].linkage), "{i}: {back:?}");
        }
    }

    /// A joint range moved by δ gets its cylinder turned by δ: over the new range the
    /// cylinder's lengths are the old ones.
    #[test]
    fn a_shifted_joint_range_turns_the_cylinder_with_it() {
        let p = pc05();
        let mut t = p.spec.clone();
        let delta = 0.3;
        for j in &mut t.linkage.joints {
            j.lower += delta;
            j.upper += delta;
        }
        let pins = place_pins(&p.spec, &t).unwrap_or_else(|e| panic!("{e}"));
        for i in 0..3 {
            let mut c = t.cylinders[i].clone();
            c.linkage = pins[i].clone();
            let new = excavator_model::cylinders::CylinderMap::new(&c, &t.linkage.joints[i]);
            let old = excavator_model::cylinders::CylinderMap::new(&p.spec.cylinders[i], &p.spec.linkage.joints[i]);
            let g = &p.spec.linkage.joints[i];
            for k in 0..=10 {
                let theta = g.lower + (g.upper - g.lower) * f64::from(k) / 10.0;
                let (a, b) = (new.length(theta + delta), old.length(theta));
                assert!((a - b).abs() < 1e-9, "{i} at {theta}: {a} against {b}");
            }
        }
    }

    #[test]
    fn the_design_of_the_pc05_is_close_to_the_pc05() {
        let p = pc05();
        let margins = checks::validate(&p).unwrap_or_else(|d| panic!("{d}"));
        let v = design(&p, &margins, &p).unwrap_or_else(|e| panic!("{e}"));
        assert!((v.lambda - 1.0).abs() < 1e-12 && (v.mu - 1.0).abs() < 1e-12);
        for (a, b) in v.spec.cylinders.iter().zip(&p.spec.cylinders) {
            // The PC05's bores were sized the same way; its strokes have 5 mm spare.
            assert!((a.bore - b.bore).abs() <= 1e-3, "bore {} against {}", a.bore, b.bore);
            assert!((a.stroke - b.stroke).abs() < 5e-3, "stroke {} against {}", a.stroke, b.stroke);
            assert!((a.valve.flow_gain - b.valve.flow_gain).abs() < 1e-3 * b.valve.flow_gain);
        }
        assert_eq!(v.spec.controller, p.spec.controller);
    }

    #[test]
    fn members_are_added_where_they_belong() {
        let multi = "[workspace]\nmembers = [\n    \"a\",\n    \"generated/pc05\",\n    \"tests\",\n]\n";
        assert_eq!(
            add_member(multi, "generated/x").as_deref(),
            Ok(
                "[workspace]\nmembers = [\n    \"a\",\n    \"generated/pc05\",\n    \"generated/x\",\n    \"tests\",\n]\n"
            )
        );
        let plain = "[workspace]\nmembers = [\n  \"a\",\n]\n";
        assert_eq!(
            add_member(plain, "generated/x").as_deref(),
            Ok("[workspace]\nmembers = [\n  \"a\",\n  \"generated/x\",\n]\n")
        );
        let one_line = "[workspace]\nmembers = [\"a\", \"b\"]\n";
        assert_eq!(
            add_member(one_line, "generated/x").as_deref(),
            Ok("[workspace]\nmembers = [\"a\", \"b\", \"generated/x\"]\n")
        );
        assert_eq!(
            add_member("[workspace]\nmembers = []\n", "g/x").as_deref(),
            Ok("[workspace]\nmembers = [\"g/x\"]\n")
        );
        assert!(add_member("[workspace]\n", "g/x").is_err());
        assert!(add_member("[workspace]\nmembers = [\n    \"a\"\n]\n", "g/x").is_err());
        assert_eq!(members(multi), Some(vec!["a".to_owned(), "generated/pc05".to_owned(), "tests".to_owned()]));
    }

    #[test]
    fn names_are_checked_before_anything_is_read() {
        let nowhere = Path::new("/nonexistent-excavator-workspace");
        let manifest = "[workspace]\nmembers = []\n\n[workspace.dependencies]\nexcavator-sim = { path = \"x\" }\nnalgebra = \"0.35\"\n";
        for bad in
            ["", "Digger", "1digger", "dig-ger", "dig ger", "type", "std", "nalgebra", "excavator_sim", &"a".repeat(65)]
        {
            assert!(
                matches!(check_name(bad, nowhere, manifest), Err(Failure::Usage(m)) if m.starts_with("bad machine name")),
                "{bad:?} passed"
            );
        }
        for good in ["digger", "pc05", "my_digger_2", "d"] {
            assert!(check_name(good, nowhere, manifest).is_ok(), "{good:?} failed");
        }
    }

    #[test]
    fn nice_numbers() {
        assert_eq!(nice_up(1.0), 1.0);
        assert_eq!(nice_up(1.1), 1.2);
        assert_eq!(nice_up(0.0031), 0.004);
        assert_eq!(nice_up(8.5e4), 1e5);
        assert_eq!(nice_up(f64::NAN), 1.0);
    }

    #[test]
    fn comments_line_up() {
        assert_eq!(align("a: 1\u{1}why\nb\n"), format!("a: 1{}# why\nb\n", " ".repeat(COMMENT_COLUMN - 4)));
        let long = "x".repeat(COMMENT_COLUMN + 3);
        assert_eq!(align(&format!("{long}\u{1}c")), format!("{long}  # c"));
    }

    #[test]
    fn the_chain_is_found_past_other_joints_and_the_tip_by_its_name() {
        let dir = std::env::temp_dir().join(format!("excavator-new-unit-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap_or_else(|e| panic!("{e}"));
        let mini =
            std::fs::read_to_string(repository().join("machine-specs/mini.urdf")).unwrap_or_else(|e| panic!("{e}"));
        // A swing joint about z in front of the boom, and a second link fixed to the bucket.
        let text = mini
            .replacen("<link name=\"base_link\"/>", "<link name=\"chassis\"/>\n  <link name=\"base_link\"/>\n  <link name=\"teeth\"/>", 1)
            .replacen(
                "<joint name=\"boom_joint\"",
                "<joint name=\"swing\" type=\"revolute\"><parent link=\"chassis\"/><child link=\"base_link\"/><axis xyz=\"0 0 1\"/><limit lower=\"-3\" upper=\"3\" effort=\"1\" velocity=\"1\"/></joint>\n  <joint name=\"boom_joint\"",
                1,
            )
            .replacen(
                "</robot>",
                "<joint name=\"teeth_joint\" type=\"fixed\"><origin xyz=\"0.9 0 0\"/><parent link=\"bucket_link\"/><child link=\"teeth\"/></joint>\n</robot>",
                1,
            );
        let path = dir.join("robot.urdf");
        std::fs::write(&path, text).unwrap_or_else(|e| panic!("{e}"));
        let u = read_urdf(&path).unwrap_or_else(|_| panic!("not read"));
        let _ = std::fs::remove_dir_all(&dir);
        assert_eq!(u.joints, ["boom_joint", "arm_joint", "bucket_joint"]);
        assert_eq!(u.links, ["base_link", "boom_link", "arm_link", "bucket_link"]);
        assert_eq!(u.tip, "bucket_tip");
        assert!(
            u.listing.iter().any(|l| l.starts_with("swing: revolute, chassis -> base_link, axis (0, 0, 1)")),
            "{:?}",
            u.listing
        );
        assert!(u.listing.iter().any(|l| l.ends_with("<- the boom joint")));
    }
}
