//! The exact closed forms of D(θ), the Christoffel symbols and G(θ) for one planar chain,
//! as trigonometric polynomials with constant coefficients computed here from the geometry.
//!
//! Every position in the chain is a sum of body-fixed vectors turned by absolute angles:
//! the centre of mass of body i, seen from joint k, is Σ_{j=k}^{i−1} R(φ_j) l_j + R(φ_i) c_i,
//! with l_j the next joint's origin in body j's frame. A dot product of two such sums is a
//! sum of u·R(φ_b − φ_a)v = cos(φ_b − φ_a)(u·v) − sin(φ_b − φ_a)(u × v), so
//! D = Σ mᵢ J_vᵢᵀ J_vᵢ + Iᵢ J_ωᵢᵀ J_ωᵢ is a constant plus cosines and sines of the *relative*
//! angle sums α₃, α₄ and α₃ + α₄ (it does not depend on the boom angle at all), and the
//! potential energy −Σ mᵢ g·cᵢ is a sum of cosines and sines of the *absolute* angles
//! φ₂, φ₂₃, φ₂₃₄. Derivatives of these polynomials are again such polynomials, so the
//! Christoffel symbols and G = ∂V/∂θ are exact too: nothing is sampled or fitted.

use excavator_spec::MachineSpec;

/// A plane vector (x, z).
pub type Vec2 = [f64; 2];

fn dot(u: Vec2, v: Vec2) -> f64 {
    u[0] * v[0] + u[1] * v[1]
}

/// The z component of u × v.
fn cross(u: Vec2, v: Vec2) -> f64 {
    u[0] * v[1] - u[1] * v[0]
}

/// The angles a polynomial family is built on: each is a sum of relative joint angles
/// α_k = offset_k + sign_k·θ_k, named by the paper's joint numbers (2 boom, 3 arm, 4 bucket).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Family {
    /// α₃, α₄, α₃ + α₄: what D and C depend on.
    Relative,
    /// φ₂ = α₂, φ₂₃ = α₂ + α₃, φ₂₃₄ = α₂ + α₃ + α₄: what the potential and G depend on.
    Absolute,
}

impl Family {
    /// Which joints (0 boom, 1 arm, 2 bucket) each of the three angles sums.
    pub fn joints(self) -> [[bool; 3]; 3] {
        match self {
            Family::Relative => [[false, true, false], [false, false, true], [false, true, true]],
            Family::Absolute => [[true, false, false], [true, true, false], [true, true, true]],
        }
    }

    /// The names of the cosine and sine variables of each angle in the generated code.
    pub fn names(self) -> [(&'static str, &'static str); 3] {
        match self {
            Family::Relative => [("c3", "s3"), ("c4", "s4"), ("c34", "s34")],
            Family::Absolute => [("c2", "s2"), ("c23", "s23"), ("c234", "s234")],
        }
    }
}

/// What a coefficient of a [`TrigPoly`] is: a number (`f64`), or its [`Derivation`] from the
/// spec's quantities. The polynomials of this module are built by the same steps for both, so
/// a derivation is that of the very number the generated code folds in.
pub trait Coefficient: Clone + PartialEq + std::fmt::Debug {
    fn zero() -> Self;
    fn is_zero(&self) -> bool;
    /// self += factor·other.
    fn add_scaled(&mut self, other: &Self, factor: f64);
    /// self += (quantity·sign)·other, the quantity a named number (a mass).
    fn add_weighted(&mut self, other: &Self, quantity: (f64, &str), sign: f64);
    /// self += value·sign, the value a named product of the geometry (`m₃(g·c₃)`).
    fn add_term(&mut self, value: (f64, &str), sign: f64);
}

impl Coefficient for f64 {
    fn zero() -> f64 {
        0.0
    }

    fn is_zero(&self) -> bool {
        *self == 0.0
    }

    fn add_scaled(&mut self, other: &f64, factor: f64) {
        *self += factor * other;
    }

