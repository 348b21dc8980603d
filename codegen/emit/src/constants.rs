//! The machine's numbers as named constants in SI, and its `Parameters` as a `const`.

use excavator_control::{CylinderParameters, Parameters};
use proc_macro2::TokenStream;
use quote::quote;

use crate::Context;
use crate::expr::{Expr, ident, lit};

/// A named constant of the generated type.
pub struct Named {
    pub name: String,
    pub value: f64,
    pub doc: String,
}

impl Named {
    /// `Self::NAME`, for use in expressions.
    pub fn path(&self) -> Expr {
        Expr::var(&format!("Self::{}", self.name))
    }
}

fn named(name: &str, value: f64, doc: &str) -> Named {
    Named { name: name.to_owned(), value, doc: doc.to_owned() }
}

/// A point of a body, as (x, z) constants.
pub struct NamedPoint {
    pub x: Named,
    pub z: Named,
}

fn point(name: &str, at: [f64; 2], doc: &str) -> NamedPoint {
    NamedPoint {
        x: named(&format!("{name}_X"), at[0], &format!("{doc}: x, m.")),
        z: named(&format!("{name}_Z"), at[1], &format!("{doc}: z, m.")),
    }
}

/// The linkage constants the kinematics refer to by name.
pub struct LinkageConstants {
    /// O₁ in the base frame; O₂ in the boom frame; O₃ in the arm frame; O₄ in the bucket
    /// frame.
    pub boom_foot: NamedPoint,
    pub arm_pin: NamedPoint,
    pub bucket_pin: NamedPoint,
    pub tip: NamedPoint,
    pub other: Vec<Named>,
}

impl LinkageConstants {
    pub fn new(cx: &Context) -> LinkageConstants {
        let l = &cx.spec.linkage;
        let mut other = Vec::new();
        for (k, body) in ["BOOM", "ARM", "BUCKET"].iter().enumerate() {
            let link = &l.links[k];
            let lower = body.to_lowercase();
            other.push(named(&format!("{body}_MASS"), link.mass, &format!("Mass of the {lower}, kg.")));
            other.push(named(
                &format!("{body}_CENTRE_OF_MASS_X"),
                link.centre_of_mass[0],
                &format!("Centre of mass of the {lower} in its frame: x, m."),
            ));
            other.push(named(
                &format!("{body}_CENTRE_OF_MASS_Z"),
                link.centre_of_mass[1],
                &format!("Centre of mass of the {lower} in its frame: z, m."),
            ));
            other.push(named(
                &format!("{body}_PITCH_INERTIA"),
                link.pitch_inertia,
                &format!("Moment of inertia of the {lower} about the pitch axis through its centre of mass, kg·m²."),
            ));
        }
        LinkageConstants {
            boom_foot: point("BOOM_FOOT", l.joints[0].origin, "The boom foot pin O₁ in the base frame"),
            arm_pin: point("ARM_PIN", l.joints[1].origin, "The boom–arm pin O₂ in the boom frame"),
            bucket_pin: point("BUCKET_PIN", l.joints[2].origin, "The arm–bucket pin O₃ in the arm frame"),
            tip: point("TIP", l.tip, "The bucket tip O₄ in the bucket frame"),
            other,
        }
    }

    fn all(&self) -> Vec<&Named> {
        let points = [&self.boom_foot, &self.arm_pin, &self.bucket_pin, &self.tip];
        points.iter().flat_map(|p| [&p.x, &p.z]).chain(self.other.iter()).collect()
    }
}

fn cylinder(c: &CylinderParameters) -> TokenStream {
    // Destructured so that a new field fails to compile here, not in generated code.
    let CylinderParameters {
        head_area,
        annulus_area,
        stroke,
        retracted_length,
        hose_volume,
        moving_mass,
        coulomb_friction,
        viscous_friction,
        breakaway_friction,
        breakaway_velocity,
        load_pin,
        flow_gain,
        voltage_min,
        voltage_max,
        spool_time_constant,
    } = *c;
    let floats = [
        ("head_area", head_area),
        ("annulus_area", annulus_area),
        ("stroke", stroke),
        ("retracted_length", retracted_length),
        ("hose_volume", hose_volume),
        ("moving_mass", moving_mass),
        ("coulomb_friction", coulomb_friction),
        ("viscous_friction", viscous_friction),
        ("breakaway_friction", breakaway_friction),
        ("breakaway_velocity", breakaway_velocity),
        ("flow_gain", flow_gain),
        ("voltage_min", voltage_min),
        ("voltage_max", voltage_max),
        ("spool_time_constant", spool_time_constant),
    ];
    let names = floats.iter().map(|(n, _)| ident(n));
    let values = floats.iter().map(|(_, v)| lit(*v));
    quote!(CylinderParameters { #(#names: #values,)* load_pin: #load_pin })
}

fn triple(v: [f64; 3]) -> TokenStream {
    let [a, b, c] = v.map(lit);
    quote!([#a, #b, #c])
}

/// `PARAMETERS` and the named linkage constants, as items of the machine's `impl`.
pub fn items(cx: &Context, linkage: &LinkageConstants) -> TokenStream {
    let p: Parameters = excavator_model::parameters(cx.spec);
    let (lower, upper) = (triple(p.joint_lower), triple(p.joint_upper));
    let [gx, gz] = p.gravity.map(lit);
    let cylinders = p.cylinders.iter().map(cylinder);
    let h = &p.hydraulics;
    let [supply, tank, relief, beta, leakage] =
        [h.supply_pressure, h.tank_pressure, h.relief_pressure, h.bulk_modulus, h.internal_leakage].map(lit);
    let consts = linkage.all().into_iter().map(|n| {
        let (name, value, doc) = (ident(&n.name), lit(n.value), format!(" {}", n.doc));
        quote!(#[doc = #doc] pub const #name: f64 = #value;)
    });
    let (name, description) = (&cx.spec.name, &cx.spec.description);
    quote! {
        /// The spec's `machine.name`.
        pub const NAME: &'static str = #name;
        /// The spec's `machine.description`.
        pub const DESCRIPTION: &'static str = #description;
        #(#consts)*
        /// Joint limits, gravity, cylinders and hydraulic circuit, in SI (see
        /// `excavator::Parameters` for the units of each field).
        pub const PARAMETERS: Parameters = Parameters {
            joint_lower: #lower,
            joint_upper: #upper,
            gravity: [#gx, #gz],
            cylinders: [#(#cylinders),*],
            hydraulics: HydraulicParameters {
                supply_pressure: #supply,
                tank_pressure: #tank,
                relief_pressure: #relief,
                bulk_modulus: #beta,
                internal_leakage: #leakage,
            },
        };
    }
}
