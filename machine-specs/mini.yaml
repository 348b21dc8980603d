# A ~2 t mini excavator: the public CAD-derived arm of the "eXact" electric excavator
# (GitHub xuexianlim/eXactMPC, commit 9fd18aeb), unscaled, fitted with the hydraulics,
# sensors and controller of Ha, Nguyen, Rye and Durrant-Whyte (Automation in Construction 9
# (2000) 421-435). The linkage is read from the URDF mini.urdf; this sidecar holds the
# cylinders, hydraulics, gains and CAN layout.
#
# Labels on every number (see ../shared/reference/excavator-parameters.md, "the parameter
# notes" below):
#   PUB  published: read in the paper or a public source, quoted as given (§ of the notes);
#   DER  derived from PUB values by the method stated;
#   EST  an engineering estimate, with its basis.
#
# eXact's mechanics are public (§2) but its actuators are electric, so every hydraulic
# number here is EST or derived from an EST. machine-specs/pc05.yaml is the same arm scaled
# by λ = 0.9 (notes §1.3); this machine is that arm at λ = 1, and where pc05.yaml has an
# estimate this file scales it by 1/λ, saying so.
#
# Frames: docs/conventions.md; the URDF's header comment gives the link frames. The base
# frame O0 is on the ground below the slew axis; link frames sit at their proximal pins, x
# towards the distal pin, so the joint angles are eXact's α, β, γ.
#
# Gain scaling (how the paper's gains were carried over to this machine): the paper's
# closed-loop dynamics are kept exactly — target impedance ω_n = √(K_t/M_t) = 10 rad/s and
# ζ = B_t/(2√(K_t M_t)) = 2.5, sliding-surface poles {-10, -10}, observer poles
# -35 ± 35.7j (3.5× the surface, inside Remark 5's 3-5× band), 10 ms sampling. Dynamic
# (Froude) similarity would slow a machine 1/λ = 1.11 times larger by √λ, i.e. 5 %: well
# inside the tolerance of these gains, so no time scaling. The target impedance is scaled
# with the machine: M_t by the moving-mass ratio 410.47 kg / 299.2 kg = 1.372 (the sum of
# the three link masses, here and in pc05.yaml) on the translational axes, and by that
# ratio times the reach ratio squared, (3.667 m / 3.3003 m)² = 1.235 (reach = boom + arm +
# bucket lengths), on the rotational axis; B_t = 2ζω_n M_t = 50 M_t and K_t = ω_n² M_t =
# 100 M_t then keep ω_n and ζ. Forces in the baselines scale with the moving mass (1.372).

machine:
  name: mini
  description: 2 t mini excavator, eXact arm (xuexianlim/eXactMPC) with the paper's electrohydraulic retrofit; linkage from mini.urdf
  gravity: [0, 0, -9.81 m/s^2]          # EST: standard gravity, machine standing level

linkage:
  urdf: mini.urdf                       # the eXact linkage (PUB §2.1-2.2), with joint limits DER; see its comments
  joints: { boom: boom_joint, arm: arm_joint, bucket: bucket_joint }
  tip_frame: bucket_tip                 # PUB: bucket tip M at (0.567, 0) m in the bucket frame (§2.1)
  bucket_width: 0.35 m                  # EST: a 2 t machine's standard bucket (the PC05's 0.30 m, notes §6.1, scaled up)
  bucket_capacity: 0.04 m^3             # EST: heaped capacity of a 2 t machine's standard bucket

