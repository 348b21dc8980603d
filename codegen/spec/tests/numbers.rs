//! Class 2 of issue 18, numbers: NaN and ±inf are refused where they enter, with their
//! position; every physical quantity lies in its plausible range (`excavator_spec::plausible`),
//! which no shipped or zoo machine leaves; a bare number is SI, with a warning where
//! datasheets use other units.

use std::path::Path;

use excavator_spec::{LoadedSpec, SourceFile, load_source};

const PC05: &str = include_str!("../../../machine-specs/pc05.yaml");

fn edited(edits: &[(&str, &str)]) -> String {
    let mut text = PC05.to_owned();
    for (from, to) in edits {
        assert_eq!(text.matches(from).count(), 1, "the PC05 spec must have {from:?} once");
        text = text.replacen(from, to, 1);
    }
    text
}

fn load(edits: &[(&str, &str)]) -> Result<LoadedSpec, String> {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../machine-specs/pc05.yaml");
    load_source(SourceFile::in_memory("pc05.yaml", path, edited(edits))).map_err(|d| d.to_string())
}

fn errors(edits: &[(&str, &str)]) -> String {
    load(edits).err().unwrap_or_else(|| panic!("{edits:?} passed the validator"))
}

/// Every spec in `dir` (relative to the workspace root) loads, with no warning about a
/// bare number.
fn all_valid(dir: &str) -> usize {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..").join(dir);
    let mut n = 0;
    for entry in std::fs::read_dir(&root).unwrap_or_else(|e| panic!("{}: {e}", root.display())).flatten() {
        let path = entry.path();
        if path.extension().is_none_or(|x| x != "yaml") {
            continue;
        }
        let display = path.display().to_string();
        let loaded = excavator_spec::load(&path, &display).unwrap_or_else(|d| panic!("{d}"));
        let bare: Vec<String> =
            loaded.warnings.iter().filter(|w| w.message.contains("bare number")).map(ToString::to_string).collect();
        assert!(bare.is_empty(), "{}", bare.join("\n"));
        n += 1;
    }
    n
}

#[test]
fn numbers_every_shipped_and_zoo_machine_is_plausible() {
    assert!(all_valid("machine-specs") >= 3);
    assert!(all_valid("tests/zoo/specs") >= 16);
    assert!(all_valid("tests/corpus/urdf") >= 1);
    assert!(all_valid("tests/corpus/names") >= 1);
}

#[test]
fn numbers_non_finite_values_are_refused_where_they_enter() {
    for (from, to, at) in [
        ("mass: 94.9 kg", "mass: .nan", "pc05.yaml:42:11: linkage.arm.mass: is not a finite number"),
        ("mass: 94.9 kg", "mass: \"NaN kg\"", "pc05.yaml:42:11: linkage.arm.mass: \"NaN kg\" is not a finite number"),
        ("    stroke: 0.46 m ", "    stroke: -.inf ", "linkage"),
        ("origin: [1.845 m, 0 m]", "origin: [.inf, 0 m]", "linkage.arm.joint.origin[0]: is not a finite number"),
        ("lower: -25.9 deg", "lower: -.inf", "linkage.boom.joint.lower: is not a finite number"),
        ("gravity: [0, 0, -9.81 m/s^2]", "gravity: [0, 0, .nan]", "machine.gravity[2]: is not a finite number"),
        ("    mass: 100 ", "    mass: .inf ", "controller.impedance.mass: is not a finite number"),
        (
            "    damping: 5000     ",
            "    damping: [5000, .nan, 5000]     ",
            "controller.impedance.damping[1]: is not a finite",
        ),
        ("l2: 2500", "l2: 1e999", "controller.observer.l2: \"1e999\" is not a finite number"),
        (
            "cycle_time: 100 ms",
            "cycle_time: \"+Infinity ms\"",
            "can.messages[8].cycle_time: \"+Infinity ms\" is not a finite",
        ),
        (
            "bulk_modulus: 1.0 GPa",
            "bulk_modulus: 1e400 GPa",
            "hydraulics.bulk_modulus: \"1e400 GPa\" is not a finite number",
        ),
    ] {
        let e = errors(&[(from, to)]);
        let at = if at == "linkage" { "cylinders.arm.stroke: is not a finite number" } else { at };
        assert!(e.contains(at), "{to}: {e}");
        assert_eq!(e.lines().count(), 1, "{to}: one problem, not its consequences: {e}");
    }
}

