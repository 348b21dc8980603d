# machine-specs/pc05.yaml with its linkage read from a URDF instead of written out: the
# base of the URDF cases of the invalid-spec corpus, and the check that both routes give
# the same machine. Generated from pc05.yaml by tests/tests/corpus.rs (UPDATE_SNAPSHOTS=1).

machine:
  name: pc05_urdf
  description: Komatsu PC05-7 robotic mini-excavator (1.5 t), ACFR University of Sydney; surrogate linkage
  gravity: [0, 0, -9.81 m/s^2]          # EST: standard gravity, machine standing level

linkage:
  urdf: datasheet_urdf_depth_missed.urdf                       # the linkage of machine-specs/pc05.yaml, as a URDF
  joints: { boom: boom_joint, arm: arm_joint, bucket: bucket_joint }
  tip_frame: bucket_tip

cylinders:
  boom:
    base_pin: { link: base_link, at: [0.3715 m, 0.6240 m] }  # DER: C = (0.135, -0.264) m from the boom foot (§2.1) × λ, plus the boom-foot origin
    rod_pin: { link: boom_link, at: [0.9225 m, 0.2502 m] }   # DER: D = (1.025, 0.278) m × λ
    bore: 60 mm                         # EST: §1.2, sized for A1·P_S ≈ 3× the static boom load
    rod_diameter: 35 mm                 # EST: §1.2
    stroke: 0.36 m                      # DER: eXact stroke 0.400 m (§2.1 length range) × λ
    retracted_length: 0.8145 m          # DER: eXact minimum pin-to-pin length 0.905 m × λ
    hose_volume: 0.1 L                  # EST: 1-2 m of 3/8" hose per chamber (§1.2)
    moving_mass: 1.5e4 kg               # DER: D22/(∂l/∂θ2)² of the scaled arm (§1.2); the controller's nominal M
    friction:
      coulomb: 200 N                    # EST: 50-60 mm bore mobile cylinders (§1.2)
      viscous: 2000 N s/m               # EST: §1.2
      breakaway: 240 N                  # EST: the MathWorks model's breakaway/Coulomb ratio 1.2 (PUB, §3.3)
      breakaway_velocity: 0.01 m/s      # PUB: MathWorks model (§3.3)
    load_pin: true                      # PUB: load pins at the cylinder rod eyes (paper §4.1)
  arm:
    base_pin: { link: boom_link, at: [0.8793 m, 0.6633 m] }  # DER: E = (0.977, 0.737) m × λ
    rod_pin: { link: arm_link, at: [-0.2259 m, 0.1422 m] }   # DER: F = (-0.251, 0.158) m × λ
    bore: 55 mm                         # EST: §1.2 (arm digging force ≈ 7-8 kN)
    rod_diameter: 35 mm                 # EST: §1.2
    stroke: 0.46 m                      # DER: eXact 0.510 m × λ; consistent with the paper's 0.07-0.17 m arm test (PUB §5.2)
    retracted_length: 0.9414 m          # DER: eXact 1.046 m × λ
    hose_volume: 0.1 L                  # EST: §1.2
    moving_mass: 1.5e3 kg               # DER: §1.2
    friction:
      coulomb: 200 N                    # EST
      viscous: 2000 N s/m               # EST
      breakaway: 240 N                  # EST, ratio 1.2 (PUB §3.3)
      breakaway_velocity: 0.01 m/s      # PUB §3.3
    load_pin: true                      # PUB
  bucket:
    base_pin: { link: arm_link, at: [-0.1206 m, 0.2880 m] }  # DER: G = (-0.134, 0.320) m × λ
    four_bar:
      h_link_pivot: { link: arm_link, at: [0.792 m, 0 m] }       # DER: J = (0.880, 0) m × λ
      h_link_length: 0.216 m                                # DER: |HJ| = 0.240 m × λ
      bucket_link_pin: { link: bucket_link, at: [-0.0126 m, 0.1476 m] }  # DER: K = (-0.014, 0.164) m × λ
      bucket_link_length: 0.216 m                           # DER: |HK| = 0.240 m × λ
      assembly: left                    # DER: the closure that reproduces eXact's 0.84-1.26 m length range
    bore: 55 mm                         # EST: §1.2
    rod_diameter: 30 mm                 # EST: §1.2
    stroke: 0.38 m                      # DER: eXact 0.420 m × λ
    retracted_length: 0.756 m           # DER: eXact 0.840 m × λ
    hose_volume: 0.1 L                  # EST
    moving_mass: 300 kg                 # DER: §1.2
    friction:
      coulomb: 200 N                    # EST
      viscous: 2000 N s/m               # EST
      breakaway: 240 N                  # EST
      breakaway_velocity: 0.01 m/s      # PUB §3.3
    load_pin: true                      # PUB

