//! `excavator new <name> [--urdf FILE]` as a library: scaffolds a machine — its spec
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

use excavator_model::ReferenceModel;
use excavator_model::checks;
use excavator_spec::ir::MachineSpec;
use excavator_spec::{Diagnostics, LoadedSpec, SourceFile};

mod design;
mod overrides;
mod render;
mod templates;
pub mod text;
mod urdf;
mod workspace;

use crate::design::{Chords, Notes, Values, design};
use crate::render::{LinkageText, render, yaml_linkage};
use crate::templates::crate_files;
use crate::text::n4;
use crate::urdf::{UrdfSource, read_urdf};
use crate::workspace::{add_member, check_name, parse_manifest, read_text, workspace_root};

/// Why nothing was scaffolded.
#[derive(Debug)]
pub enum Failure {
    /// The request is wrong (the name, the URDF, where it was run): the user can fix it.
    Usage(String),
    /// A bug of the scaffolder, reported rather than a panic.
    Internal(String),
}

impl std::fmt::Display for Failure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Failure::Usage(m) | Failure::Internal(m) => f.write_str(m),
        }
    }
}

/// The prototype every placeholder is fitted from: the built-in PC05, the paper's machine.
const PC05_PATH: &str = "machine-specs/pc05.yaml";
const PC05_YAML: &str = include_str!("../../../machine-specs/pc05.yaml");

fn pc05() -> Result<LoadedSpec, Failure> {
    excavator_spec::load_source(SourceFile::in_memory(PC05_PATH, PC05_PATH, PC05_YAML))
        .map_err(|d| Failure::Internal(format!("the built-in PC05 does not load: {d}")))
}

/// A machine planned in memory: the files to create, and what to tell the user.
pub struct Plan {
    root: PathBuf,
    name: String,
    /// (path relative to the workspace root, text), the manifest last.
    files: Vec<(String, String)>,
    report: String,
    /// What the URDF says that the model ignores, with file:line, for stderr.
    pub warnings: Vec<String>,
}

/// `excavator new`: plans the machine `name` in the workspace at or above `cwd`, its linkage
/// from `urdf` or the PC05's. Nothing is written.
pub fn plan(cwd: &Path, name: &str, urdf: Option<&Path>) -> Result<Plan, Failure> {
    let root = workspace_root(cwd)?;
    let manifest = parse_manifest(&read_text(&root.join("Cargo.toml"), "Cargo.toml")?)?;
    check_name(name, &root, &manifest)?;
    let member = format!("generated/{name}");
    let manifest = add_member(&manifest, &member).map_err(|m| Failure::Usage(format!("Cargo.toml: {m}")))?;
    let source = urdf.map(read_urdf).transpose()?;
    let scaffold = scaffold(name, &root, source.as_ref())?;

    let mut files = vec![(format!("machine-specs/{name}.yaml"), scaffold.spec.clone())];
    if let Some(s) = &source {
        files.push((format!("machine-specs/{name}.urdf"), s.text.clone()));
    }
    for (path, text) in crate_files(name, &scaffold.type_name) {
        files.push((format!("{member}/{path}"), text));
    }
    files.push((format!("{member}/expanded.rs"), scaffold.expanded.clone()));
    files.push(("Cargo.toml".to_owned(), manifest));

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
    Ok(Plan { root, name: name.to_owned(), files, report: out, warnings: scaffold.ignored })
}

impl Plan {
    /// The machine's name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The workspace's root, which every file's path is relative to.
    pub fn root(&self) -> &Path {
        &self.root
    }

    /// Every file to write, `(path relative to the root, text)`, in the order to write
    /// them: the workspace manifest last, so that an interrupted write leaves no member
    /// without its crate. Writing is the caller's (the command line's safe writer).
    pub fn files(&self) -> impl Iterator<Item = (&str, &str)> {
        self.files.iter().map(|(p, t)| (p.as_str(), t.as_str()))
    }

    /// What to tell the user once every file is written.
    pub fn report(&self) -> &str {
        &self.report
    }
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
    let proto = pc05()?;
    let proto_margins = checks::validate(&proto)
        .map_err(|d| Failure::Internal(format!("the built-in PC05 does not pass the check: {d}")))?;
    let proto_linkage =
        yaml_linkage(PC05_YAML).ok_or_else(|| Failure::Internal("the PC05 spec has no linkage section".into()))?;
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

#[cfg(test)]
mod tests {
    use excavator_spec::ir::{Body, CylinderLinkage, Pin, Vec2};

    use super::*;
    use crate::design::*;
    use crate::render::*;
    use crate::text::*;
    use crate::workspace::*;

    fn repository() -> PathBuf {
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
    }

