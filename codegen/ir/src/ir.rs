//! The validated machine description: every number in SI, every reference resolved, every
//! rule of the spec language checked. This is what the reference model, the code emitter
//! and the simulator read.
//!
//! Frames and signs are those of `docs/conventions.md`: the machine is planar in the
//! x–z plane of the base frame (x forward, z up); angles are counterclockwise seen with x
//! to the right and z up (from the machine's left side).

/// A point or vector in a link frame: (x, z) in metres.
pub type Vec2 = [f64; 2];
/// A 3×3 matrix, row-major.
pub type Mat3 = [[f64; 3]; 3];

/// The three actuated joints of the paper (θ2, θ3, θ4), in chain order.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Joint {
    Boom = 0,
    Arm = 1,
    Bucket = 2,
}

impl Joint {
    pub const ALL: [Joint; 3] = [Joint::Boom, Joint::Arm, Joint::Bucket];

    pub fn index(self) -> usize {
        self as usize
    }

    /// The name used in YAML keys: `boom`, `arm`, `bucket`.
    pub fn key(self) -> &'static str {
        match self {
            Joint::Boom => "boom",
            Joint::Arm => "arm",
            Joint::Bucket => "bucket",
        }
    }

    /// The body this joint carries.
    pub fn child(self) -> Body {
        match self {
            Joint::Boom => Body::Boom,
            Joint::Arm => Body::Arm,
            Joint::Bucket => Body::Bucket,
        }
    }

    /// The body this joint is mounted on.
    pub fn parent(self) -> Body {
        match self {
            Joint::Boom => Body::Base,
            Joint::Arm => Body::Boom,
            Joint::Bucket => Body::Arm,
        }
    }
}

/// The four rigid bodies of the planar chain.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Body {
    Base = 0,
    Boom = 1,
    Arm = 2,
    Bucket = 3,
}

impl Body {
    pub const ALL: [Body; 4] = [Body::Base, Body::Boom, Body::Arm, Body::Bucket];

    pub fn index(self) -> usize {
        self as usize
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct MachineSpec {
    /// A Rust identifier (`pc05`): the name of the generated crate and type.
    pub name: String,
    pub description: String,
    /// Gravity (g_x, g_z) in the base frame, m/s².
    pub gravity: Vec2,
    pub linkage: Linkage,
    /// Boom, arm and bucket cylinder, in joint order.
    pub cylinders: [Cylinder; 3],
    pub hydraulics: Hydraulics,
    pub controller: Controller,
    pub can: CanLayout,
    /// The manufacturer's figures the linkage must reproduce, if the spec gives them.
    pub datasheet: Option<Datasheet>,
}

/// `datasheet:`: a machine's published working range and digging forces, which `check`
/// computes from the linkage and compares (issue 19).
#[derive(Clone, Debug, PartialEq)]
pub struct Datasheet {
    /// Where the figures come from (free text).
    pub source: Option<String>,
    /// The largest relative difference accepted, a ratio (0.03 for "3 %").
    pub tolerance: f64,
    /// Each given figure, in SI (m or N).
    pub figures: Vec<(DatasheetFigure, f64)>,
}

/// The figures a `datasheet:` can give, by their keys.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DatasheetFigure {
    MaxDiggingReach,
    MaxReachAtGround,
    MaxDiggingDepth,
    MaxVerticalWallDepth,
    MaxCuttingHeight,
    MaxDumpingHeight,
    BucketDiggingForce,
    ArmDiggingForce,
}

impl DatasheetFigure {
    pub const ALL: [DatasheetFigure; 8] = [
        DatasheetFigure::MaxDiggingReach,
        DatasheetFigure::MaxReachAtGround,
        DatasheetFigure::MaxDiggingDepth,
        DatasheetFigure::MaxVerticalWallDepth,
        DatasheetFigure::MaxCuttingHeight,
        DatasheetFigure::MaxDumpingHeight,
        DatasheetFigure::BucketDiggingForce,
        DatasheetFigure::ArmDiggingForce,
    ];

    /// The key in `datasheet:` (and in `check --format json`).
    pub fn key(self) -> &'static str {
        match self {
            DatasheetFigure::MaxDiggingReach => "max_digging_reach",
            DatasheetFigure::MaxReachAtGround => "max_reach_at_ground",
            DatasheetFigure::MaxDiggingDepth => "max_digging_depth",
            DatasheetFigure::MaxVerticalWallDepth => "max_vertical_wall_depth",
            DatasheetFigure::MaxCuttingHeight => "max_cutting_height",
            DatasheetFigure::MaxDumpingHeight => "max_dumping_height",
            DatasheetFigure::BucketDiggingForce => "bucket_digging_force",
            DatasheetFigure::ArmDiggingForce => "arm_digging_force",
        }
    }

