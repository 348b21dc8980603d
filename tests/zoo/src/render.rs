//! The spec text of a seed (YAML, and the URDF of the URDF seeds), with its header comment.

use std::fmt::Write as _;

use excavator_spec::ir::{Assembly, BoundaryLayer, CylinderLinkage, MachineSpec, Pin, round_sig};

use crate::design::{Choices, Conventions, Ground, Physical, Sizing};
use crate::geometry::{V2, rot, sub};
use crate::rng::Rng;
use excavator_scaffold::text::{align, can_section, quoted, valve};

/// Where comments start.
const COMMENT_COLUMN: usize = 44;

const DEG: f64 = std::f64::consts::PI / 180.0;

/// The URDF of a URDF seed: names and the extra frames around the chain.
#[derive(Clone, Debug)]
pub struct UrdfStyle {
    pub file: String,
    /// What the names are like.
    pub names: &'static str,
    /// Base, boom, arm and bucket links.
    pub links: [String; 4],
    /// Boom, arm and bucket joints.
    pub joints: [String; 3],
    pub tip: String,
    /// An undercarriage link below the base link, joined by a swing joint about z.
    pub swing: bool,
    /// A cab fixed to the base link and a side cutter fixed to the bucket link.
    pub extras: bool,
    /// The tip hangs from the bucket through an intermediate fixed frame at this point of
    /// the bucket frame, turned by this angle.
    pub tip_chain: Option<(V2, f64)>,
}

/// How the spec is written.
#[derive(Clone, Debug)]
pub struct Style {
    /// mm, deg and bar (else m, rad and MPa).
    pub metric: bool,
    /// Inertias as tensors in a frame pitched by these angles (YAML `inertia_tensor`, URDF
    /// `<inertial>` rpy), else YAML `pitch_inertia` and diagonal URDF tensors.
    pub tensor: Option<[f64; 3]>,
    pub base_pin_on_child: bool,
    pub urdf: Option<UrdfStyle>,
}

/// The URDF name styles, one per URDF seed: (what they are like, base, boom, arm, bucket
/// links, boom, arm, bucket joints, tip).
const NAMES: [(&str, [&str; 4], [&str; 3], &str); 8] = [
    (
        "another excavator's",
        ["chassis", "boom_link_1", "stick", "shovel"],
        ["swing_to_boom", "boom_to_stick", "stick_to_shovel"],
        "cutting_edge",
    ),
    (
        "capitalised, joints named as their links",
        ["UpperStructure", "Boom", "Arm", "Bucket"],
        ["Boom", "Arm", "Bucket"],
        "Tip",
    ),
    ("hyphenated", ["base-frame", "boom-1", "dipper-arm", "bucket-2"], ["j-1", "j-2", "j-3"], "edge-M"),
    ("the paper's symbols", ["L0", "L1", "L2", "L3"], ["q2", "q3", "q4"], "O4"),
    (
        "German, not ASCII",
        ["Oberwagen", "Ausleger", "Löffelstiel", "Löffel"],
        ["Auslegergelenk", "Stielgelenk", "Löffelgelenk"],
        "Schneide",
    ),
    (
        "ROS namespaces",
        ["excavator/base_link", "excavator/boom", "excavator/arm", "excavator/bucket"],
        ["excavator/boom_joint", "excavator/arm_joint", "excavator/bucket_joint"],
        "excavator/bucket_tip",
    ),
    (
        "the zoo's own role names, each on another body",
        ["bucket", "base", "boom", "arm"],
        ["arm", "bucket", "boom"],
        "arm_tip",
    ),
    (
        "with spaces",
        ["Upper structure", "Main boom", "Dipper stick", "GP bucket"],
        ["boom foot pin", "arm pin", "bucket pin"],
        "bucket teeth",
    ),
];

fn round_to(x: f64, decimals: i32) -> f64 {
    let s = 10f64.powi(decimals);
    let r = (x * s).round() / s;
    if r == 0.0 { 0.0 } else { r }
}

/// Six significant digits.
fn sig6(x: f64) -> f64 {
    if x == 0.0 || !x.is_finite() {
        return x;
    }
    round_to(x, 5 - x.abs().log10().floor() as i32)
}

