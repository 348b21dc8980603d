//! One seed's machine, made in three steps so that any draw is a machine and every
//! convention keeps its physics:
//!
//! 1. [`Choices::of`]: which conventions the seed exercises. The binary choices are the
//!    rows of a two-level orthogonal array of strength 2 (the 16 × 15 Hadamard design: the
//!    value of choice `c` in row `n` is the parity of `n & c`), so that over 16 seeds each
//!    choice takes both values 8 times and every pair of choices meets in all four
//!    combinations; the three joint axes are the columns 1, 2 and 4, so that their 8 sign
//!    combinations each appear twice. The base frame is at, above and below the ground in
//!    turn (seed mod 3); the machine class is a fixed permutation of 16 steps from 0.5 t to
//!    50 t.
//! 2. [`Physical`]: the machine in the PC05's own frames (`machine-specs/pc05.yaml`, every
//!    link frame's x axis towards the next joint or the tip, axes +1, no offsets, the base
//!    frame on the ground), drawn from the seed's [`Rng`] around the PC05 scaled by λ; then
//!    each cylinder moved to the side of its joint the seed asks for by a reflection that
//!    keeps the set of pin-to-pin lengths over the joint range (so the stroke and the
//!    moment arms' range do not change), and the four-bar assembled the other way by
//!    mirroring it.
//! 3. [`Conventions`]: how the spec describes that machine — axis signs, body frames turned
//!    by ψ (their points turned back), angle offsets that place joint ranges across ±π/2,
//!    the base frame's height — applied by [`written`], which writes the same machine in
//!    those frames.
//!
//! The cylinders are then sized on the written spec as `excavator new` sizes them
//! (`runtime/cli/src/new_machine.rs`): strokes from the pin-to-pin lengths over the joint
//! ranges, bores from the gravity margins, moving masses D_kk/(dy/dθ_k)² at mid-range,
//! valves, gains and CAN ranges by similarity with the PC05.

use std::path::{Path, PathBuf};

use excavator_control::Machine;
use excavator_model::ReferenceModel;
use excavator_model::checks::{self, Margins};
use excavator_spec::ir::{
    Assembly, Body, BoundaryLayer, CylinderLinkage, FourBar, JointGeometry, LinkInertia, LinkageSource, MachineSpec,
    Pin, ValveRating, round_sig,
};
use excavator_spec::{LoadedSpec, SourceFile};
use nalgebra::Vector3;

use crate::geometry::{V2, add, circle_intersection, direction, norm, polar, reflect, rot, scale, sub, wrap_pi};
use crate::render::{self, Style};
use crate::rng::Rng;

/// The PC05's machine class: its boom, arm and bucket (299 kg) are those of a 1.5 t machine.
pub const PC05_CLASS_KG: f64 = 1500.0;
/// Draws per seed before the generator gives up.
pub const MAX_DRAWS: usize = 12;
/// Spare stroke at either end of a joint's range, as a fraction of the pin-to-pin length
/// change over the range (`excavator new`'s rule: the PC05's 5 mm on its 0.36 m boom stroke).
pub const STROKE_SPARE: f64 = 0.015;

const DEG: f64 = std::f64::consts::PI / 180.0;

/// The prototype: the PC05 as `machine-specs/pc05.yaml` describes it.
pub struct Proto {
    pub loaded: LoadedSpec,
    pub margins: Margins,
    /// Whether extending each cylinder turns its joint's child counterclockwise.
    pub extends_ccw: [bool; 3],
}

const PC05_YAML: &str = include_str!("../../../machine-specs/pc05.yaml");

impl Proto {
    pub fn load() -> Result<Proto, String> {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../machine-specs/pc05.yaml");
        let source = SourceFile::in_memory("machine-specs/pc05.yaml", path, PC05_YAML);
        let loaded =
            excavator_spec::load_source(source).map_err(|d| format!("the PC05 prototype does not load:\n{d}"))?;
        let margins =
            checks::validate(&loaded).map_err(|d| format!("the PC05 prototype does not pass the check:\n{d}"))?;
        let s = &loaded.spec;
        let l = &s.linkage;
        let canonical = l.joints.iter().all(|j| j.axis_sign == 1.0 && j.angle_offset == 0.0)
            && l.joints[1].origin[1] == 0.0
            && l.joints[2].origin[1] == 0.0
            && l.tip[1] == 0.0;
        if !canonical {
            return Err("the PC05 prototype's frames are no longer the zoo's canonical frames (axes +1, no offsets, each link's x axis towards the next joint or the tip)".into());
        }
        let shape = matches!(&s.cylinders[0].linkage, CylinderLinkage::TwoPin { base, rod } if base.body == Body::Base && rod.body == Body::Boom)
            && matches!(&s.cylinders[1].linkage, CylinderLinkage::TwoPin { base, rod } if base.body == Body::Boom && rod.body == Body::Arm)
            && matches!(&s.cylinders[2].linkage, CylinderLinkage::FourBar(_));
        if !shape {
            return Err("the PC05 prototype's cylinders are no longer two-pin (boom, arm, base pins on the parent) and a four-bar (bucket)".into());
        }
        let extends_ccw = extends_ccw(s);
        Ok(Proto { loaded, margins, extends_ccw })
    }

    fn spec(&self) -> &MachineSpec {
        &self.loaded.spec
    }
}

/// Whether extending each cylinder turns its joint's child counterclockwise (seen from the
/// machine's left side), at the middle of the joint ranges.
pub fn extends_ccw(s: &MachineSpec) -> [bool; 3] {
    let model = ReferenceModel::new(s);
    let q = mid_pose(s);
    let arms = model.moment_arms(&q);
    [0, 1, 2].map(|i| arms[i] * s.linkage.joints[i].axis_sign > 0.0)
}

fn mid_pose(s: &MachineSpec) -> Vector3<f64> {
    Vector3::from_fn(|i, _| 0.5 * (s.linkage.joints[i].lower + s.linkage.joints[i].upper))
}

