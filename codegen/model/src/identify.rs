//! Identification of a machine's base inertial parameters and its cylinders' friction from
//! joint states and torques, by weighted least squares on the regressor (issue 22):
//! τ = Y_B(θ, θ̇, θ̈)·π_B + Σ_i (dy/dθ)_i (F_c,i sgn(v_i) + b_i v_i) e_i, with v_i = (dy/dθ)_i θ̇_i
//! the piston velocity.
//!
//! The normal equations are solved on columns scaled to unit norm (their units differ), so
//! that the condition number says how well the data excite the parameters, not their
//! units; a log whose condition number exceeds [`MAX_CONDITION`] is refused with the
//! combination of parameters it leaves undetermined. The weights are the inverse variances
//! of each joint's residual after an unweighted first pass.

use excavator_control::Machine;
use nalgebra::{SMatrix, SVector, Vector3};

use crate::ReferenceModel;
use excavator_spec::ir::LinkInertia;

use crate::regressor::{BaseParameters, InertialParameters, PER_LINK, base_parameters};

/// Base inertial parameters (9 for the planar three-link chain) and two friction parameters
/// per cylinder.
pub const UNKNOWNS: usize = 15;
/// A log whose scaled condition number is above this does not determine its parameters.
pub const MAX_CONDITION: f64 = 1e6;

/// One sample: θ, θ̇, θ̈ (rad, rad/s, rad/s²) and the joint torques the cylinders' chamber
/// pressures give, ÃF (N·m).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sample {
    pub q: Vector3<f64>,
    pub qd: Vector3<f64>,
    pub qdd: Vector3<f64>,
    pub torque: Vector3<f64>,
    /// How much each joint's row counts (1 normally, 0 to leave it out: a piston too slow
    /// for the Coulomb model, whose static friction is anything up to breakaway).
    pub weight: [f64; 3],
}

impl Sample {
    /// A sample whose three rows all count.
    pub fn new(q: Vector3<f64>, qd: Vector3<f64>, qdd: Vector3<f64>, torque: Vector3<f64>) -> Sample {
        Sample { q, qd, qdd, torque, weight: [1.0; 3] }
    }
}

/// What was identified.
#[derive(Clone, Debug, PartialEq)]
pub struct Identified {
    pub base: BaseParameters,
    /// π_B, then (F_c, b) per cylinder (N, N·s/m), in the order of [`unknown_name`].
    pub estimate: Vec<f64>,
    /// One standard error per estimate.
    pub standard_error: Vec<f64>,
    /// Of the column-scaled regressor.
    pub condition_number: f64,
    /// RMS of each joint's torque residual, N·m.
    pub residual_rms: [f64; 3],
}

/// Why a log cannot be identified.
#[derive(Clone, Debug, PartialEq)]
pub enum IdentifyError {
    TooFewSamples {
        samples: usize,
        needed: usize,
    },
    /// The condition number, and the parameters that dominate the undetermined combination.
    NotExcited {
        condition_number: f64,
        undetermined: Vec<String>,
    },
}

impl std::fmt::Display for IdentifyError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            IdentifyError::TooFewSamples { samples, needed } => {
                write!(f, "the log has {samples} samples; identifying {UNKNOWNS} parameters needs at least {needed}")
            }
            IdentifyError::NotExcited { condition_number, undetermined } => write!(
                f,
                "the log does not excite the parameters (condition number {}, above {MAX_CONDITION:e}): it leaves undetermined {}; move those joints more, and faster",
                if condition_number.is_finite() { format!("{condition_number:.3e}") } else { "infinite".into() },
                undetermined.join(", ")
            ),
        }
    }
}

const LINKS: [&str; 3] = ["boom", "arm", "bucket"];
const PARAMETERS: [&str; PER_LINK] = ["mass", "first moment x", "first moment z", "inertia about the joint"];

/// The name of the parameter of π with index `j`.
pub fn parameter_name(j: usize) -> String {
    format!("{} {}", LINKS[j / PER_LINK], PARAMETERS[j % PER_LINK])
}

