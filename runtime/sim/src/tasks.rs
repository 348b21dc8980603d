//! The paper's experiments as Cartesian reference trajectories for the bucket tip
//! (x₄, z₄, θ_O4), planned for any machine from its own geometry.
//!
//! The ground is the base frame's z = 0 plane (docs/conventions.md). A task is a list of
//! waypoints joined by minimum-jerk segments (straight lines in (x, z, θ_O4)), or held
//! steps; every reference pose is checked against the machine's inverse kinematics when
//! the task is planned, so a task that does not fit a machine fails before it runs.

use excavator_control::{KinematicsError, Machine, TipReference, Vector3};

/// What the machine is doing, for metrics and for the payload.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Phase {
    /// Moving in free space.
    Free,
    /// Planned to be in the soil.
    Digging,
    /// Emptying the bucket.
    Dumping,
}

/// One waypoint: reach `pose` at `time`; `step` jumps there instead of blending.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Waypoint {
    pub time: f64,
    pub pose: Vector3<f64>,
    pub phase: Phase,
    pub step: bool,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Task {
    pub name: &'static str,
    pub waypoints: Vec<Waypoint>,
    /// The force the environment is expected to exert on the tip while digging (for the
    /// hybrid controller's force set-point), N.
    pub contact_force: Vector3<f64>,
    /// The planned depth of cut below the ground, m (zero for tasks in free space).
    pub depth: f64,
}

/// Why a task does not fit a machine.
#[derive(Clone, Debug, PartialEq)]
pub struct TaskError {
    pub task: &'static str,
    pub message: String,
}

impl std::fmt::Display for TaskError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "the {} task does not fit this machine: {}", self.task, self.message)
    }
}

impl std::error::Error for TaskError {}

/// Minimum-jerk blend over [0, 1]: s, ds/dτ, d²s/dτ².
fn min_jerk(t: f64) -> (f64, f64, f64) {
    let t = t.clamp(0.0, 1.0);
    let (t2, t3) = (t * t, t * t * t);
    (
        10.0 * t3 - 15.0 * t2 * t2 + 6.0 * t3 * t2,
        30.0 * t2 - 60.0 * t3 + 30.0 * t2 * t2,
        60.0 * t - 180.0 * t2 + 120.0 * t3,
    )
}

/// The names `--task` accepts.
pub const TASKS: &[&str] = &["dig", "cut", "load", "free", "excite"];

/// How long the `excite` task moves, s (after its opening second's hold).
pub const EXCITE_DURATION: f64 = 40.0;
/// The `excite` task's mean joint speed on its largest move for a machine of the PC05's
/// 3.3 m reach, rad/s (its peak is 1.875×); scaled by √(3.3 m / reach), as joint speeds
/// scale between machines of one shape (Froude).
const EXCITE_SPEED: f64 = 0.5;
/// The reach [`EXCITE_SPEED`] is for, m.
const EXCITE_REACH: f64 = 3.3;

/// The `i`-th point of the van der Corput sequence in base `b`, in [0, 1).
fn van_der_corput(mut i: u32, b: u32) -> f64 {
    let (mut f, mut r) = (1.0, 0.0);
    while i > 0 {
        f /= f64::from(b);
        r += f * f64::from(i % b);
        i /= b;
    }
    r
}

impl Task {
    /// The reference at time `t`, and the phase.
    pub fn reference(&self, t: f64) -> (TipReference, Phase) {
        let w = &self.waypoints;
        let Some(first) = w.first() else { return (TipReference::hold(Vector3::zeros()), Phase::Free) };
        if t <= first.time {
            return (TipReference::hold(first.pose), first.phase);
        }
        for pair in w.windows(2) {
            // By reference: copying each pair before the test was half of the scan's cost.
            let (a, b) = (&pair[0], &pair[1]);
            if t <= b.time {
                if b.step {
                    return (TipReference::hold(a.pose), b.phase);
                }
                let duration = b.time - a.time;
                let (s, sd, sdd) = min_jerk((t - a.time) / duration);
                let delta = b.pose - a.pose;
                let r = TipReference {
                    pose: a.pose + delta * s,
                    velocity: delta * (sd / duration),
                    acceleration: delta * (sdd / (duration * duration)),
                    force: Vector3::zeros(),
                };
                return (r, b.phase);
            }
        }
        let last = w[w.len() - 1];
        (TipReference::hold(last.pose), last.phase)
    }

