//! The placeholders: the PC05's cylinder pins moved onto the new linkage, and its
//! cylinders, hydraulics and gains fitted to it by dynamic (Froude) similarity.

use excavator_control::Machine;
use excavator_model::ReferenceModel;
use excavator_model::checks::{self, Margins};
use excavator_spec::LoadedSpec;
use excavator_spec::ir::{Body, CylinderLinkage, MachineSpec, Pin, Vec2, round_sig};

/// Spare stroke at either end of a joint's range, as a fraction of the pin-to-pin length
/// change over the range (the PC05's 5 mm on its 0.36 m boom stroke is 1.4 %).
pub(crate) const STROKE_SPARE: f64 = 0.015;

pub(crate) fn rotate(p: Vec2, angle: f64) -> Vec2 {
    let (s, c) = angle.sin_cos();
    [c * p[0] - s * p[1], s * p[0] + c * p[1]]
}

pub(crate) fn add(a: Vec2, b: Vec2) -> Vec2 {
    [a[0] + b[0], a[1] + b[1]]
}

pub(crate) fn sub(a: Vec2, b: Vec2) -> Vec2 {
    [a[0] - b[0], a[1] - b[1]]
}

pub(crate) fn scale(a: Vec2, k: f64) -> Vec2 {
    [a[0] * k, a[1] * k]
}

pub(crate) fn norm(a: Vec2) -> f64 {
    a[0].hypot(a[1])
}

/// The geometry of a linkage that the placement needs: for each link the direction φ of
/// its distal point (the next joint, or the tip) in its own frame and its length, and for
/// each joint the range of the angle between the parent's and the child's chord.
pub(crate) struct Chords {
    pub(crate) phi: [f64; 3],
    pub(crate) length: [f64; 3],
    pub(crate) range: [(f64, f64); 3],
}

impl Chords {
    pub(crate) fn of(spec: &MachineSpec) -> Chords {
        let l = &spec.linkage;
        let distal = [l.joints[1].origin, l.joints[2].origin, l.tip];
        let phi = distal.map(|p| p[1].atan2(p[0]));
        let length = distal.map(norm);
        let range = [0, 1, 2].map(|i| {
            let j = &l.joints[i];
            let parent = if i == 0 { 0.0 } else { phi[i - 1] };
            let rel = |theta: f64| j.angle_offset + j.axis_sign * theta + phi[i] - parent;
            let (a, b) = (rel(j.lower), rel(j.upper));
            (a.min(b), a.max(b))
        });
        Chords { phi, length, range }
    }

    pub(crate) fn centre(&self, i: usize) -> f64 {
        0.5 * (self.range[i].0 + self.range[i].1)
    }

    pub(crate) fn width(&self, i: usize) -> f64 {
        self.range[i].1 - self.range[i].0
    }

    pub(crate) fn reach(&self) -> f64 {
        self.length.iter().sum()
    }
}

/// The prototype's cylinder pins moved onto the target linkage: scaled by the boom length
/// (boom cylinder) or the arm length (arm cylinder, bucket cylinder and four-bar), in chord
/// coordinates relative to their joint, and the child link's pin turned by the difference of
/// the joint ranges' centres, so that over the target's range each cylinder sees the same
/// geometry as the prototype's over its own.
pub(crate) fn place_pins(proto: &MachineSpec, target: &MachineSpec) -> Result<[CylinderLinkage; 3], String> {
    let (p, t) = (Chords::of(proto), Chords::of(target));
    let (pj, tj) = (&proto.linkage.joints, &target.linkage.joints);
    let turn = [0, 1, 2].map(|i| t.centre(i) - p.centre(i));
    // The prototype's pin of `body` in the chord frame of the joint it belongs to, per
    // length of the link that scales it; and back for the target.
    let chord_phi = |c: &Chords, body: Body| match body {
        Body::Base => 0.0,
        b => c.phi[b.index() - 1],
    };
    let two_pin = |i: usize| -> Result<(Pin, Pin), String> {
        match &proto.cylinders[i].linkage {
            CylinderLinkage::TwoPin { base, rod } => Ok((*base, *rod)),
            CylinderLinkage::FourBar(_) => {
                Err(format!("the prototype's {} cylinder is not a two-pin cylinder", ["boom", "arm"][i]))
            }
        }
    };
    // Joint i's child frame is body i + 1; its origin is joints[i].origin in body i's frame.
    let from = |c: &Chords, joints: &[excavator_spec::ir::JointGeometry; 3], i: usize, pin: &Pin, by: f64| -> Vec2 {
        let local = if pin.body.index() == i + 1 { pin.at } else { sub(pin.at, joints[i].origin) };
        scale(rotate(local, -chord_phi(c, pin.body)), 1.0 / by)
    };
    let to = |i: usize, body: Body, rel: Vec2, by: f64| -> Vec2 {
        let chord = scale(rel, by);
        if body.index() == i + 1 {
            rotate(rotate(chord, -turn[i]), chord_phi(&t, body))
        } else {
            add(tj[i].origin, rotate(chord, chord_phi(&t, body)))
        }
    };
    let moved = |i: usize, pin: &Pin, by_proto: f64, by_target: f64| Pin {
        body: pin.body,
        at: to(i, pin.body, from(&p, pj, i, pin, by_proto), by_target),
    };
    let (boom_base, boom_rod) = two_pin(0)?;
    let (arm_base, arm_rod) = two_pin(1)?;
    let CylinderLinkage::FourBar(fb) = &proto.cylinders[2].linkage else {
        return Err("the prototype's bucket cylinder does not drive a four-bar".into());
    };
    let (lb, la) = ((p.length[0], t.length[0]), (p.length[1], t.length[1]));
    let k = la.1 / la.0;
    Ok([
        CylinderLinkage::TwoPin { base: moved(0, &boom_base, lb.0, lb.1), rod: moved(0, &boom_rod, lb.0, lb.1) },
        CylinderLinkage::TwoPin { base: moved(1, &arm_base, la.0, la.1), rod: moved(1, &arm_rod, la.0, la.1) },
        CylinderLinkage::FourBar(excavator_spec::ir::FourBar {
            base: moved(2, &fb.base, la.0, la.1),
            h_link_pivot: moved(2, &fb.h_link_pivot, la.0, la.1),
            h_link_length: fb.h_link_length * k,
            bucket_link_pin: moved(2, &fb.bucket_link_pin, la.0, la.1),
            bucket_link_length: fb.bucket_link_length * k,
            assembly: fb.assembly,
        }),
    ])
}

