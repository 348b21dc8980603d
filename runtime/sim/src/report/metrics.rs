//! The numbers a run is judged by: tip tracking in free space and in the soil, the force
//! transient and the oscillation at the instant of contact (what the paper claims
//! impedance control reduces), hydraulic energy and valve saturation.

use crate::run::{Recording, Sample};

/// How long after the first contact the transient is measured, s (the 0.5 s).
pub const TRANSIENT_WINDOW: f64 = 0.5;

/// The high-pass filter's corner for the oscillation measure, Hz: the tasks' references are
/// minimum-jerk segments of 1.5 s and longer, whose content is well below 1 Hz, so what
/// passes a 2 Hz high-pass is vibration, not tracking.
pub const OSCILLATION_CORNER: f64 = 2.0;

/// Tracking error statistics over a set of samples.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Tracking {
    /// RMS of the tip's position error |(x, z)_r − (x, z)|, m.
    pub rms: f64,
    /// Its maximum, m.
    pub max: f64,
    /// The samples it was computed over (0: the phase did not occur).
    pub samples: usize,
}

/// What happened in the `TRANSIENT_WINDOW` after the tip first entered the soil.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ContactTransient {
    /// When the tip first entered the soil, s.
    pub time: f64,
    /// The largest |ram force| of each cylinder in the window, N.
    pub peak_ram_force: [f64; 3],
    /// The peak's excess over the force the cylinder settles to in the following window,
    /// relative to the change of force that contact caused, % (0 when the force rises
    /// monotonically).
    pub ram_force_overshoot: [f64; 3],
    /// The largest |θ̈| of each joint in the window, rad/s².
    pub peak_joint_acceleration: [f64; 3],
    /// RMS of the high-pass-filtered joint velocity in the window, rad/s.
    pub oscillation: [f64; 3],
    /// Samples in the window (fewer than `TRANSIENT_WINDOW` holds when the run ends first).
    pub window_samples: usize,
    /// Samples of the following window the settled force is the mean of (0: the run ended
    /// within the window, and the overshoot has nothing to be measured against).
    pub settle_samples: usize,
    /// Joint accelerations (differences of consecutive velocities) in the window.
    pub acceleration_samples: usize,
}

/// The summary of one run.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Summary {
    pub duration: f64,
    /// The samples the run recorded (0: every figure below has nothing to be computed over).
    pub samples: usize,
    /// Out of the soil (after the first second, when the plant has settled on its start).
    pub free: Tracking,
    /// In the soil.
    pub contact: Tracking,
    /// `None` when the tip never entered the soil.
    pub transient: Option<ContactTransient>,
    /// The largest F_t of the soil, N.
    pub peak_digging_force: f64,
    /// Soil in the bucket at the end, kg.
    pub payload: f64,
    /// The controller's on-line estimate of it at the end, m̂_p, kg.
    pub payload_estimate: f64,
    /// Net hydraulic energy drawn from the supply (supply − tank), J.
    pub hydraulic_energy: f64,
    /// Time with at least one valve saturated, s.
    pub valve_saturation_time: f64,
    /// RMS valve voltage per cylinder, V (chatter shows here).
    pub valve_rms: [f64; 3],
    /// The largest |ram force| of each cylinder over the run, N.
    pub peak_ram_force: [f64; 3],
}

fn position_error(s: &Sample) -> f64 {
    let dx = s.reference.pose[0] - s.tip[0];
    let dz = s.reference.pose[1] - s.tip[1];
    (dx * dx + dz * dz).sqrt()
}

fn tracking<'a>(samples: impl Iterator<Item = &'a Sample>) -> Tracking {
    let (mut sum, mut max, mut n) = (0.0, 0.0f64, 0usize);
    for s in samples {
        let e = position_error(s);
        sum += e * e;
        max = max.max(e);
        n += 1;
    }
    Tracking { rms: if n > 0 { (sum / n as f64).sqrt() } else { 0.0 }, max, samples: n }
}

fn mean(values: impl Iterator<Item = f64>) -> Option<f64> {
    let (mut sum, mut n) = (0.0, 0usize);
    for v in values {
        sum += v;
        n += 1;
    }
    (n > 0).then(|| sum / n as f64)
}

fn in_soil(s: &Sample) -> bool {
    s.contact.depth > 0.0
}

/// First-order high-pass y[k] = a(y[k−1] + x[k] − x[k−1]) with a = τ/(τ + Δt).
fn high_pass(x: &[f64], dt: f64, corner: f64) -> Vec<f64> {
    let tau = 1.0 / (std::f64::consts::TAU * corner);
    let a = tau / (tau + dt);
    let mut y = Vec::with_capacity(x.len());
    let mut last = 0.0;
    for k in 0..x.len() {
        let dx = if k == 0 { 0.0 } else { x[k] - x[k - 1] };
        last = a * (last + dx);
        y.push(last);
    }
    y
}

