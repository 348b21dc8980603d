//! θ = L⁻¹(x) in closed form: the wrist from the bucket orientation, the boom–arm triangle
//! by the law of cosines, both elbow solutions, the one inside the joint limits (the
//! machine's own side first), each angle wrapped into its joint's range. The same
//! conventions as `excavator_model::ik`, with the chain's constants folded.

use excavator_model::ik::elbow_branch;
use proc_macro2::TokenStream;
use quote::quote;

use crate::Context;
use crate::constants::LinkageConstants;
use crate::expr::{Expr, linear, lit, sub, var};

/// `sign_k·(relative − offset_k)`, the joint angle whose relative angle is `relative`.
pub fn joint_angle_of(cx: &Context, k: usize, relative: Expr) -> Expr {
    let j = &cx.spec.linkage.joints[k];
    let shifted = sub(&relative, &Expr::num(j.angle_offset));
    if j.axis_sign > 0.0 { shifted } else { -shifted }
}

/// `wrap_into(θ, lower, upper)` for joint k.
pub fn wrapped(cx: &Context, k: usize, theta: Expr) -> Expr {
    let j = &cx.spec.linkage.joints[k];
    Expr::call("wrap_into", &[theta, Expr::num(j.lower), Expr::num(j.upper)])
}

/// The methods `inverse_kinematics` (of the trait) and `elbow_solution` (private).
pub fn inverse_kinematics(cx: &Context, linkage: &LinkageConstants) -> (TokenStream, TokenStream) {
    let chain = &cx.model.chain;
    let (o1, o2) = (chain.origin[1], chain.origin[2]);
    let (l1, l2) = (o1.norm(), o2.norm());
    let (g1, g2) = (o1.y.atan2(o1.x), o2.y.atan2(o2.x));
    let limits = cx.model.limits();
    let preferred = elbow_branch(chain, 0.5 * (limits.lower[1] + limits.upper[1]));
    let (l1_sq, l2_sq, two_l1_l2) = (Expr::num(l1 * l1), Expr::num(l2 * l2), Expr::num(2.0 * l1 * l2));
    let (min, max) = (lit((l1 - l2).abs()), lit(l1 + l2));
    let g12 = g1 - g2;
    let (sin_g12, cos_g12) = (g12.sin(), g12.cos());
    let tip = Expr::tuple(&<[Expr; 2]>::from(crate::chain::rotated(&linkage.tip, "c_psi", "s_psi"))).tokens();
    let wx = sub(&(Expr::index("x", 0) - var("tip_x")), &Expr::num(linkage.boom_foot.x.value)).tokens();
    let wz = sub(&(Expr::index("x", 1) - var("tip_z")), &Expr::num(linkage.boom_foot.z.value)).tokens();
    let cosine = ((var("r") * var("r") - l1_sq - l2_sq) / two_l1_l2).tokens();
    let vx = linear(o1.x, &[(o2.x, var("c_beta")), (-o2.y, var("s_beta"))]).tokens();
    let vz = linear(o1.y, &[(o2.x, var("s_beta")), (o2.y, var("c_beta"))]).tokens();
    // β = γ₁ − γ₂ ± acos(c), the preferred elbow first (the sign of sin(β + γ₂ − γ₁) at the
    // arm's mid-range angle); sin β and cos β by angle addition.
    let elbow = |branch: f64| {
        let beta = linear(g12, &[(branch, var("elbow"))]);
        let s_beta = linear(0.0, &[(sin_g12, var("c")), (branch * cos_g12, var("sin_elbow"))]);
        let c_beta = linear(0.0, &[(cos_g12, var("c")), (-branch * sin_g12, var("sin_elbow"))]);
        Expr::call("Self::elbow_solution", &[beta, s_beta, c_beta, var("heading"), var("psi")]).tokens()
    };
    let (first, second) = (elbow(preferred), elbow(-preferred));
    let relative = [var("a2"), var("beta"), var("psi") - var("a3")];
    let [q2, q3, q4] = std::array::from_fn(|k| wrapped(cx, k, joint_angle_of(cx, k, relative[k].clone())).tokens());
    let [d2, d3, d4]: [Expr; 3] = std::array::from_fn(|k| {
        let j = &cx.spec.linkage.joints[k];
        Expr::call("distance_to_range", &[var(["q2", "q3", "q4"][k]), Expr::num(j.lower), Expr::num(j.upper)])
    });
    let total_distance = (d2 + d3 + d4).tokens();
    let lowers = cx.spec.linkage.joints.each_ref().map(|j| lit(j.lower));
    let uppers = cx.spec.linkage.joints.each_ref().map(|j| lit(j.upper));
    let [lo2, lo3, lo4] = lowers;
    let [up2, up3, up4] = uppers;
    let ik = quote! {
        /// θ = L⁻¹(x): the wrist (bucket pin O₃) = O₄ − R(θ_O4)·TIP, relative to the boom foot O₁,
        /// is (wx, wz); c = cos(β + γ₂ − γ₁) by the law of cosines in the boom–arm triangle; the
        /// arm angle β = γ₁ − γ₂ ± elbow, on the machine's own side first. Outside the joint
        /// limits on both sides, the error names the joint farthest outside (the last of equals).
        fn inverse_kinematics(&self, x: &Vector3<f64>) -> Result<Vector3<f64>, KinematicsError> {
            if !(x[0].is_finite() && x[1].is_finite() && x[2].is_finite()) {
                return Err(KinematicsError::NotFinite);
            }
            let psi = x[2];
            let (s_psi, c_psi) = sin_cos(psi);
            let (tip_x, tip_z) = #tip;
            let wx = #wx;
            let wz = #wz;
            let r = sqrt(wx * wx + wz * wz);
            let c = #cosine;
            if !(-1.0..=1.0).contains(&c) {
                return Err(KinematicsError::OutOfReach { distance: r, min: #min, max: #max });
            }
            let elbow = acos(c);
            let sin_elbow = sqrt((1.0 - c) * (1.0 + c));
            let heading = atan2(wz, wx);
            let preferred = #first;
            if preferred.1 == 0.0 {
                return Ok(preferred.0);
            }
            let other = #second;
            if other.1 == 0.0 {
                return Ok(other.0);
            }
            let q = if other.1 < preferred.1 { other.0 } else { preferred.0 };
            let (d2, d3, d4) = (
                distance_to_range(q[0], #lo2, #up2),
                distance_to_range(q[1], #lo3, #up3),
                distance_to_range(q[2], #lo4, #up4),
            );
            let (joint, lower, upper) = if d4 >= d3 && d4 >= d2 {
                (2, #lo4, #up4)
            } else if d3 >= d2 {
                (1, #lo3, #up3)
            } else {
                (0, #lo2, #up2)
            };
            Err(KinematicsError::OutsideJointLimits { joint, angle: q[joint], lower, upper })
        }
    };
    let helper = quote! {
        /// One elbow solution of the inverse kinematics for the arm angle β (with its sine
        /// and cosine), the direction `heading` of the wrist from the boom foot and θ_O4:
        /// the joint angles wrapped into their ranges and their total distance outside them;
        /// (vx, vz) = O₃ − O₁ in the boom frame, ARM_PIN + R(β)·BUCKET_PIN.
        #[inline]
        fn elbow_solution(beta: f64, s_beta: f64, c_beta: f64, heading: f64, psi: f64) -> (Vector3<f64>, f64) {
            let vx = #vx;
            let vz = #vz;
            let a2 = heading - atan2(vz, vx);
            let a3 = a2 + beta;
            let q2 = #q2;
            let q3 = #q3;
            let q4 = #q4;
            (Vector3::new(q2, q3, q4), #total_distance)
        }
    };
    (ik, helper)
}
