//! The scaffolded spec as text: every value with a comment saying how it was made, the
//! placeholders marked.

use std::fmt::Write as _;

use excavator_spec::ir::{Body, CylinderLinkage, Pin, Vec2, round_sig};

use crate::design::*;
use crate::overrides::Overrides;
use crate::text::{align, can_section, n4, quoted, valve};
use crate::urdf::*;

/// Where the comments of the scaffolded spec start.
pub(crate) const COMMENT_COLUMN: usize = 40;

/// A length in mm to 0.1 mm.
pub(crate) fn mm(x: f64) -> String {
    format!("{} mm", (x * 1e4).round() / 10.0)
}

/// A pin position, m, to 0.1 mm.
pub(crate) fn at(p: Vec2) -> String {
    format!("[{} m, {} m]", (p[0] * 1e4).round() / 1e4, (p[1] * 1e4).round() / 1e4)
}

/// How the linkage section is written.
pub(crate) enum LinkageText<'a> {
    /// `urdf:` with the joints and tip chosen from it, and the sidecar entries that replace
    /// its placeholders.
    Urdf { file: String, source: &'a UrdfSource, overrides: Box<Overrides> },
    /// The prototype's own linkage section, verbatim.
    Yaml(&'a str),
}

/// The whole spec. `v.spec` holds the numbers; `body` the link names pins refer to.
pub(crate) fn render(name: &str, from: &str, linkage: &LinkageText, v: &Values, body: &[String; 4]) -> String {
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
        valve(&mut o, "    valve:", &c.valve, "PLACEHOLDER: the PC05's rated flow × head-area ratio × √λ");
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
    valve(&mut o, "  valve:", &s.cylinders[1].valve, "PLACEHOLDER: the default valve: the arm cylinder's");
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
  weight_tare: 1 s\u{1}EST: every task starts with the bucket in the air: the weight read in its first second rescales the placeholder masses within ±30 % (paper-notes, \"eq. 7: the weight tare\")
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
    can_section(&mut o, s, "PLACEHOLDER: the PC05's layout; your machine's bus decides");
    align(&o, COMMENT_COLUMN)
}

/// The sidecar entries that replace the URDF's placeholders (see `urdf_overrides`).
pub(crate) fn render_overrides(o: &mut String, v: &Overrides) {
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

/// The prototype's linkage section as written in its spec (between `linkage:` and
/// `cylinders:`).
pub(crate) fn yaml_linkage(proto_text: &str) -> Option<&str> {
    let start = proto_text.find("\nlinkage:\n")? + "\nlinkage:\n".len();
    let end = proto_text.find("\ncylinders:\n")?;
    Some(proto_text[start..end].trim_end_matches('\n'))
}
