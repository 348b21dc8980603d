//! Controller gains: the impedance controller (eqs. 12–23), the electrohydraulic sliding
//! controller (eqs. 36–41) and the observer (eqs. 30–31).

use serde_yaml::Value;

use super::context::{Context, item, join, num, written};
use super::matrix;
use crate::ir::{
    BoundaryLayer, Complex, Controller, HybridGains, HydraulicGains, ImpedanceGains, Mat3, ObserverGains,
    PositionGains, Uncertainty, Valve,
};
use crate::plausible::{self, Range};
use crate::raw::{
    RawController, RawHybridControl, RawHydraulicControl, RawImpedance, RawObserver, RawPositionControl, RawUncertainty,
};
use crate::units::Dimension;

/// Remark 5: the observer should be three to five times faster than the sliding surface.
pub const OBSERVER_SPEED_BAND: (f64, f64) = (3.0, 5.0);

/// Whether the axis sample time `a` divides the controller's sample time `t` a whole
/// number of times (to a part in a million).
fn divides(a: f64, t: f64) -> bool {
    let ratio = t / a;
    ratio >= 1.0 - 1e-9 && (ratio - ratio.round()).abs() <= 1e-6 * ratio
}

pub fn controller(cx: &mut Context, raw: &RawController, path: &str, valves: &[&Valve]) -> Option<Controller> {
    let sample_time = cx.positive_in(&join(path, "sample_time"), raw.sample_time.as_ref(), &plausible::SAMPLE_TIME);
    let ap = join(path, "axis_sample_time");
    let axis = cx.positive_in(&ap, raw.axis_sample_time.as_ref(), &plausible::AXIS_SAMPLE_TIME);
    if let (Some(t), Some(a)) = (sample_time, axis)
        && !divides(a, t)
    {
        let [a, t] = crate::fmt::faithful([a * 1e3, t * 1e3], |[a, t]| !divides(a, t));
        cx.error(
            &ap,
            format!(
                "the axis sample time must divide the controller's sample time a whole number of times (got {a} ms into {t} ms)"
            ),
        );
    }
    let ip = join(path, "impedance");
    let impedance = cx
        .required(&ip, raw.impedance.as_ref(), "the target impedance and sliding gains")
        .and_then(|r| impedance(cx, r, &ip));
    let hp = join(path, "hydraulic");
    let hydraulic = cx
        .required(&hp, raw.hydraulic.as_ref(), "the electrohydraulic sliding controller's gains")
        .and_then(|r| hydraulic(cx, r, &hp, valves));
    let op = join(path, "observer");
    let observer = cx.required(&op, raw.observer.as_ref(), "the observer gains").and_then(|r| observer(cx, r, &op));
    if let (Some(h), Some(o)) = (&hydraulic, &observer) {
        remark_5(cx, &op, h, o);
    }
    let pp = join(path, "position");
    let position = cx
        .required(&pp, raw.position.as_ref(), "the position baseline's gains (natural_frequency, damping_ratio)")
        .and_then(|r| position(cx, r, &pp));
    let yp = join(path, "hybrid");
    let hybrid = cx.required(&yp, raw.hybrid.as_ref(), "the hybrid baseline's gains").and_then(|r| hybrid(cx, r, &yp));
    let uncertainty = match &raw.uncertainty {
        Some(u) => self::uncertainty(cx, u, &join(path, "uncertainty")),
        None => Some(Uncertainty::DEFAULT),
    };
    let weight_tare = weight_tare(cx, raw.weight_tare.as_ref(), &join(path, "weight_tare"), sample_time);
    Some(Controller {
        axis_sample_time: axis.filter(|a| divides(*a, sample_time.unwrap_or(*a)))?,
        sample_time: sample_time?,
        impedance: impedance?,
        hydraulic: hydraulic?,
        observer: observer?,
        position: position?,
        hybrid: hybrid?,
        uncertainty: uncertainty?,
        weight_tare: weight_tare?,
    })
}

