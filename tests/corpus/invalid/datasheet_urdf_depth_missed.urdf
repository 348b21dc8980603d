<?xml version="1.0"?>
<!-- The PC05 surrogate linkage of machine-specs/pc05.yaml as a URDF: the same joints, frames
     and mass properties (see that file for the source of every number). The bodies are
     planar in x-z; the joints turn about -y, so a positive angle is counterclockwise seen
     from the machine's left side, as in docs/conventions.md. The in-plane moments
     (ixx, izz) are EST: a plate in the x-z plane has iyy = ixx + izz; izz is raised by 5 %
     of iyy for the plate's thickness. -->
<robot name="pc05">
  <link name="base_link"/>
  <link name="boom_link">
    <inertial>
      <origin xyz="0.923 0 0.346" rpy="0 0 0"/>
      <mass value="165.7"/>
      <inertia ixx="4.0" ixy="0" ixz="0" iyy="40.0" iyz="0" izz="38.0"/>
    </inertial>
  </link>
  <link name="arm_link">
    <inertial>
      <origin xyz="0.203 0 0.204" rpy="0 0 0"/>
      <mass value="94.9"/>
      <inertia ixx="1.79" ixy="0" ixz="0" iyy="17.9" iyz="0" izz="17.005"/>
    </inertial>
  </link>
  <link name="bucket_link">
    <inertial>
      <origin xyz="0.260 0 0.149" rpy="0 0 0"/>
      <mass value="38.6"/>
      <inertia ixx="0.178" ixy="0" ixz="0" iyy="1.78" iyz="0" izz="1.691"/>
    </inertial>
  </link>
  <link name="bucket_tip"/>
  <joint name="boom_joint" type="revolute">
    <origin xyz="0.25 0 0.8616" rpy="0 0 0"/>
    <parent link="base_link"/>
    <child link="boom_link"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.452040" upper="1.055924" effort="45000" velocity="1.0"/>
  </joint>
  <joint name="arm_joint" type="revolute">
    <origin xyz="1.845 0 0" rpy="0 0 0"/>
    <parent link="boom_link"/>
    <child link="arm_link"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-2.553417" upper="-0.542797" effort="38000" velocity="1.0"/>
  </joint>
  <joint name="bucket_joint" type="revolute">
    <origin xyz="0.945 0 0" rpy="0 0 0"/>
    <parent link="arm_link"/>
    <child link="bucket_link"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-2.762856" upper="0.715585" effort="38000" velocity="1.5"/>
  </joint>
  <joint name="tip_joint" type="fixed">
    <origin xyz="0.5103 0 0" rpy="0 0 0"/>
    <parent link="bucket_link"/>
    <child link="bucket_tip"/>
  </joint>
</robot>
