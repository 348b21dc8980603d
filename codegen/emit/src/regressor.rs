//! The regressor of the chain's base parameters (issue 22): Y_B(θ, θ̇, θ̈) with
//! τ = Y_B·π_B = Dθ̈ + Cθ̇ + G, for identifying a machine's masses from its logs on the
//! machine itself. Which combinations of the links' inertial parameters are identifiable is
//! decided here, at build time, by the reference model's rank-revealing selection
//! (`excavator_model::regressor::base_parameters`); each column is the kept parameter's
//! [`trig::ParameterTerms`], straight-line in the chain's sines and cosines.

use proc_macro2::TokenStream;
use quote::quote;

use crate::Context;
use crate::expr::{Expr, linear, var};
use crate::trig::{self, ChainGeometry, TrigPoly};

/// What the generated code needs for the regressor.
pub struct RegressorCode {
    /// The base parameters' names (`boom inertia about the joint (grouped)`), in column order.
    pub names: Vec<String>,
    /// π_B of the spec.
    pub values: Vec<f64>,
    /// The units of each (kg, kg m, kg m^2).
    pub units: Vec<&'static str>,
    /// `[[Y_B row 0], [row 1], [row 2]]`, reading the relative and absolute sines and
    /// cosines, `qd` and `qdd`.
    pub body: TokenStream,
}

pub fn regressor(cx: &Context) -> RegressorCode {
    let base = excavator_model::regressor::base_parameters(&cx.model);
    let pi = base.grouping * cx.model.inertial_parameters();
    let terms = trig::parameter_terms(&ChainGeometry::new(cx.spec));
    let r = base.columns.len();
    // Σ (polynomial × rate) distributed into one linear form: `3.69 * c3 * qdd[0] + …`.
    let entry = |i: usize, p: usize| -> Expr {
        let t = &terms[p];
        let mut parts: Vec<(f64, Expr)> = Vec::new();
        let mut times = |poly: &TrigPoly, factor: f64, rate: Expr| {
            parts.push((factor * poly.constant, rate.clone()));
            for (a, (cos, sin)) in poly.family.names().into_iter().enumerate() {
                parts.push((factor * poly.cos[a], var(cos) * rate.clone()));
                parts.push((factor * poly.sin[a], var(sin) * rate.clone()));
            }
        };
        for j in 0..3 {
            times(&t.inertia[i][j], 1.0, Expr::index("qdd", j));
            // c_ijm = c_imj: each pair once, twice over for j ≠ m.
            for m in j..3 {
                let factor = if j == m { 1.0 } else { 2.0 };
                times(&t.christoffel[i][j][m], factor, Expr::index("qd", j) * Expr::index("qd", m));
            }
        }
        let g = &t.gravity[i];
        for (a, (cos, sin)) in g.family.names().into_iter().enumerate() {
            parts.push((g.cos[a], var(cos)));
            parts.push((g.sin[a], var(sin)));
        }
        linear(g.constant, &parts)
    };
    let rows = (0..3).map(|i| {
        let entries = base.columns.iter().map(|&p| entry(i, p).tokens());
        quote!([#(#entries),*])
    });
    RegressorCode {
        names: (0..r).map(|k| excavator_model::identify::unknown_name(&base, k)).collect(),
        values: pi.iter().take(r).copied().collect(),
        units: base.columns.iter().map(|&p| ["kg", "kg m", "kg m", "kg m^2"][p % 4]).collect(),
        body: quote!([#(#rows),*]),
    }
}