/// The weight tare's duration, at least [`MIN_TARE_SAMPLES`] controller samples: the fit
/// takes the second half. `Some(None)` when absent, `None` when invalid.
fn weight_tare(cx: &mut Context, leaf: Option<&Value>, path: &str, sample_time: Option<f64>) -> Option<Option<f64>> {
    let Some(leaf) = leaf else { return Some(None) };
    let d = cx.positive_in(path, Some(leaf), &plausible::WEIGHT_TARE)?;
    if let Some(t) = sample_time
        && d < MIN_TARE_SAMPLES * t
    {
        cx.error(
            path,
            format!(
                "the weight tare must last at least {} controller samples ({} ms), so that half of it can be fitted (got {})",
                num(MIN_TARE_SAMPLES),
                num(MIN_TARE_SAMPLES * t * 1e3),
                written(leaf)
            ),
        );
        return None;
    }
    Some(Some(d))
}

/// The fewest controller samples a weight tare may last.
pub const MIN_TARE_SAMPLES: f64 = 10.0;

/// A box wider than this (upper over lower bound) is not a model of the machine any more:
/// no fixed-gain law is designed for it.
pub const MAX_UNCERTAINTY_SPAN: f64 = 100.0;

fn uncertainty(cx: &mut Context, raw: &RawUncertainty, path: &str) -> Option<Uncertainty> {
    let d = Uncertainty::DEFAULT;
    let valve_gain = bounds(cx, &join(path, "valve_gain"), raw.valve_gain.as_ref(), d.valve_gain);
    let bulk_modulus = bounds(cx, &join(path, "bulk_modulus"), raw.bulk_modulus.as_ref(), d.bulk_modulus);
    let moving_mass = bounds(cx, &join(path, "moving_mass"), raw.moving_mass.as_ref(), d.moving_mass);
    Some(Uncertainty { valve_gain: valve_gain?, bulk_modulus: bulk_modulus?, moving_mass: moving_mass? })
}

/// [lower, upper], plain ratios with lower <= 1 <= upper (the spec's own value is inside its
/// uncertainty); the default when absent.
fn bounds(cx: &mut Context, path: &str, leaf: Option<&Value>, default: (f64, f64)) -> Option<(f64, f64)> {
    let Some(leaf) = leaf else { return Some(default) };
    let what = "[lower, upper]: ratios of the machine's value to the spec's, lower <= 1 <= upper";
    let [lo, hi] = cx.quantities(path, Some(leaf), [Dimension::NONE; 2], what)?;
    if !(lo > 0.0 && lo <= 1.0 && hi >= 1.0 && hi / lo <= MAX_UNCERTAINTY_SPAN) {
        cx.error(
            path,
            format!(
                "expected {what}, positive and spanning at most {}x (got {})",
                num(MAX_UNCERTAINTY_SPAN),
                written(leaf)
            ),
        );
        return None;
    }
    Some((lo, hi))
}

const TRANSLATION_AND_ROTATION: &str = "(x4, z4, θ_O4)";

