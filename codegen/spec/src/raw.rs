//! The spec as written: the YAML's structure, deserialized by serde_yaml with
//! `deny_unknown_fields`, and its leaves kept as untyped YAML values.
//!
//! Leaves stay untyped, and every field is optional here, so that a wrong value or a
//! missing field is not a serde error that stops at the first problem but a diagnostic
//! that validation collects with all the others. Only the structure (section names, which
//! fields a section has) is enforced by serde.

use serde::Deserialize;

/// A leaf: a number, a string with a unit, a name, a flag, or a small list of them.
pub type Leaf = serde_yaml::Value;

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawSpec {
    pub machine: Option<RawMachine>,
    pub linkage: Option<RawLinkage>,
    pub cylinders: Option<RawCylinders>,
    pub hydraulics: Option<RawHydraulics>,
    pub controller: Option<RawController>,
    pub can: Option<RawCan>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawMachine {
    pub name: Option<Leaf>,
    pub description: Option<Leaf>,
    pub gravity: Option<Leaf>,
}

/// Either the three bodies written out, or a URDF with the names of its joints.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawLinkage {
    pub boom: Option<RawBody>,
    pub arm: Option<RawBody>,
    pub bucket: Option<RawBody>,
    /// The bucket tip O4, in the bucket frame.
    pub tip: Option<Leaf>,
    /// A URDF file, relative to the YAML file.
    pub urdf: Option<Leaf>,
    pub joints: Option<RawUrdfJoints>,
    /// The URDF link of the bucket tip (child of a fixed joint on the bucket link).
    pub tip_frame: Option<Leaf>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawUrdfJoints {
    pub boom: Option<Leaf>,
    pub arm: Option<Leaf>,
    pub bucket: Option<Leaf>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawBody {
    pub joint: Option<RawJoint>,
    pub mass: Option<Leaf>,
    pub centre_of_mass: Option<Leaf>,
    pub pitch_inertia: Option<Leaf>,
    pub inertia_tensor: Option<Leaf>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawJoint {
    pub origin: Option<Leaf>,
    pub angle_offset: Option<Leaf>,
    pub axis: Option<Leaf>,
    pub lower: Option<Leaf>,
    pub upper: Option<Leaf>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawCylinders {
    pub boom: Option<RawCylinder>,
    pub arm: Option<RawCylinder>,
    pub bucket: Option<RawCylinder>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawCylinder {
    pub base_pin: Option<RawPin>,
    pub rod_pin: Option<RawPin>,
    pub four_bar: Option<RawFourBar>,
    pub bore: Option<Leaf>,
    pub rod_diameter: Option<Leaf>,
    pub stroke: Option<Leaf>,
    pub retracted_length: Option<Leaf>,
    pub hose_volume: Option<Leaf>,
    pub moving_mass: Option<Leaf>,
    pub friction: Option<RawFriction>,
    pub load_pin: Option<Leaf>,
    pub valve: Option<RawValve>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawPin {
    pub link: Option<Leaf>,
    pub at: Option<Leaf>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawFourBar {
    pub h_link_pivot: Option<RawPin>,
    pub h_link_length: Option<Leaf>,
    pub bucket_link_pin: Option<RawPin>,
    pub bucket_link_length: Option<Leaf>,
    pub assembly: Option<Leaf>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawFriction {
    pub coulomb: Option<Leaf>,
    pub viscous: Option<Leaf>,
    pub breakaway: Option<Leaf>,
    pub breakaway_velocity: Option<Leaf>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawHydraulics {
    pub supply_pressure: Option<Leaf>,
    pub tank_pressure: Option<Leaf>,
    pub relief_pressure: Option<Leaf>,
    pub bulk_modulus: Option<Leaf>,
    pub internal_leakage: Option<Leaf>,
    pub valve: Option<RawValve>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawValve {
    pub flow_gain: Option<Leaf>,
    pub rated_flow: Option<Leaf>,
    pub rated_pressure_drop: Option<Leaf>,
    pub rated_voltage: Option<Leaf>,
    pub voltage_range: Option<Leaf>,
    pub spool_time_constant: Option<Leaf>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawController {
    pub sample_time: Option<Leaf>,
    pub impedance: Option<RawImpedance>,
    pub hydraulic: Option<RawHydraulicControl>,
    pub observer: Option<RawObserver>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawImpedance {
    pub mass: Option<Leaf>,
    pub damping: Option<Leaf>,
    pub stiffness: Option<Leaf>,
    pub switching_gain: Option<Leaf>,
    pub tuning_gain_max: Option<Leaf>,
    pub tuning_width: Option<Leaf>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawHydraulicControl {
    pub surface: Option<RawSurface>,
    pub switching_gain: Option<Leaf>,
    pub fuzzy_gain: Option<Leaf>,
    pub boundary_layer: Option<Leaf>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawSurface {
    pub c1: Option<Leaf>,
    pub c2: Option<Leaf>,
    pub poles: Option<Leaf>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawObserver {
    pub l1: Option<Leaf>,
    pub l2: Option<Leaf>,
    pub mu: Option<Leaf>,
    pub gamma_e: Option<Leaf>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawCan {
    pub bitrate: Option<Leaf>,
    pub messages: Option<Vec<RawCanMessage>>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawCanMessage {
    pub name: Option<Leaf>,
    pub id: Option<Leaf>,
    pub extended: Option<Leaf>,
    pub length: Option<Leaf>,
    pub cycle_time: Option<Leaf>,
    pub direction: Option<Leaf>,
    pub signals: Option<Vec<RawSignal>>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawSignal {
    pub name: Option<Leaf>,
    pub carries: Option<Leaf>,
    pub start_bit: Option<Leaf>,
    pub length: Option<Leaf>,
    pub byte_order: Option<Leaf>,
    pub signed: Option<Leaf>,
    pub scale: Option<Leaf>,
    pub offset: Option<Leaf>,
    pub range: Option<Leaf>,
}