hydraulics:
  supply_pressure: 160 bar              # EST: main-relief band of 1-2 t minis (§1.2); the PC05 ran from an accumulator
  tank_pressure: 0 bar                  # PUB: eq. 25 returns to zero pressure
  relief_pressure: 175 bar              # EST: relief set just above the supply band
  bulk_modulus: 1.0 GPa                 # EST: effective value with hoses (§1.2, §7)
  internal_leakage: 5e-13 m^3/(s Pa)    # EST: a worn piston seal, 0.3-0.6 L/min at 100 bar (§1.2)
  valve:                                # PUB: direct-drive servovalves with spool position control (paper §4.1)
    rated_flow: 40 L/min                # DER: the paper's {-10, -10} response to its 0.1 m arm steps (Fig. 7) peaks at 0.37 m/s, more than the notes' 20 L/min valve gives (0.27 m/s); 40 L/min is K = 3.6e-8, the top of the notes' range (§1.2)
    rated_pressure_drop: 35 bar         # PUB: catalogue convention, per land (§7)
    rated_voltage: 10 V                 # EST: standard DDV input (§1.2)
    voltage_range: [-10 V, 10 V]        # EST: §1.2; the paper's ρ_sw = u_fm = 3 V sit inside it
    spool_time_constant: 4 ms           # EST: direct-drive valve class (§1.2); the paper neglects it

