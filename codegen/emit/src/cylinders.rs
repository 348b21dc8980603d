//! Per cylinder: y = f(θ), dy/dθ and θ = f⁻¹(y) in closed form (the law of cosines for a
//! two-pin cylinder, two circle intersections for the bucket's four-bar), and its eq. 25 and
//! eq. 28 with the machine's constants. The geometry is that of
//! `excavator_model::cylinders` (the same pins, branches and assembly sides), in the frame
//! of the joint's parent body.

use excavator_model::cylinders::MapKind;
use proc_macro2::TokenStream;
use quote::{ToTokens, quote};

use crate::Context;
use crate::chain::relative_angle;
use crate::expr::{Val, add, ident, int, linear, lit, sub};
use crate::ik::{joint_angle_of, wrapped};

pub const CYLINDERS: [&str; 3] = ["boom", "arm", "bucket"];

/// The intersection of the circles (c1, r1) and (c2, r2) on the `side` (+1 left, −1
/// right) of the line c1 → c2, as `excavator_model::planar::circle_intersection` defines
/// it (the nearest point, and `false`, when the circles do not meet): statements binding
/// `{p}_x`, `{p}_z` and `{p}_meets`. What is known when emitting (both centres, both radii)
/// is folded, in the same order of operations.
fn circle_intersection(
    p: &str,
    (c1x, c1z): (Val, Val),
    r1: Val,
    (c2x, c2z): (Val, Val),
    r2: Val,
    side: f64,
) -> TokenStream {
    let v = |s: &str| ident(&format!("{p}_{s}"));
    let (along, h2, h, x, z, meets) = (v("along"), v("h2"), v("h"), v("x"), v("z"), v("meets"));
    let square = |r: &Val| match r {
        Val::Const(c) => Val::Const(c * c),
        Val::Expr(e) => Val::expr(quote!(#e * #e)),
    };
    let r_diff = sub(&square(&r1), &square(&r2));
    let r1_sq = square(&r1).tokens();
    let (c1x_t, c1z_t) = (c1x.tokens(), c1z.tokens());
    match (&c1x, &c1z, &c2x, &c2z) {
        (Val::Const(ax), Val::Const(az), Val::Const(bx), Val::Const(bz)) => {
            let (dx, dz) = (bx - ax, bz - az);
            let dist = (dx * dx + dz * dz).sqrt();
            if dist == 0.0 {
                return quote!(let (#x, #z, #meets) = (#c1x_t, #c1z_t, false););
            }
            let (ex, ez) = (dx / dist, dz / dist);
            let numerator = add(&r_diff, &Val::Const(dist * dist)).tokens();
            let two_dist = lit(2.0 * dist);
            let px = linear(*ax, &[(ex, quote!(#along)), (-side * ez, quote!(#h))]);
            let pz = linear(*az, &[(ez, quote!(#along)), (side * ex, quote!(#h))]);
            quote! {
                let #along = (#numerator) / #two_dist;
                let #h2 = #r1_sq - #along * #along;
                let #h = if #h2 >= 0.0 { sqrt(#h2) } else { 0.0 };
                let (#x, #z, #meets) = (#px, #pz, #h2 >= 0.0);
            }
        }
        _ => {
            let (dx, dz, dist, ex, ez) = (v("dx"), v("dz"), v("dist"), v("ex"), v("ez"));
            let (dx_value, dz_value) = (sub(&c2x, &c1x).tokens(), sub(&c2z, &c1z).tokens());
            // perp(e)·(side·h) = (−e_z, e_x)·(side·h)
            let (off_x, off_z) = if side > 0.0 {
                (quote!(- #ez * #h), quote!(+ #ex * #h))
            } else {
                (quote!(+ #ez * #h), quote!(- #ex * #h))
            };
            let base_x = add(&c1x, &Val::expr(quote!(#ex * #along))).tokens();
            let base_z = add(&c1z, &Val::expr(quote!(#ez * #along))).tokens();
            let numerator = add(&r_diff, &Val::expr(quote!(#dist * #dist))).tokens();
            quote! {
                let (#dx, #dz) = (#dx_value, #dz_value);
                let #dist = sqrt(#dx * #dx + #dz * #dz);
                let (#ex, #ez) = (#dx / #dist, #dz / #dist);
                let #along = (#numerator) / (2.0 * #dist);
                let #h2 = #r1_sq - #along * #along;
                let #h = if #h2 >= 0.0 { sqrt(#h2) } else { 0.0 };
                let (#x, #z, #meets) = if #dist == 0.0 {
                    (#c1x_t, #c1z_t, false)
                } else {
                    (#base_x #off_x, #base_z #off_z, #h2 >= 0.0)
                };
            }
        }
    }
}

fn pair(p: [f64; 2]) -> (Val, Val) {
    (Val::Const(p[0]), Val::Const(p[1]))
}

/// `a·c − b·s` and `a·s + b·c` for numbers a, b: R(α)(a, b).
fn rotate(a: f64, b: f64) -> (TokenStream, TokenStream) {
    (linear(0.0, &[(a, quote!(c)), (-b, quote!(s))]), linear(0.0, &[(a, quote!(s)), (b, quote!(c))]))
}

/// The inherent functions of one cylinder.
pub fn cylinder_functions(cx: &Context, i: usize) -> TokenStream {
    let name = CYLINDERS[i];
    let map = &cx.model.cylinders[i];
    let joint = &cx.spec.linkage.joints[i];
    let cylinder = &cx.spec.cylinders[i];
    let alpha = relative_angle(cx, i, quote!(theta));
    let retracted = lit(cylinder.retracted_length);
    let stroke = lit(cylinder.stroke);
    let sign = joint.axis_sign;
    let index = int(i);
    let position = ident(&format!("{name}_cylinder_position"));
    let moment_arm = ident(&format!("{name}_moment_arm"));
    let angle = ident(&format!("{name}_joint_angle"));
    let kinematics = ident(&format!("{name}_cylinder_kinematics"));
    let kinematics_of = ident(&format!("{name}_cylinder_kinematics_of"));
    // Each map is a prelude (the pins from sin α and cos α, ending in `length`) and the arm's
    // closing expression, in one function of (sin α, cos α) that the chain's dynamics terms
    // call with their own sines and cosines; y and dy/dθ alone take its halves (the
    // optimiser drops the other).
    let (prelude, arm_tail, inverse_body, what) = match &map.kind {
        MapKind::TwoPin { u, v, branch } => {
            let (uv_dot, uv_cross) = (u.dot(v), u.x * v.y - u.y * v.x);
            let (a, b) = (u.norm(), v.norm());
            let (ab_sq, two_ab) = (lit(a * a + b * b), lit(2.0 * a * b));
            let angle_shift = Val::Const(u.y.atan2(u.x) - v.y.atan2(v.x));
            let (rvx, rvz) = rotate(v.x, v.y);
            let (dx, dz) =
                (sub(&Val::expr(rvx), &Val::Const(u.x)).tokens(), sub(&Val::expr(rvz), &Val::Const(u.y)).tokens());
            let rotated = quote! {
                /// The pin-to-pin vector R(α)·v − u (v the pin on the child, u the other,
                /// from the joint).
                let dx = #dx;
                let dz = #dz;
                let length = sqrt(dx * dx + dz * dz);
            };
            let arm = linear(0.0, &[(uv_dot * sign, quote!(s)), (uv_cross * sign, quote!(c))]);
            let branch_acos = Val::expr(if *branch > 0.0 { quote!(acos(c)) } else { quote!(-acos(c)) });
            let alpha_value = add(&branch_acos, &angle_shift).tokens();
            let theta = wrapped(cx, i, joint_angle_of(cx, i, quote!(alpha)));
            (
                rotated,
                quote!((#arm) / length),
                quote! {
                    /// The law of cosines: ℓ² = |u|² + |v|² − 2|u||v|cos φ, φ = α + ∠v − ∠u.
                    let c = (#ab_sq - length * length) / #two_ab;
                    if !(-1.0..=1.0).contains(&c) {
                        return Err(KinematicsError::LinkageCannotClose { cylinder: #index, position: y });
                    }
                    let alpha = #alpha_value;
                    Ok(#theta)
                },
                "a two-pin cylinder; dy/dθ = sign·(u·v sin α + u×v cos α)/|R(α)v − u|",
            )
        }
        MapKind::FourBar { g, j, k_child, r_jh, r_hk, side, inverse_side_h, inverse_side_k } => {
            let (gx, gz) = pair([g.x, g.y]);
            let (jx, jz) = pair([j.x, j.y]);
            let (ox, oz) = pair(joint.origin);
            let (r_jh, r_hk, r_ok) = (Val::Const(*r_jh), Val::Const(*r_hk), Val::Const(k_child.norm()));
            let angle_k = Val::Const(k_child.y.atan2(k_child.x));
            let (rkx, rkz) = rotate(k_child.x, k_child.y);
            let (kx, kz) = (add(&ox, &Val::expr(quote!(rkx))).tokens(), add(&oz, &Val::expr(quote!(rkz))).tokens());
            let var = |name: &str| Val::expr(ident(name).into_token_stream());
            let h_pin = circle_intersection(
                "h",
                (jx.clone(), jz.clone()),
                r_jh.clone(),
                (var("kx"), var("kz")),
                r_hk.clone(),
                *side,
            );
            let (ghx, ghz) = (sub(&var("h_x"), &gx).tokens(), sub(&var("h_z"), &gz).tokens());
            let pins = quote! {
                /// K − O = R(α)·K (the bucket-link pin, from the bucket joint O).
                let (rkx, rkz) = (#rkx, #rkz);
                let (kx, kz) = (#kx, #kz);
                /// H: where the H-link (about J) meets the bucket link (about K).
                #h_pin
                let (gh_x, gh_z) = (#ghx, #ghz);
                let length = sqrt(gh_x * gh_x + gh_z * gh_z);
            };
            let (dkx, dkz) = if sign > 0.0 { (quote!(-rkz), quote!(rkx)) } else { (quote!(rkz), quote!(-rkx)) };
            let (jhx, jhz) = (sub(&jz, &var("h_z")).tokens(), sub(&var("h_x"), &jx).tokens());
            let inverse_h = circle_intersection("h", (gx, gz), var("length"), (jx, jz), r_jh, *inverse_side_h);
            let inverse_k = circle_intersection(
                "k",
                (var("h_x"), var("h_z")),
                r_hk,
                (ox.clone(), oz.clone()),
                r_ok,
                -*inverse_side_k,
            );
            let (okx, okz) = (sub(&var("k_x"), &ox).tokens(), sub(&var("k_z"), &oz).tokens());
            let alpha_value = sub(&Val::expr(quote!(atan2(#okz, #okx))), &angle_k).tokens();
            let theta = wrapped(cx, i, joint_angle_of(cx, i, quote!(alpha)));
            (
                pins,
                quote! {{
                    /// K moves along perp(K − O) at dθ; H turns about J at the rate that keeps
                    /// |H − K| fixed.
                    let (dk_x, dk_z) = (#dkx, #dkz);
                    let (hk_x, hk_z) = (h_x - kx, h_z - kz);
                    /// perp(H − J).
                    let (pj_x, pj_z) = (#jhx, #jhz);
                    let along = hk_x * pj_x + hk_z * pj_z;
                    let omega_h = if along == 0.0 { 0.0 } else { (hk_x * dk_x + hk_z * dk_z) / along };
                    (gh_x * pj_x * omega_h + gh_z * pj_z * omega_h) / length
                }},
                quote! {
                    /// H from the cylinder length (about G) and the H-link (about J); then K
                    /// from the bucket link (about H) and the bucket joint (about O).
                    #inverse_h
                    #inverse_k
                    if !(h_meets && k_meets) {
                        return Err(KinematicsError::LinkageCannotClose { cylinder: #index, position: y });
                    }
                    let alpha = #alpha_value;
                    Ok(#theta)
                },
                "the bucket's four-bar; dy/dθ from the rate at which H turns about J",
            )
        }
    };
    let doc_position = format!(" y = f(θ) of the {name} cylinder, m; θ in rad.");
    let doc_arm = format!(" dy/dθ of the {name} cylinder, m/rad, its entry of Ã (eq. 1): {what}.");
    let doc_kinematics = format!(" y = f(θ), m, and dy/dθ, m/rad, of the {name} cylinder from one prelude; θ in rad.");
    let doc_kinematics_of = format!(
        " [`Self::{kinematics}`] from (sin α, cos α) of the {name} joint's angle α to its parent (shared with the chain)."
    );
    let doc_angle = format!(" θ = f⁻¹(y) of the {name} cylinder, rad, wrapped into the joint's range.");
    let force_model = ident(&format!("{name}_force_model"));
    let pressure_rates = ident(&format!("{name}_pressure_rates"));
    let ram_force = ident(&format!("{name}_ram_force"));
    let doc_force = format!(
        " eq. 28 (corrected, see docs/paper-notes.md) of the {name} cylinder at y (m), P₁, P₂ (Pa); u (V) selects the flow direction."
    );
    let doc_rates = format!(
        " Ṗ₁, Ṗ₂ of eq. 25 (leakage sign corrected) of the {name} cylinder, Pa/s, at y (m), v (m/s), P₁, P₂ (Pa), u (V)."
    );
    let doc_ram = format!(" F = A₁P₁ − A₂P₂ (eq. 27) of the {name} cylinder, N.");
    quote! {
        #[doc = #doc_position]
        #[inline]
        pub fn #position(theta: f64) -> f64 {
            Self::#kinematics(theta).0
        }

        #[doc = #doc_arm]
        #[inline]
        pub fn #moment_arm(theta: f64) -> f64 {
            Self::#kinematics(theta).1
        }

        #[doc = #doc_kinematics]
        #[inline]
        pub fn #kinematics(theta: f64) -> (f64, f64) {
            let (s, c) = sin_cos(#alpha);
            Self::#kinematics_of(s, c)
        }

        #[doc = #doc_kinematics_of]
        #[inline]
        pub fn #kinematics_of(s: f64, c: f64) -> (f64, f64) {
            #prelude
            (length - #retracted, #arm_tail)
        }

        #[doc = #doc_angle]
        #[inline]
        pub fn #angle(y: f64) -> Result<f64, KinematicsError> {
            if !y.is_finite() {
                return Err(KinematicsError::NotFinite);
            }
            if !(0.0..=#stroke).contains(&y) {
                return Err(KinematicsError::OutsideStroke { cylinder: #index, position: y, stroke: #stroke });
            }
            let length = y + #retracted;
            #inverse_body
        }

        #[doc = #doc_ram]
        #[inline]
        pub fn #ram_force(p1: f64, p2: f64) -> f64 {
            hydraulics::ram_force(&Self::PARAMETERS.cylinders[#index], p1, p2)
        }

        #[doc = #doc_force]
        #[inline]
        pub fn #force_model(y: f64, p1: f64, p2: f64, u: f64) -> ForceModel {
            hydraulics::force_model(&Self::PARAMETERS.cylinders[#index], &Self::PARAMETERS.hydraulics, y, p1, p2, u)
        }

        #[doc = #doc_rates]
        #[inline]
        pub fn #pressure_rates(y: f64, v: f64, p1: f64, p2: f64, u: f64) -> (f64, f64) {
            hydraulics::pressure_rates(&Self::PARAMETERS.cylinders[#index], &Self::PARAMETERS.hydraulics, y, v, p1, p2, u)
        }
    }
}