impl Style {
    /// The style of seed `ch`, drawn where the choices leave it open.
    pub fn draw(ch: &Choices, name: &str, ph: &Physical, rng: &mut Rng) -> Style {
        let pitch = |rng: &mut Rng| round_to(rng.uniform(-40.0, 40.0) * DEG, 6);
        let tensor = ch.tensor.then(|| [pitch(rng), pitch(rng), pitch(rng)]);
        let urdf = ch.urdf.then(|| {
            let k = (ch.seed % 8) as usize;
            let (names, links, joints, tip) = NAMES[k];
            // Pitched only where the tip has a z offset anyway: the rounded numbers of a
            // pitched chain would give every other tip one of a few µm.
            let tip_chain = (k % 4 >= 2).then(|| {
                let at = [round_to(0.55 * ph.length[2], 6), round_to(0.08 * ph.lambda, 6)];
                (at, if ch.turned[2] { round_to(rng.uniform(-0.6, 0.6), 6) } else { 0.0 })
            });
            UrdfStyle {
                file: format!("{name}.urdf"),
                names,
                links: links.map(String::from),
                joints: joints.map(String::from),
                tip: tip.to_owned(),
                swing: k.is_multiple_of(2),
                extras: k % 3 != 1,
                tip_chain,
            }
        });
        Style { metric: ch.metric_units, tensor, base_pin_on_child: ch.base_pin_on_child, urdf }
    }

    /// The canonical frames' style (for the in-memory comparison).
    pub fn canonical() -> Style {
        Style { metric: false, tensor: None, base_pin_on_child: false, urdf: None }
    }

    /// An angle as the spec will read it back: 1e-4 deg in degrees, 1e-6 rad in radians.
    pub fn round_angle(&self, x: f64) -> f64 {
        if self.metric && self.urdf.is_none() { round_to(x / DEG, 4) * DEG } else { round_to(x, 6) }
    }

    fn len(&self, x: f64) -> String {
        if self.metric { format!("{} mm", round_to(x * 1e3, 2)) } else { format!("{} m", round_to(x, 5)) }
    }

    fn point(&self, p: V2) -> String {
        format!("[{}, {}]", self.len(p[0]), self.len(p[1]))
    }

    fn angle(&self, x: f64) -> String {
        if self.metric { format!("{} deg", round_to(x / DEG, 4)) } else { format!("{} rad", round_to(x, 6)) }
    }

    fn mass(&self, x: f64) -> String {
        if self.metric && x >= 1e3 { format!("{} t", round_sig(x / 1e3)) } else { format!("{} kg", round_sig(x)) }
    }

    fn pressure(&self, p: f64) -> String {
        if self.metric { format!("{} bar", round_sig(p / 1e5)) } else { format!("{} MPa", round_sig(p / 1e6)) }
    }
}

/// What the second pass knows.
#[derive(Clone, Debug, Default)]
pub struct Notes {
    /// The sizing (none in the first pass, whose cylinders are the PC05's placeholders).
    pub sizing: Option<Sizing>,
    /// Which draw of the seed's stream this is.
    pub draw: usize,
}

fn xml(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

const JOINT: [&str; 3] = ["boom", "arm", "bucket"];

fn sign(s: f64) -> &'static str {
    if s > 0.0 { "+1" } else { "-1" }
}

fn turn(ccw: bool) -> &'static str {
    if ccw { "counterclockwise" } else { "clockwise" }
}

/// The seed's part of the zoo's tests (`tests/zoo/tests/<part>.rs`).
pub fn part(seed: u64) -> String {
    let letter = char::from(b'a' + u8::try_from(seed / crate::SEEDS_PER_PART).unwrap_or(25).min(25));
    format!("zoo_{letter}")
}

/// Everything the text needs.
pub struct Context<'a> {
    pub spec: &'a MachineSpec,
    pub choices: &'a Choices,
    pub physical: &'a Physical,
    pub conventions: &'a Conventions,
    pub style: &'a Style,
    pub notes: &'a Notes,
    /// The PC05's cylinder directions (extension turns the joint counterclockwise).
    pub proto_ccw: [bool; 3],
}

/// The YAML and, for a URDF seed, the URDF.
pub fn spec(cx: &Context) -> (String, Option<String>) {
    let yaml = align(&yaml(cx), COMMENT_COLUMN);
    let urdf = cx.style.urdf.as_ref().map(|u| urdf(cx, u));
    (yaml, urdf)
}

