<?xml version="1.0"?>
<!-- A ~2 t mini excavator: the digging linkage of the public xuexianlim/eXactMPC arm
     (commit 9fd18aeb), from ../shared/reference/excavator-parameters.md §2 ("the parameter
     notes"), unscaled. machine-specs/mini.yaml is its sidecar (cylinders, hydraulics, gains,
     CAN) and says where the numbers come from in more detail; the labels here are the same:
       PUB  quoted from the notes (§ given), DER  derived by the stated method, EST  estimate.

     Frames (docs/conventions.md): base_link on the ground below the slew axis, x forward,
     z up. Each link frame sits at its proximal pin with x towards the distal pin (the eXact
     convention, §2): boom x from the boom foot B to the arm pin A, arm x from A to the
     bucket pin L, bucket x from L to the tip M. The joints turn about -y, so a positive angle
     is counterclockwise seen from the machine's left side (axis: 1 in YAML terms), and no
     origin has a pitch: the joint angles are eXact's α, β, γ directly.

     Joint limits, DER: the angle where the cylinder is 5 mm from its end of stroke, with the
     cylinder pins of mini.yaml and eXact's pin-to-pin ranges (boom 0.905-1.305 m, arm
     1.046-1.556 m, bucket 0.84-1.26 m, PUB §2.1), solved by bisection on the law of cosines
     (boom, arm) and the two circle intersections of the four-bar (bucket), rounded inwards
     to 0.1 mrad. The same solve with zero margin reproduces eXact's published joint ranges
     (α -0.4737...1.0923, β -2.5848...-0.5103, γ -2.8659...0.7839 rad, PUB §2.1) to 0.1 mrad,
     which checks the pin data and the sign conventions.

     Inertials: mass, CoM and iyy are eXact's mass, CoM and I_zz about the CoM (PUB §2.2;
     eXact's z is normal to the digging plane, which is y here). ixx and izz are EST, as in
     tests/corpus/urdf/pc05.urdf: a plate in the x-z plane has iyy = ixx + izz; ixx = 0.1 iyy
     and izz = 0.95 iyy (izz raised by 5 % of iyy for the plate's thickness). They do not
     enter the planar model.

     effort, DER: A1 * P_S of the cylinder in mini.yaml times its largest moment arm over the
     range (boom 66.37 kN * 0.2965 m, arm 56.55 kN * 0.2966 m, bucket 56.55 kN * 0.1766 m, the
     margins `excavator check` prints), N m. velocity: EST, a nominal 1-1.5 rad/s; the schema
     needs it and the planar model does not use either (the cylinders in mini.yaml bound
     the joint torques and speeds). -->
<robot name="mini">
  <link name="base_link"/>
  <link name="boom_link">
    <inertial>
      <!-- PUB §2.2: 227.343 kg, CoM (1.025, 0.384) m, I_zz 67.768 kg m^2 -->
      <origin xyz="1.025 0 0.384" rpy="0 0 0"/>
      <mass value="227.343"/>
      <inertia ixx="6.7768" ixy="0" ixz="0" iyy="67.768" iyz="0" izz="64.3796"/>
    </inertial>
  </link>
  <link name="arm_link">
    <inertial>
      <!-- PUB §2.2: 130.123 kg, CoM (0.225, 0.227) m, I_zz 30.258 kg m^2 -->
      <origin xyz="0.225 0 0.227" rpy="0 0 0"/>
      <mass value="130.123"/>
      <inertia ixx="3.0258" ixy="0" ixz="0" iyy="30.258" iyz="0" izz="28.7451"/>
    </inertial>
  </link>
  <link name="bucket_link">
    <inertial>
      <!-- PUB §2.2: 53.000 kg, CoM (0.289, 0.166) m, I_zz 3.021 kg m^2 -->
      <origin xyz="0.289 0 0.166" rpy="0 0 0"/>
      <mass value="53.0"/>
      <inertia ixx="0.3021" ixy="0" ixz="0" iyy="3.021" iyz="0" izz="2.8699"/>
    </inertial>
  </link>
  <link name="bucket_tip"/>
  <!-- origin z DER: the ground lies 0.95737 m below the boom foot (eXact yGround, PUB §2.1);
       origin x EST: the boom foot 0.28 m ahead of the slew axis (pc05.yaml's EST 0.25 m
       divided by its scale factor 0.9). Limits DER (see above): boom cylinder 5 mm from its
       retracted end at -0.4553 rad (-26.09 deg), 5 mm from its extended end at 1.0602 rad
       (60.75 deg). -->
  <joint name="boom_joint" type="revolute">
    <origin xyz="0.28 0 0.95737" rpy="0 0 0"/>
    <parent link="base_link"/>
    <child link="boom_link"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.4553" upper="1.0602" effort="19700" velocity="1.0"/>
  </joint>
  <!-- origin PUB: arm pin A at (2.050, 0) m in the boom frame (§2.1). Limits DER: arm
       cylinder 5 mm from its extended end (arm crowded in) at -2.5499 rad (-146.10 deg),
       5 mm from its retracted end at -0.5395 rad (-30.91 deg). -->
  <joint name="arm_joint" type="revolute">
    <origin xyz="2.050 0 0" rpy="0 0 0"/>
    <parent link="boom_link"/>
    <child link="arm_link"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-2.5499" upper="-0.5395" effort="16800" velocity="1.0"/>
  </joint>
  <!-- origin PUB: bucket pin L at (1.050, 0) m in the arm frame (§2.1). Limits DER: bucket
       cylinder 5 mm from its extended end (bucket curled) at -2.7157 rad (-155.60 deg),
       5 mm from its retracted end at 0.7224 rad (41.39 deg). -->
  <joint name="bucket_joint" type="revolute">
    <origin xyz="1.050 0 0" rpy="0 0 0"/>
    <parent link="arm_link"/>
    <child link="bucket_link"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-2.7157" upper="0.7224" effort="9990" velocity="1.5"/>
  </joint>
  <!-- origin PUB: bucket tip M at (0.567, 0) m in the bucket frame (§2.1). -->
  <joint name="tip_joint" type="fixed">
    <origin xyz="0.567 0 0" rpy="0 0 0"/>
    <parent link="bucket_link"/>
    <child link="bucket_tip"/>
  </joint>
</robot>
