//! The figures a datasheet prints, from the linkage and the joint limits: the working range
//! (ISO 7135's terms) and the digging forces (ISO 6015's), issue 19.
//!
//! ISO 7135's definition text could not be read (`docs/conventions.md`, "Working range and
//! digging forces" has the readings used here and their status); every figure is the bucket tip's, in the
//! base frame on the ground (x from the swing axis, z up).
//!
//! Each figure is a maximum over the joint box. The method: the box sampled on a grid of
//! [`SEED_GRID`] points a joint, the best [`STARTS`] samples refined by compass search
//! (each joint stepped both ways, the step halved when neither improves) until the step is
//! below [`ANGLE_TOLERANCE`]; the figures with a constraint (the tip on the ground, the arm
//! vertical) solve it for one joint by bisection inside the search. Near an optimum a
//! figure is flat in the angles, so the figures are good to far better than a micrometre;
//! a maximum on a joint limit is found exactly.

use excavator_control::Machine;
use excavator_spec::MachineSpec;
use excavator_spec::ir::{CylinderLinkage, DatasheetFigure, Joint};
use nalgebra::Vector3;

use crate::ReferenceModel;

/// Grid points a joint for the seeds.
pub const SEED_GRID: usize = 25;
/// Seeds refined.
pub const STARTS: usize = 6;
/// The compass search stops when its step is below this, rad.
pub const ANGLE_TOLERANCE: f64 = 1e-10;
/// Brackets along the solved joint in which a constraint's roots are sought.
const ROOT_BRACKETS: usize = 64;

/// One figure and the pose where it is reached.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Figure {
    /// m, or N for a force.
    pub value: f64,
    /// θ₂, θ₃, θ₄ at the optimum, rad.
    pub pose: [f64; 3],
}

/// ISO 7135's working range, m.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WorkingRange {
    /// The largest horizontal distance of the tip from the swing axis.
    pub max_digging_reach: Figure,
    /// The same with the tip on the ground (z = 0).
    pub max_reach_at_ground: Figure,
    /// The deepest the tip goes below the ground.
    pub max_digging_depth: Figure,
    /// The deepest the tip goes with the arm vertical (the bucket pin straight below the
    /// arm pin), the depth of a vertical wall the machine can dig.
    pub max_vertical_wall_depth: Option<Figure>,
    /// The highest the tip goes.
    pub max_cutting_height: Figure,
    /// The highest the bucket can be held with its tip as low as the bucket's range lets
    /// it point (straight down, where it can): the clearance under a dumping bucket.
    pub max_dumping_height: Figure,
}

/// ISO 6015's digging forces at the relief pressure, N.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DiggingForces {
    /// The bucket cylinder curling the bucket about its pin: the largest force at the tip,
    /// tangential to the tip's arc about the bucket pin.
    pub bucket_digging_force: Figure,
    /// The arm cylinder crowding the arm about its pin: the largest force at the tip,
    /// tangential to the tip's arc about the arm pin, with the bucket at the attitude that
    /// puts the tip farthest from the arm pin.
    pub arm_digging_force: Figure,
}

/// An angle in degrees to a tenth, a rounded-away −0.0 printed as 0.0.
pub fn degrees(x: f64) -> String {
    let text = format!("{:.1}", x.to_degrees());
    if text == "-0.0" { "0.0".into() } else { text }
}

/// A box of joint angles.
#[derive(Clone, Copy, Debug)]
struct JointBox {
    lower: [f64; 3],
    upper: [f64; 3],
}

impl JointBox {
    fn of(model: &ReferenceModel) -> JointBox {
        let l = model.limits();
        JointBox { lower: l.lower, upper: l.upper }
    }

    /// The box with joint `j` held at `at`.
    fn holding(mut self, j: usize, at: f64) -> JointBox {
        self.lower[j] = at;
        self.upper[j] = at;
        self
    }

    fn clamp(&self, q: [f64; 3]) -> [f64; 3] {
        [0, 1, 2].map(|i| q[i].max(self.lower[i]).min(self.upper[i]))
    }
}