/// The conventions this seed exercises, one line per item (for the header).
fn conventions(cx: &Context) -> Vec<(String, String)> {
    let (s, ch, cv, st, ph) = (cx.spec, cx.choices, cx.conventions, cx.style, cx.physical);
    let l = &s.linkage;
    let mut out = Vec::new();
    out.push((
        "linkage".to_owned(),
        match &st.urdf {
            Some(u) => format!(
                "URDF {} with this YAML sidecar; names {}: links {}, joints {}, tip {}{}{}{}",
                u.file,
                u.names,
                u.links.iter().map(|n| quoted(n)).collect::<Vec<_>>().join(", "),
                u.joints.iter().map(|n| quoted(n)).collect::<Vec<_>>().join(", "),
                quoted(&u.tip),
                if u.swing { "; an undercarriage below the base link on a swing joint about z" } else { "" },
                if u.extras { "; a cab fixed to the base link, a side cutter fixed to the bucket" } else { "" },
                match u.tip_chain {
                    Some((_, a)) if a != 0.0 => "; the tip through an intermediate fixed frame, pitched",
                    Some(_) => "; the tip through an intermediate fixed frame",
                    None => "",
                },
            ),
            None => "written out in YAML".to_owned(),
        },
    ));
    out.push((
        "joint axes".to_owned(),
        (0..3)
            .map(|k| {
                let urdf = if st.urdf.is_some() {
                    format!(" (axis xyz=\"0 {} 0\")", if cv.axis[k] > 0.0 { -1 } else { 1 })
                } else {
                    String::new()
                };
                format!("{} {}{urdf}", JOINT[k], sign(cv.axis[k]))
            })
            .collect::<Vec<_>>()
            .join(", "),
    ));
    out.push((
        "angle offsets".to_owned(),
        (0..3)
            .map(|k| {
                if cv.offset[k] == 0.0 {
                    format!("{} none", JOINT[k])
                } else {
                    format!("{} {:.2} deg", JOINT[k], cv.offset[k] / DEG)
                }
            })
            .collect::<Vec<_>>()
            .join(", "),
    ));
    out.push((
        "joint ranges".to_owned(),
        (0..3)
            .map(|k| {
                let j = &l.joints[k];
                let half = std::f64::consts::FRAC_PI_2;
                let across: Vec<&str> = [(half, "+90"), (-half, "-90")]
                    .iter()
                    .filter(|(a, _)| j.lower < *a && *a < j.upper)
                    .map(|(_, n)| *n)
                    .collect();
                let across =
                    if across.is_empty() { String::new() } else { format!(" across {} deg", across.join(" and ")) };
                format!("{} {:.1}…{:.1} deg{across}", JOINT[k], j.lower / DEG, j.upper / DEG)
            })
            .collect::<Vec<_>>()
            .join(", "),
    ));
    let frames: Vec<String> = (0..3)
        .map(|b| {
            let what =
                ["the arm pin off its x axis", "the bucket pin off its x axis", "the tip off its x axis: a z offset"]
                    [b];
            if cv.psi[b] == 0.0 {
                format!("{} as the PC05's", JOINT[b])
            } else {
                format!("{} turned {:.2} deg ({what})", JOINT[b], cv.psi[b] / DEG)
            }
        })
        .collect();
    out.push(("body frames".to_owned(), frames.join(", ")));
    let dir = |k: usize| cx.proto_ccw[k] ^ ch.other_side[k] ^ (k == 2 && ch.right_assembly);
    let mut cyl: Vec<String> = (0..2)
        .map(|k| {
            format!(
                "{}: on {} side of its joint, extension turns it {}",
                JOINT[k],
                if ch.other_side[k] { "the other" } else { "the PC05's" },
                turn(dir(k))
            )
        })
        .collect();
    cyl.push(format!(
        "bucket: four-bar assembled {}, the cylinder's base pin on {} side of the H-link, extension turns the bucket {}",
        if ch.right_assembly { "right" } else { "left" },
        if ch.other_side[2] { "the other" } else { "the PC05's" },
        turn(dir(2))
    ));
    cyl.push(if st.base_pin_on_child {
        "the two-pin cylinders' base pins on the child bodies, rod pins on the parents".to_owned()
    } else {
        "the two-pin cylinders' base pins on the parent bodies".to_owned()
    });
    out.push(("cylinders".to_owned(), cyl.join("; ")));
    let h = cv.base_height;
    out.push((
        "base frame".to_owned(),
        match ch.ground {
            Ground::At => "on the ground (base_height 0)".to_owned(),
            Ground::Above => format!("{h} m above the ground (base_height {h} m)"),
            Ground::Below => format!("{} m below the ground (base_height {h} m)", -h),
        },
    ));
    let links: f64 = l.links.iter().map(|b| b.mass).sum();
    out.push((
        "class".to_owned(),
        format!(
            "{} t: boom, arm and bucket {} kg, the PC05's 299.2 kg for its 1.5 t × {} (class = link masses × 1.5 t / 299.2 kg)",
            ch.class_t,
            round_sig(links),
            round_sig(ph.mu)
        ),
    ));
    out.push((
        "units".to_owned(),
        format!(
            "{}; inertias {}",
            if st.metric { "mm, deg, bar, t" } else { "m, rad, MPa, kg" },
            match (st.tensor.is_some(), st.urdf.is_some()) {
                (false, _) => "as pitch_inertia / diagonal tensors",
                (true, false) => "as inertia_tensor in pitched principal axes",
                (true, true) => "in pitched <inertial> frames",
            }
        ),
    ));
    out
}