    /// Class 1 (readers) of issue 18: the workspace's Cargo.toml is read as a spec is, so a
    /// FIFO (which would block) or a link to /dev/zero (which never ends) is no workspace.
    #[cfg(unix)]
    #[test]
    fn readers_a_manifest_that_is_a_fifo_or_a_device_is_not_read() {
        let dir = std::env::temp_dir().join(format!("excavator-scaffold-manifest-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(dir.join("machine-specs")).unwrap_or_else(|e| panic!("{e}"));
        let manifest = dir.join("Cargo.toml");
        let fifo = std::process::Command::new("mkfifo").arg(&manifest).status().is_ok_and(|s| s.success());
        if fifo {
            let e = read_text(&manifest, "Cargo.toml").err().map(|f| f.to_string()).unwrap_or_default();
            assert!(e.contains("is not a regular file"), "{e}");
            assert!(workspace_root(&dir).is_err());
            let _ = std::fs::remove_file(&manifest);
        }
        std::os::unix::fs::symlink("/dev/zero", &manifest).unwrap_or_else(|e| panic!("{e}"));
        let e = read_text(&manifest, "Cargo.toml").err().map(|f| f.to_string()).unwrap_or_default();
        assert!(e.contains("is not a regular file"), "{e}");
        assert!(workspace_root(&dir).is_err());
        let _ = std::fs::remove_dir_all(&dir);
    }

    fn pc05() -> LoadedSpec {
        super::pc05().unwrap_or_else(|e| panic!("{e}"))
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

    fn doc(text: &str) -> toml_edit::DocumentMut {
        parse_manifest(text).unwrap_or_else(|e| panic!("{e}"))
    }

    #[test]
    fn members_are_added_where_they_belong() {
        let add = |text: &str, member: &str| add_member(&doc(text), member);
        let multi = "[workspace]\nmembers = [\n    \"a\",\n    \"generated/pc05\",\n    \"tests\",\n]\n";
        assert_eq!(
            add(multi, "generated/x").as_deref(),
            Ok(
                "[workspace]\nmembers = [\n    \"a\",\n    \"generated/pc05\",\n    \"generated/x\",\n    \"tests\",\n]\n"
            )
        );
        let plain = "[workspace]\nmembers = [\n  \"a\",\n]\n";
        assert_eq!(
            add(plain, "generated/x").as_deref(),
            Ok("[workspace]\nmembers = [\n  \"a\",\n  \"generated/x\",\n]\n")
        );
        let one_line = "[workspace]\nmembers = [\"a\", \"b\"]\n";
        assert_eq!(
            add(one_line, "generated/x").as_deref(),
            Ok("[workspace]\nmembers = [\"a\", \"b\", \"generated/x\"]\n")
        );
        assert_eq!(add("[workspace]\nmembers = []\n", "g/x").as_deref(), Ok("[workspace]\nmembers = [\"g/x\"]\n"));
        // Comments and the rest of the manifest are kept; no trailing comma is needed.
        let commented =
            "# the workspace\n[workspace]\nmembers = [\n    \"a\" # first\n]\n\n[profile.release]\ndebug = 1\n";
        let added = add(commented, "g/x").unwrap_or_else(|e| panic!("{e}"));
        assert!(added.starts_with("# the workspace\n[workspace]\n") && added.contains("# first"), "{added}");
        assert!(added.ends_with("[profile.release]\ndebug = 1\n"), "{added}");
        assert_eq!(members(&doc(&added)), Some(vec!["a".to_owned(), "g/x".to_owned()]));
        assert!(add("[workspace]\n", "g/x").is_err());
        assert_eq!(members(&doc(multi)), Some(vec!["a".to_owned(), "generated/pc05".to_owned(), "tests".to_owned()]));
        assert!(parse_manifest("[workspace\n").is_err());
    }

    #[test]
    fn names_are_checked_before_anything_is_read() {
        let nowhere = Path::new("/nonexistent-excavator-workspace");
        let manifest = &doc(
            "[workspace]\nmembers = []\n\n[workspace.dependencies]\nexcavator-sim = { path = \"x\" }\nnalgebra = \"0.35\"\n",
        );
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

    /// `excavator new` and `excavator check` (the validator, which `machine!` runs too)
    /// accept the same machine names; `new` refuses in addition only what the workspace
    /// already has.
    #[test]
    fn new_and_check_accept_the_same_machine_names() {
        let nowhere = Path::new("/nonexistent-excavator-workspace");
        let manifest = &doc("[workspace]\nmembers = []\n");
        let names = [
            "digger",
            "pc05",
            "d",
            "my_digger_2",
            "a_",
            "x__y",
            "self_test",
            "vectors",
            "Digger",
            "1digger",
            "dig-ger",
            "_digger",
            "type",
            "gen",
            "async",
            "std",
            "core",
            "test",
            "vector3",
            "matrix3",
            "machine",
            "controller",
            "position_controller",
            "self_tests",
            "hydraulics_functions",
            "result",
            "option",
            "some",
            "ok",
            "vec",
            "string",
            "box",
            "iterator",
            "future",
        ];
        let long = "a".repeat(65);
        for name in names.iter().copied().chain([long.as_str()]) {
            let text = PC05_YAML.replacen("  name: pc05\n", &format!("  name: {name}\n"), 1);
            let checked = excavator_spec::load_source(SourceFile::in_memory("x.yaml", "/nowhere/x.yaml", text));
            let check_ok = match &checked {
                Ok(_) => true,
                Err(d) => {
                    assert!(d.iter().all(|d| d.path == "machine.name"), "{name}: {d}");
                    false
                }
            };
            let new_ok = check_name(name, nowhere, manifest).is_ok();
            assert_eq!(check_ok, new_ok, "{name:?}: check {check_ok}, new {new_ok}");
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
        assert_eq!(
            align("a: 1\u{1}why\nb\n", COMMENT_COLUMN),
            format!("a: 1{}# why\nb\n", " ".repeat(COMMENT_COLUMN - 4))
        );
        let long = "x".repeat(COMMENT_COLUMN + 3);
        assert_eq!(align(&format!("{long}\u{1}c"), COMMENT_COLUMN), format!("{long}  # c"));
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