/// The largest value of `f` over the box (`None` where it is undefined, e.g. a constraint
/// without a solution): multi-start compass search from the best grid samples.
fn maximise(b: &JointBox, f: &dyn Fn([f64; 3]) -> Option<(f64, [f64; 3])>) -> Option<Figure> {
    let axis = |i: usize, k: usize| {
        if b.upper[i] == b.lower[i] {
            b.lower[i]
        } else {
            b.lower[i] + (b.upper[i] - b.lower[i]) * k as f64 / (SEED_GRID - 1) as f64
        }
    };
    let counts = [0, 1, 2].map(|i| if b.upper[i] == b.lower[i] { 1 } else { SEED_GRID });
    let mut seeds: Vec<(f64, [f64; 3])> = Vec::new();
    for a in 0..counts[0] {
        for c in 0..counts[1] {
            for d in 0..counts[2] {
                if let Some((v, _)) = f([axis(0, a), axis(1, c), axis(2, d)]) {
                    seeds.push((v, [axis(0, a), axis(1, c), axis(2, d)]));
                }
            }
        }
    }
    seeds.sort_by(|x, y| y.0.total_cmp(&x.0));
    let spacing = [0, 1, 2].map(|i| (b.upper[i] - b.lower[i]) / (SEED_GRID - 1) as f64);
    let mut best: Option<Figure> = None;
    for &(v0, q0) in seeds.iter().take(STARTS) {
        let (mut v, mut q) = (v0, q0);
        let mut step = spacing.iter().copied().fold(0.0, f64::max);
        while step > ANGLE_TOLERANCE {
            let mut moved = false;
            for i in 0..3 {
                if spacing[i] == 0.0 {
                    continue;
                }
                for sign in [1.0, -1.0] {
                    let mut trial = q;
                    trial[i] += sign * step;
                    let trial = b.clamp(trial);
                    if let Some((w, _)) = f(trial)
                        && w > v
                    {
                        (v, q, moved) = (w, trial, true);
                    }
                }
            }
            if !moved {
                step *= 0.5;
            }
        }
        // The pose the figure is reached at (a constraint's solution moves the solved joint).
        let pose = f(q).map_or(q, |(_, p)| p);
        if best.is_none_or(|b| v > b.value) {
            best = Some(Figure { value: v, pose });
        }
    }
    best
}

/// The roots of `g` over [lo, hi] (by bisection in [`ROOT_BRACKETS`] brackets).
fn roots(lo: f64, hi: f64, g: &dyn Fn(f64) -> f64) -> Vec<f64> {
    let mut out = Vec::new();
    let at = |k: usize| lo + (hi - lo) * k as f64 / ROOT_BRACKETS as f64;
    for k in 0..ROOT_BRACKETS {
        let (mut a, mut b) = (at(k), at(k + 1));
        let (mut ga, gb) = (g(a), g(b));
        if ga == 0.0 {
            out.push(a);
            continue;
        }
        if ga * gb > 0.0 || !(ga.is_finite() && gb.is_finite()) {
            continue;
        }
        for _ in 0..200 {
            let m = 0.5 * (a + b);
            if m == a || m == b {
                break;
            }
            let gm = g(m);
            if gm * ga > 0.0 {
                (a, ga) = (m, gm);
            } else {
                b = m;
            }
        }
        out.push(0.5 * (a + b));
    }
    out
}

fn tip(model: &ReferenceModel, q: [f64; 3]) -> Vector3<f64> {
    model.tip_pose(&Vector3::from(q))
}

/// The working range of a model (`None` for the vertical wall if the arm cannot hang
/// vertical inside the limits).
pub fn working_range(model: &ReferenceModel) -> WorkingRange {
    use DatasheetFigure as F;
    let get = |key| figure(model, key).unwrap_or(Figure { value: f64::NAN, pose: q_mid(&JointBox::of(model)) });
    WorkingRange {
        max_digging_reach: get(F::MaxDiggingReach),
        max_reach_at_ground: get(F::MaxReachAtGround),
        max_digging_depth: get(F::MaxDiggingDepth),
        max_vertical_wall_depth: figure(model, F::MaxVerticalWallDepth),
        max_cutting_height: get(F::MaxCuttingHeight),
        max_dumping_height: get(F::MaxDumpingHeight),
    }
}

