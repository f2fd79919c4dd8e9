<!-- Dynamics-only copy of example-robot-data asr_twodof_description/urdf/TwoDofs.urdf (licence: BSD), written by kane's scripts/pinocchio/urdf_example_robot_data.py: visuals, collisions, materials, gazebo and transmission elements and comments removed. -->
<robot name="twodofs">
<link name="world" />
<joint name="ground_fixed" type="fixed"><origin xyz="0 0 0" rpy="0 0 -1.57" /><parent link="world" /><child link="ground" /><axis xyz="0 0 0" /></joint>
<link name="ground"><inertial><origin xyz="0 0 0" rpy="0 0 0" /><mass value="1.0" /><inertia ixx="0.1" iyy="0.1" izz="0.1" ixy="0" ixz="0" iyz="0" /></inertial></link>
<joint name="J1" type="revolute"><origin xyz="0 0.044 0.18" rpy="0 0 0" /><parent link="ground" /><child link="Link1" /><limit effort="30" velocity="1.0" lower="-3.14" upper="3.14" /><axis xyz="0 0 1" /></joint>
<link name="Link1"><inertial><origin xyz="0 0.085 0" rpy="0 0 0" /><mass value="0.55" /><inertia ixx="0.001" iyy="0.001" izz="0.001" ixy="0" ixz="0" iyz="0" /></inertial></link>
<joint name="J2" type="revolute"><origin xyz="0 0.089 0" rpy="0 0 0" /><parent link="Link1" /><child link="Link2" /><limit effort="30" velocity="1.0" lower="-3.14" upper="3.14" /><axis xyz="0 0 1" /></joint>
<link name="Link2"><inertial><origin xyz="0 0.085 0" rpy="0 0 0" /><mass value="0.55" /><inertia ixx="0.001" iyy="0.001" izz="0.001" ixy="0" ixz="0" iyz="0" /></inertial></link>
<joint name="EE" type="fixed"><origin xyz="0 0.1220 0" rpy="0 0 0" /><parent link="Link2" /><child link="Tip" /><axis xyz="0 0 1" /></joint>
<link name="Tip"><inertial><origin xyz="0 0 0" rpy="0 0 0" /><mass value="0" /><inertia ixx="0" iyy="0" izz="0" ixy="0" ixz="0" iyz="0" /></inertial></link>
</robot>
