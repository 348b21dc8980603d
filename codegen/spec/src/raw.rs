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
#[serde(
    deny_unknown_fields,
    expecting = "a machine spec: a mapping with the sections machine, linkage, cylinders, hydraulics, controller and can"
)]
pub struct RawSpec {
    pub machine: Option<RawMachine>,
    pub linkage: Option<RawLinkage>,
    pub cylinders: Option<RawCylinders>,
    pub hydraulics: Option<RawHydraulics>,
    pub controller: Option<RawController>,
    pub can: Option<RawCan>,
    pub datasheet: Option<RawDatasheet>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(
    deny_unknown_fields,
    expecting = "the datasheet section: a mapping with source, tolerance and any of max_digging_reach, max_reach_at_ground, max_digging_depth, max_vertical_wall_depth, max_cutting_height, max_dumping_height, bucket_digging_force and arm_digging_force"
)]
pub struct RawDatasheet {
    pub source: Option<Leaf>,
    pub tolerance: Option<Leaf>,
    pub max_digging_reach: Option<Leaf>,
    pub max_reach_at_ground: Option<Leaf>,
    pub max_digging_depth: Option<Leaf>,
    pub max_vertical_wall_depth: Option<Leaf>,
    pub max_cutting_height: Option<Leaf>,
    pub max_dumping_height: Option<Leaf>,
    pub bucket_digging_force: Option<Leaf>,
    pub arm_digging_force: Option<Leaf>,
}

impl RawDatasheet {
    /// The leaf of each figure's key.
    pub fn figure(&self, f: crate::ir::DatasheetFigure) -> Option<&Leaf> {
        use crate::ir::DatasheetFigure as D;
        match f {
            D::MaxDiggingReach => self.max_digging_reach.as_ref(),
            D::MaxReachAtGround => self.max_reach_at_ground.as_ref(),
            D::MaxDiggingDepth => self.max_digging_depth.as_ref(),
            D::MaxVerticalWallDepth => self.max_vertical_wall_depth.as_ref(),
            D::MaxCuttingHeight => self.max_cutting_height.as_ref(),
            D::MaxDumpingHeight => self.max_dumping_height.as_ref(),
            D::BucketDiggingForce => self.bucket_digging_force.as_ref(),
            D::ArmDiggingForce => self.arm_digging_force.as_ref(),
        }
    }
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields, expecting = "the machine section: a mapping with name, description and gravity")]
pub struct RawMachine {
    pub name: Option<Leaf>,
    pub description: Option<Leaf>,
    pub gravity: Option<Leaf>,
}

/// Either the three bodies written out, or a URDF with the names of its joints.
#[derive(Debug, Default, Deserialize)]
#[serde(
    deny_unknown_fields,
    expecting = "the linkage section: a mapping with boom, arm, bucket and tip, or urdf, joints and tip_frame"
)]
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
    /// The bucket's cutting width b of eq. 2, m (for the soil model).
    pub bucket_width: Option<Leaf>,
    /// The bucket's heaped capacity, m³ (for the payload).
    pub bucket_capacity: Option<Leaf>,
    /// The base frame's height above the ground, m (default 0: the base frame on the ground).
    pub base_height: Option<Leaf>,
    /// With a URDF: joint ranges that replace the URDF's, each `[lower, upper]` or
    /// `from_cylinder`.
    pub limits: Option<RawLimits>,
    /// The stroke kept free at each end when a range comes `from_cylinder`, m.
    pub limit_margin: Option<Leaf>,
    /// With a URDF: mass properties that replace the URDF's inertials.
    pub inertias: Option<RawInertias>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields, expecting = "a mapping from boom, arm and bucket to [lower, upper] or from_cylinder")]
pub struct RawLimits {
    pub boom: Option<Leaf>,
    pub arm: Option<Leaf>,
    pub bucket: Option<Leaf>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields, expecting = "a mapping from boom, arm and bucket to mass properties")]
pub struct RawInertias {
    pub boom: Option<RawInertia>,
    pub arm: Option<RawInertia>,
    pub bucket: Option<RawInertia>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(
    deny_unknown_fields,
    expecting = "mass properties: a mapping with mass, centre_of_mass and pitch_inertia or inertia_tensor"
)]
pub struct RawInertia {
    pub mass: Option<Leaf>,
    pub centre_of_mass: Option<Leaf>,
    pub pitch_inertia: Option<Leaf>,
    pub inertia_tensor: Option<Leaf>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields, expecting = "a mapping naming the URDF joints of boom, arm and bucket")]
pub struct RawUrdfJoints {
    pub boom: Option<Leaf>,
    pub arm: Option<Leaf>,
    pub bucket: Option<Leaf>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(
    deny_unknown_fields,
    expecting = "a body: a mapping with joint, mass, centre_of_mass and pitch_inertia or inertia_tensor"
)]
pub struct RawBody {
    pub joint: Option<RawJoint>,
    pub mass: Option<Leaf>,
    pub centre_of_mass: Option<Leaf>,
    pub pitch_inertia: Option<Leaf>,
    pub inertia_tensor: Option<Leaf>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields, expecting = "a joint: a mapping with origin, axis, lower and upper")]
pub struct RawJoint {
    pub origin: Option<Leaf>,
    pub angle_offset: Option<Leaf>,
    pub axis: Option<Leaf>,
    pub lower: Option<Leaf>,
    pub upper: Option<Leaf>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields, expecting = "the cylinders section: a mapping with boom, arm and bucket")]