/// One figure of a model (`None` where the linkage cannot take the pose it needs).
pub fn figure(model: &ReferenceModel, key: DatasheetFigure) -> Option<Figure> {
    use DatasheetFigure as F;
    let b = JointBox::of(model);
    let plain = |f: &dyn Fn(Vector3<f64>) -> f64| maximise(&b, &|q| Some((f(tip(model, q)), q)));
    let found = match key {
        F::MaxDiggingReach => plain(&|t| t[0]),
        F::MaxDiggingDepth => plain(&|t| -t[1]),
        F::MaxCuttingHeight => plain(&|t| t[1]),
        // The tip on the ground: the boom solved for z = 0.
        F::MaxReachAtGround => {
            let at_ground = |q: [f64; 3]| {
                let z = |boom: f64| tip(model, [boom, q[1], q[2]])[1];
                roots(b.lower[0], b.upper[0], &z)
                    .into_iter()
                    .map(|boom| (tip(model, [boom, q[1], q[2]])[0], [boom, q[1], q[2]]))
                    .max_by(|x, y| x.0.total_cmp(&y.0))
            };
            maximise(&b.holding(0, b.lower[0]), &at_ground)
        }
        // The arm vertical: the arm solved for the bucket pin below the arm pin.
        F::MaxVerticalWallDepth => {
            let vertical = |q: [f64; 3]| {
                let offset = |arm: f64| {
                    let f = model.frames(&Vector3::new(q[0], arm, q[2]));
                    f.joint[2][0] - f.joint[1][0]
                };
                roots(b.lower[1], b.upper[1], &offset)
                    .into_iter()
                    .filter(|&arm| {
                        let f = model.frames(&Vector3::new(q[0], arm, q[2]));
                        f.joint[2][1] < f.joint[1][1]
                    })
                    .map(|arm| (-tip(model, [q[0], arm, q[2]])[1], [q[0], arm, q[2]]))
                    .max_by(|x, y| x.0.total_cmp(&y.0))
            };
            maximise(&b.holding(1, b.lower[1]), &vertical)
        }
        // Dumped: the tip as low below the bucket pin as the bucket's range lets it point,
        // at the boom and arm that hold it highest (max over boom and arm of the least tip
        // height over the bucket angle).
        F::MaxDumpingHeight => {
            let lowest_tip = |q: [f64; 3]| {
                maximise(&b.holding(0, q[0]).holding(1, q[1]), &|q| Some((-tip(model, q)[1], q)))
                    .map(|f| (-f.value, f.pose))
            };
            maximise(&b.holding(2, b.lower[2]), &lowest_tip)
        }
        F::BucketDiggingForce => {
            let wrist = b.holding(0, b.lower[0]).holding(1, b.lower[1]);
            maximise(&wrist, &|q| force(model, 2, q))
        }
        // The arm's force depends on the arm's angle and, through the tip's distance from
        // the arm pin, the bucket's: taken with the bucket at its longest radius (in line
        // with the arm, as datasheets rate it), since a bucket curled until its tip nears
        // the arm pin would rate the arm at twice that.
        F::ArmDiggingForce => {
            let wrist = b.holding(0, b.lower[0]).holding(1, b.lower[1]);
            let radius = |q: [f64; 3]| {
                let t = tip(model, q);
                let arm_pin = model.frames(&Vector3::from(q)).joint[1];
                Some(((crate::planar::point([t[0], t[1]]) - arm_pin).norm(), q))
            };
            let in_line = maximise(&wrist, &radius).map_or(b.lower[2], |f| f.pose[2]);
            maximise(&b.holding(0, b.lower[0]).holding(2, in_line), &|q| force(model, 1, q))
        }
    };
    found.filter(|f| f.value.is_finite())
}

