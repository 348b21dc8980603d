//! The cylinder loops' margins: each electrohydraulic loop (the controller of eqs. 36–41
//! on the cylinder of eqs. 24–28) linearised as it runs, sampled at the axis rate with a
//! zero-order hold, the oil column and the valve's spool lag in the plant, and its poles
//! found over the stroke, over the range of reflected mass the linkage gives, and at every
//! corner of the spec's `controller.uncertainty` box.
//!
//! The linearisation (paper-notes, "the cylinder loops' margins"): regulation about a
//! held load (the references constant and consistent, so that only the errors move), the
//! observer of eqs. 29–31 in the loop with its injection at its slope (its substeps and
//! its interpolation of the measurements as it runs), the switching and fuzzy terms at
//! their slope inside the layer, and no friction or leakage, which only add damping. The plant's valve
//! gain is b₁ times the valve-gain and bulk-modulus ratios of the corner, its oil column
//! a₁₂ times the bulk-modulus ratio and its mass the reflected mass times the mass ratio;
//! the controller keeps the model's values, as it does on the machine.

use excavator_control::axis::MASS_RANGE;
use excavator_control::hydraulics::force_model;
use excavator_control::observer::Observer;
use excavator_control::{CylinderParameters, HydraulicGains, HydraulicParameters, Machine, ObserverGains};
use excavator_spec::ir::{Joint, Uncertainty};
use nalgebra::{Matrix4, Matrix5, SMatrix, SVector, Vector3, Vector4};

use crate::ReferenceModel;

/// Stroke bins per cylinder: in each, the loop is evaluated at the lightest and the
/// heaviest reflected mass the joint box gives there.
pub const STROKE_BINS: usize = 11;
/// Grid points per joint from which each cylinder's (stroke, reflected mass) pairs come.
pub const POSE_GRID: usize = 13;
/// The valve-gain ratio up to which the limit is searched; a loop still stable there is
/// reported as unbounded.
pub const VALVE_GAIN_SEARCH_MAX: f64 = 100.0;

/// The sampled controller of one cylinder as the linearisation sees it.
#[derive(Clone, Copy, Debug)]
pub struct LoopDesign {
    /// c₁, 1/s², and c₂, 1/s, of the surface.
    pub c1: f64,
    pub c2: f64,
    /// ρ_sw + u_fm, V: the switching and fuzzy terms' slope inside the layer, per Φ.
    pub layer_gain: f64,
    /// Φ, m/s², or `None` for the sampled layer.
    pub boundary_layer: Option<f64>,
    /// ḡ, the valve-gain ratio the loop is designed for.
    pub valve_gain_bound: f64,
    /// T, the axis sample time, s.
    pub sample_time: f64,
    /// The observer whose v̂ and F̂_L the controller uses; `None` takes the true velocity
    /// and the held load instead (the loop of the formula in paper-notes).
    pub observer: Option<ObserverGains>,
}

impl LoopDesign {
    pub fn new(h: &HydraulicGains, observer: &ObserverGains, axis_sample_time: f64) -> Self {
        LoopDesign {
            c1: h.c1,
            c2: h.c2,
            layer_gain: h.switching_gain + h.fuzzy_gain,
            boundary_layer: h.boundary_layer,
            valve_gain_bound: h.valve_gain_bound,
            sample_time: axis_sample_time,
            observer: Some(*observer),
        }
    }
}

/// The closed loop with the observer in it: x = (y, v, F, u_v, ŷ, v̂, F̂_L, y₋, F₋), the
/// plant's four states, the observer's three and the previous sample's measurements (the
/// observer interpolates between them and the present ones).
pub type ObservedLoop = SMatrix<f64, 9, 9>;

/// Where on the stroke and at what reflected mass a loop is evaluated.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OperatingPoint {
    /// y, m from the retracted end.
    pub stroke: f64,
    /// M, the reflected moving mass the controller uses there, kg.
    pub mass: f64,
}

/// How far the machine is from the model: ratios plant/model.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Corner {
    pub valve_gain: f64,
    pub bulk_modulus: f64,
    pub moving_mass: f64,
}

impl Corner {
    pub const NOMINAL: Corner = Corner { valve_gain: 1.0, bulk_modulus: 1.0, moving_mass: 1.0 };
}

