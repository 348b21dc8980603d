//! The weight tare fits the ratio of the machine's weight to the spec's from what the
//! contact observer reads at rest, keeps it inside the moving-mass bounds, and only moves
//! load between the law's weight and its contact estimate: their sum, which sets the joint
//! torque, is the observed one at every sample.

mod plants;

use excavator_control::weight_tare::WeightTare;
use excavator_control::{Machine, Vector3, WeightTareGains};
use plants::pc05;

/// G(θ) of the PC05 at a mid-range pose and the controller's sample time.
fn pc05_weight() -> (Vector3<f64>, f64) {
    let (model, p, gains) = pc05();
    let mid = Vector3::from_fn(|i, _| 0.5 * (p.joint_lower[i] + p.joint_upper[i]));
    (model.gravity_vector(&mid), gains.sample_time)
}

/// The tare over `seconds` of samples reading `load(k)`, each sample's split checked for
/// the torque sum; returns the tare after it.
fn run(tare: &mut WeightTare, gravity: Vector3<f64>, samples: usize, load: impl Fn(usize) -> Vector3<f64>) {
    for k in 0..samples {
        let observed = load(k);
        let (contact, weight) = tare.split(observed, gravity);
        assert!(
            (contact + weight - (observed + gravity)).norm() <= 1e-9 * gravity.norm(),
            "sample {k}: the split changed the total load: {contact} + {weight} against {observed} + {gravity}"
        );
    }
}

const BOUNDS: (f64, f64) = (0.7, 1.3);

#[test]
fn a_common_mass_ratio_is_fitted_at_rest_and_contact_is_read_after_it() {
    let (gravity, t) = pc05_weight();
    let mut tare = WeightTare::new(Some(WeightTareGains { duration: 1.0, bounds: BOUNDS }), t);
    let samples = (1.0 / t).round() as usize;
    let alpha = 1.22;
    // The observer settling from zero (its 10 rad/s) with an alternating disturbance on top.
    let settling = |k: usize| {
        let time = k as f64 * t;
        let wobble = if k.is_multiple_of(2) { 0.02 } else { -0.02 };
        gravity * ((alpha - 1.0) * (1.0 - (-10.0 * time).exp()) + wobble * (alpha - 1.0))
    };
    for k in 0..samples {
        assert!(tare.running(), "the tare ended after {k} of {samples} samples");
        let (contact, _) = tare.split(settling(k), gravity);
        assert_eq!(contact, Vector3::zeros(), "sample {k}: contact read while the tare runs");
    }
    assert!(!tare.running());
    // The second half of the settling leaves e^-5 of the step, under 1 %.
    assert!((tare.scale() - alpha).abs() < 1e-2 * (alpha - 1.0), "fitted {} against {alpha}", tare.scale());
    let contact = Vector3::new(300.0, -2000.0, 150.0);
    run(&mut tare, gravity, 20, |_| gravity * (alpha - 1.0) + contact);
    let (read, weight) = tare.split(gravity * (alpha - 1.0) + contact, gravity);
    assert!((read - contact).norm() < 1e-2 * (alpha - 1.0) * gravity.norm(), "contact {read} against {contact}");
    assert!((weight - gravity * tare.scale()).norm() < 1e-9 * gravity.norm());
}

#[test]
fn the_fit_stays_inside_the_moving_mass_bounds() {
    let (gravity, t) = pc05_weight();
    for (alpha, expected) in [(2.0, BOUNDS.1), (0.2, BOUNDS.0), (1.1, 1.1)] {
        let mut tare = WeightTare::new(Some(WeightTareGains { duration: 0.5, bounds: BOUNDS }), t);
        run(&mut tare, gravity, (0.5 / t).round() as usize, |_| gravity * (alpha - 1.0));
        assert!((tare.scale() - expected).abs() < 1e-12, "ratio {alpha}: fitted {} against {expected}", tare.scale());
    }
}

#[test]
fn without_a_tare_the_specs_weight_is_taken_as_it_is() {
    let (gravity, t) = pc05_weight();
    let mut tare = WeightTare::new(None, t);
    assert!(!tare.running());
    let observed = gravity * 0.3;
    assert_eq!(tare.split(observed, gravity), (observed, gravity));
}

#[test]
fn a_reset_fits_again_and_a_weightless_machine_keeps_its_spec() {
    let (gravity, t) = pc05_weight();
    let samples = (0.5 / t).round() as usize;
    let mut tare = WeightTare::new(Some(WeightTareGains { duration: 0.5, bounds: BOUNDS }), t);
    run(&mut tare, gravity, samples, |_| gravity * 0.25);
    assert!((tare.scale() - 1.25).abs() < 1e-12);
    tare.reset();
    assert!(tare.running() && tare.scale() == 1.0);
    run(&mut tare, gravity, samples, |_| gravity * -0.1);
    assert!((tare.scale() - 0.9).abs() < 1e-12, "after the reset: {}", tare.scale());
    // G = 0 (a machine on its side, or gravity off): nothing to fit, the spec's ratio.
    let mut flat = WeightTare::new(Some(WeightTareGains { duration: 0.5, bounds: BOUNDS }), t);
    run(&mut flat, Vector3::zeros(), samples, |_| Vector3::new(5.0, 0.0, 0.0));
    assert_eq!(flat.scale(), 1.0);
}
