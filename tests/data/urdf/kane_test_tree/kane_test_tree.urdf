<?xml version="1.0"?>
<!-- A synthetic tree written for kane's tests (no upstream; same licence as
     kane). It exercises what the vendored robots do not: continuous and
     prismatic joints, oblique axes (not unit length), rotated joint origins,
     rotated inertial frames with products of inertia, a massive link welded
     by a fixed joint, a massless frame between two moving joints, and a
     branch. Numbers are arbitrary but physical. -->
<robot name="kane_test_tree">
  <link name="torso">
    <inertial>
      <origin xyz="0.02 -0.01 0.05" rpy="0.1 -0.2 0.3"/>
      <mass value="8.0"/>
      <inertia ixx="0.30" ixy="0.01" ixz="-0.02" iyy="0.25" iyz="0.015" izz="0.20"/>
    </inertial>
    <visual><geometry><box size="0.3 0.2 0.4"/></geometry></visual>
  </link>
  <link name="battery">
    <inertial>
      <origin xyz="0.0 0.03 -0.02" rpy="0 0 0.4"/>
      <mass value="1.5"/>
      <inertia ixx="0.004" ixy="0" ixz="0" iyy="0.006" iyz="0" izz="0.008"/>
    </inertial>
  </link>
  <joint name="battery_mount" type="fixed">
    <parent link="torso"/><child link="battery"/>
    <origin xyz="-0.05 0.0 -0.1" rpy="0.0 0.3 0.0"/>
  </joint>

  <!-- arm: continuous shoulder, oblique revolute elbow, prismatic telescope -->
  <link name="upper_arm">
    <inertial>
      <origin xyz="0.0 0.0 -0.15" rpy="0.05 0.0 -0.1"/>
      <mass value="2.0"/>
      <inertia ixx="0.016" ixy="0.0005" ixz="0.0002" iyy="0.015" iyz="-0.0003" izz="0.002"/>
    </inertial>
  </link>
  <joint name="shoulder" type="continuous">
    <parent link="torso"/><child link="upper_arm"/>
    <origin xyz="0.0 0.15 0.18" rpy="1.5707963267948966 0 0.2"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="elbow_frame"/>
  <joint name="elbow_offset" type="fixed">
    <parent link="upper_arm"/><child link="elbow_frame"/>
    <origin xyz="0.0 0.01 -0.3" rpy="0 0.25 0"/>
  </joint>
  <link name="forearm">
    <inertial>
      <origin xyz="0.12 0.0 0.0" rpy="0 0 0"/>
      <mass value="1.2"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.008" iyz="0.0001" izz="0.008"/>
    </inertial>
  </link>
  <joint name="elbow" type="revolute">
    <parent link="elbow_frame"/><child link="forearm"/>
    <origin xyz="0.02 0.0 0.0" rpy="0.3 -0.1 0.7"/>
    <axis xyz="0.3 -0.4 1.2"/>
    <limit lower="-2.0" upper="2.0" effort="40" velocity="3"/>
  </joint>
  <link name="telescope">
    <inertial>
      <origin xyz="0.05 0.01 0.0" rpy="0.2 0.1 0"/>
      <mass value="0.4"/>
      <inertia ixx="0.0002" ixy="0" ixz="0" iyy="0.0009" iyz="0" izz="0.0009"/>
    </inertial>
  </link>
  <joint name="telescope_slide" type="prismatic">
    <parent link="forearm"/><child link="telescope"/>
    <origin xyz="0.24 0.0 0.0" rpy="0 0 0"/>
    <axis xyz="2 0.2 0"/>
    <limit lower="0" upper="0.1" effort="100" velocity="0.5"/>
  </joint>
  <link name="tool">
    <inertial>
      <origin xyz="0 0 0.01"/>
      <mass value="0.3"/>
      <inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="0.0001"/>
    </inertial>
  </link>
  <joint name="tool_mount" type="fixed">
    <parent link="telescope"/><child link="tool"/>
    <origin xyz="0.1 0 0" rpy="0 1.5707963267948966 0"/>
  </joint>

  <!-- leg: a vertical slider, then a hinge about a negative axis -->
  <link name="thigh">
    <inertial>
      <origin xyz="0 0 -0.2"/>
      <mass value="3.0"/>
      <inertia ixx="0.04" ixy="0" ixz="0" iyy="0.04" iyz="0" izz="0.003"/>
    </inertial>
  </link>
  <joint name="hip_slide" type="prismatic">
    <parent link="torso"/><child link="thigh"/>
    <origin xyz="0.0 -0.1 -0.2" rpy="0 0 -0.5"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.05" upper="0.05" effort="500" velocity="1"/>
  </joint>
  <link name="shank">
    <inertial>
      <origin xyz="0.0 0.0 -0.18" rpy="0 0.1 0"/>
      <mass value="1.1"/>
      <inertia ixx="0.012" ixy="0.0001" ixz="0" iyy="0.011" iyz="0" izz="0.0012"/>
    </inertial>
  </link>
  <joint name="knee" type="revolute">
    <parent link="thigh"/><child link="shank"/>
    <origin xyz="0.0 0.0 -0.4" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-2.5" upper="0" effort="60" velocity="5"/>
  </joint>
</robot>