fn impedance(cx: &mut Context, raw: &RawImpedance, path: &str) -> Option<ImpedanceGains> {
    use plausible as p;
    let mass = impedance_matrix(
        cx,
        &join(path, "mass"),
        raw.mass.as_ref(),
        [p::TARGET_MASS, p::TARGET_MASS, p::TARGET_ROTATIONAL_MASS],
        "M_t",
    );
    let damping = impedance_matrix(
        cx,
        &join(path, "damping"),
        raw.damping.as_ref(),
        [p::TARGET_DAMPING, p::TARGET_DAMPING, p::TARGET_ROTATIONAL_DAMPING],
        "B_t",
    );
    let stiffness = impedance_matrix(
        cx,
        &join(path, "stiffness"),
        raw.stiffness.as_ref(),
        [p::TARGET_STIFFNESS, p::TARGET_STIFFNESS, p::TARGET_ROTATIONAL_STIFFNESS],
        "K_t",
    );
    let q = per_axis(
        cx,
        &join(path, "switching_gain"),
        raw.switching_gain.as_ref(),
        [p::SWITCHING_FORCE, p::SWITCHING_FORCE, p::SWITCHING_TORQUE],
        true,
    );
    let kmax = per_axis(
        cx,
        &join(path, "tuning_gain_max"),
        raw.tuning_gain_max.as_ref(),
        [p::TUNING_GAIN, p::TUNING_GAIN, p::TUNING_ROTATIONAL_GAIN],
        true,
    );
    let delta = per_axis(
        cx,
        &join(path, "tuning_width"),
        raw.tuning_width.as_ref(),
        [p::TUNING_WIDTH, p::TUNING_WIDTH, p::TUNING_ROTATIONAL_WIDTH],
        false,
    );
    Some(ImpedanceGains {
        mass: mass?,
        damping: damping?,
        stiffness: stiffness?,
        switching_gain: q?,
        tuning_gain_max: kmax?,
        tuning_width: delta?,
    })
}

/// A gain per Cartesian axis: a scalar for all three, or a list of three; each in the range
/// of its axis.
fn per_axis(
    cx: &mut Context,
    path: &str,
    leaf: Option<&Value>,
    ranges: [Range; 3],
    zero_allowed: bool,
) -> Option<[f64; 3]> {
    let dims = ranges.map(|r| r.dimension);
    let leaf = cx.required(path, leaf, "a number, or a list of three for (x4, z4, θ_O4)")?;
    let values = match leaf {
        Value::Sequence(_) => cx.quantities(path, Some(leaf), dims, "three values for (x4, z4, θ_O4)")?,
        Value::String(s) if s.chars().any(char::is_alphabetic) => {
            cx.error(
                path,
                format!(
                    "a single value with a unit cannot serve both the translational and the rotational axis (got {}); give a list of three for {TRANSLATION_AND_ROTATION}",
                    written(leaf)
                ),
            );
            return None;
        }
        _ => {
            let x = cx.quantity_value(path, leaf, Dimension::NONE)?;
            [x; 3]
        }
    };
    let bad = values.iter().any(|v| if zero_allowed { *v < 0.0 } else { *v <= 0.0 });
    if bad {
        let rule = if zero_allowed { "must not be negative" } else { "must be positive" };
        cx.error(path, format!("{rule} (got {})", written(leaf)));
        return None;
    }
    per_axis_plausible(cx, path, leaf, values, &ranges)
}

/// Each of a per-axis value's three in its axis's range, reported at its list item when the
/// leaf is a list (at the leaf when it is one value for all three).
fn per_axis_plausible(
    cx: &mut Context,
    path: &str,
    leaf: &Value,
    values: [f64; 3],
    ranges: &[Range; 3],
) -> Option<[f64; 3]> {
    let mut ok = true;
    for (i, (x, r)) in values.iter().zip(ranges).enumerate() {
        let (at, written_as) = match leaf {
            Value::Sequence(items) => (item(path, i), items.get(i)),
            other => (path.to_owned(), Some(other)),
        };
        ok &= cx.plausible(&at, written_as, *x, r).is_some();
        if !ok && !matches!(leaf, Value::Sequence(_)) {
            // One value for all three: one message is enough.
            break;
        }
    }
    ok.then_some(values)
}