fn transient(rec: &Recording, start: usize) -> ContactTransient {
    let s = &rec.samples;
    let dt = rec.sample_time;
    let window = (TRANSIENT_WINDOW / dt).round() as usize;
    let end = (start + window).min(s.len());
    let after_end = (end + window).min(s.len());
    let before_start = start.saturating_sub((0.2 / dt).round() as usize);
    let mut t = ContactTransient {
        time: s[start].time,
        window_samples: end - start,
        settle_samples: after_end - end,
        acceleration_samples: end.saturating_sub(start.max(1)),
        ..ContactTransient::default()
    };
    for i in 0..3 {
        let force = |k: usize| s[k].ram_forces[i];
        let before = mean((before_start..start).map(force)).unwrap_or(force(start));
        let settled = mean((end..after_end).map(force)).unwrap_or(force(end.saturating_sub(1)));
        let rising = settled >= before;
        let (mut peak_abs, mut extreme) = (0.0f64, settled);
        for k in start..end {
            peak_abs = peak_abs.max(force(k).abs());
            extreme = if rising { extreme.max(force(k)) } else { extreme.min(force(k)) };
        }
        t.peak_ram_force[i] = peak_abs;
        let change = (settled - before).abs();
        t.ram_force_overshoot[i] = if change > 0.0 { 100.0 * (extreme - settled).abs() / change } else { 0.0 };
        // The filter starts a second before contact so that it has settled by then.
        let lead = start.saturating_sub((1.0 / dt).round() as usize);
        let v: Vec<f64> = (lead..end).map(|k| s[k].joint_velocities[i]).collect();
        let filtered = high_pass(&v, dt, OSCILLATION_CORNER);
        let inside = &filtered[start - lead..];
        t.oscillation[i] = mean(inside.iter().map(|x| x * x)).unwrap_or(0.0).sqrt();
        for k in start.max(1)..end {
            let a = (s[k].joint_velocities[i] - s[k - 1].joint_velocities[i]) / dt;
            t.peak_joint_acceleration[i] = t.peak_joint_acceleration[i].max(a.abs());
        }
    }
    t
}

/// The summary of a recording.
pub fn summarize(rec: &Recording) -> Summary {
    let s = &rec.samples;
    let dt = rec.sample_time;
    let mut summary = Summary { duration: s.len() as f64 * dt, samples: s.len(), ..Summary::default() };
    if s.is_empty() {
        return summary;
    }
    summary.free = tracking(s.iter().filter(|x| x.time >= 1.0 && !in_soil(x)));
    summary.contact = tracking(s.iter().filter(|x| in_soil(x)));
    summary.transient = s.iter().position(in_soil).map(|k| transient(rec, k));
    let last = &s[s.len() - 1];
    summary.payload = last.payload;
    summary.payload_estimate = last.payload_estimate;
    summary.hydraulic_energy = last.supply_energy;
    for x in s {
        summary.peak_digging_force = summary.peak_digging_force.max(x.contact.tangential.abs());
        if x.valve_saturated.iter().any(|v| *v) {
            summary.valve_saturation_time += dt;
        }
        for i in 0..3 {
            summary.valve_rms[i] += x.valve_voltages[i].powi(2);
            summary.peak_ram_force[i] = summary.peak_ram_force[i].max(x.ram_forces[i].abs());
        }
    }
    summary.valve_rms = summary.valve_rms.map(|v| (v / s.len() as f64).sqrt());
    summary
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_high_pass_removes_a_ramp_and_keeps_a_fast_sine() {
        let dt = 1e-3;
        let ramp: Vec<f64> = (0..5000).map(|k| 0.1 * k as f64 * dt).collect();
        let y = high_pass(&ramp, dt, OSCILLATION_CORNER);
        // A ramp of slope r settles to r·τ.
        let tau = 1.0 / (std::f64::consts::TAU * OSCILLATION_CORNER);
        assert!((y[4999] - 0.1 * tau).abs() < 1e-4, "{}", y[4999]);
        let sine: Vec<f64> = (0..5000).map(|k| (std::f64::consts::TAU * 20.0 * k as f64 * dt).sin()).collect();
        let y = high_pass(&sine, dt, OSCILLATION_CORNER);
        let rms = (y[2000..].iter().map(|v| v * v).sum::<f64>() / 3000.0).sqrt();
        // A 20 Hz sine, a decade above the corner, passes at |H| = 0.995.
        assert!((rms - std::f64::consts::FRAC_1_SQRT_2 * 0.995).abs() < 0.01, "{rms}");
    }
}
