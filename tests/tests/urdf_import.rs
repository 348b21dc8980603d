//! URDF import as new users meet it: the sidecar replaces what a URDF written by others gets
//! wrong (placeholder limits and inertias, a base frame off the ground) without editing the
//! URDF, and whatever the URDF says that the model ignores is a warning with its line.
//!
//! Each case is the PC05's URDF twin (`tests/corpus/urdf/`) with edits, loaded from memory,
//! against the PC05 itself.

use excavator_control::Machine;
use excavator_model::ReferenceModel;
use excavator_model::cylinders::CylinderMap;
use excavator_spec::{LoadedSpec, SourceFile};
use excavator_tests::{apply_edits, workspace_root};
use nalgebra::Vector3;

const DIR: &str = "/nonexistent-excavator-dir/corpus";

fn read(path: &str) -> String {
    let p = workspace_root().join(path);
    std::fs::read_to_string(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

/// The URDF twin with `urdf` edits to the URDF and `sidecar` edits to the YAML.
fn load(urdf: &[(&str, &str)], sidecar: &[(&str, &str)]) -> Result<LoadedSpec, String> {
    let yaml = apply_edits(&read("tests/corpus/urdf/pc05_urdf.yaml"), sidecar)?;
    let robot = apply_edits(&read("tests/corpus/urdf/pc05.urdf"), urdf)?;
    let source = SourceFile::in_memory("pc05_urdf.yaml", format!("{DIR}/pc05_urdf.yaml"), yaml);
    let companion = SourceFile::in_memory("pc05.urdf", format!("{DIR}/pc05.urdf"), robot);
    excavator_spec::load_source_with(source, &[companion]).map_err(|d| d.to_string())
}

fn pc05() -> LoadedSpec {
    let path = workspace_root().join("machine-specs/pc05.yaml");
    excavator_spec::load(&path, "pc05.yaml").unwrap_or_else(|d| panic!("{d}"))
}

const PLACEHOLDER_LIMITS: [(&str, &str); 3] = [
    ("lower=\"-0.452040\" upper=\"1.055924\"", "lower=\"-1e6\" upper=\"1e6\""),
    ("lower=\"-2.553417\" upper=\"-0.542797\"", "lower=\"-1e6\" upper=\"1e6\""),
    ("lower=\"-2.762856\" upper=\"0.715585\"", "lower=\"-1e6\" upper=\"1e6\""),
];

const SIDECAR_KEYS_AT: &str = "  tip_frame: bucket_tip\n";

#[test]
fn sidecar_limits_replace_placeholder_limits() {
    let reference = pc05();
    let limits: Vec<String> =
        reference.spec.linkage.joints.iter().map(|j| format!("[{:?} rad, {:?} rad]", j.lower, j.upper)).collect();
    let keys =
        format!("{SIDECAR_KEYS_AT}  limits: {{ boom: {}, arm: {}, bucket: {} }}\n", limits[0], limits[1], limits[2]);
    let loaded = load(&PLACEHOLDER_LIMITS, &[(SIDECAR_KEYS_AT, &keys)]).unwrap_or_else(|e| panic!("{e}"));
    for (a, b) in loaded.spec.linkage.joints.iter().zip(&reference.spec.linkage.joints) {
        assert_eq!((a.lower, a.upper), (b.lower, b.upper));
    }
}

/// The ranges `from_cylinder` end where each cylinder is `limit_margin` from an end of its
/// stroke, by the reference model's own cylinder maps, and are the PC05's (whose limits were
/// made the same way, 5 mm from the ends, and rounded inwards to 0.1 deg).
#[test]
fn ranges_from_the_cylinders_keep_the_margin_at_both_ends() {
    let keys = format!(
        "{SIDECAR_KEYS_AT}  limits: {{ boom: from_cylinder, arm: {{ from_cylinder: -90 deg }}, bucket: {{ from_cylinder: 0 deg }} }}\n  limit_margin: 5 mm\n"
    );
    let loaded = load(&PLACEHOLDER_LIMITS, &[(SIDECAR_KEYS_AT, &keys)]);
    // The boom's placeholder gives no hint, and its cylinder has two mirror-image ranges.
    let e = loaded.err().unwrap_or_default();
    assert!(e.contains("linkage.limits.boom: no range from the boom cylinder: it stays inside its stroke over"), "{e}");
    assert!(!e.contains("limits.arm") && !e.contains("limits.bucket"), "{e}");

    let keys = keys.replace("boom: from_cylinder", "boom: { from_cylinder: 0 deg }");
    let loaded = load(&PLACEHOLDER_LIMITS, &[(SIDECAR_KEYS_AT, &keys)]).unwrap_or_else(|e| panic!("{e}"));
    let reference = pc05();
    for (k, (joint, cylinder)) in loaded.spec.linkage.joints.iter().zip(&loaded.spec.cylinders).enumerate() {
        let map = CylinderMap::new(cylinder, joint);
        let strokes = [joint.lower, joint.upper].map(|q| map.length(q) - cylinder.retracted_length);
        let (short, long) = (strokes[0].min(strokes[1]), strokes[0].max(strokes[1]));
        // Rounded inwards by less than 0.1 mrad: a few µm at these moment arms.
        assert!((0.005..0.005 + 5e-5).contains(&short), "joint {k}: {short} m from the retracted end");
        assert!((cylinder.stroke - 0.005 - 5e-5..=cylinder.stroke - 0.005).contains(&long), "joint {k}: {long} m");
        let pc05 = &reference.spec.linkage.joints[k];
        assert!(
            (joint.lower - pc05.lower).abs() < 0.1f64.to_radians()
                && (joint.upper - pc05.upper).abs() < 0.1f64.to_radians(),
            "joint {k}: [{}, {}] against the PC05's [{}, {}]",
            joint.lower,
            joint.upper,
            pc05.lower,
            pc05.upper
        );
    }
    // The URDF's own limits, when they are not placeholders, pick the range without a hint.
    let bare =
        format!("{SIDECAR_KEYS_AT}  limits: {{ boom: from_cylinder, arm: from_cylinder, bucket: from_cylinder }}\n");
    let from_urdf = load(&[], &[(SIDECAR_KEYS_AT, &bare)]).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(from_urdf.spec.linkage.joints, loaded.spec.linkage.joints);
}

/// A URDF whose base frame sits at the boom foot, 0.8616 m above the ground: with
/// `base_height` the model is the PC05's, pose for pose.
#[test]
fn base_height_places_the_ground() {
    let urdf = [("<origin xyz=\"0.25 0 0.8616\" rpy=\"0 0 0\"/>", "<origin xyz=\"0.25 0 0\" rpy=\"0 0 0\"/>")];
    let refused = load(&urdf, &[]).err().unwrap_or_default();
    assert!(refused.contains("give its height as linkage.base_height"), "{refused}");
    // The boom cylinder's base pin is written in the URDF's base frame too.
    let sidecar = [
        (SIDECAR_KEYS_AT, "  tip_frame: bucket_tip\n  base_height: 0.8616 m\n"),
        (
            "base_pin: { link: base_link, at: [0.3715 m, 0.6240 m] }",
            "base_pin: { link: base_link, at: [0.3715 m, -0.2376 m] }",
        ),
    ];
    let loaded = load(&urdf, &sidecar).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(loaded.spec.linkage.base_height, 0.8616);
    let (lifted, reference) = (ReferenceModel::new(&loaded.spec), ReferenceModel::new(&pc05().spec));
    for q in [[0.1, -1.2, -0.7], [0.9, -0.6, 0.3], [-0.4, -2.4, -2.0]] {
        let q = Vector3::from(q);
        assert!((lifted.tip_pose(&q) - reference.tip_pose(&q)).amax() < 1e-12);
        assert!((lifted.cylinder_positions(&q) - reference.cylinder_positions(&q)).amax() < 1e-12);
        assert!((lifted.gravity_vector(&q) - reference.gravity_vector(&q)).amax() < 1e-9);
    }
}

#[test]
fn sidecar_inertias_replace_placeholder_inertials() {
    let urdf = [(
        "<inertia ixx=\"0.178\" ixy=\"0\" ixz=\"0\" iyy=\"1.78\" iyz=\"0\" izz=\"1.691\"/>",
        "<inertia ixx=\"1e-6\" ixy=\"0\" ixz=\"0\" iyy=\"1e-6\" iyz=\"0\" izz=\"1e-6\"/>",
    )];
    let refused = load(&urdf, &[]).err().unwrap_or_default();
    assert!(refused.contains("link bucket_link: the pitch inertia 1e-6 kg m^2 is implausibly small"), "{refused}");
    assert!(refused.contains("linkage.inertias.bucket"), "{refused}");
    let keys = format!(
        "{SIDECAR_KEYS_AT}  inertias:\n    bucket: {{ mass: 38.6 kg, centre_of_mass: [0.260 m, 0.149 m], pitch_inertia: 1.78 kg m^2 }}\n"
    );
    let loaded = load(&urdf, &[(SIDECAR_KEYS_AT, &keys)]).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(loaded.spec.linkage.links[2], pc05().spec.linkage.links[2]);
}

#[test]
fn ignored_urdf_elements_are_warnings_with_their_line() {
    let urdf = [
        (
            "<robot name=\"pc05\">",
            "<robot name=\"pc05\">\n  <inertial><mass value=\"2\"/></inertial>\n  <material name=\"yellow\"/>",
        ),
        (
            "<link name=\"bucket_tip\"/>",
            "<link name=\"bucket_tip\"/>\n  <link name=\"cab\"><inertial><mass value=\"300\"/><inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"1\" iyz=\"0\" izz=\"1\"/></inertial></link>\n  <joint name=\"cab_mount\" type=\"fixed\"><parent link=\"base_link\"/><child link=\"cab\"/></joint>",
        ),
        (
            "<link name=\"base_link\"/>",
            "<link name=\"base_link\"><visual><geometry><box size=\"1 1 1\"/></geometry></visual></link>",
        ),
    ];
    let loaded = load(&urdf, &[]).unwrap_or_else(|e| panic!("{e}"));
    let warnings: Vec<String> = loaded.warnings.iter().map(ToString::to_string).collect();
    let expect = [
        "pc05.urdf:9:3: robot: <inertial> outside any link ignored (its 2 kg are not in the model)",
        "pc05.urdf:10:3: robot: <material> ignored",
        "pc05.urdf:11:26: <visual> ignored: geometry does not enter the model",
        "link cab: ignored: not on the chain base_link → boom_link → arm_link → bucket_link (its 300 kg are not in the model)",
        "joint cab_mount: ignored: not on the chain",
    ];
    for e in expect {
        assert!(warnings.iter().any(|w| w.contains(e)), "no warning {e:?} in {warnings:#?}");
    }
    assert_eq!(warnings.len(), expect.len(), "{warnings:#?}");
    // A URDF the model reads whole warns of nothing.
    assert!(load(&[], &[]).unwrap_or_else(|e| panic!("{e}")).warnings.is_empty());
}