    pub fn duration(&self) -> f64 {
        self.waypoints.last().map_or(0.0, |w| w.time)
    }

    /// Checks every reference pose, sampled every `dt`, against inverse kinematics.
    pub fn check<M: Machine>(&self, m: &M, dt: f64) -> Result<(), TaskError> {
        let n = (self.duration() / dt).ceil() as usize;
        for k in 0..=n {
            let t = k as f64 * dt;
            let (r, _) = self.reference(t);
            if let Err(e) = m.inverse_kinematics(&r.pose) {
                return Err(TaskError {
                    task: self.name,
                    message: format!(
                        "at t = {t:.2} s the tip reference (x {:.3} m, z {:.3} m, θ_O4 {:.1} deg) cannot be reached: {e}",
                        r.pose[0],
                        r.pose[1],
                        r.pose[2].to_degrees()
                    ),
                });
            }
        }
        Ok(())
    }
}

/// The machine's geometry as the planner needs it.
struct Geometry {
    /// The farthest ground point the tip reaches with the bucket vertical, m.
    far: f64,
    /// |boom| + |arm| + |tip|, m.
    reach: f64,
}

fn deg(d: f64) -> f64 {
    d.to_radians()
}

/// What the planner needs of a machine besides its kinematics.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Shape {
    /// |boom| + |arm| + |tip|, m.
    pub reach: f64,
    /// The angle of the bucket's pin-to-tip line in the bucket frame, rad: 0 where the
    /// bucket frame's x axis runs to the tip (the built-in specs), anything in a frame drawn
    /// otherwise. The planner's bucket attitudes are that line's, as a digger sees them:
    /// θ_O4 = attitude − `tip_angle`.
    pub tip_angle: f64,
}

impl Shape {
    /// The shape of `spec`, whose reach the caller has measured.
    pub fn of(spec: &excavator_spec::MachineSpec, reach: f64) -> Shape {
        let tip = spec.linkage.tip;
        Shape { reach, tip_angle: tip[1].atan2(tip[0]) }
    }
}

fn geometry<M: Machine>(m: &M, shape: Shape) -> Result<Geometry, TaskError> {
    let (reach, mut far) = (shape.reach, None);
    let n = 400;
    for k in (1..=n).rev() {
        let x = reach * f64::from(k) / f64::from(n);
        if m.inverse_kinematics(&Vector3::new(x, 0.0, deg(-90.0) - shape.tip_angle)).is_ok() {
            far = Some(x);
            break;
        }
    }
    let far = far.ok_or_else(|| TaskError {
        task: "dig",
        message: "the tip cannot reach the ground (z = 0 of the base frame) with the bucket vertical".into(),
    })?;
    Ok(Geometry { far, reach })
}

/// The nearest bucket attitude to `psi` (the pin-to-tip line's angle, within ±60°) at
/// which the tip reaches (x, z), as a pose: θ_O4 = attitude − `tip_angle`.
///
/// The pose's θ_O4 is the machine's own: the sum of its relative joint angles, which with
/// angle offsets may lie whole turns away from `psi` (−80° may be 280° on a machine whose
/// frames are turned). The inverse kinematics does not mind, but the outer law compares
/// the reference with the tip's θ_O4, so the reference takes the turn of the pose it asks
/// for.
fn feasible<M: Machine>(
    m: &M,
    (x, z, psi): (f64, f64, f64),
    tip_angle: f64,
    task: &'static str,
) -> Result<Vector3<f64>, TaskError> {
    let mut last: Option<KinematicsError> = None;
    for k in 0..=24 {
        let offset = deg(5.0 * f64::from((k + 1) / 2)) * if k % 2 == 0 { 1.0 } else { -1.0 };
        let pose = Vector3::new(x, z, psi + offset - tip_angle);
        match m.inverse_kinematics(&pose) {
            Ok(q) => {
                let turns = ((m.tip_pose(&q)[2] - pose[2]) / std::f64::consts::TAU).round();
                return Ok(Vector3::new(x, z, pose[2] + turns * std::f64::consts::TAU));
            }
            Err(e) => last = Some(e),
        }
    }
    Err(TaskError {
        task,
        message: format!(
            "no bucket angle within 60 deg of {:.0} deg reaches x {x:.3} m, z {z:.3} m ({})",
            psi.to_degrees(),
            last.map_or_else(String::new, |e| e.to_string())
        ),
    })
}