    /// Whether the figure is a force (N); otherwise a length (m).
    pub fn is_force(self) -> bool {
        matches!(self, DatasheetFigure::BucketDiggingForce | DatasheetFigure::ArmDiggingForce)
    }
}

/// Where the linkage came from.
#[derive(Clone, Debug, PartialEq)]
pub enum LinkageSource {
    Yaml,
    /// A URDF file: the path as the YAML wrote it and the path it was read from.
    Urdf {
        written: String,
        path: std::path::PathBuf,
    },
}

#[derive(Clone, Debug, PartialEq)]
pub struct Linkage {
    pub source: LinkageSource,
    /// Body names as pins refer to them: `base`, `boom`, `arm`, `bucket`, or the URDF's
    /// link names.
    pub body_names: [String; 4],
    /// Joint names: `boom`, `arm`, `bucket`, or the URDF's joint names.
    pub joint_names: [String; 3],
    pub joints: [JointGeometry; 3],
    /// Mass properties of the boom, arm and bucket.
    pub links: [LinkInertia; 3],
    /// The bucket tip O4 in the bucket frame, m.
    pub tip: Vec2,
    /// The bucket: its cutting width b (eq. 2) and heaped capacity, when the spec gives
    /// them (the simulator's soil model needs them).
    pub bucket: Option<Bucket>,
    /// The height above the ground of the frame the spec (or its URDF) gives the linkage in,
    /// m. Already applied: the base frame of this IR is on the ground (z = 0), so the boom
    /// foot and the pins on the base are this much higher than written.
    pub base_height: f64,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Bucket {
    /// m.
    pub width: f64,
    /// m³.
    pub capacity: f64,
}

/// A revolute joint about the y axis (normal to the digging plane).
///
/// The child frame sits at `origin` in the parent frame, rotated counterclockwise by
/// `angle_offset + axis_sign · θ`.
#[derive(Clone, Debug, PartialEq)]
pub struct JointGeometry {
    /// m, in the parent frame.
    pub origin: Vec2,
    /// rad.
    pub angle_offset: f64,
    /// +1 when a positive joint angle turns the child counterclockwise, −1 otherwise.
    pub axis_sign: f64,
    /// rad.
    pub lower: f64,
    /// rad.
    pub upper: f64,
}

#[derive(Clone, Debug, PartialEq)]
pub struct LinkInertia {
    /// kg.
    pub mass: f64,
    /// m, in the link frame.
    pub centre_of_mass: Vec2,
    /// Moment of inertia about the pitch (y) axis through the centre of mass, kg·m².
    pub pitch_inertia: f64,
}

/// A pin on one body.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pin {
    pub body: Body,
    /// m, in that body's frame.
    pub at: Vec2,
}

/// Which of the two closures of a four-bar: the side of the line from the H-link pivot J
/// to the bucket-link pin K on which the cylinder rod pin H lies.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Assembly {
    /// H is to the left of J→K (counterclockwise).
    Left,
    /// H is to the right of J→K (clockwise).
    Right,
}

/// How a cylinder's length follows its joint.
#[derive(Clone, Debug, PartialEq)]
pub enum CylinderLinkage {
    /// Base pin on one of the joint's two bodies, rod pin on the other: the pin-to-pin
    /// length follows from the law of cosines.
    TwoPin { base: Pin, rod: Pin },
    /// The usual bucket linkage: the cylinder runs from `base` (on the parent body) to the
    /// pin H where the H-link (pivoting at J on the parent) meets the bucket link (pinned
    /// at K on the child).
    FourBar(FourBar),
}

#[derive(Clone, Debug, PartialEq)]
pub struct FourBar {
    pub base: Pin,
    /// J, on the joint's parent body.
    pub h_link_pivot: Pin,
    /// |JH|, m.
    pub h_link_length: f64,
    /// K, on the joint's child body.
    pub bucket_link_pin: Pin,
    /// |HK|, m.
    pub bucket_link_length: f64,
    pub assembly: Assembly,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Cylinder {
    pub joint: Joint,
    pub linkage: CylinderLinkage,
    /// Piston diameter, m.
    pub bore: f64,
    /// m.
    pub rod_diameter: f64,
    /// Full stroke L of eq. 25, m.
    pub stroke: f64,
    /// Pin-to-pin length at y = 0, m.
    pub retracted_length: f64,
    /// V_h of eq. 25 (each chamber), m³.
    pub hose_volume: f64,
    /// Equivalent moving mass M of eq. 25, kg.
    pub moving_mass: f64,
    pub friction: Friction,
    /// Whether a load pin at the rod eye measures the ram force (paper §4.1).
    pub load_pin: bool,
    pub valve: Valve,
}

impl Cylinder {
    /// A₁, the piston (head-side) area, m².
    pub fn head_area(&self) -> f64 {
        std::f64::consts::FRAC_PI_4 * self.bore * self.bore
    }

