//! The chain's named quantities, in blocks that the generated code computes in inline
//! helpers, each written once: the sines and cosines of the relative angles (what D and C
//! depend on) and of the absolute angles (every other angle by angle addition), the link
//! vectors, their rates, D, the Christoffel symbols, Cθ̇ and G. The trait methods call the
//! helpers their results need.

use quote::quote;

use crate::Context;
use crate::constants::{LinkageConstants, Named, NamedPoint};
use crate::expr::{Expr, Scope, linear, sum, var};
use crate::trig::{self, Derivation, TrigPoly};

/// The paper's joint numbers: θ₂ boom, θ₃ arm, θ₄ bucket.
pub const JOINT_NUMBERS: [&str; 3] = ["2", "3", "4"];

/// α_k = offset_k + sign_k·θ_k, the relative angle of joint k's child frame.
pub fn relative_angle(cx: &Context, k: usize, theta: Expr) -> Expr {
    let j = &cx.spec.linkage.joints[k];
    linear(j.angle_offset, &[(j.axis_sign, theta)])
}

/// `Σ ±named·var` over the named constants that are not zero.
fn weighted(terms: &[(f64, &Named, &str)]) -> Expr {
    let products: Vec<(f64, Expr)> =
        terms.iter().filter(|(_, n, _)| n.value != 0.0).map(|(sign, n, v)| (*sign, n.path() * var(v))).collect();
    linear(0.0, &products)
}

/// R(φ)p = (p_x cos φ − p_z sin φ, p_x sin φ + p_z cos φ).
pub fn rotated(p: &NamedPoint, c: &str, s: &str) -> (Expr, Expr) {
    let x = weighted(&[(1.0, &p.x, c), (-1.0, &p.z, s)]);
    let z = weighted(&[(1.0, &p.x, s), (1.0, &p.z, c)]);
    (x, z)
}

/// A trigonometric polynomial in the names of its family's sines and cosines.
pub fn poly(p: &TrigPoly) -> Expr {
    let names = p.family.names();
    let mut terms = Vec::new();
    for a in 0..3 {
        terms.push((p.cos[a], var(names[a].0)));
        terms.push((p.sin[a], var(names[a].1)));
    }
    linear(p.constant, &terms)
}

/// The names of D's entries (upper triangle), the Christoffel symbols and G.
pub fn inertia_name(k: usize, l: usize) -> String {
    let (a, b) = (k.min(l), k.max(l));
    format!("d{}{}", JOINT_NUMBERS[a], JOINT_NUMBERS[b])
}

fn christoffel_name(k: usize, j: usize, m: usize) -> String {
    let (a, b) = (j.min(m), j.max(m));
    format!("christoffel_{}_{}{}", JOINT_NUMBERS[k], JOINT_NUMBERS[a], JOINT_NUMBERS[b])
}

/// Subscript digits: `"23"` → `"₂₃"`.
pub fn sub(n: &str) -> String {
    n.chars().map(|c| char::from_u32(0x2080 + c.to_digit(10).unwrap_or(0)).unwrap_or(c)).collect()
}

/// The doc lines saying what each folded number of a polynomial is: its place (the constant,
/// or the factor of a cosine or sine) and its derivation from the spec's quantities.
fn provenance(what: &str, p: &TrigPoly, d: &TrigPoly<Derivation>) -> Vec<String> {
    let names = match p.family {
        trig::Family::Relative => ["α₃", "α₄", "(α₃ + α₄)"],
        trig::Family::Absolute => ["φ₂", "φ₂₃", "φ₂₃₄"],
    };
    let mut lines = Vec::new();
    let mut line = |value: f64, place: String, derivation: &Derivation| {
        if value != 0.0 {
            lines.push(format!("- `{value:?}`{place} in {what}: {derivation}."));
        }
    };
    line(p.constant, String::new(), &d.constant);
    for a in 0..3 {
        line(p.cos[a], format!("·cos {}", names[a]), &d.cos[a]);
        line(p.sin[a], format!("·sin {}", names[a]), &d.sin[a]);
    }
    lines
}

