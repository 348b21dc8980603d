//! The `machine` module: the zero-sized type, its constants, its inline helpers and its
//! `Machine` impl.

use proc_macro2::{Ident, TokenStream};
use quote::quote;

use crate::Context;
use crate::chain::{self, ChainScope, JOINT_NUMBERS, Results, results};
use crate::constants::{self, LinkageConstants};
use crate::cylinders::{CYLINDERS, cylinder_functions};
use crate::expr::{Expr, Scope, ident, idents, int};
use crate::ik::inverse_kinematics;
use crate::regressor::RegressorCode;

/// The fields of the bundles in `excavator::__private` that the helpers pass each other.
const RELATIVE: &[&str] = &["s3", "c3", "s4", "c4", "s34", "c34"];
const ABSOLUTE: &[&str] = &["s2", "c2", "s23", "c23", "s234", "c234"];
const LINKS: &[&str] = &["x12", "z12", "x23", "z23", "x34", "z34", "x24", "z24", "x14", "z14"];
const RATES: &[&str] =
    &["w2", "w3", "w4", "wx12", "wz12", "wx23", "wz23", "wx34", "wz34", "wx24", "wz24", "wx14", "wz14"];

/// A parameter of a helper.
#[derive(Clone, Copy)]
enum Param<'a> {
    /// `name: &Vector3<f64>`.
    Vector(&'a str),
    /// `name: &Type`, a bundle destructured into the fields the body reads.
    Bundle(&'a str, &'a str, &'a [&'a str]),
    /// `name: &[f64; N]`, destructured into the names the body reads.
    Array(&'a str, &'a [String]),
}