controller:
  sample_time: 10 ms                    # PUB: paper §5.3 (the PC's impedance loop)
  axis_sample_time: 1 ms                # EST: the digital axis controllers close the cylinder loops (paper §5.1); 1 kHz keeps the oil-column resonance (√(|a12|/M): 29-319 rad/s over the reachable poses, `excavator check`) below the sample rate
  impedance:
    mass: 100                           # PUB: M_t = 100 I3 (paper §5.2)
    damping: 5000                       # PUB: B_t = 5000 I3
    stiffness: 10000                    # PUB: K_t = 10000 I3
    switching_gain: 0                   # PUB: Q = 0 (Remark 3: the switching term may be omitted)
    tuning_gain_max: 1000               # PUB: K_i,max = 1000
    tuning_width: 20                    # PUB: δ_i = 20 (see paper-notes on its units)
  hydraulic:
    surface: { c1: 100, c2: 20 }        # PUB: c1 = 100, c2 = 20, the poles {-10, -10} of eq. 37 on the mass-normalised surface
    switching_gain: 3 V                 # PUB: ρ_sw = 3
    fuzzy_gain: 3 V                     # PUB: u_fm = 3
    boundary_layer: sampled             # DER: the paper's γ_t = 0.1 (PUB) is far thinner than S moves in one 10 ms sample; the sampled-data layer instead (paper-notes, eqs. 40-41)
  observer:
    l1: -70                             # PUB: paper §5.2
    l2: 2500                            # PUB
    mu: 5 m/s                           # PUB: μ = 5
    gamma_e: 0.01 m                     # PUB: γ_e = 0.01
  # The baselines the paper's claims are judged against (not in the paper; EST).
  position:                             # the "pure position controller" (paper §5.2, its Refs. [2, 4]): joint computed-torque PD
    natural_frequency: 10 rad/s         # EST: the bandwidth of the target impedance (ω_n = 10 rad/s) and of the cylinder surface poles
    damping_ratio: 1.0                  # EST: critically damped
  hybrid:                               # hybrid position/force control (paper §1)
    force_axes: [z4]                    # EST: force control normal to the ground, position control along the cut
    contact_threshold: 500 N            # EST: well above the load-pin noise, well below the 3.4 kN digging force (PUB §5.2)
    release_threshold: 200 N            # EST
    force_integral_gain: 5 1/s          # EST: removes the static force error within ~0.5 s
    force_damping: 5000 N s/m           # EST: the target impedance's B_t, for a like-for-like comparison
  # What the laws must tolerate (ratios of the machine's value to this spec's): the cylinder
  # loops are designed for the upper valve-gain bound and `excavator check` verifies them at
  # every corner of the box (paper-notes, "the cylinder loops' margins").
  uncertainty:
    valve_gain: [0.5, 2]                # EST: the valve flow constant's range, 0.9e-8 to 3.6e-8 about 1.8e-8 (parameter notes §1.2)
    bulk_modulus: [0.7, 1.4]            # EST: β_e 0.7 to 1.4 GPa about 1.0 GPa (parameter notes §1.2)
    moving_mass: [0.7, 1.3]             # EST: the arm axis's 1.2e3 to 1.9e3 kg about 1.5e3 (parameter notes §1.2), rounded out to ±30 %
  # The arm's weight calibrated at rest: for this long after a start the bucket hangs free
  # and whatever load the observer reads is weight, its ratio to this spec's fitted within
  # moving_mass above, so that a heavier or lighter machine does not read its own weight as
  # a contact force (paper-notes, "eq. 7: the weight tare"). Every task starts with the
  # bucket in the air.
  weight_tare: 1 s                      # EST: the dig's opening hold; the contact observer settles in 0.3 s

datasheet:
  tolerance: 3 %
  max_digging_depth: 2.16 m