    fn add_weighted(&mut self, other: &f64, (quantity, _): (f64, &str), sign: f64) {
        *self += quantity * sign * other;
    }

    fn add_term(&mut self, (value, _): (f64, &str), sign: f64) {
        *self += value * sign;
    }
}

/// A coefficient as a sum of named products of the spec's quantities with their factors
/// (`2m₃(l₂·c₃) − m₄(l₂×c₄)`).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Derivation(pub std::collections::BTreeMap<String, f64>);

impl Coefficient for Derivation {
    fn zero() -> Derivation {
        Derivation::default()
    }

    fn is_zero(&self) -> bool {
        self.0.values().all(|f| *f == 0.0)
    }

    fn add_scaled(&mut self, other: &Derivation, factor: f64) {
        for (term, f) in &other.0 {
            *self.0.entry(term.clone()).or_insert(0.0) += factor * f;
        }
        self.0.retain(|_, f| *f != 0.0);
    }

    fn add_weighted(&mut self, other: &Derivation, (_, quantity): (f64, &str), sign: f64) {
        for (term, f) in &other.0 {
            *self.0.entry(format!("{quantity}({term})")).or_insert(0.0) += sign * f;
        }
        self.0.retain(|_, f| *f != 0.0);
    }

    fn add_term(&mut self, (_, name): (f64, &str), sign: f64) {
        *self.0.entry(name.to_owned()).or_insert(0.0) += sign;
        self.0.retain(|_, f| *f != 0.0);
    }
}

impl std::fmt::Display for Derivation {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        if self.0.is_empty() {
            return f.write_str("0");
        }
        for (i, (term, factor)) in self.0.iter().enumerate() {
            let sign = match (i, *factor < 0.0) {
                (0, false) => "",
                (0, true) => "−",
                (_, false) => " + ",
                (_, true) => " − ",
            };
            let magnitude = match factor.abs() {
                1.0 => String::new(),
                0.5 => "½".to_owned(),
                m => format!("{m}"),
            };
            write!(f, "{sign}{magnitude}{term}")?;
        }
        Ok(())
    }
}

/// k + Σ_a (cos_a cos(angle_a) + sin_a sin(angle_a)) over the three angles of a family.
#[derive(Clone, Debug, PartialEq)]
pub struct TrigPoly<C = f64> {
    pub family: Family,
    pub constant: C,
    pub cos: [C; 3],
    pub sin: [C; 3],
}

impl<C: Coefficient> TrigPoly<C> {
    pub fn zero(family: Family) -> TrigPoly<C> {
        TrigPoly {
            family,
            constant: C::zero(),
            cos: std::array::from_fn(|_| C::zero()),
            sin: std::array::from_fn(|_| C::zero()),
        }
    }

    pub fn is_zero(&self) -> bool {
        self.constant.is_zero() && self.cos.iter().chain(&self.sin).all(Coefficient::is_zero)
    }

    fn add_scaled(&mut self, other: &TrigPoly<C>, factor: f64) {
        self.constant.add_scaled(&other.constant, factor);
        for a in 0..3 {
            self.cos[a].add_scaled(&other.cos[a], factor);
            self.sin[a].add_scaled(&other.sin[a], factor);
        }
    }

    fn add_weighted(&mut self, other: &TrigPoly<C>, quantity: (f64, &str), sign: f64) {
        self.constant.add_weighted(&other.constant, quantity, sign);
        for a in 0..3 {
            self.cos[a].add_weighted(&other.cos[a], quantity, sign);
            self.sin[a].add_weighted(&other.sin[a], quantity, sign);
        }
    }

    fn scaled(&self, factor: f64) -> TrigPoly<C> {
        let mut out = TrigPoly::zero(self.family);
        out.add_scaled(self, factor);
        out
    }

    /// −self.
    pub fn negated(&self) -> TrigPoly<C> {
        self.scaled(-1.0)
    }

