# A large excavator (30-35 t class by its linkage; see below): the MathWorks "Excavator Design with Simscape" model
# (GitHub simscape/Excavator-Simscape, commit ce93a11), "Design A", a notional design and not
# a named commercial machine, fitted with the controller of Ha, Nguyen, Rye and
# Durrant-Whyte (Automation in Construction 9 (2000) 421-435).
#
# Labels on every number (see ../shared/reference/excavator-parameters.md, "the parameter
# notes" below):
#   PUB  published: read in the paper or a public source, quoted as given (§ of the notes);
#   DER  derived from PUB values by the method stated;
#   EST  an engineering estimate, with its basis.
#
# Size class (EST): the linkage geometry (boom 6.24 m, stick 2.97 m, reach 11.2 m) is that of
# a 30-35 t class machine. The CAD link masses (boom 7.2 t, stick 3.3 t, bucket 5.1 t, from
# tuned densities, §3) and the cylinders (2 × 220 mm boom bores at 350 bar) are heavier than
# such a machine's, roughly twice (EST, from general familiarity with the class, not from the
# notes); the chassis and base masses of §3.2 (47.8 t, 139.4 t) are not an operating mass.
# Only the three moving links enter the model, and they are taken as published.
#
# Frames (docs/conventions.md). The base frame O0 is the pin sheet's global frame (§3.1):
# x forward, z = the sheet's y (up), origin at the sheet's (0, 0), 0.7 m below the boom foot
# A1 (EST: the sheet does not say where its origin is relative to the slew axis or the
# ground; the planar model needs neither). Each link frame has its origin at the link's
# proximal pin and x towards its distal point: boom A1 -> B3, stick ("arm") B3 -> C4,
# bucket C4 -> D2 (the cutting edge, the tip O4). axis: 1 and no angle offsets, so the joint
# angles are the angles between these pin lines.
#
# Design pose and pin conversion (DER). In the sheet's single design pose the joint angles
# are the directions of the pin lines: θ2 = atan2(B3 - A1) = 23.891 deg, the absolute stick
# direction atan2(C4 - B3) = -50.415 deg, so θ3 = -50.415 - 23.891 = -74.306 deg, and the
# absolute bucket direction atan2(D2 - C4) = -67.515 deg, so θ4 = -67.515 + 50.415 =
# -17.100 deg. Each pin P on a link is then p = R(-φ)(P - O) with O the link's origin and φ
# its absolute direction in the design pose (pins of the base stay in the global frame).
# Check: the converted pins give the design-pose cylinder lengths of §3.1 (boom 3.226,
# stick 3.862, bucket 2.240 m) and its link lengths (6.235, 2.973, 1.972, 0.903, 0.716 m).
#
# Retracted lengths and joint limits (DER). The strokes are published (§3.3); the retracted
# lengths and the joint ranges are not. Boom and stick: the design pose is put at
# mid-stroke, retracted = design length - stroke/2, which leaves the design pose half a
# stroke from either end and the moment arms at 62-65 % of their peak or more over the
# range. Bucket: mid-stroke is impossible, since the four-bar's shortest pin-to-pin length
# (1.870 m at θ4 = +29 deg, a dead point) is above 2.240 - 0.5 = 1.740 m; its retracted
# length is instead the one that gives the widest joint range while the moment arm stays at
# or above 10 % of its peak (twice the validator's dead-point threshold), on a 10 mm grid. The
# joint limits are then where each cylinder is 20 mm from an end of its stroke (the 5 mm of
# the mini specs scaled by the reach ratio 3.39 and rounded to 20 mm, about the length of
# a large cylinder's end cushion, EST), found by bisection on the law of cosines (boom,
# stick) and the four-bar's two circle intersections (bucket), and rounded inwards to 0.01 deg.
#
# Gain scaling (how the paper's gains were carried over to this machine), DER: dynamic
# (Froude) similarity with the PC05 of pc05.yaml. The reach (boom + arm + bucket lengths)
# is 11.181 m against 3.3003 m, λ = 3.388; gravity-dominated motion then runs √λ = 1.84
# times slower, so every frequency is multiplied by 1/√λ = 0.543, rounded to 0.54: the
# target impedance ω_n = 10 -> 5.4 rad/s (ζ = 2.5 kept), the sliding-surface poles
# {-10, -10} -> {-5.4, -5.4}, the observer poles -35 ± 35.7j -> -18.9 ± 19.3j (3.5× the
# surface, Remark 5), the hybrid integral gain 5 -> 2.7 1/s; velocities scale by λ × 0.54 =
# 1.829, lengths by λ. The slower poles are also needed below this machine's hydraulic
# resonance, which under geometric similarity (A ∝ λ², V and M ∝ λ³) falls as 1/λ, faster
# than the Froude rate: ω_h = √(β(A1²/V1 + A2²/V2)/M) at mid-stroke (V = hose + chamber,
# M = moving_mass) is 14.7, 30 and 35 rad/s for boom, stick and bucket here (DER), against
# 38 and 95 rad/s for the PC05's boom and arm; surface poles at -10 would sit at 0.68 ω_h on
# the boom, at -5.4 they sit at 0.37 ω_h. M_t is scaled by the moving-mass ratio
# 15673.9 kg / 299.2 kg = 52.39 (the sum of the three link masses here and in pc05.yaml) on
# x4 and z4 and by that ratio times λ² = 11.48 on θ_O4; B_t = 2ζω_n M_t = 27 M_t and
# K_t = ω_n² M_t = 29.16 M_t. Then a tip force that is the same fraction of the machine's
# weight deflects the target impedance by the same fraction of its reach as on the PC05
# (F/K_t ∝ g/ω_n² ∝ λ). The sample time stays 10 ms (18.5 samples per surface time
# constant instead of 10; no reason to slow the loop or the bus).
#
# Not modelled: the cylinders' own masses and the bucket linkage (boom cylinders 2 × 614.4
# kg, stick cylinder 795.3 kg, bucket cylinder 502.3 kg, bucket link 670.8 kg, stick links
# 2 × 174.5 kg, PUB §3.2) — 3.55 t, all of it but part of the boom cylinders' weight
# (carried by the chassis pin A2) bearing on the moving links. The planar model has three
# rigid bodies; these parts would add up to some 20 % to the gravity loads and inertias
# (EST, by mass: 3.55 t on 15.67 t of links, on shorter lever arms), inside the gravity
# margins `excavator check` prints (1.57x or more), and a part of the model uncertainty
# the sliding controllers must cover.

