//! Plausibility ranges: the span within which each physical quantity of a spec lies for any
//! real excavator, each with where it comes from. A value outside is refused with its
//! position — the 70 m bore of a bare `bore: 70`, the 1 s controller sample, the leakage of
//! 1 m³/(s·Pa), the bulk modulus of 1e300 Pa, the e-stop message every 1e300 s — so that a
//! slip of a unit or a digit never reaches the model, the generated code or the bus.
//!
//! How the ranges are made. The sources (the parameter notes,
//! `../shared/reference/excavator-parameters.md`, "notes §", and the field data,
//! `../shared/reference/field-data.md`, "field §") span machines of 1.5 t (the PC05, notes
//! §1.1) to 35 t (the PC300LC-8, field §1.1). The ranges cover a tenth of the smallest to 30
//! times the largest, 0.15 t to about 1000 t (the largest mining excavators are ~800 t), by
//! geometric similarity as `excavator new` and the zoo scale machines: lengths × λ (λ from
//! 0.46 to 3.1 about the end machines), masses and forces × λ³, inertias × λ⁵, pressures
//! unchanged, flows × λ^2.5. Each range is the extreme sourced value so scaled, rounded
//! outwards; the controller's gains, which are tuning and not measured, get the paper's
//! value × 1e-4 to × 1e4. `docs/conventions.md` ("Plausible ranges") has the table; a test
//! keeps it equal to this file.

use crate::units::Dimension;

/// Where a quantity plausibly lies, SI, and how messages and the table print it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Range {
    /// What it is, in the field's words: "a cylinder bore".
    pub what: &'static str,
    pub dimension: Dimension,
    pub min: f64,
    pub max: f64,
    /// The unit it is printed in, and that unit in SI.
    pub unit: &'static str,
    pub per_unit: f64,
    /// Where the range comes from.
    pub source: &'static str,
}

impl Range {
    pub fn contains(&self, x: f64) -> bool {
        (self.min..=self.max).contains(&x)
    }

    /// `x` in the range's unit: `70 m`, `1e291 GPa` (scientific beyond 1e7, never 300 digits).
    pub fn show(&self, x: f64) -> String {
        with_unit(crate::fmt::number(x / self.per_unit), self.unit)
    }

    /// The range as messages print it: `10 mm to 1.5 m`.
    pub fn span(&self) -> String {
        format!("{} to {}", self.show(self.min), self.show(self.max))
    }
}

fn with_unit(number: String, unit: &str) -> String {
    if unit.is_empty() { number } else { format!("{number} {unit}") }
}

use Dimension as D;

const fn range(
    what: &'static str,
    dimension: Dimension,
    min: f64,
    max: f64,
    unit: &'static str,
    per_unit: f64,
    source: &'static str,
) -> Range {
    Range { what, dimension, min, max, unit, per_unit, source }
}

// The linkage.

