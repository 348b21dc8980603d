//! A closed-loop dig for any spec, and the numbers it is judged by (shared by
//! `closed_loop.rs` and `machine_corpus.rs`): the paper's experiment — impedance control,
//! the penetrate–drag–curl dig task planned from the machine's own geometry, sandy loam —
//! with the controller and the plant both built from the spec by the reference model
//! (`excavator_sim::scenario`), so that nothing here knows which machine it runs.

use std::path::{Path, PathBuf};

use excavator_model::ReferenceModel;
use excavator_sim::run::Recording;
use excavator_sim::scenario::{Scenario, simulate};
use nalgebra::{Matrix3, Vector3};

/// Every spec in `machine-specs/`, sorted.
pub fn specs() -> Vec<PathBuf> {
    specs_in("machine-specs", 1)
}

/// Every spec in the workspace's folder `dir`, sorted; at least `at_least` of them.
pub fn specs_in(dir: &str, at_least: usize) -> Vec<PathBuf> {
    let dir = excavator_tests::workspace_root().join(dir);
    let entries = std::fs::read_dir(&dir).unwrap_or_else(|e| panic!("{}: {e}", dir.display()));
    let mut specs: Vec<PathBuf> = entries
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "yaml"))
        .collect();
    specs.sort();
    assert!(specs.len() >= at_least, "{} specs in {}, expected at least {at_least}", specs.len(), dir.display());
    specs
}

/// The closed-loop tests' regression bounds, fractions of the machine's reach (the numbers
/// they were set against are in tests/tests/closed_loop.rs and docs/machines.md).
pub const FREE_RMS_BOUND: f64 = 0.006;
pub const FREE_MAX_BOUND: f64 = 0.01;
pub const IMPEDANCE_RMS_BOUND: f64 = 0.02;
pub const IMPEDANCE_MAX_BOUND: f64 = 0.04;
/// RMS valve voltage, a fraction of the voltage limit (a chattering valve sits near 0.7).
pub const VALVE_RMS_BOUND: f64 = 0.35;

/// How a dig went.
#[derive(Clone, Debug)]
pub struct Dig {
    pub name: String,
    /// |boom| + |arm| + |tip|, m: the scale the errors are judged at.
    pub reach: f64,
    pub duration: f64,
    /// Every recorded state, reference and command was finite.
    pub finite: bool,
    /// Tip position error |(x, z)_r − (x, z)| after the first second and before the first
    /// contact, m.
    pub free_rms: f64,
    pub free_max: f64,
    /// From the first contact on, in the soil and out of it: the tip against the pose the
    /// target impedance asks for, x_c = x_r − e_c, with e_c from
    /// M_t ë_c + B_t ė_c + K_t e_c = F_e driven by the soil's true reaction
    /// (docs/conventions.md; eq. 12 with F_r = 0), m. After the tip leaves the soil e_c
    /// relaxes at the target impedance's slow pole, which x_r alone would count as error.
    pub impedance_rms: f64,
    pub impedance_max: f64,
    /// The outer law's sliding function s of eq. 14 on x₄ and z₄, RMS of |(s_x, s_z)|:
    /// after the first second and before the first contact, and from the contact on, m/s.
    pub sliding_free: f64,
    pub sliding_after: f64,
    /// The same over the run's last second, when the task holds its last pose, m/s.
    pub sliding_end: f64,
    /// The largest tip speed the reference asks for, |(ẋ_r, ż_r)|, m/s: the scale of s.
    pub peak_speed: f64,
    /// When the tip first went below the ground, s.
    pub contact_at: Option<f64>,
    /// The largest F_t, N.
    pub peak_digging_force: f64,
    /// Soil in the bucket at the end, and what a full bucket holds, kg.
    pub payload: f64,
    pub full_bucket: f64,
    /// Time with any valve saturated, s.
    pub saturated: f64,
    /// RMS valve voltage per cylinder as a fraction of its voltage limit.
    pub valve_rms: [f64; 3],
}

impl std::fmt::Display for Dig {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let pct = |x: f64| 100.0 * x / self.reach;
        write!(
            f,
            "{}: reach {:.2} m, {:.1} s: before contact rms {:.1} mm ({:.2} %) max {:.1} mm ({:.2} %); in soil from {} \
             s, after it against the impedance rms {:.1} mm ({:.2} %) max {:.1} mm ({:.2} %); peak F_t {:.0} N; \
             payload {:.1} of {:.1} kg; \
             saturated {:.2} s; valve rms {:.0}/{:.0}/{:.0} % of range; sliding function rms {:.3} m/s before \
             contact, {:.3} m/s after, {:.3} m/s in the last second ({:.0} %, {:.0} %, {:.1} % of the peak tip speed \
             {:.2} m/s)",
            self.name,
            self.reach,
            self.duration,
            1e3 * self.free_rms,
            pct(self.free_rms),
            1e3 * self.free_max,
            pct(self.free_max),
            self.contact_at.map_or("never".into(), |t| format!("{t:.2}")),
            1e3 * self.impedance_rms,
            pct(self.impedance_rms),
            1e3 * self.impedance_max,
            pct(self.impedance_max),
            self.peak_digging_force,
            self.payload,
            self.full_bucket,
            self.saturated,
            100.0 * self.valve_rms[0],
            100.0 * self.valve_rms[1],
            100.0 * self.valve_rms[2],
            self.sliding_free,
            self.sliding_after,
            self.sliding_end,
            100.0 * self.sliding_free / self.peak_speed,
            100.0 * self.sliding_after / self.peak_speed,
            100.0 * self.sliding_end / self.peak_speed,
            self.peak_speed,
        )
    }
}