/// The name of unknown `k` of an identification with base parameters `base`.
pub fn unknown_name(base: &BaseParameters, k: usize) -> String {
    let r = base.columns.len();
    if k < r {
        // A base parameter is its kept column with what is grouped into it.
        format!("{} (grouped)", parameter_name(base.columns[k]))
    } else {
        let i = (k - r) / 2;
        format!(
            "{} cylinder {}",
            LINKS[i],
            if (k - r).is_multiple_of(2) { "Coulomb friction" } else { "viscous friction" }
        )
    }
}

/// One sample's rows of the stacked regressor, [Y_B | friction].
fn rows(model: &ReferenceModel, base: &BaseParameters, s: &Sample) -> SMatrix<f64, 3, UNKNOWNS> {
    let y = model.regressor(&s.q, &s.qd, &s.qdd);
    let arms = model.moment_arms(&s.q);
    let r = base.columns.len();
    let mut out = SMatrix::<f64, 3, UNKNOWNS>::zeros();
    for (c, &j) in base.columns.iter().enumerate() {
        out.set_column(c, &y.column(j));
    }
    for i in 0..3 {
        let v = arms[i] * s.qd[i];
        // sgn(0) = 0: a piston at rest carries no Coulomb friction in this model.
        let sign = if v == 0.0 { 0.0 } else { v.signum() };
        out[(i, r + 2 * i)] = arms[i] * sign;
        out[(i, r + 2 * i + 1)] = arms[i] * v;
    }
    out
}

/// τ predicted by identified unknowns `x` (as [`Identified::estimate`]) at a sample's state.
pub fn predict(model: &ReferenceModel, base: &BaseParameters, x: &[f64], s: &Sample) -> Vector3<f64> {
    let x = SVector::<f64, UNKNOWNS>::from_fn(|k, _| x.get(k).copied().unwrap_or(0.0));
    rows(model, base, s) * x
}