/// Every point of a body (joint origins, pins, centres of mass, the tip), each coordinate.
pub const COORDINATE: Range = range(
    "a coordinate of a point on a body",
    D::LENGTH,
    -40.0,
    40.0,
    "m",
    1.0,
    "the PC300LC-8's 11.9 m digging reach (field §1.1) × 3.1",
);
pub const LINK_MASS: Range = range(
    "the mass of a link",
    D::MASS,
    1.0,
    3e5,
    "kg",
    1.0,
    "PC05 surrogate bucket 38.6 kg (notes §1.3) × 0.1; MathWorks boom 7226.5 kg (notes §3.2) × 30",
);
pub const PITCH_INERTIA: Range = range(
    "a link's moment of inertia",
    D::INERTIA,
    1e-9,
    1e7,
    "kg m^2",
    1.0,
    "MathWorks boom 22079 kg m² (notes §3.2) × 30^(5/3); below, the placeholder rule I_yy ≥ 1e-4 m ℓ² (URDF placeholders above) is the bound",
);
pub const JOINT_ANGLE: Range = range(
    "a joint angle",
    D::ANGLE,
    -4.0 * std::f64::consts::PI,
    4.0 * std::f64::consts::PI,
    "deg",
    std::f64::consts::PI / 180.0,
    "a range spans at most a turn (docs/conventions.md), placed within a turn of the zero angle",
);
pub const BASE_HEIGHT: Range = range(
    "the base frame's height above the ground",
    D::LENGTH,
    -10.0,
    10.0,
    "m",
    1.0,
    "EST: the boom foot of the largest mining excavators stands about 5 m above the ground",
);
pub const LIMIT_MARGIN: Range = range(
    "the stroke kept free at each end",
    D::LENGTH,
    0.0,
    1.0,
    "m",
    1.0,
    "the built-in machines keep 5 mm (notes §2.1 ranges); 1 m is a tenth of the longest stroke",
);
pub const BUCKET_WIDTH: Range = range(
    "a bucket's cutting width",
    D::LENGTH,
    0.05,
    10.0,
    "m",
    1.0,
    "PC05 0.30-0.35 m (notes §6.1) × 0.46; Cat 330 bucket tip radius 1.66 m (field §1.2) × 3.1, doubled",
);
pub const BUCKET_CAPACITY: Range = range(
    "a bucket's heaped capacity",
    D::VOLUME,
    1e-3,
    100.0,
    "m^3",
    1.0,
    "PC18MR-2 0.044 m³ (field §1.4) × 0.1 / 1.1; PC300LC-8 1.96 m³ (field §1.1) × 30, doubled",
);

// The cylinders.

pub const BORE: Range = range(
    "a cylinder bore",
    D::LENGTH,
    0.01,
    1.5,
    "mm",
    1e-3,
    "PC05 55-60 mm (notes §1.2) × 0.1^(1/2); MathWorks 220-250 mm (notes §3.3) × 30^(1/2)",
);
pub const ROD_DIAMETER: Range = range(
    "a cylinder rod's diameter",
    D::LENGTH,
    0.005,
    1.5,
    "mm",
    1e-3,
    "PC05 30-35 mm (notes §1.2) × 0.1^(1/2); thinner than the bore",
);
pub const STROKE: Range = range(
    "a cylinder stroke",
    D::LENGTH,
    0.05,
    10.0,
    "m",
    1.0,
    "PC05 0.36-0.46 m (notes §1.2) × 0.46; PC300LC-8 1.285-1.825 m (field §1.1) × 3.1",
);
pub const RETRACTED_LENGTH: Range = range(
    "a cylinder's retracted pin-to-pin length",
    D::LENGTH,
    0.1,
    20.0,
    "m",
    1.0,
    "PC05 0.756-0.941 m (pc05.yaml, DER notes §2.1) × 0.46; MathWorks 2.24-3.86 m (notes §3.1) × 3.1",
);
pub const LINK_LENGTH: Range = range(
    "the length of a bucket linkage's link",
    D::LENGTH,
    0.01,
    10.0,
    "m",
    1.0,
    "PC05 0.216 m (notes §1.3) × 0.46; MathWorks 0.903 m (notes §3.1) × 3.1",
);
pub const HOSE_VOLUME: Range = range(
    "a hose volume",
    D::VOLUME,
    1e-6,
    1.0,
    "L",
    1e-3,
    "PC05 0.05-0.2 L (notes §1.2) × 0.1; MathWorks 5 m of 50 mm pipe, 9.8 L (notes §3.3) × 30",
);
pub const MOVING_MASS: Range = range(
    "a cylinder's equivalent moving mass",
    D::MASS,
    1.0,
    1e8,
    "kg",
    1.0,
    "PC05 200-1.8e4 kg (notes §1.2), eXact 298-24303 kg (notes §2.3) × 0.1 and × 30, then × 100 for odd linkages",
);
pub const FRICTION_FORCE: Range = range(
    "a cylinder's friction force",
    D::FORCE,
    0.0,
    1e6,
    "N",
    1.0,
    "PC05 100-500 N (notes §1.2); MathWorks 1e-4 m² × 35 MPa = 3.5 kN (notes §3.3) × 30, × 10",
);
pub const VISCOUS_FRICTION: Range = range(
    "a cylinder's viscous friction",
    D::DAMPING,
    0.0,
    1e7,
    "N s/m",
    1.0,
    "1e3-5e4 N s/m (notes §7), 5e3 in the MathWorks model (notes §3.3); × 30, × 10",
);
pub const BREAKAWAY_VELOCITY: Range = range(
    "a Stribeck velocity",
    D::VELOCITY,
    1e-4,
    1.0,
    "m/s",
    1.0,
    "0.01 m/s in the MathWorks model (notes §3.3) × 0.01 and × 100",
);

