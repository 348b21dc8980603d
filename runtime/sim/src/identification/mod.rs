//! Identification of a machine's inertial parameters and cylinder friction from a log
//! (issue 22): the encoders' angles smoothed and differentiated without phase lag, joint
//! torques from the chamber pressures (or the load pins) through the moment arms, weighted
//! least squares on the model's regressor ([`excavator_model::identify`]), scored on a
//! held-out tail of the log, and the result written back into the spec.

pub mod log;
pub mod zero_phase;

use std::fmt::Write as _;

use excavator_control::{Machine, Vector3};
use excavator_model::ReferenceModel;
use excavator_model::identify::{self, Identified, IdentifyError, Physical, Sample, physical, predict, unknown_name};
use excavator_model::regressor::PER_LINK;
use excavator_spec::edit::{self, BODIES, Change, Edit};
use excavator_spec::{LoadedSpec, MachineSpec};

use self::log::JointLog;
use self::zero_phase::{LowPass, derivatives};

/// The samples in which a joint's piston must move for its row to identify anything.
pub const MIN_MOVING_SAMPLES: usize = 50;

/// Where the joint torques come from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TorqueSource {
    /// A₁P₁ − A₂P₂ of each cylinder: the force before the cylinder's friction, so the
    /// friction is identified too.
    Pressures,
    /// The load pins at the rod eyes: the force after friction, which then comes out near 0.
    LoadPins,
}

/// How a log is turned into regression samples.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Settings {
    /// The zero-phase low-pass filter's cutoff, Hz.
    pub cutoff: f64,
    pub torque: TorqueSource,
    /// The share of the log, at its end, kept out of the fit to score the prediction.
    pub held_out: f64,
    /// A joint's row is left out while its piston is slower than this many times the
    /// cylinder's breakaway velocity (the Stribeck region, where friction is not the
    /// Coulomb-plus-viscous model's).
    pub slow_piston: f64,
}

impl Default for Settings {
    /// A 4 Hz cutoff: the excitation's joint motion is below 1 Hz, while the encoders'
    /// quantisation, differentiated twice, and the oil column's 5–50 Hz ringing are above.
    /// A quarter of the log held out. Three breakaway velocities: the Stribeck bump has
    /// decayed to e⁻⁹ there.
    fn default() -> Self {
        Settings { cutoff: 4.0, torque: TorqueSource::Pressures, held_out: 0.25, slow_piston: 3.0 }
    }
}

/// What an identification found.
#[derive(Clone, Debug)]
pub struct Report {
    pub identified: Identified,
    /// Mass properties for the spec, consistent with a rigid body.
    pub physical: Physical,
    /// The friction as written: (Coulomb N, viscous N·s/m) per cylinder, negative
    /// estimates clipped to zero.
    pub friction: [(f64, f64); 3],
    pub clipped: Vec<String>,
    /// RMS torque prediction error on the held-out samples, N·m, and the RMS torque there.
    pub held_out_error: [f64; 3],
    pub held_out_torque: [f64; 3],
    pub fitted_samples: usize,
    pub held_out_samples: usize,
    pub sample_time: f64,
    pub settings: Settings,
}

/// Why a log cannot be identified.
#[derive(Clone, Debug, PartialEq)]
pub enum LogError {
    /// The log or the settings do not allow it (too short for the filter).
    Unusable(String),
    NotIdentifiable(IdentifyError),
    NotPhysical(String),
}

impl std::fmt::Display for LogError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            LogError::Unusable(m) | LogError::NotPhysical(m) => f.write_str(m),
            LogError::NotIdentifiable(e) => write!(f, "{e}"),
        }
    }
}

