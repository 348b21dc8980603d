//! The electrohydraulic sliding controller (eqs. 32–41) with its observer (eqs. 29–31) on
//! the eq. 25 cylinder: the paper's Fig. 7 square wave, 0.07 ↔ 0.17 m.

mod plants;

use excavator_control::cylinder_control::{CylinderController, CylinderReference, CylinderState};
use excavator_control::gains::HydraulicGains;
use excavator_control::hydraulics::force_model;
use excavator_control::observer::Observer;
use plants::{CylinderPlant, pc05};

/// The 2 % settling time of a double pole at −ω: (1 + ωt)e^(−ωt) = 0.02.
fn double_pole_settling_time(omega: f64) -> f64 {
    let (mut lo, mut hi) = (0.0, 10.0 / omega);
    for _ in 0..100 {
        let t = 0.5 * (lo + hi);
        if (1.0 + omega * t) * (-omega * t).exp() > 0.02 { lo = t } else { hi = t }
    }
    0.5 * (lo + hi)
}

struct Response {
    settling: f64,
    overshoot: f64,
    saturated_samples: usize,
}

/// The 2 % settling time of ë + c₂ė + c₁e = 0 from a unit step, by integration (the
/// over-damped case has no closed form as short as the double pole's).
fn settling_time(c1: f64, c2: f64) -> f64 {
    let dt = 1e-5;
    let (mut e, mut ed, mut last_outside) = (1.0f64, 0.0f64, 0.0);
    for k in 0..(20.0 / dt) as usize {
        let edd = -c2 * ed - c1 * e;
        ed += edd * dt;
        e += ed * dt;
        if e.abs() > 0.02 {
            last_outside = (k + 1) as f64 * dt;
        }
    }
    last_outside
}

/// Steps the arm cylinder from `from` to `to` at t = 0.5 s and watches 3 s, with the
/// loop designed for the valve-gain bound ḡ.
fn step_response(from: f64, to: f64, load: f64, valve_gain_bound: f64) -> Response {
    let (_, p, gains) = pc05();
    let arm = p.cylinders[1];
    // The cylinder loop runs at the axis sample time (the paper's digital axis controllers).
    let t = gains.axis_sample_time;
    let mut plant = CylinderPlant::at_rest(arm, p.hydraulics, arm.moving_mass, load, from);
    let hydraulic = HydraulicGains { valve_gain_bound, ..gains.hydraulic };
    let mut controller = CylinderController::new(arm, p.hydraulics, &hydraulic, t);
    let mut observer = Observer::new(gains.observer, arm.moving_mass, t);
    observer.reset(plant.y, plant.force());
    let substeps = 10;
    let (mut last_outside, mut extreme, mut saturated) = (0.0f64, 0.0f64, 0);
    let mut previous_force_ref = None;
    let step_at = 0.5;
    let samples = (3.5 / t) as usize;
    let band = 0.02 * (to - from).abs();
    for k in 0..samples {
        let time = k as f64 * t;
        let target = if time < step_at { from } else { to };
        observer.update(plant.y, plant.force());
        // A position step with the dynamically consistent force reference F_r = F̂_L + M v̇_r.
        let force = observer.load_force;
        let force_rate = previous_force_ref.map_or(0.0, |f: f64| (force - f) / t);
        previous_force_ref = Some(force);
        let reference = CylinderReference { position: target, velocity: 0.0, acceleration: 0.0, force, force_rate };
        let state = CylinderState {
            position: plant.y,
            force: plant.force(),
            head_pressure: plant.p1,
            rod_pressure: plant.p2,
            velocity: observer.velocity,
            load_force: observer.load_force,
        };
        let command = controller.control(&reference, &state);
        assert!(command.voltage.is_finite() && command.voltage.abs() <= 10.0);
        saturated += usize::from(command.saturated);
        for _ in 0..substeps {
            plant.step(command.voltage, t / f64::from(substeps as u32));
        }
        if time >= step_at {
            let after = time + t - step_at;
            if (plant.y - to).abs() > band {
                last_outside = after;
            }
            extreme = extreme.max((plant.y - to) * (to - from).signum());
        }
    }
    Response { settling: last_outside, overshoot: extreme / (to - from).abs(), saturated_samples: saturated }
}

