//! What each seed exercises, read back from its checked spec (not from what the generator
//! meant), the check that it is what the generator meant, and the zoo's coverage of the
//! issue's list of conventions.

use std::fmt::Write as _;

use excavator_spec::ir::{Assembly, CylinderLinkage, LinkageSource};

use crate::design::{self, Ground, Proto, Seed};

const DEG: f64 = std::f64::consts::PI / 180.0;
const JOINT: [&str; 3] = ["boom", "arm", "bucket"];

/// One seed's conventions, as its spec and its reference model say.
#[derive(Clone, Debug)]
pub struct Attributes {
    pub seed: u64,
    pub urdf: bool,
    /// The URDF's name style.
    pub names: Option<&'static str>,
    pub axis: [f64; 3],
    /// rad.
    pub offset: [f64; 3],
    pub limits: [(f64, f64); 3],
    pub across_plus_90: [bool; 3],
    pub across_minus_90: [bool; 3],
    /// The arm pin off the boom frame's x axis, the bucket pin off the arm's, the tip off
    /// the bucket's (its z offset).
    pub turned: [bool; 3],
    pub tip_z: f64,
    /// Extension turns the joint's child counterclockwise.
    pub extends_ccw: [bool; 3],
    /// Holding the machine against gravity at the worst pose takes a push (else a pull).
    pub holds_by_push: [bool; 3],
    pub right_assembly: bool,
    pub base_pin_on_child: bool,
    pub ground: Ground,
    pub base_height: f64,
    /// t, from the link masses.
    pub class_t: f64,
    pub link_mass: f64,
    pub draw: usize,
    /// mm, deg and bar (else m, rad and MPa).
    pub metric_units: bool,
    /// Inertia tensors in pitched frames (else pitch inertias, diagonal URDF tensors).
    pub pitched_tensors: bool,
}

pub fn attributes(s: &Seed) -> Attributes {
    let spec = &s.loaded.spec;
    let l = &spec.linkage;
    let half = std::f64::consts::FRAC_PI_2;
    let base_pin_on_child = matches!(&spec.cylinders[0].linkage, CylinderLinkage::TwoPin { base, .. } if base.body == excavator_spec::ir::Body::Boom)
        && matches!(&spec.cylinders[1].linkage, CylinderLinkage::TwoPin { base, .. } if base.body == excavator_spec::ir::Body::Arm);
    let link_mass: f64 = l.links.iter().map(|b| b.mass).sum();
    Attributes {
        seed: s.choices.seed,
        urdf: matches!(l.source, LinkageSource::Urdf { .. }),
        names: s.style.urdf.as_ref().map(|u| u.names),
        axis: l.joints.each_ref().map(|j| j.axis_sign),
        offset: l.joints.each_ref().map(|j| j.angle_offset),
        limits: l.joints.each_ref().map(|j| (j.lower, j.upper)),
        across_plus_90: l.joints.each_ref().map(|j| j.lower < half && half < j.upper),
        across_minus_90: l.joints.each_ref().map(|j| j.lower < -half && -half < j.upper),
        turned: [l.joints[1].origin[1] != 0.0, l.joints[2].origin[1] != 0.0, l.tip[1] != 0.0],
        tip_z: l.tip[1],
        extends_ccw: design::extends_ccw(spec),
        holds_by_push: s.margins.gravity.each_ref().map(|g| g.force > 0.0),
        right_assembly: matches!(&spec.cylinders[2].linkage, CylinderLinkage::FourBar(f) if f.assembly == Assembly::Right),
        base_pin_on_child,
        ground: s.choices.ground,
        base_height: s.conventions.base_height,
        class_t: round2(link_mass / s.physical.pc05_link_mass * design::PC05_CLASS_KG / 1e3),
        link_mass,
        draw: s.draw,
        metric_units: s.style.metric,
        pitched_tensors: s.style.tensor.is_some(),
    }
}

/// The seed's spec exercises what its choices asked for.
pub fn check_intent(proto: &Proto, s: &Seed) -> Result<(), String> {
    let a = attributes(s);
    let ch = &s.choices;
    let mut wrong = Vec::new();
    if a.urdf != ch.urdf {
        wrong.push(format!("urdf {} (asked {})", a.urdf, ch.urdf));
    }
    for k in 0..3 {
        if a.axis[k] != ch.axis[k] {
            wrong.push(format!("{} axis {} (asked {})", JOINT[k], a.axis[k], ch.axis[k]));
        }
        if (a.offset[k] != 0.0) != ch.offset_nonzero[k] {
            wrong.push(format!(
                "{} offset {} (asked a {} one)",
                JOINT[k],
                a.offset[k],
                if ch.offset_nonzero[k] { "non-zero" } else { "zero" }
            ));
        }
        if a.turned[k] != ch.turned[k] {
            wrong.push(format!("{} frame turned {} (asked {})", JOINT[k], a.turned[k], ch.turned[k]));
        }
        let ccw = proto.extends_ccw[k] ^ ch.other_side[k] ^ (k == 2 && ch.right_assembly);
        if a.extends_ccw[k] != ccw {
            wrong.push(format!(
                "the {} cylinder's extension turns it {} (asked the other way)",
                JOINT[k],
                if a.extends_ccw[k] { "ccw" } else { "cw" }
            ));
        }
    }
    if a.right_assembly != ch.right_assembly {
        wrong.push(format!("four-bar assembled right {} (asked {})", a.right_assembly, ch.right_assembly));
    }
    if a.base_pin_on_child != ch.base_pin_on_child {
        wrong.push(format!("base pins on the child {} (asked {})", a.base_pin_on_child, ch.base_pin_on_child));
    }
    let class = a.link_mass * design::PC05_CLASS_KG / s.physical.pc05_link_mass / 1e3;
    if (class / ch.class_t - 1.0).abs() > 2e-3 {
        wrong.push(format!("class {class} t (asked {} t)", ch.class_t));
    }
    if wrong.is_empty() {
        Ok(())
    } else {
        Err(format!("the spec does not exercise what the seed asked: {}", wrong.join("; ")))
    }
}