/// One cylinder loop's margins.
#[derive(Clone, Copy, Debug)]
pub struct CylinderMargin {
    /// The valve-gain ratio (machine over model, everything else nominal) at which the loop
    /// first loses stability anywhere on its stroke; `None` when it holds up to
    /// [`VALVE_GAIN_SEARCH_MAX`]. At most 1 when the loop is unstable on the model itself.
    pub valve_gain_limit: Option<f64>,
    /// The largest pole radius over the stroke, the reflected masses and the uncertainty
    /// box's corners (< 1: stable), and where it occurs.
    pub worst_pole_radius: f64,
    pub worst_corner: Corner,
    pub worst_point: OperatingPoint,
    /// The slowest and the fastest oil column over the operating points, ω_h = √(−a₁₂/M),
    /// rad/s: how close the hydraulic resonance comes to the axis sample rate.
    pub oil_column: (f64, f64),
}

/// Every cylinder's margins, as `excavator check` prints them.
#[derive(Clone, Copy, Debug)]
pub struct Stability {
    pub cylinders: [CylinderMargin; 3],
}

/// ω_h = √(−a₁₂/M) at a point, rad/s (eq. 28's a₁₂ does not depend on the pressures).
pub fn oil_column_frequency(c: &CylinderParameters, h: &HydraulicParameters, at: OperatingPoint) -> f64 {
    let a12 = force_model(c, h, at.stroke, h.tank_pressure, h.supply_pressure, 1.0).a12;
    (-a12 / at.mass).max(0.0).sqrt()
}

/// The pole radius of one linearised loop.
pub fn pole_radius(
    c: &CylinderParameters,
    h: &HydraulicParameters,
    design: &LoopDesign,
    at: OperatingPoint,
    corner: Corner,
) -> f64 {
    // From the balanced matrix: the states' units span ten orders of magnitude (m against
    // N), and unbalanced the Schur decomposition misplaced the observed loop's poles by
    // several per cent.
    let largest = |z: &[nalgebra::Complex<f64>]| z.iter().map(|z| z.re.hypot(z.im)).fold(0.0, f64::max);
    match &design.observer {
        Some(o) => largest(balanced(observed_loop(c, h, design, o, at, corner)).complex_eigenvalues().as_slice()),
        None => largest(balanced(closed_loop(c, h, design, at, corner)).complex_eigenvalues().as_slice()),
    }
}

/// D⁻¹AD for a diagonal D of powers of two that makes each state's row and column of
/// comparable size (Parlett and Reinsch's balancing, as LAPACK's gebal): the same
/// eigenvalues, exactly, and a matrix the eigenvalue iteration can resolve.
pub fn balanced<const N: usize>(mut a: SMatrix<f64, N, N>) -> SMatrix<f64, N, N> {
    const RADIX: f64 = 2.0;
    for _ in 0..100 {
        let mut converged = true;
        for i in 0..N {
            let column: f64 = (0..N).filter(|&j| j != i).map(|j| a[(j, i)].abs()).sum();
            let row: f64 = (0..N).filter(|&j| j != i).map(|j| a[(i, j)].abs()).sum();
            if column == 0.0 || row == 0.0 || !(column.is_finite() && row.is_finite()) {
                continue;
            }
            let (mut c, mut f) = (column, 1.0);
            while c < row / RADIX {
                c *= RADIX * RADIX;
                f *= RADIX;
            }
            while c > row * RADIX {
                c /= RADIX * RADIX;
                f /= RADIX;
            }
            if (c + row / f) < 0.95 * (column + row) {
                converged = false;
                for j in 0..N {
                    a[(i, j)] /= f;
                    a[(j, i)] *= f;
                }
            }
        }
        if converged {
            break;
        }
    }
    a
}

/// The largest b₁ over the chamber pressures at stroke `y` (head side at tank, rod side at
/// supply, or the reverse): the loop gain of a fixed layer is largest there.
pub fn largest_valve_gain(c: &CylinderParameters, h: &HydraulicParameters, y: f64) -> f64 {
    let extend = force_model(c, h, y, h.tank_pressure, h.supply_pressure, 1.0).b1;
    let retract = force_model(c, h, y, h.supply_pressure, h.tank_pressure, -1.0).b1;
    extend.max(retract)
}

/// x_{k+1} = A_cl x_k for x = (y, v, F, u_v), u_v the spool's position in volts; without a
/// spool lag u_v is the command itself and the fourth state is inert (a pole at 0). The
/// controller sees the true velocity and the held load.
pub fn closed_loop(
    c: &CylinderParameters,
    h: &HydraulicParameters,
    design: &LoopDesign,
    at: OperatingPoint,
    corner: Corner,
) -> Matrix4<f64> {
    let (phi, gamma) = sampled_plant(c, h, design, at, corner);
    let gains = state_feedback(c, h, design, at);
    phi - gamma * gains.transpose()
}