    /// A₂, the rod-side annulus area, m² (not the rod's own area; see paper-notes).
    pub fn annulus_area(&self) -> f64 {
        std::f64::consts::FRAC_PI_4 * (self.bore * self.bore - self.rod_diameter * self.rod_diameter)
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct Friction {
    /// N.
    pub coulomb: f64,
    /// N·s/m.
    pub viscous: f64,
    /// Static (breakaway) friction, N; at least the Coulomb level.
    pub breakaway: f64,
    /// Velocity scale of the Stribeck drop from breakaway to Coulomb friction, m/s.
    pub breakaway_velocity: f64,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Valve {
    /// K of eq. 25, m³/(s·V·√Pa).
    pub flow_gain: f64,
    /// V.
    pub voltage_min: f64,
    /// V.
    pub voltage_max: f64,
    /// First-order spool lag, s; `None` for the paper's x_v = K_v u_v.
    pub spool_time_constant: Option<f64>,
    /// The datasheet rating K was derived from, when the spec gave one.
    pub rating: Option<ValveRating>,
}

#[derive(Clone, Debug, PartialEq)]
pub struct ValveRating {
    /// m³/s.
    pub flow: f64,
    /// Pressure drop per land, Pa.
    pub pressure_drop: f64,
    /// V.
    pub voltage: f64,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Hydraulics {
    /// P_S, Pa.
    pub supply_pressure: f64,
    /// Pa (the paper takes 0).
    pub tank_pressure: f64,
    /// Pa; chamber pressures are held below it.
    pub relief_pressure: f64,
    /// β_e, Pa.
    pub bulk_modulus: f64,
    /// C_ip, m³/(s·Pa).
    pub internal_leakage: f64,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Controller {
    /// The outer law's sample time (the paper's PC), s.
    pub sample_time: f64,
    /// The observers' and cylinder controllers' sample time (the paper's digital axis
    /// controllers), s; `sample_time` is a whole multiple of it.
    pub axis_sample_time: f64,
    pub impedance: ImpedanceGains,
    pub hydraulic: HydraulicGains,
    pub observer: ObserverGains,
    pub position: PositionGains,
    pub hybrid: HybridGains,
    pub uncertainty: Uncertainty,
    /// How long after a reset the bucket hangs free so that the arm's weight can be
    /// calibrated against the spec's within `uncertainty.moving_mass`, s; `None`: no tare
    /// (paper-notes, "eq. 7: the weight tare").
    pub weight_tare: Option<f64>,
}

/// `controller.uncertainty`: how far the machine may differ from its spec, each bound a
/// ratio plant/spec [lower, upper], and what the laws must tolerate (issue 25). The cylinder
/// loops are designed for the upper valve-gain bound and checked at every corner of the box.
/// Friction is not in the box: the margins are computed without it, the worst case, since
/// friction only adds damping.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Uncertainty {
    /// K_v (eq. 24) of the machine over the spec's, the valves' flow gain.
    pub valve_gain: (f64, f64),
    /// β_e (eq. 25) of the machine over the spec's.
    pub bulk_modulus: (f64, f64),
    /// The reflected moving mass M (eq. 25) over the model's.
    pub moving_mass: (f64, f64),
}

impl Uncertainty {
    /// The box when a spec declares none: the ranges of the parameter notes (§1.2: the
    /// valve flow constant 0.9e-8 to 3.6e-8 about 1.8e-8, β_e 0.7 to 1.4 GPa about 1.0,
    /// the moving masses about ±30 % of their placeholders).
    pub const DEFAULT: Uncertainty =
        Uncertainty { valve_gain: (0.5, 2.0), bulk_modulus: (0.7, 1.4), moving_mass: (0.7, 1.3) };

    /// The box's corners, (valve gain, bulk modulus, moving mass).
    pub fn corners(&self) -> [(f64, f64, f64); 8] {
        let (g, b, m) = (self.valve_gain, self.bulk_modulus, self.moving_mass);
        let mut out = [(0.0, 0.0, 0.0); 8];
        for (i, c) in out.iter_mut().enumerate() {
            let pick = |bit: usize, (lo, hi): (f64, f64)| if i & bit == 0 { lo } else { hi };
            *c = (pick(1, g), pick(2, b), pick(4, m));
        }
        out
    }
}

/// Baseline (a), the "pure position controller": joint-space computed-torque PD with
/// K_p = ω², K_d = 2ζω.
#[derive(Clone, Debug, PartialEq)]
pub struct PositionGains {
    /// ω, rad/s.
    pub natural_frequency: f64,
    /// ζ.
    pub damping_ratio: f64,
}

/// Baseline (b), hybrid position/force control.
#[derive(Clone, Debug, PartialEq)]
pub struct HybridGains {
    /// The Cartesian axes (x4, z4, θ_O4) that switch to force control on contact.
    pub force_axes: [bool; 3],
    /// N.
    pub contact_threshold: f64,
    /// N; below the contact threshold (hysteresis).
    pub release_threshold: f64,
    /// 1/s.
    pub force_integral_gain: f64,
    /// N·s/m.
    pub force_damping: f64,
}

/// Φ of eqs. 40–41.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum BoundaryLayer {
    /// Set each sample from the valve gain so that the switching terms remove S within one
    /// sample (paper-notes on eqs. 40–41).
    Sampled,
    /// A fixed width in the units of S, m/s².
    Fixed(f64),
}

/// Section 3 of the paper: target impedance (eq. 12) and the sliding controller's gains
/// (eqs. 20–23). Axes are (x4, z4, θ_O4).
#[derive(Clone, Debug, PartialEq)]
pub struct ImpedanceGains {
    /// M_t: kg, kg, kg·m².
    pub mass: Mat3,
    /// B_t: N·s/m, N·s/m, N·m·s/rad.
    pub damping: Mat3,
    /// K_t: N/m, N/m, N·m/rad.
    pub stiffness: Mat3,
    /// Q = diag(Q_i) of eq. 20: N, N, N·m.
    pub switching_gain: [f64; 3],
    /// K_i,max of eq. 23: N·s/m, N·s/m, N·m·s/rad.
    pub tuning_gain_max: [f64; 3],
    /// δ_i of eq. 23, in the units of s_i: m/s, m/s, rad/s.
    pub tuning_width: [f64; 3],
}

/// Section 4.3: the electrohydraulic sliding controller, one per cylinder.
///
/// The surface is the mass-normalised S = e₃/M + c₂e₂ + c₁e₁ (paper-notes, eq. 37), so
/// c₁ = ω², c₂ = 2ζω hold whatever the cylinder's mass.
#[derive(Clone, Debug, PartialEq)]
pub struct HydraulicGains {
    /// 1/s².
    pub c1: f64,
    /// 1/s.
    pub c2: f64,
    /// ρ_sw of eq. 40, V.
    pub switching_gain: f64,
    /// u_fm of eq. 41, V.
    pub fuzzy_gain: f64,
    /// Φ, the boundary layer of eqs. 40–41.
    pub boundary_layer: BoundaryLayer,
}

impl HydraulicGains {
    /// Roots of s² + c₂s + c₁ = 0 (eq. 37, corrected).
    pub fn surface_poles(&self) -> [Complex; 2] {
        quadratic_roots(self.c2, self.c1)
    }
}

/// Section 4.2: the discontinuous observer, one per cylinder.
#[derive(Clone, Debug, PartialEq)]
pub struct ObserverGains {
    /// l₁ of eq. 30, 1/s.
    pub l1: f64,
    /// l₂ of eq. 30, 1/s².
    pub l2: f64,
    /// μ of eq. 31, m/s.
    pub mu: f64,
    /// γ_e of eq. 31, m.
    pub gamma_e: f64,
}

impl ObserverGains {
    /// Roots of s² − l₁s + l₂ = 0 (eq. 30).
    pub fn poles(&self) -> [Complex; 2] {
        quadratic_roots(-self.l1, self.l2)
    }
}

/// A complex number, for poles.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Complex {
    pub re: f64,
    pub im: f64,
}

impl std::fmt::Display for Complex {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let n = crate::fmt::number;
        if self.im == 0.0 {
            write!(f, "{}", n(self.re))
        } else if self.im > 0.0 {
            write!(f, "{}+{}j", n(self.re), n(self.im))
        } else {
            write!(f, "{}-{}j", n(self.re), n(-self.im))
        }
    }
}

/// `x` rounded to four significant digits, for the values `excavator new` writes into a
/// spec. Messages and summaries print numbers with [`crate::fmt`] instead, which never
/// prints the long tails (`0.33330000000000004`) a rounded double can still have.
pub fn round_sig(x: f64) -> f64 {
    if x == 0.0 || !x.is_finite() {
        return x;
    }
    let digits = 4 - 1 - x.abs().log10().floor() as i32;
    let scale = 10f64.powi(digits);
    if !scale.is_finite() {
        // A subnormal x: 10^digits overflows (and x·scale / scale would be NaN).
        return crate::fmt::significant(x, 4).parse().unwrap_or(x);
    }
    (x * scale).round() / scale
}

/// Roots of s² + b s + c = 0.
pub fn quadratic_roots(b: f64, c: f64) -> [Complex; 2] {
    let disc = b * b - 4.0 * c;
    if disc >= 0.0 {
        let r = disc.sqrt();
        // The numerically stable pair.
        let q = -0.5 * (b + b.signum() * r);
        let (r1, r2) = if q == 0.0 { (0.0, -b) } else { (q, c / q) };
        let (lo, hi) = if r1 < r2 { (r1, r2) } else { (r2, r1) };
        [Complex { re: hi, im: 0.0 }, Complex { re: lo, im: 0.0 }]
    } else {
        let re = -0.5 * b;
        let im = 0.5 * (-disc).sqrt();
        [Complex { re, im }, Complex { re, im: -im }]
    }
}

/// The CAN layout: every sensor and command message on the machine's bus.
#[derive(Clone, Debug, PartialEq)]
pub struct CanLayout {
    /// bit/s.
    pub bitrate: f64,
    pub messages: Vec<CanMessage>,
}

impl CanLayout {
    /// Whether any signal carries `kind`.
    pub fn carries(&self, kind: SignalKind) -> bool {
        self.messages.iter().any(|m| m.signals.iter().any(|s| s.kind == kind))
    }