// The valves and the circuit.

pub const FLOW_GAIN: Range = range(
    "a valve flow gain",
    D::FLOW_GAIN,
    1e-10,
    1e-4,
    "m^3/(s V Pa^0.5)",
    1.0,
    "PC05 0.9e-8-3.6e-8 (notes §1.2) × 0.1^(5/6); MathWorks 700 L/min at 35 bar and 10 V = 6.2e-7 (notes §3.3) × 30^(5/6)",
);
pub const RATED_FLOW: Range = range(
    "a valve's rated flow",
    D::FLOW_RATE,
    1e-6,
    1.0,
    "L/min",
    1e-3 / 60.0,
    "PC05 20-40 L/min (notes §1.2) × 0.1^(5/6); MathWorks 700 L/min (notes §3.3) × 30^(5/6)",
);
pub const RATED_PRESSURE_DROP: Range = range(
    "a valve's rated pressure drop",
    D::PRESSURE,
    1e5,
    2.1e7,
    "bar",
    1e5,
    "35 bar per land, the catalogue convention (notes §7); 210 bar, the highest supply of a mini (notes §1.2)",
);
pub const VALVE_VOLTAGE: Range =
    range("a valve voltage", D::VOLTAGE, -100.0, 100.0, "V", 1.0, "±10 V, the standard DDV input (notes §1.2), × 10");
pub const RATED_VOLTAGE: Range = range(
    "a valve's rated voltage",
    D::VOLTAGE,
    0.1,
    100.0,
    "V",
    1.0,
    "10 V, the standard DDV input (notes §1.2), × 0.01 and × 10",
);
pub const SPOOL_TIME_CONSTANT: Range = range(
    "a valve's spool time constant",
    D::TIME,
    1e-4,
    0.5,
    "ms",
    1e-3,
    "2-10 ms for servo valves, 20-50 ms for proportional valves (notes §7); × 0.05 and × 10",
);
pub const SUPPLY_PRESSURE: Range = range(
    "a supply or relief pressure",
    D::PRESSURE,
    1e6,
    5e7,
    "bar",
    1e5,
    "minis 14-21 MPa (notes §1.2), PC300LC-8 relief 37.3 MPa (field §1.1), MathWorks 40 MPa (notes §3.3); a tenth of the lowest, 1.25 × the highest",
);
pub const TANK_PRESSURE: Range = range(
    "a tank pressure",
    D::PRESSURE,
    0.0,
    5e6,
    "bar",
    1e5,
    "0 in eq. 25 (notes §9); EST: return lines hold 1-5 bar, charged returns 20-30 bar",
);
pub const BULK_MODULUS: Range = range(
    "an effective bulk modulus",
    D::PRESSURE,
    1e8,
    3e9,
    "GPa",
    1e9,
    "0.7-1.2 GPa with hoses, 1.4-1.8 GPa pure oil (notes §7); EST: 0.1 GPa with air in the oil, 3 GPa above water's 2.2",
);
pub const LEAKAGE: Range = range(
    "an internal leakage coefficient",
    D::LEAKAGE,
    0.0,
    1e-10,
    "m^3/(s Pa)",
    1.0,
    "1e-13-1e-12 for a worn seal, 0.3-0.6 L/min at 100 bar (notes §1.2, §7); × 100, a blown seal",
);

// The controller.

