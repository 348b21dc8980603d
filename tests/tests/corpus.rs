//! The invalid-spec corpus: every file in `tests/corpus/invalid/` breaks one rule of the
//! spec language (or is not YAML at all) and must fail with exactly the messages in the
//! `.expected` file beside it.
//!
//! Most cases are the PC05 spec (or its URDF twin) with one edit; the edits live below so
//! that the committed case files cannot drift from their base unnoticed. Run with
//! `UPDATE_SNAPSHOTS=1` to rewrite case files and snapshots after a deliberate change.

use std::path::Path;

use excavator_tests::{apply_edits, check_snapshot, pc05_urdf_sidecar, updating_snapshots, workspace_root};

const CORPUS: &str = "tests/corpus/invalid";

#[derive(Clone, Copy)]
enum Base {
    Pc05,
    Pc05Urdf,
}

struct Case {
    name: &'static str,
    base: Base,
    yaml: &'static [(&'static str, &'static str)],
    /// Edits to the base URDF; a URDF case gets its own copy named after the case.
    urdf: Option<&'static [(&'static str, &'static str)]>,
}

const fn yaml(name: &'static str, edits: &'static [(&'static str, &'static str)]) -> Case {
    Case { name, base: Base::Pc05, yaml: edits, urdf: None }
}

const fn urdf(name: &'static str, edits: &'static [(&'static str, &'static str)]) -> Case {
    Case { name, base: Base::Pc05Urdf, yaml: &[], urdf: Some(edits) }
}