/// Wraps `text` into comment lines of at most 96 columns, the first after `first`, the
/// others indented by `indent`.
fn wrap(first: &str, indent: usize, text: &str) -> String {
    let mut out = String::new();
    let mut line = format!("#   {first}");
    let width = 96;
    for word in text.split(' ') {
        if line.chars().count() + 1 + word.chars().count() > width && line.trim_end().len() > first.len() + 4 {
            out.push_str(line.trim_end());
            out.push('\n');
            line = format!("#   {}", " ".repeat(indent));
        }
        line.push_str(word);
        line.push(' ');
    }
    out.push_str(line.trim_end());
    out.push('\n');
    out
}

fn header(cx: &Context) -> String {
    let ch = cx.choices;
    let ph = cx.physical;
    let name = crate::design::name(ch.seed);
    let part = part(ch.seed);
    let mut o = String::new();
    let _ = writeln!(o, "# {name} of the machine zoo, generated by `cargo run -p excavator-zoo --bin write-zoo`");
    let _ = writeln!(
        o,
        "# (tests/zoo/src) from seed {}: a test fixture, not a real machine. Do not edit it: change",
        ch.seed
    );
    let _ =
        writeln!(o, "# the generator and rerun it. tests/zoo/tests/{part}.rs compiles it with excavator::machine!;");
    let _ = writeln!(o, "# `cargo test -p excavator-zoo {name}::` runs its generated self-tests alone.");
    let _ = writeln!(o, "#");
    let _ = writeln!(o, "# Conventions it exercises (docs/conventions.md; tests/zoo/README.md has the zoo's table):");
    for (item, text) in conventions(cx) {
        o.push_str(&wrap(&format!("{item:<14}"), 14, &text));
    }
    let sizing = cx.notes.sizing.clone().unwrap_or_default();
    let q = sizing.moving_mass_pose.map(|x| round_sig(x / DEG));
    let text = format!(
        "The machine is the PC05 of machine-specs/pc05.yaml in its own frames (each link's x axis towards the next joint or the tip, axes +1, no offsets, the base frame on the ground), with every link length, the boom foot and each tip distance drawn within ±10 % (the boom foot's x ±20 %), each link mass within ±15 % (its inertia with its mass and length²), the centres of mass within ±5 % along and ±10 % across the link, the joint limits within ±3°, and the cylinder pins within ±5 % in distance and ±1.1° in direction from their joints (the four-bar's G ±3 % and ±0.7°, its J, K and link lengths ±1 % and ±0.2°), each joint's child-side pins turned with its range; all of it then scaled by λ = {lambda} (lengths × λ, masses × λ³, inertias × λ⁵) so that the link masses are the class's. A cylinder on the other side of its joint is the PC05's reflected across its joint line at mid-range (two-pin: the child pin across the line from the joint through the parent pin; four-bar: G across the line through J that halves H's swing), which keeps the pin-to-pin lengths over the range and reverses the cylinder's direction; the right-assembled four-bar is the left one mirrored across the arm's x axis, its bucket-link pin turned by −(lower + upper) so that the range gives the same lengths. The conventions above then write that same machine: turned frames with their points turned back, axis −1 with the limits negated and swapped, offsets that move a joint's range across ±90°, the base frame's points moved by its height. The generator checks that the written machine is the canonical one (tip, cylinder lengths, D, G and moment arms at 24 poses).",
        lambda = round_sig(ph.lambda),
    );
    let _ = writeln!(o, "#");
    let _ = writeln!(
        o,
        "# How the numbers were made (draw {} of the seed's SplitMix64 stream; tests/zoo/src/design.rs):",
        cx.notes.draw
    );
    o.push_str(&wrap("", 0, &text));
    let text = format!(
        "Cylinders, hydraulics and gains as `excavator new` fits them (runtime/cli/src/new_machine.rs): strokes and retracted lengths from the pin-to-pin lengths over each joint range with {spare} % of the change spare at either end; bores for gravity margins (A·P_S over the largest static ram force) drawn within ±10 % of the PC05's ({m0}, {m1}, {m2}; the check prints the result), the PC05's rod/bore ratios; moving masses D_kk/(dy/dθ_k)² at the middle of the joint ranges ({q0}, {q1}, {q2}) deg; supply pressure the PC05's 160 bar × (class / 1.5 t)^0.2, relief in the PC05's ratio; hoses × λ³, friction × the head-area ratio (viscous also / √λ), valves the PC05's rated flow × head-area ratio × √λ; gains the PC05's closed-loop dynamics with every frequency × f = 1/√λ_r = {f} (λ_r = {lr}, the reach ratio; dynamic similarity) and target masses × μ = {mu} (× μλ_r² on θ_O4); the CAN layout the PC05's with ranges for this machine's forces, strokes, pressures and joint limits.",
        spare = crate::design::STROKE_SPARE * 100.0,
        m0 = round_sig(ph.margin[0]),
        m1 = round_sig(ph.margin[1]),
        m2 = round_sig(ph.margin[2]),
        q0 = q[0],
        q1 = q[1],
        q2 = q[2],
        f = round_sig(sizing.f),
        lr = round_sig(sizing.reach_ratio),
        mu = round_sig(ph.mu),
    );
    o.push_str(&wrap("", 0, &text));
    o
}

