<!-- Dynamics-only copy of example-robot-data iris_description/robots/iris.urdf (licence: ASL 2.0), written by kane's scripts/pinocchio/urdf_example_robot_data.py: visuals, collisions, materials, gazebo and transmission elements and comments removed. -->
<robot name="iris">
<joint name="iris__/imu_joint" type="fixed"><parent link="iris__base_link" /><child link="iris__/imu_link" /><origin rpy="0  0  0" xyz="0  0  0" /><axis xyz="1  0  0" /><limit effort="0.0" lower="0.0" upper="0.0" velocity="0.0" /></joint>
<joint name="iris__rotor_0_joint" type="revolute"><parent link="iris__base_link" /><child link="iris__rotor_0" /><origin rpy="0  0  0" xyz="0.13  -0.22   0.023" /><axis xyz="0  0  1" /><limit effort="0.0" lower="-1e+16" upper="1e+16" velocity="0.0" /></joint>
<joint name="iris__rotor_1_joint" type="revolute"><parent link="iris__base_link" /><child link="iris__rotor_1" /><origin rpy="0  0  0" xyz="-0.13   0.2    0.023" /><axis xyz="0  0  1" /><limit effort="0.0" lower="-1e+16" upper="1e+16" velocity="0.0" /></joint>
<joint name="iris__rotor_2_joint" type="revolute"><parent link="iris__base_link" /><child link="iris__rotor_2" /><origin rpy="0  0  0" xyz="0.13   0.22   0.023" /><axis xyz="0  0  1" /><limit effort="0.0" lower="-1e+16" upper="1e+16" velocity="0.0" /></joint>
<joint name="iris__rotor_3_joint" type="revolute"><parent link="iris__base_link" /><child link="iris__rotor_3" /><origin rpy="0  0  0" xyz="-0.13  -0.2    0.023" /><axis xyz="0  0  1" /><limit effort="0.0" lower="-1e+16" upper="1e+16" velocity="0.0" /></joint>
<link name="iris__base_link"><inertial><mass value="1.5" /><origin rpy="0  0  0" xyz="0  0  0" /><inertia ixx="0.029125" ixy="0" ixz="0" iyy="0.029125" iyz="0" izz="0.055225" /></inertial></link>
<link name="iris__/imu_link"><inertial><mass value="0.015" /><origin rpy="0  0  0" xyz="0  0  0" /><inertia ixx="1e-05" ixy="0" ixz="0" iyy="1e-05" iyz="0" izz="1e-05" /></inertial></link>
<link name="iris__rotor_0"><inertial><mass value="0.005" /><origin rpy="0  0  0" xyz="0  0  0" /><inertia ixx="9.75e-07" ixy="0" ixz="0" iyy="0.000273104" iyz="0" izz="0.000274004" /></inertial></link>
<link name="iris__rotor_1"><inertial><mass value="0.005" /><origin rpy="0  0  0" xyz="0 0 0" /><inertia ixx="9.75e-07" ixy="0" ixz="0" iyy="0.000273104" iyz="0" izz="0.000274004" /></inertial></link>
<link name="iris__rotor_2"><inertial><mass value="0.005" /><origin rpy="0  0  0" xyz="0  0  0" /><inertia ixx="9.75e-07" ixy="0" ixz="0" iyy="0.000273104" iyz="0" izz="0.000274004" /></inertial></link>
<link name="iris__rotor_3"><inertial><mass value="0.005" /><origin rpy="0  0  0" xyz="0  0  0" /><inertia ixx="9.75e-07" ixy="0" ixz="0" iyy="0.000273104" iyz="0" izz="0.000274004" /></inertial></link>
</robot>