/// Everything the spec template needs.
#[derive(Clone, Debug)]
pub(crate) struct Values {
    pub(crate) lambda: f64,
    pub(crate) mu: f64,
    pub(crate) f: f64,
    pub(crate) spec: MachineSpec,
    /// How each number was made, for its comment.
    pub(crate) notes: Notes,
}

#[derive(Clone, Debug, Default)]
pub(crate) struct Notes {
    pub(crate) moving_mass_pose: [f64; 3],
    pub(crate) gravity_ratio: [f64; 3],
    pub(crate) turn_deg: [f64; 3],
}

pub(crate) fn floor_to(x: f64, step: f64) -> f64 {
    (x / step).floor() * step
}

pub(crate) fn ceil_to(x: f64, step: f64) -> f64 {
    (x / step).ceil() * step
}

/// Fits the prototype's cylinders, hydraulics and gains to `target` (a spec whose linkage is
/// the new machine's and whose other sections are the prototype's).
pub(crate) fn design(proto: &LoadedSpec, proto_margins: &Margins, target: &LoadedSpec) -> Result<Values, String> {
    let (p, t0) = (&proto.spec, &target.spec);
    let (pc, tc) = (Chords::of(p), Chords::of(t0));
    let lambda = tc.reach() / pc.reach();
    let mass = |s: &MachineSpec| s.linkage.links.iter().map(|l| l.mass).sum::<f64>();
    let mu = mass(t0) / mass(p);
    let f = 1.0 / lambda.sqrt();
    let mut s = t0.clone();
    let mut notes = Notes::default();
    let pins = place_pins(p, t0)?;
    for i in 0..3 {
        notes.turn_deg[i] = (tc.centre(i) - pc.centre(i)).to_degrees();
        s.cylinders[i].linkage = pins[i].clone();
    }
    // Strokes: the pin-to-pin lengths over each joint's range, with spare at both ends.
    for i in 0..3 {
        let g = &s.linkage.joints[i];
        let map = excavator_model::cylinders::CylinderMap::new(&s.cylinders[i], g);
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        let n = checks::RANGE_SAMPLES;
        for k in 0..n {
            let theta = g.lower + (g.upper - g.lower) * k as f64 / (n - 1) as f64;
            let length = map.length(theta);
            let closes = !matches!(map.kind, excavator_model::cylinders::MapKind::FourBar { .. })
                || map.four_bar_pose(theta).closes;
            if !(length.is_finite() && closes) {
                return Err(format!(
                    "the {} cylinder's linkage does not close at {:.1} deg",
                    ["boom", "arm", "bucket"][i],
                    theta.to_degrees()
                ));
            }
            lo = lo.min(length);
            hi = hi.max(length);
        }
        let spare = (STROKE_SPARE * (hi - lo)).max(1e-3);
        let c = &mut s.cylinders[i];
        c.retracted_length = floor_to(lo - spare, 1e-4);
        c.stroke = ceil_to(hi + spare - c.retracted_length, 1e-4);
    }
    // Bores for the prototype's gravity margins, with its rod/bore ratios.
    let probe = 0.1;
    for (i, c) in s.cylinders.iter_mut().enumerate() {
        let ratio = p.cylinders[i].rod_diameter / p.cylinders[i].bore;
        c.bore = probe;
        c.rod_diameter = ratio * probe;
    }
    let probed = LoadedSpec { spec: s.clone(), ..target.clone() };
    let (margins, _) = checks::check(&probed);
    for i in 0..3 {
        let want = proto_margins.gravity[i].ratio();
        let have = margins.gravity[i].ratio();
        let ratio = p.cylinders[i].rod_diameter / p.cylinders[i].bore;
        let bore = if have.is_finite() && want.is_finite() && have > 0.0 {
            probe * (want / have).sqrt()
        } else {
            p.cylinders[i].bore * lambda
        };
        let c = &mut s.cylinders[i];
        c.bore = ceil_to(bore.max(0.02), 1e-3);
        c.rod_diameter = (ratio * c.bore * 1e3).round() / 1e3;
        notes.gravity_ratio[i] = want;
    }
    // Equivalent moving masses at the middle of the joint box.
    let model = ReferenceModel::new(&s);
    let q = nalgebra::Vector3::from(std::array::from_fn::<f64, 3, _>(|i| {
        0.5 * (s.linkage.joints[i].lower + s.linkage.joints[i].upper)
    }));
    notes.moving_mass_pose = [q[0], q[1], q[2]];
    let d = model.inertia_matrix(&q);
    let arms = model.moment_arms(&q);
    for i in 0..3 {
        let m = d[(i, i)] / (arms[i] * arms[i]);
        if !(m.is_finite() && m > 0.0) {
            return Err(format!(
                "the {} cylinder has no moment arm at the middle of the joint ranges",
                ["boom", "arm", "bucket"][i]
            ));
        }
        s.cylinders[i].moving_mass = round_sig(m);
    }
    // Hoses, friction and valves by similarity.
    for i in 0..3 {
        let (pcyl, c) = (&p.cylinders[i], &mut s.cylinders[i]);
        let area = c.head_area() / pcyl.head_area();
        c.hose_volume = round_sig(pcyl.hose_volume * lambda.powi(3));
        c.friction.coulomb = round_sig(pcyl.friction.coulomb * area);
        c.friction.breakaway = round_sig(pcyl.friction.breakaway * area);
        c.friction.viscous = round_sig(pcyl.friction.viscous * area / lambda.sqrt());
        c.friction.breakaway_velocity = pcyl.friction.breakaway_velocity;
        c.load_pin = pcyl.load_pin;
        c.valve = pcyl.valve.clone();
        let flow = pcyl
            .valve
            .rating
            .as_ref()
            .map_or(pcyl.valve.flow_gain * pcyl.valve.voltage_max * (35e5f64).sqrt(), |r| r.flow);
        let flow = (flow * area * lambda.sqrt() * 60_000.0).round().max(1.0) / 60_000.0;
        let (drop, volts) =
            pcyl.valve.rating.as_ref().map_or((35e5, pcyl.valve.voltage_max), |r| (r.pressure_drop, r.voltage));
        c.valve.rating = Some(excavator_spec::ir::ValveRating { flow, pressure_drop: drop, voltage: volts });
        c.valve.flow_gain = flow / (volts * drop.sqrt());
    }
    s.hydraulics = p.hydraulics.clone();
    s.linkage.bucket = p.linkage.bucket.as_ref().map(|b| excavator_spec::ir::Bucket {
        width: round_sig(b.width * lambda),
        capacity: round_sig(b.capacity * lambda.powi(3)),
    });
    // Gains: the prototype's closed-loop dynamics, every frequency × f, masses × μ.
    let pg = &p.controller;
    let mut g = pg.clone();
    for k in 0..3 {
        let m = if k == 2 { mu * lambda * lambda } else { mu };
        g.impedance.mass[k][k] = round_sig(pg.impedance.mass[k][k] * m);
        g.impedance.damping[k][k] = round_sig(pg.impedance.damping[k][k] * m * f);
        g.impedance.stiffness[k][k] = round_sig(pg.impedance.stiffness[k][k] * m * f * f);
        g.impedance.switching_gain[k] = round_sig(pg.impedance.switching_gain[k] * m);
        g.impedance.tuning_gain_max[k] = round_sig(pg.impedance.tuning_gain_max[k] * m * f);
        g.impedance.tuning_width[k] = round_sig(pg.impedance.tuning_width[k] * if k == 2 { f } else { lambda * f });
    }
    g.hydraulic.c1 = round_sig(pg.hydraulic.c1 * f * f);
    g.hydraulic.c2 = round_sig(pg.hydraulic.c2 * f);
    g.observer.l1 = round_sig(pg.observer.l1 * f);
    g.observer.l2 = round_sig(pg.observer.l2 * f * f);
    g.observer.mu = round_sig(pg.observer.mu * lambda * f);
    g.observer.gamma_e = round_sig(pg.observer.gamma_e * lambda);
    g.position.natural_frequency = round_sig(pg.position.natural_frequency * f);
    g.hybrid.contact_threshold = round_sig(pg.hybrid.contact_threshold * mu);
    g.hybrid.release_threshold = round_sig(pg.hybrid.release_threshold * mu);
    g.hybrid.force_integral_gain = round_sig(pg.hybrid.force_integral_gain * f);
    g.hybrid.force_damping = g.impedance.damping[1][1];
    s.controller = g;
    Ok(Values { lambda, mu, f, spec: s, notes })
}