pub const SAMPLE_TIME: Range = range(
    "a controller sample time",
    D::TIME,
    1e-4,
    0.05,
    "ms",
    1e-3,
    "10 ms (paper §5.3, notes §1.1); at 50 ms the paper's 10 rad/s target impedance keeps 12 samples a period",
);
pub const AXIS_SAMPLE_TIME: Range = range(
    "an axis sample time",
    D::TIME,
    1e-5,
    0.01,
    "ms",
    1e-3,
    "EST 1 ms (pc05.yaml): the valves' 200 Hz (paper §4.1, notes §1.1); at most the paper's 10 ms controller sample",
);
pub const WEIGHT_TARE: Range = range(
    "a weight tare",
    D::TIME,
    0.05,
    30.0,
    "s",
    1.0,
    "EST 1 s (pc05.yaml): the contact observer's 10 rad/s settles in 0.3 s, the fit takes the second half; past 30 s it is no longer a start-up step",
);
pub const TARGET_MASS: Range =
    range("a target mass M_t", D::MASS, 0.01, 1e6, "kg", 1.0, "M_t = 100 (paper §5.2, notes §1.1) × 1e-4 and × 1e4");
pub const TARGET_ROTATIONAL_MASS: Range = range(
    "a target moment of inertia M_t on θ_O4",
    D::INERTIA,
    0.01,
    1e7,
    "kg m^2",
    1.0,
    "M_t = 100 (paper §5.2, notes §1.1) × 1e-4 and × 1e5",
);
pub const TARGET_DAMPING: Range = range(
    "a target damping B_t",
    D::DAMPING,
    0.5,
    5e7,
    "N s/m",
    1.0,
    "B_t = 5000 (paper §5.2, notes §1.1) × 1e-4 and × 1e4",
);
pub const TARGET_ROTATIONAL_DAMPING: Range = range(
    "a target damping B_t on θ_O4",
    D::ROTATIONAL_DAMPING,
    0.5,
    5e8,
    "N m s/rad",
    1.0,
    "B_t = 5000 (paper §5.2, notes §1.1) × 1e-4 and × 1e5",
);
pub const TARGET_STIFFNESS: Range = range(
    "a target stiffness K_t",
    D::STIFFNESS,
    1.0,
    1e8,
    "N/m",
    1.0,
    "K_t = 10000 (paper §5.2, notes §1.1) × 1e-4 and × 1e4",
);
pub const TARGET_ROTATIONAL_STIFFNESS: Range = range(
    "a target stiffness K_t on θ_O4",
    D::ROTATIONAL_STIFFNESS,
    1.0,
    1e9,
    "N m/rad",
    1.0,
    "K_t = 10000 (paper §5.2, notes §1.1) × 1e-4 and × 1e5",
);
pub const SWITCHING_FORCE: Range = range(
    "a switching gain Q",
    D::FORCE,
    0.0,
    1e7,
    "N",
    1.0,
    "Q = 0 (paper §5.2); at most 1e7 N, a 1000 t machine's cylinder force",
);
pub const SWITCHING_TORQUE: Range =
    range("a switching gain Q on θ_O4", D::TORQUE, 0.0, 1e8, "N m", 1.0, "Q = 0 (paper §5.2); at most 1e8 N m");
pub const TUNING_GAIN: Range =
    range("a tuning gain K_max", D::DAMPING, 0.0, 1e7, "N s/m", 1.0, "K_max = 1000 (paper §5.2, notes §1.1) × 1e4");
pub const TUNING_ROTATIONAL_GAIN: Range = range(
    "a tuning gain K_max on θ_O4",
    D::ROTATIONAL_DAMPING,
    0.0,
    1e8,
    "N m s/rad",
    1.0,
    "K_max = 1000 (paper §5.2, notes §1.1) × 1e5",
);
pub const TUNING_WIDTH: Range =
    range("a tuning width δ", D::VELOCITY, 2e-3, 2e5, "m/s", 1.0, "δ = 20 (paper §5.2, notes §1.1) × 1e-4 and × 1e4");