/// The chain's blocks of named quantities, the Christoffel symbols that are not identically
/// zero, and what each folded number of D, C and G is.
pub struct ChainScope {
    /// s3, c3, s4, c4, s34, c34 from q.
    pub relative: Scope,
    /// s2, c2, s23, c23, s234, c234 from q and the relative ones.
    pub absolute: Scope,
    /// The link vectors from the absolute angles.
    pub links: Scope,
    /// x4, z4, θ_O4 from q and the link vectors.
    pub tip: Scope,
    /// ω and ω times the link vectors, from qd and the link vectors.
    pub rates: Scope,
    /// D's upper triangle from the relative angles.
    pub inertia: Scope,
    /// The distinct Christoffel symbols from the relative angles.
    pub christoffel: Scope,
    /// Cθ̇ from the symbols and qd.
    pub coriolis: Scope,
    /// G from the absolute angles.
    pub gravity: Scope,
    /// The names of the distinct Christoffel symbols, in the order bound.
    pub symbol_names: Vec<String>,
    /// What each folded number of D, of the symbols and of G is.
    pub inertia_provenance: Vec<String>,
    pub christoffel_provenance: Vec<String>,
    pub gravity_provenance: Vec<String>,
    /// The name and sign of each Christoffel symbol c_kjm, `None` where it is 0.
    symbols: [[[Option<Symbol>; 3]; 3]; 3],
}

/// A bound Christoffel symbol and the sign it is used with.
type Symbol = (String, f64);

/// `let (qd2, qd3, qd4) = (qd[0], qd[1], qd[2]);` into a scope.
fn bind_rates(s: &mut Scope) {
    s.bind_pattern(&["qd2", "qd3", "qd4"], None, quote!(let (qd2, qd3, qd4) = (qd[0], qd[1], qd[2]);));
}

