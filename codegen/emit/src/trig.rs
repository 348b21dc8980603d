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

/// k + Σ_a (cos_a cos(angle_a) + sin_a sin(angle_a)) over the three angles of a family.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TrigPoly {
    pub family: Family,
    pub constant: f64,
    pub cos: [f64; 3],
    pub sin: [f64; 3],
}

impl TrigPoly {
    pub fn zero(family: Family) -> TrigPoly {
        TrigPoly { family, constant: 0.0, cos: [0.0; 3], sin: [0.0; 3] }
    }

    pub fn is_zero(&self) -> bool {
        self.constant == 0.0 && self.cos.iter().chain(&self.sin).all(|c| *c == 0.0)
    }

    fn add_scaled(&mut self, other: &TrigPoly, factor: f64) {
        self.constant += factor * other.constant;
        for a in 0..3 {
            self.cos[a] += factor * other.cos[a];
            self.sin[a] += factor * other.sin[a];
        }
    }

    fn scaled(&self, factor: f64) -> TrigPoly {
        let mut out = TrigPoly::zero(self.family);
        out.add_scaled(self, factor);
        out
    }

    /// −self.
    pub fn negated(&self) -> TrigPoly {
        self.scaled(-1.0)
    }

    /// ∂/∂θ_m, with `signs` the joints' axis signs: d cos(Σα)/dθ_m = −sign_m sin(Σα) when
    /// α_m is in the sum.
    pub fn derivative(&self, m: usize, signs: [f64; 3]) -> TrigPoly {
        let mut out = TrigPoly::zero(self.family);
        for (a, joints) in self.family.joints().iter().enumerate() {
            if joints[m] {
                out.cos[a] = signs[m] * self.sin[a];
                out.sin[a] = -signs[m] * self.cos[a];
            }
        }
        out
    }

    /// The value at the given cosines and sines of the family's angles.
    pub fn eval(&self, cos: [f64; 3], sin: [f64; 3]) -> f64 {
        self.constant + (0..3).map(|a| self.cos[a] * cos[a] + self.sin[a] * sin[a]).sum::<f64>()
    }
}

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

    /// Centre of mass of body i seen from joint k (k ≤ i), as (body, vector in its frame).
    fn com_from_joint(&self, i: usize, k: usize) -> Vec<(usize, Vec2)> {
        let mut terms: Vec<(usize, Vec2)> = (k..i).map(|j| (j, self.link[j])).collect();
        terms.push((i, self.centre_of_mass[i]));
        terms
    }
}

/// (Σ_a R(φ_a)u_a)·(Σ_b R(φ_b)v_b) for vectors on the bodies of the chain.
fn dot_sums(a: &[(usize, Vec2)], b: &[(usize, Vec2)]) -> TrigPoly {
    let mut out = TrigPoly::zero(Family::Relative);
    for &(i, u) in a {
        for &(j, v) in b {
            // u·R(φ_hi − φ_lo)v with u on the lower body.
            let (lo, hi, u, v) = if i <= j { (i, j, u, v) } else { (j, i, v, u) };
            // φ_hi − φ_lo for (lo, hi) = (0, 1): α₃; (1, 2): α₄; (0, 2): α₃ + α₄.
            match (lo, hi) {
                _ if lo == hi => out.constant += dot(u, v),
                (0, 1) => add_angle(&mut out, 0, u, v),
                (1, 2) => add_angle(&mut out, 1, u, v),
                _ => add_angle(&mut out, 2, u, v),
            }
        }
    }
    out
}

fn add_angle(p: &mut TrigPoly, a: usize, u: Vec2, v: Vec2) {
    p.cos[a] += dot(u, v);
    p.sin[a] -= cross(u, v);
}

/// The upper triangle of D (row ≤ column) as polynomials in the relative angles.
pub fn inertia_matrix(g: &ChainGeometry) -> [[TrigPoly; 3]; 3] {
    let mut d = [[TrigPoly::zero(Family::Relative); 3]; 3];
    for i in 0..3 {
        for k in 0..=i {
            for l in k..=i {
                let signs = g.sign[k] * g.sign[l];
                let translation = dot_sums(&g.com_from_joint(i, k), &g.com_from_joint(i, l));
                d[k][l].add_scaled(&translation, g.mass[i] * signs);
                d[k][l].constant += g.pitch_inertia[i] * signs;
            }
        }
    }
    for k in 0..3 {
        for l in 0..k {
            d[k][l] = d[l][k];
        }
    }
    d
}

/// The Christoffel symbols c_kjm = ½(∂D_kj/∂θ_m + ∂D_km/∂θ_j − ∂D_jm/∂θ_k), indexed
/// [k][j][m]; symmetric in j and m.
pub fn christoffel_symbols(g: &ChainGeometry, d: &[[TrigPoly; 3]; 3]) -> [[[TrigPoly; 3]; 3]; 3] {
    let dd = |a: usize, b: usize, m: usize| d[a][b].derivative(m, g.sign);
    let mut c = [[[TrigPoly::zero(Family::Relative); 3]; 3]; 3];
    for k in 0..3 {
        for j in 0..3 {
            for m in 0..3 {
                let mut s = dd(k, j, m);
                s.add_scaled(&dd(k, m, j), 1.0);
                s.add_scaled(&dd(j, m, k), -1.0);
                c[k][j][m] = s.scaled(0.5);
            }
        }
    }
    c
}

/// V(θ) = −Σ mᵢ g·cᵢ as a polynomial in the absolute angles.
pub fn potential_energy(g: &ChainGeometry) -> TrigPoly {
    let mut v = TrigPoly::zero(Family::Absolute);
    for i in 0..3 {
        let m = g.mass[i];
        v.constant -= m * dot(g.gravity, g.base_origin);
        // g·R(φ_j)w = cos φ_j (g·w) − sin φ_j (g × w).
        for (j, w) in g.com_from_joint(i, 0) {
            v.cos[j] -= m * dot(g.gravity, w);
            v.sin[j] += m * cross(g.gravity, w);
        }
    }
    v
}

/// G = ∂V/∂θ.
pub fn gravity_vector(g: &ChainGeometry) -> [TrigPoly; 3] {
    let v = potential_energy(g);
    [0, 1, 2].map(|k| v.derivative(k, g.sign))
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
            let d = inertia_matrix(&g);
            let c = christoffel_symbols(&g, &d);
            let gv = gravity_vector(&g);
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
    fn d_does_not_depend_on_the_boom_angle() {
        let g = ChainGeometry::new(&skewed());
        let d = inertia_matrix(&g);
        for row in &d {
            for p in row {
                assert!(p.derivative(0, g.sign).is_zero());
            }
        }
        assert!(!d[0][0].derivative(1, g.sign).is_zero());
    }
}