/// Where the base frame is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Ground {
    At,
    Above,
    Below,
}

/// The conventions one seed exercises, before any draw.
#[derive(Clone, Debug)]
pub struct Choices {
    pub seed: u64,
    /// The joints' axis signs (boom, arm, bucket).
    pub axis: [f64; 3],
    /// The linkage from a URDF with a YAML sidecar, not written out in YAML.
    pub urdf: bool,
    /// The bucket four-bar assembled right (the PC05's is left).
    pub right_assembly: bool,
    /// Each cylinder on the other side of its joint than the PC05's: extension turns the
    /// joint the other way.
    pub other_side: [bool; 3],
    /// A non-zero angle offset on each joint (with the joint's range moved across ±π/2).
    pub offset_nonzero: [bool; 3],
    /// The boom, arm and bucket frames turned against the PC05's (the bucket's gives the
    /// tip a z offset).
    pub turned: [bool; 3],
    /// The two-pin cylinders' base pins on the child body, their rod pins on the parent.
    pub base_pin_on_child: bool,
    pub ground: Ground,
    /// The machine class, t (link masses / the PC05's link masses per tonne).
    pub class_t: f64,
    /// mm, deg and bar in the spec instead of m, rad and MPa.
    pub metric_units: bool,
    /// YAML: `inertia_tensor` instead of `pitch_inertia`; URDF: inertial frames pitched.
    pub tensor: bool,
}

/// The orthogonal array's columns (bit masks of the row number) of each binary choice.
pub mod column {
    pub const AXIS: [u64; 3] = [1, 2, 4];
    pub const URDF: u64 = 8;
    pub const RIGHT_ASSEMBLY: u64 = 3;
    pub const OTHER_SIDE: [u64; 3] = [5, 6, 7];
    pub const OFFSET: [u64; 3] = [9, 10, 11];
    pub const TURNED: [u64; 3] = [12, 13, 14];
    pub const BASE_PIN_ON_CHILD: u64 = 15;
}

fn parity(n: u64, column: u64) -> bool {
    (n & column).count_ones() % 2 == 1
}

/// Two significant digits.
fn round2(x: f64) -> f64 {
    let scale = 10f64.powi(1 - x.abs().log10().floor() as i32);
    (x * scale).round() / scale
}

impl Choices {
    pub fn of(seed: u64) -> Choices {
        let n = seed % 16;
        let on = |c: u64| parity(n, c);
        let rank = (5 * n + 3) % 16;
        Choices {
            seed,
            axis: column::AXIS.map(|c| if on(c) { -1.0 } else { 1.0 }),
            urdf: on(column::URDF),
            right_assembly: on(column::RIGHT_ASSEMBLY),
            other_side: column::OTHER_SIDE.map(on),
            offset_nonzero: column::OFFSET.map(on),
            turned: column::TURNED.map(on),
            base_pin_on_child: on(column::BASE_PIN_ON_CHILD),
            ground: [Ground::At, Ground::Above, Ground::Below][(seed % 3) as usize],
            class_t: round2(0.5 * 100f64.powf(rank as f64 / 15.0)),
            metric_units: (seed / 2).is_multiple_of(2),
            tensor: (seed % 4) == 1 || (seed % 4) == 2,
        }
    }
}

/// The bucket four-bar in the canonical arm and bucket frames.
#[derive(Clone, Debug)]
pub struct FourBarGeometry {
    /// The cylinder's base pin G and the H-link pivot J, relative to the bucket pin (arm frame).
    pub g: V2,
    pub j: V2,
    /// The bucket-link pin K (bucket frame).
    pub k: V2,
    pub r_jh: f64,
    pub r_hk: f64,
    pub right: bool,
}

impl FourBarGeometry {
    /// H relative to the bucket pin at relative bucket angle α.
    fn h(&self, alpha: f64) -> Option<V2> {
        let k = rot(self.k, alpha);
        circle_intersection(self.j, self.r_jh, k, self.r_hk, if self.right { -1.0 } else { 1.0 })
    }
}

/// The machine in the canonical frames, at its own scale.
#[derive(Clone, Debug)]
pub struct Physical {
    /// The length scale against the PC05 (its link masses scale by λ³).
    pub lambda: f64,
    /// The link-mass ratio to the PC05.
    pub mu: f64,
    /// The PC05's boom, arm and bucket, kg.
    pub pc05_link_mass: f64,
    /// The boom foot in the base frame on the ground.
    pub foot: V2,
    /// Boom foot to arm pin, arm pin to bucket pin, bucket pin to tip.
    pub length: [f64; 3],
    pub mass: [f64; 3],
    pub com: [V2; 3],
    pub inertia: [f64; 3],
    /// The relative angles' ranges, rad.
    pub range: [(f64, f64); 3],
    /// The boom cylinder's base pin relative to the boom foot (base frame) and rod pin (boom frame).
    pub boom: (V2, V2),
    /// The arm cylinder's base pin relative to the arm pin (boom frame) and rod pin (arm frame).
    pub arm: (V2, V2),
    pub four_bar: FourBarGeometry,
    /// The gravity margin each cylinder is sized for.
    pub margin: [f64; 3],
    pub supply_pressure: f64,
    pub relief_pressure: f64,
}

fn centre(r: (f64, f64)) -> f64 {
    0.5 * (r.0 + r.1)
}

/// A two-pin cylinder's child pin `v` reflected, at the relative angle `alpha0`, across the
/// line from the joint through the parent pin `u`: the pin-to-pin length at α becomes the
/// old one at 2α₀ − α, so over a range centred on α₀ the lengths are the same and extension
/// turns the joint the other way.
fn other_side_two_pin(u: V2, v: V2, alpha0: f64) -> V2 {
    rot(reflect(rot(v, alpha0), [0.0, 0.0], direction(u)), -alpha0)
}