    /// Where the cylinder loops run: set-points on the bus mean on the machine.
    pub fn axis_loops(&self) -> AxisLoops {
        let setpoints = self.messages.iter().flat_map(|m| &m.signals).any(|s| {
            matches!(s.kind, SignalKind::PositionSetpoint(_) | SignalKind::ForceSetpoint(_) | SignalKind::AxisEnable)
        });
        if setpoints { AxisLoops::OnTheMachine } else { AxisLoops::OnThePc }
    }
}

/// Who sends a message.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Direction {
    /// The machine's axis controllers and sensors → the controller.
    Sensor,
    /// The controller → the machine.
    Command,
}

#[derive(Clone, Debug, PartialEq)]
pub struct CanMessage {
    pub name: String,
    pub id: u32,
    pub extended: bool,
    /// Data length in bytes, 0–8.
    pub length: u8,
    /// s.
    pub cycle_time: f64,
    pub direction: Direction,
    pub signals: Vec<Signal>,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ByteOrder {
    /// Intel: the start bit is the least significant bit (DBC `@1`).
    LittleEndian,
    /// Motorola: the start bit is the most significant bit, sawtooth numbering (DBC `@0`).
    BigEndian,
}

/// What a signal carries, in SI.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum SignalKind {
    /// θ of a joint, rad.
    JointAngle(Joint),
    /// F of eq. 27, N: from a load pin where there is one. Sent by axis controllers that
    /// close the cylinder loops on the machine, it is their measured force (load pin or
    /// A₁P₁ − A₂P₂) averaged over the controller sample.
    RamForce(Joint),
    /// P₁, Pa.
    HeadPressure(Joint),
    /// P₂, Pa.
    RodPressure(Joint),
    /// Spool position as a fraction of full opening, −1…1.
    SpoolPosition(Joint),
    /// u_v, V (a command).
    ValveVoltage(Joint),
    /// P_S, Pa.
    SupplyPressure,
    /// Emergency stop: nonzero = stop.
    EmergencyStop,
    /// v̂ of the axis controller's observer (eqs. 29–31), m/s.
    PistonVelocity(Joint),
    /// The set-points the PC sends to axis controllers that close the cylinder loops on the
    /// machine: y_r (m), v_r (m/s), v̇_r (m/s²), F_r (N).
    PositionSetpoint(Joint),
    VelocitySetpoint(Joint),
    AccelerationSetpoint(Joint),
    ForceSetpoint(Joint),
    /// Whether the axis controllers may drive the valves (nonzero = enabled); the PC's
    /// watchdog clears it to put the machine in its safe state.
    AxisEnable,
}

/// Where the cylinder loops (observers and cylinder controllers, eqs. 29–41) run, as the
/// CAN layout implies.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum AxisLoops {
    /// On the machine's axis controllers: the PC sends set-points (the paper's §5.1).
    OnTheMachine,
    /// On the PC: it sends valve voltages.
    OnThePc,
}