pub const TUNING_ROTATIONAL_WIDTH: Range = range(
    "a tuning width δ on θ_O4",
    D::ANGULAR_VELOCITY,
    2e-3,
    2e5,
    "rad/s",
    1.0,
    "δ = 20 (paper §5.2, notes §1.1) × 1e-4 and × 1e4",
);
pub const SURFACE_C1: Range = range(
    "a sliding-surface gain c1",
    D::PER_SECOND_SQUARED,
    1e-2,
    1e6,
    "1/s^2",
    1.0,
    "c1 = 100 (paper §5.2, notes §1.1) × 1e-4 and × 1e4",
);
pub const SURFACE_C2: Range = range(
    "a sliding-surface gain c2",
    D::FREQUENCY,
    2e-3,
    2e5,
    "1/s",
    1.0,
    "c2 = 20 (paper §5.2, notes §1.1) × 1e-4 and × 1e4",
);
pub const SURFACE_POLE: Range = range(
    "a sliding-surface pole",
    D::FREQUENCY,
    -1e5,
    -1e-3,
    "1/s",
    1.0,
    "-10 (paper §5.2, notes §1.1) × 1e-4 and × 1e4",
);
pub const SWITCHING_VOLTAGE: Range = range(
    "a switching or fuzzy gain",
    D::VOLTAGE,
    0.0,
    100.0,
    "V",
    1.0,
    "3 V (paper §5.2, notes §1.1); at most a valve voltage",
);
pub const BOUNDARY_LAYER: Range = range(
    "a boundary layer Φ",
    D::ACCELERATION,
    1e-6,
    1e6,
    "m/s^2",
    1.0,
    "EST: S of eq. 41 is an acceleration-like error of mm/s² to km/s² (paper-notes)",
);
pub const OBSERVER_L1: Range = range(
    "an observer gain l1",
    D::FREQUENCY,
    -7e5,
    -7e-3,
    "1/s",
    1.0,
    "l1 = -70 (paper §5.2, notes §1.1) × 1e-4 and × 1e4",
);
pub const OBSERVER_L2: Range = range(
    "an observer gain l2",
    D::PER_SECOND_SQUARED,
    0.25,
    2.5e7,
    "1/s^2",
    1.0,
    "l2 = 2500 (paper §5.2, notes §1.1) × 1e-4 and × 1e4",
);
pub const OBSERVER_MU: Range = range(
    "an observer injection amplitude μ",
    D::VELOCITY,
    5e-4,
    5e4,
    "m/s",
    1.0,
    "μ = 5 (paper §5.2, notes §1.1) × 1e-4 and × 1e4",
);
pub const OBSERVER_GAMMA: Range = range(
    "an observer injection width γ_e",
    D::LENGTH,
    1e-6,
    100.0,
    "m",
    1.0,
    "γ_e = 0.01 m (paper §5.2, notes §1.1) × 1e-4 and × 1e4",
);
pub const NATURAL_FREQUENCY: Range = range(
    "a natural frequency",
    D::FREQUENCY,
    1e-3,
    1e5,
    "rad/s",
    1.0,
    "EST 10 rad/s (pc05.yaml, the target impedance's, notes §1.1) × 1e-4 and × 1e4",
);
pub const DAMPING_RATIO: Range = range(
    "a damping ratio",
    D::NONE,
    1e-3,
    100.0,
    "",
    1.0,
    "EST 1 (pc05.yaml); the target impedance's 2.5 (notes §1.1)",
);
pub const CONTACT_FORCE: Range = range(
    "a contact threshold",
    D::FORCE,
    0.05,
    1e7,
    "N",
    1.0,
    "EST 200-500 N (pc05.yaml) × 1e-4; at most 1e7 N, a 1000 t machine's cylinder force",
);
pub const FORCE_INTEGRAL_GAIN: Range =
    range("a force integral gain", D::FREQUENCY, 0.0, 5e4, "1/s", 1.0, "EST 5 1/s (pc05.yaml) × 1e4");
pub const FORCE_DAMPING: Range =
    range("a force damping", D::DAMPING, 0.0, 5e7, "N s/m", 1.0, "EST 5000 N s/m (pc05.yaml), the target B_t, × 1e4");

// The machine and the bus.