fn yaml(cx: &Context) -> String {
    let (s, st) = (cx.spec, cx.style);
    let l = &s.linkage;
    let mut o = header(cx);
    let _ = write!(
        o,
        "\nmachine:\n  name: {}\n  description: {}\n  gravity: [0, 0, -9.81 m/s^2]\u{1}EST: standard gravity, machine standing level\n\n",
        s.name,
        quoted(&s.description)
    );
    let _ = writeln!(o, "linkage:");
    match &st.urdf {
        Some(u) => {
            let _ = writeln!(o, "  urdf: {}\u{1}the boom, arm and bucket and their mass properties", u.file);
            let j = &u.joints;
            let _ = writeln!(
                o,
                "  joints: {{ boom: {}, arm: {}, bucket: {} }}",
                quoted(&j[0]),
                quoted(&j[1]),
                quoted(&j[2])
            );
            let _ = writeln!(o, "  tip_frame: {}", quoted(&u.tip));
        }
        None => {
            for k in 0..3 {
                let j = &l.joints[k];
                let b = &l.links[k];
                let _ = writeln!(o, "  {}:", JOINT[k]);
                let _ = writeln!(o, "    joint:");
                let _ =
                    writeln!(o, "      origin: {}\u{1}in the {} frame", st.point(j.origin), ["base", "boom", "arm"][k]);
                if j.angle_offset != 0.0 {
                    let _ = writeln!(o, "      angle_offset: {}", st.angle(j.angle_offset));
                }
                let _ = writeln!(o, "      axis: {}", if j.axis_sign > 0.0 { 1 } else { -1 });
                let _ = writeln!(o, "      lower: {}", st.angle(j.lower));
                let _ = writeln!(o, "      upper: {}", st.angle(j.upper));
                let _ = writeln!(o, "    mass: {}\u{1}DER: the PC05's, drawn, × λ³", st.mass(b.mass));
                let _ = writeln!(o, "    centre_of_mass: {}", st.point(b.centre_of_mass));
                match st.tensor {
                    None => {
                        let _ = writeln!(
                            o,
                            "    pitch_inertia: {} kg m^2\u{1}DER: about the centre of mass",
                            round_sig(b.pitch_inertia)
                        );
                    }
                    Some(p) => {
                        let t = pitched_tensor(b.pitch_inertia, p[k]);
                        let _ = writeln!(
                            o,
                            "    inertia_tensor: [[{}, 0, {}], [0, {}, 0], [{}, 0, {}]]\u{1}EST: a plate's (0.1, 1, 0.95) I_yy, principal axes pitched {:.1} deg",
                            t[0][0],
                            t[0][2],
                            t[1][1],
                            t[2][0],
                            t[2][2],
                            p[k] / DEG
                        );
                    }
                }
            }
            let _ = writeln!(o, "  tip: {}\u{1}in the bucket frame", st.point(l.tip));
        }
    }
    if let Some(b) = &l.bucket {
        let _ = writeln!(o, "  bucket_width: {}\u{1}DER: the PC05's × λ", st.len(b.width));
        let _ = writeln!(o, "  bucket_capacity: {} m^3\u{1}DER: the PC05's × λ³", round_sig(b.capacity));
    }
    let _ = writeln!(o, "  base_height: {} m\u{1}the base frame's height above the ground", cx.conventions.base_height);
    let _ = writeln!(o, "\ncylinders:");
    let body = &l.body_names;
    let pin = |p: &Pin| format!("{{ link: {}, at: {} }}", quoted(&body[p.body.index()]), st.point(p.at));
    let sized = cx.notes.sizing.is_some();
    let label = |what: &str| if sized { what.to_owned() } else { "placeholder of the first pass".to_owned() };
    for (i, c) in s.cylinders.iter().enumerate() {
        let _ = writeln!(o, "  {}:", JOINT[i]);
        match &c.linkage {
            CylinderLinkage::TwoPin { base, rod } => {
                let _ = writeln!(o, "    base_pin: {}\u{1}DER: the PC05's pin, drawn and scaled (header)", pin(base));
                let _ = writeln!(o, "    rod_pin: {}", pin(rod));
            }
            CylinderLinkage::FourBar(f) => {
                let _ = writeln!(o, "    base_pin: {}\u{1}DER: the PC05's G, drawn and scaled (header)", pin(&f.base));
                let _ = writeln!(o, "    four_bar:");
                let _ = writeln!(o, "      h_link_pivot: {}", pin(&f.h_link_pivot));
                let _ = writeln!(o, "      h_link_length: {}", st.len(f.h_link_length));
                let _ = writeln!(o, "      bucket_link_pin: {}", pin(&f.bucket_link_pin));
                let _ = writeln!(o, "      bucket_link_length: {}", st.len(f.bucket_link_length));
                let side = match f.assembly {
                    Assembly::Left => "left",
                    Assembly::Right => "right",
                };
                let _ = writeln!(o, "      assembly: {side}");
            }
        }
        let _ = writeln!(
            o,
            "    bore: {}\u{1}{}",
            st.len(c.bore),
            label(&format!("DER: a gravity margin of {}", round_sig(cx.physical.margin[i])))
        );
        let _ = writeln!(o, "    rod_diameter: {}\u{1}DER: the PC05's rod/bore ratio", st.len(c.rod_diameter));
        let _ = writeln!(
            o,
            "    stroke: {}\u{1}{}",
            st.len(c.stroke),
            label("DER: the pin-to-pin length change over the range, with spare")
        );
        let _ = writeln!(
            o,
            "    retracted_length: {}\u{1}{}",
            st.len(c.retracted_length),
            label("DER: the shortest pin-to-pin length, less the spare")
        );
        let _ = writeln!(o, "    hose_volume: {} L\u{1}DER: the PC05's × λ³", round_sig(c.hose_volume * 1e3));
        let _ = writeln!(
            o,
            "    moving_mass: {} kg\u{1}{}",
            round_sig(c.moving_mass),
            label("DER: D_kk/(dy/dθ_k)² at mid-range")
        );
        let _ = writeln!(o, "    friction:");
        let _ = writeln!(o, "      coulomb: {} N\u{1}DER: the PC05's × head-area ratio", round_sig(c.friction.coulomb));
        let _ = writeln!(
            o,
            "      viscous: {} N s/m\u{1}DER: the PC05's × head-area ratio / √λ",
            round_sig(c.friction.viscous)
        );
        let _ = writeln!(o, "      breakaway: {} N", round_sig(c.friction.breakaway));
        let _ = writeln!(o, "      breakaway_velocity: {} m/s", round_sig(c.friction.breakaway_velocity));
        let _ = writeln!(o, "    load_pin: {}", c.load_pin);
        valve(&mut o, "    valve:", &c.valve, "DER: the PC05's rated flow × head-area ratio × √λ");
    }
    let h = &s.hydraulics;
    let _ = write!(
        o,
        "\nhydraulics:\n  supply_pressure: {}\u{1}DER: the PC05's × (class / 1.5 t)^0.2\n  tank_pressure: 0 bar\n  relief_pressure: {}\n  bulk_modulus: {} GPa\n  internal_leakage: {:e} m^3/(s Pa)\n",
        st.pressure(h.supply_pressure),
        st.pressure(h.relief_pressure),
        round_sig(h.bulk_modulus / 1e9),
        round_sig(h.internal_leakage)
    );
    valve(&mut o, "  valve:", &s.cylinders[1].valve, "the default valve: the arm cylinder's");
    controller(&mut o, s);
    can_section(&mut o, s, "DER: the PC05's layout with this machine's ranges");
    o
}

