//! Class 2, numbers: NaN and ±inf refused where they enter (YAML and URDF), with their
//! file:line:col; every quantity outside its plausible range refused at its position, by
//! `check` and by every command that loads the spec, before anything is written; extreme
//! values printed in exponent form, never 300 digits or NaN; a bare number is SI, with a
//! warning where datasheets use other units.

use crate::harness::{Case, run_class};
use crate::pc05_edits::{check, edit, line_of, read, refused};

/// `excavator check pc05_urdf.yaml` on the PC05's URDF twin with `edits` to its URDF.
fn check_urdf(name: &str, edits: &[(&str, &str)], message: &str) -> Case {
    Case::new(name, &["check", "pc05_urdf.yaml"])
        .file("pc05_urdf.yaml", read("tests/corpus/urdf/pc05_urdf.yaml"))
        .file("pc05.urdf", edit(&read("tests/corpus/urdf/pc05.urdf"), edits))
        .exit(1)
        .stderr_has(message)
        .unchanged("pc05.urdf")
}

const BARE_BORE: (&str, &str) = ("bore: 60 mm", "bore: 70");
const GRAVITY_UP: (&str, &str) = ("gravity: [0, 0, -9.81 m/s^2]", "gravity: [0, 0, 9.81 m/s^2]");
const ESTOP_CYCLE: (&str, &str) = ("cycle_time: 100 ms", "cycle_time: 1e300 s");
const HUGE_BULK: (&str, &str) = ("bulk_modulus: 1.0 GPa", "bulk_modulus: 1e300");