pub struct RawCylinders {
    pub boom: Option<RawCylinder>,
    pub arm: Option<RawCylinder>,
    pub bucket: Option<RawCylinder>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields, expecting = "a cylinder: a mapping with its pins, sizes, friction and load_pin")]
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
#[serde(deny_unknown_fields, expecting = "a pin: a mapping with link and at")]
pub struct RawPin {
    pub link: Option<Leaf>,
    pub at: Option<Leaf>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(
    deny_unknown_fields,
    expecting = "a four-bar: a mapping with h_link_pivot, h_link_length, bucket_link_pin, bucket_link_length and assembly"
)]
pub struct RawFourBar {
    pub h_link_pivot: Option<RawPin>,
    pub h_link_length: Option<Leaf>,
    pub bucket_link_pin: Option<RawPin>,
    pub bucket_link_length: Option<Leaf>,
    pub assembly: Option<Leaf>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(
    deny_unknown_fields,
    expecting = "friction: a mapping with coulomb, viscous and optionally breakaway and breakaway_velocity"
)]
pub struct RawFriction {
    pub coulomb: Option<Leaf>,
    pub viscous: Option<Leaf>,
    pub breakaway: Option<Leaf>,
    pub breakaway_velocity: Option<Leaf>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(
    deny_unknown_fields,
    expecting = "the hydraulics section: a mapping with pressures, bulk_modulus, internal_leakage and valve"
)]
pub struct RawHydraulics {
    pub supply_pressure: Option<Leaf>,
    pub tank_pressure: Option<Leaf>,
    pub relief_pressure: Option<Leaf>,
    pub bulk_modulus: Option<Leaf>,
    pub internal_leakage: Option<Leaf>,
    pub valve: Option<RawValve>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields, expecting = "a valve: a mapping with flow_gain or its rating, and voltage_range")]
pub struct RawValve {
    pub flow_gain: Option<Leaf>,
    pub rated_flow: Option<Leaf>,
    pub rated_pressure_drop: Option<Leaf>,
    pub rated_voltage: Option<Leaf>,
    pub voltage_range: Option<Leaf>,
    pub spool_time_constant: Option<Leaf>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(
    deny_unknown_fields,
    expecting = "the controller section: a mapping with sample_time, impedance, hydraulic, observer, position and hybrid (and optionally uncertainty and weight_tare)"
)]
pub struct RawController {
    pub sample_time: Option<Leaf>,
    pub axis_sample_time: Option<Leaf>,
    pub impedance: Option<RawImpedance>,
    pub hydraulic: Option<RawHydraulicControl>,
    pub observer: Option<RawObserver>,
    pub position: Option<RawPositionControl>,
    pub hybrid: Option<RawHybridControl>,
    pub uncertainty: Option<RawUncertainty>,
    pub weight_tare: Option<Leaf>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(
    deny_unknown_fields,
    expecting = "the uncertainty the laws must tolerate: a mapping with valve_gain, bulk_modulus and moving_mass, each [lower, upper] ratios of the machine's value to the spec's"
)]
pub struct RawUncertainty {
    pub valve_gain: Option<Leaf>,
    pub bulk_modulus: Option<Leaf>,
    pub moving_mass: Option<Leaf>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(
    deny_unknown_fields,
    expecting = "the position baseline's gains: a mapping with natural_frequency and damping_ratio"
)]
pub struct RawPositionControl {
    pub natural_frequency: Option<Leaf>,
    pub damping_ratio: Option<Leaf>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(
    deny_unknown_fields,
    expecting = "the hybrid baseline's gains: a mapping with force_axes, contact_threshold, release_threshold, force_integral_gain and force_damping"
)]
pub struct RawHybridControl {
    pub force_axes: Option<Leaf>,
    pub contact_threshold: Option<Leaf>,
    pub release_threshold: Option<Leaf>,
    pub force_integral_gain: Option<Leaf>,
    pub force_damping: Option<Leaf>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(
    deny_unknown_fields,
    expecting = "the impedance gains: a mapping with mass, damping, stiffness, switching_gain, tuning_gain_max and tuning_width"
)]
pub struct RawImpedance {
    pub mass: Option<Leaf>,
    pub damping: Option<Leaf>,
    pub stiffness: Option<Leaf>,
    pub switching_gain: Option<Leaf>,
    pub tuning_gain_max: Option<Leaf>,
    pub tuning_width: Option<Leaf>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(
    deny_unknown_fields,
    expecting = "the hydraulic controller gains: a mapping with surface, switching_gain, fuzzy_gain and boundary_layer"
)]
pub struct RawHydraulicControl {
    pub surface: Option<RawSurface>,
    pub switching_gain: Option<Leaf>,
    pub fuzzy_gain: Option<Leaf>,
    pub boundary_layer: Option<Leaf>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields, expecting = "the sliding surface: a mapping with c1 and c2, or poles")]
pub struct RawSurface {
    pub c1: Option<Leaf>,
    pub c2: Option<Leaf>,
    pub poles: Option<Leaf>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields, expecting = "the observer gains: a mapping with l1, l2, mu and gamma_e")]
pub struct RawObserver {
    pub l1: Option<Leaf>,
    pub l2: Option<Leaf>,
    pub mu: Option<Leaf>,
    pub gamma_e: Option<Leaf>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields, expecting = "the CAN section: a mapping with bitrate and messages")]
pub struct RawCan {
    pub bitrate: Option<Leaf>,
    pub messages: Option<Vec<RawCanMessage>>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(
    deny_unknown_fields,
    expecting = "a CAN message: a mapping with name, id, length, cycle_time, direction and signals"
)]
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
#[serde(
    deny_unknown_fields,
    expecting = "a CAN signal: a mapping with name, carries, start_bit, length, byte_order, signed, scale and range"
)]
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
