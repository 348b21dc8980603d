//! The shared scope of the chain's functions: three sine–cosine pairs, every other angle by
//! angle addition, the link vectors, the tip, J, J̇, D, the Christoffel symbols and G, each
//! written once as a named quantity. The trait methods take from it what they return.

use quote::quote;

use crate::Context;
use crate::constants::{LinkageConstants, Named, NamedPoint};
use crate::expr::{Expr, Scope, linear, sum, var};
use crate::trig::{self, TrigPoly};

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

/// The chain's scope and the Christoffel symbols that are not identically zero.
pub struct ChainScope {
    pub scope: Scope,
    /// The name and sign of each Christoffel symbol c_kjm, `None` where it is 0.
    symbols: [[[Option<Symbol>; 3]; 3]; 3],
}

/// A bound Christoffel symbol and the sign it is used with.
type Symbol = (String, f64);

impl ChainScope {
    pub fn new(cx: &Context, linkage: &LinkageConstants) -> ChainScope {
        let mut s = Scope::new();
        let g = trig::ChainGeometry::new(cx.spec);
        let sign = g.sign;
        let bodies = ["boom", "arm", "bucket"];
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
            s.bind_pair_of([&format!("s{n}"), &format!("c{n}")], Some(&note), Expr::call("sin_cos", &[alpha]));
        }
        add_angles(&mut s, "23", ("2", "3"), "φ₂₃ = α₂ + α₃, the arm's absolute angle (angle addition).");
        add_angles(&mut s, "234", ("23", "4"), "φ₂₃₄ = φ₂₃ + α₄, the bucket's absolute angle (= θ_O4).");
        add_angles(&mut s, "34", ("3", "4"), "α₃ + α₄, the bucket's angle to the boom (D depends on it).");

        // The link vectors O₁→O₂, O₂→O₃, O₃→O₄ in the base frame, and their partial sums.
        s.bind_pair(["x12", "z12"], Some("O₂ − O₁ = R(φ₂)·ARM_PIN."), rotated(&linkage.arm_pin, "c2", "s2"));
        s.bind_pair(["x23", "z23"], Some("O₃ − O₂ = R(φ₂₃)·BUCKET_PIN."), rotated(&linkage.bucket_pin, "c23", "s23"));
        s.bind_pair(["x34", "z34"], Some("O₄ − O₃ = R(φ₂₃₄)·TIP."), rotated(&linkage.tip, "c234", "s234"));
        s.bind_pair(["x24", "z24"], Some("O₄ − O₂."), (var("x23") + var("x34"), var("z23") + var("z34")));
        s.bind_pair(["x14", "z14"], Some("O₄ − O₁."), (var("x12") + var("x24"), var("z12") + var("z24")));
        let (fx, fz) = (linkage.boom_foot.x.path(), linkage.boom_foot.z.path());
        s.bind_pair(["x4", "z4"], Some("The tip O₄ in the base frame."), (fx + var("x14"), fz + var("z14")));
        let alphas = sum(&[0usize, 1, 2].map(|k| relative_angle(cx, k, Expr::index("q", k))));
        s.bind("theta_o4", Some("θ_O4 = α₂ + α₃ + α₄."), alphas);