/// Two significant digits.
fn round2(x: f64) -> f64 {
    let scale = 10f64.powi(1 - x.abs().log10().floor() as i32);
    (x * scale).round() / scale
}

fn signs(axis: &[f64; 3]) -> String {
    axis.map(|s| if s > 0.0 { "+" } else { "−" }).join(" ")
}

fn offsets(o: &[f64; 3]) -> String {
    o.map(|x| if x == 0.0 { "0".to_owned() } else { format!("{:.1}", x / DEG) }).join(" / ")
}

fn across(a: &Attributes) -> String {
    let mut v = Vec::new();
    for k in 0..3 {
        if a.across_plus_90[k] {
            v.push(format!("{} +90", JOINT[k]));
        }
        if a.across_minus_90[k] {
            v.push(format!("{} −90", JOINT[k]));
        }
    }
    if v.is_empty() { "–".to_owned() } else { v.join(", ") }
}

fn turned(a: &Attributes) -> String {
    let v: Vec<&str> = (0..3).filter(|k| a.turned[*k]).map(|k| ["boom", "arm", "bucket (tip z)"][k]).collect();
    if v.is_empty() { "–".to_owned() } else { v.join(", ") }
}

fn ground(a: &Attributes) -> String {
    match a.ground {
        Ground::At => "at the ground".to_owned(),
        Ground::Above => format!("{} m above", a.base_height),
        Ground::Below => format!("{} m below", -a.base_height),
    }
}

/// The per-seed table (Markdown).
pub fn table(all: &[Attributes]) -> String {
    let mut o = String::new();
    let _ = writeln!(
        o,
        "| seed | test | linkage | class | axes b a k | offsets b / a / k [deg] | ranges across ±90° | frames turned | extension turns b a k (gravity held by) | four-bar | two-pin base pins | base frame |"
    );
    let _ = writeln!(o, "|---|---|---|---|---|---|---|---|---|---|---|---|");
    for a in all {
        let turns = a.extends_ccw.map(|c| if c { "ccw" } else { "cw" }).join(" ");
        let held = a.holds_by_push.map(|p| if p { "push" } else { "pull" }).join(" ");
        let _ = writeln!(
            o,
            "| {:02} | {} | {} | {} t | {} | {} | {} | {} | {turns} ({held}) | {} | {} | {} |",
            a.seed,
            crate::render::part(a.seed),
            match a.names {
                Some(n) => format!("URDF ({n})"),
                None => "YAML".to_owned(),
            },
            a.class_t,
            signs(&a.axis),
            offsets(&a.offset),
            across(a),
            turned(a),
            if a.right_assembly { "right" } else { "left" },
            if a.base_pin_on_child { "child" } else { "parent" },
            ground(a),
        );
    }
    o
}

fn list(seeds: impl Iterator<Item = u64>) -> String {
    let v: Vec<String> = seeds.map(|s| format!("{s:02}")).collect();
    if v.is_empty() { "none".to_owned() } else { v.join(", ") }
}

/// An item of the checklist: its values, each with the seeds that exercise it.
type Row = (String, Vec<(String, Vec<u64>)>);

