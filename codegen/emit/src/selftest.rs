//! The generated `#[cfg(test)]` module: one `#[test]` a check, each calling the check of the
//! same name in `excavator_tests::self_tests` (the machine's code against its mathematics,
//! the reference model at a few hundred poses in the joint limits, its hydraulics, CAN codec
//! and controllers against the spec). The generic bodies live there, once; what is the
//! machine's own — its type, its hydraulics functions, its message types, its controllers —
//! is passed in here. It needs `excavator-tests` as a dev-dependency of the generated crate.

use proc_macro2::{Ident, TokenStream};
use quote::quote;

use crate::Context;
use crate::expr::{ident, int};
use crate::names::{message_type, signal_field};

/// The checks that need nothing but the machine and its spec.
const PLAIN: [&str; 6] = [
    "every_function_agrees_with_the_reference_model",
    "inertia_matrix_is_symmetric_positive_definite",
    "d_dot_minus_two_c_is_skew_symmetric",
    "jacobians_match_finite_differences",
    "inverse_maps_invert_the_forward_maps",
    "bad_input_gets_the_reference_models_error",
];

/// One `check_can_message!` a message of the layout.
fn can_checks(cx: &Context) -> TokenStream {
    let lines = cx.spec.can.messages.iter().enumerate().filter_map(|(i, m)| {
        let ty = message_type(&m.name).ok()?;
        let fields = m.signals.iter().map(|s| signal_field(&s.name).ok()).collect::<Option<Vec<_>>>()?;
        let indices = (0..fields.len()).map(int);
        let i = int(i);
        Some(quote!(excavator_tests::check_can_message!(checks, #i, can::#ty { #(#fields: #indices),* });))
    });
    quote!(#(#lines)*)
}

pub fn module(cx: &Context, name: &Ident, spec_path: &str) -> TokenStream {
    let plain = PLAIN.map(ident);
    let can = can_checks(cx);
    let checks = if can.is_empty() { quote!(_checks) } else { quote!(checks) };
    quote! {
        /// The generated code checked against its mathematics, the reference model and the
        /// spec: each test is the check of its name in `excavator_tests::self_tests`.
        #[cfg(test)]
        mod generated_tests {
            use excavator_tests::self_tests::{HydraulicsFunctions, SelfTests};

            use super::{can, #name};

            fn checks() -> SelfTests<#name> {
                SelfTests::new(#name, env!("CARGO_MANIFEST_DIR"), #spec_path)
            }

            #(
                #[test]
                fn #plain() {
                    checks().#plain()
                }
            )*

            #[test]
            fn the_regressor_is_the_dynamics_linear_in_the_base_parameters() {
                checks().regressor_is_the_dynamics_linear_in_the_base_parameters(#name::regressor, &#name::BASE_PARAMETERS)
            }

            #[test]
            fn constants_and_hydraulics_are_the_specs() {
                let hydraulics = HydraulicsFunctions {
                    force_model: #name::force_model,
                    pressure_rates: #name::pressure_rates,
                    ram_force: #name::ram_force,
                };
                checks().constants_and_hydraulics_are_the_specs(&#name::PARAMETERS, hydraulics)
            }

            #[test]
            fn can_messages_round_trip_in_the_specs_bit_layout() {
                let #checks = checks();
                #can
            }

            #[test]
            fn the_controllers_are_the_control_crates_laws_with_the_specs_gains() {
                let mut impedance = super::Controller::new();
                let (mut position, mut hybrid) = (super::PositionController::new(), super::HybridController::new());
                let step = |r: &_, s: &_| [impedance.step(r, s), position.step(r, s), hybrid.step(r, s)];
                checks().the_controllers_are_the_control_crates_laws_with_the_specs_gains(&super::GAINS, step)
            }
        }
    }
}