/// The regression samples of a log: smoothed θ, θ̇, θ̈ and the joint torques.
pub fn samples(
    model: &ReferenceModel,
    spec: &MachineSpec,
    log: &JointLog,
    settings: &Settings,
) -> Result<Vec<Sample>, LogError> {
    let dt = log.sample_time();
    let n = log.time.len();
    let filter = LowPass::new(settings.cutoff, dt).ok_or_else(|| {
        LogError::Unusable(format!(
            "a {} Hz cutoff needs samples faster than {} s; the log's are {dt} s apart",
            settings.cutoff,
            0.5 / settings.cutoff
        ))
    })?;
    // The ends, where the filter started from rest, are left out: one cutoff period each.
    let edge = ((1.0 / (settings.cutoff * dt)).ceil() as usize).max(1);
    if n < 2 * edge + 2 {
        return Err(LogError::Unusable(format!(
            "the log has {n} samples at {dt} s; identification needs more than the {} s the filter's ends take",
            (2 * edge) as f64 * dt
        )));
    }
    let areas = model.parameters().cylinders.each_ref().map(|c| (c.head_area, c.annulus_area));
    let slow = spec.cylinders.each_ref().map(|c| settings.slow_piston * c.friction.breakaway_velocity);
    let filtered = |signal: &dyn Fn(usize) -> f64| {
        let mut x: Vec<f64> = (0..n).map(signal).collect();
        filter.filtfilt(&mut x);
        x
    };
    let angles = [0, 1, 2].map(|i| filtered(&|k| log.joint_angles[k][i]));
    let forces = [0, 1, 2].map(|i| {
        filtered(&|k| match settings.torque {
            TorqueSource::Pressures => areas[i].0 * log.head_pressures[k][i] - areas[i].1 * log.rod_pressures[k][i],
            TorqueSource::LoadPins => log.ram_forces[k][i],
        })
    });
    let mut out = Vec::with_capacity(n - 2 * edge);
    for k in edge..n - edge {
        let (mut q, mut qd, mut qdd) = (Vector3::zeros(), Vector3::zeros(), Vector3::zeros());
        for i in 0..3 {
            [q[i], qd[i], qdd[i]] = derivatives(&angles[i], k, dt);
        }
        let arms = model.moment_arms(&q);
        let mut s = Sample::new(q, qd, qdd, Vector3::from_fn(|i, _| arms[i] * forces[i][k]));
        for i in 0..3 {
            if (arms[i] * qd[i]).abs() < slow[i] {
                s.weight[i] = 0.0;
            }
        }
        out.push(s);
    }
    Ok(out)
}

/// Identifies the spec's parameters from `log`.
pub fn identify_log(
    model: &ReferenceModel,
    spec: &MachineSpec,
    log: &JointLog,
    settings: &Settings,
) -> Result<Report, LogError> {
    if !(0.0..0.9).contains(&settings.held_out) {
        return Err(LogError::Unusable(format!(
            "the held-out share must be from 0 to 0.9 (got {})",
            settings.held_out
        )));
    }
    let all = samples(model, spec, log, settings)?;
    let split = ((1.0 - settings.held_out) * all.len() as f64).round() as usize;
    let (fit, held) = all.split_at(split.min(all.len()));
    // A joint whose piston never leaves the stiction band says nothing of its friction, and
    // little of its link: name the motion that is missing before the regression does.
    let still: Vec<String> = (0..3)
        .filter(|&i| fit.iter().filter(|s| s.weight[i] > 0.0).count() < MIN_MOVING_SAMPLES)
        .map(|i| {
            format!(
                "the {}'s piston (never faster than {} m/s)",
                BODIES[i],
                edit::significant(settings.slow_piston * spec.cylinders[i].friction.breakaway_velocity, 3)
            )
        })
        .collect();
    if !still.is_empty() {
        return Err(LogError::Unusable(format!(
            "the fitted part of the log does not move {}, in at least {MIN_MOVING_SAMPLES} samples: nothing identifies its friction and inertia; log a run that moves every joint back and forth (`simulate --task excite`)",
            still.join(" or ")
        )));
    }
    let identified = identify::identify(model, fit).map_err(LogError::NotIdentifiable)?;
    let r = identified.base.columns.len();
    let physical =
        physical(&identified.base, &identified.estimate[..r], &spec.linkage.links).map_err(LogError::NotPhysical)?;
    let mut clipped = Vec::new();
    let friction = [0, 1, 2].map(|i| {
        let mut clip = |k: usize, what: &str| {
            let v = identified.estimate[k];
            if v < 0.0 {
                clipped.push(format!("{} {what} friction came out {v:.1}; written as 0", BODIES[i]));
            }
            v.max(0.0)
        };
        (clip(r + 2 * i, "Coulomb"), clip(r + 2 * i + 1, "viscous"))
    });
    let (mut error, mut torque, mut count) = ([0.0; 3], [0.0; 3], [0.0; 3]);
    for s in held {
        let e = s.torque - predict(model, &identified.base, &identified.estimate, s);
        for i in 0..3 {
            error[i] += s.weight[i] * e[i] * e[i];
            torque[i] += s.weight[i] * s.torque[i] * s.torque[i];
            count[i] += s.weight[i];
        }
    }
    let rms = |sum: [f64; 3]| [0, 1, 2].map(|i| if count[i] > 0.0 { (sum[i] / count[i]).sqrt() } else { f64::NAN });
    Ok(Report {
        identified,
        physical,
        friction,
        clipped,
        held_out_error: rms(error),
        held_out_torque: rms(torque),
        fitted_samples: fit.len(),
        held_out_samples: held.len(),
        sample_time: log.sample_time(),
        settings: *settings,
    })
}