machine:
  name: large
  description: Large excavator (30-35 t class linkage), MathWorks Excavator-Simscape Design A pins, masses and cylinders, 350 bar
  gravity: [0, 0, -9.81 m/s^2]          # EST: standard gravity, machine standing level

linkage:
  boom:
    joint:
      origin: [0 m, 0.7000 m]           # PUB: A1 (chassis-boom) = (0.0000, 0.7000) m in the global frame (§3.1)
      axis: 1                           # θ2 > 0 raises the boom
      lower: -20.00 deg                 # DER: boom cylinder 20 mm from its retracted end (see the header)
      upper: 66.01 deg                  # DER: 20 mm from its extended end; design pose 23.89 deg inside
    mass: 7226.5 kg                     # PUB §3.2
    centre_of_mass: [3.118 m, 1.168 m]  # EST: the .mat CoM is in an unconverted CAD pose (§3.2); taken geometrically similar to the eXact boom, CoM (0.500, 0.187) × its length (PUB §2.2), here × 6.235 m. The two booms have the same shape: knee (arm-cylinder pin) at 0.385 vs 0.36 boom lengths above the chord
    pitch_inertia: 22079.2 kg m^2       # PUB: I_xx about the CoM, the planar pitch axis in the CAD axes (§3.2)
  arm:
    joint:
      origin: [6.2354 m, 0 m]           # DER: B3 (boom-stick) in the boom frame; boom length A1-B3 6.235 m (§3.1)
      axis: 1
      lower: -118.23 deg                # DER: stick cylinder 20 mm from its extended end (stick crowded in)
      upper: -28.49 deg                 # DER: 20 mm from its retracted end; design pose -74.31 deg inside
    mass: 3327.9 kg                     # PUB §3.2
    centre_of_mass: [0.637 m, 0.643 m]  # EST: as the boom, the eXact arm's CoM (0.214, 0.216) × its length (§2.2), here × 2.973 m
    pitch_inertia: 3745.7 kg m^2        # PUB: I_xx (§3.2)
  bucket:
    joint:
      origin: [2.9732 m, 0 m]           # DER: C4 (stick-bucket) in the stick frame; stick length B3-C4 2.973 m (§3.1)
      axis: 1
      lower: -142.61 deg                # DER: bucket cylinder 20 mm from its extended end (bucket curled)
      upper: -3.11 deg                  # DER: 20 mm from its retracted end; design pose -17.10 deg inside
    mass: 5119.5 kg                     # PUB §3.2
    centre_of_mass: [1.005 m, 0.577 m]  # EST: the eXact bucket's CoM (0.510, 0.293) × its length (§2.2), here × 1.972 m; the sheet's bucket CG D3 is a placeholder (§3.1)
    pitch_inertia: 3257.0 kg m^2        # PUB: I_xx (§3.2)
  tip: [1.9723 m, 0 m]                  # DER: D2 (cutting edge) in the bucket frame; bucket length C4-D2 1.972 m (§3.1)
  bucket_width: 1.5 m                   # EST: a 30 t class general-purpose bucket (1.2-1.8 m)
  bucket_capacity: 1.6 m^3              # EST: its heaped capacity (the notes' 5.1 t bucket mass suggests a heavy-duty 1.5-2 m³ bucket)

