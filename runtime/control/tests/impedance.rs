//! The impedance controller (Section 3) on the nominal plant, the PC05 arm as rigid bodies
//! with ideal torque actuators: free-space tracking drives e_P to zero, and a constant
//! contact force leaves the displacement the target impedance predicts, K_t⁻¹e_F; and the
//! anti-windup writes the sliding function off after a saturated sample.

mod plants;

use excavator_control::arm::PoseTerms;
use excavator_control::impedance::ImpedanceLaw;
use excavator_control::{ArmState, Flags, Machine, OuterLaw, TipReference};
use nalgebra::Vector3;
use plants::{ArmPlant, pc05};

/// Minimum-jerk blend 0 → 1 over [0, 1] and its derivatives.
fn min_jerk(s: f64) -> (f64, f64, f64) {
    let s = s.clamp(0.0, 1.0);
    (
        10.0 * s.powi(3) - 15.0 * s.powi(4) + 6.0 * s.powi(5),
        30.0 * s * s - 60.0 * s.powi(3) + 30.0 * s.powi(4),
        60.0 * s - 180.0 * s * s + 120.0 * s.powi(3),
    )
}

/// Runs the impedance law at its sample time against the plant for `seconds`; returns the
/// position errors e_P = x_r − x at every sample.
fn run(
    reference: impl Fn(f64) -> TipReference,
    tip_load: impl Fn(f64) -> Vector3<f64>,
    seconds: f64,
) -> Vec<(f64, Vector3<f64>)> {
    let (model, _, gains) = pc05();
    let t = gains.sample_time;
    let mut law = ImpedanceLaw::new(gains.impedance, t).unwrap_or_else(|| panic!("M_t not invertible"));
    let q0 = Vector3::new(0.3, -1.4, -1.0);
    let mut plant = ArmPlant { model: &model, q: q0, qd: Vector3::zeros(), tip_load: Vector3::zeros() };
    let substeps = 10;
    let mut log = Vec::new();
    for k in 0..(seconds / t).round() as usize {
        let time = k as f64 * t;
        plant.tip_load = tip_load(time);
        let r = reference(time);
        let terms = PoseTerms::new(&model, &plant.q, &plant.qd);
        let state = ArmState { joint_angles: plant.q, joint_velocities: plant.qd, tip_force: plant.tip_load, terms };
        let mut flags = Flags::default();
        let command = law.command(&model, &state, &r, &mut flags);
        assert!(command.torque.iter().all(|x| x.is_finite()));
        for _ in 0..substeps {
            plant.step(&command.torque, t / f64::from(substeps));
        }
        log.push((time + t, reference(time + t).pose - model.tip_pose(&plant.q)));
    }
    log
}

fn start_pose() -> Vector3<f64> {
    let (model, _, _) = pc05();
    model.tip_pose(&Vector3::new(0.3, -1.4, -1.0))
}

#[test]
fn free_space_tracking_drives_the_position_error_to_zero() {
    let x0 = start_pose();
    let delta = Vector3::new(0.3, -0.25, 0.3);
    let reference = move |t: f64| {
        let (s, sd, sdd) = min_jerk(t / 2.0);
        TipReference {
            pose: x0 + delta * s,
            velocity: delta * (sd / 2.0),
            acceleration: delta * (sdd / 4.0),
            force: Vector3::zeros(),
        }
    };
    let log = run(reference, |_| Vector3::zeros(), 10.0);
    let during = log.iter().map(|(_, e)| e.norm()).fold(0.0, f64::max);
    let end = log.last().map(|(_, e)| e.norm()).unwrap_or(f64::NAN);
    eprintln!("largest |e_P| while moving {during:.2e}, at the end {end:.2e}");
    assert!(during < 5e-3, "the tip strayed {during} from the reference");
    assert!(end < 1e-5, "e_P did not go to zero: {end}");
}

#[test]
fn a_constant_contact_force_settles_at_the_target_impedance_displacement() {
    let (_, _, gains) = pc05();
    let x0 = start_pose();
    // The tip pushes on the environment with F_e (so the environment pushes back with −F_e:
    // up and towards the machine), from t = 0.5 s on.
    let f_e = Vector3::new(200.0, -1000.0, 0.0);
    let load = move |t: f64| if t >= 0.5 { f_e } else { Vector3::zeros() };
    let log = run(move |_| TipReference::hold(x0), load, 8.0);
    let k = gains.impedance.stiffness;
    // eq. 12 at rest: K_t e_P = e_F = F_r + F_e, with F_r = 0.
    let predicted = k.try_inverse().unwrap_or_else(|| panic!("K_t")) * f_e;
    let settled = log.last().map(|(_, e)| *e).unwrap_or_else(Vector3::zeros);
    eprintln!("predicted e_P = {predicted:?}, settled at {settled:?}");
    for i in 0..2 {
        assert!(
            (settled[i] - predicted[i]).abs() <= 0.02 * predicted[i].abs(),
            "axis {i}: settled {} m, predicted {} m",
            settled[i],
            predicted[i]
        );
    }
    assert!(settled[2].abs() < 1e-4, "the orientation moved by {} rad", settled[2]);
}

/// Anti-windup: after a sample in which the cylinders saturated, the law holds its
/// integrals and writes the impulse M_t s off ∫e_F, so that s starts again from zero; a
/// sample without saturation leaves s where the errors put it.
#[test]
fn a_saturated_sample_writes_the_sliding_function_off() {
    let (model, _, gains) = pc05();
    let q = Vector3::new(0.3, -1.4, -1.0);
    let terms = PoseTerms::new(&model, &q, &Vector3::new(0.05, -0.02, 0.1));
    let state = ArmState {
        joint_angles: q,
        joint_velocities: Vector3::new(0.05, -0.02, 0.1),
        tip_force: Vector3::zeros(),
        terms,
    };
    // A reference 2 cm off the pose: e_P, and so s, is not zero.
    let r = TipReference::hold(model.tip_pose(&q) + Vector3::new(0.02, -0.02, 0.0));
    let run = |saturated: bool| {
        let mut law = ImpedanceLaw::new(gains.impedance, gains.sample_time).unwrap_or_else(|| panic!("M_t"));
        let mut flags = Flags::default();
        law.command(&model, &state, &r, &mut flags);
        let first = law.sliding;
        law.saturation_feedback(saturated);
        law.command(&model, &state, &r, &mut flags);
        (first, law.sliding, law.position_integral)
    };
    let (first, free, integral_free) = run(false);
    let (_, held, integral_held) = run(true);
    assert!(first.norm() > 0.1, "s {first} should not start at zero here");
    assert!(free.norm() > 0.1, "without saturation s stays: {free}");
    assert!(held.norm() < 1e-9 * first.norm(), "after saturation s is written off: {held}");
    // Held, ∫e_P does not grow; free, it does.
    assert!((integral_held - integral_free).norm() > 0.0);
    assert!(integral_held.norm() < integral_free.norm());
}