/// The unit of an unknown: a base parameter has its kept column's.
fn unit(report: &Report, k: usize) -> &'static str {
    let base = &report.identified.base;
    match base.columns.get(k) {
        Some(j) => ["kg", "kg m", "kg m", "kg m^2"][j % PER_LINK],
        None if (k - base.columns.len()).is_multiple_of(2) => "N",
        None => "N s/m",
    }
}

impl Report {
    /// The report as `identify` prints it; `log` names the log.
    pub fn describe(&self, log: &str) -> String {
        let mut s = String::new();
        let id = &self.identified;
        let source = match self.settings.torque {
            TorqueSource::Pressures => "the chamber pressures",
            TorqueSource::LoadPins => "the load pins",
        };
        let _ = writeln!(
            s,
            "identified from {log}: {} samples at {} ms ({} fitted, the last {} held out); torques from {source}; θ and the torques low-passed at {} Hz forwards and backwards (zero phase), θ̇ and θ̈ by central differences",
            self.fitted_samples + self.held_out_samples,
            edit::significant(self.sample_time * 1e3, 6),
            self.fitted_samples,
            self.held_out_samples,
            self.settings.cutoff
        );
        let _ = writeln!(
            s,
            "condition number {:.1} (columns scaled to unit norm; a log above {:.0e} is refused)",
            id.condition_number,
            identify::MAX_CONDITION
        );
        let _ = writeln!(s, "{:<48} {:>14} {:>12}", "parameter", "estimate", "std. error");
        for k in 0..id.estimate.len() {
            let _ = writeln!(
                s,
                "{:<48} {:>14} {:>12}  {}",
                unknown_name(&id.base, k),
                edit::significant(id.estimate[k], 6),
                edit::significant(id.standard_error[k], 2),
                unit(self, k)
            );
        }
        for c in &self.clipped {
            let _ = writeln!(s, "note: {c}");
        }
        let _ = write!(s, "held-out torque prediction error (RMS):");
        for i in 0..3 {
            let _ = write!(
                s,
                " {} {:.1} N m ({:.1} % of its RMS torque){}",
                BODIES[i],
                self.held_out_error[i],
                100.0 * self.held_out_error[i] / self.held_out_torque[i],
                if i < 2 { "," } else { "\n" }
            );
        }
        let _ = writeln!(
            s,
            "mass properties for the spec (joint torques do not determine the masses: they are the spec's, raised only where noted):"
        );
        for (k, l) in self.physical.links.iter().enumerate() {
            let _ = writeln!(
                s,
                "  {:<7} mass {} kg, centre of mass [{}, {}] m, pitch inertia {} kg m^2",
                BODIES[k],
                edit::significant(l.mass, 5),
                edit::significant(l.centre_of_mass[0], 4),
                edit::significant(l.centre_of_mass[1], 4),
                edit::significant(l.pitch_inertia, 4)
            );
        }
        for (k, from, to) in &self.physical.raised {
            let _ = writeln!(
                s,
                "note: the {}'s mass raised from {} to {} kg, the least a rigid body with the identified first moment and inertia can have",
                BODIES[*k],
                edit::significant(*from, 5),
                edit::significant(*to, 5)
            );
        }
        s
    }