/// The tensor diag(0.1, 1, 0.95)·I_yy pitched by p (R_y(p) D R_y(p)ᵀ), rounded.
fn pitched_tensor(iyy: f64, p: f64) -> [[f64; 3]; 3] {
    let (s, c) = p.sin_cos();
    let (a, d) = (0.1 * iyy, 0.95 * iyy);
    let xx = round_sig(c * c * a + s * s * d);
    let zz = round_sig(s * s * a + c * c * d);
    let xz = round_sig(c * s * (d - a));
    [[xx, 0.0, xz], [0.0, round_sig(iyy), 0.0], [xz, 0.0, zz]]
}

fn controller(o: &mut String, s: &MachineSpec) {
    let c = &s.controller;
    let i = &c.impedance;
    let n4 = round_sig;
    let diag = |m: &[[f64; 3]; 3]| format!("[{}, {}, {}]", n4(m[0][0]), n4(m[1][1]), n4(m[2][2]));
    let three = |v: &[f64; 3]| format!("[{}, {}, {}]", n4(v[0]), n4(v[1]), n4(v[2]));
    let axes: Vec<&str> =
        ["x4", "z4", "theta_O4"].iter().zip(c.hybrid.force_axes).filter_map(|(a, on)| on.then_some(*a)).collect();
    let layer = match c.hydraulic.boundary_layer {
        BoundaryLayer::Sampled => "sampled".to_owned(),
        BoundaryLayer::Fixed(phi) => format!("{} m/s^2", n4(phi)),
    };
    let _ = write!(
        o,
        "
controller:\u{1}DER: the PC05's gains, scaled (header)
  sample_time: {} ms
  axis_sample_time: {} ms
  impedance:
    mass: {}\u{1}M_t × μ, × μλ_r² on θ_O4
    damping: {}\u{1}B_t × μf
    stiffness: {}\u{1}K_t × μf²
    switching_gain: {}
    tuning_gain_max: {}\u{1}× μf
    tuning_width: {}\u{1}× λ_r f, × f on θ_O4
  hydraulic:
    surface: {{ c1: {}, c2: {} }}\u{1}poles × f
    switching_gain: {} V
    fuzzy_gain: {} V
    boundary_layer: {layer}
  observer:
    l1: {}\u{1}× f
    l2: {}\u{1}× f²
    mu: {} m/s\u{1}× λ_r f
    gamma_e: {} m\u{1}× λ_r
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
}

/// The URDF of a URDF seed: the linkage of `cx.spec` in URDF terms (axis xyz = (0, −axis, 0),
/// origin pitch = −angle_offset, inertials at the centre of mass).
fn urdf(cx: &Context, u: &UrdfStyle) -> String {
    let s = cx.spec;
    let l = &s.linkage;
    let st = cx.style;
    let name = crate::design::name(cx.choices.seed);
    let n = |x: f64| sig6(x);
    let mut o = String::new();
    let _ = writeln!(o, "<?xml version=\"1.0\"?>");
    let text = format!(
        "The linkage of {name} of the machine zoo, generated by the write-zoo program of tests/zoo from seed {}: a test fixture, not a real machine ({name}.yaml is its sidecar and says how the numbers were made). Names: {}. A joint axis (0 -1 0) is axis +1 in YAML terms, (0 1 0) axis -1; an origin pitch p is the angle offset -p. ixx and izz are EST (a plate's 0.1 and 0.95 iyy); effort is A1 P_S times the largest moment arm over the joint range, velocity an EST nominal: the planar model uses neither.",
        cx.choices.seed, u.names
    );
    let lines = wrap("", 0, &text).replace("#   ", "     ");
    let _ = write!(o, "<!--{}", &lines[4..]);
    o.truncate(o.trim_end().len());
    o.push_str(" -->\n");
    let _ = writeln!(o, "<robot name=\"{name}\">");
    if u.swing {
        let _ = writeln!(o, "  <link name=\"undercarriage\"/>");
    }
    let _ = writeln!(o, "  <link name=\"{}\"/>", xml(&u.links[0]));
    for k in 0..3 {
        let b = &l.links[k];
        let pitch = st.tensor.map_or(0.0, |p| p[k]);
        let i = b.pitch_inertia;
        let _ = writeln!(o, "  <link name=\"{}\">", xml(&u.links[k + 1]));
        let _ = writeln!(o, "    <inertial>");
        let _ = writeln!(
            o,
            "      <origin xyz=\"{} 0 {}\" rpy=\"0 {} 0\"/>",
            n(b.centre_of_mass[0]),
            n(b.centre_of_mass[1]),
            pitch
        );
        let _ = writeln!(o, "      <mass value=\"{}\"/>", n(b.mass));
        let _ = writeln!(
            o,
            "      <inertia ixx=\"{}\" ixy=\"0\" ixz=\"0\" iyy=\"{}\" iyz=\"0\" izz=\"{}\"/>",
            n(0.1 * i),
            n(i),
            n(0.95 * i)
        );
        let _ = writeln!(o, "    </inertial>");
        let _ = writeln!(o, "  </link>");
    }
    if u.tip_chain.is_some() {
        let _ = writeln!(o, "  <link name=\"bucket_lip\"/>");
    }
    let _ = writeln!(o, "  <link name=\"{}\"/>", xml(&u.tip));
    if u.extras {
        let _ = writeln!(o, "  <link name=\"cab\"/>");
        let _ = writeln!(o, "  <link name=\"side_cutter\"/>");
    }
    if u.swing {
        let _ = writeln!(o, "  <joint name=\"swing\" type=\"revolute\">");
        let _ = writeln!(o, "    <origin xyz=\"0 0 {}\" rpy=\"0 0 0\"/>", n(0.3 * cx.physical.lambda));
        let _ = writeln!(o, "    <parent link=\"undercarriage\"/>");
        let _ = writeln!(o, "    <child link=\"{}\"/>", xml(&u.links[0]));
        let _ = writeln!(o, "    <axis xyz=\"0 0 1\"/>");
        let _ = writeln!(o, "    <limit lower=\"-3.14159\" upper=\"3.14159\" effort=\"1000\" velocity=\"1\"/>");
        let _ = writeln!(o, "  </joint>");
    }
    let capacity = |k: usize| s.cylinders[k].head_area() * s.hydraulics.supply_pressure;
    for k in 0..3 {
        let j = &l.joints[k];
        let effort = cx.notes.sizing.as_ref().map_or(1.0, |z| round_sig(capacity(k) * z.max_moment_arm[k]));
        let _ = writeln!(o, "  <joint name=\"{}\" type=\"revolute\">", xml(&u.joints[k]));
        let _ = writeln!(
            o,
            "    <origin xyz=\"{} 0 {}\" rpy=\"0 {} 0\"/>",
            n(j.origin[0]),
            n(j.origin[1]),
            if j.angle_offset == 0.0 { 0.0 } else { -j.angle_offset }
        );
        let _ = writeln!(o, "    <parent link=\"{}\"/>", xml(&u.links[k]));
        let _ = writeln!(o, "    <child link=\"{}\"/>", xml(&u.links[k + 1]));
        let _ = writeln!(o, "    <axis xyz=\"0 {} 0\"/>", if j.axis_sign > 0.0 { -1 } else { 1 });
        let _ =
            writeln!(o, "    <limit lower=\"{}\" upper=\"{}\" effort=\"{effort}\" velocity=\"1\"/>", j.lower, j.upper);
        let _ = writeln!(o, "  </joint>");
    }
    let bucket = xml(&u.links[3]);
    match u.tip_chain {
        Some((at, angle)) => {
            // tip = at + R(angle)·rest, the lip frame turned by angle (pitch −angle).
            let rest = if angle == 0.0 { [l.tip[0] - at[0], -at[1]] } else { rot(sub(l.tip, at), -angle) };
            let _ = writeln!(o, "  <joint name=\"lip_mount\" type=\"fixed\">");
            let _ = writeln!(
                o,
                "    <origin xyz=\"{} 0 {}\" rpy=\"0 {} 0\"/>",
                n(at[0]),
                n(at[1]),
                if angle == 0.0 { 0.0 } else { -angle }
            );
            let _ = writeln!(o, "    <parent link=\"{bucket}\"/>");
            let _ = writeln!(o, "    <child link=\"bucket_lip\"/>");
            let _ = writeln!(o, "  </joint>");
            let _ = writeln!(o, "  <joint name=\"tip_mount\" type=\"fixed\">");
            let _ = writeln!(o, "    <origin xyz=\"{} 0 {}\" rpy=\"0 0 0\"/>", n(rest[0]), n(rest[1]));
            let _ = writeln!(o, "    <parent link=\"bucket_lip\"/>");
            let _ = writeln!(o, "    <child link=\"{}\"/>", xml(&u.tip));
            let _ = writeln!(o, "  </joint>");
        }
        None => {
            let _ = writeln!(o, "  <joint name=\"tip_mount\" type=\"fixed\">");
            let _ = writeln!(o, "    <origin xyz=\"{} 0 {}\" rpy=\"0 0 0\"/>", n(l.tip[0]), n(l.tip[1]));
            let _ = writeln!(o, "    <parent link=\"{bucket}\"/>");
            let _ = writeln!(o, "    <child link=\"{}\"/>", xml(&u.tip));
            let _ = writeln!(o, "  </joint>");
        }
    }
    if u.extras {
        let lam = cx.physical.lambda;
        let _ = writeln!(o, "  <joint name=\"cab_mount\" type=\"fixed\">");
        let _ = writeln!(o, "    <origin xyz=\"{} 0.4 {}\" rpy=\"0 0 0\"/>", n(-0.3 * lam), n(1.1 * lam));
        let _ = writeln!(o, "    <parent link=\"{}\"/>", xml(&u.links[0]));
        let _ = writeln!(o, "    <child link=\"cab\"/>");
        let _ = writeln!(o, "  </joint>");
        let cutter = [0.8 * l.tip[0], 0.8 * l.tip[1]];
        let _ = writeln!(o, "  <joint name=\"side_cutter_mount\" type=\"fixed\">");
        let _ = writeln!(o, "    <origin xyz=\"{} 0.15 {}\" rpy=\"0 0.2 0\"/>", n(cutter[0]), n(cutter[1]));
        let _ = writeln!(o, "    <parent link=\"{bucket}\"/>");
        let _ = writeln!(o, "    <child link=\"side_cutter\"/>");
        let _ = writeln!(o, "  </joint>");
    }
    let _ = writeln!(o, "</robot>");
    o
}