/// M_t, B_t, K_t: a scalar (times I₃), a diagonal of three, or a full 3×3 matrix; it must be
/// symmetric positive definite (eq. 12).
fn impedance_matrix(
    cx: &mut Context,
    path: &str,
    leaf: Option<&Value>,
    ranges: [Range; 3],
    symbol: &str,
) -> Option<Mat3> {
    let dims = ranges.map(|r| r.dimension);
    let leaf = cx.required(path, leaf, "a number, a diagonal of three, or a 3x3 matrix")?;
    let m = match leaf {
        Value::Sequence(rows) if rows.iter().any(|r| matches!(r, Value::Sequence(_))) => {
            if rows.len() != 3 {
                cx.error(path, format!("expected a 3x3 matrix (got {} rows)", rows.len()));
                return None;
            }
            let mut m = [[0.0; 3]; 3];
            for (i, row) in rows.iter().enumerate() {
                m[i] = cx.quantities(&item(path, i), Some(row), [Dimension::NONE; 3], "a row of three numbers (SI)")?;
            }
            m
        }
        Value::Sequence(_) => {
            let d = cx.quantities(path, Some(leaf), dims, "a diagonal of three for (x4, z4, θ_O4)")?;
            [[d[0], 0.0, 0.0], [0.0, d[1], 0.0], [0.0, 0.0, d[2]]]
        }
        _ => {
            let d = per_axis(cx, path, Some(leaf), ranges, true)?;
            [[d[0], 0.0, 0.0], [0.0, d[1], 0.0], [0.0, 0.0, d[2]]]
        }
    };
    if !matrix::is_symmetric(&m) {
        cx.error(path, format!("the target impedance {symbol} must be symmetric (got {})", crate::fmt::matrix(&m)));
        return None;
    }
    if !matrix::is_positive_definite(&m) {
        let e = matrix::symmetric_eigenvalues(&m);
        cx.error(
            path,
            format!(
                "the target impedance {symbol} must be positive definite (got eigenvalues [{}, {}, {}]; expected all > 0)",
                num(e[0]),
                num(e[1]),
                num(e[2])
            ),
        );
        return None;
    }
    // The diagonal in its axes' ranges; positive definiteness bounds the rest by it.
    let diagonal = match leaf {
        Value::Sequence(rows) if rows.iter().any(|r| matches!(r, Value::Sequence(_))) => {
            (0..3).try_for_each(|i| cx.plausible(&item(&item(path, i), i), None, m[i][i], &ranges[i]).map(|_| ()))
        }
        Value::Sequence(_) => per_axis_plausible(cx, path, leaf, [m[0][0], m[1][1], m[2][2]], &ranges).map(|_| ()),
        // A scalar went through per_axis, which checked it.
        _ => Some(()),
    };
    diagonal.map(|()| m)
}

fn hydraulic(cx: &mut Context, raw: &RawHydraulicControl, path: &str, valves: &[&Valve]) -> Option<HydraulicGains> {
    let sp = join(path, "surface");
    let surface = cx.required(&sp, raw.surface.as_ref(), "c1 and c2, or poles").and_then(|s| {
        match (&s.c1, &s.c2, &s.poles) {
            (c1, c2, None) if c1.is_some() || c2.is_some() => {
                let c1 = cx.positive_in(&join(&sp, "c1"), c1.as_ref(), &plausible::SURFACE_C1);
                let c2 = cx.positive_in(&join(&sp, "c2"), c2.as_ref(), &plausible::SURFACE_C2);
                Some((c1?, c2?))
            }
            (None, None, Some(p)) => {
                let pp = join(&sp, "poles");
                let [p1, p2] =
                    cx.quantities(&pp, Some(p), [Dimension::FREQUENCY; 2], "two real poles [p1, p2] in 1/s")?;
                if p1 >= 0.0 || p2 >= 0.0 {
                    cx.error(
                        &pp,
                        format!(
                            "the sliding surface must be stable (got poles [{}, {}] 1/s; expected both < 0)",
                            num(p1),
                            num(p2)
                        ),
                    );
                    return None;
                }
                let [p1, p2] = cx.plausible_items(&pp, Some(p), [p1, p2], &plausible::SURFACE_POLE)?;
                // s² + c₂s + c₁ = (s − p₁)(s − p₂)
                Some((p1 * p2, -(p1 + p2)))
            }
            (None, None, None) => {
                cx.error(&sp, "missing c1 and c2, or poles");
                None
            }
            _ => {
                cx.error(&sp, "give c1 and c2, or poles, not both");
                None
            }
        }
    });
    let rho_path = join(path, "switching_gain");
    let rho = cx.non_negative_in(&rho_path, raw.switching_gain.as_ref(), &plausible::SWITCHING_VOLTAGE);
    let ufm_path = join(path, "fuzzy_gain");
    let ufm = cx.non_negative_in(&ufm_path, raw.fuzzy_gain.as_ref(), &plausible::SWITCHING_VOLTAGE);
    let bp = join(path, "boundary_layer");
    let phi = match &raw.boundary_layer {
        Some(Value::String(s)) if s == "sampled" => Some(BoundaryLayer::Sampled),
        leaf => cx.positive_in(&bp, leaf.as_ref(), &plausible::BOUNDARY_LAYER).map(BoundaryLayer::Fixed),
    };
    let limit = valves.iter().map(|v| v.voltage_max.min(-v.voltage_min)).fold(f64::INFINITY, f64::min);
    for (p, gain) in [(&rho_path, rho), (&ufm_path, ufm)] {
        if let Some(g) = gain
            && g > limit
        {
            let (g, limit) = crate::fmt::pair(g, limit);
            cx.error(
                p,
                format!("{g} V exceeds the smallest valve voltage limit ±{limit} V: the valve would always saturate"),
            );
        }
    }
    let (c1, c2) = surface?;
    Some(HydraulicGains { c1, c2, switching_gain: rho?, fuzzy_gain: ufm?, boundary_layer: phi? })
}