    /// The spec's text with the identified values in place, each marked with `log`.
    pub fn write_into(&self, loaded: &LoadedSpec, log: &str) -> Result<String, String> {
        let note = format!("identified from {log}");
        let (mut edits, insertions) = edit::link_inertias(loaded, &self.physical.links, 5, &note)?;
        let r = self.identified.base.columns.len();
        for (i, c) in BODIES.iter().enumerate() {
            let old = &loaded.spec.cylinders[i].friction;
            let (coulomb, viscous) = self.friction[i];
            let se = |k: usize| edit::significant(self.identified.standard_error[k], 2);
            let mut set = |field: &str, si: f64, note: String| {
                let path = format!("cylinders.{c}.friction.{field}");
                if loaded.index.contains(&path) {
                    edits.push(Edit { path, change: Change::Set { si, digits: 4 }, note });
                }
            };
            set("coulomb", coulomb, format!("{note} (± {} N)", se(r + 2 * i)));
            set("viscous", viscous, format!("{note} (± {} N s/m)", se(r + 2 * i + 1)));
            if old.coulomb > 0.0 {
                set(
                    "breakaway",
                    coulomb * old.breakaway / old.coulomb,
                    "scaled with the identified Coulomb friction".into(),
                );
            }
        }
        edit::apply(&loaded.source.text, &edits, &insertions)
    }
}

/// The spec with the identified mass properties and friction in place (the breakaway
/// friction scaled with the Coulomb friction), as `--out` writes it.
pub fn fitted_spec(spec: &MachineSpec, report: &Report) -> MachineSpec {
    let mut fitted = spec.clone();
    fitted.linkage.links = report.physical.links.clone();
    for (c, &(coulomb, viscous)) in fitted.cylinders.iter_mut().zip(&report.friction) {
        if c.friction.coulomb > 0.0 {
            c.friction.breakaway *= coulomb / c.friction.coulomb;
        }
        c.friction.coulomb = coulomb;
        c.friction.viscous = viscous;
    }
    fitted
}

/// Poses [`score`] compares D and G at, inside the joint limits.
pub const SCORE_POSES: usize = 100;

/// How an identification compares with the plant the log came from.
#[derive(Clone, Debug, PartialEq)]
pub struct Score {
    /// The worst relative error over [`SCORE_POSES`] poses of D (Frobenius norm) and G,
    /// identified and the spec's own.
    pub inertia: f64,
    pub gravity: f64,
    pub spec_inertia: f64,
    pub spec_gravity: f64,
    /// Identified over true, less one, per cylinder: (Coulomb, viscous).
    pub friction: [(f64, f64); 3],
}

/// Scores `report` (identified with `spec`'s structure) against the plant's spec `truth`.
pub fn score(spec: &MachineSpec, report: &Report, truth: &MachineSpec) -> Score {
    let (nominal, fitted, plant) =
        (ReferenceModel::new(spec), ReferenceModel::new(&fitted_spec(spec, report)), ReferenceModel::new(truth));
    let mut s = Score { inertia: 0.0, gravity: 0.0, spec_inertia: 0.0, spec_gravity: 0.0, friction: [(0.0, 0.0); 3] };
    for (q, _, _) in excavator_model::regressor::sample_states(&plant, SCORE_POSES, 3) {
        let (d, g) = (plant.inertia_matrix(&q), plant.gravity_vector(&q));
        let errors = |m: &ReferenceModel| {
            ((m.inertia_matrix(&q) - d).norm() / d.norm(), (m.gravity_vector(&q) - g).norm() / g.norm())
        };
        let ((di, gi), (ds, gs)) = (errors(&fitted), errors(&nominal));
        s.inertia = s.inertia.max(di);
        s.gravity = s.gravity.max(gi);
        s.spec_inertia = s.spec_inertia.max(ds);
        s.spec_gravity = s.spec_gravity.max(gs);
    }
    for (i, c) in truth.cylinders.iter().enumerate() {
        let (coulomb, viscous) = report.friction[i];
        s.friction[i] = (coulomb / c.friction.coulomb - 1.0, viscous / c.friction.viscous - 1.0);
    }
    s
}

impl Score {
    /// As `identify --truth` prints it; `truth` names the plant's spec.
    pub fn describe(&self, truth: &str) -> String {
        let pct = |x: f64| format!("{:.2} %", 100.0 * x);
        let mut s = format!(
            "against {truth} ({SCORE_POSES} poses inside the limits, worst relative error): D {}, G {} (the spec's own: D {}, G {})\nfriction against {truth}:",
            pct(self.inertia),
            pct(self.gravity),
            pct(self.spec_inertia),
            pct(self.spec_gravity)
        );
        for (i, (c, v)) in self.friction.iter().enumerate() {
            let _ = write!(
                s,
                " {} Coulomb {:+.1} %, viscous {:+.1} %{}",
                BODIES[i],
                100.0 * c,
                100.0 * v,
                if i < 2 { ";" } else { "\n" }
            );
        }
        s
    }
}