/// Each case names the one rule it breaks.
const CASES: &[Case] = &[
    yaml("negative_mass", &[("mass: 38.6 kg", "mass: -38.6 kg")]),
    yaml("wrong_dimension", &[("stroke: 0.46 m", "stroke: 210 bar")]),
    yaml(
        "unknown_unit",
        &[(
            "    bore: 55 mm                         # EST: §1.2 (arm",
            "    bore: 55 furlongs                   # EST: §1.2 (arm",
        )],
    ),
    yaml(
        "rod_wider_than_bore",
        &[(
            "    rod_diameter: 35 mm                 # EST: §1.2\n    stroke: 0.46",
            "    rod_diameter: 60 mm                 # EST: §1.2\n    stroke: 0.46",
        )],
    ),
    yaml("joint_limits_reversed", &[("lower: -25.9 deg", "lower: 70 deg")]),
    yaml(
        "inertia_not_positive_definite",
        &[("pitch_inertia: 1.78 kg m^2", "inertia_tensor: [[0.2, 0, 0], [0, 1.78, 0], [0, 0, -1.6]]")],
    ),
    yaml(
        "inertia_triangle_inequality",
        &[("pitch_inertia: 1.78 kg m^2", "inertia_tensor: [[0.1, 0, 0], [0, 1.78, 0], [0, 0, 0.1]]")],
    ),
    yaml(
        "both_inertias",
        &[(
            "pitch_inertia: 1.78 kg m^2",
            "pitch_inertia: 1.78 kg m^2\n    inertia_tensor: [[0.2, 0, 0], [0, 1.78, 0], [0, 0, 1.6]]",
        )],
    ),
    yaml("unknown_field", &[("    retracted_length: 0.756 m", "    retracted_lenght: 0.756 m")]),
    yaml(
        "missing_field",
        &[(
            "    stroke: 0.46 m                      # DER: eXact 0.510 m × λ; consistent with the paper's 0.07-0.17 m arm test (PUB §5.2)\n",
            "",
        )],
    ),
    yaml("pin_on_wrong_body", &[("rod_pin: { link: arm, at:", "rod_pin: { link: bucket, at:")]),
    yaml("unknown_body_name", &[("rod_pin: { link: arm, at:", "rod_pin: { link: stick, at:")]),
    yaml(
        "four_bar_base_on_bucket",
        &[(
            "base_pin: { link: arm, at: [-0.1206 m, 0.2880 m] }",
            "base_pin: { link: bucket, at: [-0.1206 m, 0.2880 m] }",
        )],
    ),
    yaml("retracted_shorter_than_stroke", &[("retracted_length: 0.756 m", "retracted_length: 0.30 m")]),
    yaml(
        "tank_above_supply",
        &[("tank_pressure: 0 bar", "tank_pressure: 40 bar"), ("supply_pressure: 160 bar", "supply_pressure: 30 bar ")],
    ),
    yaml("relief_below_supply", &[("relief_pressure: 175 bar", "relief_pressure: 120 bar")]),
    yaml("valve_range_without_zero", &[("voltage_range: [-10 V, 10 V]", "voltage_range: [0 V, 10 V]")]),
    yaml("valve_gain_and_rating", &[("    rated_flow: 40 L/min", "    flow_gain: 3.6e-8\n    rated_flow: 40 L/min")]),
    yaml(
        "impedance_not_positive_definite",
        &[("stiffness: 10000 ", "stiffness: [[10000, 20000, 0], [20000, 10000, 0], [0, 0, 10000]] ")],
    ),
    yaml("surface_unstable", &[("surface: { c1: 100, c2: 20 }", "surface: { poles: [-10, 5] }")]),
    yaml("observer_unstable", &[("l1: -70 ", "l1: 70 ")]),
    yaml("observer_too_slow", &[("l1: -70 ", "l1: -30 "), ("l2: 2500", "l2: 400 ")]),
    yaml("switching_gain_beyond_valve", &[("switching_gain: 3 V", "switching_gain: 12 V")]),
    yaml("lateral_gravity", &[("gravity: [0, 0, -9.81 m/s^2]", "gravity: [0, 1, -9.81 m/s^2]")]),
    yaml("bad_machine_name", &[("  name: pc05\n", "  name: PC-05\n")]),
    // Numbers (issue 18, class 2): NaN and ±inf where they enter, and each plausibility
    // rule (excavator_spec::plausible), the examples among them.
    yaml(
        "quantity_not_finite",
        &[
            ("mass: 94.9 kg", "mass: .nan"),
            ("    stroke: 0.46 m ", "    stroke: -.inf "),
            ("bulk_modulus: 1.0 GPa", "bulk_modulus: \"inf GPa\""),
            ("hose_volume: 0.1 L                  # EST: 1-2 m", "hose_volume: 1e400 L              # EST: 1-2 m"),
        ],
    ),
    yaml("bore_bare_metres", &[("bore: 60 mm", "bore: 70")]),
    yaml("supply_bare_pascal", &[("supply_pressure: 160 bar", "supply_pressure: 160")]),
    yaml("sample_time_one_second", &[("sample_time: 10 ms", "sample_time: 1 s")]),
    yaml("leakage_implausible", &[("internal_leakage: 5e-13 m^3/(s Pa)", "internal_leakage: 1 m^3/(s Pa)")]),
    yaml("bulk_modulus_astronomic", &[("bulk_modulus: 1.0 GPa", "bulk_modulus: 1e300")]),
    yaml("link_mass_subnormal", &[("mass: 38.6 kg ", "mass: 5e-324 kg")]),
    yaml("coordinate_implausible", &[("origin: [1.845 m, 0 m]", "origin: [1845, 0 m]")]),
    yaml("gravity_up", &[("gravity: [0, 0, -9.81 m/s^2]", "gravity: [0, 0, 9.81 m/s^2]")]),
    yaml("gravity_magnitude", &[("gravity: [0, 0, -9.81 m/s^2]", "gravity: [0, 0, -98.1 m/s^2]")]),
    yaml("gravity_tilted", &[("gravity: [0, 0, -9.81 m/s^2]", "gravity: [-8 m/s^2, 0, -5.6 m/s^2]")]),
    yaml("estop_cycle_astronomic", &[("cycle_time: 100 ms", "cycle_time: 1e300 s")]),
    yaml("target_damping_implausible", &[("    damping: 5000     ", "    damping: 5e12     ")]),
    yaml("bitrate_too_low", &[("bitrate: 250 kbit/s", "bitrate: 5 kbit/s")]),
    yaml(
        "friction_beyond_cylinder_force",
        &[
            (
                "      coulomb: 200 N                    # EST: 50-60 mm",
                "      coulomb: 60 kN                    # EST: 50-60 mm",
            ),
            (
                "      breakaway: 240 N                  # EST: the MathWorks",
                "      breakaway: 70 kN                  # EST: the MathWorks",
            ),
        ],
    ),
    yaml(
        "can_signal_range_astronomic",
        &[(
            "scale: 0.01 bar, range: [0 bar, 250 bar] }\n    - name: axis_command",
            "scale: 1e300 bar, range: [0 bar, 1e301 bar] }\n    - name: axis_command",
        )],
    ),
    yaml(
        "can_scale_beyond_range",
        &[(
            "signed: false, scale: 1, range: [0, 1] }\n    - name: boom_setpoint",
            "signed: false, scale: 2, range: [0, 1] }\n    - name: boom_setpoint",
        )],
    ),
    urdf(
        "urdf_origin_not_finite",
        &[("<origin xyz=\"1.845 0 0\" rpy=\"0 0 0\"/>", "<origin xyz=\"1.845 0 0\" rpy=\"0 nan 0\"/>")],
    ),
    urdf(
        "urdf_inertia_not_finite",
        &[("ixx=\"1.79\"", "ixx=\"inf\""), ("<mass value=\"38.6\"/>", "<mass value=\"-infinity\"/>")],
    ),
    urdf("urdf_mass_implausible", &[("<mass value=\"94.9\"/>", "<mass value=\"9.49e6\"/>")]),
    urdf(
        "urdf_origin_implausible",
        &[("<origin xyz=\"0.945 0 0\" rpy=\"0 0 0\"/>", "<origin xyz=\"945 0 0\" rpy=\"0 0 0\"/>")],
    ),
    // Names that become code (issue 18, class 3): each rule of excavator_spec::names.
    yaml("machine_name_keyword", &[("  name: pc05\n", "  name: async\n")]),
    yaml("machine_name_standard_crate", &[("  name: pc05\n", "  name: core\n")]),
    yaml("machine_name_shadows_generated_type", &[("  name: pc05\n", "  name: vector3\n")]),
    yaml("machine_name_shadows_prelude", &[("  name: pc05\n", "  name: result\n")]),
    yaml(
        "machine_name_too_long",
        &[("  name: pc05\n", "  name: pc05_with_a_name_longer_than_a_crate_may_have_on_crates_io_which_is_64\n")],
    ),
    yaml("can_message_name_dbc_keyword", &[("    - name: boom_status\n", "    - name: BO_\n")]),
    yaml("can_message_name_shadows_can_module", &[("    - name: rod_pressures\n", "    - name: layout\n")]),
    yaml("can_message_name_shadows_prelude", &[("    - name: rod_pressures\n", "    - name: option\n")]),
    yaml("can_message_name_no_type", &[("    - name: rod_pressures\n", "    - name: _2\n")]),
    yaml("can_message_names_one_type", &[("    - name: arm_status\n", "    - name: Boom_Status\n")]),
    yaml("can_signal_name_dbc_keyword", &[("- { name: supply, carries:", "- { name: VAL_, carries:")]),
    yaml("can_signal_name_not_a_field", &[("- { name: supply, carries:", "- { name: self, carries:")]),
    yaml("can_signal_name_time_column", &[("- { name: supply, carries:", "- { name: time, carries:")]),
    yaml("can_duplicate_id", &[("id: 0x182", "id: 0x181")]),
    yaml(
        "can_overlapping_signals",
        &[(
            "- { name: arm_ram_force, carries: ram_force.arm, start_bit: 16,",
            "- { name: arm_ram_force, carries: ram_force.arm, start_bit: 8,",
        )],
    ),
    yaml(
        "can_signal_outside_frame",
        &[(
            "- { name: enable, carries: axis_enable, start_bit: 0,",
            "- { name: enable, carries: axis_enable, start_bit: 8,",
        )],
    ),
    yaml(
        "can_range_not_representable",
        &[(
            "carries: ram_force.boom, start_bit: 16, length: 16, byte_order: little_endian, signed: true, scale: 2 N",
            "carries: ram_force.boom, start_bit: 16, length: 16, byte_order: little_endian, signed: true, scale: 1 N",
        )],
    ),
    yaml("can_bus_overloaded", &[("bitrate: 250 kbit/s", "bitrate: 50 kbit/s")]),
    yaml(
        "can_missing_setpoint",
        &[(
            "        - { name: bucket_force_setpoint, carries: force_setpoint.bucket, start_bit: 48, length: 16, byte_order: little_endian, signed: true, scale: 2 N, range: [-60 kN, 60 kN] }\n",
            "",
        )],
    ),
    yaml(
        "can_command_in_sensor_message",
        &[("- { name: supply, carries: supply_pressure,", "- { name: supply, carries: valve_voltage.boom,")],
    ),
    // The kinematic checks of the reference model.
    yaml("cylinder_too_short", &[("    stroke: 0.36 m ", "    stroke: 0.30 m ")]),
    yaml("supply_too_low_to_hold_the_boom", &[("supply_pressure: 160 bar", "supply_pressure: 40 bar ")]),
    yaml(
        "singular_pose_in_range",
        &[
            // The bucket pin moves a quarter turn around the arm's origin (with the bucket
            // linkage's pins on the arm, and the bucket frame turned back by the same
            // angle), so that boom and arm line up inside the arm's range.
            ("      origin: [0.945 m, 0 m]        ", "      origin: [0 m, 0.945 m]        "),
            (
                "      axis: 1\n      lower: -158.3 deg",
                "      axis: 1\n      angle_offset: 90 deg\n      lower: -158.3 deg",
            ),
            (
                "base_pin: { link: arm, at: [-0.1206 m, 0.2880 m] }",
                "base_pin: { link: arm, at: [-0.2880 m, -0.1206 m] }",
            ),
            ("h_link_pivot: { link: arm, at: [0.792 m, 0 m] }", "h_link_pivot: { link: arm, at: [0 m, 0.792 m] }"),
        ],
    ),
    yaml("boundary_layer_too_thin", &[("boundary_layer: sampled ", "boundary_layer: 0.1 m/s^2")]),
    // A valve too slow for the sampled layer at twice its model gain (issue 25).
    yaml("cylinder_loop_unstable_in_uncertainty", &[("spool_time_constant: 4 ms", "spool_time_constant: 20 ms")]),
    yaml("uncertainty_excludes_the_model", &[("valve_gain: [0.5, 2]", "valve_gain: [1.5, 2]")]),
    yaml("uncertainty_not_a_pair", &[("bulk_modulus: [0.7, 1.4]", "bulk_modulus: 1.4")]),
    // Half of it is fitted: shorter than ten controller samples it fits too little.
    yaml("weight_tare_too_short", &[("weight_tare: 1 s", "weight_tare: 50 ms")]),
    yaml("weight_tare_not_a_time", &[("weight_tare: 1 s", "weight_tare: 1 kg")]),
    // The figures are what the PC05's linkage gives (not a datasheet's), and the boom foot
    // with its cylinder's base pin is 5 cm further forward: the reach moves past 1 %, the
    // depth and the bucket's force (about the bucket pin) do not.
    yaml(
        "datasheet_boom_pin_moved",
        &[
            ("      origin: [0.25 m, 0.8616 m]  ", "      origin: [0.30 m, 0.8616 m]  "),
            (
                "base_pin: { link: base, at: [0.3715 m, 0.6240 m] }",
                "base_pin: { link: base, at: [0.4215 m, 0.6240 m] }",
            ),
            (
                "\ncan:\n",
                "\ndatasheet:\n  source: \"test: the figures of the unmoved linkage\"\n  tolerance: 1 %\n  max_digging_reach: 3.459 m\n  max_digging_depth: 1.400 m\n  bucket_digging_force: 12.95 kN\n\ncan:\n",
            ),
        ],
    ),
    yaml(
        "datasheet_bad_values",
        &[(
            "\ncan:\n",
            "\ndatasheet:\n  tolerance: 3 m\n  max_digging_depth: 2 kN\n  bucket_digging_force: -10 kN\n\ncan:\n",
        )],
    ),
    yaml("datasheet_unknown_key", &[("\ncan:\n", "\ndatasheet:\n  tolerance: 3 %\n  max_reach: 3 m\n\ncan:\n")]),
    yaml(
        "datasheet_without_figures",
        &[("\ncan:\n", "\ndatasheet:\n  source: \"a sheet\"\n  tolerance: 60 %\n\ncan:\n")],
    ),
    yaml("hybrid_release_above_contact", &[("release_threshold: 200 N", "release_threshold: 600 N")]),
    yaml(
        "dead_point",
        &[("      upper: 60.5 deg  ", "      upper: 110 deg   "), ("    stroke: 0.36 m ", "    stroke: 0.42 m ")],
    ),
    yaml(
        "many_errors",
        &[
            ("mass: 38.6 kg", "mass: -38.6 kg"),
            ("stroke: 0.46 m", "stroke: 210 bar"),
            ("tank_pressure: 0 bar", "tank_pressure: 200 bar"),
            ("id: 0x182", "id: 0x181"),
        ],
    ),
    urdf("urdf_negative_mass", &[("<mass value=\"94.9\"/>", "<mass value=\"-94.9\"/>")]),
    urdf(
        "urdf_axis_not_planar",
        &[(
            "<child link=\"arm_link\"/>\n    <axis xyz=\"0 -1 0\"/>",
            "<child link=\"arm_link\"/>\n    <axis xyz=\"0 0 1\"/>",
        )],
    ),
    urdf("urdf_inertia_not_physical", &[("ixx=\"1.79\"", "ixx=\"40\"")]),
    urdf("urdf_malformed_xml", &[("  <link name=\"bucket_tip\"/>\n", "  <link name=\"bucket_tip\">\n")]),
    urdf("urdf_broken_chain", &[("<parent link=\"arm_link\"/>", "<parent link=\"boom_link\"/>")]),
    // Nested deeper than any URDF (urdf-rs recurses: some tens of thousands of levels
    // overflowed the stack); 64 levels under <robot> are one too many.
    urdf(
        "urdf_nested_too_deep",
        &[(
            "</robot>",
            "<a><a><a><a><a><a><a><a><a><a><a><a><a><a><a><a><a><a><a><a><a><a><a><a><a><a><a><a><a><a><a><a><a><a><a><a><a><a><a><a><a><a><a><a><a><a><a><a><a><a><a><a><a><a><a><a><a><a><a><a><a><a><a><a></a></a></a></a></a></a></a></a></a></a></a></a></a></a></a></a></a></a></a></a></a></a></a></a></a></a></a></a></a></a></a></a></a></a></a></a></a></a></a></a></a></a></a></a></a></a></a></a></a></a></a></a></a></a></a></a></a></a></a></a></a></a></a></a></robot>",
        )],
    ),
    // URDFs as new users meet them: placeholders, each refused with the sidecar key that
    // replaces it.
    urdf("urdf_placeholder_limits", &[("lower=\"-2.553417\" upper=\"-0.542797\"", "lower=\"-1e6\" upper=\"1e6\"")]),
    urdf(
        "urdf_placeholder_inertia",
        &[(
            "<inertia ixx=\"0.178\" ixy=\"0\" ixz=\"0\" iyy=\"1.78\" iyz=\"0\" izz=\"1.691\"/>",
            "<inertia ixx=\"1e-6\" ixy=\"0\" ixz=\"0\" iyy=\"1e-6\" iyz=\"0\" izz=\"1e-6\"/>",
        )],
    ),
    urdf(
        "urdf_base_at_boom_foot",
        &[("<origin xyz=\"0.25 0 0.8616\" rpy=\"0 0 0\"/>", "<origin xyz=\"0.25 0 0\" rpy=\"0 0 0\"/>")],
    ),
    Case {
        name: "urdf_range_from_cylinder_ambiguous",
        base: Base::Pc05Urdf,
        yaml: &[("  tip_frame: bucket_tip\n", "  tip_frame: bucket_tip\n  limits: { arm: from_cylinder }\n")],
        urdf: Some(&[("lower=\"-2.553417\" upper=\"-0.542797\"", "lower=\"-1e6\" upper=\"1e6\"")]),
    },
    // On a URDF linkage the likely culprits are named by the URDF's joints.
    Case {
        name: "datasheet_urdf_depth_missed",
        base: Base::Pc05Urdf,
        yaml: &[("\ncan:\n", "\ndatasheet:\n  tolerance: 3 %\n  max_digging_depth: 2.16 m\n\ncan:\n")],
        urdf: Some(&[]),
    },
    Case {
        name: "urdf_sidecar_overrides_invalid",
        base: Base::Pc05Urdf,
        yaml: &[(
            "  tip_frame: bucket_tip\n",
            "  tip_frame: bucket_tip\n  limits: { boom: 42, arm: [1 rad, -1 rad] }\n  limit_margin: 5 mm\n  inertias:\n    bucket: { mass: 38.6 kg, centre_of_mass: [0.26 m, 0.149 m] }\n",
        )],
        urdf: Some(&[]),
    },
    yaml(
        "limits_without_urdf",
        &[("  bucket_capacity: 0.025 m^3 ", "  bucket_capacity: 0.025 m^3\n  limits: { boom: from_cylinder }")],
    ),
    yaml(
        "base_height_implausible",
        &[("  bucket_capacity: 0.025 m^3 ", "  bucket_capacity: 0.025 m^3\n  base_height: 50 m")],
    ),
    yaml(
        "boom_foot_below_ground",
        &[("  bucket_capacity: 0.025 m^3 ", "  bucket_capacity: 0.025 m^3\n  base_height: -1 m")],
    ),
    yaml("placeholder_pitch_inertia", &[("pitch_inertia: 1.78 kg m^2", "pitch_inertia: 1e-6 kg m^2")]),
];

