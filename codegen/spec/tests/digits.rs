//! The digits of what `excavator check` prints for a spec: the summary's numbers are
//! sensible (four significant digits, never a round-trip's 17), extreme values are in
//! exponent form (never 300 digits, never NaN), and a message that compares two numbers
//! never prints them alike when they differ.

use excavator_spec::summary::summary;
use excavator_spec::{LoadedSpec, SourceFile, load_source};

const PC05: &str = include_str!("../../../machine-specs/pc05.yaml");

/// The PC05 spec with each `(from, to)` replaced once.
fn edited(edits: &[(&str, &str)]) -> String {
    let mut text = PC05.to_owned();
    for (from, to) in edits {
        assert!(text.contains(from), "the PC05 spec has no {from:?}");
        text = text.replacen(from, to, 1);
    }
    text
}

fn load(text: String) -> Result<LoadedSpec, String> {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../machine-specs/pc05.yaml");
    load_source(SourceFile::in_memory("pc05.yaml", path, text)).map_err(|d| d.to_string())
}

fn valid(edits: &[(&str, &str)]) -> LoadedSpec {
    load(edited(edits)).unwrap_or_else(|e| panic!("{e}"))
}

fn errors(edits: &[(&str, &str)]) -> String {
    load(edited(edits)).err().unwrap_or_else(|| panic!("{edits:?} passed the validator"))
}

#[test]
fn a_computed_bucket_width_prints_four_digits() {
    // As a program computes it, and as a YAML written by one says it.
    let mut spec = valid(&[]).spec;
    spec.linkage.bucket.as_mut().unwrap_or_else(|| panic!("the PC05 has a bucket")).width = 0.1 * 3.333;
    assert_ne!(format!("{}", 0.1 * 3.333), "0.3333", "the width must be one that prints long");
    let text = summary(&spec);
    assert!(text.contains("bucket: width 0.3333 m, capacity 0.025 m^3"), "{text}");

    let loaded = valid(&[("bucket_width: 0.30 m", "bucket_width: 0.33330000000000004 m")]);
    let text = summary(&loaded.spec);
    assert!(text.contains("bucket: width 0.3333 m"), "{text}");
}

#[test]
fn no_number_in_the_summary_has_a_round_trip_tail() {
    let mut spec = valid(&[]).spec;
    // Each of these prints with a long tail as Rust prints an f64.
    spec.gravity[1] += 1e-15;
    spec.linkage.tip[0] += 1e-15;
    spec.cylinders[0].stroke = 0.1 + 0.2;
    spec.controller.hybrid.contact_threshold += 1e-12;
    spec.controller.position.damping_ratio = 0.7 * 3.0;
    for line in summary(&spec).lines() {
        // The longest a four-digit number gets: a sign, four digits, a point, two zeros.
        for word in line.split(|c: char| !(c.is_ascii_digit() || c == '.' || c == '-')) {
            let digits = word.chars().filter(char::is_ascii_digit).count();
            assert!(digits <= 7, "{word:?} in {line:?}");
        }
    }
}

#[test]
fn a_subnormal_mass_and_a_huge_inertia_print_in_exponent_form() {
    // The validator refuses both (their plausible ranges), and says so in exponent form.
    let e =
        errors(&[("mass: 38.6 kg ", "mass: 5e-324 kg"), ("pitch_inertia: 1.78 kg m^2", "pitch_inertia: 1e300 kg m^2")]);
    assert!(e.contains("linkage.bucket.mass: implausible for the mass of a link (got \"5e-324 kg\";"), "{e}");
    assert!(e.contains("(got \"1e300 kg m^2\"; expected 1e-9 kg m^2 to 1e7 kg m^2"), "{e}");
    assert!(!e.contains("NaN") && !e.contains("00000000"), "{e}");
    // A summary of such a machine (built in memory) prints them so too.
    let mut spec = valid(&[]).spec;
    (spec.linkage.links[2].mass, spec.linkage.links[2].pitch_inertia) = (5e-324, 1e300);
    let text = summary(&spec);
    let bucket = text.lines().find(|l| l.trim_start().starts_with("bucket  joint")).unwrap_or_default();
    assert!(bucket.contains("mass 5e-324 kg   pitch inertia 1e300 kg m^2"), "{text}");
    assert!(!text.contains("NaN"), "{text}");
}

#[test]
fn an_extreme_value_in_a_message_prints_in_exponent_form() {
    let huge = errors(&[("gravity: [0, 0, -9.81 m/s^2]", "gravity: [0, 1e300, -9.81 m/s^2]")]);
    assert!(huge.contains("(got y = 1e300 m/s^2; expected 0)"), "{huge}");
    let tiny = errors(&[("gravity: [0, 0, -9.81 m/s^2]", "gravity: [0, 5e-324, -9.81 m/s^2]")]);
    assert!(tiny.contains("(got y = 5e-324 m/s^2; expected 0)"), "{tiny}");
}

#[test]
fn a_retracted_length_just_under_the_stroke_prints_under_it() {
    let e = errors(&[("retracted_length: 0.9414 m", "retracted_length: 0.45999 m")]);
    assert!(e.contains("must exceed its stroke (got 0.45999 m; stroke 0.46 m)"), "{e}");
}

#[test]
fn a_breakaway_force_just_under_coulomb_prints_under_it() {
    let e =
        errors(&[("breakaway: 240 N                  # EST, ratio", "breakaway: 199.99 N               # EST, ratio")]);
    assert!(e.contains("at least the Coulomb force (got 199.99 N; Coulomb 200 N)"), "{e}");
}

#[test]
fn an_axis_sample_time_a_hair_off_prints_as_not_dividing() {
    let e = errors(&[("axis_sample_time: 1 ms ", "axis_sample_time: 1.00001 ms")]);
    assert!(e.contains("a whole number of times (got 1.00001 ms into 10 ms)"), "{e}");
}