/// Weighted least squares of `samples` on the model's structure.
pub fn identify(model: &ReferenceModel, samples: &[Sample]) -> Result<Identified, IdentifyError> {
    let base = base_parameters(model);
    let r = base.columns.len();
    let n = r + 6;
    let needed = n.div_ceil(3) * 4;
    if samples.len() < needed {
        return Err(IdentifyError::TooFewSamples { samples: samples.len(), needed });
    }
    let solve = |weights: [f64; 3]| {
        let mut normal = SMatrix::<f64, UNKNOWNS, UNKNOWNS>::zeros();
        let mut rhs = SVector::<f64, UNKNOWNS>::zeros();
        for s in samples {
            let w = rows(model, &base, s);
            for i in 0..3 {
                let row = w.row(i).transpose();
                let w = weights[i] * s.weight[i];
                normal += row * row.transpose() * w;
                rhs += row * (s.torque[i] * w);
            }
        }
        (normal, rhs)
    };
    // Column scales from the unweighted normal matrix's diagonal.
    let (normal, _) = solve([1.0; 3]);
    let scale =
        SVector::<f64, UNKNOWNS>::from_fn(
            |k, _| if k < n && normal[(k, k)] > 0.0 { normal[(k, k)].sqrt() } else { 1.0 },
        );
    let scaled_solve = |weights: [f64; 3]| {
        let (normal, rhs) = solve(weights);
        let s = SMatrix::<f64, UNKNOWNS, UNKNOWNS>::from_fn(|a, b| {
            if a < n && b < n {
                normal[(a, b)] / (scale[a] * scale[b])
            } else if a == b {
                1.0
            } else {
                0.0
            }
        });
        let rhs = SVector::<f64, UNKNOWNS>::from_fn(|a, _| if a < n { rhs[a] / scale[a] } else { 0.0 });
        (s, rhs)
    };
    let (scaled, _) = scaled_solve([1.0; 3]);
    let eig = scaled.symmetric_eigen();
    let (mut lo, mut hi) = (f64::INFINITY, 0.0f64);
    for k in 0..UNKNOWNS {
        let e = eig.eigenvalues[k];
        // The padding beyond n is the identity: skip its unit eigenvalues by their vectors.
        if eig.eigenvectors.column(k).rows(n, UNKNOWNS - n).norm() > 0.5 {
            continue;
        }
        lo = lo.min(e);
        hi = hi.max(e);
    }
    let condition_number = if lo > 0.0 { (hi / lo).sqrt() } else { f64::INFINITY };
    if condition_number.is_nan() || condition_number > MAX_CONDITION {
        // Every direction the data leave undetermined, by the parameters that make it up.
        let mut undetermined: Vec<String> = Vec::new();
        for k in 0..UNKNOWNS {
            let v = eig.eigenvectors.column(k);
            if v.rows(n, UNKNOWNS - n).norm() > 0.5 || eig.eigenvalues[k] * MAX_CONDITION * MAX_CONDITION > hi {
                continue;
            }
            for j in (0..n).filter(|&j| v[j].abs() > 0.3) {
                let name = unknown_name(&base, j);
                if !undetermined.contains(&name) {
                    undetermined.push(name);
                }
            }
        }
        return Err(IdentifyError::NotExcited { condition_number, undetermined });
    }
    let estimate_with = |weights: [f64; 3]| {
        let (s, rhs) = scaled_solve(weights);
        let inverse = s.try_inverse().unwrap_or_else(SMatrix::zeros);
        let x = inverse * rhs;
        (SVector::<f64, UNKNOWNS>::from_fn(|k, _| x[k] / scale[k]), inverse)
    };
    let residuals = |x: &SVector<f64, UNKNOWNS>| {
        let (mut sum, mut count) = ([0.0; 3], [0.0; 3]);
        for s in samples {
            let e = s.torque - rows(model, &base, s) * x;
            for i in 0..3 {
                sum[i] += s.weight[i] * e[i] * e[i];
                count[i] += s.weight[i];
            }
        }
        [0, 1, 2].map(|i| if count[i] > 0.0 { (sum[i] / count[i]).sqrt() } else { 0.0 })
    };
    let (first, _) = estimate_with([1.0; 3]);
    let rms = residuals(&first);
    // Weights 1/σ_i², with a floor so that a noise-free joint does not take all the weight.
    let floor = rms.iter().copied().fold(0.0, f64::max) * 1e-6 + f64::MIN_POSITIVE;
    let weights = rms.map(|s| 1.0 / (s.max(floor) * s.max(floor)));
    let (x, inverse) = estimate_with(weights);
    let residual_rms = residuals(&x);
    let standard_error = (0..n).map(|k| inverse[(k, k)].max(0.0).sqrt() / scale[k]).collect();
    Ok(Identified {
        base,
        estimate: x.iter().take(n).copied().collect(),
        standard_error,
        condition_number,
        residual_rms,
    })
}

/// The share of a link's inertia about its joint that [`physical`] keeps about its centre
/// of mass at least, when it has to raise a mass: a rigid body has I_c > 0, and a link of
/// finite size a good deal more.
pub const MIN_CENTROIDAL_SHARE: f64 = 0.01;

/// Mass properties recovered from base parameters.
#[derive(Clone, Debug, PartialEq)]
pub struct Physical {
    pub links: [LinkInertia; 3],
    /// The links whose mass had to be raised from the prior's for a rigid body to have the
    /// identified first moment and inertia: (link, prior kg, new kg).
    pub raised: Vec<(usize, f64, f64)>,
}

/// π of mass properties (as [`crate::regressor::parameters`] of a chain).
fn parameters_of(links: &[LinkInertia; 3]) -> InertialParameters {
    let mut pi = InertialParameters::zeros();
    for (k, l) in links.iter().enumerate() {
        let [x, z] = l.centre_of_mass;
        pi[PER_LINK * k] = l.mass;
        pi[PER_LINK * k + 1] = l.mass * x;
        pi[PER_LINK * k + 2] = l.mass * z;
        pi[PER_LINK * k + 3] = l.pitch_inertia + l.mass * (x * x + z * z);
    }
    pi
}

