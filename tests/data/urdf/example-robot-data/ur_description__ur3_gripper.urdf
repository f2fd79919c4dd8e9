<!-- Dynamics-only copy of example-robot-data ur_description/urdf/ur3_gripper.urdf (licence: BSD), written by kane's scripts/pinocchio/urdf_example_robot_data.py: visuals, collisions, materials, gazebo and transmission elements and comments removed. -->
<robot name="ur3">
<link name="base_link"><inertial><mass value="2.0" /><origin rpy="0 0 0" xyz="0.0 0.0 0.0" /><inertia ixx="0.0030531654454" ixy="0.0" ixz="0.0" iyy="0.0030531654454" iyz="0.0" izz="0.005625" /></inertial></link>
<joint name="shoulder_pan_joint" type="revolute"><parent link="base_link" /><child link="shoulder_link" /><origin rpy="0.0 0.0 0.0" xyz="0.0 0.0 0.1519" /><axis xyz="0 0 1" /><limit effort="330.0" lower="-3.14159265" upper="3.14159265" velocity="2.16" /><dynamics damping="0.0" friction="0.0" /></joint>
<link name="shoulder_link"><inertial><mass value="2.0" /><origin rpy="0 0 0" xyz="0.0 0.0 0.0" /><inertia ixx="0.0080931634294" ixy="0.0" ixz="0.0" iyy="0.0080931634294" iyz="0.0" izz="0.005625" /></inertial></link>
<joint name="shoulder_lift_joint" type="revolute"><parent link="shoulder_link" /><child link="upper_arm_link" /><origin rpy="0.0 1.570796325 0.0" xyz="0.0 0.1198 0.0" /><axis xyz="0 1 0" /><limit effort="330.0" lower="-3.14159265" upper="3.14159265" velocity="2.16" /><dynamics damping="0.0" friction="0.0" /></joint>
<link name="upper_arm_link"><inertial><mass value="3.42" /><origin rpy="0 0 0" xyz="0.0 0.0 0.121825" /><inertia ixx="0.0217284832211" ixy="0.0" ixz="0.0" iyy="0.0217284832211" iyz="0.0" izz="0.00961875" /></inertial></link>
<joint name="elbow_joint" type="revolute"><parent link="upper_arm_link" /><child link="forearm_link" /><origin rpy="0.0 0.0 0.0" xyz="0.0 -0.0925 0.24365" /><axis xyz="0 1 0" /><limit effort="150.0" lower="-3.14159265" upper="3.14159265" velocity="3.15" /><dynamics damping="0.0" friction="0.0" /></joint>
<link name="forearm_link"><inertial><mass value="1.26" /><origin rpy="0 0 0" xyz="0.0 0.0 0.106625" /><inertia ixx="0.00654680644378" ixy="0.0" ixz="0.0" iyy="0.00654680644378" iyz="0.0" izz="0.00354375" /></inertial></link>
<joint name="wrist_1_joint" type="revolute"><parent link="forearm_link" /><child link="wrist_1_link" /><origin rpy="0.0 1.570796325 0.0" xyz="0.0 0.0 0.21325" /><axis xyz="0 1 0" /><limit effort="54.0" lower="-3.14159265" upper="3.14159265" velocity="3.2" /><dynamics damping="0.0" friction="0.0" /></joint>
<link name="wrist_1_link"><inertial><mass value="0.8" /><origin rpy="0 0 0" xyz="0.0 0.0 0.0" /><inertia ixx="0.002084999166" ixy="0.0" ixz="0.0" iyy="0.002084999166" iyz="0.0" izz="0.00225" /></inertial></link>
<joint name="wrist_2_joint" type="revolute"><parent link="wrist_1_link" /><child link="wrist_2_link" /><origin rpy="0.0 0.0 0.0" xyz="0.0 0.08505 0.0" /><axis xyz="0 0 1" /><limit effort="54.0" lower="-3.14159265" upper="3.14159265" velocity="3.2" /><dynamics damping="0.0" friction="0.0" /></joint>
<link name="wrist_2_link"><inertial><mass value="0.8" /><origin rpy="0 0 0" xyz="0.0 0.0 0.0" /><inertia ixx="0.002084999166" ixy="0.0" ixz="0.0" iyy="0.002084999166" iyz="0.0" izz="0.00225" /></inertial></link>
<joint name="wrist_3_joint" type="revolute"><parent link="wrist_2_link" /><child link="wrist_3_link" /><origin rpy="0.0 0.0 0.0" xyz="0.0 0.0 0.08535" /><axis xyz="0 1 0" /><limit effort="54.0" lower="-3.14159265" upper="3.14159265" velocity="3.2" /><dynamics damping="0.0" friction="0.0" /></joint>
<link name="wrist_3_link"><inertial><mass value="0.35" /><origin rpy="0 0 0" xyz="0.0 0.0 0.0" /><inertia ixx="0.000912187135125" ixy="0.0" ixz="0.0" iyy="0.000912187135125" iyz="0.0" izz="0.000984375" /></inertial></link>
<joint name="ee_fixed_joint" type="fixed"><parent link="wrist_3_link" /><child link="ee_link" /><origin rpy="0.0 0.0 1.570796325" xyz="0.0 0.0819 0.0" /></joint>
<link name="ee_link"><inertial><mass value="0.0" /><origin rpy="0 0 0" xyz="0 0 0" /><inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0" /></inertial></link>
<link name="base"><inertial><mass value="0.0" /><origin rpy="0 0 0" xyz="0 0 0" /><inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0" /></inertial></link>
<joint name="base_link-base_fixed_joint" type="fixed"><origin rpy="0 0 -3.14159265" xyz="0 0 0" /><parent link="base_link" /><child link="base" /></joint>
<link name="tool0"><inertial><mass value="0.0" /><origin rpy="0 0 0" xyz="0 0 0" /><inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0" /></inertial></link>
<joint name="wrist_3_link-tool0_fixed_joint" type="fixed"><origin rpy="-1.570796325 0 0" xyz="0 0.0823 0" /><parent link="wrist_3_link" /><child link="tool0" /></joint>
<link name="world" />
<joint name="world_joint" type="fixed"><parent link="world" /><child link="base_link" /><origin rpy="0.0 0.0 0.0" xyz="0.0 0.0 0.0" /></joint>
</robot>