pub const GRAVITY: Range = range(
    "the magnitude of gravity",
    D::ACCELERATION,
    9.7,
    9.9,
    "m/s^2",
    1.0,
    "9.780 m/s² at the equator to 9.832 at the poles (WGS 84 normal gravity); standard gravity 9.80665",
);
/// The steepest a machine's base may be tilted from level, rad.
pub const MAX_TILT_DEG: f64 = 45.0;
pub const BITRATE: Range = range(
    "a CAN bitrate",
    D::BIT_RATE,
    1e4,
    1e6,
    "kbit/s",
    1e3,
    "250 kbit/s (paper §5.3); classic CAN runs 10 kbit/s to 1 Mbit/s (ISO 11898, CiA 301's bit timings)",
);
pub const CYCLE_TIME: Range = range(
    "a message cycle time",
    D::TIME,
    1e-4,
    1.0,
    "ms",
    1e-3,
    "10 ms (paper §5.3); 1 s, J1939's DM1 (field §5.6), the slowest a sensor the safe state waits on may be",
);

/// Every range, for the table in `docs/conventions.md`.
pub const ALL: &[Range] = &[
    COORDINATE,
    LINK_MASS,
    PITCH_INERTIA,
    JOINT_ANGLE,
    BASE_HEIGHT,
    LIMIT_MARGIN,
    BUCKET_WIDTH,
    BUCKET_CAPACITY,
    BORE,
    ROD_DIAMETER,
    STROKE,
    RETRACTED_LENGTH,
    LINK_LENGTH,
    HOSE_VOLUME,
    MOVING_MASS,
    FRICTION_FORCE,
    VISCOUS_FRICTION,
    BREAKAWAY_VELOCITY,
    FLOW_GAIN,
    RATED_FLOW,
    RATED_PRESSURE_DROP,
    VALVE_VOLTAGE,
    RATED_VOLTAGE,
    SPOOL_TIME_CONSTANT,
    SUPPLY_PRESSURE,
    TANK_PRESSURE,
    BULK_MODULUS,
    LEAKAGE,
    SAMPLE_TIME,
    AXIS_SAMPLE_TIME,
    WEIGHT_TARE,
    TARGET_MASS,
    TARGET_ROTATIONAL_MASS,
    TARGET_DAMPING,
    TARGET_ROTATIONAL_DAMPING,
    TARGET_STIFFNESS,
    TARGET_ROTATIONAL_STIFFNESS,
    SWITCHING_FORCE,
    SWITCHING_TORQUE,
    TUNING_GAIN,
    TUNING_ROTATIONAL_GAIN,
    TUNING_WIDTH,
    TUNING_ROTATIONAL_WIDTH,
    SURFACE_C1,
    SURFACE_C2,
    SURFACE_POLE,
    SWITCHING_VOLTAGE,
    BOUNDARY_LAYER,
    OBSERVER_L1,
    OBSERVER_L2,
    OBSERVER_MU,
    OBSERVER_GAMMA,
    NATURAL_FREQUENCY,
    DAMPING_RATIO,
    CONTACT_FORCE,
    FORCE_INTEGRAL_GAIN,
    FORCE_DAMPING,
    GRAVITY,
    BITRATE,
    CYCLE_TIME,
    SIGNAL_ANGLE,
    SIGNAL_FORCE,
    SIGNAL_PRESSURE,
    SIGNAL_VELOCITY,
    SIGNAL_POSITION,
    SIGNAL_ACCELERATION,
    SIGNAL_PLAIN,
];

// What a CAN signal may carry: its declared range and offset lie inside these.

pub const SIGNAL_ANGLE: Range = range(
    "a joint angle on the bus",
    D::ANGLE,
    -4.0 * std::f64::consts::PI,
    4.0 * std::f64::consts::PI,
    "rad",
    1.0,
    "as a joint angle",
);
pub const SIGNAL_FORCE: Range =
    range("a force on the bus", D::FORCE, -1e8, 1e8, "kN", 1e3, "50 MPa on the largest bore, 1.5 m: 8.8e7 N");
pub const SIGNAL_PRESSURE: Range = range(
    "a pressure on the bus",
    D::PRESSURE,
    -1e5,
    1e8,
    "bar",
    1e5,
    "-1 bar (vacuum, gauge) to 1000 bar, twice the highest supply",
);
pub const SIGNAL_VELOCITY: Range = range(
    "a velocity on the bus",
    D::VELOCITY,
    -100.0,
    100.0,
    "m/s",
    1.0,
    "EST: pistons move at most a few m/s (notes §1.2: 0.2-0.4 m/s), × 30",
);
pub const SIGNAL_POSITION: Range =
    range("a piston position on the bus", D::LENGTH, -20.0, 20.0, "m", 1.0, "twice the longest stroke");