cylinders:
  boom:
    base_pin: { link: base_link, at: [0.415 m, 0.69337 m] }  # DER: C = (0.135, -0.264) m from the boom foot (PUB §2.1) plus the boom-foot origin (0.28, 0.95737) m of mini.urdf
    rod_pin: { link: boom_link, at: [1.025 m, 0.278 m] }     # PUB: D on the boom (§2.1)
    bore: 65 mm                         # EST: pc05.yaml's 60 mm (§1.2) / λ = 66.7 mm, rounded to a common mini-excavator bore; A1·P_S = 66 kN against the 24.3 kN worst static load (margin printed by check)
    rod_diameter: 40 mm                 # EST: pc05.yaml's 35 mm / λ = 38.9 mm, rounded up
    stroke: 0.400 m                     # DER: eXact pin-to-pin range 0.905-1.305 m (PUB §2.1)
    retracted_length: 0.905 m           # PUB: eXact minimum pin-to-pin length (§2.1)
    hose_volume: 0.12 L                 # EST: pc05.yaml's 0.1 L (1-2 m of 3/8" hose, §1.2) with the hose 1/λ longer
    moving_mass: 1.75e4 kg              # DER: D22/(∂l/∂θ2)² = 1352.3 kg m² / (0.2776 m/rad)² = 17550 kg at the mid-range pose (0.3025, -1.5447, -0.9967) rad (notes §1.2/§2.3 method; D and ∂l/∂θ from `excavator eval` on this spec, which reproduces §2.3's pose-1 D and ∂l/∂θ); §2.3 gives 18200-24300 kg over its three poses
    friction:
      coulomb: 250 N                    # EST: §1.2 gives 200 N (100-500 N) for 50-60 mm bores; raised for 60-65 mm bores
      viscous: 2000 N s/m               # EST: §1.2
      breakaway: 300 N                  # DER: 1.2 × Coulomb, the MathWorks model's breakaway/Coulomb ratio (PUB §3.3)
      breakaway_velocity: 0.01 m/s      # PUB: MathWorks model (§3.3)
    load_pin: true                      # EST: load pins at the rod eyes, as in the paper's retrofit (PUB paper §4.1)
  arm:
    base_pin: { link: boom_link, at: [0.977 m, 0.737 m] }    # PUB: E on the boom (§2.1)
    rod_pin: { link: arm_link, at: [-0.251 m, 0.158 m] }     # PUB: F on the arm (§2.1)
    bore: 60 mm                         # EST: pc05.yaml's 55 mm (§1.2) / λ = 61 mm, rounded
    rod_diameter: 40 mm                 # EST: pc05.yaml's 35 mm / λ = 38.9 mm, rounded up
    stroke: 0.510 m                     # DER: eXact range 1.046-1.556 m (PUB §2.1)
    retracted_length: 1.046 m           # PUB: eXact (§2.1)
    hose_volume: 0.12 L                 # EST: as the boom
    moving_mass: 1.68e3 kg              # DER: D33/(∂l/∂θ3)² = 143.87 / 0.29277² = 1679 kg at the mid-range pose (§2.3: 1656-2593 kg)
    friction:
      coulomb: 250 N                    # EST: as the boom
      viscous: 2000 N s/m               # EST: §1.2
      breakaway: 300 N                  # DER: 1.2 × Coulomb (ratio PUB §3.3)
      breakaway_velocity: 0.01 m/s      # PUB §3.3
    load_pin: true                      # EST: as the boom
  bucket:
    base_pin: { link: arm_link, at: [-0.134 m, 0.320 m] }    # PUB: G on the arm (§2.1)
    four_bar:
      h_link_pivot: { link: arm_link, at: [0.880 m, 0 m] }        # PUB: J on the arm (§2.1)
      h_link_length: 0.240 m                                      # PUB: |HJ| (§2.1)
      bucket_link_pin: { link: bucket_link, at: [-0.014 m, 0.164 m] }  # PUB: K on the bucket (§2.1)
      bucket_link_length: 0.240 m                                 # PUB: |HK| (§2.1)
      assembly: left                    # DER: the closure that reproduces eXact's 0.84-1.26 m length range over its published γ range
    bore: 60 mm                         # EST: pc05.yaml's 55 mm (§1.2) / λ = 61 mm, rounded
    rod_diameter: 35 mm                 # EST: pc05.yaml's 30 mm / λ = 33 mm, rounded up
    stroke: 0.420 m                     # DER: eXact range 0.84-1.26 m (PUB §2.1)
    retracted_length: 0.840 m           # PUB: eXact (§2.1)
    hose_volume: 0.12 L                 # EST: as the boom
    moving_mass: 414 kg                 # DER: D44/(∂l/∂θ4)² = 8.908 / 0.14665² = 414 kg at the mid-range pose (§2.3: 298-1308 kg)
    friction:
      coulomb: 250 N                    # EST: as the boom
      viscous: 2000 N s/m               # EST: §1.2
      breakaway: 300 N                  # DER: 1.2 × Coulomb (ratio PUB §3.3)
      breakaway_velocity: 0.01 m/s      # PUB §3.3
    load_pin: true                      # EST: as the boom