/// [`closed_loop`] with the observer between the measurements and the controller: each
/// sample the observer integrates its interval from the previous measurements to the
/// present ones (`Observer::update`, linearised: σ = (μ/γ_e)(ŷ − y)), the controller acts
/// on (y, v̂, F, F̂_L), and the plant moves under the held command.
pub fn observed_loop(
    c: &CylinderParameters,
    h: &HydraulicParameters,
    design: &LoopDesign,
    observer: &ObserverGains,
    at: OperatingPoint,
    corner: Corner,
) -> ObservedLoop {
    const Y_HAT: usize = 4;
    const V_HAT: usize = 5;
    const LOAD_HAT: usize = 6;
    const Y_PREVIOUS: usize = 7;
    const F_PREVIOUS: usize = 8;
    let t = design.sample_time;
    let m = at.mass;
    // The observer's interval, substep by substep, as `Observer::substep` runs it.
    let substeps = Observer::new(*observer, m, t).substeps();
    let dt = t / f64::from(substeps);
    let slope = observer.mu / observer.gamma_e;
    let mut interval = ObservedLoop::identity();
    for k in 1..=substeps {
        let f = f64::from(k) / f64::from(substeps);
        // The measurements at the substep's end, and σ, as rows over x.
        let mut y = SVector::<f64, 9>::zeros();
        y[Y_PREVIOUS] = 1.0 - f;
        y[0] = f;
        let mut w = SVector::<f64, 9>::zeros();
        w[F_PREVIOUS] = 1.0 - f;
        w[2] = f;
        let mut sigma = -y * slope;
        sigma[Y_HAT] += slope;
        let mut step = ObservedLoop::identity();
        let mut row = |i: usize, rate: SVector<f64, 9>| {
            for j in 0..9 {
                step[(i, j)] += dt * rate[j];
            }
        };
        let unit = |i: usize| SVector::<f64, 9>::from_fn(|j, _| if i == j { 1.0 } else { 0.0 });
        row(Y_HAT, unit(V_HAT) - sigma);
        row(V_HAT, (w - unit(LOAD_HAT)) / m + sigma * observer.l1);
        row(LOAD_HAT, sigma * (observer.l2 * m));
        interval = step * interval;
    }
    // The controller on (y, v̂, F, F̂_L).
    let k = state_feedback(c, h, design, at);
    let mut gains = SVector::<f64, 9>::zeros();
    gains[0] = k[0];
    gains[V_HAT] = k[1];
    gains[2] = k[2];
    gains[LOAD_HAT] = load_feedback(c, h, design, at);
    // The plant's step and the measurements remembered for the next interval.
    let (phi, gamma) = sampled_plant(c, h, design, at, corner);
    let mut advance = ObservedLoop::zeros();
    advance.fixed_view_mut::<4, 4>(0, 0).copy_from(&phi);
    for i in Y_HAT..=LOAD_HAT {
        advance[(i, i)] = 1.0;
    }
    advance[(Y_PREVIOUS, 0)] = 1.0;
    advance[(F_PREVIOUS, 2)] = 1.0;
    let mut input = SVector::<f64, 9>::zeros();
    input.fixed_rows_mut::<4>(0).copy_from(&gamma);
    (advance - input * gains.transpose()) * interval
}

/// The plant (y, v, F, u_v) sampled with a zero-order hold on the command: x ← Φx + Γu.
fn sampled_plant(
    c: &CylinderParameters,
    h: &HydraulicParameters,
    design: &LoopDesign,
    at: OperatingPoint,
    corner: Corner,
) -> (Matrix4<f64>, Vector4<f64>) {
    let t = design.sample_time;
    let m = at.mass;
    let model = force_model(c, h, at.stroke, h.tank_pressure, h.supply_pressure, 1.0);
    let (a12, b1) = (model.a12, largest_valve_gain(c, h, at.stroke));
    // The plant.
    let m_plant = m * corner.moving_mass;
    let a12_plant = a12 * corner.bulk_modulus;
    let b1_plant = b1 * corner.bulk_modulus * corner.valve_gain;
    let lag = c.spool_time_constant;
    // Continuous plant and input, augmented for the zero-order hold: exp([[A, B], [0, 0]] T).
    let mut aug = Matrix5::<f64>::zeros();
    aug[(0, 1)] = 1.0;
    aug[(1, 2)] = 1.0 / m_plant;
    aug[(2, 1)] = a12_plant;
    if lag > 0.0 {
        aug[(2, 3)] = b1_plant;
        aug[(3, 3)] = -1.0 / lag;
        aug[(3, 4)] = 1.0 / lag;
    } else {
        aug[(2, 4)] = b1_plant;
    }
    let discrete = exponential(&(aug * t));
    let mut phi: Matrix4<f64> = discrete.fixed_view::<4, 4>(0, 0).into_owned();
    let gamma: Vector4<f64> = discrete.fixed_view::<4, 1>(0, 4).into_owned();
    if lag <= 0.0 {
        // exp(0) = 1 for the unused state: made inert.
        phi[(3, 3)] = 0.0;
    }
    (phi, gamma)
}

