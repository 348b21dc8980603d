//! Per cylinder: y = f(θ), dy/dθ and θ = f⁻¹(y) in closed form (the law of cosines for a
//! two-pin cylinder, two circle intersections for the bucket's four-bar), and its eq. 25 and
//! eq. 28 with the machine's constants. The geometry is that of
//! `excavator_model::cylinders` (the same pins, branches and assembly sides), in the frame
//! of the joint's parent body.

use excavator_model::cylinders::MapKind;
use proc_macro2::TokenStream;
use quote::quote;

use crate::Context;
use crate::chain::relative_angle;
use crate::expr::{Expr, add, ident, int, linear, lit, square, sub, var};
use crate::ik::{joint_angle_of, wrapped};

pub const CYLINDERS: [&str; 3] = ["boom", "arm", "bucket"];

/// The intersection of the circles (c1, r1) and (c2, r2) on the `side` (+1 left, −1
/// right) of the line c1 → c2, as `excavator_model::planar::circle_intersection` defines
/// it (the nearest point, and `false`, when the circles do not meet): statements binding
/// `{p}_x`, `{p}_z` and `{p}_meets`. What is known when emitting (both centres, both radii)
/// is folded, in the same order of operations.
fn circle_intersection(
    p: &str,
    (c1x, c1z): (Expr, Expr),
    r1: Expr,
    (c2x, c2z): (Expr, Expr),
    r2: Expr,
    side: f64,
) -> TokenStream {
    let name = |s: &str| format!("{p}_{s}");
    let (along, h2, h, x, z, meets) = ["along", "h2", "h", "x", "z", "meets"].map(|s| ident(&name(s))).into();
    let v = |s: &str| var(&name(s));
    let r_diff = sub(&square(&r1), &square(&r2));
    let h2_value = (square(&r1) - v("along") * v("along")).tokens();
    let (c1x_t, c1z_t) = (c1x.tokens(), c1z.tokens());
    match (c1x.constant(), c1z.constant(), c2x.constant(), c2z.constant()) {
        (Some(ax), Some(az), Some(bx), Some(bz)) => {
            let (dx, dz) = (bx - ax, bz - az);
            let dist = (dx * dx + dz * dz).sqrt();
            if dist == 0.0 {
                return quote!(let (#x, #z, #meets) = (#c1x_t, #c1z_t, false););
            }
            let (ex, ez) = (dx / dist, dz / dist);
            let along_value = (add(&r_diff, &Expr::num(dist * dist)) / Expr::num(2.0 * dist)).tokens();
            let px = linear(ax, &[(ex, v("along")), (-side * ez, v("h"))]).tokens();
            let pz = linear(az, &[(ez, v("along")), (side * ex, v("h"))]).tokens();
            quote! {
                let #along = #along_value;
                let #h2 = #h2_value;
                let #h = if #h2 >= 0.0 { sqrt(#h2) } else { 0.0 };
                let (#x, #z, #meets) = (#px, #pz, #h2 >= 0.0);
            }
        }
        _ => {
            let (dx, dz, dist, ex, ez) = ["dx", "dz", "dist", "ex", "ez"].map(|s| ident(&name(s))).into();
            let (dx_value, dz_value) = (sub(&c2x, &c1x).tokens(), sub(&c2z, &c1z).tokens());
            let dist_value = Expr::call("sqrt", &[v("dx") * v("dx") + v("dz") * v("dz")]).tokens();
            let (ex_value, ez_value) = ((v("dx") / v("dist")).tokens(), (v("dz") / v("dist")).tokens());
            let along_value = (add(&r_diff, &(v("dist") * v("dist"))) / (Expr::num(2.0) * v("dist"))).tokens();
            // c1 + e·along + perp(e)·(side·h), perp(e) = (−e_z, e_x).
            let base_x = add(&c1x, &(v("ex") * v("along")));
            let base_z = add(&c1z, &(v("ez") * v("along")));
            let (px, pz) = if side > 0.0 {
                (base_x - v("ez") * v("h"), base_z + v("ex") * v("h"))
            } else {
                (base_x + v("ez") * v("h"), base_z - v("ex") * v("h"))
            };
            let (px, pz) = (px.tokens(), pz.tokens());
            quote! {
                let (#dx, #dz) = (#dx_value, #dz_value);
                let #dist = #dist_value;
                let (#ex, #ez) = (#ex_value, #ez_value);
                let #along = #along_value;
                let #h2 = #h2_value;
                let #h = if #h2 >= 0.0 { sqrt(#h2) } else { 0.0 };
                let (#x, #z, #meets) = if #dist == 0.0 {
                    (#c1x_t, #c1z_t, false)
                } else {
                    (#px, #pz, #h2 >= 0.0)
                };
            }
        }
    }
}

fn pair(p: [f64; 2]) -> (Expr, Expr) {
    (Expr::num(p[0]), Expr::num(p[1]))
}

/// `a·c − b·s` and `a·s + b·c` for numbers a, b: R(α)(a, b).
fn rotate(a: f64, b: f64) -> (Expr, Expr) {
    (linear(0.0, &[(a, var("c")), (-b, var("s"))]), linear(0.0, &[(a, var("s")), (b, var("c"))]))
}

/// The inherent functions of one cylinder: y = f(θ) and dy/dθ, the same from (sin α, cos α),
/// and θ = f⁻¹(y).
pub fn cylinder_functions(cx: &Context, i: usize) -> [TokenStream; 3] {
    let name = CYLINDERS[i];
    let map = &cx.model.cylinders[i];
    let joint = &cx.spec.linkage.joints[i];
    let cylinder = &cx.spec.cylinders[i];
    let sin_cos_alpha = Expr::call("sin_cos", &[relative_angle(cx, i, var("theta"))]).tokens();
    let length_less_retracted = (var("length") - Expr::num(cylinder.retracted_length)).tokens();
    let retracted = lit(cylinder.retracted_length);
    let stroke = lit(cylinder.stroke);
    let sign = joint.axis_sign;
    let index = int(i);
    let angle = ident(&format!("{name}_joint_angle"));
    let kinematics = ident(&format!("{name}_cylinder_kinematics"));
    let kinematics_of = ident(&format!("{name}_cylinder_kinematics_of"));
    // Each map is a prelude (the pins from sin α and cos α, ending in `length`) and the arm's
    // closing expression, in one function of (sin α, cos α) that the chain's dynamics terms
    // call with their own sines and cosines; y and dy/dθ alone take its halves (the
    // optimiser drops the other).
    let (prelude, arm_tail, inverse_body, what, [how_forward, how_inverse]) = match &map.kind {
        MapKind::TwoPin { u, v, branch } => {
            let (uv_dot, uv_cross) = (u.dot(v), u.x * v.y - u.y * v.x);
            let (a, b) = (u.norm(), v.norm());
            let cosine = ((Expr::num(a * a + b * b) - var("length") * var("length")) / Expr::num(2.0 * a * b)).tokens();
            let angle_shift = Expr::num(u.y.atan2(u.x) - v.y.atan2(v.x));
            let (rvx, rvz) = rotate(v.x, v.y);
            let (dx, dz) = (sub(&rvx, &Expr::num(u.x)).tokens(), sub(&rvz, &Expr::num(u.y)).tokens());
            let rotated = quote! {
                let dx = #dx;
                let dz = #dz;
                let length = sqrt(dx * dx + dz * dz);
            };
            let arm = linear(0.0, &[(uv_dot * sign, var("s")), (uv_cross * sign, var("c"))]);
            let acos = Expr::try_call("closing_angle", &[Expr::index_number(i), var("y"), var("c")]);
            let branch_acos = if *branch > 0.0 { acos } else { -acos };
            let alpha_value = add(&branch_acos, &angle_shift).tokens();
            let theta = wrapped(cx, i, joint_angle_of(cx, i, var("alpha"))).tokens();
            (
                rotated,
                (arm / var("length")).tokens(),
                quote! {
                    let c = #cosine;
                    let alpha = #alpha_value;
                    Ok(#theta)
                },
                "a two-pin cylinder; dy/dθ = sign·(u·v sin α + u×v cos α)/|R(α)v − u|",
                [
                    "(dx, dz) = R(α)·v − u, the pin-to-pin vector (v the pin on the child, u the other, from the joint).",
                    "c = cos φ by the law of cosines: ℓ² = |u|² + |v|² − 2|u||v|cos φ, φ = α + ∠v − ∠u (`closing_angle` is acos c, or the error when |c| > 1).",
                ],
            )
        }
        MapKind::FourBar { g, j, k_child, r_jh, r_hk, side, inverse_side_h, inverse_side_k } => {
            let (gx, gz) = pair([g.x, g.y]);
            let (jx, jz) = pair([j.x, j.y]);
            let (ox, oz) = pair(joint.origin);
            let (r_jh, r_hk, r_ok) = (Expr::num(*r_jh), Expr::num(*r_hk), Expr::num(k_child.norm()));
            let angle_k = Expr::num(k_child.y.atan2(k_child.x));
            let (rkx, rkz) = rotate(k_child.x, k_child.y);
            let (rkx, rkz) = (rkx.tokens(), rkz.tokens());
            let (kx, kz) = (add(&ox, &var("rkx")).tokens(), add(&oz, &var("rkz")).tokens());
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
                let (rkx, rkz) = (#rkx, #rkz);
                let (kx, kz) = (#kx, #kz);
                #h_pin
                let (gh_x, gh_z) = (#ghx, #ghz);
                let length = sqrt(gh_x * gh_x + gh_z * gh_z);
            };
            let (dkx, dkz) = if sign > 0.0 { (-var("rkz"), var("rkx")) } else { (var("rkz"), -var("rkx")) };
            let (dkx, dkz) = (dkx.tokens(), dkz.tokens());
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
            let (okx, okz) = (sub(&var("k_x"), &ox), sub(&var("k_z"), &oz));
            let alpha_value = sub(&Expr::call("atan2", &[okz, okx]), &angle_k).tokens();
            let theta = wrapped(cx, i, joint_angle_of(cx, i, var("alpha"))).tokens();
            (
                pins,
                quote! {{
                    let (dk_x, dk_z) = (#dkx, #dkz);
                    let (hk_x, hk_z) = (h_x - kx, h_z - kz);
                    let (pj_x, pj_z) = (#jhx, #jhz);
                    let along = hk_x * pj_x + hk_z * pj_z;
                    let omega_h = if along == 0.0 { 0.0 } else { (hk_x * dk_x + hk_z * dk_z) / along };
                    (gh_x * pj_x * omega_h + gh_z * pj_z * omega_h) / length
                }},
                quote! {
                    #inverse_h
                    #inverse_k
                    if !(h_meets && k_meets) {
                        return Err(KinematicsError::LinkageCannotClose { cylinder: #index, position: y });
                    }
                    let alpha = #alpha_value;
                    Ok(#theta)
                },
                "the bucket's four-bar; dy/dθ from the rate at which H turns about J",
                [
                    "(rkx, rkz) = K − O = R(α)·K, the bucket-link pin from the bucket joint O; H (`h_x`, `h_z`) where the H-link (about J) meets the bucket link (about K); dy/dθ: K moves along perp(K − O) = (dk_x, dk_z) at dθ, and H turns about J (perp(H − J) = (pj_x, pj_z)) at the rate that keeps |H − K| fixed.",
                    "H from the cylinder length (about G) and the H-link (about J); then K from the bucket link (about H) and the bucket joint (about O).",
                ],
            )
        }
    };
    let doc_kinematics =
        format!(" y = f(θ), m, and dy/dθ, m/rad (its entry of Ã, eq. 1), of the {name} cylinder, θ in rad: {what}.");
    let doc_kinematics_of = [
        format!(
            " [`Self::{kinematics}`] from (sin α, cos α) of the {name} joint's angle α to its parent (shared with the chain):"
        ),
        format!(" {how_forward}"),
    ];
    let doc_angle = [
        format!(" θ = f⁻¹(y) of the {name} cylinder, rad, wrapped into the joint's range:"),
        format!(" {how_inverse}"),
    ];
    [
        quote! {
            #[doc = #doc_kinematics]
            #[inline]
            pub fn #kinematics(theta: f64) -> (f64, f64) {
                let (s, c) = #sin_cos_alpha;
                Self::#kinematics_of(s, c)
            }
        },
        quote! {
            #(#[doc = #doc_kinematics_of])*
            #[inline]
            pub fn #kinematics_of(s: f64, c: f64) -> (f64, f64) {
                #prelude
                (#length_less_retracted, #arm_tail)
            }
        },
        quote! {
            #(#[doc = #doc_angle])*
            #[inline]
            pub fn #angle(y: f64) -> Result<f64, KinematicsError> {
                let length = cylinder_length(#index, y, #stroke, #retracted)?;
                #inverse_body
            }
        },
    ]
}