pub const SIGNAL_ACCELERATION: Range = range(
    "an acceleration on the bus",
    D::ACCELERATION,
    -1e4,
    1e4,
    "m/s^2",
    1.0,
    "EST: 30 m/s² in pc05.yaml's set-points × 300",
);
pub const SIGNAL_PLAIN: Range = range(
    "a plain number on the bus",
    D::NONE,
    -1e3,
    1e3,
    "",
    1.0,
    "EST: the spool position (-1 to 1), the e-stop and the enable (0 or 1), × 1000",
);

/// Why `x` is implausible for `range`, if it is: the value as written (`written`, which is
/// `bare` when it has no unit) and in the range's unit, the range, and — for a bare number —
/// the unit that would have made it plausible.
pub fn problem(x: f64, range: &Range, written: Option<&str>, bare: bool) -> Option<String> {
    if range.contains(x) {
        return None;
    }
    let below = x < range.min;
    let bound = if below { range.min } else { range.max };
    // Printed with the digits that tell the value from the bound it breaks.
    let (value, bound) = crate::fmt::pair(x / range.per_unit, bound / range.per_unit);
    let (value, bound) = (with_unit(value, range.unit), with_unit(bound, range.unit));
    let span = if below {
        format!("{bound} to {}", range.show(range.max))
    } else {
        format!("{} to {bound}", range.show(range.min))
    };
    let got = match written {
        Some(w) if bare => {
            let si = with_unit(crate::fmt::number(x), &si_unit(range.dimension));
            if si == value {
                format!("{w}: a bare number is SI, {si}")
            } else {
                format!("{w}: a bare number is SI, {si} = {value}")
            }
        }
        Some(w) if w.trim_matches('"') == value => w.to_owned(),
        Some(w) => format!("{w} = {value}"),
        None => value,
    };
    let mut message = format!(
        "implausible for {} (got {got}; expected {span}, see \"Plausible ranges\" in docs/conventions.md)",
        range.what
    );
    if bare
        && let Some(w) = written
        && let Some((unit, _)) = customary_units(range.dimension).iter().find(|(_, si)| range.contains(x * si))
    {
        message.push_str(&format!("; did you mean \"{} {unit}\"?", w.trim_matches('"')));
    }
    Some(message)
}

/// What a bare number in `dimension` would be in the units datasheets give it in, for
/// "did you mean": (unit, its SI value).
pub fn customary_units(dimension: Dimension) -> &'static [(&'static str, f64)] {
    const LENGTH: &[(&str, f64)] = &[("mm", 1e-3), ("cm", 1e-2)];
    const PRESSURE: &[(&str, f64)] = &[("bar", 1e5), ("MPa", 1e6), ("kPa", 1e3)];
    const TIME: &[(&str, f64)] = &[("ms", 1e-3), ("us", 1e-6)];
    const VOLUME: &[(&str, f64)] = &[("L", 1e-3), ("mL", 1e-6)];
    const FLOW: &[(&str, f64)] = &[("L/min", 1e-3 / 60.0)];
    const ANGLE: &[(&str, f64)] = &[("deg", std::f64::consts::PI / 180.0)];
    const MASS: &[(&str, f64)] = &[("t", 1e3), ("g", 1e-3)];
    const BIT_RATE: &[(&str, f64)] = &[("kbit/s", 1e3)];
    const FORCE: &[(&str, f64)] = &[("kN", 1e3)];
    match dimension {
        d if d == Dimension::LENGTH => LENGTH,
        d if d == Dimension::PRESSURE => PRESSURE,
        d if d == Dimension::TIME => TIME,
        d if d == Dimension::VOLUME => VOLUME,
        d if d == Dimension::FLOW_RATE => FLOW,
        d if d == Dimension::ANGLE => ANGLE,
        d if d == Dimension::MASS => MASS,
        d if d == Dimension::BIT_RATE => BIT_RATE,
        d if d == Dimension::FORCE => FORCE,
        _ => &[],
    }
}