hydraulics:
  supply_pressure: 200 bar              # EST: inside the 16-21 MPa main-relief band of 1-2 t minis (§1.2, §7)
  tank_pressure: 0 bar                  # PUB: eq. 25 returns to zero pressure
  relief_pressure: 210 bar              # EST: relief at the top of the minis' band (§7)
  bulk_modulus: 1.0 GPa                 # EST: effective value with hoses (§1.2, §7)
  internal_leakage: 5e-13 m^3/(s Pa)    # EST: a worn piston seal, 0.3-0.6 L/min at 100 bar (§1.2)
  valve:                                # EST: direct-drive servovalves with spool position control, as the paper's (PUB paper §4.1)
    rated_flow: 50 L/min                # DER: pc05.yaml's 40 L/min (DER there from the paper's Fig. 7 speeds) × λ^-2.5 = 52 L/min (areas × λ^-2, Froude velocities × λ^-0.5), rounded down to a catalogue size
    rated_pressure_drop: 35 bar         # PUB: catalogue convention, per land (§7)
    rated_voltage: 10 V                 # EST: standard DDV input (§1.2)
    voltage_range: [-10 V, 10 V]        # EST: §1.2; ρ_sw = u_fm = 3 V sit inside it
    spool_time_constant: 4 ms           # EST: direct-drive valve class (§1.2, §7)

controller:
  sample_time: 10 ms                    # PUB: the paper's 10 ms (§5.3), kept (see the gain scaling above)
  axis_sample_time: 1 ms                # EST: as pc05.yaml, the axis controllers' 1 kHz for the cylinder loops
  impedance:
    mass: [137 kg, 137 kg, 169]         # DER: the paper's M_t = 100 (PUB §5.2) × 1.372 (moving mass) on x4, z4; × 1.372 × 1.235 (reach²) on θ_O4, kg m^2
    damping: [6850, 6850, 8450]         # DER: 50 M_t (N s/m, N m s/rad): ζ = 2.5 at ω_n = 10 rad/s, the paper's B_t = 5000 ratio
    stiffness: [13700, 13700, 16900]    # DER: 100 M_t (N/m, N m/rad): ω_n = 10 rad/s, the paper's K_t = 10000 ratio
    switching_gain: 0                   # PUB: Q = 0 (Remark 3: the switching term may be omitted)
    tuning_gain_max: [1372, 1372, 1694] # DER: the paper's K_max = 1000 (PUB) scaled as B_t (a damping: mass × frequency, frequency unchanged)
    tuning_width: 20                    # PUB: δ_i = 20 (m/s, rad/s; see paper-notes on its units); velocities unchanged without time scaling
  hydraulic:
    surface: { c1: 100, c2: 20 }        # PUB: c1 = 100, c2 = 20, the poles {-10, -10} of eq. 37 on the mass-normalised surface (independent of M)
    switching_gain: 3 V                 # PUB: ρ_sw = 3; the valves are sized to the machine, so volts carry over
    fuzzy_gain: 3 V                     # PUB: u_fm = 3
    boundary_layer: sampled             # DER: the paper's γ_t = 0.1 (PUB) is far thinner than S moves in one 10 ms sample; the sampled-data layer instead (paper-notes, eqs. 40-41)
  observer:
    l1: -70                             # PUB: paper §5.2; poles -35 ± 35.7j, 3.5× the surface
    l2: 2500                            # PUB
    mu: 5 m/s                           # PUB: μ = 5; velocities unchanged without time scaling
    gamma_e: 0.01 m                     # PUB: γ_e = 0.01; kept, as the 12-bit encoder resolution on the cylinder (~0.3 mm) stays far below it
  # The baselines the paper's claims are judged against (not in the paper; EST).
  position:                             # the "pure position controller" (paper §5.2, its Refs. [2, 4]): joint computed-torque PD
    natural_frequency: 10 rad/s         # EST: the target impedance's ω_n and the surface poles, as in pc05.yaml
    damping_ratio: 1.0                  # EST: critically damped
  hybrid:                               # hybrid position/force control (paper §1)
    force_axes: [z4]                    # EST: force control normal to the ground, position control along the cut
    contact_threshold: 690 N            # DER: pc05.yaml's EST 500 N × 1.372 (moving mass)
    release_threshold: 270 N            # DER: pc05.yaml's EST 200 N × 1.372, rounded down
    force_integral_gain: 5 1/s          # EST: as pc05.yaml (static force error removed within ~0.5 s); no time scaling
    force_damping: 6850 N s/m           # DER: the target impedance's B_t on z4, for a like-for-like comparison
  # What the laws must tolerate (ratios of the machine's value to this spec's): the cylinder
  # loops are designed for the upper valve-gain bound and `excavator check` verifies them at
  # every corner of the box (paper-notes, "the cylinder loops' margins").
  uncertainty:
    valve_gain: [0.5, 2]                # EST: the parameter notes' ranges, as pc05.yaml
    bulk_modulus: [0.7, 1.4]            # EST: the parameter notes' ranges, as pc05.yaml
    moving_mass: [0.7, 1.3]             # EST: the parameter notes' ranges, as pc05.yaml
  weight_tare: 1 s                      # EST: as pc05.yaml, the dig's opening hold