/// The list, each item with the seeds that exercise each of its values; an error
/// names every value no seed exercises.
pub fn checklist(all: &[Attributes]) -> Result<String, String> {
    let mut rows: Vec<Row> = Vec::new();
    let by = |f: &dyn Fn(&Attributes) -> bool| all.iter().filter(|a| f(a)).map(|a| a.seed).collect::<Vec<_>>();
    for k in 0..3 {
        rows.push((
            format!("{} joint axis", JOINT[k]),
            vec![
                ("+1 (URDF 0 −1 0)".into(), by(&|a| a.axis[k] > 0.0)),
                ("−1 (URDF 0 1 0)".into(), by(&|a| a.axis[k] < 0.0)),
            ],
        ));
    }
    let combinations: Vec<(String, Vec<u64>)> = (0..8)
        .map(|c: usize| {
            let want = [0, 1, 2].map(|k| if c >> k & 1 == 1 { -1.0 } else { 1.0 });
            (signs(&want), by(&|a| a.axis == want))
        })
        .collect();
    rows.push(("the three axes together".into(), combinations));
    rows.push((
        "linkage".into(),
        vec![("YAML".into(), by(&|a| !a.urdf)), ("URDF + YAML sidecar".into(), by(&|a| a.urdf))],
    ));
    rows.push((
        "URDF link, joint and tip names unlike ours".into(),
        all.iter().filter_map(|a| a.names.map(|n| (n.to_owned(), vec![a.seed]))).collect(),
    ));
    rows.push((
        "four-bar assembly".into(),
        vec![("left".into(), by(&|a| !a.right_assembly)), ("right".into(), by(&|a| a.right_assembly))],
    ));
    for k in 0..3 {
        rows.push((
            format!("{} cylinder's side of its joint", JOINT[k]),
            vec![
                ("extension turns it ccw".into(), by(&|a| a.extends_ccw[k])),
                ("extension turns it cw".into(), by(&|a| !a.extends_ccw[k])),
            ],
        ));
    }
    rows.push((
        "two-pin base pins".into(),
        vec![
            ("on the parent".into(), by(&|a| !a.base_pin_on_child)),
            ("on the child".into(), by(&|a| a.base_pin_on_child)),
        ],
    ));
    rows.push((
        "base frame".into(),
        vec![
            ("above the ground".into(), by(&|a| a.ground == Ground::Above)),
            ("at the ground".into(), by(&|a| a.ground == Ground::At)),
            ("below the ground".into(), by(&|a| a.ground == Ground::Below)),
        ],
    ));
    rows.push((
        "tip z offset".into(),
        vec![("none".into(), by(&|a| a.tip_z == 0.0)), ("non-zero".into(), by(&|a| a.tip_z != 0.0))],
    ));
    for k in 0..2 {
        rows.push((
            format!("{} frame turned (the next pin off its x axis)", JOINT[k]),
            vec![("no".into(), by(&|a| !a.turned[k])), ("yes".into(), by(&|a| a.turned[k]))],
        ));
    }
    for k in 0..3 {
        rows.push((
            format!("{} angle offset", JOINT[k]),
            vec![("zero".into(), by(&|a| a.offset[k] == 0.0)), ("non-zero".into(), by(&|a| a.offset[k] != 0.0))],
        ));
    }
    rows.push((
        "a joint range across ±π/2".into(),
        vec![
            ("across +90°".into(), by(&|a| a.across_plus_90.iter().any(|x| *x))),
            ("across −90°".into(), by(&|a| a.across_minus_90.iter().any(|x| *x))),
        ],
    ));
    for k in 0..3 {
        rows.push((
            format!("{} range", JOINT[k]),
            vec![
                ("across +90°".into(), by(&|a| a.across_plus_90[k])),
                ("across −90°".into(), by(&|a| a.across_minus_90[k])),
            ],
        ));
    }
    let lightest = all.iter().map(|a| a.class_t).fold(f64::INFINITY, f64::min);
    let heaviest = all.iter().map(|a| a.class_t).fold(0.0, f64::max);
    rows.push((
        "machine class".into(),
        vec![
            (format!("{lightest} t (the lightest)"), by(&|a| a.class_t == lightest)),
            (format!("{heaviest} t (the heaviest)"), by(&|a| a.class_t == heaviest)),
        ],
    ));
    let mut missing = Vec::new();
    let mut o = String::new();
    let _ = writeln!(o, "| item | value: seeds |");
    let _ = writeln!(o, "|---|---|");
    for (item, values) in &rows {
        let cells: Vec<String> = values
            .iter()
            .map(|(v, seeds)| {
                if seeds.is_empty() {
                    missing.push(format!("{item}: {v}"));
                }
                if v.is_empty() { list(seeds.iter().copied()) } else { format!("{v}: {}", list(seeds.iter().copied())) }
            })
            .collect();
        let _ = writeln!(o, "| {item} | {} |", cells.join("; "));
    }
    // Not items of the list, but worth knowing where they are.
    let beyond_half_turn = |l: &(f64, f64)| l.0 < -std::f64::consts::PI || l.1 > std::f64::consts::PI;
    let extra: Vec<(&str, Vec<u64>)> = vec![
        ("(also) a joint limit beyond ±180°", by(&|a| a.limits.iter().any(beyond_half_turn))),
        ("(also) the bucket axis −1 without an angle offset", by(&|a| a.axis[2] < 0.0 && a.offset[2] == 0.0)),
        ("(also) mm, deg, bar, t (the others m, rad, MPa, kg)", by(&|a| a.metric_units)),
        (
            "(also) inertia tensors in pitched frames (YAML inertia_tensor, URDF inertial rpy)",
            by(&|a| a.pitched_tensors),
        ),
    ];
    for (item, seeds) in extra {
        let _ = writeln!(o, "| {item} | {} |", list(seeds.into_iter()));
    }
    if lightest > 0.5 || heaviest < 50.0 {
        missing.push(format!("machine class: {lightest} t to {heaviest} t does not span 0.5 t to 50 t"));
    }
    if missing.is_empty() { Ok(o) } else { Err(format!("the zoo does not cover:\n  {}", missing.join("\n  "))) }
}