    /// ∂/∂θ_m, with `signs` the joints' axis signs: d cos(Σα)/dθ_m = −sign_m sin(Σα) when
    /// α_m is in the sum.
    pub fn derivative(&self, m: usize, signs: [f64; 3]) -> TrigPoly<C> {
        let mut out: TrigPoly<C> = TrigPoly::zero(self.family);
        for (a, joints) in self.family.joints().iter().enumerate() {
            if joints[m] {
                out.cos[a].add_scaled(&self.sin[a], signs[m]);
                out.sin[a].add_scaled(&self.cos[a], -signs[m]);
            }
        }
        out
    }
}

impl TrigPoly {
    /// The value at the given cosines and sines of the family's angles.
    pub fn eval(&self, cos: [f64; 3], sin: [f64; 3]) -> f64 {
        self.constant + (0..3).map(|a| self.cos[a] * cos[a] + self.sin[a] * sin[a]).sum::<f64>()
    }
}

/// The names of the spec's quantities in derivations: the paper's body numbers (2 boom,
/// 3 arm, 4 bucket).
const BODIES: [&str; 3] = ["₂", "₃", "₄"];

/// The constant geometry of the chain in the notation of the module docs.
#[derive(Clone, Debug)]
pub struct ChainGeometry {
    /// The boom foot O₁ in the base frame.
    pub base_origin: Vec2,
    /// l₀, l₁: the arm pin in the boom frame, the bucket pin in the arm frame.
    pub link: [Vec2; 2],
    /// The tip O₄ in the bucket frame.
    pub tip: Vec2,
    pub offset: [f64; 3],
    pub sign: [f64; 3],
    pub mass: [f64; 3],
    pub centre_of_mass: [Vec2; 3],
    pub pitch_inertia: [f64; 3],
    pub gravity: Vec2,
}

/// A vector of the chain with its name in derivations.
type Named = (Vec2, String);

impl ChainGeometry {
    pub fn new(spec: &MachineSpec) -> ChainGeometry {
        let l = &spec.linkage;
        ChainGeometry {
            base_origin: l.joints[0].origin,
            link: [l.joints[1].origin, l.joints[2].origin],
            tip: l.tip,
            offset: l.joints.each_ref().map(|j| j.angle_offset),
            sign: l.joints.each_ref().map(|j| j.axis_sign),
            mass: l.links.each_ref().map(|k| k.mass),
            centre_of_mass: l.links.each_ref().map(|k| k.centre_of_mass),
            pitch_inertia: l.links.each_ref().map(|k| k.pitch_inertia),
            gravity: spec.gravity,
        }
    }

    /// Centre of mass of body i seen from joint k (k ≤ i), as (body, vector in its frame)
    /// with the vectors' names: the next joint's origin in each body's frame on the way
    /// (l₂ = ARM_PIN, l₃ = BUCKET_PIN), the centre of mass cᵢ at the end.
    fn com_from_joint(&self, i: usize, k: usize) -> Vec<(usize, Named)> {
        let mut terms: Vec<(usize, Named)> = (k..i).map(|j| (j, (self.link[j], format!("l{}", BODIES[j])))).collect();
        terms.push((i, (self.centre_of_mass[i], format!("c{}", BODIES[i]))));
        terms
    }

    fn mass(&self, i: usize) -> (f64, String) {
        (self.mass[i], format!("m{}", BODIES[i]))
    }
}