/// The four-bar mirrored across the arm's x axis (the line through the arm and bucket
/// pins), its bucket-link pin turned so that the mirrored linkage's lengths over the range
/// [lo, hi] are the old ones at lo + hi − α: the other assembly, extension turning the
/// bucket the other way.
fn mirrored(f: &FourBarGeometry, range: (f64, f64)) -> FourBarGeometry {
    FourBarGeometry {
        g: [f.g[0], -f.g[1]],
        j: [f.j[0], -f.j[1]],
        k: rot([f.k[0], -f.k[1]], -(range.0 + range.1)),
        right: !f.right,
        ..f.clone()
    }
}

/// The four-bar with its cylinder's base pin G reflected across the line through J that
/// halves H's swing about J over the range: the cylinder lengths over the range are the
/// old ones with H's swing reversed, so extension turns the bucket the other way.
fn other_side_four_bar(f: &FourBarGeometry, range: (f64, f64)) -> Result<FourBarGeometry, String> {
    let n = 400;
    let mut swing = 0.0;
    let mut first = None;
    let mut previous: Option<f64> = None;
    for i in 0..=n {
        let alpha = range.0 + (range.1 - range.0) * f64::from(i) / f64::from(n);
        let h = f.h(alpha).ok_or_else(|| format!("the four-bar does not close at {:.1} deg", alpha / DEG))?;
        let beta = direction(sub(h, f.j));
        if let Some(p) = previous {
            swing += wrap_pi(beta - p);
        }
        first.get_or_insert(beta);
        previous = Some(beta);
    }
    let beta0 = first.unwrap_or_default() + 0.5 * swing;
    Ok(FourBarGeometry { g: reflect(f.g, f.j, beta0), ..f.clone() })
}

/// Draws the machine: the PC05's linkage with each length, mass and pin drawn around its
/// own (lengths ±10 %, masses ±15 %, pins ±5 % and ±1.1° about their joints, limits ±3°),
/// scaled to the class.
pub fn draw_physical(proto: &Proto, ch: &Choices, rng: &mut Rng) -> Result<Physical, String> {
    let s = proto.spec();
    let l = &s.linkage;
    let k = [rng.around(0.1), rng.around(0.1), rng.around(0.1)];
    let foot = [l.joints[0].origin[0] * rng.around(0.2), l.joints[0].origin[1] * rng.around(0.1)];
    let length = [l.joints[1].origin[0] * k[0], l.joints[2].origin[0] * k[1], l.tip[0] * k[2]];
    let fm = [rng.around(0.15), rng.around(0.15), rng.around(0.15)];
    let com = [0, 1, 2].map(|i| {
        let c = l.links[i].centre_of_mass;
        [c[0] * k[i] * rng.around(0.05), c[1] * rng.around(0.1)]
    });
    let range = [0, 1, 2].map(|i| {
        let j = &l.joints[i];
        (j.lower + rng.uniform(-3.0, 3.0) * DEG, j.upper + rng.uniform(-3.0, 3.0) * DEG)
    });
    let turn = [0, 1, 2].map(|i| centre(range[i]) - 0.5 * (l.joints[i].lower + l.joints[i].upper));
    let mut jiggle = |p: V2, by: f64, spread: f64| {
        polar(norm(p) * by * rng.around(spread), direction(p) + rng.uniform(-1.0, 1.0) * spread * 0.4)
    };
    let two_pin = |i: usize| match &s.cylinders[i].linkage {
        CylinderLinkage::TwoPin { base, rod } => Ok((base.at, rod.at)),
        CylinderLinkage::FourBar(_) => Err(format!("the PC05's {} cylinder is not two-pin", ["boom", "arm"][i])),
    };
    let (b0, b1) = two_pin(0)?;
    let (a0, a1) = two_pin(1)?;
    let boom = (jiggle(sub(b0, l.joints[0].origin), k[0], 0.05), rot(jiggle(b1, k[0], 0.05), -turn[0]));
    let arm = (jiggle(sub(a0, l.joints[1].origin), k[1], 0.05), rot(jiggle(a1, k[1], 0.05), -turn[1]));
    let CylinderLinkage::FourBar(fb) = &s.cylinders[2].linkage else {
        return Err("the PC05's bucket cylinder does not drive a four-bar".into());
    };
    let bucket_pin = l.joints[2].origin;
    let mut four_bar = FourBarGeometry {
        g: jiggle(sub(fb.base.at, bucket_pin), k[1], 0.03),
        j: jiggle(sub(fb.h_link_pivot.at, bucket_pin), k[1], 0.01),
        k: rot(jiggle(fb.bucket_link_pin.at, k[1], 0.01), -turn[2]),
        r_jh: fb.h_link_length * k[1] * rng.around(0.01),
        r_hk: fb.bucket_link_length * k[1] * rng.around(0.01),
        right: fb.assembly == Assembly::Right,
    };
    // The scale that gives the class: link masses = class × the PC05's link masses per tonne.
    let pc05_links: f64 = l.links.iter().map(|b| b.mass).sum();
    let drawn: f64 = (0..3).map(|i| l.links[i].mass * fm[i]).sum();
    let links = ch.class_t * 1e3 * pc05_links / PC05_CLASS_KG;
    let lambda = (links / drawn).cbrt();
    let lam3 = lambda.powi(3);
    let mass = [0, 1, 2].map(|i| l.links[i].mass * fm[i] * lam3);
    let inertia = [0, 1, 2].map(|i| l.links[i].pitch_inertia * fm[i] * k[i] * k[i] * lambda.powi(5));
    let mut boom = (scale(boom.0, lambda), scale(boom.1, lambda));
    let mut arm = (scale(arm.0, lambda), scale(arm.1, lambda));
    four_bar.g = scale(four_bar.g, lambda);
    four_bar.j = scale(four_bar.j, lambda);
    four_bar.k = scale(four_bar.k, lambda);
    four_bar.r_jh *= lambda;
    four_bar.r_hk *= lambda;
    if ch.other_side[0] {
        boom.1 = other_side_two_pin(boom.0, boom.1, centre(range[0]));
    }
    if ch.other_side[1] {
        arm.1 = other_side_two_pin(arm.0, arm.1, centre(range[1]));
    }
    if ch.right_assembly {
        four_bar = mirrored(&four_bar, range[2]);
    }
    if ch.other_side[2] {
        four_bar = other_side_four_bar(&four_bar, range[2])?;
    }
    let margin = [0, 1, 2].map(|i| proto.margins.gravity[i].ratio() * rng.around(0.1));
    // Larger machines run at higher pressure: 160 bar at the PC05's 1.5 t, × class^0.2.
    let supply_bar =
        (s.hydraulics.supply_pressure / 1e5 * (ch.class_t * 1e3 / PC05_CLASS_KG).powf(0.2) / 5.0).round() * 5.0;
    let relief_bar = (supply_bar * s.hydraulics.relief_pressure / s.hydraulics.supply_pressure / 5.0).ceil() * 5.0;
    Ok(Physical {
        lambda,
        mu: links / pc05_links,
        pc05_link_mass: pc05_links,
        foot: scale(foot, lambda),
        length: length.map(|x| x * lambda),
        mass,
        com: com.map(|c| scale(c, lambda)),
        inertia,
        range,
        boom,
        arm,
        four_bar,
        margin,
        supply_pressure: supply_bar * 1e5,
        relief_pressure: relief_bar * 1e5,
    })
}