can:
  bitrate: 250 kbit/s                   # EST: the paper's 250 kbit/s (PUB §5.3)
  # EST: the mini's CAN layout is not published. As on the paper's machine (§5.1) the axis
  # controllers close the cylinder loops (observers and sliding controllers at the axis sample
  # time) and the PC closes the impedance loop: each 10 ms the axis controllers report joint
  # angle, ram force (mean over the sample), observer velocity and pressures, and the PC
  # sends each cylinder's position, velocity, acceleration and force set-points and the enable
  # its watchdog clears.
  # Ranges: ±120 kN covers the boom's 66 kN at supply pressure; positions 0-0.6 m its strokes.
  messages:
    - name: boom_status
      id: 0x181
      length: 8
      cycle_time: 10 ms
      direction: sensor
      signals:
        - { name: boom_angle, carries: joint_angle.boom, start_bit: 0, length: 16, byte_order: little_endian, signed: true, scale: 0.0001 rad, range: [-3 rad, 3 rad] }
        - { name: boom_ram_force, carries: ram_force.boom, start_bit: 16, length: 16, byte_order: little_endian, signed: true, scale: 4 N, range: [-120 kN, 120 kN] }
        - { name: boom_piston_velocity, carries: piston_velocity.boom, start_bit: 32, length: 16, byte_order: little_endian, signed: true, scale: 0.0001 m/s, range: [-3 m/s, 3 m/s] }
        - { name: boom_head_pressure, carries: head_pressure.boom, start_bit: 48, length: 16, byte_order: little_endian, signed: false, scale: 0.01 bar, range: [0 bar, 250 bar] }
    - name: arm_status
      id: 0x182
      length: 8
      cycle_time: 10 ms
      direction: sensor
      signals:
        - { name: arm_angle, carries: joint_angle.arm, start_bit: 0, length: 16, byte_order: little_endian, signed: true, scale: 0.0001 rad, range: [-3 rad, 3 rad] }
        - { name: arm_ram_force, carries: ram_force.arm, start_bit: 16, length: 16, byte_order: little_endian, signed: true, scale: 4 N, range: [-120 kN, 120 kN] }
        - { name: arm_piston_velocity, carries: piston_velocity.arm, start_bit: 32, length: 16, byte_order: little_endian, signed: true, scale: 0.0001 m/s, range: [-3 m/s, 3 m/s] }
        - { name: arm_head_pressure, carries: head_pressure.arm, start_bit: 48, length: 16, byte_order: little_endian, signed: false, scale: 0.01 bar, range: [0 bar, 250 bar] }
    - name: bucket_status
      id: 0x183
      length: 8
      cycle_time: 10 ms
      direction: sensor
      signals:
        - { name: bucket_angle, carries: joint_angle.bucket, start_bit: 0, length: 16, byte_order: little_endian, signed: true, scale: 0.0001 rad, range: [-3 rad, 3 rad] }
        - { name: bucket_ram_force, carries: ram_force.bucket, start_bit: 16, length: 16, byte_order: little_endian, signed: true, scale: 4 N, range: [-120 kN, 120 kN] }
        - { name: bucket_piston_velocity, carries: piston_velocity.bucket, start_bit: 32, length: 16, byte_order: little_endian, signed: true, scale: 0.0001 m/s, range: [-3 m/s, 3 m/s] }
        - { name: bucket_head_pressure, carries: head_pressure.bucket, start_bit: 48, length: 16, byte_order: little_endian, signed: false, scale: 0.01 bar, range: [0 bar, 250 bar] }
    - name: rod_pressures
      id: 0x184
      length: 8
      cycle_time: 10 ms
      direction: sensor
      signals:
        - { name: boom_rod_pressure, carries: rod_pressure.boom, start_bit: 0, length: 16, byte_order: little_endian, signed: false, scale: 0.01 bar, range: [0 bar, 250 bar] }
        - { name: arm_rod_pressure, carries: rod_pressure.arm, start_bit: 16, length: 16, byte_order: little_endian, signed: false, scale: 0.01 bar, range: [0 bar, 250 bar] }
        - { name: bucket_rod_pressure, carries: rod_pressure.bucket, start_bit: 32, length: 16, byte_order: little_endian, signed: false, scale: 0.01 bar, range: [0 bar, 250 bar] }
        - { name: supply, carries: supply_pressure, start_bit: 48, length: 16, byte_order: little_endian, signed: false, scale: 0.01 bar, range: [0 bar, 250 bar] }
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
        - { name: boom_position_setpoint, carries: position_setpoint.boom, start_bit: 0, length: 16, byte_order: little_endian, signed: false, scale: 0.00001 m, range: [0 m, 0.6 m] }
        - { name: boom_velocity_setpoint, carries: velocity_setpoint.boom, start_bit: 16, length: 16, byte_order: little_endian, signed: true, scale: 0.0001 m/s, range: [-3 m/s, 3 m/s] }
        - { name: boom_acceleration_setpoint, carries: acceleration_setpoint.boom, start_bit: 32, length: 16, byte_order: little_endian, signed: true, scale: 0.001 m/s^2, range: [-30 m/s^2, 30 m/s^2] }
        - { name: boom_force_setpoint, carries: force_setpoint.boom, start_bit: 48, length: 16, byte_order: little_endian, signed: true, scale: 4 N, range: [-120 kN, 120 kN] }
    - name: arm_setpoint
      id: 0x202
      length: 8
      cycle_time: 10 ms
      direction: command
      signals:
        - { name: arm_position_setpoint, carries: position_setpoint.arm, start_bit: 0, length: 16, byte_order: little_endian, signed: false, scale: 0.00001 m, range: [0 m, 0.6 m] }
        - { name: arm_velocity_setpoint, carries: velocity_setpoint.arm, start_bit: 16, length: 16, byte_order: little_endian, signed: true, scale: 0.0001 m/s, range: [-3 m/s, 3 m/s] }
        - { name: arm_acceleration_setpoint, carries: acceleration_setpoint.arm, start_bit: 32, length: 16, byte_order: little_endian, signed: true, scale: 0.001 m/s^2, range: [-30 m/s^2, 30 m/s^2] }
        - { name: arm_force_setpoint, carries: force_setpoint.arm, start_bit: 48, length: 16, byte_order: little_endian, signed: true, scale: 4 N, range: [-120 kN, 120 kN] }
    - name: bucket_setpoint
      id: 0x203
      length: 8
      cycle_time: 10 ms
      direction: command
      signals:
        - { name: bucket_position_setpoint, carries: position_setpoint.bucket, start_bit: 0, length: 16, byte_order: little_endian, signed: false, scale: 0.00001 m, range: [0 m, 0.6 m] }
        - { name: bucket_velocity_setpoint, carries: velocity_setpoint.bucket, start_bit: 16, length: 16, byte_order: little_endian, signed: true, scale: 0.0001 m/s, range: [-3 m/s, 3 m/s] }
        - { name: bucket_acceleration_setpoint, carries: acceleration_setpoint.bucket, start_bit: 32, length: 16, byte_order: little_endian, signed: true, scale: 0.001 m/s^2, range: [-30 m/s^2, 30 m/s^2] }
        - { name: bucket_force_setpoint, carries: force_setpoint.bucket, start_bit: 48, length: 16, byte_order: little_endian, signed: true, scale: 4 N, range: [-120 kN, 120 kN] }
    - name: emergency_stop
      id: 0x080
      length: 1
      cycle_time: 100 ms
      direction: sensor
      signals:
        - { name: stop, carries: emergency_stop, start_bit: 0, length: 1, byte_order: little_endian, signed: false, scale: 1, range: [0, 1] }