/// Mass properties with the base parameters `pi_b` (the first entries of
/// [`Identified::estimate`]), physically consistent. What joint torques cannot determine
/// (for a planar chain, every link's mass: it groups into the first moment and inertia of
/// the link before it) comes from `prior`, the spec's; a mass is raised above the prior's
/// only as far as a rigid body with the identified first moment h and inertia J_O about the
/// joint needs, I_c = J_O − |h|²/m ≥ [`MIN_CENTROIDAL_SHARE`]·J_O. Fails, naming the link,
/// where no mass can make the estimate a rigid body's (J_O ≤ 0, or an identified mass ≤ 0).
pub fn physical(base: &BaseParameters, pi_b: &[f64], prior: &[LinkInertia; 3]) -> Result<Physical, String> {
    let r = base.columns.len();
    if pi_b.len() < r {
        return Err(format!("{} base parameters given, {r} needed", pi_b.len()));
    }
    let dropped: Vec<usize> = (0..12).filter(|j| !base.columns.contains(j)).collect();
    // G_kept·π_kept = π_B − G_dropped·π_dropped, for π_dropped as given.
    // Padded to 12 × 12 with the identity beyond r.
    let kept = SMatrix::<f64, 12, 12>::from_fn(|i, c| match (i < r, c < r) {
        (true, true) => base.grouping[(i, base.columns[c])],
        _ => f64::from(u8::from(i == c)),
    });
    let lu = kept.lu();
    let complete = |pi: &mut InertialParameters| -> Result<(), String> {
        let rhs = SVector::<f64, 12>::from_fn(|i, _| {
            if i < r { pi_b[i] - dropped.iter().map(|&j| base.grouping[(i, j)] * pi[j]).sum::<f64>() } else { 0.0 }
        });
        let x = lu.solve(&rhs).ok_or("the base parameters' grouping is singular")?;
        for (c, &j) in base.columns.iter().enumerate() {
            pi[j] = x[c];
        }
        Ok(())
    };
    let mut pi = parameters_of(prior);
    complete(&mut pi)?;
    let mut raised = Vec::new();
    // A link's own h and J_O group only the masses of the links after it: bucket first.
    for k in (0..3).rev() {
        let (h2, j_o) = (pi[PER_LINK * k + 1].powi(2) + pi[PER_LINK * k + 2].powi(2), pi[PER_LINK * k + 3]);
        let name = LINKS[k];
        if j_o <= 0.0 {
            return Err(format!(
                "the {name}'s inertia about its joint came out {j_o:.4} kg m^2, which no rigid body has: the log does not determine it"
            ));
        }
        let m = pi[PER_LINK * k];
        if m <= 0.0 {
            return Err(format!("the {name}'s mass came out {m:.4} kg"));
        }
        let needed = h2 / ((1.0 - MIN_CENTROIDAL_SHARE) * j_o);
        if needed > m {
            if !dropped.contains(&(PER_LINK * k)) {
                return Err(format!(
                    "the {name}'s identified mass {m:.4} kg is too small for its identified first moment and inertia"
                ));
            }
            pi[PER_LINK * k] = needed;
            raised.push((k, m, needed));
            complete(&mut pi)?;
        }
    }
    let links = [0, 1, 2].map(|k| {
        let m = pi[PER_LINK * k];
        let c = [pi[PER_LINK * k + 1] / m, pi[PER_LINK * k + 2] / m];
        LinkInertia {
            mass: m,
            centre_of_mass: c,
            pitch_inertia: pi[PER_LINK * k + 3] - m * (c[0] * c[0] + c[1] * c[1]),
        }
    });
    Ok(Physical { links, raised })
}