/// How the spec describes the machine.
#[derive(Clone, Debug, PartialEq)]
pub struct Conventions {
    pub axis: [f64; 3],
    /// The boom, arm and bucket frames turned counterclockwise by ψ against the canonical
    /// frames (their points are written turned back by −ψ).
    pub psi: [f64; 3],
    /// The joints' angle offsets as written.
    pub offset: [f64; 3],
    /// The base frame's height above the ground, m.
    pub base_height: f64,
    /// For each joint, the joint angle θ in the spec and the relative angle α of the canonical
    /// frames are tied by α = c + axis·θ; this is c.
    pub shift: [f64; 3],
}

impl Conventions {
    /// The canonical frames: the PC05's conventions, the base frame on the ground.
    pub fn canonical() -> Conventions {
        Conventions { axis: [1.0; 3], psi: [0.0; 3], offset: [0.0; 3], base_height: 0.0, shift: [0.0; 3] }
    }

    /// A point on `body` (0 base, 1 boom, 2 arm, 3 bucket), canonical → written frame.
    pub fn point(&self, body: usize, p: V2) -> V2 {
        if body == 0 { [p[0], p[1] - self.base_height] } else { rot(p, -self.psi[body - 1]) }
    }

    /// The written joint range of the canonical range `r` of joint k.
    pub fn limits(&self, k: usize, r: (f64, f64)) -> (f64, f64) {
        let (a, b) = (self.axis[k] * (r.0 - self.shift[k]), self.axis[k] * (r.1 - self.shift[k]));
        (a.min(b), a.max(b))
    }

    /// The written joint angle of joint k at the canonical relative angle α.
    pub fn joint_angle(&self, k: usize, alpha: f64) -> f64 {
        self.axis[k] * (alpha - self.shift[k])
    }
}

/// Draws the conventions: frames turned by 15–45° either way, offsets that put the range's
/// centre within 20° of +90° or −90° (alternating with seed and joint), the base frame
/// 0.4–1.0 λ m above or 0.2–0.6 λ m below the ground.
pub fn draw_conventions(ch: &Choices, ph: &Physical, style: &Style, rng: &mut Rng) -> Conventions {
    let mut psi = [0.0; 3];
    for (b, turned) in ch.turned.iter().enumerate() {
        if *turned {
            psi[b] = rng.sign() * rng.uniform(15.0, 45.0) * DEG;
        }
    }
    let mut offset = [0.0; 3];
    let mut shift = [0.0; 3];
    for k in 0..3 {
        let parent = if k == 0 { 0.0 } else { psi[k - 1] };
        // The shift c of α = c + axis·θ; the written offset is c + ψ_k − ψ_{k−1}, wrapped
        // into ±180° (R(α) does not see whole turns) and rounded as the spec writes it.
        let mut c = parent - psi[k];
        if ch.offset_nonzero[k] {
            let (lo, hi) = ph.range[k];
            let half = 0.5 * (hi - lo);
            let mut target =
                if (ch.seed + k as u64).is_multiple_of(2) { 1.0 } else { -1.0 } * std::f64::consts::FRAC_PI_2;
            for _ in 0..4 {
                let m = target + rng.uniform(-1.0, 1.0) * (0.6 * half).min(20.0 * DEG);
                c = centre(ph.range[k]) - ch.axis[k] * m;
                offset[k] = style.round_angle(wrap_pi(c + psi[k] - parent));
                if offset[k].abs() > 5.0 * DEG {
                    break;
                }
                target = -target;
            }
        }
        // α' = α + ψ_k − ψ_{k−1} is the written relative angle, offset + axis·θ, to whole turns.
        let exact = offset[k] - psi[k] + parent;
        shift[k] = exact + std::f64::consts::TAU * ((c - exact) / std::f64::consts::TAU).round();
    }
    let base_height = match ch.ground {
        Ground::At => 0.0,
        Ground::Above => (ph.lambda * rng.uniform(0.4, 1.0) * 1e3).round() / 1e3,
        Ground::Below => -(ph.lambda * rng.uniform(0.2, 0.6) * 1e3).round() / 1e3,
    };
    Conventions { axis: ch.axis, psi, offset, base_height, shift }
}