cylinders:
  boom:
    # One equivalent cylinder for the real machine's two boom cylinders, which work in
    # parallel from one valve: both areas doubled (bore and rod × √2), same stroke and pins
    # (the left and right cylinders share the planar pin positions A2, B1).
    base_pin: { link: base, at: [0.9000 m, 0.4750 m] }  # PUB: A2 (chassis-boom cylinder) in the global frame (§3.1)
    rod_pin: { link: boom, at: [2.7148 m, 1.9747 m] }   # DER: B1 (boom-boom cylinder rod) in the boom frame, R(-23.891 deg)(B1 - A1)
    bore: 311.13 mm                     # DER: √2 × 220 mm (PUB §3.3): A1 = 2 × π/4 × 0.22² = 760.3 cm²
    rod_diameter: 212.13 mm             # DER: √2 × 150 mm (PUB §3.3): A2 = 2 × π/4 × (0.22² - 0.15²) = 406.8 cm²
    stroke: 1.300 m                     # PUB §3.3
    retracted_length: 2.576 m           # DER: design-pose length 3.2263 m - stroke/2 (header)
    hose_volume: 9.8 L                  # DER: the model's pipe, 5000 mm long, 50 mm hydraulic diameter (PUB §3.3): π/4 × 0.05² × 5 m = 9.82 L per chamber
    moving_mass: 6.66e5 kg              # DER: D22/(∂l/∂θ2)² = 572939 kg m² / (0.9276 m/rad)² = 6.66e5 kg at the mid-range pose (0.4015, -1.2804, -1.2716) rad (notes §1.2/§2.3 method; D and ∂l/∂θ from `excavator eval` on this spec); 7.51e5 kg in the design pose
    friction:
      coulomb: 3540 N                   # DER: 2 cylinders × (preload 20 N + 1e-4 m² × 175 bar) (PUB §3.3 coefficient; the pressure taken at half the supply, EST)
      viscous: 1.0e4 N s/m              # DER: 2 × 5e3 N s/m (PUB §3.3)
      breakaway: 4248 N                 # DER: 1.2 × Coulomb (PUB §3.3 ratio)
      breakaway_velocity: 0.01 m/s      # PUB §3.3
    load_pin: false                     # EST: chamber pressure transducers, as production machines and the MathWorks model have; the pressures are common to both boom cylinders, so they measure the equivalent cylinder's force exactly (eq. 27), which one load pin would not
    valve:                              # EST: a servo-proportional valve per function
      rated_flow: 700 L/min             # PUB: maximum function flow, boom up (§3.3)
      rated_pressure_drop: 35 bar       # EST: the catalogue convention per land (§7); the model gives the flow, not the drop it is reached at
      rated_voltage: 10 V               # EST: as the mini machines (§1.2)
      voltage_range: [-10 V, 10 V]      # EST: as the mini machines
      spool_time_constant: 20 ms        # EST: the lower end of the proportional-valve band 20-50 ms (§7); valves of this flow are pilot-operated
  arm:
    base_pin: { link: boom, at: [3.0382 m, 2.4023 m] }  # DER: B2 (boom-stick cylinder) in the boom frame
    rod_pin: { link: arm, at: [-0.8242 m, 0.6334 m] }   # DER: C1 (stick-stick cylinder rod) in the stick frame, R(+50.415 deg)(C1 - B3)
    bore: 250 mm                        # PUB §3.3
    rod_diameter: 170 mm                # PUB §3.3
    stroke: 1.500 m                     # PUB §3.3
    retracted_length: 3.112 m           # DER: design-pose length 3.8616 m - stroke/2 (header)
    hose_volume: 9.8 L                  # DER: as the boom
    moving_mass: 8.1e4 kg               # DER: D33/(∂l/∂θ3)² = 87662 / 1.0393² = 8.12e4 kg at the mid-range pose; 8.9e4 kg in the design pose
    friction:
      coulomb: 1770 N                   # DER: preload 20 N + 1e-4 m² × 175 bar (PUB §3.3; pressure EST as the boom)
      viscous: 5.0e3 N s/m              # PUB §3.3
      breakaway: 2124 N                 # DER: 1.2 × Coulomb (PUB §3.3 ratio)
      breakaway_velocity: 0.01 m/s      # PUB §3.3
    load_pin: false                     # EST: pressure transducers, as the boom
    # valve: the default of the hydraulics section (600 L/min, stick in/out)
  bucket:
    base_pin: { link: arm, at: [0.1579 m, 0.8446 m] }   # DER: C2 (stick-bucket cylinder) in the stick frame
    four_bar:
      h_link_pivot: { link: arm, at: [2.2332 m, 0.1470 m] }         # DER: C3 (stick-linkage) in the stick frame
      h_link_length: 0.9030 m                                       # DER: |C3 E1| in the design pose (§3.1: 0.903 m)
      bucket_link_pin: { link: bucket, at: [-0.1639 m, 0.6641 m] }  # DER: D1 (bucket-linkage) in the bucket frame, R(+67.515 deg)(D1 - C4)
      bucket_link_length: 0.7157 m                                  # DER: |E1 D1| in the design pose (§3.1: 0.716 m)
      assembly: left                    # DER: in the design pose E1 lies to the left of C3 -> D1 (cross product +0.609 m²)
    bore: 220 mm                        # PUB §3.3
    rod_diameter: 160 mm                # PUB §3.3
    stroke: 1.000 m                     # PUB §3.3
    retracted_length: 2.070 m           # DER: widest range with the moment arm >= 10 % of its peak (header); the design pose (2.2398 m) is 0.170 m out
    hose_volume: 9.8 L                  # DER: as the boom
    moving_mass: 5.6e4 kg               # DER: D44/(∂l/∂θ4)² = 10132 / 0.4244² = 5.63e4 kg at the mid-range pose; 2.6e4 kg in the design pose, where the four-bar's moment arm is larger
    friction:
      coulomb: 1770 N                   # DER: as the stick
      viscous: 5.0e3 N s/m              # PUB §3.3
      breakaway: 2124 N                 # DER: 1.2 × Coulomb
      breakaway_velocity: 0.01 m/s      # PUB §3.3
    load_pin: false                     # EST: pressure transducers, as the boom
    valve:
      rated_flow: 400 L/min             # PUB: maximum function flow, bucket (§3.3)
      rated_pressure_drop: 35 bar       # EST: as the boom valve
      rated_voltage: 10 V               # EST
      voltage_range: [-10 V, 10 V]      # EST
      spool_time_constant: 20 ms        # EST: as the boom valve