/// `#[inline(always)] fn name(params) -> ret { destructuring; body }`, with the doc lines;
/// a parameter the body does not read is named `_name`.
fn helper(name: &str, doc: &[String], params: &[Param], ret: TokenStream, body: TokenStream) -> TokenStream {
    let used = idents(&body);
    let mut signature = Vec::new();
    let mut prelude = Vec::new();
    for p in params {
        let (param, ty, read) = match p {
            Param::Vector(n) => (*n, quote!(Vector3<f64>), used.contains(*n)),
            Param::Bundle(n, ty, fields) => {
                let read: Vec<Ident> = fields.iter().filter(|f| used.contains(**f)).map(|f| ident(f)).collect();
                let (t, rest) = (ident(ty), (read.len() < fields.len()).then(|| quote!(..)));
                let v = ident(n);
                if !read.is_empty() {
                    let fields = read.iter();
                    prelude.push(quote!(let #t { #(#fields,)* #rest } = *#v;));
                }
                (*n, quote!(#t), !read.is_empty())
            }
            Param::Array(n, names) => {
                let read = names.iter().any(|f| used.contains(f));
                let pattern = names.iter().map(|f| if used.contains(f) { ident(f) } else { ident("_") });
                let v = ident(n);
                if read {
                    prelude.push(quote!(let [#(#pattern),*] = *#v;));
                }
                let len = int(names.len());
                (*n, quote!([f64; #len]), read)
            }
        };
        let param = if read { ident(param) } else { ident(&format!("_{param}")) };
        signature.push(quote!(#param: &#ty));
    }
    let name = ident(name);
    let doc = doc.iter().map(|d| format!(" {d}"));
    quote! {
        #(#[doc = #doc])*
        #[inline(always)]
        fn #name(#(#signature),*) -> #ret {
            #(#prelude)*
            #body
        }
    }
}

/// A doc's first line followed by the notes of a scope, as a list.
fn with_notes(first: &str, scope: &Scope) -> Vec<String> {
    let mut doc = vec![first.to_owned()];
    doc.extend(scope.notes().into_iter().map(|n| format!("- {n}")));
    doc
}

fn fields(names: &[&str]) -> TokenStream {
    let names = names.iter().map(|n| ident(n));
    quote!(#(#names),*)
}

/// The chain's inline helpers: each block of quantities computed once, in one place.
fn helpers(cs: &ChainScope, r: &Results, y: &RegressorCode) -> TokenStream {
    use Param::{Array, Bundle, Vector};
    let rel = Bundle("r", "Relative", RELATIVE);
    let abs = Bundle("a", "Absolute", ABSOLUTE);
    let links = Bundle("l", "Links", LINKS);
    let rates = Bundle("w", "Rates", RATES);
    let symbols = Array("symbols", &cs.symbol_names);
    let (relative_fields, absolute_fields) = (fields(RELATIVE), fields(ABSOLUTE));
    let (links_fields, rates_fields) = (fields(LINKS), fields(RATES));
    let names = cs.symbol_names.iter().map(|n| ident(n));
    let n = int(cs.symbol_names.len());
    let base_count = int(y.names.len());
    let mut inertia_doc = vec![
        "D(θ) of eq. 1, kg·m²: D = Σ mᵢ J_vᵢᵀ J_vᵢ + Iᵢ J_ωᵢᵀ J_ωᵢ expanded in the relative angles, the upper"
            .to_owned(),
        "triangle mirrored. Its numbers, where ".to_owned() + chain::NOTATION,
    ];
    inertia_doc.extend(cs.inertia_provenance.iter().cloned());
    let mut christoffel_doc = vec![
        "The Christoffel symbols c_kjm = ½(∂D_kj/∂θ_m + ∂D_km/∂θ_j − ∂D_jm/∂θ_k) of D, each distinct one".to_owned(),
        "once (the others are 0 or ±these). Their numbers, in the notation of [`Self::inertia_of`]:".to_owned(),
    ];
    christoffel_doc.extend(cs.christoffel_provenance.iter().cloned());
    let mut gravity_doc = vec![
        "G(θ), N·m: G = ∂V/∂θ with V = −Σ mᵢ g·cᵢ, expanded in the absolute angles. Its numbers, in the".to_owned(),
        "notation of [`Self::inertia_of`]:".to_owned(),
    ];
    gravity_doc.extend(cs.gravity_provenance.iter().cloned());
    let [k2, k3, k4] = [0usize, 1, 2].map(|i| {
        let n = JOINT_NUMBERS[i];
        let f = format!("Self::{}_cylinder_kinematics_of", CYLINDERS[i]);
        Expr::call(&f, &[crate::expr::var(&format!("s{n}")), crate::expr::var(&format!("c{n}"))]).tokens()
    });
    let items = [
        helper(
            "relative_angles",
            &with_notes("sin and cos of the relative angles, what D and C depend on:", &cs.relative),
            &[Vector("q")],
            quote!(Relative),
            cs.relative.body(quote!(Relative::new(#relative_fields))),
        ),
        helper(
            "absolute_angles",
            &with_notes("sin and cos of the absolute angles, what the positions and G depend on:", &cs.absolute),
            &[Vector("q"), rel],
            quote!(Absolute),
            cs.absolute.body(quote!(Absolute::new(#absolute_fields))),
        ),
        helper(
            "links",
            &with_notes("The link vectors in the base frame, m:", &cs.links),
            &[abs],
            quote!(Links),
            cs.links.body(quote!(Links::new(#links_fields))),
        ),
        quote! {
            /// The link vectors at θ.
            #[inline(always)]
            fn links_at(q: &Vector3<f64>) -> Links {
                Self::links(&Self::absolute_angles(q, &Self::relative_angles(q)))
            }
        },
        helper(
            "tip_of",
            &with_notes("x = L(θ) = [x₄, z₄, θ_O4] from the link vectors:", &cs.tip),
            &[Vector("q"), links],
            quote!(Vector3<f64>),
            cs.tip.body(r.tip.tokens()),
        ),
        helper(
            "jacobian_of",
            &["J(θ) of eq. 4 from the link vectors: column k is sign_k·perp(O₄ − O_k) over sign_k.".to_owned()],
            &[links],
            quote!(Matrix3<f64>),
            r.jacobian.tokens(),
        ),
        helper(
            "rates",
            &with_notes("The rates of the link vectors at θ̇:", &cs.rates),
            &[links, Vector("qd")],
            quote!(Rates),
            cs.rates.body(quote!(Rates::new(#rates_fields))),
        ),
        helper(
            "jacobian_derivative_of",
            &["J̇(θ, θ̇) from the rates: column k is −sign_k Σ_{i≥k} ω_i (O_{i+1} − O_i).".to_owned()],
            &[rates],
            quote!(Matrix3<f64>),
            r.jacobian_derivative.tokens(),
        ),
        helper(
            "drift_of",
            &["J̇θ̇ = −Σ ω_i² (O_{i+1} − O_i) from the rates.".to_owned()],
            &[rates],
            quote!(Vector3<f64>),
            r.jacobian_derivative_times_velocity.tokens(),
        ),
        helper("inertia_of", &inertia_doc, &[rel], quote!(Matrix3<f64>), cs.inertia.body(r.inertia.tokens())),
        helper(
            "christoffel_symbols",
            &christoffel_doc,
            &[rel],
            quote!([f64; #n]),
            cs.christoffel.body(quote!([#(#names),*])),
        ),
        helper(
            "coriolis_of",
            &["Cθ̇, N·m: (Cθ̇)_k = Σ_jm c_kjm θ̇_j θ̇_m.".to_owned()],
            &[symbols, Vector("qd")],
            quote!(Vector3<f64>),
            cs.coriolis.body(r.coriolis_vector.tokens()),
        ),
        helper(
            "coriolis_matrix_of",
            &["C(θ, θ̇): C_kj = Σ_m c_kjm θ̇_m.".to_owned()],
            &[symbols, Vector("qd")],
            quote!(Matrix3<f64>),
            cs.coriolis.body(r.coriolis_matrix.tokens()),
        ),
        helper("gravity_of", &gravity_doc, &[abs], quote!(Vector3<f64>), cs.gravity.body(r.gravity.tokens())),
        helper(
            "regressor_of",
            &[
                "Y_B from the sines and cosines: column p is D⁽ᵖ⁾θ̈ + C⁽ᵖ⁾θ̇ + G⁽ᵖ⁾, the terms base parameter p"
                    .to_owned(),
                "multiplies (`trig::parameter_terms`); its numbers are the linkage's geometry alone.".to_owned(),
            ],
            &[rel, abs, Vector("qd"), Vector("qdd")],
            quote!([[f64; #base_count]; 3]),
            y.body.clone(),
        ),
        helper(
            "cylinders_of",
            &["y = f(θ) and dy/dθ from the chain's own sines and cosines of α₂, α₃, α₄.".to_owned()],
            &[rel, abs],
            quote!((Vector3<f64>, Vector3<f64>)),
            quote! {
                let (boom_y, boom_arm) = #k2;
                let (arm_y, arm_arm) = #k3;
                let (bucket_y, bucket_arm) = #k4;
                (Vector3::new(boom_y, arm_y, bucket_y), Vector3::new(boom_arm, arm_arm, bucket_arm))
            },
        ),
    ];
    quote!(#(#items)*)
}

fn per_cylinder(suffix: &str, arg: &str) -> [Expr; 3] {
    [0usize, 1, 2].map(|i| Expr::call(&format!("Self::{}_{suffix}", CYLINDERS[i]), &[Expr::index(arg, i)]))
}

pub fn module(cx: &Context, name: &Ident) -> TokenStream {
    let linkage = LinkageConstants::new(cx);
    let consts = constants::items(cx, &linkage);
    let cs = ChainScope::new(cx, &linkage);
    let r = results(cx, &cs);
    let y = crate::regressor::regressor(cx);
    let helpers = helpers(&cs, &r, &y);
    let base_count = int(y.names.len());
    let base_names = &y.names;
    let base_values = y.values.iter().map(|v| crate::expr::lit(*v));
    let base_doc: Vec<String> =
        y.names.iter().zip(&y.values).zip(&y.units).map(|((n, v), u)| format!("- {n}: `{v:?}` {u}")).collect();
    let (ik, elbow) = inverse_kinematics(cx, &linkage);
    // Grouped by function, the three cylinders' side by side.
    let [boom, arm, bucket] = [0, 1, 2].map(|i| cylinder_functions(cx, i));
    let cylinders = (0..3).map(|k| [&boom[k], &arm[k], &bucket[k]]);
    let [t2, t3, t4] = per_cylinder("joint_angle", "y");
    let doc = [
        format!(" {}", cx.spec.description),
        String::new(),
        format!(" Generated by `excavator::machine!` from the spec `{}`: the kinematics, dynamics and", cx.spec.name),
        " cylinder maps of this machine in closed form, straight-line and allocation-free.".to_owned(),
    ];
    quote! {
        /// The machine's type, its constants and its `Machine` implementation.
        pub mod machine {
            use ::excavator::__private::{
                acos, atan2, closing_angle, cylinder_length, distance_to_range, sin_cos, sqrt, wrap_into, Absolute,
                Links, Rates, Relative,
            };
            use ::excavator::hydraulics::{self, ForceModel};
            use ::excavator::{
                CylinderParameters, HydraulicParameters, KinematicsError, Machine, Terms,
                Matrix3, Parameters, Vector3,
            };

            #(#[doc = #doc])*
            #[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
            pub struct #name;

            impl #name {
                #consts

                #(#(#cylinders)*)*

                /// The dynamics terms, and C and J̇ when `with_matrices`, from one set of sines and
                /// cosines (the trait's `dynamics_terms` and `all_terms`).
                #[inline(always)]
                fn terms_of(q: &Vector3<f64>, qd: &Vector3<f64>, out: &mut Terms, with_matrices: bool) {
                    let r = Self::relative_angles(q);
                    let a = Self::absolute_angles(q, &r);
                    let (l, symbols) = (Self::links(&a), Self::christoffel_symbols(&r));
                    let w = Self::rates(&l, qd);
                    (out.cylinder_positions, out.moment_arms) = Self::cylinders_of(&r, &a);
                    out.inertia = Self::inertia_of(&r);
                    out.coriolis = Self::coriolis_of(&symbols, qd);
                    out.gravity = Self::gravity_of(&a);
                    out.jacobian = Self::jacobian_of(&l);
                    out.tip = Self::tip_of(q, &l);
                    out.jacobian_derivative_times_velocity = Self::drift_of(&w);
                    if with_matrices {
                        out.coriolis_matrix = Self::coriolis_matrix_of(&symbols, qd);
                        out.jacobian_derivative = Self::jacobian_derivative_of(&w);
                    }
                }

                /// F = A₁P₁ − A₂P₂ (eq. 27) of cylinder `cylinder` (0 boom, 1 arm, 2 bucket), N.
                #[inline]
                pub fn ram_force(cylinder: usize, p1: f64, p2: f64) -> f64 {
                    hydraulics::ram_force(&Self::PARAMETERS.cylinders[cylinder], p1, p2)
                }

                /// eq. 28 (corrected, see docs/paper-notes.md) of cylinder `cylinder` (0 boom, 1 arm,
                /// 2 bucket) at y (m), P₁, P₂ (Pa); u (V) selects the flow direction.
                #[inline]
                pub fn force_model(cylinder: usize, y: f64, p1: f64, p2: f64, u: f64) -> ForceModel {
                    hydraulics::force_model(&Self::PARAMETERS.cylinders[cylinder], &Self::PARAMETERS.hydraulics, y, p1, p2, u)
                }

                /// Ṗ₁, Ṗ₂ of eq. 25 (leakage sign corrected) of cylinder `cylinder` (0 boom, 1 arm,
                /// 2 bucket), Pa/s, at y (m), v (m/s), P₁, P₂ (Pa), u (V).
                #[inline]
                pub fn pressure_rates(cylinder: usize, y: f64, v: f64, p1: f64, p2: f64, u: f64) -> (f64, f64) {
                    let c = &Self::PARAMETERS.cylinders[cylinder];
                    hydraulics::pressure_rates(c, &Self::PARAMETERS.hydraulics, y, v, p1, p2, u)
                }

                #elbow

                /// The chain's base parameters, the combinations of the links' inertial parameters
                /// (mass, first moment, inertia about the joint) that joint torques determine, in
                /// the order of [`Self::regressor`]'s columns (docs/conventions.md).
                pub const BASE_PARAMETER_NAMES: [&'static str; #base_count] = [#(#base_names),*];

                /// π_B of the spec (kg, kg·m or kg·m², as each name's parameter):
                #(#[doc = #base_doc])*
                pub const BASE_PARAMETERS: [f64; #base_count] = [#(#base_values),*];

                /// Y_B(θ, θ̇, θ̈), N·m per unit of each base parameter: τ = Y_B·π_B = Dθ̈ + Cθ̇ + G
                /// (eq. 1), linear in the parameters, for identifying them from a machine's logs.
                #[inline]
                pub fn regressor(q: &Vector3<f64>, qd: &Vector3<f64>, qdd: &Vector3<f64>) -> [[f64; #base_count]; 3] {
                    let r = Self::relative_angles(q);
                    Self::regressor_of(&r, &Self::absolute_angles(q, &r), qd, qdd)
                }

                #helpers
            }

            impl Machine for #name {
                fn parameters(&self) -> &Parameters {
                    &Self::PARAMETERS
                }

                /// x = L(θ) = [x₄, z₄, θ_O4]: the tip O₄ = O₁ + R(φ₂)·ARM_PIN + R(φ₂₃)·BUCKET_PIN + R(φ₂₃₄)·TIP.
                #[inline]
                fn tip_pose(&self, q: &Vector3<f64>) -> Vector3<f64> {
                    Self::tip_of(q, &Self::links_at(q))
                }

                /// J(θ) of eq. 4: column k is sign_k·perp(O₄ − O_k) over the bucket's angular rate sign_k.
                #[inline]
                fn jacobian(&self, q: &Vector3<f64>) -> Matrix3<f64> {
                    Self::jacobian_of(&Self::links_at(q))
                }

                /// J̇(θ, θ̇): column k is −sign_k Σ_{i≥k} ω_i (O_{i+1} − O_i).
                #[inline]
                fn jacobian_derivative(&self, q: &Vector3<f64>, qd: &Vector3<f64>) -> Matrix3<f64> {
                    Self::jacobian_derivative_of(&Self::rates(&Self::links_at(q), qd))
                }

                /// J̇θ̇ = −Σ ω_i² (O_{i+1} − O_i), the drift of ẍ = Jθ̈ + J̇θ̇.
                #[inline]
                fn jacobian_derivative_times_velocity(&self, q: &Vector3<f64>, qd: &Vector3<f64>) -> Vector3<f64> {
                    Self::drift_of(&Self::rates(&Self::links_at(q), qd))
                }

                #ik

                /// D(θ) of eq. 1, kg·m².
                #[inline]
                fn inertia_matrix(&self, q: &Vector3<f64>) -> Matrix3<f64> {
                    Self::inertia_of(&Self::relative_angles(q))
                }

                /// C(θ, θ̇) from the Christoffel symbols of D (eq. 11: Ḋ − 2C is skew-symmetric).
                #[inline]
                fn coriolis_matrix(&self, q: &Vector3<f64>, qd: &Vector3<f64>) -> Matrix3<f64> {
                    Self::coriolis_matrix_of(&Self::christoffel_symbols(&Self::relative_angles(q)), qd)
                }

                /// C(θ, θ̇)θ̇, N·m.
                #[inline]
                fn coriolis_vector(&self, q: &Vector3<f64>, qd: &Vector3<f64>) -> Vector3<f64> {
                    Self::coriolis_of(&Self::christoffel_symbols(&Self::relative_angles(q)), qd)
                }

                /// G(θ), N·m.
                #[inline]
                fn gravity_vector(&self, q: &Vector3<f64>) -> Vector3<f64> {
                    Self::gravity_of(&Self::absolute_angles(q, &Self::relative_angles(q)))
                }

                #[inline]
                fn cylinder_positions(&self, q: &Vector3<f64>) -> Vector3<f64> {
                    let r = Self::relative_angles(q);
                    Self::cylinders_of(&r, &Self::absolute_angles(q, &r)).0
                }

                #[inline]
                fn joint_angles(&self, y: &Vector3<f64>) -> Result<Vector3<f64>, KinematicsError> {
                    Ok(Vector3::new(#t2?, #t3?, #t4?))
                }

                #[inline]
                fn moment_arms(&self, q: &Vector3<f64>) -> Vector3<f64> {
                    let r = Self::relative_angles(q);
                    Self::cylinders_of(&r, &Self::absolute_angles(q, &r)).1
                }

                /// y = f(θ) and dy/dθ, each cylinder's trigonometry and pins evaluated once.
                #[inline]
                fn cylinder_terms(&self, q: &Vector3<f64>, out: &mut Terms) {
                    let r = Self::relative_angles(q);
                    (out.cylinder_positions, out.moment_arms) = Self::cylinders_of(&r, &Self::absolute_angles(q, &r));
                }

                /// y, dy/dθ and D from one set of sines and cosines (the axis controllers' terms).
                #[inline]
                fn axis_terms(&self, q: &Vector3<f64>, out: &mut Terms) {
                    let r = Self::relative_angles(q);
                    (out.cylinder_positions, out.moment_arms) = Self::cylinders_of(&r, &Self::absolute_angles(q, &r));
                    out.inertia = Self::inertia_of(&r);
                }

                /// τ = Dθ̈ + Cθ̇ + G (eq. 1), sharing the trigonometry.
                #[inline]
                fn inverse_dynamics(&self, q: &Vector3<f64>, qd: &Vector3<f64>, qdd: &Vector3<f64>) -> Vector3<f64> {
                    let r = Self::relative_angles(q);
                    let coriolis = Self::coriolis_of(&Self::christoffel_symbols(&r), qd);
                    Self::inertia_of(&r) * qdd + coriolis + Self::gravity_of(&Self::absolute_angles(q, &r))
                }

                /// y, dy/dθ, D, Cθ̇, G, J, x and J̇θ̇ from one set of sines and cosines.
                #[inline]
                fn dynamics_terms(&self, q: &Vector3<f64>, qd: &Vector3<f64>, out: &mut Terms) {
                    Self::terms_of(q, qd, out, false);
                }

                /// Every term, C and J̇ besides, from the same sines and cosines.
                #[inline]
                fn all_terms(&self, q: &Vector3<f64>, qd: &Vector3<f64>, out: &mut Terms) {
                    Self::terms_of(q, qd, out, true);
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_helper_names_what_it_does_not_read_with_an_underscore() {
        let names = ["a".to_owned(), "b".to_owned()];
        let code = helper(
            "f",
            &[],
            &[Param::Vector("q"), Param::Bundle("r", "Relative", RELATIVE), Param::Array("ch", &names)],
            quote!(f64),
            quote!(s3 * b),
        )
        .to_string();
        assert!(code.contains("_q : & Vector3 < f64 >"), "{code}");
        assert!(code.contains("let Relative { s3 , .. } = * r ;"), "{code}");
        assert!(code.contains("let [_ , b] = * ch ;"), "{code}");
    }
}