/// A URDF case whose sidecar names a joint the URDF does not have: a YAML edit on the
/// URDF base, pointing at the base URDF.
const SIDECAR_CASES: &[(&str, &[(&str, &str)])] = &[
    ("urdf_unknown_joint", &[("arm: arm_joint,", "arm: stick_joint,")]),
    ("urdf_unknown_tip", &[("tip_frame: bucket_tip", "tip_frame: teeth")]),
    ("urdf_file_missing", &[("urdf: pc05.urdf ", "urdf: nowhere.urdf ")]),
];

fn read(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// Builds (or, when updating, writes) the generated case files and checks that the
/// committed ones are what their edits make of the base.
#[test]
fn case_files_match_their_edits() {
    let root = workspace_root();
    let dir = root.join(CORPUS);
    let pc05 = read(&root.join("machine-specs/pc05.yaml"));
    let base_urdf = read(&root.join("tests/corpus/urdf/pc05.urdf"));
    let mut problems = Vec::new();
    let sidecar = pc05_urdf_sidecar(&pc05).unwrap_or_else(|e| panic!("{e}"));
    if let Err(e) = check_snapshot(&root.join("tests/corpus/urdf/pc05_urdf.yaml"), &sidecar) {
        problems.push(e);
    }
    let mut expect = |file: String, text: Result<String, String>| match text {
        Err(e) => problems.push(format!("{file}: {e}")),
        Ok(t) => {
            if let Err(e) = check_snapshot(&dir.join(&file), &t) {
                problems.push(e);
            }
        }
    };
    for c in CASES {
        let base = match c.base {
            Base::Pc05 => &pc05,
            Base::Pc05Urdf => &sidecar,
        };
        let mut yaml_edits: Vec<(&str, String)> = c.yaml.iter().map(|(f, r)| (*f, (*r).to_owned())).collect();
        // A URDF case's sidecar points at the case's own URDF, and the base sidecar's
        // relative path is rewritten for the corpus directory.
        let urdf_name = format!("{}.urdf", c.name);
        if c.urdf.is_some() {
            yaml_edits.push(("urdf: pc05.urdf ", format!("urdf: {urdf_name} ")));
        }
        let edits: Vec<(&str, &str)> = yaml_edits.iter().map(|(f, r)| (*f, r.as_str())).collect();
        expect(format!("{}.yaml", c.name), apply_edits(base, &edits));
        if let Some(u) = c.urdf {
            expect(urdf_name, apply_edits(&base_urdf, u));
        }
    }
    for (name, edits) in SIDECAR_CASES {
        let mut edits = edits.to_vec();
        if !edits.iter().any(|(f, _)| f.starts_with("urdf: ")) {
            edits.push(("urdf: pc05.urdf ", "urdf: ../urdf/pc05.urdf "));
        }
        expect(format!("{name}.yaml"), apply_edits(&sidecar, &edits));
    }
    assert!(problems.is_empty(), "{}", problems.join("\n\n"));
}

/// Every case file fails validation with exactly the messages of its snapshot.
#[test]
fn every_corpus_file_fails_with_its_snapshotted_messages() {
    let root = workspace_root();
    let dir = root.join(CORPUS);
    let mut cases: Vec<_> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .filter_map(Result::ok)
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|x| x == "yaml"))
        .collect();
    cases.sort();
    assert!(cases.len() >= 25, "the corpus has only {} cases", cases.len());
    let mut problems = Vec::new();
    for path in &cases {
        let name = path.file_name().and_then(|n| n.to_str()).unwrap_or_default();
        let display = format!("{CORPUS}/{name}");
        let diagnostics = match excavator_model::checks::load_and_check(path, &display) {
            Ok(_) => {
                problems.push(format!("{display}: validated, but every corpus file must fail"));
                continue;
            }
            Err(d) => d,
        };
        for d in diagnostics.iter() {
            let line = d.to_string();
            if !line.starts_with(&format!("{}:{}:{}: ", d.file, d.location.line, d.location.column))
                || !d.file.starts_with(CORPUS)
            {
                problems.push(format!("{display}: a message without file:line:col: {line}"));
            }
        }
        if let Err(e) = check_snapshot(&path.with_extension("expected"), &diagnostics.to_string()) {
            problems.push(e);
        }
    }
    assert!(problems.is_empty(), "{}", problems.join("\n\n"));
    if updating_snapshots() {
        eprintln!("rewrote {} snapshots", cases.len());
    }
}