impl SignalKind {
    /// The name used in the spec (`joint_angle.boom`).
    pub fn spec_name(self) -> String {
        let (q, j) = match self {
            SignalKind::JointAngle(j) => ("joint_angle", Some(j)),
            SignalKind::RamForce(j) => ("ram_force", Some(j)),
            SignalKind::HeadPressure(j) => ("head_pressure", Some(j)),
            SignalKind::RodPressure(j) => ("rod_pressure", Some(j)),
            SignalKind::SpoolPosition(j) => ("spool_position", Some(j)),
            SignalKind::ValveVoltage(j) => ("valve_voltage", Some(j)),
            SignalKind::SupplyPressure => ("supply_pressure", None),
            SignalKind::EmergencyStop => ("emergency_stop", None),
            SignalKind::PistonVelocity(j) => ("piston_velocity", Some(j)),
            SignalKind::PositionSetpoint(j) => ("position_setpoint", Some(j)),
            SignalKind::VelocitySetpoint(j) => ("velocity_setpoint", Some(j)),
            SignalKind::AccelerationSetpoint(j) => ("acceleration_setpoint", Some(j)),
            SignalKind::ForceSetpoint(j) => ("force_setpoint", Some(j)),
            SignalKind::AxisEnable => ("axis_enable", None),
        };
        match j {
            Some(j) => format!("{q}.{}", j.key()),
            None => q.to_owned(),
        }
    }