pub fn cases() -> Vec<Case> {
    let mut cases = vec![
        // The examples.
        check(
            "bore-bare-integer",
            &[BARE_BORE],
            "spec.yaml:{line}:11: cylinders.boom.bore: implausible for a cylinder bore (got 70: a bare number is SI, 70 m",
        )
        .stderr_has("did you mean \"70 mm\"?"),
        check(
            "sample-time-one-second",
            &[("sample_time: 10 ms", "sample_time: 1 s")],
            "spec.yaml:{line}:16: controller.sample_time: implausible for a controller sample time",
        ),
        check(
            "leakage-one",
            &[("internal_leakage: 5e-13 m^3/(s Pa)", "internal_leakage: 1 m^3/(s Pa)")],
            "spec.yaml:{line}:21: hydraulics.internal_leakage: implausible",
        ),
        check("bulk-modulus-1e300", &[HUGE_BULK], "spec.yaml:{line}:17: hydraulics.bulk_modulus: implausible")
            .stderr_has("1e300 Pa = 1e291 GPa")
            .stderr_lacks("0000000000"),
        check("gravity-up", &[GRAVITY_UP], "spec.yaml:{line}:19: machine.gravity[2]: gravity must point down"),
        check(
            "estop-cycle-1e300",
            &[ESTOP_CYCLE],
            "spec.yaml:{line}:19: can.messages[8].cycle_time: implausible for a message cycle time",
        )
        .stderr_has("1e303 ms")
        .stderr_lacks("0000000000"),
        check(
            "mass-subnormal",
            &[("mass: 38.6 kg ", "mass: 5e-324 kg")],
            "spec.yaml:{line}:11: linkage.bucket.mass: implausible for the mass of a link (got \"5e-324 kg\"",
        )
        .stderr_lacks("NaN"),
        check(
            "mass-1e-320-bare",
            &[("mass: 38.6 kg ", "mass: 1e-320 ")],
            "spec.yaml:{line}:11: linkage.bucket.mass: implausible",
        )
        .stderr_lacks("NaN"),
        // NaN and infinities in YAML, in every form a leaf takes.
        check(
            "mass-yaml-nan",
            &[("mass: 94.9 kg", "mass: .nan")],
            "spec.yaml:{line}:11: linkage.arm.mass: is not a finite number",
        ),
        check(
            "stroke-minus-inf",
            &[("    stroke: 0.46 m ", "    stroke: -.inf ")],
            "spec.yaml:{line}:13: cylinders.arm.stroke: is not a finite number",
        ),
        check(
            "mass-nan-with-unit",
            &[("mass: 94.9 kg", "mass: \"NaN kg\"")],
            "spec.yaml:{line}:11: linkage.arm.mass: \"NaN kg\" is not a finite number",
        ),
        check(
            "pressure-inf-with-unit",
            &[("supply_pressure: 160 bar", "supply_pressure: \"inf bar\"")],
            "spec.yaml:{line}:20: hydraulics.supply_pressure: \"inf bar\" is not a finite number",
        ),
        check(
            "hose-overflows-once-converted",
            &[("hose_volume: 0.1 L                  # EST: 1-2 m", "hose_volume: 1e400 L              # EST: 1-2 m")],
            "spec.yaml:{line}:18: cylinders.boom.hose_volume: \"1e400 L\" is not a finite number",
        ),
        check(
            "gravity-item-nan",
            &[("gravity: [0, 0, -9.81 m/s^2]", "gravity: [0, 0, .nan]")],
            "spec.yaml:{line}:19: machine.gravity[2]: is not a finite number",
        ),
        check(
            "impedance-diagonal-nan",
            &[("    damping: 5000     ", "    damping: [5000, .nan, 5000]     ")],
            "controller.impedance.damping[1]: is not a finite number",
        ),
        check(
            "observer-gain-1e999",
            &[("l2: 2500", "l2: 1e999")],
            "spec.yaml:{line}:9: controller.observer.l2: \"1e999\" is not a finite number",
        ),
        check(
            "joint-limit-minus-infinity-string",
            &[("lower: -25.9 deg", "lower: \"-infinity deg\"")],
            "linkage.boom.joint.lower: \"-infinity deg\" is not a finite number",
        ),
        // Further implausible quantities.
        check(
            "supply-bare-pascal",
            &[("supply_pressure: 160 bar", "supply_pressure: 160")],
            "spec.yaml:{line}:20: hydraulics.supply_pressure: implausible",
        )
        .stderr_has("did you mean \"160 bar\"?"),
        check(
            "origin-bare-millimetres",
            &[("origin: [1.845 m, 0 m]", "origin: [1845, 0 m]")],
            "spec.yaml:{line}:16: linkage.arm.joint.origin[0]: implausible for a coordinate",
        )
        .stderr_has("did you mean \"1845 mm\"?"),
        check(
            "gravity-ten-g",
            &[("gravity: [0, 0, -9.81 m/s^2]", "gravity: [0, 0, -98.1 m/s^2]")],
            "spec.yaml:{line}:3: machine.gravity: implausible for the magnitude of gravity",
        ),
        check(
            "gravity-tilted",
            &[("gravity: [0, 0, -9.81 m/s^2]", "gravity: [-8 m/s^2, 0, -5.6 m/s^2]")],
            "machine.gravity: gravity tilts the base frame 55.01 deg from level",
        ),
        check(
            "joint-limit-a-million-degrees",
            &[("lower: -25.9 deg", "lower: -1e6 deg")],
            "linkage.boom.joint.lower: implausible for a joint angle",
        ),
        check(
            "tank-pressure-1e300",
            &[("tank_pressure: 0 bar", "tank_pressure: 1e300 bar")],
            "hydraulics.tank_pressure: implausible for a tank pressure",
        )
        .stderr_lacks("0000000000"),
        check(
            "hose-volume-tiny",
            &[("hose_volume: 0.1 L                  # EST: 1-2 m", "hose_volume: 1e-300 L             # EST: 1-2 m")],
            "cylinders.boom.hose_volume: implausible for a hose volume",
        ),
        check(
            "target-damping-5e12",
            &[("    damping: 5000     ", "    damping: 5e12     ")],
            "controller.impedance.damping: implausible for a target damping B_t (got 5e12",
        ),
        check(
            "bitrate-5-kbit",
            &[("bitrate: 250 kbit/s", "bitrate: 5 kbit/s")],
            "can.bitrate: implausible for a CAN bitrate",
        ),
        check(
            "friction-beyond-cylinder-force",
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
            "cylinders.boom.friction.breakaway: the friction 70000 N is at least the cylinder's force",
        ),
        check(
            "signal-range-1e301-bar",
            &[(
                "scale: 0.01 bar, range: [0 bar, 250 bar] }\n    - name: axis_command",
                "scale: 1e300 bar, range: [0 bar, 1e301 bar] }\n    - name: axis_command",
            )],
            "can.messages[3].signals[3].range[1]: implausible for a pressure on the bus",
        ),
        check(
            "signal-offset-1e300",
            &[(
                "signed: false, scale: 1, range: [0, 1] }\n    - name: boom_setpoint",
                "signed: false, scale: 1, offset: 1e300, range: [0, 1] }\n    - name: boom_setpoint",
            )],
            "can.messages[4].signals[0].offset: implausible",
        ),
        check(
            "signal-scale-beyond-range",
            &[(
                "signed: false, scale: 1, range: [0, 1] }\n    - name: boom_setpoint",
                "signed: false, scale: 2, range: [0, 1] }\n    - name: boom_setpoint",
            )],
            "can.messages[4].signals[0].scale: the scale 2 is more than the whole range",
        ),
        // The URDF: non-finite numbers at their attribute, implausible ones at their element.
        check_urdf(
            "urdf-origin-rpy-nan",
            &[("<origin xyz=\"1.845 0 0\" rpy=\"0 0 0\"/>", "<origin xyz=\"1.845 0 0\" rpy=\"0 nan 0\"/>")],
            "pc05.urdf:40:34: joint arm_joint: <origin rpy=\"0 nan 0\">: nan is not a finite number",
        ),
        check_urdf(
            "urdf-inertia-inf",
            &[("ixx=\"1.79\"", "ixx=\"inf\"")],
            "pc05.urdf:21:21: link arm_link: <inertial> <inertia ixx=\"inf\">: inf is not a finite number",
        ),
        check_urdf(
            "urdf-mass-minus-infinity",
            &[("<mass value=\"38.6\"/>", "<mass value=\"-infinity\"/>")],
            "pc05.urdf:27:20: link bucket_link: <inertial> <mass value=\"-infinity\">",
        ),
        check_urdf(
            "urdf-com-nan",
            &[("<origin xyz=\"0.203 0 0.204\" rpy=\"0 0 0\"/>", "<origin xyz=\"NaN 0 0.204\" rpy=\"0 0 0\"/>")],
            "pc05.urdf:19:20: link arm_link: <inertial> <origin xyz=\"NaN 0 0.204\">",
        ),
        check_urdf(
            "urdf-mass-implausible",
            &[("<mass value=\"94.9\"/>", "<mass value=\"9.49e6\"/>")],
            "link arm_link: implausible for the mass of a link (got 9490000 kg",
        ),
        check_urdf(
            "urdf-origin-945-metres",
            &[("<origin xyz=\"0.945 0 0\" rpy=\"0 0 0\"/>", "<origin xyz=\"945 0 0\" rpy=\"0 0 0\"/>")],
            "joint bucket_joint: <origin xyz> x: implausible for a coordinate of a point on a body (got 945 m",
        ),
        check_urdf(
            "urdf-limit-nan-is-a-placeholder",
            &[("lower=\"-2.553417\" upper=\"-0.542797\"", "lower=\"nan\" upper=\"-0.542797\"")],
            "joint arm_joint: needs finite limits (got lower NaN upper -0.5428): a placeholder?",
        ),
    ];
    // Every command that loads a spec refuses an implausible one, before writing anything.
    cases.extend([
        refused(
            "simulate-bare-bore",
            &["simulate", "--spec", "spec.yaml", "--out", "out", "--no-plots"],
            &[BARE_BORE],
            "spec.yaml:{line}:11: cylinders.boom.bore: implausible",
        ),
        refused("eval-gravity-up", &["eval", "--spec", "spec.yaml"], &[GRAVITY_UP], "machine.gravity[2]"),
        refused("dbc-estop-cycle", &["dbc", "spec.yaml"], &[ESTOP_CYCLE], "can.messages[8].cycle_time: implausible"),
        refused("expand-bulk-1e300", &["expand", "spec.yaml"], &[HUGE_BULK], "hydraulics.bulk_modulus: implausible"),
        refused(
            "sil-estop-cycle",
            &["sil", "--spec", "spec.yaml", "--log", "bus.log", "--duration", "0.1"],
            &[ESTOP_CYCLE],
            "can.messages[8].cycle_time: implausible",
        ),
        refused("urdf-export-bare-bore", &["urdf", "spec.yaml"], &[BARE_BORE], "cylinders.boom.bore: implausible"),
    ]);
    // Numbers on the command line: printed in exponent form, refused before anything runs.
    cases.extend([
        Case::new("simulate-duration-1e300", &["simulate", "--duration", "1e300", "--no-plots", "--out", "out"])
            .exit(2)
            .stderr_has("the duration of 1e300 s would record 1e303 samples")
            .stderr_lacks("0000000000"),
        Case::new("sil-duration-1e300", &["sil", "--duration", "1e300", "--log", "bus.log"])
            .exit(2)
            .stderr_has("the duration of 1e300 s would record")
            .stderr_lacks("0000000000"),
        Case::new(
            "perturb-mass-1e300-percent",
            &["simulate", "--perturb", "mass=1e300%", "--no-plots", "--out", "out"],
        )
        .exit(2)
        .stderr_has("\"mass=1e300%\": a change must be finite, above -100 % and at most +1000 %")
        .stderr_lacks("singular"),
    ]);
    // A bare number that is plausible is read in SI, with a warning at its position.
    cases.push(
        Case::new("bare-bore-in-metres-warns", &["check", "spec.yaml"])
            .file("spec.yaml", edit(&read("machine-specs/pc05.yaml"), &[("bore: 60 mm", "bore: 0.06")]))
            .exit(0)
            .stderr_has(&format!(
                "warning: spec.yaml:{}:11: cylinders.boom.bore: the bare number 0.06 is read in SI, as 0.06 m",
                line_of(&read("machine-specs/pc05.yaml"), "bore: 60 mm")
            ))
            .stdout_has("ok: spec.yaml is a valid machine spec"),
    );
    cases
}

#[test]
fn numbers() {
    run_class("numbers", cases());
}
