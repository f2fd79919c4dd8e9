<!-- Dynamics-only copy of example-robot-data quadruped_description/urdf/quadruped.urdf (licence: BSD-2-Clause), written by kane's scripts/pinocchio/urdf_example_robot_data.py: visuals, collisions, materials, gazebo and transmission elements and comments removed. -->
<robot name="quadroped">
<link name="base_link"><inertial><origin rpy="0 0 0" xyz="0 0 0" /><mass value="2.0" /><inertia ixx="0.0270833333333" ixy="0" ixz="0" iyy="0.00708333333333" iyz="0" izz="0.0333333333333" /></inertial></link>
<joint name="FL_HFE" type="revolute"><parent link="base_link" /><child link="FL_upperleg" /><limit effort="1000" lower="-10" upper="10" velocity="1000" /><axis xyz="1 0 0" /><origin rpy="0 0 0" xyz="-0.1 0.2 0" /><dynamics damping="0.0" friction="0.0" /></joint>
<link name="FL_upperleg"><inertial><origin rpy="0 0 0" xyz="0 0 -0.0793" /><mass value="0.162" /><inertia ixx="0.000469609" ixy="0.0" ixz="0.0" iyy="0.000469609" iyz="0.0" izz="1e-6" /></inertial></link>
<joint name="FL_KFE" type="revolute"><parent link="FL_upperleg" /><child link="FL_shank" /><limit effort="1000" velocity="10000" /><axis xyz="1 0 0" /><origin rpy="0 0 0" xyz="0 0 -0.16" /><dynamics damping="0.0" friction="0.0" /></joint>
<link name="FL_shank"><inertial><origin rpy="0 0 0" xyz="0 0 -0.0756" /><mass value="0.021" /><inertia ixx="0.000087575" ixy="0.0" ixz="0.0" iyy="0.000087575" iyz="0.0" izz="1e-6" /></inertial></link>
<joint name="FL_END" type="fixed"><parent link="FL_shank" /><child link="FL_contact" /><origin rpy="0 0 0" xyz="0 0 -0.16" /></joint>
<link name="FL_contact"><inertial><mass value="0.01" /><inertia ixx="0." ixy="0.0" ixz="0.0" iyy="0." iyz="0.0" izz="0." /></inertial></link>
<joint name="FR_HFE" type="revolute"><parent link="base_link" /><child link="FR_upperleg" /><limit effort="1000" lower="-10" upper="10" velocity="1000" /><axis xyz="1 0 0" /><origin rpy="0 0 0" xyz="0.1 0.2 0" /><dynamics damping="0.0" friction="0.0" /></joint>
<link name="FR_upperleg"><inertial><origin rpy="0 0 0" xyz="0 0 -0.0793" /><mass value="0.162" /><inertia ixx="0.000469609" ixy="0.0" ixz="0.0" iyy="0.000469609" iyz="0.0" izz="1e-6" /></inertial></link>
<joint name="FR_KFE" type="revolute"><parent link="FR_upperleg" /><child link="FR_shank" /><limit effort="1000" velocity="10000" /><axis xyz="1 0 0" /><origin rpy="0 0 0" xyz="0 0 -0.16" /><dynamics damping="0.0" friction="0.0" /></joint>
<link name="FR_shank"><inertial><origin rpy="0 0 0" xyz="0 0 -0.0756" /><mass value="0.021" /><inertia ixx="0.000087575" ixy="0.0" ixz="0.0" iyy="0.000087575" iyz="0.0" izz="1e-6" /></inertial></link>
<joint name="FR_END" type="fixed"><parent link="FR_shank" /><child link="FR_contact" /><origin rpy="0 0 0" xyz="0 0 -0.16" /></joint>
<link name="FR_contact"><inertial><mass value="0.01" /><inertia ixx="0." ixy="0.0" ixz="0.0" iyy="0." iyz="0.0" izz="0." /></inertial></link>
<joint name="BL_HFE" type="revolute"><parent link="base_link" /><child link="BL_upperleg" /><limit effort="1000" lower="-10" upper="10" velocity="1000" /><axis xyz="1 0 0" /><origin rpy="0 0 0" xyz="-0.1 -0.2 0" /><dynamics damping="0.0" friction="0.0" /></joint>
<link name="BL_upperleg"><inertial><origin rpy="0 0 0" xyz="0 0 -0.0793" /><mass value="0.162" /><inertia ixx="0.000469609" ixy="0.0" ixz="0.0" iyy="0.000469609" iyz="0.0" izz="1e-6" /></inertial></link>
<joint name="BL_KFE" type="revolute"><parent link="BL_upperleg" /><child link="BL_shank" /><limit effort="1000" velocity="10000" /><axis xyz="1 0 0" /><origin rpy="0 0 0" xyz="0 0 -0.16" /><dynamics damping="0.0" friction="0.0" /></joint>
<link name="BL_shank"><inertial><origin rpy="0 0 0" xyz="0 0 -0.0756" /><mass value="0.021" /><inertia ixx="0.000087575" ixy="0.0" ixz="0.0" iyy="0.000087575" iyz="0.0" izz="1e-6" /></inertial></link>
<joint name="BL_END" type="fixed"><parent link="BL_shank" /><child link="BL_contact" /><origin rpy="0 0 0" xyz="0 0 -0.16" /></joint>
<link name="BL_contact"><inertial><mass value="0.01" /><inertia ixx="0." ixy="0.0" ixz="0.0" iyy="0." iyz="0.0" izz="0." /></inertial></link>
<joint name="BR_HFE" type="revolute"><parent link="base_link" /><child link="BR_upperleg" /><limit effort="1000" lower="-10" upper="10" velocity="1000" /><axis xyz="1 0 0" /><origin rpy="0 0 0" xyz="0.1 -0.2 0" /><dynamics damping="0.0" friction="0.0" /></joint>
<link name="BR_upperleg"><inertial><origin rpy="0 0 0" xyz="0 0 -0.0793" /><mass value="0.162" /><inertia ixx="0.000469609" ixy="0.0" ixz="0.0" iyy="0.000469609" iyz="0.0" izz="1e-6" /></inertial></link>
<joint name="BR_KFE" type="revolute"><parent link="BR_upperleg" /><child link="BR_shank" /><limit effort="1000" velocity="10000" /><axis xyz="1 0 0" /><origin rpy="0 0 0" xyz="0 0 -0.16" /><dynamics damping="0.0" friction="0.0" /></joint>
<link name="BR_shank"><inertial><origin rpy="0 0 0" xyz="0 0 -0.0756" /><mass value="0.021" /><inertia ixx="0.000087575" ixy="0.0" ixz="0.0" iyy="0.000087575" iyz="0.0" izz="1e-6" /></inertial></link>
<joint name="BR_END" type="fixed"><parent link="BR_shank" /><child link="BR_contact" /><origin rpy="0 0 0" xyz="0 0 -0.16" /></joint>
<link name="BR_contact"><inertial><mass value="0.01" /><inertia ixx="0." ixy="0.0" ixz="0.0" iyy="0." iyz="0.0" izz="0." /></inertial></link>
</robot>
