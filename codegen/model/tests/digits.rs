//! The kinematic checks' messages compare a number with a limit: a value a hair past its
//! limit prints past it, never as the same rounded number on both sides.

use excavator_model::checks;
use excavator_spec::{LoadedSpec, SourceFile, load_source};

const PC05: &str = include_str!("../../../machine-specs/pc05.yaml");

fn load(text: String) -> LoadedSpec {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../machine-specs/pc05.yaml");
    load_source(SourceFile::in_memory("pc05.yaml", path, text)).unwrap_or_else(|d| panic!("{d}"))
}

/// The PC05 spec with `from` replaced once.
fn edited(from: &str, to: &str) -> String {
    assert!(PC05.contains(from), "the PC05 spec has no {from:?}");
    PC05.replacen(from, to, 1)
}

/// The kinematic checks' messages for a spec that passes the structural ones.
fn failures(text: String) -> String {
    let loaded = load(text);
    checks::validate(&loaded).err().unwrap_or_else(|| panic!("the kinematic checks passed")).to_string()
}

/// The two numbers between `before` and `middle` and after `after` (up to the next space).
fn numbers<'a>(message: &'a str, before: &str, after: &str) -> (&'a str, &'a str) {
    let take = |s: &'a str, key: &str| {
        let at = s.find(key).unwrap_or_else(|| panic!("no {key:?} in {message}")) + key.len();
        let rest = &s[at..];
        (&rest[..rest.find(' ').unwrap_or(rest.len())], rest)
    };
    let (a, rest) = take(message, before);
    let (b, _) = take(rest, after);
    (a, b)
}

fn assert_past(message: &str, (value, limit): (&str, &str), past: fn(f64, f64) -> bool) {
    let (v, l): (f64, f64) = (value.parse().unwrap_or(f64::NAN), limit.parse().unwrap_or(f64::NAN));
    assert!(value != limit && past(v, l), "{value} should read past {limit}: {message}");
    assert!(value.len() <= 10, "{value} has a round-trip tail: {message}");
}

#[test]
fn a_cylinder_a_micrometre_short_prints_longer_than_its_reach() {
    let margins = checks::validate(&load(PC05.to_owned())).unwrap_or_else(|d| panic!("{d}"));
    // The boom's extended end, a micrometre short of its joint's upper limit.
    let stroke = 0.36 - margins.reach[0].extended.0 - 1e-6;
    let text = edited("    stroke: 0.36 m ", &format!("    stroke: {stroke} m "));
    let message = failures(text);
    let pair = numbers(&message, "the pin-to-pin length is ", "retracted length + stroke = ");
    assert_past(&message, pair, |l, reach| l > reach);
}

#[test]
fn a_supply_pressure_a_hair_too_low_prints_below_the_force_it_must_hold() {
    let margins = checks::validate(&load(PC05.to_owned())).unwrap_or_else(|d| panic!("{d}"));
    // With the tank at 0 bar, the boom's capacity scales with the supply: a part in a
    // million short of its worst static force.
    let supply = 160.0 / margins.gravity[0].ratio() * (1.0 - 1e-6);
    let message = failures(edited("supply_pressure: 160 bar ", &format!("supply_pressure: {supply} bar ")));
    let pair = numbers(&message, "the boom cylinder must push ", "·P_S = ");
    assert_past(&message, pair, |force, capacity| force > capacity);
}