fn observer(cx: &mut Context, raw: &RawObserver, path: &str) -> Option<ObserverGains> {
    let l1_path = join(path, "l1");
    let l1 = cx.quantity(&l1_path, raw.l1.as_ref(), Dimension::FREQUENCY);
    let l2_path = join(path, "l2");
    let l2 = cx.quantity(&l2_path, raw.l2.as_ref(), Dimension::PER_SECOND_SQUARED);
    let mu = cx.positive_in(&join(path, "mu"), raw.mu.as_ref(), &plausible::OBSERVER_MU);
    let gamma = cx.positive_in(&join(path, "gamma_e"), raw.gamma_e.as_ref(), &plausible::OBSERVER_GAMMA);
    let (l1, l2) = (l1?, l2?);
    // s² − l₁s + l₂ is Hurwitz iff l₁ < 0 and l₂ > 0.
    if l1 >= 0.0 || l2 <= 0.0 {
        let g = ObserverGains { l1, l2, mu: 1.0, gamma_e: 1.0 };
        cx.error(
            path,
            format!(
                "the observer is unstable: s^2 - l1 s + l2 = 0 has roots {} (got l1 = {}, l2 = {}; expected l1 < 0 and l2 > 0)",
                poles(&g.poles()),
                num(l1),
                num(l2)
            ),
        );
        return None;
    }
    let l1 = cx.plausible(&l1_path, raw.l1.as_ref(), l1, &plausible::OBSERVER_L1);
    let l2 = cx.plausible(&l2_path, raw.l2.as_ref(), l2, &plausible::OBSERVER_L2);
    Some(ObserverGains { l1: l1?, l2: l2?, mu: mu?, gamma_e: gamma? })
}

/// The decay rate of the slowest pole.
pub fn slowest_decay(p: &[Complex; 2]) -> f64 {
    (-p[0].re).min(-p[1].re)
}

pub fn poles(p: &[Complex; 2]) -> String {
    format!("{{{}, {}}} 1/s", p[0], p[1])
}