/// (Σ_a R(φ_a)u_a)·(Σ_b R(φ_b)v_b) for vectors on the bodies of the chain.
fn dot_sums<C: Coefficient>(a: &[(usize, Named)], b: &[(usize, Named)]) -> TrigPoly<C> {
    let mut out: TrigPoly<C> = TrigPoly::zero(Family::Relative);
    for (i, u) in a {
        for (j, v) in b {
            // u·R(φ_hi − φ_lo)v with u on the lower body.
            let (lo, hi, u, v) = if i <= j { (*i, *j, u, v) } else { (*j, *i, v, u) };
            let dot_term = (dot(u.0, v.0), format!("{}·{}", u.1, v.1));
            // φ_hi − φ_lo for (lo, hi) = (0, 1): α₃; (1, 2): α₄; (0, 2): α₃ + α₄.
            let angle = match (lo, hi) {
                _ if lo == hi => {
                    out.constant.add_term((dot_term.0, &dot_term.1), 1.0);
                    continue;
                }
                (0, 1) => 0,
                (1, 2) => 1,
                _ => 2,
            };
            out.cos[angle].add_term((dot_term.0, &dot_term.1), 1.0);
            out.sin[angle].add_term((cross(u.0, v.0), &format!("{}×{}", u.1, v.1)), -1.0);
        }
    }
    out
}

/// The upper triangle of D (row ≤ column) as polynomials in the relative angles.
pub fn inertia_matrix<C: Coefficient>(g: &ChainGeometry) -> [[TrigPoly<C>; 3]; 3] {
    let mut d: [[TrigPoly<C>; 3]; 3] =
        std::array::from_fn(|_| std::array::from_fn(|_| TrigPoly::zero(Family::Relative)));
    for i in 0..3 {
        let (mass, mass_name) = g.mass(i);
        for k in 0..=i {
            for l in k..=i {
                let signs = g.sign[k] * g.sign[l];
                let translation: TrigPoly<C> = dot_sums(&g.com_from_joint(i, k), &g.com_from_joint(i, l));
                d[k][l].add_weighted(&translation, (mass, &mass_name), signs);
                d[k][l].constant.add_term((g.pitch_inertia[i], &format!("I{}", BODIES[i])), signs);
            }
        }
    }
    for k in 0..3 {
        for l in 0..k {
            d[k][l] = d[l][k].clone();
        }
    }
    d
}

/// The Christoffel symbols c_kjm = ½(∂D_kj/∂θ_m + ∂D_km/∂θ_j − ∂D_jm/∂θ_k), indexed
/// [k][j][m]; symmetric in j and m.
pub fn christoffel_symbols<C: Coefficient>(g: &ChainGeometry, d: &[[TrigPoly<C>; 3]; 3]) -> [[[TrigPoly<C>; 3]; 3]; 3] {
    let dd = |a: usize, b: usize, m: usize| d[a][b].derivative(m, g.sign);
    std::array::from_fn(|k| {
        std::array::from_fn(|j| {
            std::array::from_fn(|m| {
                let mut s = dd(k, j, m);
                s.add_scaled(&dd(k, m, j), 1.0);
                s.add_scaled(&dd(j, m, k), -1.0);
                s.scaled(0.5)
            })
        })
    })
}

/// V(θ) = −Σ mᵢ g·cᵢ as a polynomial in the absolute angles.
pub fn potential_energy<C: Coefficient>(g: &ChainGeometry) -> TrigPoly<C> {
    let mut v: TrigPoly<C> = TrigPoly::zero(Family::Absolute);
    for i in 0..3 {
        let (m, mass) = g.mass(i);
        v.constant.add_term((m * dot(g.gravity, g.base_origin), &format!("{mass}(g·O₁)")), -1.0);
        // g·R(φ_j)w = cos φ_j (g·w) − sin φ_j (g × w).
        for (j, (w, name)) in g.com_from_joint(i, 0) {
            v.cos[j].add_term((m * dot(g.gravity, w), &format!("{mass}(g·{name})")), -1.0);
            v.sin[j].add_term((m * cross(g.gravity, w), &format!("{mass}(g×{name})")), 1.0);
        }
    }
    v
}

/// G = ∂V/∂θ.
pub fn gravity_vector<C: Coefficient>(g: &ChainGeometry) -> [TrigPoly<C>; 3] {
    let v = potential_energy(g);
    [0, 1, 2].map(|k| v.derivative(k, g.sign))
}