impl ChainScope {
    pub fn new(cx: &Context, linkage: &LinkageConstants) -> ChainScope {
        let g = trig::ChainGeometry::new(cx.spec);
        let sign = g.sign;
        let bodies = ["boom", "arm", "bucket"];
        let (mut relative, mut absolute) = (Scope::new(), Scope::new());
        for k in 0..3 {
            let n = JOINT_NUMBERS[k];
            let alpha = relative_angle(cx, k, Expr::index("q", k));
            let j = &cx.spec.linkage.joints[k];
            let law = match (j.angle_offset == 0.0, j.axis_sign > 0.0) {
                (true, true) => format!("θ{}", sub(n)),
                (true, false) => format!("−θ{}", sub(n)),
                (false, true) => format!("{} + θ{}", j.angle_offset, sub(n)),
                (false, false) => format!("{} − θ{}", j.angle_offset, sub(n)),
            };
            let parent = if k == 0 { "base" } else { bodies[k - 1] };
            let note = format!("α{} = {law}, the {} frame's angle to the {parent} frame.", sub(n), bodies[k]);
            let s = if k == 0 { &mut absolute } else { &mut relative };
            s.bind_pair_of([&format!("s{n}"), &format!("c{n}")], Some(&note), Expr::call("sin_cos", &[alpha]));
        }
        add_angles(&mut relative, "34", ("3", "4"), "α₃ + α₄, the bucket's angle to the boom (D depends on it).");
        add_angles(&mut absolute, "23", ("2", "3"), "φ₂₃ = α₂ + α₃, the arm's absolute angle (angle addition).");
        add_angles(&mut absolute, "234", ("23", "4"), "φ₂₃₄ = φ₂₃ + α₄, the bucket's absolute angle (= θ_O4).");

        // The link vectors O₁→O₂, O₂→O₃, O₃→O₄ in the base frame, and their partial sums.
        let mut links = Scope::new();
        links.bind_pair(["x12", "z12"], Some("O₂ − O₁ = R(φ₂)·ARM_PIN."), rotated(&linkage.arm_pin, "c2", "s2"));
        links.bind_pair(
            ["x23", "z23"],
            Some("O₃ − O₂ = R(φ₂₃)·BUCKET_PIN."),
            rotated(&linkage.bucket_pin, "c23", "s23"),
        );
        links.bind_pair(["x34", "z34"], Some("O₄ − O₃ = R(φ₂₃₄)·TIP."), rotated(&linkage.tip, "c234", "s234"));
        links.bind_pair(["x24", "z24"], Some("O₄ − O₂."), (var("x23") + var("x34"), var("z23") + var("z34")));
        links.bind_pair(["x14", "z14"], Some("O₄ − O₁."), (var("x12") + var("x24"), var("z12") + var("z24")));
        let mut tip = Scope::new();
        let (fx, fz) = (linkage.boom_foot.x.path(), linkage.boom_foot.z.path());
        tip.bind_pair(["x4", "z4"], Some("The tip O₄ = O₁ + (O₄ − O₁)."), (fx + var("x14"), fz + var("z14")));
        let alphas = sum(&[0usize, 1, 2].map(|k| relative_angle(cx, k, Expr::index("q", k))));
        tip.bind("theta_o4", Some("θ_O4 = α₂ + α₃ + α₄."), alphas);

        // Velocities: the absolute angular rates, and ω_k times each link vector (the link's
        // velocity turned back by a quarter turn).
        let mut rates = Scope::new();
        bind_rates(&mut rates);
        rates.bind("w2", Some("ω₂ = φ̇₂, rad/s."), linear(0.0, &[(sign[0], var("qd2"))]));
        rates.bind("w3", Some("ω₃ = φ̇₂₃."), linear(0.0, &[(1.0, var("w2")), (sign[1], var("qd3"))]));
        rates.bind("w4", Some("ω₄ = φ̇₂₃₄."), linear(0.0, &[(1.0, var("w3")), (sign[2], var("qd4"))]));
        for (w, link) in [("w2", "12"), ("w3", "23"), ("w4", "34")] {
            let (x, z) = (var(&format!("x{link}")), var(&format!("z{link}")));
            let note = format!("ω{}·(O{} − O{}).", sub(&w[1..]), sub(&link[1..]), sub(&link[..1]));
            rates.bind_pair([&format!("wx{link}"), &format!("wz{link}")], Some(&note), (var(w) * x, var(w) * z));
        }
        let partial = "Their partial sums ω₃(O₃ − O₂) + ω₄(O₄ − O₃) and ω₂(O₂ − O₁) + ….";
        rates.bind_pair(["wx24", "wz24"], Some(partial), (var("wx23") + var("wx34"), var("wz23") + var("wz34")));
        rates.bind_pair(["wx14", "wz14"], None, (var("wx12") + var("wx24"), var("wz12") + var("wz24")));

        // eq. 1: D, its Christoffel symbols and G, as exact trigonometric polynomials, with
        // the derivation of each of their numbers.
        let d: [[TrigPoly; 3]; 3] = trig::inertia_matrix(&g);
        let d_derivation: [[TrigPoly<Derivation>; 3]; 3] = trig::inertia_matrix(&g);
        let mut inertia = Scope::new();
        let mut inertia_provenance = Vec::new();
        for k in 0..3 {
            for l in k..3 {
                inertia.bind(&inertia_name(k, l), None, poly(&d[k][l]));
                let what = format!("D{}{}", sub(JOINT_NUMBERS[k]), sub(JOINT_NUMBERS[l]));
                inertia_provenance.extend(provenance(&what, &d[k][l], &d_derivation[k][l]));
            }
        }
        let christoffel = trig::christoffel_symbols(&g, &d);
        let christoffel_derivation = trig::christoffel_symbols(&g, &d_derivation);
        // Each distinct symbol once: c_kjm = c_kmj, and many coincide, or differ in sign only.
        let mut bound: Vec<(TrigPoly, String)> = Vec::new();
        let mut symbols: [[[Option<Symbol>; 3]; 3]; 3] = Default::default();
        let mut symbol_scope = Scope::new();
        let mut christoffel_provenance = Vec::new();
        for k in 0..3 {
            for j in 0..3 {
                for m in j..3 {
                    let p = &christoffel[k][j][m];
                    if p.is_zero() {
                        continue;
                    }
                    let same = bound.iter().find_map(|(b, name)| {
                        if b == p {
                            Some((name.clone(), 1.0))
                        } else if *b == p.negated() {
                            Some((name.clone(), -1.0))
                        } else {
                            None
                        }
                    });
                    let symbol = match same {
                        Some(s) => s,
                        None => {
                            let name = christoffel_name(k, j, m);
                            symbol_scope.bind(&name, None, poly(p));
                            let what =
                                format!("c{}{}{}", sub(JOINT_NUMBERS[k]), sub(JOINT_NUMBERS[j]), sub(JOINT_NUMBERS[m]));
                            christoffel_provenance.extend(provenance(&what, p, &christoffel_derivation[k][j][m]));
                            bound.push((p.clone(), name.clone()));
                            (name, 1.0)
                        }
                    };
                    symbols[k][j][m] = Some(symbol.clone());
                    symbols[k][m][j] = Some(symbol);
                }
            }
        }
        let mut gravity = Scope::new();
        let gravity_polys: [TrigPoly; 3] = trig::gravity_vector(&g);
        let gravity_derivation: [TrigPoly<Derivation>; 3] = trig::gravity_vector(&g);
        let mut gravity_provenance = Vec::new();
        for k in 0..3 {
            gravity.bind(&format!("g{}", JOINT_NUMBERS[k]), None, poly(&gravity_polys[k]));
            let what = format!("G{}", sub(JOINT_NUMBERS[k]));
            gravity_provenance.extend(provenance(&what, &gravity_polys[k], &gravity_derivation[k]));
        }
        let mut cs = ChainScope {
            relative,
            absolute,
            links,
            tip,
            rates,
            inertia,
            christoffel: symbol_scope,
            coriolis: Scope::new(),
            gravity,
            symbol_names: bound.into_iter().map(|(_, name)| name).collect(),
            inertia_provenance,
            christoffel_provenance,
            gravity_provenance,
            symbols,
        };
        bind_rates(&mut cs.coriolis);
        for k in 0..3 {
            let value = cs.coriolis_force(k);
            cs.coriolis.bind(&format!("coriolis{}", JOINT_NUMBERS[k]), None, value);
        }
        cs
    }

