//! The discontinuous observer (eqs. 29–31) converges: its estimate errors fall under 1 %
//! within five time constants of its poles, for a constant and a slowly varying load.

mod plants;

use excavator_control::observer::Observer;
use plants::pc05;

/// (time, v̂, v, F̂_L, F_L) at each sample.
type Log = Vec<(f64, f64, f64, f64, f64)>;

/// A piston moving on a known trajectory y(t) against a known load F_L(t), measured at the
/// sample time: y and w = M·ÿ + F_L (the ram force that produces the motion).
fn run(trajectory: impl Fn(f64) -> (f64, f64, f64), load: impl Fn(f64) -> f64, seconds: f64) -> (f64, Log) {
    let (_, p, gains) = pc05();
    let mass = p.cylinders[1].moving_mass;
    // The observer runs at the axis sample time, as in the cascade.
    let t = gains.axis_sample_time;
    let mut o = Observer::new(gains.observer, mass, t);
    // Start knowing nothing: at the first measured position, at rest, with no load.
    let (y0, _, _) = trajectory(0.0);
    o.reset(y0, 0.0);
    let mut log = Vec::new();
    for k in 0..=(seconds / t).round() as usize {
        let time = k as f64 * t;
        let (y, v, a) = trajectory(time);
        o.update(y, mass * a + load(time));
        log.push((time, o.velocity, v, o.load_force, load(time)));
    }
    // The slowest decay rate of s² − l₁s + l₂ = 0.
    let poles = (gains.observer.l1, gains.observer.l2);
    let disc = poles.0 * poles.0 - 4.0 * poles.1;
    let decay = if disc < 0.0 { -poles.0 / 2.0 } else { (-poles.0 - disc.sqrt()) / 2.0 };
    (1.0 / decay, log)
}

/// The largest relative errors after `after` seconds.
fn worst_after(log: &Log, after: f64, v_scale: f64, f_scale: f64) -> (f64, f64) {
    log.iter().filter(|e| e.0 >= after).fold((0.0f64, 0.0f64), |(ev, ef), e| {
        (ev.max((e.1 - e.2).abs() / v_scale), ef.max((e.3 - e.4).abs() / f_scale))
    })
}

#[test]
fn converges_under_a_constant_load() {
    // Constant speed 0.1 m/s against 5 kN: the observer starts with 100 % error in both.
    let (tau, log) = run(|t| (0.1 + 0.1 * t, 0.1, 0.0), |_| 5000.0, 1.0);
    let (ev, ef) = worst_after(&log, 5.0 * tau, 0.1, 5000.0);
    eprintln!("time constant {tau:.4} s; after 5τ: velocity error {:.3} %, load error {:.3} %", 100.0 * ev, 100.0 * ef);
    assert!(ev < 0.01 && ef < 0.01, "velocity {:.3} %, load {:.3} %", 100.0 * ev, 100.0 * ef);
    // It did start wrong: the early errors are large.
    let (ev0, ef0) = worst_after(&log, 0.0, 0.1, 5000.0);
    assert!(ev0 > 0.5 && ef0 > 0.5, "{ev0} {ef0}");
}

#[test]
fn converges_under_a_slowly_varying_load() {
    // A sinusoidal stroke (0.1 m, 0.5 Hz) against a load swinging ±1 kN at 0.05 Hz, slow
    // next to the observer's poles (|λ| = 50 rad/s): the observer models Ḟ_L = 0 (eq. 29),
    // so its load lags by about Ḟ_L·(−l₁/l₂), 0.4 % here.
    let w = std::f64::consts::PI;
    let traj = move |t: f64| (0.2 + 0.05 * (w * t).sin(), 0.05 * w * (w * t).cos(), -0.05 * w * w * (w * t).sin());
    let load = |t: f64| 5000.0 + 1000.0 * (0.1 * std::f64::consts::PI * t).sin();
    let (tau, log) = run(traj, load, 10.0);
    let (ev, ef) = worst_after(&log, 5.0 * tau, 0.05 * w, 5000.0);
    eprintln!("after 5τ: velocity error {:.3} % of its amplitude, load error {:.3} %", 100.0 * ev, 100.0 * ef);
    assert!(ev < 0.01 && ef < 0.01, "velocity {:.3} %, load {:.3} %", 100.0 * ev, 100.0 * ef);
}

/// Three observers updated in lockstep are, bit for bit, the same three updated one by
/// one: with equal substeps, with a non-finite measurement for one of them (it keeps its
/// estimate, the others move on), and with substeps that differ.
#[test]
fn lockstep_updates_are_the_one_by_one_updates() {
    let (_, p, gains) = pc05();
    let t = gains.axis_sample_time;
    let masses = [0, 1, 2].map(|i| p.cylinders[i].moving_mass);
    let fast = Observer::new(gains.observer, masses[0], t / 3.0);
    for (name, first) in [("equal substeps", Observer::new(gains.observer, masses[0], t)), ("unequal substeps", fast)] {
        let mut each =
            [first, Observer::new(gains.observer, masses[1], t), Observer::new(gains.observer, masses[2], t)];
        for (i, o) in each.iter_mut().enumerate() {
            o.reset(0.1 * i as f64, 1e4 * i as f64);
        }
        let mut one_by_one = each;
        for k in 0..200 {
            let time = k as f64 * t;
            let mut y = [0, 1, 2].map(|i| 0.1 * i as f64 + 0.05 * (3.0 * time + i as f64).sin());
            let w = [0, 1, 2].map(|i| 1e4 * i as f64 + 2e3 * (5.0 * time).cos());
            if k == 50 {
                y[1] = f64::NAN;
            }
            Observer::update_each(&mut each, &y, &w);
            for i in 0..3 {
                one_by_one[i].update(y[i], w[i]);
            }
            assert_eq!(each, one_by_one, "{name}, sample {k}");
        }
        assert!(each.iter().all(|o| o.velocity.is_finite() && o.velocity != 0.0), "{name}: {each:?}");
    }
}