/// The terms of eq. 1 that one inertial parameter multiplies: τ = Σ_p π_p (D⁽ᵖ⁾θ̈ + C⁽ᵖ⁾θ̇ + G⁽ᵖ⁾),
/// the columns of the regressor Y (docs/conventions.md, "Inertial parameters and the
/// regressor").
#[derive(Clone, Debug, PartialEq)]
pub struct ParameterTerms {
    pub inertia: [[TrigPoly; 3]; 3],
    pub christoffel: [[[TrigPoly; 3]; 3]; 3],
    pub gravity: [TrigPoly; 3],
}

/// Per inertial parameter of π (per link, boom first: m, h_x, h_z, J_O), the polynomials it
/// multiplies. D and V are linear in (mᵢ, hᵢ = mᵢcᵢ, J_O,i = Iᵢ + mᵢ|cᵢ|²): a chain with only
/// link i, of mass 1 at its joint, gives the mass's terms; of mass 1 at the unit vector e
/// with Iᵢ = −1 (so that J_O,i = 0), the mass's terms plus the first moment's along e; of
/// mass 0 and Iᵢ = 1, J_O's. Each is exact: the same sums of the same products of the
/// geometry as [`inertia_matrix`] and [`gravity_vector`].
pub fn parameter_terms(g: &ChainGeometry) -> [ParameterTerms; 12] {
    let alone = |i: usize, mass: f64, centre_of_mass: Vec2, pitch_inertia: f64| {
        let mut one = g.clone();
        one.mass = [0.0; 3];
        one.centre_of_mass = [[0.0; 2]; 3];
        one.pitch_inertia = [0.0; 3];
        one.mass[i] = mass;
        one.centre_of_mass[i] = centre_of_mass;
        one.pitch_inertia[i] = pitch_inertia;
        let inertia: [[TrigPoly; 3]; 3] = inertia_matrix(&one);
        let gravity: [TrigPoly; 3] = gravity_vector(&one);
        (inertia, gravity)
    };
    let less = |a: ([[TrigPoly; 3]; 3], [TrigPoly; 3]), b: &([[TrigPoly; 3]; 3], [TrigPoly; 3])| {
        let mut a = a;
        for k in 0..3 {
            for l in 0..3 {
                a.0[k][l].add_scaled(&b.0[k][l], -1.0);
            }
            a.1[k].add_scaled(&b.1[k], -1.0);
        }
        a
    };
    std::array::from_fn(|p| {
        let (i, kind) = (p / 4, p % 4);
        let mass = alone(i, 1.0, [0.0, 0.0], 0.0);
        let (inertia, gravity) = match kind {
            0 => mass,
            1 => less(alone(i, 1.0, [1.0, 0.0], -1.0), &mass),
            2 => less(alone(i, 1.0, [0.0, 1.0], -1.0), &mass),
            _ => alone(i, 0.0, [0.0, 0.0], 1.0),
        };
        let christoffel = christoffel_symbols(g, &inertia);
        ParameterTerms { inertia, christoffel, gravity }
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use excavator_control::Machine;
    use excavator_model::ReferenceModel;
    use nalgebra::Vector3;

    fn pc05() -> MachineSpec {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../machine-specs/pc05.yaml");
        excavator_spec::load(&path, "pc05.yaml").unwrap_or_else(|d| panic!("{d}")).spec
    }

    /// A spec with offsets, a negative axis and lifted pins, so every coefficient is used.
    fn skewed() -> MachineSpec {
        let mut s = pc05();
        s.linkage.joints[1].angle_offset = 0.3;
        s.linkage.joints[2].axis_sign = -1.0;
        s.linkage.joints[2].origin = [0.945, 0.05];
        s.linkage.tip = [0.5103, -0.07];
        s.gravity = [0.8, -9.7];
        s
    }

    fn trig(g: &ChainGeometry, q: &Vector3<f64>, family: Family) -> ([f64; 3], [f64; 3]) {
        let alpha = [0, 1, 2].map(|k| g.offset[k] + g.sign[k] * q[k]);
        let angles = family.joints().map(|js| (0..3).filter(|&k| js[k]).map(|k| alpha[k]).sum::<f64>());
        (angles.map(f64::cos), angles.map(f64::sin))
    }

    #[test]
    fn the_polynomials_agree_with_the_reference_model() {
        for spec in [pc05(), skewed()] {
            let g = ChainGeometry::new(&spec);
            let model = ReferenceModel::new(&spec);
            let d: [[TrigPoly; 3]; 3] = inertia_matrix(&g);
            let c = christoffel_symbols(&g, &d);
            let gv: [TrigPoly; 3] = gravity_vector(&g);
            for (i, q) in [[0.1, -1.2, -0.7], [0.9, -0.6, 0.3], [-0.4, -2.4, -2.0]].into_iter().enumerate() {
                let q = Vector3::from(q);
                let qd = Vector3::new(0.3, -0.5, 0.8 - i as f64);
                let (rc, rs) = trig(&g, &q, Family::Relative);
                let (ac, asn) = trig(&g, &q, Family::Absolute);
                let dm = model.inertia_matrix(&q);
                let cm = model.coriolis_matrix(&q, &qd);
                let gm = model.gravity_vector(&q);
                for k in 0..3 {
                    assert!((gv[k].eval(ac, asn) - gm[k]).abs() < 1e-9 * gm.amax().max(1.0), "G[{k}]");
                    for j in 0..3 {
                        assert!((d[k][j].eval(rc, rs) - dm[(k, j)]).abs() < 1e-12 * dm.amax(), "D[{k}][{j}]");
                        let ckj: f64 = (0..3).map(|m| c[k][j][m].eval(rc, rs) * qd[m]).sum();
                        assert!((ckj - cm[(k, j)]).abs() < 1e-12 * dm.amax(), "C[{k}][{j}] {ckj} {}", cm[(k, j)]);
                    }
                }
            }
        }
    }

    #[test]
    fn the_parameters_terms_sum_to_the_chains_and_are_the_reference_regressor() {
        for spec in [pc05(), skewed()] {
            let g = ChainGeometry::new(&spec);
            let model = ReferenceModel::new(&spec);
            let pi = model.inertial_parameters();
            let terms = parameter_terms(&g);
            let d: [[TrigPoly; 3]; 3] = inertia_matrix(&g);
            let gv: [TrigPoly; 3] = gravity_vector(&g);
            let (q, qd, qdd) =
                (Vector3::new(0.4, -1.1, -0.9), Vector3::new(0.3, -0.5, 0.8), Vector3::new(-1.0, 0.7, 2.0));
            let (rc, rs) = trig(&g, &q, Family::Relative);
            let (ac, asn) = trig(&g, &q, Family::Absolute);
            let y = model.regressor(&q, &qd, &qdd);
            for k in 0..3 {
                let g_sum: f64 = (0..12).map(|p| pi[p] * terms[p].gravity[k].eval(ac, asn)).sum();
                assert!((g_sum - gv[k].eval(ac, asn)).abs() < 1e-10 * gv[k].eval(ac, asn).abs().max(1.0), "G[{k}]");
                for l in 0..3 {
                    let d_sum: f64 = (0..12).map(|p| pi[p] * terms[p].inertia[k][l].eval(rc, rs)).sum();
                    assert!((d_sum - d[k][l].eval(rc, rs)).abs() < 1e-12 * d[0][0].eval(rc, rs), "D[{k}][{l}]");
                }
                // Each column is the reference model's Newton–Euler regressor's.
                for p in 0..12 {
                    let t = &terms[p];
                    let mut column = t.gravity[k].eval(ac, asn);
                    for j in 0..3 {
                        column += t.inertia[k][j].eval(rc, rs) * qdd[j];
                        for m in 0..3 {
                            column += t.christoffel[k][j][m].eval(rc, rs) * qd[j] * qd[m];
                        }
                    }
                    assert!(
                        (column - y[(k, p)]).abs() < 1e-9 * y.amax(),
                        "Y[{k}][{p}]: {column} against {}",
                        y[(k, p)]
                    );
                }
            }
        }
    }

    /// The value of a derivation's products at the geometry: mᵢ(u·v), mᵢ(u×v), mᵢ(g·u), Iᵢ.
    fn evaluate(d: &Derivation, g: &ChainGeometry) -> f64 {
        let mut vectors: Vec<(String, Vec2)> = vec![("g".into(), g.gravity), ("O₁".into(), g.base_origin)];
        for i in 0..3 {
            vectors.push((format!("c{}", BODIES[i]), g.centre_of_mass[i]));
        }
        for j in 0..2 {
            vectors.push((format!("l{}", BODIES[j]), g.link[j]));
        }
        let mut values = std::collections::HashMap::new();
        for i in 0..3 {
            values.insert(format!("I{}", BODIES[i]), g.pitch_inertia[i]);
            for (a, u) in &vectors {
                for (b, v) in &vectors {
                    values.insert(format!("m{}({a}·{b})", BODIES[i]), g.mass[i] * dot(*u, *v));
                    values.insert(format!("m{}({a}×{b})", BODIES[i]), g.mass[i] * cross(*u, *v));
                }
            }
        }
        d.0.iter().map(|(term, f)| f * values.get(term).unwrap_or_else(|| panic!("{term}?"))).sum()
    }

    #[test]
    fn the_derivations_are_those_of_the_numbers() {
        for spec in [pc05(), skewed()] {
            let g = ChainGeometry::new(&spec);
            let (d, dd): ([[TrigPoly; 3]; 3], [[TrigPoly<Derivation>; 3]; 3]) =
                (inertia_matrix(&g), inertia_matrix(&g));
            let (c, cd) = (christoffel_symbols(&g, &d), christoffel_symbols(&g, &dd));
            let (gv, gd): ([TrigPoly; 3], [TrigPoly<Derivation>; 3]) = (gravity_vector(&g), gravity_vector(&g));
            let mut pairs: Vec<(&TrigPoly, &TrigPoly<Derivation>)> = vec![];
            for k in 0..3 {
                pairs.push((&gv[k], &gd[k]));
                for j in 0..3 {
                    pairs.push((&d[k][j], &dd[k][j]));
                    for m in 0..3 {
                        pairs.push((&c[k][j][m], &cd[k][j][m]));
                    }
                }
            }
            for (p, q) in pairs {
                let slots = [(&p.constant, &q.constant)]
                    .into_iter()
                    .chain((0..3).flat_map(|a| [(&p.cos[a], &q.cos[a]), (&p.sin[a], &q.sin[a])]));
                for (number, derivation) in slots {
                    let value = evaluate(derivation, &g);
                    assert!(
                        (value - number).abs() <= 1e-9 * number.abs().max(1.0),
                        "{number} vs {derivation} = {value}"
                    );
                }
            }
        }
        let d: [[TrigPoly<Derivation>; 3]; 3] = inertia_matrix(&ChainGeometry::new(&pc05()));
        assert_eq!(d[0][0].cos[0].to_string(), "2m₃(l₂·c₃) + 2m₄(l₂·l₃)");
    }

    #[test]
    fn d_does_not_depend_on_the_boom_angle() {
        let g = ChainGeometry::new(&skewed());
        let d: [[TrigPoly; 3]; 3] = inertia_matrix(&g);
        for row in &d {
            for p in row {
                assert!(p.derivative(0, g.sign).is_zero());
            }
        }
        assert!(!d[0][0].derivative(1, g.sign).is_zero());
    }
}