    /// C_kj = Σ_m c_kjm θ̇_m.
    pub fn coriolis_entry(&self, k: usize, j: usize) -> Expr {
        let terms: Vec<(f64, Expr)> = (0..3)
            .filter_map(|m| {
                let (name, sign) = self.symbols[k][j][m].as_ref()?;
                Some((*sign, var(name) * var(&format!("qd{}", JOINT_NUMBERS[m]))))
            })
            .collect();
        linear(0.0, &terms)
    }

    /// (Cθ̇)_k = Σ_j c_kjj θ̇_j² + 2 Σ_{j<m} c_kjm θ̇_j θ̇_m.
    fn coriolis_force(&self, k: usize) -> Expr {
        let mut terms = Vec::new();
        for j in 0..3 {
            for m in j..3 {
                let Some((name, sign)) = &self.symbols[k][j][m] else { continue };
                let (vj, vm) = (var(&format!("qd{}", JOINT_NUMBERS[j])), var(&format!("qd{}", JOINT_NUMBERS[m])));
                terms.push((sign * if j == m { 1.0 } else { 2.0 }, var(name) * vj * vm));
            }
        }
        linear(0.0, &terms)
    }
}

/// sin and cos of a sum of two angles whose sines and cosines are bound.
fn add_angles(s: &mut Scope, name: &str, (a, b): (&str, &str), note: &str) {
    let (sa, ca, sb, cb) = (var(&format!("s{a}")), var(&format!("c{a}")), var(&format!("s{b}")), var(&format!("c{b}")));
    s.bind(&format!("s{name}"), Some(note), sa.clone() * cb.clone() + ca.clone() * sb.clone());
    s.bind(&format!("c{name}"), None, ca * cb - sa * sb);
}

