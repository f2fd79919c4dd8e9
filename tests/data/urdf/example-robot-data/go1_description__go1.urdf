<!-- Dynamics-only copy of example-robot-data go1_description/urdf/go1.urdf (licence: MPL-2.0), written by kane's scripts/pinocchio/urdf_example_robot_data.py: visuals, collisions, materials, gazebo and transmission elements and comments removed. -->
<robot name="go1">
<link name="base"><inertial><mass value="1e-6" /><inertia ixx="1e-6" ixy="1e-6" ixz="1e-6" iyy="1e-6" iyz="1e-6" izz="1e-6" /></inertial></link>
<joint name="floating_base" type="fixed"><origin rpy="0 0 0" xyz="0 0 0" /><parent link="base" /><child link="trunk" /></joint>
<link name="trunk"><inertial><origin rpy="0 0 0" xyz="0.0223 0.002 -0.0005" /><mass value="5.204" /><inertia ixx="0.0168128557" ixy="-0.0002296769" ixz="-0.0002945293" iyy="0.063009565" iyz="-4.18731e-05" izz="0.0716547275" /></inertial></link>
<joint name="imu_joint" type="fixed"><parent link="trunk" /><child link="imu_link" /><origin rpy="0 0 0" xyz="-0.01592 -0.06659 -0.00617" /></joint>
<link name="imu_link"><inertial><mass value="0.001" /><origin rpy="0 0 0" xyz="0 0 0" /><inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="0.0001" /></inertial></link>
<joint name="FR_hip_joint" type="revolute"><origin rpy="0 0 0" xyz="0.1881 -0.04675 0" /><parent link="trunk" /><child link="FR_hip" /><axis xyz="1 0 0" /><dynamics damping="0.01" friction="0.2" /><limit effort="23.7" lower="-0.863" upper="0.863" velocity="30.1" /></joint>
<joint name="FR_hip_rotor_joint" type="fixed"><origin rpy="0 0 0" xyz="0.11215 -0.04675 0" /><parent link="trunk" /><child link="FR_hip_rotor" /></joint>
<link name="FR_hip"><inertial><origin rpy="0 0 0" xyz="-0.005657 0.008752 -0.000102" /><mass value="0.591" /><inertia ixx="0.000334008405" ixy="1.0826066e-05" ixz="1.290732e-06" iyy="0.000619101213" iyz="-1.643194e-06" izz="0.00040057614" /></inertial></link>
<link name="FR_hip_rotor"><inertial><origin rpy="0 0 0" xyz="0.0 0.0 0.0" /><mass value="0.089" /><inertia ixx="0.000111842" ixy="0.0" ixz="0.0" iyy="5.9647e-05" iyz="0.0" izz="5.9647e-05" /></inertial></link>
<joint name="FR_thigh_joint" type="revolute"><origin rpy="0 0 0" xyz="0 -0.08 0" /><parent link="FR_hip" /><child link="FR_thigh" /><axis xyz="0 1 0" /><dynamics damping="0.01" friction="0.2" /><limit effort="23.7" lower="-0.686" upper="4.501" velocity="30.1" /></joint>
<joint name="FR_thigh_rotor_joint" type="fixed"><origin rpy="0 0 0" xyz="0.0 0.00015 0" /><parent link="FR_hip" /><child link="FR_thigh_rotor" /></joint>
<link name="FR_thigh"><inertial><origin rpy="0 0 0" xyz="-0.003342 0.018054 -0.033451" /><mass value="0.92" /><inertia ixx="0.004431760472" ixy="-5.7496807e-05" ixz="-0.000218457134" iyy="0.004485671726" iyz="-0.000572001265" izz="0.000740309489" /></inertial></link>
<link name="FR_thigh_rotor"><inertial><origin rpy="0 0 0" xyz="0.0 0.0 0.0" /><mass value="0.089" /><inertia ixx="5.9647e-05" ixy="0.0" ixz="0.0" iyy="0.000111842" iyz="0.0" izz="5.9647e-05" /></inertial></link>
<joint name="FR_calf_joint" type="revolute"><origin rpy="0 0 0" xyz="0 0 -0.213" /><parent link="FR_thigh" /><child link="FR_calf" /><axis xyz="0 1 0" /><dynamics damping="0.01" friction="0.2" /><limit effort="35.55" lower="-2.818" upper="-0.888" velocity="20.06" /></joint>
<joint name="FR_calf_rotor_joint" type="fixed"><origin rpy="0 0 0" xyz="0.0 0.03235 0" /><parent link="FR_thigh" /><child link="FR_calf_rotor" /></joint>
<link name="FR_calf"><inertial><origin rpy="0 0 0" xyz="0.006197 0.001408 -0.116695" /><mass value="0.135862" /><inertia ixx="0.001088793059" ixy="-2.55679e-07" ixz="7.117814e-06" iyy="0.001100428748" iyz="2.077264e-06" izz="2.4787446e-05" /></inertial></link>
<link name="FR_calf_rotor"><inertial><origin rpy="0 0 0" xyz="0.0 0.0 0.0" /><mass value="0.089" /><inertia ixx="5.9647e-05" ixy="0.0" ixz="0.0" iyy="0.000111842" iyz="0.0" izz="5.9647e-05" /></inertial></link>
<joint name="FR_foot_fixed" type="fixed"><origin rpy="0 0 0" xyz="0 0 -0.213" /><parent link="FR_calf" /><child link="FR_foot" /></joint>
<link name="FR_foot"><inertial><mass value="0.06" /><inertia ixx="9.600000000000001e-06" ixy="0.0" ixz="0.0" iyy="9.600000000000001e-06" iyz="0.0" izz="9.600000000000001e-06" /></inertial></link>
<joint name="FL_hip_joint" type="revolute"><origin rpy="0 0 0" xyz="0.1881 0.04675 0" /><parent link="trunk" /><child link="FL_hip" /><axis xyz="1 0 0" /><dynamics damping="0.01" friction="0.2" /><limit effort="23.7" lower="-0.863" upper="0.863" velocity="30.1" /></joint>
<joint name="FL_hip_rotor_joint" type="fixed"><origin rpy="0 0 0" xyz="0.11215 0.04675 0" /><parent link="trunk" /><child link="FL_hip_rotor" /></joint>
<link name="FL_hip"><inertial><origin rpy="0 0 0" xyz="-0.005657 -0.008752 -0.000102" /><mass value="0.591" /><inertia ixx="0.000334008405" ixy="-1.0826066e-05" ixz="1.290732e-06" iyy="0.000619101213" iyz="1.643194e-06" izz="0.00040057614" /></inertial></link>
<link name="FL_hip_rotor"><inertial><origin rpy="0 0 0" xyz="0.0 0.0 0.0" /><mass value="0.089" /><inertia ixx="0.000111842" ixy="0.0" ixz="0.0" iyy="5.9647e-05" iyz="0.0" izz="5.9647e-05" /></inertial></link>
<joint name="FL_thigh_joint" type="revolute"><origin rpy="0 0 0" xyz="0 0.08 0" /><parent link="FL_hip" /><child link="FL_thigh" /><axis xyz="0 1 0" /><dynamics damping="0.01" friction="0.2" /><limit effort="23.7" lower="-0.686" upper="4.501" velocity="30.1" /></joint>
<joint name="FL_thigh_rotor_joint" type="fixed"><origin rpy="0 0 0" xyz="0.0 -0.00015 0" /><parent link="FL_hip" /><child link="FL_thigh_rotor" /></joint>
<link name="FL_thigh"><inertial><origin rpy="0 0 0" xyz="-0.003342 -0.018054 -0.033451" /><mass value="0.92" /><inertia ixx="0.004431760472" ixy="5.7496807e-05" ixz="-0.000218457134" iyy="0.004485671726" iyz="0.000572001265" izz="0.000740309489" /></inertial></link>
<link name="FL_thigh_rotor"><inertial><origin rpy="0 0 0" xyz="0.0 0.0 0.0" /><mass value="0.089" /><inertia ixx="5.9647e-05" ixy="0.0" ixz="0.0" iyy="0.000111842" iyz="0.0" izz="5.9647e-05" /></inertial></link>
<joint name="FL_calf_joint" type="revolute"><origin rpy="0 0 0" xyz="0 0 -0.213" /><parent link="FL_thigh" /><child link="FL_calf" /><axis xyz="0 1 0" /><dynamics damping="0.01" friction="0.2" /><limit effort="35.55" lower="-2.818" upper="-0.888" velocity="20.06" /></joint>
<joint name="FL_calf_rotor_joint" type="fixed"><origin rpy="0 0 0" xyz="0.0 -0.03235 0" /><parent link="FL_thigh" /><child link="FL_calf_rotor" /></joint>
<link name="FL_calf"><inertial><origin rpy="0 0 0" xyz="0.006197 0.001408 -0.116695" /><mass value="0.135862" /><inertia ixx="0.001088793059" ixy="-2.55679e-07" ixz="7.117814e-06" iyy="0.001100428748" iyz="2.077264e-06" izz="2.4787446e-05" /></inertial></link>
<link name="FL_calf_rotor"><inertial><origin rpy="0 0 0" xyz="0.0 0.0 0.0" /><mass value="0.089" /><inertia ixx="5.9647e-05" ixy="0.0" ixz="0.0" iyy="0.000111842" iyz="0.0" izz="5.9647e-05" /></inertial></link>
<joint name="FL_foot_fixed" type="fixed"><origin rpy="0 0 0" xyz="0 0 -0.213" /><parent link="FL_calf" /><child link="FL_foot" /></joint>
<link name="FL_foot"><inertial><mass value="0.06" /><inertia ixx="9.600000000000001e-06" ixy="0.0" ixz="0.0" iyy="9.600000000000001e-06" iyz="0.0" izz="9.600000000000001e-06" /></inertial></link>
<joint name="RR_hip_joint" type="revolute"><origin rpy="0 0 0" xyz="-0.1881 -0.04675 0" /><parent link="trunk" /><child link="RR_hip" /><axis xyz="1 0 0" /><dynamics damping="0.01" friction="0.2" /><limit effort="23.7" lower="-0.863" upper="0.863" velocity="30.1" /></joint>
<joint name="RR_hip_rotor_joint" type="fixed"><origin rpy="0 0 0" xyz="-0.11215 -0.04675 0" /><parent link="trunk" /><child link="RR_hip_rotor" /></joint>
<link name="RR_hip"><inertial><origin rpy="0 0 0" xyz="0.005657 0.008752 -0.000102" /><mass value="0.591" /><inertia ixx="0.000334008405" ixy="-1.0826066e-05" ixz="-1.290732e-06" iyy="0.000619101213" iyz="-1.643194e-06" izz="0.00040057614" /></inertial></link>
<link name="RR_hip_rotor"><inertial><origin rpy="0 0 0" xyz="0.0 0.0 0.0" /><mass value="0.089" /><inertia ixx="0.000111842" ixy="0.0" ixz="0.0" iyy="5.9647e-05" iyz="0.0" izz="5.9647e-05" /></inertial></link>
<joint name="RR_thigh_joint" type="revolute"><origin rpy="0 0 0" xyz="0 -0.08 0" /><parent link="RR_hip" /><child link="RR_thigh" /><axis xyz="0 1 0" /><dynamics damping="0.01" friction="0.2" /><limit effort="23.7" lower="-0.686" upper="4.501" velocity="30.1" /></joint>
<joint name="RR_thigh_rotor_joint" type="fixed"><origin rpy="0 0 0" xyz="0.0 0.00015 0" /><parent link="RR_hip" /><child link="RR_thigh_rotor" /></joint>
<link name="RR_thigh"><inertial><origin rpy="0 0 0" xyz="-0.003342 0.018054 -0.033451" /><mass value="0.92" /><inertia ixx="0.004431760472" ixy="-5.7496807e-05" ixz="-0.000218457134" iyy="0.004485671726" iyz="-0.000572001265" izz="0.000740309489" /></inertial></link>
<link name="RR_thigh_rotor"><inertial><origin rpy="0 0 0" xyz="0.0 0.0 0.0" /><mass value="0.089" /><inertia ixx="5.9647e-05" ixy="0.0" ixz="0.0" iyy="0.000111842" iyz="0.0" izz="5.9647e-05" /></inertial></link>
<joint name="RR_calf_joint" type="revolute"><origin rpy="0 0 0" xyz="0 0 -0.213" /><parent link="RR_thigh" /><child link="RR_calf" /><axis xyz="0 1 0" /><dynamics damping="0.01" friction="0.2" /><limit effort="35.55" lower="-2.818" upper="-0.888" velocity="20.06" /></joint>
<joint name="RR_calf_rotor_joint" type="fixed"><origin rpy="0 0 0" xyz="0.0 0.03235 0" /><parent link="RR_thigh" /><child link="RR_calf_rotor" /></joint>
<link name="RR_calf"><inertial><origin rpy="0 0 0" xyz="0.006197 0.001408 -0.116695" /><mass value="0.135862" /><inertia ixx="0.001088793059" ixy="-2.55679e-07" ixz="7.117814e-06" iyy="0.001100428748" iyz="2.077264e-06" izz="2.4787446e-05" /></inertial></link>
<link name="RR_calf_rotor"><inertial><origin rpy="0 0 0" xyz="0.0 0.0 0.0" /><mass value="0.089" /><inertia ixx="5.9647e-05" ixy="0.0" ixz="0.0" iyy="0.000111842" iyz="0.0" izz="5.9647e-05" /></inertial></link>
<joint name="RR_foot_fixed" type="fixed"><origin rpy="0 0 0" xyz="0 0 -0.213" /><parent link="RR_calf" /><child link="RR_foot" /></joint>
<link name="RR_foot"><inertial><mass value="0.06" /><inertia ixx="9.600000000000001e-06" ixy="0.0" ixz="0.0" iyy="9.600000000000001e-06" iyz="0.0" izz="9.600000000000001e-06" /></inertial></link>
<joint name="RL_hip_joint" type="revolute"><origin rpy="0 0 0" xyz="-0.1881 0.04675 0" /><parent link="trunk" /><child link="RL_hip" /><axis xyz="1 0 0" /><dynamics damping="0.01" friction="0.2" /><limit effort="23.7" lower="-0.863" upper="0.863" velocity="30.1" /></joint>
<joint name="RL_hip_rotor_joint" type="fixed"><origin rpy="0 0 0" xyz="-0.11215 0.04675 0" /><parent link="trunk" /><child link="RL_hip_rotor" /></joint>
<link name="RL_hip"><inertial><origin rpy="0 0 0" xyz="0.005657 -0.008752 -0.000102" /><mass value="0.591" /><inertia ixx="0.000334008405" ixy="1.0826066e-05" ixz="-1.290732e-06" iyy="0.000619101213" iyz="1.643194e-06" izz="0.00040057614" /></inertial></link>
<link name="RL_hip_rotor"><inertial><origin rpy="0 0 0" xyz="0.0 0.0 0.0" /><mass value="0.089" /><inertia ixx="0.000111842" ixy="0.0" ixz="0.0" iyy="5.9647e-05" iyz="0.0" izz="5.9647e-05" /></inertial></link>
<joint name="RL_thigh_joint" type="revolute"><origin rpy="0 0 0" xyz="0 0.08 0" /><parent link="RL_hip" /><child link="RL_thigh" /><axis xyz="0 1 0" /><dynamics damping="0.01" friction="0.2" /><limit effort="23.7" lower="-0.686" upper="4.501" velocity="30.1" /></joint>
<joint name="RL_thigh_rotor_joint" type="fixed"><origin rpy="0 0 0" xyz="0.0 -0.00015 0" /><parent link="RL_hip" /><child link="RL_thigh_rotor" /></joint>
<link name="RL_thigh"><inertial><origin rpy="0 0 0" xyz="-0.003342 -0.018054 -0.033451" /><mass value="0.92" /><inertia ixx="0.004431760472" ixy="5.7496807e-05" ixz="-0.000218457134" iyy="0.004485671726" iyz="0.000572001265" izz="0.000740309489" /></inertial></link>
<link name="RL_thigh_rotor"><inertial><origin rpy="0 0 0" xyz="0.0 0.0 0.0" /><mass value="0.089" /><inertia ixx="5.9647e-05" ixy="0.0" ixz="0.0" iyy="0.000111842" iyz="0.0" izz="5.9647e-05" /></inertial></link>
<joint name="RL_calf_joint" type="revolute"><origin rpy="0 0 0" xyz="0 0 -0.213" /><parent link="RL_thigh" /><child link="RL_calf" /><axis xyz="0 1 0" /><dynamics damping="0.01" friction="0.2" /><limit effort="35.55" lower="-2.818" upper="-0.888" velocity="20.06" /></joint>
<joint name="RL_calf_rotor_joint" type="fixed"><origin rpy="0 0 0" xyz="0.0 -0.03235 0" /><parent link="RL_thigh" /><child link="RL_calf_rotor" /></joint>
<link name="RL_calf"><inertial><origin rpy="0 0 0" xyz="0.006197 0.001408 -0.116695" /><mass value="0.135862" /><inertia ixx="0.001088793059" ixy="-2.55679e-07" ixz="7.117814e-06" iyy="0.001100428748" iyz="2.077264e-06" izz="2.4787446e-05" /></inertial></link>
<link name="RL_calf_rotor"><inertial><origin rpy="0 0 0" xyz="0.0 0.0 0.0" /><mass value="0.089" /><inertia ixx="5.9647e-05" ixy="0.0" ixz="0.0" iyy="0.000111842" iyz="0.0" izz="5.9647e-05" /></inertial></link>
<joint name="RL_foot_fixed" type="fixed"><origin rpy="0 0 0" xyz="0 0 -0.213" /><parent link="RL_calf" /><child link="RL_foot" /></joint>
<link name="RL_foot"><inertial><mass value="0.06" /><inertia ixx="9.600000000000001e-06" ixy="0.0" ixz="0.0" iyy="9.600000000000001e-06" iyz="0.0" izz="9.600000000000001e-06" /></inertial></link>
<joint name="camera_joint_face" type="fixed"><origin rpy="3.141592653589793 0 0" xyz="0.2785 0.0125 0.0167" /><parent link="trunk" /><child link="camera_face" /></joint>
<link name="camera_face"><inertial><mass value="1e-5" /><origin rpy="0 0 0" xyz="0 0 0" /><inertia ixx="1e-6" ixy="0" ixz="0" iyy="1e-6" iyz="0" izz="1e-6" /></inertial></link>
<joint name="camera_optical_joint_face" type="fixed"><origin rpy="-1.5707963267948966 0 -1.5707963267948966" xyz="0 0 0" /><parent link="camera_face" /><child link="camera_optical_face" /></joint>
<link name="camera_optical_face"><inertial><origin xyz="0 0 0" rpy="0 0 0" /><mass value="0" /><inertia ixx="0" iyy="0" izz="0" ixy="0" ixz="0" iyz="0" /></inertial></link>
<joint name="camera_joint_chin" type="fixed"><origin rpy="3.141592653589793 1.5707963267948966 0" xyz="0.2522 0.0125 -0.0436" /><parent link="trunk" /><child link="camera_chin" /></joint>
<link name="camera_chin"><inertial><mass value="1e-5" /><origin rpy="0 0 0" xyz="0 0 0" /><inertia ixx="1e-6" ixy="0" ixz="0" iyy="1e-6" iyz="0" izz="1e-6" /></inertial></link>
<joint name="camera_optical_joint_chin" type="fixed"><origin rpy="-1.5707963267948966 0 -1.5707963267948966" xyz="0 0 0" /><parent link="camera_chin" /><child link="camera_optical_chin" /></joint>
<link name="camera_optical_chin"><inertial><origin xyz="0 0 0" rpy="0 0 0" /><mass value="0" /><inertia ixx="0" iyy="0" izz="0" ixy="0" ixz="0" iyz="0" /></inertial></link>
<joint name="camera_joint_left" type="fixed"><origin rpy="3.141592653589793 0.2618 1.5707963267948966" xyz="-0.066 0.082 -0.0176" /><parent link="trunk" /><child link="camera_left" /></joint>
<link name="camera_left"><inertial><mass value="1e-5" /><origin rpy="0 0 0" xyz="0 0 0" /><inertia ixx="1e-6" ixy="0" ixz="0" iyy="1e-6" iyz="0" izz="1e-6" /></inertial></link>
<joint name="camera_optical_joint_left" type="fixed"><origin rpy="-1.5707963267948966 0 -1.5707963267948966" xyz="0 0 0" /><parent link="camera_left" /><child link="camera_optical_left" /></joint>
<link name="camera_optical_left"><inertial><origin xyz="0 0 0" rpy="0 0 0" /><mass value="0" /><inertia ixx="0" iyy="0" izz="0" ixy="0" ixz="0" iyz="0" /></inertial></link>
<joint name="camera_joint_right" type="fixed"><origin rpy="3.141592653589793 0.2618 -1.5707963267948966" xyz="-0.041 -0.082 -0.0176" /><parent link="trunk" /><child link="camera_right" /></joint>
<link name="camera_right"><inertial><mass value="1e-5" /><origin rpy="0 0 0" xyz="0 0 0" /><inertia ixx="1e-6" ixy="0" ixz="0" iyy="1e-6" iyz="0" izz="1e-6" /></inertial></link>
<joint name="camera_optical_joint_right" type="fixed"><origin rpy="-1.5707963267948966 0 -1.5707963267948966" xyz="0 0 0" /><parent link="camera_right" /><child link="camera_optical_right" /></joint>
<link name="camera_optical_right"><inertial><origin xyz="0 0 0" rpy="0 0 0" /><mass value="0" /><inertia ixx="0" iyy="0" izz="0" ixy="0" ixz="0" iyz="0" /></inertial></link>
<joint name="camera_joint_rearDown" type="fixed"><origin rpy="3.141592653589793 1.5707963267948966 0" xyz="-0.0825 0.0125 -0.04365" /><parent link="trunk" /><child link="camera_rearDown" /></joint>
<link name="camera_rearDown"><inertial><mass value="1e-5" /><origin rpy="0 0 0" xyz="0 0 0" /><inertia ixx="1e-6" ixy="0" ixz="0" iyy="1e-6" iyz="0" izz="1e-6" /></inertial></link>
<joint name="camera_optical_joint_rearDown" type="fixed"><origin rpy="-1.5707963267948966 0 -1.5707963267948966" xyz="0 0 0" /><parent link="camera_rearDown" /><child link="camera_optical_rearDown" /></joint>
<link name="camera_optical_rearDown"><inertial><origin xyz="0 0 0" rpy="0 0 0" /><mass value="0" /><inertia ixx="0" iyy="0" izz="0" ixy="0" ixz="0" iyz="0" /></inertial></link>
<joint name="camera_laserscan_joint_left" type="fixed"><origin rpy="0 0.2618 0" xyz="0 0 0" /><parent link="camera_left" /><child link="camera_laserscan_link_left" /></joint>
<link name="camera_laserscan_link_left"><inertial><origin xyz="0 0 0" rpy="0 0 0" /><mass value="0" /><inertia ixx="0" iyy="0" izz="0" ixy="0" ixz="0" iyz="0" /></inertial></link>
<joint name="camera_laserscan_joint_right" type="fixed"><origin rpy="0 0.2618 0" xyz="0 0 0" /><parent link="camera_right" /><child link="camera_laserscan_link_right" /></joint>
<link name="camera_laserscan_link_right"><inertial><origin xyz="0 0 0" rpy="0 0 0" /><mass value="0" /><inertia ixx="0" iyy="0" izz="0" ixy="0" ixz="0" iyz="0" /></inertial></link>
<joint name="ultraSound_joint_left" type="fixed"><origin rpy="0 0.2618 1.5707963267948966" xyz="-0.0535  0.0826 0.00868" /><parent link="trunk" /><child link="ultraSound_left" /></joint>
<link name="ultraSound_left"><inertial><mass value="1e-5" /><origin rpy="0 0 0" xyz="0 0 0" /><inertia ixx="1e-6" ixy="0" ixz="0" iyy="1e-6" iyz="0" izz="1e-6" /></inertial></link>
<joint name="ultraSound_joint_right" type="fixed"><origin rpy="0 0.2618 -1.5707963267948966" xyz="-0.0535 -0.0826 0.00868" /><parent link="trunk" /><child link="ultraSound_right" /></joint>
<link name="ultraSound_right"><inertial><mass value="1e-5" /><origin rpy="0 0 0" xyz="0 0 0" /><inertia ixx="1e-6" ixy="0" ixz="0" iyy="1e-6" iyz="0" izz="1e-6" /></inertial></link>
<joint name="ultraSound_joint_face" type="fixed"><origin rpy="0 0 0" xyz="0.2747 0.0 -0.0088" /><parent link="trunk" /><child link="ultraSound_face" /></joint>
<link name="ultraSound_face"><inertial><mass value="1e-5" /><origin rpy="0 0 0" xyz="0 0 0" /><inertia ixx="1e-6" ixy="0" ixz="0" iyy="1e-6" iyz="0" izz="1e-6" /></inertial></link>
</robot>