        // Velocities: the absolute angular rates, and ω_k times each link vector (the link's
        // velocity turned back by a quarter turn).
        s.bind_pattern(&["qd2", "qd3", "qd4"], None, quote!(let (qd2, qd3, qd4) = (qd[0], qd[1], qd[2]);));
        s.bind("w2", Some("ω₂ = φ̇₂, rad/s."), linear(0.0, &[(sign[0], var("qd2"))]));
        s.bind("w3", Some("ω₃ = φ̇₂₃."), linear(0.0, &[(1.0, var("w2")), (sign[1], var("qd3"))]));
        s.bind("w4", Some("ω₄ = φ̇₂₃₄."), linear(0.0, &[(1.0, var("w3")), (sign[2], var("qd4"))]));
        for (w, link) in [("w2", "12"), ("w3", "23"), ("w4", "34")] {
            let (x, z) = (var(&format!("x{link}")), var(&format!("z{link}")));
            let note = format!("ω{}·(O{} − O{}).", sub(&w[1..]), sub(&link[1..]), sub(&link[..1]));
            s.bind_pair([&format!("wx{link}"), &format!("wz{link}")], Some(&note), (var(w) * x, var(w) * z));
        }
        s.bind_pair(["wx24", "wz24"], None, (var("wx23") + var("wx34"), var("wz23") + var("wz34")));
        s.bind_pair(["wx14", "wz14"], None, (var("wx12") + var("wx24"), var("wz12") + var("wz24")));

        // eq. 1: D, its Christoffel symbols and G, as exact trigonometric polynomials.
        let d = trig::inertia_matrix(&g);
        for k in 0..3 {
            for l in k..3 {
                let note = ((k, l) == (0, 0))
                    .then_some("eq. 1: D = Σ mᵢ J_vᵢᵀ J_vᵢ + Iᵢ J_ωᵢᵀ J_ωᵢ, expanded in the relative angles.");
                s.bind(&inertia_name(k, l), note, poly(&d[k][l]));
            }
        }
        let christoffel = trig::christoffel_symbols(&g, &d);
        // Each distinct symbol once: c_kjm = c_kmj, and many coincide, or differ in sign only.
        let mut bound: Vec<(TrigPoly, String)> = Vec::new();
        let mut symbols: [[[Option<Symbol>; 3]; 3]; 3] = Default::default();
        for k in 0..3 {
            for j in 0..3 {
                for m in j..3 {
                    let p = christoffel[k][j][m];
                    if p.is_zero() {
                        continue;
                    }
                    let same = bound.iter().find_map(|(b, name)| {
                        if *b == p {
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
                            let note = bound.is_empty().then_some(
                                "c_kjm = ½(∂D_kj/∂θ_m + ∂D_km/∂θ_j − ∂D_jm/∂θ_k), each distinct one once; the others are 0 or ±these.",
                            );
                            s.bind(&name, note, poly(&p));
                            bound.push((p, name.clone()));
                            (name, 1.0)
                        }
                    };
                    symbols[k][j][m] = Some(symbol.clone());
                    symbols[k][m][j] = Some(symbol);
                }
            }
        }
        let mut cs = ChainScope { scope: s, symbols };
        for k in 0..3 {
            let value = cs.coriolis_force(k);
            let note = (k == 0).then_some("(Cθ̇)_k = Σ_jm c_kjm θ̇_j θ̇_m.");
            cs.scope.bind(&format!("coriolis{}", JOINT_NUMBERS[k]), note, value);
        }
        let gravity = trig::gravity_vector(&g);
        for k in 0..3 {
            let note = (k == 0).then_some("G = ∂V/∂θ with V = −Σ mᵢ g·cᵢ, expanded in the absolute angles.");
            cs.scope.bind(&format!("g{}", JOINT_NUMBERS[k]), note, poly(&gravity[k]));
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

fn sub(n: &str) -> String {
    n.chars().map(|c| char::from_u32(0x2080 + c.to_digit(10).unwrap_or(0)).unwrap_or(c)).collect()
}

/// sin and cos of a sum of two angles whose sines and cosines are bound.
fn add_angles(s: &mut Scope, name: &str, (a, b): (&str, &str), note: &str) {
    let (sa, ca, sb, cb) = (var(&format!("s{a}")), var(&format!("c{a}")), var(&format!("s{b}")), var(&format!("c{b}")));
    s.bind(&format!("s{name}"), Some(note), sa.clone() * cb.clone() + ca.clone() * sb.clone());
    s.bind(&format!("c{name}"), None, ca * cb - sa * sb);
}

/// The results of the kinematic and dynamic functions in the scope's names.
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