/// Designed for the model's own valve gain (ḡ = 1), the loop settles as the surface poles
/// say: the equivalent control cancels the oil column, and S = 0 is eq. 37's dynamics.
#[test]
fn the_square_wave_settles_as_the_surface_poles_say() {
    let (_, _, gains) = pc05();
    // s² + c₂s + c₁ = (s + 10)² for the paper's gains.
    let omega = gains.hydraulic.c1.sqrt();
    assert!((gains.hydraulic.c2 - 2.0 * omega).abs() < 1e-9, "the PC05 surface is a double pole");
    let analytic = double_pole_settling_time(omega);
    assert!((analytic - 0.5834).abs() < 1e-3, "{analytic}");
    assert!((settling_time(gains.hydraulic.c1, gains.hydraulic.c2) / analytic - 1.0).abs() < 1e-3);
    for (from, to, load) in [(0.07, 0.17, 2000.0), (0.17, 0.07, 2000.0), (0.07, 0.17, -3000.0)] {
        let r = step_response(from, to, load, 1.0);
        eprintln!(
            "step {from} -> {to} m, load {load} N: settling {:.3} s (analytic {analytic:.3} s), overshoot {:.2} %, {} saturated samples",
            r.settling,
            100.0 * r.overshoot,
            r.saturated_samples
        );
        assert!(
            (r.settling - analytic).abs() <= 0.1 * analytic,
            "settling {} s, not within 10 % of {analytic} s",
            r.settling
        );
        assert!(r.overshoot < 0.02, "overshoot {} %", 100.0 * r.overshoot);
    }
}

/// Designed for twice the valve gain (the PC05 spec's uncertainty), the oil column is
/// cancelled only by 1/ḡ and the layer is deadbeat at ḡ (time constant ḡT at the model's
/// gain), so the rest of the oil column acts as damping: the surface becomes
/// ë + (c₂ + Tω_h²(ḡ − 1))ė + c₁e = 0 with ω_h² = −a₁₂/M (paper-notes, "the cylinder
/// loops' margins"). The step settles as that predicts, slower than the poles alone, and
/// still without overshoot.
#[test]
fn designed_for_twice_the_valve_gain_the_square_wave_settles_as_the_oil_column_predicts() {
    let (_, p, gains) = pc05();
    let bound = gains.hydraulic.valve_gain_bound;
    assert_eq!(bound, 2.0, "the PC05 spec declares twice the valve gain");
    let arm = p.cylinders[1];
    for (from, to, load) in [(0.07, 0.17, 2000.0), (0.17, 0.07, 2000.0), (0.07, 0.17, -3000.0)] {
        let mid = 0.5 * (from + to);
        let a12 = force_model(&arm, &p.hydraulics, mid, 0.0, 0.0, 1.0).a12;
        let w2 = -a12 / arm.moving_mass;
        let damping = gains.hydraulic.c2 + gains.axis_sample_time * w2 * (bound - 1.0);
        let predicted = settling_time(gains.hydraulic.c1, damping);
        let r = step_response(from, to, load, bound);
        eprintln!(
            "step {from} -> {to} m, load {load} N, ḡ {bound}: settling {:.3} s (predicted {predicted:.3} s, ω_h {:.0} rad/s), overshoot {:.2} %",
            r.settling,
            w2.sqrt(),
            100.0 * r.overshoot
        );
        assert!(
            (r.settling - predicted).abs() <= 0.15 * predicted,
            "settling {} s, not within 15 % of the predicted {predicted} s",
            r.settling
        );
        assert!(r.overshoot < 0.02, "overshoot {} %", 100.0 * r.overshoot);
    }
}
