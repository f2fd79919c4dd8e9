<!-- Dynamics-only copy of example-robot-data ur_description/urdf/ur3.urdf (licence: BSD), written by kane's scripts/pinocchio/urdf_example_robot_data.py: visuals, collisions, materials, gazebo and transmission elements and comments removed. -->
<robot >

</robot>