hydraulics:
  supply_pressure: 350 bar              # PUB: pump relief 350 bar (§3.3), also the BOF/TOF active test pressure
  tank_pressure: 0 bar                  # EST: eq. 25's zero return pressure (paper), kept; the model publishes no return pressure
  relief_pressure: 400 bar              # PUB: function (port) relief 400 bar (§3.3), which caps the chamber pressures
  bulk_modulus: 1.0 GPa                 # EST: effective value with hoses, 0.7-1.2 GPa (§7)
  internal_leakage: 1e-12 m^3/(s Pa)    # EST: the top of the generic 1e-13 to 1e-12 band (§7), for 220-250 mm piston seals (0.6 L/min at 100 bar)
  valve:                                # the default valve, used by the stick cylinder; EST: servo-proportional, as the boom's
    rated_flow: 600 L/min               # PUB: maximum function flow, stick in/out (§3.3)
    rated_pressure_drop: 35 bar         # EST: as the boom valve
    rated_voltage: 10 V                 # EST
    voltage_range: [-10 V, 10 V]        # EST
    spool_time_constant: 20 ms          # EST: as the boom valve

controller:
  sample_time: 10 ms                    # EST: the paper's 10 ms (PUB §5.3), kept (header)
  axis_sample_time: 1 ms                # EST: as pc05.yaml, the axis controllers' 1 kHz for the cylinder loops
  impedance:
    mass: [5240 kg, 5240 kg, 60100]     # DER: the paper's M_t = 100 (PUB §5.2) × 52.39 (moving mass) on x4, z4; × 52.39 × 11.48 (λ²) on θ_O4, kg m^2
    damping: [1.415e5, 1.415e5, 1.623e6]      # DER: 2ζω_n M_t = 27 M_t (N s/m, N m s/rad): ζ = 2.5 (PUB ratio) at ω_n = 5.4 rad/s
    stiffness: [1.528e5, 1.528e5, 1.7525e6]   # DER: ω_n² M_t = 29.16 M_t (N/m, N m/rad): ω_n = 5.4 rad/s
    switching_gain: 0                   # PUB: Q = 0 (Remark 3)
    tuning_gain_max: [2.83e4, 2.83e4, 3.25e5]  # DER: the paper's K_max = 1000 (PUB) scaled as B_t (a damping: × 52.39 mass × 0.54 frequency; × λ² on θ_O4)
    tuning_width: [36.6, 36.6, 10.8]    # DER: the paper's δ_i = 20 (PUB; m/s, rad/s, see paper-notes) × 1.829 (velocity) on x4, z4 and × 0.54 (angular velocity) on θ_O4
  hydraulic:
    surface: { poles: [-5.4, -5.4] }    # DER: the paper's {-10, -10} (PUB §5.2) × 0.54 (header): c1 = 29.16, c2 = 10.8
    switching_gain: 3 V                 # PUB: ρ_sw = 3; the valves are sized to the machine, so volts carry over
    fuzzy_gain: 3 V                     # PUB: u_fm = 3
    # DER: a fixed layer, Φ = (b1/M)(ρ_sw + u_fm) · 2τ_v, so that inside it the switching terms
    # drive S at (b1/M)(ρ_sw + u_fm)/Φ = 1/(2τ_v) = 25 1/s, below the 20 ms spool lag τ_v of
    # these pilot-operated valves. b1/M at mid-stroke, holding the design pose (P2 = P_S/4,
    # eq. 28 with the valves above, M = moving_mass): boom 8.5, stick 57.9, bucket 65.9
    # m/s^3 per V, so Φ = 2.0, 13.9 and 15.8 m/s^2; the largest, rounded up, for all three.
    # `sampled` (pc05.yaml's) is deadbeat in one 1 ms axis sample and assumes the valve
    # follows at once: with this lag the switching terms fell into a ~15 Hz limit cycle
    # (valve RMS 73/71/68 % of ±10 V and 4.3 s of saturation in the 12 s dig of
    # tests/tests/closed_loop.rs; with 16 m/s^2: 13/20/25 % and 0.2 s, tracking unchanged).
    boundary_layer: 16 m/s^2
  observer:
    l1: -37.8                           # DER: the paper's s² + 70 s + 2500 (PUB §5.2: ω = 50 rad/s, ζ = 0.70) with ω × 0.54 = 27 rad/s: l1 = -2 × 0.70 × 27
    l2: 729                             # DER: 27²; poles -18.9 ± 19.3j, 3.5× the surface as in the paper
    mu: 9.15 m/s                        # DER: the paper's μ = 5 (PUB) × 1.829 (velocity)
    gamma_e: 0.0339 m                   # DER: the paper's γ_e = 0.01 (PUB) × λ (length); μ/γ_e = 270 1/s = 500 × 0.54
  # The baselines the paper's claims are judged against (not in the paper; EST, scaled as pc05.yaml's).
  position:                             # the "pure position controller": joint computed-torque PD
    natural_frequency: 5.4 rad/s        # DER: pc05.yaml's EST 10 rad/s × 0.54, the target impedance's ω_n
    damping_ratio: 1.0                  # EST: critically damped
  hybrid:
    force_axes: [z4]                    # EST: force control normal to the ground, position control along the cut
    contact_threshold: 26 kN            # DER: pc05.yaml's EST 500 N × 52.39 (moving mass)
    release_threshold: 10 kN            # DER: pc05.yaml's EST 200 N × 52.39, rounded down
    force_integral_gain: 2.7 1/s        # DER: pc05.yaml's EST 5 1/s × 0.54
    force_damping: 1.415e5 N s/m        # DER: the target impedance's B_t on z4, for a like-for-like comparison
  # What the laws must tolerate (ratios of the machine's value to this spec's): the cylinder
  # loops are designed for the upper valve-gain bound and `excavator check` verifies them at
  # every corner of the box (paper-notes, "the cylinder loops' margins").
  uncertainty:
    valve_gain: [0.5, 2]                # EST: the parameter notes' ranges, as pc05.yaml
    bulk_modulus: [0.7, 1.4]            # EST: the parameter notes' ranges, as pc05.yaml
    moving_mass: [0.7, 1.3]             # EST: the parameter notes' ranges, as pc05.yaml
  weight_tare: 1 s                      # EST: as pc05.yaml, the dig's opening hold