/// The machine `ph` written with the conventions `cv`: the PC05's spec with the linkage and
/// the cylinders' pins replaced (their sizes, the hydraulics and the gains are the PC05's
/// until [`size`]).
pub fn written(proto: &Proto, seed: u64, ph: &Physical, cv: &Conventions, style: &Style) -> MachineSpec {
    let mut s = proto.spec().clone();
    s.name = name(seed);
    s.description = format!(
        "seed {seed} of the machine zoo (tests/zoo): a {} t class test fixture, not a real machine",
        round_sig(ph.mu * PC05_CLASS_KG / 1e3)
    );
    let w = |body: usize, p: V2| cv.point(body, p);
    let l = &mut s.linkage;
    let origins = [w(0, ph.foot), w(1, [ph.length[0], 0.0]), w(2, [ph.length[1], 0.0])];
    for k in 0..3 {
        let (lower, upper) = cv.limits(k, ph.range[k]);
        l.joints[k] = JointGeometry {
            origin: origins[k],
            angle_offset: cv.offset[k],
            axis_sign: cv.axis[k],
            lower: style.round_angle(lower),
            upper: style.round_angle(upper),
        };
        l.links[k] =
            LinkInertia { mass: ph.mass[k], centre_of_mass: w(k + 1, ph.com[k]), pitch_inertia: ph.inertia[k] };
    }
    l.tip = w(3, [ph.length[2], 0.0]);
    match &style.urdf {
        Some(u) => {
            l.body_names = u.links.clone();
            l.joint_names = u.joints.clone();
            l.source = LinkageSource::Urdf { written: u.file.clone(), path: PathBuf::from(&u.file) };
        }
        None => {
            l.body_names = ["base", "boom", "arm", "bucket"].map(String::from);
            l.joint_names = ["boom", "arm", "bucket"].map(String::from);
            l.source = LinkageSource::Yaml;
        }
    }
    l.bucket = l.bucket.as_ref().map(|b| excavator_spec::ir::Bucket {
        width: round_sig(b.width * ph.lambda),
        capacity: round_sig(b.capacity * ph.lambda.powi(3)),
    });
    let pin = |body: Body, p: V2| Pin { body, at: w(body.index(), p) };
    let arm_pin = [ph.length[0], 0.0];
    let bucket_pin = [ph.length[1], 0.0];
    let pair = |parent: Pin, child: Pin| {
        if style.base_pin_on_child {
            CylinderLinkage::TwoPin { base: child, rod: parent }
        } else {
            CylinderLinkage::TwoPin { base: parent, rod: child }
        }
    };
    s.cylinders[0].linkage = pair(pin(Body::Base, add(ph.foot, ph.boom.0)), pin(Body::Boom, ph.boom.1));
    s.cylinders[1].linkage = pair(pin(Body::Boom, add(arm_pin, ph.arm.0)), pin(Body::Arm, ph.arm.1));
    let f = &ph.four_bar;
    s.cylinders[2].linkage = CylinderLinkage::FourBar(FourBar {
        base: pin(Body::Arm, add(bucket_pin, f.g)),
        h_link_pivot: pin(Body::Arm, add(bucket_pin, f.j)),
        h_link_length: f.r_jh,
        bucket_link_pin: pin(Body::Bucket, f.k),
        bucket_link_length: f.r_hk,
        assembly: if f.right { Assembly::Right } else { Assembly::Left },
    });
    s.hydraulics.supply_pressure = ph.supply_pressure;
    s.hydraulics.relief_pressure = ph.relief_pressure;
    s
}

/// Why a draw failed.
#[derive(Debug)]
pub enum Failure {
    /// The draw is not a valid machine: draw again.
    Redraw(String),
    /// The generator is wrong (or the part of the project it found disagrees with it): stop.
    Bug(String),
}

fn ceil_to(x: f64, step: f64) -> f64 {
    (x / step).ceil() * step
}

fn floor_to(x: f64, step: f64) -> f64 {
    (x / step).floor() * step
}

/// What sizing found, for the spec's comments.
#[derive(Clone, Debug, Default)]
pub struct Sizing {
    /// The reach ratio to the PC05 and the Froude frequency factor 1/√λ_r.
    pub reach_ratio: f64,
    pub f: f64,
    pub moving_mass_pose: [f64; 3],
    /// The largest |dy/dθ| over each range, m/rad (for URDF effort limits).
    pub max_moment_arm: [f64; 3],
}

fn reach(s: &MachineSpec) -> f64 {
    let l = &s.linkage;
    norm(l.joints[1].origin) + norm(l.joints[2].origin) + norm(l.tip)
}