/// The issue's examples, each refused at its own position with the range it breaks.
#[test]
fn numbers_the_issues_examples_are_implausible() {
    for (from, to, message) in [
        (
            "bore: 60 mm",
            "bore: 70",
            "cylinders.boom.bore: implausible for a cylinder bore (got 70: a bare number is SI, 70 m",
        ),
        ("sample_time: 10 ms", "sample_time: 1 s", "controller.sample_time: implausible for a controller sample time"),
        (
            "internal_leakage: 5e-13 m^3/(s Pa)",
            "internal_leakage: 1 m^3/(s Pa)",
            "hydraulics.internal_leakage: implausible for an internal leakage coefficient",
        ),
        ("bulk_modulus: 1.0 GPa", "bulk_modulus: 1e300", "1e300 Pa = 1e291 GPa; expected 0.1 GPa to 3 GPa"),
        ("gravity: [0, 0, -9.81 m/s^2]", "gravity: [0, 0, 9.81 m/s^2]", "machine.gravity[2]: gravity must point down"),
        (
            "cycle_time: 100 ms",
            "cycle_time: 1e300 s",
            "can.messages[8].cycle_time: implausible for a message cycle time",
        ),
        (
            "mass: 38.6 kg ",
            "mass: 1e-320 kg",
            "linkage.bucket.mass: implausible for the mass of a link (got \"1e-320 kg\"",
        ),
    ] {
        let e = errors(&[(from, to)]);
        assert!(e.contains(message), "{to}: {e}");
        assert!(e.starts_with("pc05.yaml:"), "{e}");
        assert!(!e.contains("NaN") && !e.contains("0000000000"), "{e}");
    }
    assert!(errors(&[("bore: 60 mm", "bore: 70")]).contains("did you mean \"70 mm\"?"));
    assert!(errors(&[("supply_pressure: 160 bar", "supply_pressure: 160")]).contains("did you mean \"160 bar\"?"));
    assert!(errors(&[("sample_time: 10 ms", "sample_time: 10")]).contains("did you mean \"10 ms\"?"));
}

#[test]
fn numbers_a_value_a_hair_past_its_range_prints_past_it() {
    let e = errors(&[("bore: 60 mm", "bore: 1500.001 mm")]);
    assert!(e.contains("(got \"1500.001 mm\"; expected 10 mm to 1500 mm"), "{e}");
    let e = errors(&[("bore: 60 mm", "bore: 9.99999 mm")]);
    assert!(e.contains("expected 10 mm to 1500 mm"), "{e}");
}

#[test]
fn numbers_bare_numbers_are_si_with_a_warning_where_datasheets_use_other_units() {
    let loaded = load(&[
        ("bore: 60 mm", "bore: 0.06"),
        ("hose_volume: 0.1 L                  # EST: 1-2 m", "hose_volume: \"1e-4\"               # EST: 1-2 m"),
    ])
    .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(loaded.spec.cylinders[0].bore, 0.06);
    let warnings: Vec<String> = loaded.warnings.iter().map(ToString::to_string).collect();
    assert_eq!(
        warnings,
        [
            "pc05.yaml:62:11: cylinders.boom.bore: the bare number 0.06 is read in SI, as 0.06 m; write \"0.06 m\" to say so, or the unit meant",
            "pc05.yaml:66:18: cylinders.boom.hose_volume: the bare number \"1e-4\" is read in SI, as 1e-4 m^3; write \"1e-4 m^3\" to say so, or the unit meant",
        ]
    );
    // The paper's gains, masses and zeros are SI as written, without a warning.
    let loaded = load(&[("mass: 38.6 kg ", "mass: 38.6 "), ("tank_pressure: 0 bar", "tank_pressure: 0")])
        .unwrap_or_else(|e| panic!("{e}"));
    assert!(loaded.warnings.is_empty(), "{}", loaded.warnings);
}

#[test]
fn numbers_can_signals_carry_plausible_numbers() {
    let e = errors(&[(
        "scale: 0.01 bar, range: [0 bar, 250 bar] }\n    - name: axis_command",
        "scale: 1e300 bar, range: [0 bar, 1e301 bar] }\n    - name: axis_command",
    )]);
    assert!(e.contains("can.messages[3].signals[3].range[1]: implausible for a pressure on the bus"), "{e}");
    let e = errors(&[(
        "signed: false, scale: 1, range: [0, 1] }\n    - name: boom_setpoint",
        "signed: false, scale: 1, offset: 1e300, range: [0, 1] }\n    - name: boom_setpoint",
    )]);
    assert!(e.contains("can.messages[4].signals[0].offset: implausible for a plain number on the bus"), "{e}");
}

#[test]
fn numbers_friction_a_cylinder_cannot_overcome_is_refused() {
    let e = errors(&[
        (
            "      coulomb: 200 N                    # EST: 50-60 mm",
            "      coulomb: 60 kN                    # EST: 50-60 mm",
        ),
        (
            "      breakaway: 240 N                  # EST: the MathWorks",
            "      breakaway: 60 kN                  # EST: the MathWorks",
        ),
    ]);
    assert!(
        e.contains("cylinders.boom.friction.coulomb: the friction 60000 N is at least the cylinder's force"),
        "{e}"
    );
}