/// The controller on the model, u = −K·(y, v, F, u_v), as `cylinder_control` computes it
/// (eqs. 36–41) linearised about a held load: u = −drift/b₁ − k·S with S = F/M + c₂v + c₁y,
/// drift = (a₁₂/ḡ)(v + ½T·F/M) + c₂F + M·c₁v, and k the switching terms' slope inside the
/// layer. The spool's state is not measured (its gain is 0).
pub fn state_feedback(
    c: &CylinderParameters,
    h: &HydraulicParameters,
    design: &LoopDesign,
    at: OperatingPoint,
) -> Vector4<f64> {
    let (t, m) = (design.sample_time, at.mass);
    let a12 = force_model(c, h, at.stroke, h.tank_pressure, h.supply_pressure, 1.0).a12;
    let b1 = largest_valve_gain(c, h, at.stroke);
    let g = design.valve_gain_bound;
    let k = match design.boundary_layer {
        Some(phi) => design.layer_gain / phi,
        None => m / (b1 * g * t),
    };
    let surface = [design.c1, design.c2, 1.0 / m];
    let drift = [0.0, a12 / g + m * design.c1, force_drift(c, h, design, at)];
    Vector4::from_fn(|i, _| if i < 3 { drift[i] / b1 + k * surface[i] } else { 0.0 })
}

/// The controller's gain on F̂_L, u = −k·F̂_L: the drift has F − F̂_L where it has F.
pub fn load_feedback(c: &CylinderParameters, h: &HydraulicParameters, design: &LoopDesign, at: OperatingPoint) -> f64 {
    -force_drift(c, h, design, at) / largest_valve_gain(c, h, at.stroke)
}

/// ∂drift/∂(F − F̂_L) = (a₁₂/ḡ)·½T/M + c₂.
fn force_drift(c: &CylinderParameters, h: &HydraulicParameters, design: &LoopDesign, at: OperatingPoint) -> f64 {
    let a12 = force_model(c, h, at.stroke, h.tank_pressure, h.supply_pressure, 1.0).a12;
    a12 / design.valve_gain_bound * 0.5 * design.sample_time / at.mass + design.c2
}

/// e^A by scaling and squaring a Taylor series: A is scaled to a norm below ½, where 18
/// terms are exact to rounding, and squared back. (nalgebra's `exp` needs its std feature,
/// which the `no_std` control crate beside this must not get.)
fn exponential(a: &Matrix5<f64>) -> Matrix5<f64> {
    let norm = a.abs().row_sum().max();
    let squarings = if norm > 0.5 { (norm / 0.5).log2().ceil() as i32 } else { 0 };
    let scaled = a / 2f64.powi(squarings);
    let (mut sum, mut term) = (Matrix5::identity(), Matrix5::identity());
    for k in 1..=18 {
        term = term * scaled / k as f64;
        sum += term;
    }
    for _ in 0..squarings {
        sum = sum * sum;
    }
    sum
}

/// Each cylinder's (stroke, reflected mass) operating points over the joint box: per stroke
/// bin the lightest and the heaviest reflected mass, clamped as the axis controller clamps
/// it.
pub fn operating_points(model: &ReferenceModel) -> [Vec<OperatingPoint>; 3] {
    let l = model.limits();
    let samples = |lo: f64, hi: f64| (0..POSE_GRID).map(move |i| lo + (hi - lo) * i as f64 / (POSE_GRID - 1) as f64);
    let mut pairs: [Vec<(f64, f64)>; 3] = Default::default();
    for a in samples(l.lower[0], l.upper[0]) {
        for b in samples(l.lower[1], l.upper[1]) {
            for c in samples(l.lower[2], l.upper[2]) {
                let q = Vector3::new(a, b, c);
                let (y, arms, d) = (model.cylinder_positions(&q), model.moment_arms(&q), model.inertia_matrix(&q));
                for (i, list) in pairs.iter_mut().enumerate() {
                    let nominal = model.parameters().cylinders[i].moving_mass;
                    let reflected = d[(i, i)] / (arms[i] * arms[i]).max(f64::MIN_POSITIVE);
                    // A cylinder that cannot reach its joint's range is reported by the reach
                    // check; here its stroke is clamped as the plant clamps it.
                    let stroke = y[i].clamp(0.0, model.parameters().cylinders[i].stroke);
                    list.push((stroke, reflected.clamp(MASS_RANGE.0 * nominal, MASS_RANGE.1 * nominal)));
                }
            }
        }
    }
    pairs.map(|list| bin(&list))
}