/// [`digging_force_at`] for [`maximise`]: `None` where it is not finite.
fn force(model: &ReferenceModel, j: usize, q: [f64; 3]) -> Option<(f64, [f64; 3])> {
    let f = digging_force_at(model, j, q);
    f.is_finite().then_some((f, q))
}

fn q_mid(b: &JointBox) -> [f64; 3] {
    [0, 1, 2].map(|i| 0.5 * (b.lower[i] + b.upper[i]))
}

/// The angle at `vertex` between the rays to `a` and `b`, rad.
fn angle_at(vertex: crate::planar::Point, a: crate::planar::Point, b: crate::planar::Point) -> f64 {
    let (u, v) = (a - vertex, b - vertex);
    (u[0] * v[1] - u[1] * v[0]).abs().atan2(u.dot(&v))
}

/// The force at the tip that joint `j` (1 the arm, 2 the bucket) digs with at pose `q`
/// ([`digging_forces`]), N; not finite where the tip is on the joint.
pub fn digging_force_at(model: &ReferenceModel, j: usize, q: [f64; 3]) -> f64 {
    let p = model.parameters();
    let closing = |q: [f64; 3]| {
        let f = model.frames(&Vector3::from(q));
        let t = tip(model, q);
        match j {
            2 => angle_at(f.joint[2], f.joint[1], crate::planar::point([t[0], t[1]])),
            _ => angle_at(f.joint[1], f.joint[0], f.joint[2]),
        }
    };
    let (mut ahead, mut behind) = (q, q);
    ahead[j] += SIGN_STEP;
    behind[j] -= SIGN_STEP;
    // The joint's digging direction: the sign of dθ_j that closes the angle.
    let sign = if closing(ahead) < closing(behind) { 1.0 } else { -1.0 };
    let arm = model.moment_arms(&Vector3::from(q))[j];
    let c = &p.cylinders[j];
    // Extension (the head area) turns the joint the digging way when dy/dθ has its sign.
    let area = if arm * sign > 0.0 { c.head_area } else { c.annulus_area };
    let t = tip(model, q);
    let radius = (crate::planar::point([t[0], t[1]]) - model.frames(&Vector3::from(q)).joint[j]).norm();
    p.hydraulics.relief_pressure * area * arm.abs() / radius
}

/// The step that finds a joint's digging direction, rad.
const SIGN_STEP: f64 = 1e-6;

/// The digging forces at the relief pressure. A joint digs in the direction that closes
/// the linkage: the bucket's curl closes the angle at the bucket pin between the arm pin and
/// the tip, the arm's crowd the angle at the arm pin between the boom foot and the bucket
/// pin. The cylinder then extends or retracts, and its head or annulus area takes the
/// relief pressure; the force at the tip is that ram force times the moment arm dy/dθ over
/// the tip's distance from the joint.
pub fn digging_forces(model: &ReferenceModel) -> DiggingForces {
    let nan = Figure { value: f64::NAN, pose: q_mid(&JointBox::of(model)) };
    DiggingForces {
        bucket_digging_force: figure(model, DatasheetFigure::BucketDiggingForce).unwrap_or(nan),
        arm_digging_force: figure(model, DatasheetFigure::ArmDiggingForce).unwrap_or(nan),
    }
}

/// Every figure a `datasheet:` can give, computed from the model (`None` where the linkage
/// cannot take the pose, e.g. the arm vertical).
pub fn figures(model: &ReferenceModel) -> Vec<(DatasheetFigure, Option<Figure>)> {
    DatasheetFigure::ALL.into_iter().map(|key| (key, figure(model, key))).collect()
}

/// Where a four-bar keeps one of its pins.
type PinOf = fn(&mut excavator_spec::ir::FourBar) -> &mut [f64; 2];

/// How far a pin is moved to find what a figure is sensitive to, m.
pub const PIN_STEP: f64 = 1e-3;

/// One geometric number of a spec, by its YAML path and coordinate (`[0]` x, `[1]` z), or
/// for a URDF linkage's joints and tip, by the URDF's joint name and the planar axis.
#[derive(Clone, Debug, PartialEq)]
pub struct PinCoordinate {
    pub path: String,
}