can:
  bitrate: 250 kbit/s                   # PUB: paper §5.3
  # EST: the PC05's CAN layout is not published. As on the paper's machine (§5.1) the axis
  # controllers close the cylinder loops (observers and sliding controllers at the axis sample
  # time) and the PC closes the impedance loop: each 10 ms the axis controllers report joint
  # angle, ram force (mean over the sample), observer velocity and pressures, and the PC
  # sends each cylinder's position, velocity, acceleration and force set-points and the enable
  # its watchdog clears.
  # Ranges: ±60 kN covers A1·P_S = 45 kN of the boom cylinder; positions 0-0.6 m the 0.46 m arm stroke.
  messages:
    - name: boom_status
      id: 0x181
      length: 8
      cycle_time: 10 ms
      direction: sensor
      signals:
        - { name: boom_angle, carries: joint_angle.boom, start_bit: 0, length: 16, byte_order: little_endian, signed: true, scale: 0.0001 rad, range: [-3 rad, 3 rad] }
        - { name: boom_ram_force, carries: ram_force.boom, start_bit: 16, length: 16, byte_order: little_endian, signed: true, scale: 2 N, range: [-60 kN, 60 kN] }
        - { name: boom_piston_velocity, carries: piston_velocity.boom, start_bit: 32, length: 16, byte_order: little_endian, signed: true, scale: 0.0001 m/s, range: [-3 m/s, 3 m/s] }
        - { name: boom_head_pressure, carries: head_pressure.boom, start_bit: 48, length: 16, byte_order: little_endian, signed: false, scale: 0.01 bar, range: [0 bar, 250 bar] }
    - name: arm_status
      id: 0x182
      length: 8
      cycle_time: 10 ms
      direction: sensor
      signals:
        - { name: arm_angle, carries: joint_angle.arm, start_bit: 0, length: 16, byte_order: little_endian, signed: true, scale: 0.0001 rad, range: [-3 rad, 3 rad] }
        - { name: arm_ram_force, carries: ram_force.arm, start_bit: 16, length: 16, byte_order: little_endian, signed: true, scale: 2 N, range: [-60 kN, 60 kN] }
        - { name: arm_piston_velocity, carries: piston_velocity.arm, start_bit: 32, length: 16, byte_order: little_endian, signed: true, scale: 0.0001 m/s, range: [-3 m/s, 3 m/s] }
        - { name: arm_head_pressure, carries: head_pressure.arm, start_bit: 48, length: 16, byte_order: little_endian, signed: false, scale: 0.01 bar, range: [0 bar, 250 bar] }
    - name: bucket_status
      id: 0x183
      length: 8
      cycle_time: 10 ms
      direction: sensor
      signals:
        - { name: bucket_angle, carries: joint_angle.bucket, start_bit: 0, length: 16, byte_order: little_endian, signed: true, scale: 0.0001 rad, range: [-3 rad, 3 rad] }
        - { name: bucket_ram_force, carries: ram_force.bucket, start_bit: 16, length: 16, byte_order: little_endian, signed: true, scale: 2 N, range: [-60 kN, 60 kN] }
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
        - { name: boom_force_setpoint, carries: force_setpoint.boom, start_bit: 48, length: 16, byte_order: little_endian, signed: true, scale: 2 N, range: [-60 kN, 60 kN] }
    - name: arm_setpoint
      id: 0x202
      length: 8
      cycle_time: 10 ms
      direction: command
      signals:
        - { name: arm_position_setpoint, carries: position_setpoint.arm, start_bit: 0, length: 16, byte_order: little_endian, signed: false, scale: 0.00001 m, range: [0 m, 0.6 m] }
        - { name: arm_velocity_setpoint, carries: velocity_setpoint.arm, start_bit: 16, length: 16, byte_order: little_endian, signed: true, scale: 0.0001 m/s, range: [-3 m/s, 3 m/s] }
        - { name: arm_acceleration_setpoint, carries: acceleration_setpoint.arm, start_bit: 32, length: 16, byte_order: little_endian, signed: true, scale: 0.001 m/s^2, range: [-30 m/s^2, 30 m/s^2] }
        - { name: arm_force_setpoint, carries: force_setpoint.arm, start_bit: 48, length: 16, byte_order: little_endian, signed: true, scale: 2 N, range: [-60 kN, 60 kN] }
    - name: bucket_setpoint
      id: 0x203
      length: 8
      cycle_time: 10 ms
      direction: command
      signals:
        - { name: bucket_position_setpoint, carries: position_setpoint.bucket, start_bit: 0, length: 16, byte_order: little_endian, signed: false, scale: 0.00001 m, range: [0 m, 0.6 m] }
        - { name: bucket_velocity_setpoint, carries: velocity_setpoint.bucket, start_bit: 16, length: 16, byte_order: little_endian, signed: true, scale: 0.0001 m/s, range: [-3 m/s, 3 m/s] }
        - { name: bucket_acceleration_setpoint, carries: acceleration_setpoint.bucket, start_bit: 32, length: 16, byte_order: little_endian, signed: true, scale: 0.001 m/s^2, range: [-30 m/s^2, 30 m/s^2] }
        - { name: bucket_force_setpoint, carries: force_setpoint.bucket, start_bit: 48, length: 16, byte_order: little_endian, signed: true, scale: 2 N, range: [-60 kN, 60 kN] }
    - name: emergency_stop
      id: 0x080
      length: 1
      cycle_time: 100 ms
      direction: sensor
      signals:
        - { name: stop, carries: emergency_stop, start_bit: 0, length: 1, byte_order: little_endian, signed: false, scale: 1, range: [0, 1] }