    /// The SI unit of the physical value, as a DBC unit string.
    pub fn unit(self) -> &'static str {
        match self {
            SignalKind::JointAngle(_) => "rad",
            SignalKind::RamForce(_) => "N",
            SignalKind::HeadPressure(_) | SignalKind::RodPressure(_) | SignalKind::SupplyPressure => "Pa",
            SignalKind::SpoolPosition(_) | SignalKind::EmergencyStop | SignalKind::AxisEnable => "",
            SignalKind::ValveVoltage(_) => "V",
            SignalKind::PistonVelocity(_) | SignalKind::VelocitySetpoint(_) => "m/s",
            SignalKind::PositionSetpoint(_) => "m",
            SignalKind::AccelerationSetpoint(_) => "m/s^2",
            SignalKind::ForceSetpoint(_) => "N",
        }
    }

    /// Which way it travels.
    pub fn direction(self) -> Direction {
        match self {
            SignalKind::ValveVoltage(_)
            | SignalKind::PositionSetpoint(_)
            | SignalKind::VelocitySetpoint(_)
            | SignalKind::AccelerationSetpoint(_)
            | SignalKind::ForceSetpoint(_)
            | SignalKind::AxisEnable => Direction::Command,
            _ => Direction::Sensor,
        }
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct Signal {
    pub name: String,
    pub kind: SignalKind,
    pub start_bit: u16,
    /// Bits, 1–64.
    pub length: u16,
    pub byte_order: ByteOrder,
    pub signed: bool,
    /// SI value of one raw count.
    pub scale: f64,
    /// SI value of raw 0.
    pub offset: f64,
    /// Declared physical range, SI.
    pub min: f64,
    pub max: f64,
}

#[cfg(test)]
mod tests {
    use super::{Complex, round_sig};

    #[test]
    fn round_sig_of_a_subnormal_is_a_number() {
        assert_eq!(round_sig(1234.5678), 1235.0);
        // 10^327 overflows: without care, x·∞/∞ is NaN.
        assert_eq!(round_sig(5e-324), 5e-324);
        assert_eq!(round_sig(1.23456e-310), 1.235e-310);
    }

    #[test]
    fn poles_print_four_digits() {
        assert_eq!(Complex { re: -35.0, im: 35.714_285_714_285_715 }.to_string(), "-35+35.71j");
        assert_eq!(Complex { re: -1.0 / 3.0, im: -2e-9 }.to_string(), "-0.3333-2e-9j");
        assert_eq!(Complex { re: -1e-20, im: 0.0 }.to_string(), "-1e-20");
    }
}