/// Whether a bare number in `dimension` earns a warning: the dimensions datasheets write
/// in units other than SI's (mm, deg, bar, L, L/min, ms, kbit/s), where `bore: 70` or
/// `supply_pressure: 160` is more likely a unit left out than SI meant. Masses, forces and
/// the controller's gains are written in SI by the paper and the datasheets alike.
pub fn bare_number_warns(dimension: Dimension) -> bool {
    [
        Dimension::LENGTH,
        Dimension::ANGLE,
        Dimension::PRESSURE,
        Dimension::VOLUME,
        Dimension::FLOW_RATE,
        Dimension::TIME,
        Dimension::BIT_RATE,
    ]
    .contains(&dimension)
}

/// The SI unit of `dimension`, as a bare number's messages name it.
pub fn si_unit(dimension: Dimension) -> String {
    const NAMED: &[(Dimension, &str)] = &[
        (Dimension::LENGTH, "m"),
        (Dimension::ANGLE, "rad"),
        (Dimension::PRESSURE, "Pa"),
        (Dimension::VOLUME, "m^3"),
        (Dimension::FLOW_RATE, "m^3/s"),
        (Dimension::TIME, "s"),
        (Dimension::BIT_RATE, "bit/s"),
        (Dimension::MASS, "kg"),
        (Dimension::FORCE, "N"),
        (Dimension::TORQUE, "N m"),
        (Dimension::VOLTAGE, "V"),
        (Dimension::INERTIA, "kg m^2"),
        (Dimension::VELOCITY, "m/s"),
        (Dimension::ACCELERATION, "m/s^2"),
        (Dimension::ANGULAR_VELOCITY, "rad/s"),
        (Dimension::FREQUENCY, "1/s"),
        (Dimension::PER_SECOND_SQUARED, "1/s^2"),
        (Dimension::DAMPING, "N s/m"),
        (Dimension::ROTATIONAL_DAMPING, "N m s/rad"),
        (Dimension::STIFFNESS, "N/m"),
        (Dimension::ROTATIONAL_STIFFNESS, "N m/rad"),
        (Dimension::LEAKAGE, "m^3/(s Pa)"),
        (Dimension::FLOW_GAIN, "m^3/(s V Pa^0.5)"),
        (Dimension::NONE, ""),
    ];
    NAMED.iter().find(|(d, _)| *d == dimension).map_or_else(|| dimension.to_string(), |(_, u)| (*u).to_owned())
}

/// The table of `docs/conventions.md`, one row a range.
pub fn table() -> String {
    let mut out = String::from("| quantity | from | to | source |\n|---|---|---|---|\n");
    for r in ALL {
        out.push_str(&format!("| {} | {} | {} | {} |\n", r.what, r.show(r.min), r.show(r.max), r.source));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_range_is_a_range_of_its_dimension() {
        for r in ALL {
            assert!(r.min < r.max && r.min.is_finite() && r.max.is_finite(), "{}", r.what);
            assert!(r.per_unit > 0.0 && !r.source.is_empty(), "{}", r.what);
            let unit = format!("1 {}", r.unit);
            if !r.unit.is_empty() {
                let si = crate::units::quantity_as(&unit, r.dimension).unwrap_or_else(|e| panic!("{}: {e}", r.what));
                assert!((si - r.per_unit).abs() <= 1e-12 * r.per_unit, "{}: {} is not {si}", r.what, r.unit);
            }
        }
    }

    #[test]
    fn extremes_print_in_scientific_notation() {
        assert_eq!(BULK_MODULUS.show(1e300), "1e291 GPa");
        assert_eq!(LINK_MASS.show(5e-324), "5e-324 kg");
        assert_eq!(BORE.span(), "10 mm to 1500 mm");
        assert_eq!(CYCLE_TIME.show(1e300), "1e303 ms");
    }

    #[test]
    fn the_table_in_the_conventions_is_this_one() {
        let docs = include_str!("../../../docs/conventions.md");
        let table = table();
        assert!(docs.contains(&table), "docs/conventions.md lacks the current table of ranges:\n{table}");
    }
}