fn waypoint(time: f64, pose: Vector3<f64>, phase: Phase) -> Waypoint {
    Waypoint { time, pose, phase, step: false }
}

/// Plans the named task for machine `m` of shape `shape`; `contact_force` is the soil's
/// expected reaction while digging.
pub fn plan<M: Machine>(name: &str, m: &M, shape: Shape, contact_force: Vector3<f64>) -> Result<Task, TaskError> {
    let g = geometry(m, shape)?;
    let tip_angle = shape.tip_angle;
    let (far, r) = (g.far, g.reach);
    // The paper's 0.2 m cut for the 1.5 t PC05 (reach 3.3 m) is 6 % of the reach.
    let depth = 0.06 * r;
    let air = 0.1 * r;
    // Penetrate–drag–curl (Figs. 5–6), shared by dig and load: in at 83 % of the ground reach, drag to
    // 55 %, curl out; `at(x, z, ψ)` is the pose at x·far, z, ψ degrees.
    let digging_pass =
        |at: &dyn Fn(f64, f64, f64) -> Result<Vector3<f64>, TaskError>| -> Result<Vec<Waypoint>, TaskError> {
            Ok(vec![
                waypoint(0.0, at(0.86, air, -80.0)?, Phase::Free),
                waypoint(1.0, at(0.86, air, -80.0)?, Phase::Free),
                waypoint(2.5, at(0.83, 0.0, -90.0)?, Phase::Free),
                waypoint(4.0, at(0.79, -depth, -100.0)?, Phase::Digging),
                waypoint(8.0, at(0.55, -depth, -120.0)?, Phase::Digging),
                waypoint(10.5, at(0.48, air, -200.0)?, Phase::Digging),
            ])
        };
    let task = match name {
        // The digging pass and a hold (Figs. 5–6).
        "dig" => {
            let f = |x: f64, z: f64, psi: f64| feasible(m, (x * far, z, deg(psi)), tip_angle, "dig");
            let mut waypoints = digging_pass(&f)?;
            waypoints.push(waypoint(12.0, f(0.48, air, -200.0)?, Phase::Free));
            Task { name: "dig", waypoints, contact_force, depth }
        }
        // Rotary cutting (Fig. 7): the arm cylinder steps between 15 % and 37 % of its
        // stroke (0.07 and 0.17 m on the PC05), boom and bucket held, in free space.
        "cut" => {
            let p = m.parameters();
            let stroke = p.cylinders[1].stroke;
            let mid = |i: usize, f: f64| p.joint_lower[i] + f * (p.joint_upper[i] - p.joint_lower[i]);
            let held = m.cylinder_positions(&Vector3::new(mid(0, 0.6), mid(1, 0.5), mid(2, 0.5)));
            let pose_at = |y_arm: f64| -> Result<Vector3<f64>, TaskError> {
                let q = m.joint_angles(&Vector3::new(held[0], y_arm, held[2])).map_err(|e| TaskError {
                    task: "cut",
                    message: format!("the arm cylinder cannot be placed at {y_arm:.3} m: {e}"),
                })?;
                Ok(m.tip_pose(&q))
            };
            let (low, high) = (pose_at(0.152 * stroke)?, pose_at(0.37 * stroke)?);
            let mut waypoints = vec![waypoint(0.0, low, Phase::Free), waypoint(0.5, low, Phase::Free)];
            for k in 0..4 {
                let t = 0.5 + 2.0 * f64::from(k);
                let to = if k % 2 == 0 { high } else { low };
                waypoints.push(Waypoint { time: t + 0.01, pose: to, phase: Phase::Free, step: true });
                waypoints.push(Waypoint { time: t + 2.0, pose: to, phase: Phase::Free, step: false });
            }
            Task { name: "cut", waypoints, contact_force: Vector3::zeros(), depth: 0.0 }
        }
        // One truck-loading pass (Figs. 11–12): dig as above, lift over the truck, dump,
        // return.
        "load" => {
            let f = |x: f64, z: f64, psi: f64| feasible(m, (x * far, z, deg(psi)), tip_angle, "load");
            let truck = 0.35 * r;
            let mut waypoints = digging_pass(&f)?;
            waypoints.extend([
                waypoint(13.0, f(0.7, truck, -200.0)?, Phase::Free),
                waypoint(15.0, f(0.7, truck, -60.0)?, Phase::Dumping),
                waypoint(16.0, f(0.7, truck, -60.0)?, Phase::Dumping),
                waypoint(18.5, f(0.86, air, -80.0)?, Phase::Free),
                waypoint(20.0, f(0.86, air, -80.0)?, Phase::Free),
            ]);
            Task { name: "load", waypoints, contact_force, depth }
        }
        // Free-space tracking: a rectangle in the air.
        "free" => {
            let f = |x: f64, z: f64, psi: f64| feasible(m, (x * far, z, deg(psi)), tip_angle, "free");
            let (lo, hi) = (0.15 * r, 0.35 * r);
            let corners = [f(0.8, lo, -90.0)?, f(0.55, lo, -110.0)?, f(0.55, hi, -110.0)?, f(0.8, hi, -90.0)?];
            let mut waypoints = vec![waypoint(0.0, corners[0], Phase::Free), waypoint(1.0, corners[0], Phase::Free)];
            for (k, c) in corners.iter().cycle().skip(1).take(4).enumerate() {
                waypoints.push(waypoint(1.0 + 2.5 * (k as f64 + 1.0), *c, Phase::Free));
            }
            waypoints.push(waypoint(12.0, corners[0], Phase::Free));
            Task { name: "free", waypoints, contact_force: Vector3::zeros(), depth: 0.0 }
        }
        // Excitation for identification (issue 22): minimum-jerk moves between poses of a
        // Halton sequence over the middle 70 % of each joint's range (away from the end
        // stops), each as long as its largest joint move at EXCITE_SPEED; a pose whose
        // straight tip path from the last leaves the reachable set, or comes within a tenth
        // of the reach of the ground, is skipped.
        "excite" => {
            let p = m.parameters();
            let (lo, hi) = (p.joint_lower, p.joint_upper);
            let joints_at = |i: u32| {
                Vector3::from_fn(|j, _| lo[j] + (0.15 + 0.7 * van_der_corput(i, [2, 3, 5][j])) * (hi[j] - lo[j]))
            };
            let mut first = 1;
            while m.tip_pose(&joints_at(first))[1] < air && first < 100 {
                first += 1;
            }
            let mut q_last = joints_at(first);
            let start = m.tip_pose(&q_last);
            let mut waypoints = vec![waypoint(0.0, start, Phase::Free), waypoint(1.0, start, Phase::Free)];
            let mut t = 1.0;
            for i in first + 1..4000 {
                if t >= 1.0 + EXCITE_DURATION {
                    break;
                }
                let q = joints_at(i);
                let (from, to) = (m.tip_pose(&q_last), m.tip_pose(&q));
                let reachable = (0..=40).all(|k| {
                    let pose = from + (to - from) * (f64::from(k) / 40.0);
                    pose[1] >= air && m.inverse_kinematics(&pose).is_ok()
                });
                if !reachable {
                    continue;
                }
                t += (q - q_last).amax() / (EXCITE_SPEED * (EXCITE_REACH / r).sqrt()) + 0.3;
                waypoints.push(waypoint(t, to, Phase::Free));
                q_last = q;
            }
            Task { name: "excite", waypoints, contact_force: Vector3::zeros(), depth: 0.0 }
        }
        other => {
            return Err(TaskError {
                task: "unknown",
                message: format!("no task is called {other:?} (the tasks are {})", TASKS.join(", ")),
            });
        }
    };
    task.check(m, 0.01)?;
    Ok(task)
}
