//! The paper's controller and its two baselines, instantiated with this machine and its
//! spec's gains: `Controller` (impedance, eqs. 12–23, over the cylinder sliding controllers
//! of eqs. 32–41 and the observers of eqs. 29–31), `PositionController` and
//! `HybridController`, and the gains as a `const`.

use excavator_control::ControllerGains;
use excavator_control::Matrix3;
use excavator_control::impedance::ImpedanceLaw;
use excavator_spec::{Diagnostics, LoadedSpec};
use proc_macro2::{Ident, TokenStream};
use quote::quote;

use crate::Context;
use crate::expr::lit;

fn matrix(m: &Matrix3<f64>) -> TokenStream {
    let entries = (0..3).flat_map(|r| (0..3).map(move |c| lit(m[(r, c)])));
    quote!(::excavator::Matrix3::new(#(#entries),*))
}

fn triple(v: [f64; 3]) -> TokenStream {
    let [a, b, c] = v.map(lit);
    quote!([#a, #b, #c])
}

fn gains(g: &ControllerGains) -> TokenStream {
    let (t, ta) = (lit(g.sample_time), lit(g.axis_sample_time));
    let i = &g.impedance;
    let (mass, damping, stiffness) = (matrix(&i.mass), matrix(&i.damping), matrix(&i.stiffness));
    let (q, kmax, delta) = (triple(i.switching_gain), triple(i.tuning_gain_max), triple(i.tuning_width));
    let h = &g.hydraulic;
    let [c1, c2, rho, ufm, bound] = [h.c1, h.c2, h.switching_gain, h.fuzzy_gain, h.valve_gain_bound].map(lit);
    let layer = match h.boundary_layer {
        Some(phi) => {
            let phi = lit(phi);
            quote!(Some(#phi))
        }
        None => quote!(None),
    };
    let o = &g.observer;
    let [l1, l2, mu, gamma] = [o.l1, o.l2, o.mu, o.gamma_e].map(lit);
    let [wn, zeta] = [g.position.natural_frequency, g.position.damping_ratio].map(lit);
    let y = &g.hybrid;
    let axes = y.force_axes;
    let [contact, release, ki, kv] =
        [y.contact_threshold, y.release_threshold, y.force_integral_gain, y.force_damping].map(lit);
    let tare = match g.weight_tare {
        Some(w) => {
            let [d, lo, hi] = [w.duration, w.bounds.0, w.bounds.1].map(lit);
            quote!(Some(::excavator::WeightTareGains { duration: #d, bounds: (#lo, #hi) }))
        }
        None => quote!(None),
    };
    quote! {
        ::excavator::ControllerGains {
            sample_time: #t,
            axis_sample_time: #ta,
            impedance: ::excavator::ImpedanceGains {
                mass: #mass,
                damping: #damping,
                stiffness: #stiffness,
                switching_gain: #q,
                tuning_gain_max: #kmax,
                tuning_width: #delta,
            },
            hydraulic: ::excavator::HydraulicGains {
                c1: #c1,
                c2: #c2,
                switching_gain: #rho,
                fuzzy_gain: #ufm,
                boundary_layer: #layer,
                valve_gain_bound: #bound,
            },
            observer: ::excavator::ObserverGains { l1: #l1, l2: #l2, mu: #mu, gamma_e: #gamma },
            position: ::excavator::PositionGains { natural_frequency: #wn, damping_ratio: #zeta },
            hybrid: ::excavator::HybridGains {
                force_axes: [#(#axes),*],
                contact_threshold: #contact,
                release_threshold: #release,
                force_integral_gain: #ki,
                force_damping: #kv,
            },
            weight_tare: #tare,
        }
    }
}

/// One controller type: the facade's generated controller of this machine with a law.
fn controller_type(name: &str, machine: &Ident, law: TokenStream, doc: &str) -> TokenStream {
    let name = quote::format_ident!("{name}");
    quote! {
        #[doc = #doc]
        pub type #name = ::excavator::GeneratedController<#machine, #law>;
    }
}

/// The `controller` module, or why the gains cannot make one.
pub fn module(cx: &Context, loaded: &LoadedSpec, machine: &Ident) -> Result<TokenStream, Diagnostics> {
    let g = excavator_model::controller_gains(cx.spec);
    let Some((m_inv, implicit_step)) = ImpedanceLaw::inverses(&g.impedance, g.sample_time) else {
        let message =
            "M_t (or M_t + B_t·T + K_t·T² at the sample time T) is singular: the impedance law cannot be built";
        return Err(loaded.diagnostic("controller.impedance.mass", message).into());
    };
    let gains = gains(&g);
    let (m_inv, implicit_step) = (matrix(&m_inv), matrix(&implicit_step));
    let impedance = controller_type(
        "Controller",
        machine,
        quote!(::excavator::impedance::ImpedanceLaw),
        " The paper's controller for this machine: sliding-mode impedance control of the bucket tip (eqs. 12–23) over one sliding-mode cylinder controller (eqs. 32–41) and one discontinuous observer (eqs. 29–31) per cylinder, with the spec's gains.",
    );
    let position = controller_type(
        "PositionController",
        machine,
        quote!(::excavator::position::PositionLaw),
        " Baseline (a): the pure position controller the paper compares against, over the same cylinder controllers and observers.",
    );
    let hybrid = controller_type(
        "HybridController",
        machine,
        quote!(::excavator::hybrid::HybridLaw),
        " Baseline (b): hybrid position/force control that switches to force control on contact, over the same cylinder controllers and observers.",
    );
    Ok(quote! {
        /// This machine's controllers, with the gains of its spec.
        pub mod controller {
            use super::machine::#machine;

            /// The spec's `controller:` section in SI.
            pub const GAINS: ::excavator::ControllerGains = #gains;
            /// M_t⁻¹ of the target impedance (eq. 12), computed when the spec was compiled.
            pub const M_T_INVERSE: ::excavator::Matrix3<f64> = #m_inv;
            /// (M_t + B_t·T + K_t·T²)⁻¹, the implicit step of the target impedance at the
            /// outer law's sample time T.
            pub const IMPLICIT_STEP_INVERSE: ::excavator::Matrix3<f64> = #implicit_step;

            impl ::excavator::CompiledGains for #machine {
                const GAINS: ::excavator::ControllerGains = GAINS;
                const M_T_INVERSE: ::excavator::Matrix3<f64> = M_T_INVERSE;
                const IMPLICIT_STEP_INVERSE: ::excavator::Matrix3<f64> = IMPLICIT_STEP_INVERSE;
            }

            #impedance
            #position
            #hybrid
        }
    })
}