/// Each pin coordinate of the spec (joint origins, the tip, the cylinders' pins and the
/// four-bar's links) and what a [`PIN_STEP`] move of it does to each of `wanted`: per
/// coordinate, the figures' changes per metre, in the order of `wanted`.
pub fn pin_sensitivities(spec: &MachineSpec, wanted: &[DatasheetFigure]) -> Vec<(PinCoordinate, Vec<Option<f64>>)> {
    let of = |s: &MachineSpec| {
        let model = ReferenceModel::new(s);
        wanted.iter().map(|&key| figure(&model, key)).collect::<Vec<_>>()
    };
    let base = of(spec);
    let mut out = Vec::new();
    let mut try_move = |path: String, edit: &dyn Fn(&mut MachineSpec)| {
        let mut moved = spec.clone();
        edit(&mut moved);
        let after = of(&moved);
        let slopes = base
            .iter()
            .zip(&after)
            .map(|(a, b)| match (a, b) {
                (Some(a), Some(b)) => Some((b.value - a.value) / PIN_STEP),
                _ => None,
            })
            .collect();
        out.push((PinCoordinate { path }, slopes));
    };
    // A URDF linkage's joints and tip are the URDF's, named by its joints and planar axes.
    let urdf = match &spec.linkage.source {
        excavator_spec::ir::LinkageSource::Urdf { written, .. } => Some(written.as_str()),
        excavator_spec::ir::LinkageSource::Yaml => None,
    };
    let axis = ["x", "z"];
    for j in Joint::ALL {
        let i = j.index();
        for c in 0..2 {
            let path = match urdf {
                Some(file) => format!("{file}: joint {}'s origin ({})", spec.linkage.joint_names[i], axis[c]),
                None => format!("linkage.{}.joint.origin[{c}]", j.key()),
            };
            try_move(path, &|s| s.linkage.joints[i].origin[c] += PIN_STEP);
        }
    }
    for c in 0..2 {
        let path = match urdf {
            Some(file) => format!("{file}: the tip ({})", axis[c]),
            None => format!("linkage.tip[{c}]"),
        };
        try_move(path, &|s| s.linkage.tip[c] += PIN_STEP);
    }
    for j in Joint::ALL {
        let i = j.index();
        for c in 0..2 {
            let key = j.key();
            match &spec.cylinders[i].linkage {
                CylinderLinkage::TwoPin { .. } => {
                    try_move(format!("cylinders.{key}.base_pin[{c}]"), &|s| {
                        if let CylinderLinkage::TwoPin { base, .. } = &mut s.cylinders[i].linkage {
                            base.at[c] += PIN_STEP;
                        }
                    });
                    try_move(format!("cylinders.{key}.rod_pin[{c}]"), &|s| {
                        if let CylinderLinkage::TwoPin { rod, .. } = &mut s.cylinders[i].linkage {
                            rod.at[c] += PIN_STEP;
                        }
                    });
                }
                CylinderLinkage::FourBar(_) => {
                    let pins: [(&str, PinOf); 3] = [
                        ("base_pin", |f| &mut f.base.at),
                        ("four_bar.h_link_pivot", |f| &mut f.h_link_pivot.at),
                        ("four_bar.bucket_link_pin", |f| &mut f.bucket_link_pin.at),
                    ];
                    for (name, pin) in pins {
                        try_move(format!("cylinders.{key}.{name}[{c}]"), &|s| {
                            if let CylinderLinkage::FourBar(f) = &mut s.cylinders[i].linkage {
                                pin(f)[c] += PIN_STEP;
                            }
                        });
                    }
                }
            }
        }
        if let CylinderLinkage::FourBar(_) = &spec.cylinders[i].linkage {
            for name in ["h_link_length", "bucket_link_length"] {
                try_move(format!("cylinders.{}.four_bar.{name}", j.key()), &|s| {
                    if let CylinderLinkage::FourBar(f) = &mut s.cylinders[i].linkage {
                        *if name == "h_link_length" { &mut f.h_link_length } else { &mut f.bucket_link_length } +=
                            PIN_STEP;
                    }
                });
            }
        }
    }
    out
}