can:
  bitrate: 250 kbit/s                   # EST: the paper's 250 kbit/s (PUB §5.3); also the usual J1939 rate of large mobile machines
  # EST: the large machine's CAN layout is not published. As on the paper's machine (§5.1) the axis
  # controllers close the cylinder loops (observers and sliding controllers at the axis sample
  # time) and the PC closes the impedance loop: each 10 ms the axis controllers report joint
  # angle, ram force (mean over the sample), observer velocity and pressures, and the PC
  # sends each cylinder's position, velocity, acceleration and force set-points and the enable
  # its watchdog clears.
  # Ranges: ±3 MN covers the boom's 2.66 MN at supply pressure; 0-500 bar the 400 bar relief with room
  # for load peaks; positions 0-3 m the 1.5 m strokes. The ram force is A1P1 - A2P2 here (no load pins).
  messages:
    - name: boom_status
      id: 0x181
      length: 8
      cycle_time: 10 ms
      direction: sensor
      signals:
        - { name: boom_angle, carries: joint_angle.boom, start_bit: 0, length: 16, byte_order: little_endian, signed: true, scale: 0.0001 rad, range: [-3 rad, 3 rad] }
        - { name: boom_ram_force, carries: ram_force.boom, start_bit: 16, length: 16, byte_order: little_endian, signed: true, scale: 100 N, range: [-3 MN, 3 MN] }
        - { name: boom_piston_velocity, carries: piston_velocity.boom, start_bit: 32, length: 16, byte_order: little_endian, signed: true, scale: 0.0001 m/s, range: [-3 m/s, 3 m/s] }
        - { name: boom_head_pressure, carries: head_pressure.boom, start_bit: 48, length: 16, byte_order: little_endian, signed: false, scale: 0.01 bar, range: [0 bar, 500 bar] }
    - name: arm_status
      id: 0x182
      length: 8
      cycle_time: 10 ms
      direction: sensor
      signals:
        - { name: arm_angle, carries: joint_angle.arm, start_bit: 0, length: 16, byte_order: little_endian, signed: true, scale: 0.0001 rad, range: [-3 rad, 3 rad] }
        - { name: arm_ram_force, carries: ram_force.arm, start_bit: 16, length: 16, byte_order: little_endian, signed: true, scale: 100 N, range: [-3 MN, 3 MN] }
        - { name: arm_piston_velocity, carries: piston_velocity.arm, start_bit: 32, length: 16, byte_order: little_endian, signed: true, scale: 0.0001 m/s, range: [-3 m/s, 3 m/s] }
        - { name: arm_head_pressure, carries: head_pressure.arm, start_bit: 48, length: 16, byte_order: little_endian, signed: false, scale: 0.01 bar, range: [0 bar, 500 bar] }
    - name: bucket_status
      id: 0x183
      length: 8
      cycle_time: 10 ms
      direction: sensor
      signals:
        - { name: bucket_angle, carries: joint_angle.bucket, start_bit: 0, length: 16, byte_order: little_endian, signed: true, scale: 0.0001 rad, range: [-3 rad, 3 rad] }
        - { name: bucket_ram_force, carries: ram_force.bucket, start_bit: 16, length: 16, byte_order: little_endian, signed: true, scale: 100 N, range: [-3 MN, 3 MN] }
        - { name: bucket_piston_velocity, carries: piston_velocity.bucket, start_bit: 32, length: 16, byte_order: little_endian, signed: true, scale: 0.0001 m/s, range: [-3 m/s, 3 m/s] }
        - { name: bucket_head_pressure, carries: head_pressure.bucket, start_bit: 48, length: 16, byte_order: little_endian, signed: false, scale: 0.01 bar, range: [0 bar, 500 bar] }
    - name: rod_pressures
      id: 0x184
      length: 8
      cycle_time: 10 ms
      direction: sensor
      signals:
        - { name: boom_rod_pressure, carries: rod_pressure.boom, start_bit: 0, length: 16, byte_order: little_endian, signed: false, scale: 0.01 bar, range: [0 bar, 500 bar] }
        - { name: arm_rod_pressure, carries: rod_pressure.arm, start_bit: 16, length: 16, byte_order: little_endian, signed: false, scale: 0.01 bar, range: [0 bar, 500 bar] }
        - { name: bucket_rod_pressure, carries: rod_pressure.bucket, start_bit: 32, length: 16, byte_order: little_endian, signed: false, scale: 0.01 bar, range: [0 bar, 500 bar] }
        - { name: supply, carries: supply_pressure, start_bit: 48, length: 16, byte_order: little_endian, signed: false, scale: 0.01 bar, range: [0 bar, 500 bar] }
    - name: axis_command
      id: 0x200
      length: 1
      cycle_time: 10 ms
      direction: command
      signals:
        - { name: enable, carries: axis_enable, start_bit: 0, length: 1, byte_order: little_endian, signed: false, scale: 1, range: [0, 1] }
    - name: boom_setpoint
      id: 0x201
      length: 8
      cycle_time: 10 ms
      direction: command
      signals:
        - { name: boom_position_setpoint, carries: position_setpoint.boom, start_bit: 0, length: 16, byte_order: little_endian, signed: false, scale: 0.00005 m, range: [0 m, 3 m] }
        - { name: boom_velocity_setpoint, carries: velocity_setpoint.boom, start_bit: 16, length: 16, byte_order: little_endian, signed: true, scale: 0.0001 m/s, range: [-3 m/s, 3 m/s] }
        - { name: boom_acceleration_setpoint, carries: acceleration_setpoint.boom, start_bit: 32, length: 16, byte_order: little_endian, signed: true, scale: 0.001 m/s^2, range: [-30 m/s^2, 30 m/s^2] }
        - { name: boom_force_setpoint, carries: force_setpoint.boom, start_bit: 48, length: 16, byte_order: little_endian, signed: true, scale: 100 N, range: [-3 MN, 3 MN] }
    - name: arm_setpoint
      id: 0x202
      length: 8
      cycle_time: 10 ms
      direction: command
      signals:
        - { name: arm_position_setpoint, carries: position_setpoint.arm, start_bit: 0, length: 16, byte_order: little_endian, signed: false, scale: 0.00005 m, range: [0 m, 3 m] }
        - { name: arm_velocity_setpoint, carries: velocity_setpoint.arm, start_bit: 16, length: 16, byte_order: little_endian, signed: true, scale: 0.0001 m/s, range: [-3 m/s, 3 m/s] }
        - { name: arm_acceleration_setpoint, carries: acceleration_setpoint.arm, start_bit: 32, length: 16, byte_order: little_endian, signed: true, scale: 0.001 m/s^2, range: [-30 m/s^2, 30 m/s^2] }
        - { name: arm_force_setpoint, carries: force_setpoint.arm, start_bit: 48, length: 16, byte_order: little_endian, signed: true, scale: 100 N, range: [-3 MN, 3 MN] }
    - name: bucket_setpoint
      id: 0x203
      length: 8
      cycle_time: 10 ms
      direction: command
      signals:
        - { name: bucket_position_setpoint, carries: position_setpoint.bucket, start_bit: 0, length: 16, byte_order: little_endian, signed: false, scale: 0.00005 m, range: [0 m, 3 m] }
        - { name: bucket_velocity_setpoint, carries: velocity_setpoint.bucket, start_bit: 16, length: 16, byte_order: little_endian, signed: true, scale: 0.0001 m/s, range: [-3 m/s, 3 m/s] }
        - { name: bucket_acceleration_setpoint, carries: acceleration_setpoint.bucket, start_bit: 32, length: 16, byte_order: little_endian, signed: true, scale: 0.001 m/s^2, range: [-30 m/s^2, 30 m/s^2] }
        - { name: bucket_force_setpoint, carries: force_setpoint.bucket, start_bit: 48, length: 16, byte_order: little_endian, signed: true, scale: 100 N, range: [-3 MN, 3 MN] }
    - name: emergency_stop
      id: 0x080
      length: 1
      cycle_time: 100 ms
      direction: sensor
      signals:
        - { name: stop, carries: emergency_stop, start_bit: 0, length: 1, byte_order: little_endian, signed: false, scale: 1, range: [0, 1] }