/// Sizes the cylinders, valves and gains of `s` on `first` (the same spec as read back from
/// its text, with the PC05's cylinder sizes as placeholders), as `excavator new` does.
pub fn size(proto: &Proto, ph: &Physical, first: &LoadedSpec, s: &mut MachineSpec) -> Result<Sizing, Failure> {
    let p = proto.spec();
    let t = &first.spec;
    let mut out = Sizing::default();
    for i in 0..3 {
        let g = &t.linkage.joints[i];
        let map = excavator_model::cylinders::CylinderMap::new(&t.cylinders[i], g);
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        let n = checks::RANGE_SAMPLES;
        for k in 0..n {
            let theta = g.lower + (g.upper - g.lower) * k as f64 / (n - 1) as f64;
            let length = map.length(theta);
            let closes = !matches!(map.kind, excavator_model::cylinders::MapKind::FourBar { .. })
                || map.four_bar_pose(theta).closes;
            if !(length.is_finite() && closes) {
                return Err(Failure::Redraw(format!(
                    "the {} cylinder's linkage does not close at {:.1} deg",
                    ["boom", "arm", "bucket"][i],
                    theta / DEG
                )));
            }
            lo = lo.min(length);
            hi = hi.max(length);
        }
        let spare = (STROKE_SPARE * (hi - lo)).max(1e-3);
        let c = &mut s.cylinders[i];
        c.retracted_length = floor_to(lo - spare, 1e-4);
        c.stroke = ceil_to(hi + spare - c.retracted_length, 1e-4);
        if c.retracted_length <= c.stroke {
            return Err(Failure::Redraw(format!(
                "the {} cylinder would need a {:.3} m stroke on a {:.3} m retracted length",
                ["boom", "arm", "bucket"][i],
                c.stroke,
                c.retracted_length
            )));
        }
    }
    // Bores for the drawn gravity margins, with the PC05's rod/bore ratios: probe with
    // 0.1 m bores (force capacity ∝ bore²).
    let probe = 0.1;
    let mut probed = first.clone();
    for i in 0..3 {
        let ratio = p.cylinders[i].rod_diameter / p.cylinders[i].bore;
        let c = &mut probed.spec.cylinders[i];
        c.bore = probe;
        c.rod_diameter = ratio * probe;
        c.stroke = s.cylinders[i].stroke;
        c.retracted_length = s.cylinders[i].retracted_length;
    }
    let (margins, _) = checks::check(&probed);
    for i in 0..3 {
        let have = margins.gravity[i].ratio();
        if !(have.is_finite() && have > 0.0) {
            return Err(Failure::Redraw(format!(
                "the {} cylinder's gravity margin is {have}",
                ["boom", "arm", "bucket"][i]
            )));
        }
        let ratio = p.cylinders[i].rod_diameter / p.cylinders[i].bore;
        let c = &mut s.cylinders[i];
        c.bore = ceil_to((probe * (ph.margin[i] / have).sqrt()).max(0.02), 1e-3);
        c.rod_diameter = (ratio * c.bore * 1e3).round() / 1e3;
        out.max_moment_arm[i] = margins.moment_arm[i].1;
    }
    // Equivalent moving masses at the middle of the joint box.
    let model = ReferenceModel::new(t);
    let q = mid_pose(t);
    out.moving_mass_pose = [q[0], q[1], q[2]];
    let d = model.inertia_matrix(&q);
    let arms = model.moment_arms(&q);
    for i in 0..3 {
        let m = d[(i, i)] / (arms[i] * arms[i]);
        if !(m.is_finite() && m > 0.0) {
            return Err(Failure::Redraw(format!("the {} cylinder has no moment arm at mid-range", i)));
        }
        s.cylinders[i].moving_mass = round_sig(m);
    }
    // Hoses, friction and valves by similarity.
    let lambda = ph.lambda;
    for i in 0..3 {
        let (pc, c) = (&p.cylinders[i], &mut s.cylinders[i]);
        let area = c.head_area() / pc.head_area();
        c.hose_volume = round_sig(pc.hose_volume * lambda.powi(3));
        c.friction.coulomb = round_sig(pc.friction.coulomb * area);
        c.friction.breakaway = round_sig(pc.friction.breakaway * area);
        c.friction.viscous = round_sig(pc.friction.viscous * area / lambda.sqrt());
        let rated =
            pc.valve.rating.as_ref().map_or(pc.valve.flow_gain * pc.valve.voltage_max * 35e5f64.sqrt(), |r| r.flow);
        let flow = (rated * area * lambda.sqrt() * 60_000.0).round().max(1.0) / 60_000.0;
        let (drop, volts) =
            pc.valve.rating.as_ref().map_or((35e5, pc.valve.voltage_max), |r| (r.pressure_drop, r.voltage));
        c.valve.rating = Some(ValveRating { flow, pressure_drop: drop, voltage: volts });
        c.valve.flow_gain = flow / (volts * drop.sqrt());
    }
    // Gains: the PC05's closed-loop dynamics with every frequency × f = 1/√λ_r (Froude), masses × μ.
    let lr = reach(t) / reach(p);
    let f = 1.0 / lr.sqrt();
    let mu = ph.mu;
    let pg = &p.controller;
    let g = &mut s.controller;
    for k in 0..3 {
        let m = if k == 2 { mu * lr * lr } else { mu };
        g.impedance.mass[k][k] = round_sig(pg.impedance.mass[k][k] * m);
        g.impedance.damping[k][k] = round_sig(pg.impedance.damping[k][k] * m * f);
        g.impedance.stiffness[k][k] = round_sig(pg.impedance.stiffness[k][k] * m * f * f);
        g.impedance.switching_gain[k] = round_sig(pg.impedance.switching_gain[k] * m);
        g.impedance.tuning_gain_max[k] = round_sig(pg.impedance.tuning_gain_max[k] * m * f);
        g.impedance.tuning_width[k] = round_sig(pg.impedance.tuning_width[k] * if k == 2 { f } else { lr * f });
    }
    g.hydraulic.c1 = round_sig(pg.hydraulic.c1 * f * f);
    g.hydraulic.c2 = round_sig(pg.hydraulic.c2 * f);
    g.hydraulic.boundary_layer = BoundaryLayer::Sampled;
    g.observer.l1 = round_sig(pg.observer.l1 * f);
    g.observer.l2 = round_sig(pg.observer.l2 * f * f);
    g.observer.mu = round_sig(pg.observer.mu * lr * f);
    g.observer.gamma_e = round_sig(pg.observer.gamma_e * lr);
    g.position.natural_frequency = round_sig(pg.position.natural_frequency * f);
    g.hybrid.contact_threshold = round_sig(pg.hybrid.contact_threshold * mu);
    g.hybrid.release_threshold = round_sig(pg.hybrid.release_threshold * mu);
    g.hybrid.force_integral_gain = round_sig(pg.hybrid.force_integral_gain * f);
    g.hybrid.force_damping = g.impedance.damping[1][1];
    out.reach_ratio = lr;
    out.f = f;
    Ok(out)
}

/// The written spec loaded as the macro loads it (from memory, the URDF beside it).
pub fn load(name: &str, yaml: &str, urdf: Option<&str>) -> Result<LoadedSpec, excavator_spec::Diagnostics> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("specs");
    let source = SourceFile::in_memory(format!("tests/zoo/specs/{name}.yaml"), dir.join(format!("{name}.yaml")), yaml);
    let companions: Vec<SourceFile> = urdf
        .map(|u| SourceFile::in_memory(format!("tests/zoo/specs/{name}.urdf"), dir.join(format!("{name}.urdf")), u))
        .into_iter()
        .collect();
    excavator_spec::load_source_with(source, &companions)
}

