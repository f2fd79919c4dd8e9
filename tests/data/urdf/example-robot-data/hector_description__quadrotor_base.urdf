<!-- Dynamics-only copy of example-robot-data hector_description/robots/quadrotor_base.urdf (licence: BSD), written by kane's scripts/pinocchio/urdf_example_robot_data.py: visuals, collisions, materials, gazebo and transmission elements and comments removed. -->
<robot name="hector">
<link name="base_link"><inertial><mass value="1.477" /><origin xyz="0 0 0" /><inertia ixx="0.01152" ixy="0.0" ixz="0.0" iyy="0.01152" iyz="0.0" izz="0.0218" /></inertial></link>
</robot>