fn remark_5(cx: &mut Context, path: &str, h: &HydraulicGains, o: &ObserverGains) {
    let surface = h.surface_poles();
    let obs = o.poles();
    let ratio = slowest_decay(&obs) / slowest_decay(&surface);
    let (lo, hi) = OBSERVER_SPEED_BAND;
    if !(lo..=hi).contains(&ratio) {
        cx.error(
            path,
            format!(
                "the observer poles {} are {} times as fast as the sliding-surface poles {} (expected {} to {} times, paper Remark 5)",
                poles(&obs),
                speed_ratio(ratio),
                poles(&surface),
                crate::fmt::number(lo),
                crate::fmt::number(hi)
            ),
        );
    }
}

/// The observer's speed relative to the sliding surface's against Remark 5's band: with
/// the digits to tell it from the band's nearer end (3 and 5 print as they are).
pub fn speed_ratio(ratio: f64) -> String {
    let (lo, hi) = OBSERVER_SPEED_BAND;
    crate::fmt::pair(ratio, if ratio > 0.5 * (lo + hi) { hi } else { lo }).0
}

fn position(cx: &mut Context, raw: &RawPositionControl, path: &str) -> Option<PositionGains> {
    let w =
        cx.positive_in(&join(path, "natural_frequency"), raw.natural_frequency.as_ref(), &plausible::NATURAL_FREQUENCY);
    let z = cx.positive_in(&join(path, "damping_ratio"), raw.damping_ratio.as_ref(), &plausible::DAMPING_RATIO);
    Some(PositionGains { natural_frequency: w?, damping_ratio: z? })
}

fn hybrid(cx: &mut Context, raw: &RawHybridControl, path: &str) -> Option<HybridGains> {
    let ap = join(path, "force_axes");
    let axes = force_axes(cx, &ap, raw.force_axes.as_ref());
    let cp = join(path, "contact_threshold");
    let contact = cx.positive_in(&cp, raw.contact_threshold.as_ref(), &plausible::CONTACT_FORCE);
    let rp = join(path, "release_threshold");
    let release = cx.positive_in(&rp, raw.release_threshold.as_ref(), &plausible::CONTACT_FORCE);
    if let (Some(c), Some(r)) = (contact, release)
        && r >= c
    {
        let (r, c) = crate::fmt::pair(r, c);
        cx.error(
            &rp,
            format!(
                "the release threshold must be below the contact threshold, or contact chatters (got release {r} N; contact {c} N)"
            ),
        );
    }
    let ki_path = join(path, "force_integral_gain");
    let ki = cx.non_negative_in(&ki_path, raw.force_integral_gain.as_ref(), &plausible::FORCE_INTEGRAL_GAIN);
    let kv = cx.non_negative_in(&join(path, "force_damping"), raw.force_damping.as_ref(), &plausible::FORCE_DAMPING);
    Some(HybridGains {
        force_axes: axes?,
        contact_threshold: contact?,
        release_threshold: release.filter(|r| *r < contact.unwrap_or(0.0))?,
        force_integral_gain: ki?,
        force_damping: kv?,
    })
}

fn force_axes(cx: &mut Context, path: &str, leaf: Option<&Value>) -> Option<[bool; 3]> {
    const AXES: [&str; 3] = ["x4", "z4", "theta_O4"];
    let what = "a non-empty list of the axes x4, z4, theta_O4";
    let leaf = cx.required(path, leaf, what)?;
    let Value::Sequence(items) = leaf else {
        cx.error(path, format!("expected {what} (got {})", written(leaf)));
        return None;
    };
    let mut axes = [false; 3];
    for (i, it) in items.iter().enumerate() {
        match AXES.iter().position(|a| Value::String((*a).to_owned()) == *it) {
            Some(k) if !axes[k] => axes[k] = true,
            Some(_) => {
                cx.error(&item(path, i), format!("{} is listed twice", written(it)));
                return None;
            }
            None => {
                cx.error(&item(path, i), format!("expected one of x4, z4, theta_O4 (got {})", written(it)));
                return None;
            }
        }
    }
    if !axes.iter().any(|a| *a) {
        cx.error(path, format!("expected {what} (got an empty list)"));
        return None;
    }
    Some(axes)
}