/// The written machine against the canonical one at poses over the joint box: the same
/// tip (in the shifted base frame), cylinder lengths, and the same D, G and moment arms up
/// to the axis signs. A mismatch means the conventions as the spec loader reads them are not
/// the ones the generator wrote (docs/conventions.md).
pub fn same_physics(
    ph: &Physical,
    cv: &Conventions,
    canonical: &MachineSpec,
    loaded: &MachineSpec,
) -> Result<(), String> {
    let (a, b) = (ReferenceModel::new(canonical), ReferenceModel::new(loaded));
    let scale = ph.length.iter().sum::<f64>();
    for i in 1..=24u32 {
        let t = [0.05 + 0.9 * halton(i, 2), 0.05 + 0.9 * halton(i, 3), 0.05 + 0.9 * halton(i, 5)];
        let alpha: [f64; 3] = [0, 1, 2].map(|k| ph.range[k].0 + t[k] * (ph.range[k].1 - ph.range[k].0));
        let qa = Vector3::from(alpha);
        let qb = Vector3::from([0, 1, 2].map(|k| cv.joint_angle(k, alpha[k])));
        let at = |what: &str| {
            format!("{what} at the canonical relative angles {:?} deg", alpha.map(|x| (x / DEG * 10.0).round() / 10.0))
        };
        let (xa, xb) = (a.tip_pose(&qa), b.tip_pose(&qb));
        // base_height puts the loaded model's frame on the ground, where the canonical one is.
        let tip_error = (xa[0] - xb[0]).hypot(xa[1] - xb[1]);
        if tip_error > 1e-4 * scale {
            return Err(at(&format!(
                "the tip is at ({:.5}, {:.5}) m, the canonical machine's at ({:.5}, {:.5}) m",
                xb[0], xb[1], xa[0], xa[1]
            )));
        }
        if wrap_pi(xb[2] - xa[2] - cv.psi[2]).abs() > 1e-5 {
            return Err(at(&format!(
                "θ_O4 is {} rad, the canonical {} rad plus the bucket frame's turn {}",
                xb[2], xa[2], cv.psi[2]
            )));
        }
        let (ya, yb) = (a.cylinder_positions(&qa), b.cylinder_positions(&qb));
        let (ga, gb) = (a.gravity_vector(&qa), b.gravity_vector(&qb));
        let (ma, mb) = (a.moment_arms(&qa), b.moment_arms(&qb));
        let (da, db) = (a.inertia_matrix(&qa), b.inertia_matrix(&qb));
        let (gmax, mmax, dmax) = (ga.amax(), ma.amax(), da.amax());
        for k in 0..3 {
            let s = cv.axis[k];
            if (ya[k] - yb[k]).abs() > 1e-4 * scale {
                return Err(at(&format!("cylinder {k} is at y = {} m, the canonical {} m", yb[k], ya[k])));
            }
            if (s * ga[k] - gb[k]).abs() > 1e-3 * gmax {
                return Err(at(&format!("G[{k}] is {}, the canonical {} times the axis sign {s}", gb[k], ga[k])));
            }
            if (s * ma[k] - mb[k]).abs() > 1e-3 * mmax {
                return Err(at(&format!("dy/dθ[{k}] is {}, the canonical {} times the axis sign {s}", mb[k], ma[k])));
            }
            for m in 0..3 {
                if (s * cv.axis[m] * da[(k, m)] - db[(k, m)]).abs() > 1e-3 * dmax {
                    return Err(at(&format!(
                        "D[{k}][{m}] is {}, the canonical {} up to the axis signs",
                        db[(k, m)],
                        da[(k, m)]
                    )));
                }
            }
        }
    }
    Ok(())
}

fn halton(mut i: u32, base: u32) -> f64 {
    let (mut f, mut r) = (1.0, 0.0);
    while i > 0 {
        f /= f64::from(base);
        r += f * f64::from(i % base);
        i /= base;
    }
    r
}

/// One seed, made and checked.
#[derive(Clone, Debug)]
pub struct Seed {
    pub choices: Choices,
    pub physical: Physical,
    pub conventions: Conventions,
    pub style: Style,
    pub sizing: Sizing,
    pub yaml: String,
    pub urdf: Option<String>,
    pub loaded: LoadedSpec,
    /// The same machine in the canonical frames (the PC05's conventions): the loaded spec
    /// with its linkage and cylinder pins written as the PC05's are.
    pub canonical: MachineSpec,
    pub margins: Margins,
    /// Which draw of the seed's stream gave the machine (1 = the first).
    pub draw: usize,
}

impl Seed {
    pub fn name(&self) -> String {
        name(self.choices.seed)
    }
}

pub fn name(seed: u64) -> String {
    format!("seed_{seed:02}")
}

/// Makes seed `seed`: draws until a machine passes every check, at most [`MAX_DRAWS`] times.
pub fn make(proto: &Proto, seed: u64) -> Result<Seed, String> {
    let choices = Choices::of(seed);
    let mut rng = Rng::new(seed);
    let mut failures = Vec::new();
    for draw in 1..=MAX_DRAWS {
        match attempt(proto, &choices, &mut rng, draw) {
            Ok(s) => return Ok(s),
            Err(Failure::Bug(why)) => return Err(format!("{} (draw {draw}): {why}", name(seed))),
            Err(Failure::Redraw(why)) => failures.push(format!("  draw {draw}: {why}")),
        }
    }
    Err(format!("{}: no valid machine in {MAX_DRAWS} draws:\n{}", name(seed), failures.join("\n")))
}