/// The results of the kinematic and dynamic helpers in the scopes' names.
pub struct Results {
    pub tip: Expr,
    pub jacobian: Expr,
    pub jacobian_derivative: Expr,
    pub jacobian_derivative_times_velocity: Expr,
    pub inertia: Expr,
    pub coriolis_matrix: Expr,
    pub coriolis_vector: Expr,
    pub gravity: Expr,
}

fn matrix(entries: [Expr; 9]) -> Expr {
    Expr::call("Matrix3::new", &entries)
}

fn vector(entries: [Expr; 3]) -> Expr {
    Expr::call("Vector3::new", &entries)
}

pub fn results(cx: &Context, cs: &ChainScope) -> Results {
    let sign = cx.spec.linkage.joints.each_ref().map(|j| j.axis_sign);
    let signed = |k: usize, v: &str| linear(0.0, &[(sign[k], var(v))]);
    let neg_signed = |k: usize, v: &str| linear(0.0, &[(-sign[k], var(v))]);
    // eq. 4: column k of J is sign_k·perp(O₄ − O_k) over the angular rate sign_k.
    let [s2, s3, s4] = sign.map(Expr::num);
    let jacobian = matrix([
        neg_signed(0, "z14"),
        neg_signed(1, "z24"),
        neg_signed(2, "z34"),
        signed(0, "x14"),
        signed(1, "x24"),
        signed(2, "x34"),
        s2,
        s3,
        s4,
    ]);
    // J̇ column k = −sign_k Σ_{i≥k} ω_i (O_{i+1} − O_i).
    let zero = || Expr::num(0.0);
    let jacobian_derivative = matrix([
        neg_signed(0, "wx14"),
        neg_signed(1, "wx24"),
        neg_signed(2, "wx34"),
        neg_signed(0, "wz14"),
        neg_signed(1, "wz24"),
        neg_signed(2, "wz34"),
        zero(),
        zero(),
        zero(),
    ]);
    let drift = |c: &str| {
        let terms = [("w2", "12"), ("w3", "23"), ("w4", "34")].map(|(w, link)| var(w) * var(&format!("w{c}{link}")));
        -sum(&terms)
    };
    Results {
        tip: vector([var("x4"), var("z4"), var("theta_o4")]),
        jacobian,
        jacobian_derivative,
        jacobian_derivative_times_velocity: vector([drift("x"), drift("z"), zero()]),
        inertia: matrix(std::array::from_fn(|i| var(&inertia_name(i / 3, i % 3)))),
        coriolis_matrix: matrix(std::array::from_fn(|i| cs.coriolis_entry(i / 3, i % 3))),
        coriolis_vector: vector(JOINT_NUMBERS.map(|n| var(&format!("coriolis{n}")))),
        gravity: vector(JOINT_NUMBERS.map(|n| var(&format!("g{n}")))),
    }
}

/// The notation of the derivations in the docs of D, C and G.
pub const NOTATION: &str = "mᵢ, Iᵢ and cᵢ are body i's mass, pitch inertia and centre of mass (in its frame: \
`BOOM_CENTRE_OF_MASS_X`, …; 2 boom, 3 arm, 4 bucket), l₂ = `ARM_PIN` and l₃ = `BUCKET_PIN`, g the gravity \
vector and O₁ = `BOOM_FOOT`; u·v = u_x v_x + u_z v_z and u×v = u_x v_z − u_z v_x, the axis signs folded in.";