/// The URDF twin of the PC05 spec gives the same linkage as the YAML one.
#[test]
fn the_urdf_route_gives_the_same_linkage() {
    let root = workspace_root();
    let yaml = excavator_spec::load(&root.join("machine-specs/pc05.yaml"), "pc05.yaml").expect("pc05.yaml is valid");
    let urdf = excavator_spec::load(&root.join("tests/corpus/urdf/pc05_urdf.yaml"), "pc05_urdf.yaml")
        .unwrap_or_else(|d| panic!("{d}"));
    let (a, b) = (&yaml.spec.linkage, &urdf.spec.linkage);
    let close = |x: f64, y: f64| (x - y).abs() <= 1e-6 * (1.0 + x.abs());
    for i in 0..3 {
        let (ja, jb) = (&a.joints[i], &b.joints[i]);
        assert!(close(ja.origin[0], jb.origin[0]) && close(ja.origin[1], jb.origin[1]), "joint {i} origin");
        assert!(close(ja.angle_offset, jb.angle_offset) && ja.axis_sign == jb.axis_sign, "joint {i} frame");
        assert!(close(ja.lower, jb.lower) && close(ja.upper, jb.upper), "joint {i} limits {ja:?} {jb:?}");
        let (la, lb) = (&a.links[i], &b.links[i]);
        assert!(close(la.mass, lb.mass) && close(la.pitch_inertia, lb.pitch_inertia), "link {i}");
        assert!(close(la.centre_of_mass[0], lb.centre_of_mass[0]) && close(la.centre_of_mass[1], lb.centre_of_mass[1]));
    }
    assert!(close(a.tip[0], b.tip[0]) && close(a.tip[1], b.tip[1]));
    assert_eq!(b.body_names, ["base_link", "boom_link", "arm_link", "bucket_link"].map(String::from));
    assert_eq!(urdf.files.len(), 2, "the URDF is among the files read: {:?}", urdf.files);
}