fn attempt(proto: &Proto, ch: &Choices, rng: &mut Rng, draw: usize) -> Result<Seed, Failure> {
    let name = name(ch.seed);
    let ph = draw_physical(proto, ch, rng).map_err(Failure::Redraw)?;
    let style = Style::draw(ch, &name, &ph, rng);
    let cv = draw_conventions(ch, &ph, &style, rng);
    let mut spec = written(proto, ch.seed, &ph, &cv, &style);
    // Pass 1: the linkage with the PC05's cylinder sizes, read back to size the cylinders.
    let notes = render::Notes::default();
    let render = |spec: &MachineSpec, notes: &render::Notes| {
        render::spec(&render::Context {
            spec,
            choices: ch,
            physical: &ph,
            conventions: &cv,
            style: &style,
            notes,
            proto_ccw: proto.extends_ccw,
        })
    };
    let (yaml, urdf) = render(&spec, &notes);
    let first = load(&name, &yaml, urdf.as_deref())
        .map_err(|d| Failure::Bug(format!("the first pass's spec does not load:\n{d}\n{yaml}")))?;
    let sizing = size(proto, &ph, &first, &mut spec)?;
    let notes = render::Notes { sizing: Some(sizing.clone()), draw };
    let (yaml, urdf) = render(&spec, &notes);
    let loaded =
        load(&name, &yaml, urdf.as_deref()).map_err(|d| Failure::Bug(format!("the spec does not load:\n{d}")))?;
    let margins = checks::validate(&loaded).map_err(|d| Failure::Redraw(d.to_string().replace('\n', "; ")))?;
    // The same machine in the canonical frames, in memory: the physics must be the same.
    let mut canonical = written(proto, ch.seed, &ph, &Conventions::canonical(), &Style::canonical());
    for (c, sized) in canonical.cylinders.iter_mut().zip(&spec.cylinders) {
        let linkage = c.linkage.clone();
        *c = sized.clone();
        c.linkage = linkage;
    }
    same_physics(&ph, &cv, &canonical, &loaded.spec).map_err(|e| {
        Failure::Bug(format!(
            "the written machine is not the canonical one (a convention is read otherwise than written): {e}"
        ))
    })?;
    let twin = MachineSpec {
        linkage: canonical.linkage.clone(),
        cylinders: canonical.cylinders.clone(),
        ..loaded.spec.clone()
    };
    let seed = Seed {
        choices: ch.clone(),
        physical: ph,
        conventions: cv,
        style,
        sizing,
        yaml,
        urdf,
        loaded,
        canonical: twin,
        margins,
        draw,
    };
    crate::coverage::check_intent(proto, &seed).map_err(Failure::Bug)?;
    Ok(seed)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_choices_form_an_orthogonal_array() {
        let rows: Vec<Choices> = (0..16).map(Choices::of).collect();
        type Column = Box<dyn Fn(&Choices) -> bool>;
        let columns: Vec<Column> = vec![
            Box::new(|c| c.axis[0] < 0.0),
            Box::new(|c| c.axis[1] < 0.0),
            Box::new(|c| c.axis[2] < 0.0),
            Box::new(|c| c.urdf),
            Box::new(|c| c.right_assembly),
            Box::new(|c| c.other_side[0]),
            Box::new(|c| c.other_side[1]),
            Box::new(|c| c.other_side[2]),
            Box::new(|c| c.offset_nonzero[0]),
            Box::new(|c| c.offset_nonzero[1]),
            Box::new(|c| c.offset_nonzero[2]),
            Box::new(|c| c.turned[0]),
            Box::new(|c| c.turned[1]),
            Box::new(|c| c.turned[2]),
            Box::new(|c| c.base_pin_on_child),
        ];
        for (a, fa) in columns.iter().enumerate() {
            for fb in &columns[a + 1..] {
                for (va, vb) in [(false, false), (false, true), (true, false), (true, true)] {
                    let n = rows.iter().filter(|r| fa(r) == va && fb(r) == vb).count();
                    assert_eq!(n, 4, "column {a}: ({va}, {vb}) in {n} rows");
                }
            }
        }
        let classes: Vec<f64> = rows.iter().map(|r| r.class_t).collect();
        assert!(classes.contains(&0.5) && classes.contains(&50.0), "{classes:?}");
    }

    #[test]
    fn the_side_reflections_keep_the_lengths() {
        let (u, v, a0) = ([0.12, -0.24], [0.92, 0.25], 0.3);
        let w = other_side_two_pin(u, v, a0);
        for d in [-0.5, -0.1, 0.0, 0.2, 0.6] {
            let old = norm(sub(rot(v, a0 + d), u));
            let new = norm(sub(rot(w, a0 - d), u));
            assert!((old - new).abs() < 1e-12, "{old} {new}");
        }
        let f = FourBarGeometry {
            g: [-1.06, 0.29],
            j: [-0.15, 0.0],
            k: [-0.013, 0.148],
            r_jh: 0.216,
            r_hk: 0.216,
            right: false,
        };
        let range = (-2.76, 0.72);
        let length = |f: &FourBarGeometry, a: f64| f.h(a).map(|h| norm(sub(h, f.g)));
        let m = mirrored(&f, range);
        let o = other_side_four_bar(&f, range).unwrap_or_else(|e| panic!("{e}"));
        let lengths = |f: &FourBarGeometry| {
            let mut v: Vec<f64> =
                (0..=100).filter_map(|i| length(f, range.0 + (range.1 - range.0) * f64::from(i) / 100.0)).collect();
            v.sort_by(f64::total_cmp);
            (v[0], v[v.len() - 1])
        };
        for a in [-2.5, -1.0, 0.0, 0.5] {
            let (x, y) = (length(&f, a), length(&m, range.0 + range.1 - a));
            assert!(matches!((x, y), (Some(x), Some(y)) if (x - y).abs() < 1e-12), "{x:?} {y:?}");
        }
        let (lf, lo) = (lengths(&f), lengths(&o));
        assert!((lf.0 - lo.0).abs() < 1e-3 && (lf.1 - lo.1).abs() < 1e-3, "{lf:?} {lo:?}");
    }
}