fn bin(pairs: &[(f64, f64)]) -> Vec<OperatingPoint> {
    let lo = pairs.iter().map(|p| p.0).fold(f64::INFINITY, f64::min);
    let hi = pairs.iter().map(|p| p.0).fold(f64::NEG_INFINITY, f64::max);
    let width = (hi - lo).max(f64::MIN_POSITIVE);
    // Per bin, the (stroke, mass) of the lightest and of the heaviest reflected mass.
    type Extremes = ((f64, f64), (f64, f64));
    let mut bins: Vec<Option<Extremes>> = vec![None; STROKE_BINS];
    for &(y, m) in pairs {
        let i = (((y - lo) / width * STROKE_BINS as f64) as usize).min(STROKE_BINS - 1);
        let entry = bins[i].get_or_insert(((y, m), (y, m)));
        if m < entry.0.1 {
            entry.0 = (y, m);
        }
        if m > entry.1.1 {
            entry.1 = (y, m);
        }
    }
    bins.into_iter()
        .flatten()
        .flat_map(|(light, heavy)| [light, heavy])
        .map(|(stroke, mass)| OperatingPoint { stroke, mass })
        .collect()
}

/// The smallest valve-gain ratio ≥ 1 at which the loop is unstable at some point, or
/// `None` below [`VALVE_GAIN_SEARCH_MAX`].
fn valve_gain_limit(
    c: &CylinderParameters,
    h: &HydraulicParameters,
    design: &LoopDesign,
    points: &[OperatingPoint],
) -> Option<f64> {
    let unstable = |g: f64| {
        points.iter().any(|p| pole_radius(c, h, design, *p, Corner { valve_gain: g, ..Corner::NOMINAL }) >= 1.0)
    };
    if unstable(1.0) {
        return Some(1.0);
    }
    // Geometric steps of 2 %, then bisection inside the first unstable step.
    let step: f64 = 1.02;
    let mut stable = 1.0;
    while stable * step <= VALVE_GAIN_SEARCH_MAX {
        let next = stable * step;
        if unstable(next) {
            let mut hi = next;
            for _ in 0..20 {
                let mid = 0.5 * (stable + hi);
                if unstable(mid) { hi = mid } else { stable = mid }
            }
            return Some(hi);
        }
        stable = next;
    }
    None
}