/// Runs the first `duration` seconds of the dig (`None`: all of it) for the spec at `path`.
pub fn dig(path: &Path, duration: Option<f64>) -> Result<Dig, String> {
    let display = path.file_name().map_or_else(|| path.display().to_string(), |f| f.to_string_lossy().into_owned());
    let (loaded, _) = excavator_model::checks::load_and_check(path, &display).map_err(|d| d.to_string())?;
    let spec = &loaded.spec;
    let model = ReferenceModel::new(spec);
    let scenario = Scenario { duration, ..Scenario::default() };
    let rec = simulate(&model, spec, &scenario, |_| {}).map_err(|e| format!("{}: {e}", spec.name))?;
    let reach = model.chain.origin[1].norm() + model.chain.origin[2].norm() + model.chain.tip.norm();
    let gains = excavator_model::controller_gains(spec);
    let full_bucket =
        spec.linkage.bucket.as_ref().map_or(0.0, |b| b.capacity) * scenario.soil.map_or(0.0, |s| s.density);
    let limits: Vec<f64> = spec.cylinders.iter().map(|c| c.valve.voltage_max.min(-c.valve.voltage_min)).collect();
    Ok(judge(
        spec.name.clone(),
        reach,
        &rec,
        (&gains.impedance.mass, &gains.impedance.damping, &gains.impedance.stiffness),
        full_bucket,
        &limits,
    ))
}

/// RMS and maximum of a series of errors.
#[derive(Default)]
struct Errors {
    sum_of_squares: f64,
    count: usize,
    max: f64,
}

impl Errors {
    fn add(&mut self, err: f64) {
        self.sum_of_squares += err * err;
        self.count += 1;
        self.max = self.max.max(err);
    }

    fn rms(&self) -> f64 {
        if self.count > 0 { (self.sum_of_squares / self.count as f64).sqrt() } else { 0.0 }
    }
}

fn judge(
    name: String,
    reach: f64,
    rec: &Recording,
    (mass, damping, stiffness): (&Matrix3<f64>, &Matrix3<f64>, &Matrix3<f64>),
    full_bucket: f64,
    limits: &[f64],
) -> Dig {
    let s = &rec.samples;
    let dt = rec.sample_time;
    // The target impedance, integrated as the controller does (backward Euler).
    let step = (mass + damping * dt + stiffness * (dt * dt)).try_inverse().unwrap_or_else(Matrix3::zeros);
    let (mut e, mut ed) = (Vector3::zeros(), Vector3::zeros());
    let (mut free, mut impedance) = (Errors::default(), Errors::default());
    let (mut sliding_free, mut sliding_after, mut sliding_end) =
        (Errors::default(), Errors::default(), Errors::default());
    let last_second = s.last().map_or(0.0, |x| x.time) - 1.0;
    let mut finite = true;
    let mut d = Dig {
        name,
        reach,
        duration: s.len() as f64 * dt,
        finite: true,
        free_rms: 0.0,
        free_max: 0.0,
        impedance_rms: 0.0,
        impedance_max: 0.0,
        sliding_free: 0.0,
        sliding_after: 0.0,
        sliding_end: 0.0,
        peak_speed: 0.0,
        contact_at: None,
        peak_digging_force: 0.0,
        payload: s.last().map_or(0.0, |x| x.payload),
        full_bucket,
        saturated: 0.0,
        valve_rms: [0.0; 3],
    };
    for x in s {
        finite &= x.tip.iter().chain(x.joint_angles.iter()).chain(x.joint_velocities.iter()).all(|v| v.is_finite())
            && x.head_pressures.iter().chain(&x.rod_pressures).chain(&x.valve_voltages).all(|v| v.is_finite())
            && x.reference.pose.iter().all(|v| v.is_finite());
        let f_e = Vector3::from(x.contact.load) + x.reference.force;
        let acc = step * (f_e - damping * ed - stiffness * (e + ed * dt));
        ed += acc * dt;
        e += ed * dt;
        if x.contact.depth > 0.0 {
            d.contact_at.get_or_insert(x.time);
        }
        let sliding = x.sliding[0].hypot(x.sliding[1]);
        if d.contact_at.is_some() {
            let c = x.reference.pose - e - x.tip;
            impedance.add(c[0].hypot(c[1]));
            sliding_after.add(sliding);
        } else if x.time >= 1.0 {
            let c = x.reference.pose - x.tip;
            free.add(c[0].hypot(c[1]));
            sliding_free.add(sliding);
        }
        if x.time > last_second {
            sliding_end.add(sliding);
        }
        d.peak_digging_force = d.peak_digging_force.max(x.contact.tangential.abs());
        d.peak_speed = d.peak_speed.max(x.reference.velocity[0].hypot(x.reference.velocity[1]));
        if x.valve_saturated.iter().any(|v| *v) {
            d.saturated += dt;
        }
        for i in 0..3 {
            d.valve_rms[i] += (x.valve_voltages[i] / limits[i]).powi(2);
        }
    }
    d.finite = finite;
    (d.free_rms, d.free_max) = (free.rms(), free.max);
    (d.impedance_rms, d.impedance_max) = (impedance.rms(), impedance.max);
    (d.sliding_free, d.sliding_after, d.sliding_end) = (sliding_free.rms(), sliding_after.rms(), sliding_end.rms());
    d.valve_rms = d.valve_rms.map(|v| (v / s.len().max(1) as f64).sqrt());
    d
}