/// Every cylinder loop's margins for a model, its hydraulic gains and its uncertainty.
pub fn margins(model: &ReferenceModel, design: &LoopDesign, box_: &Uncertainty) -> Stability {
    let points = operating_points(model);
    let p = model.parameters();
    let corners: Vec<Corner> = core::iter::once(Corner::NOMINAL)
        .chain(box_.corners().iter().map(|&(valve_gain, bulk_modulus, moving_mass)| Corner {
            valve_gain,
            bulk_modulus,
            moving_mass,
        }))
        .collect();
    let cylinders = Joint::ALL.map(|j| {
        let (c, pts) = (&p.cylinders[j.index()], &points[j.index()]);
        let mut worst = (0.0, Corner::NOMINAL, OperatingPoint { stroke: 0.0, mass: c.moving_mass });
        for point in pts {
            for corner in &corners {
                let r = pole_radius(c, &p.hydraulics, design, *point, *corner);
                if r > worst.0 {
                    worst = (r, *corner, *point);
                }
            }
        }
        let omega = |pt: &OperatingPoint| oil_column_frequency(c, &p.hydraulics, *pt);
        let oil_column = pts.iter().map(omega).fold((f64::INFINITY, 0.0_f64), |(lo, hi), w| (lo.min(w), hi.max(w)));
        CylinderMargin {
            oil_column,
            valve_gain_limit: valve_gain_limit(c, &p.hydraulics, design, pts),
            worst_pole_radius: worst.0,
            worst_corner: worst.1,
            worst_point: worst.2,
        }
    });
    Stability { cylinders }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cylinder(spool: f64) -> (CylinderParameters, HydraulicParameters) {
        let (bore, rod): (f64, f64) = (0.055, 0.030);
        let c = CylinderParameters {
            head_area: core::f64::consts::FRAC_PI_4 * bore * bore,
            annulus_area: core::f64::consts::FRAC_PI_4 * (bore * bore - rod * rod),
            stroke: 0.38,
            retracted_length: 0.8,
            hose_volume: 1e-4,
            moving_mass: 300.0,
            coulomb_friction: 0.0,
            viscous_friction: 0.0,
            breakaway_friction: 0.0,
            breakaway_velocity: 0.01,
            load_pin: true,
            flow_gain: 1.8e-8,
            voltage_min: -10.0,
            voltage_max: 10.0,
            spool_time_constant: spool,
        };
        let h = HydraulicParameters {
            supply_pressure: 16e6,
            tank_pressure: 0.0,
            relief_pressure: 17.5e6,
            bulk_modulus: 1e9,
            internal_leakage: 0.0,
        };
        (c, h)
    }

    fn design(bound: f64, layer: Option<f64>) -> LoopDesign {
        LoopDesign {
            c1: 100.0,
            c2: 20.0,
            layer_gain: 6.0,
            boundary_layer: layer,
            valve_gain_bound: bound,
            sample_time: 1e-3,
            observer: None,
        }
    }

    /// The design the cylinder controller had before issue 25 (ḡ = 1) loses stability at
    /// g = 1/(1 − c₂/(T ω_h²)) where the oil column is stiff, the limit of the
    /// singular-perturbation argument in paper-notes, and near g = 2 (the sampled surface's
    /// own limit, S ← (1 − g)S) where it is soft: the sampled linearisation must agree with
    /// both to a few per cent.
    #[test]
    fn the_model_design_loses_stability_where_the_analysis_says() {
        let (c, h) = cylinder(0.0);
        let d = design(1.0, None);
        for (stroke, mass, stiff) in [(0.02, 60.0, true), (0.1, 40.0, true), (0.02, 120.0, true), (0.3, 3000.0, false)]
        {
            let at = OperatingPoint { stroke, mass };
            let w2 = oil_column_frequency(&c, &h, at).powi(2);
            let predicted = if stiff { 1.0 / (1.0 - d.c2 / (d.sample_time * w2)) } else { 2.0 };
            let limit = valve_gain_limit(&c, &h, &d, &[at]).unwrap_or(f64::INFINITY);
            assert!(
                (limit / predicted - 1.0).abs() < 0.03,
                "ω_h {} rad/s: limit {limit}, predicted {predicted}",
                w2.sqrt()
            );
        }
    }

    /// Designed for ḡ = 2, the same loop holds over [0.5, 2] everywhere.
    #[test]
    fn a_loop_designed_for_twice_the_valve_gain_holds_over_its_box() {
        let (c, h) = cylinder(0.0);
        let d = design(2.0, None);
        for (stroke, mass) in [(0.02, 120.0), (0.19, 300.0), (0.3, 900.0)] {
            let at = OperatingPoint { stroke, mass };
            for g in [0.5, 1.0, 1.5, 2.0] {
                let r = pole_radius(&c, &h, &d, at, Corner { valve_gain: g, ..Corner::NOMINAL });
                assert!(r < 1.0, "g {g} at {at:?}: radius {r}");
            }
            assert!(valve_gain_limit(&c, &h, &d, &[at]).is_none_or(|l| l > 2.0));
        }
    }

    /// The linearised loop's pole radius against a brute-force simulation of the same
    /// linear loop: the continuous plant integrated in small steps under the held command,
    /// the controller sampled. The growth per sample over many samples is the radius.
    #[test]
    fn the_pole_radius_agrees_with_a_brute_force_simulation_of_the_linear_loop() {
        for (spool, bound, layer, g) in
            [(0.0, 1.0, None, 1.3), (0.0, 2.0, None, 2.0), (0.0, 2.0, None, 0.5), (0.004, 2.0, Some(12.0), 1.0)]
        {
            let (c, h) = cylinder(spool);
            let d = design(bound, layer);
            let at = OperatingPoint { stroke: 0.05, mass: 200.0 };
            let corner = Corner { valve_gain: g, ..Corner::NOMINAL };
            let radius = pole_radius(&c, &h, &d, at, corner);
            let simulated = simulated_growth(&c, &h, &d, at, corner);
            assert!(
                (simulated - radius).abs() < 2e-3,
                "spool {spool}, ḡ {bound}, layer {layer:?}, g {g}: radius {radius}, simulated {simulated}"
            );
        }
    }

    /// The linearised law is the controller's: `CylinderController::control` at a small
    /// deviation from a held load, and of the load estimate, gives −K·x, for the sampled and
    /// for a fixed layer and either valve-gain bound. (What the brute-force test above integrates is this K.)
    #[test]
    fn the_state_feedback_is_the_cylinder_controllers_own_law() {
        use excavator_control::cylinder_control::{CylinderController, CylinderReference, CylinderState};
        let (c, h) = cylinder(0.0);
        let at = OperatingPoint { stroke: 0.1, mass: 200.0 };
        for (bound, layer) in [(1.0, None), (2.0, None), (2.0, Some(40.0))] {
            let d = design(bound, layer);
            let gains = HydraulicGains {
                c1: d.c1,
                c2: d.c2,
                switching_gain: 3.0,
                fuzzy_gain: 3.0,
                boundary_layer: layer,
                valve_gain_bound: bound,
            };
            let f = state_feedback(&c, &h, &d, at);
            let k = [f[0], f[1], f[2], load_feedback(&c, &h, &d, at)];
            // Deviations that ask the valve to extend, so that b₁ is the extending land's:
            // the head side at tank, the rod side at supply (the linearisation's b₁).
            let push = |i: usize, size: f64| -k[i].signum() * size;
            for x in [
                [push(0, 1e-6), 0.0, 0.0, 0.0],
                [0.0, push(1, 1e-5), 0.0, 0.0],
                [0.0, 0.0, push(2, 1e-2), 0.0],
                [0.0, 0.0, 0.0, push(3, 1e-2)],
                [push(0, 3e-7), push(1, 2e-6), push(2, 4e-3), 0.0],
            ] {
                let mut controller = CylinderController::new(c, h, &gains, d.sample_time);
                controller.set_moving_mass(at.mass);
                let reference = CylinderReference { position: at.stroke, ..CylinderReference::default() };
                let state = CylinderState {
                    position: at.stroke + x[0],
                    velocity: x[1],
                    force: x[2],
                    head_pressure: h.tank_pressure,
                    rod_pressure: h.supply_pressure,
                    load_force: x[3],
                };
                let u = controller.control(&reference, &state).voltage;
                let linear = -(k[0] * x[0] + k[1] * x[1] + k[2] * x[2] + k[3] * x[3]);
                // The controller takes a₁₂ and b₁ at the displaced stroke: a part in 10⁵.
                assert!(
                    (u - linear).abs() <= 1e-4 * linear.abs(),
                    "ḡ {bound}, layer {layer:?}, x {x:?}: controller {u} V, linearisation {linear} V"
                );
            }
        }
    }

    /// The paper's observer gains (§5.2).
    const PAPER_OBSERVER: ObserverGains = ObserverGains { l1: -70.0, l2: 2500.0, mu: 5.0, gamma_e: 0.01 };

    /// With the observer in the loop, the pole radius against a brute-force run of the same
    /// loop with the observer itself (`Observer::update`, its tanh at small deviations)
    /// between an RK4-integrated plant and the linear controller.
    #[test]
    fn the_observed_loop_agrees_with_a_brute_force_run_of_the_observer() {
        for (spool, bound, layer, g, mass) in [
            (0.0, 2.0, None, 1.0, 200.0),
            (0.0, 2.0, None, 2.0, 200.0),
            (0.004, 2.0, None, 2.0, 3000.0),
            (0.004, 1.0, Some(12.0), 1.0, 600.0),
        ] {
            let (c, h) = cylinder(spool);
            let d = LoopDesign { observer: Some(PAPER_OBSERVER), ..design(bound, layer) };
            let at = OperatingPoint { stroke: 0.05, mass };
            let corner = Corner { valve_gain: g, ..Corner::NOMINAL };
            let radius = pole_radius(&c, &h, &d, at, corner);
            let simulated = simulated_growth_observed(&c, &h, &d, at, corner);
            assert!(
                (simulated - radius).abs() < 2e-3,
                "spool {spool}, ḡ {bound}, layer {layer:?}, g {g}, M {mass}: radius {radius}, simulated {simulated}"
            );
        }
    }

    /// The linear plant (y, v, F, u_v) of a corner, integrated by RK4 in 200 steps per
    /// sample under a held command: the brute force the matrix exponential is checked by.
    struct LinearPlant {
        mass: f64,
        a12: f64,
        b1: f64,
        lag: f64,
    }

    impl LinearPlant {
        fn new(c: &CylinderParameters, h: &HydraulicParameters, at: OperatingPoint, corner: Corner) -> Self {
            let a12 = force_model(c, h, at.stroke, h.tank_pressure, h.supply_pressure, 1.0).a12;
            LinearPlant {
                mass: at.mass * corner.moving_mass,
                a12: a12 * corner.bulk_modulus,
                b1: largest_valve_gain(c, h, at.stroke) * corner.bulk_modulus * corner.valve_gain,
                lag: c.spool_time_constant,
            }
        }

        fn derivative(&self, x: [f64; 4], u: f64) -> [f64; 4] {
            let lagged = self.lag > 0.0;
            let uv = if lagged { x[3] } else { u };
            [x[1], x[2] / self.mass, self.a12 * x[1] + self.b1 * uv, if lagged { (u - x[3]) / self.lag } else { 0.0 }]
        }

        fn sample(&self, mut x: [f64; 4], u: f64, sample_time: f64) -> [f64; 4] {
            let steps = 200;
            let dt = sample_time / steps as f64;
            let add = |a: [f64; 4], b: [f64; 4], f: f64| core::array::from_fn(|i| a[i] + f * b[i]);
            for _ in 0..steps {
                let k1 = self.derivative(x, u);
                let k2 = self.derivative(add(x, k1, 0.5 * dt), u);
                let k3 = self.derivative(add(x, k2, 0.5 * dt), u);
                let k4 = self.derivative(add(x, k3, dt), u);
                x = core::array::from_fn(|i| x[i] + dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]));
            }
            x
        }
    }

    /// [`simulated_growth`] with the observer between the plant and the controller.
    fn simulated_growth_observed(
        c: &CylinderParameters,
        h: &HydraulicParameters,
        d: &LoopDesign,
        at: OperatingPoint,
        corner: Corner,
    ) -> f64 {
        let plant = LinearPlant::new(c, h, at, corner);
        let (k, k_load) = (state_feedback(c, h, d, at), load_feedback(c, h, d, at));
        let gains = d.observer.unwrap_or(PAPER_OBSERVER);
        let mut observer = Observer::new(gains, at.mass, d.sample_time);
        // Deviations small against γ_e (tanh at its slope), large against rounding.
        let scale = 1e-6;
        let mut x = [scale, 10.0 * scale, 5e4 * scale, 0.0];
        observer.reset(0.0, 0.0);
        let norm = |x: &[f64; 4], o: &Observer| {
            [x[0] * 1e3, x[1] * 1e2, x[2] * 1e-2, x[3], o.position * 1e3, o.velocity * 1e2, o.load_force * 1e-2]
                .iter()
                .fold(0.0f64, |a, v| a.hypot(*v))
        };
        let (warmup, measured) = (3000, 3000);
        let start = norm(&x, &observer);
        let mut at_warmup = start;
        for sample in 0..warmup + measured {
            // The state (plant and observer) at the same point of each sample.
            if sample == warmup {
                at_warmup = norm(&x, &observer);
            }
            observer.update(x[0], x[2]);
            let u = -(k[0] * x[0] + k[1] * observer.velocity + k[2] * x[2] + k_load * observer.load_force);
            x = plant.sample(x, u, d.sample_time);
            // Not renormalised (the observer keeps its last measurement for the next
            // interval): the loops here stay within a factor of a thousand of the start,
            // where tanh is still its slope.
            assert!(norm(&x, &observer) < 1e3 * start, "the deviation left the linear range");
        }
        (norm(&x, &observer) / at_warmup).powf(1.0 / measured as f64)
    }

    /// The per-sample growth of the linear loop's response, by integration (RK4, 200 steps
    /// per sample) rather than by the matrix exponential.
    fn simulated_growth(
        c: &CylinderParameters,
        h: &HydraulicParameters,
        d: &LoopDesign,
        at: OperatingPoint,
        corner: Corner,
    ) -> f64 {
        let plant = LinearPlant::new(c, h, at, corner);
        let gains = state_feedback(c, h, d, at);
        // x = (y, v, F, u_v)
        let mut x = [1e-3, 0.01, 50.0, 0.0];
        let norm = |x: &[f64; 4]| (x[0] * 1e3).hypot(x[1] * 1e2).hypot(x[2] * 1e-2).hypot(x[3]);
        let (warmup, measured) = (2000, 2000);
        let mut log_growth = 0.0;
        for sample in 0..warmup + measured {
            let u = -(gains[0] * x[0] + gains[1] * x[1] + gains[2] * x[2]);
            let before = norm(&x);
            x = plant.sample(x, u, d.sample_time);
            // Renormalise so that neither growth nor decay leaves the float range.
            let after = norm(&x);
            if sample >= warmup {
                log_growth += (after / before).ln();
            }
            x = x.map(|v| v / after);
        }
        (log_growth / measured as f64).exp()
    }
}
