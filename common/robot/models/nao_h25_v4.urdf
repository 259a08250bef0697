<?xml version="1.0"?>
<!-- humanav model of the Nao H25 V4, written from the facts in shared/reference/nao.md.
     Collision and visual geometry are the same primitives: a <cylinder> whose name ends in
     "_capsuleN" is a capsule (cylinder of that length with hemispherical caps of that radius).
     Joint order in this file is the configuration order used by humanav (Nao convention). -->
<robot name="nao_h25_v4">
  <material name="white"><color rgba="0.92 0.92 0.9 1"/></material>
  <material name="grey"><color rgba="0.45 0.46 0.48 1"/></material>
  <material name="dark"><color rgba="0.15 0.15 0.17 1"/></material>
  <material name="orange"><color rgba="0.95 0.55 0.1 1"/></material>
  <material name="marker"><color rgba="1 1 1 1"/></material>
  <link name="torso">
    <inertial><origin xyz="-0.004 0 0.043" rpy="0 0 0"/><mass value="1.05"/><inertia ixx="0.00105" ixy="0" ixz="0" iyy="0.00105" iyz="0" izz="0.00105"/></inertial>
    <visual name="torso_box0"><origin xyz="-0.012 0 0.035" rpy="0 0 0"/><geometry><box size="0.1 0.14 0.16"/></geometry><material name="white"/></visual>
    <collision name="torso_box0"><origin xyz="-0.012 0 0.035" rpy="0 0 0"/><geometry><box size="0.1 0.14 0.16"/></geometry></collision>
    <visual name="torso_box1"><origin xyz="-0.01 0 -0.06" rpy="0 0 0"/><geometry><box size="0.08 0.1 0.05"/></geometry><material name="grey"/></visual>
    <collision name="torso_box1"><origin xyz="-0.01 0 -0.06" rpy="0 0 0"/><geometry><box size="0.08 0.1 0.05"/></geometry></collision>
  </link>
  <joint name="HeadYaw" type="revolute">
    <parent link="torso"/><child link="Neck"/><origin xyz="0 0 0.1265" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.0857" upper="2.0857" effort="2" velocity="5"/>
  </joint>
  <link name="Neck">
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="0.06"/><inertia ixx="6e-05" ixy="0" ixz="0" iyy="6e-05" iyz="0" izz="6e-05"/></inertial>
  </link>
  <joint name="HeadPitch" type="revolute">
    <parent link="Neck"/><child link="Head"/><origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.672" upper="0.5149" effort="2" velocity="5"/>
  </joint>
  <link name="Head">
    <inertial><origin xyz="0 0 0.05" rpy="0 0 0"/><mass value="0.6"/><inertia ixx="0.0006" ixy="0" ixz="0" iyy="0.0006" iyz="0" izz="0.0006"/></inertial>
    <!-- skull above 3 cm over the neck joint, the narrower jaw and neck below it: one box of the
         skull's width down to the neck joint hit the shoulders at 35 deg HeadYaw with the head
         level, where the Nao turns its head freely -->
    <visual name="Head_box0"><origin xyz="-0.007 0 0.07225" rpy="0 0 0"/><geometry><box size="0.105 0.13 0.0845"/></geometry><material name="white"/></visual>
    <collision name="Head_box0"><origin xyz="-0.007 0 0.07225" rpy="0 0 0"/><geometry><box size="0.105 0.13 0.0845"/></geometry></collision>
    <visual name="Head_box2"><origin xyz="-0.007 0 0.015" rpy="0 0 0"/><geometry><box size="0.09 0.09 0.03"/></geometry><material name="white"/></visual>
    <collision name="Head_box2"><origin xyz="-0.007 0 0.015" rpy="0 0 0"/><geometry><box size="0.09 0.09 0.03"/></geometry></collision>
    <visual name="Head_box1"><origin xyz="0.035 0 0.135" rpy="0 0 0"/><geometry><box size="0.035 0.18 0.035"/></geometry><material name="dark"/></visual>
    <collision name="Head_box1"><origin xyz="0.035 0 0.135" rpy="0 0 0"/><geometry><box size="0.035 0.18 0.035"/></geometry></collision>
  </link>
  <joint name="CameraTop_joint" type="fixed">
    <parent link="Head"/><child link="CameraTop"/><origin xyz="0.05871 0 0.06364" rpy="0 0.0209 0"/>
  </joint>
  <link name="CameraTop">
  </link>
  <joint name="CameraTop_optical_joint" type="fixed">
    <parent link="CameraTop"/><child link="CameraTop_optical"/><origin xyz="0 0 0" rpy="-1.5708 0 -1.5708"/>
  </joint>
  <link name="CameraTop_optical">
  </link>
  <joint name="CameraBottom_joint" type="fixed">
    <parent link="Head"/><child link="CameraBottom"/><origin xyz="0.05071 0 0.01774" rpy="0 0.6929 0"/>
  </joint>
  <link name="CameraBottom">
  </link>
  <joint name="CameraBottom_optical_joint" type="fixed">
    <parent link="CameraBottom"/><child link="CameraBottom_optical"/><origin xyz="0 0 0" rpy="-1.5708 0 -1.5708"/>
  </joint>
  <link name="CameraBottom_optical">
  </link>
  <joint name="RgbdCamera_joint" type="fixed">
    <parent link="Head"/><child link="RgbdCamera"/><origin xyz="0.055 0 0.14" rpy="0 0.5236 0"/>
  </joint>
  <link name="RgbdCamera">
  </link>
  <joint name="RgbdCamera_optical_joint" type="fixed">
    <parent link="RgbdCamera"/><child link="RgbdCamera_optical"/><origin xyz="0 0 0" rpy="-1.5708 0 -1.5708"/>
  </joint>
  <link name="RgbdCamera_optical">
  </link>
  <joint name="LShoulderPitch" type="revolute">
    <parent link="torso"/><child link="LShoulder"/><origin xyz="0 0.098 0.1" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.0857" upper="2.0857" effort="2" velocity="5"/>
  </joint>
  <link name="LShoulder">
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="0.07"/><inertia ixx="7e-05" ixy="0" ixz="0" iyy="7e-05" iyz="0" izz="7e-05"/></inertial>
    <visual name="LShoulder_sphere0"><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.032"/></geometry><material name="white"/></visual>
    <collision name="LShoulder_sphere0"><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.032"/></geometry></collision>
  </link>
  <joint name="LShoulderRoll" type="revolute">
    <parent link="LShoulder"/><child link="LBicep"/><origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.3142" upper="1.3265" effort="2" velocity="5"/>
  </joint>
  <link name="LBicep">
    <inertial><origin xyz="0.02 0 0" rpy="0 0 0"/><mass value="0.16"/><inertia ixx="0.00016" ixy="0" ixz="0" iyy="0.00016" iyz="0" izz="0.00016"/></inertial>
    <visual name="LBicep_capsule0"><origin xyz="0.055 0.004 0" rpy="0 1.5708 0"/><geometry><cylinder radius="0.028" length="0.065"/></geometry><material name="white"/></visual>
    <collision name="LBicep_capsule0"><origin xyz="0.055 0.004 0" rpy="0 1.5708 0"/><geometry><cylinder radius="0.028" length="0.065"/></geometry></collision>
  </link>
  <joint name="LElbowYaw" type="revolute">
    <parent link="LBicep"/><child link="LElbow"/><origin xyz="0.105 0.015 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-2.0857" upper="2.0857" effort="2" velocity="5"/>
  </joint>
  <link name="LElbow">
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="0.06"/><inertia ixx="6e-05" ixy="0" ixz="0" iyy="6e-05" iyz="0" izz="6e-05"/></inertial>
  </link>
  <joint name="LElbowRoll" type="revolute">
    <parent link="LElbow"/><child link="LForeArm"/><origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.5446" upper="-0.0349" effort="2" velocity="5"/>
  </joint>
  <link name="LForeArm">
    <inertial><origin xyz="0.025 0 0" rpy="0 0 0"/><mass value="0.08"/><inertia ixx="8e-05" ixy="0" ixz="0" iyy="8e-05" iyz="0" izz="8e-05"/></inertial>
    <visual name="LForeArm_capsule0"><origin xyz="0.03 0 0" rpy="0 1.5708 0"/><geometry><cylinder radius="0.025" length="0.035"/></geometry><material name="white"/></visual>
    <collision name="LForeArm_capsule0"><origin xyz="0.03 0 0" rpy="0 1.5708 0"/><geometry><cylinder radius="0.025" length="0.035"/></geometry></collision>
  </link>
  <joint name="LWristYaw" type="revolute">
    <parent link="LForeArm"/><child link="l_wrist"/><origin xyz="0.05595 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.8239" upper="1.8239" effort="2" velocity="5"/>
  </joint>
  <link name="l_wrist">
    <inertial><origin xyz="0.03 0 0" rpy="0 0 0"/><mass value="0.18"/><inertia ixx="0.00018" ixy="0" ixz="0" iyy="0.00018" iyz="0" izz="0.00018"/></inertial>
    <visual name="l_wrist_box0"><origin xyz="0.045 0 -0.008" rpy="0 0 0"/><geometry><box size="0.075 0.045 0.05"/></geometry><material name="grey"/></visual>
    <collision name="l_wrist_box0"><origin xyz="0.045 0 -0.008" rpy="0 0 0"/><geometry><box size="0.075 0.045 0.05"/></geometry></collision>
  </link>
  <joint name="LHand" type="revolute">
    <parent link="l_wrist"/><child link="l_finger"/><origin xyz="0.05775 0 -0.01231" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="1" effort="2" velocity="2"/>
  </joint>
  <link name="l_finger">
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="0.01"/><inertia ixx="1e-05" ixy="0" ixz="0" iyy="1e-05" iyz="0" izz="1e-05"/></inertial>
  </link>
  <joint name="l_gripper_joint" type="fixed">
    <parent link="l_wrist"/><child link="l_gripper"/><origin xyz="0.05775 0 -0.01231" rpy="0 0 0"/>
  </joint>
  <link name="l_gripper">
  </link>
  <joint name="l_hand_marker_joint" type="fixed">
    <parent link="l_wrist"/><child link="l_hand_marker"/><origin xyz="0.045 0 0.0175" rpy="0 0 0"/>
  </joint>
  <link name="l_hand_marker">
  </link>
  <joint name="RShoulderPitch" type="revolute">
    <parent link="torso"/><child link="RShoulder"/><origin xyz="0 -0.098 0.1" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.0857" upper="2.0857" effort="2" velocity="5"/>
  </joint>
  <link name="RShoulder">
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="0.07"/><inertia ixx="7e-05" ixy="0" ixz="0" iyy="7e-05" iyz="0" izz="7e-05"/></inertial>
    <visual name="RShoulder_sphere0"><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.032"/></geometry><material name="white"/></visual>
    <collision name="RShoulder_sphere0"><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.032"/></geometry></collision>
  </link>
  <joint name="RShoulderRoll" type="revolute">
    <parent link="RShoulder"/><child link="RBicep"/><origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.3265" upper="0.3142" effort="2" velocity="5"/>
  </joint>
  <link name="RBicep">
    <inertial><origin xyz="0.02 0 0" rpy="0 0 0"/><mass value="0.16"/><inertia ixx="0.00016" ixy="0" ixz="0" iyy="0.00016" iyz="0" izz="0.00016"/></inertial>
    <visual name="RBicep_capsule0"><origin xyz="0.055 -0.004 0" rpy="0 1.5708 0"/><geometry><cylinder radius="0.028" length="0.065"/></geometry><material name="white"/></visual>
    <collision name="RBicep_capsule0"><origin xyz="0.055 -0.004 0" rpy="0 1.5708 0"/><geometry><cylinder radius="0.028" length="0.065"/></geometry></collision>
  </link>
  <joint name="RElbowYaw" type="revolute">
    <parent link="RBicep"/><child link="RElbow"/><origin xyz="0.105 -0.015 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-2.0857" upper="2.0857" effort="2" velocity="5"/>
  </joint>
  <link name="RElbow">
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="0.06"/><inertia ixx="6e-05" ixy="0" ixz="0" iyy="6e-05" iyz="0" izz="6e-05"/></inertial>
  </link>
  <joint name="RElbowRoll" type="revolute">
    <parent link="RElbow"/><child link="RForeArm"/><origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0.0349" upper="1.5446" effort="2" velocity="5"/>
  </joint>
  <link name="RForeArm">
    <inertial><origin xyz="0.025 0 0" rpy="0 0 0"/><mass value="0.08"/><inertia ixx="8e-05" ixy="0" ixz="0" iyy="8e-05" iyz="0" izz="8e-05"/></inertial>
    <visual name="RForeArm_capsule0"><origin xyz="0.03 0 0" rpy="0 1.5708 0"/><geometry><cylinder radius="0.025" length="0.035"/></geometry><material name="white"/></visual>
    <collision name="RForeArm_capsule0"><origin xyz="0.03 0 0" rpy="0 1.5708 0"/><geometry><cylinder radius="0.025" length="0.035"/></geometry></collision>
  </link>
  <joint name="RWristYaw" type="revolute">
    <parent link="RForeArm"/><child link="r_wrist"/><origin xyz="0.05595 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.8239" upper="1.8239" effort="2" velocity="5"/>
  </joint>
  <link name="r_wrist">
    <inertial><origin xyz="0.03 0 0" rpy="0 0 0"/><mass value="0.18"/><inertia ixx="0.00018" ixy="0" ixz="0" iyy="0.00018" iyz="0" izz="0.00018"/></inertial>
    <visual name="r_wrist_box0"><origin xyz="0.045 0 -0.008" rpy="0 0 0"/><geometry><box size="0.075 0.045 0.05"/></geometry><material name="grey"/></visual>
    <collision name="r_wrist_box0"><origin xyz="0.045 0 -0.008" rpy="0 0 0"/><geometry><box size="0.075 0.045 0.05"/></geometry></collision>
  </link>
  <joint name="RHand" type="revolute">
    <parent link="r_wrist"/><child link="r_finger"/><origin xyz="0.05775 0 -0.01213" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="1" effort="2" velocity="2"/>
  </joint>
  <link name="r_finger">
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="0.01"/><inertia ixx="1e-05" ixy="0" ixz="0" iyy="1e-05" iyz="0" izz="1e-05"/></inertial>
  </link>
  <joint name="r_gripper_joint" type="fixed">
    <parent link="r_wrist"/><child link="r_gripper"/><origin xyz="0.05775 0 -0.01213" rpy="0 0 0"/>
  </joint>
  <link name="r_gripper">
  </link>
  <joint name="r_hand_marker_joint" type="fixed">
    <parent link="r_wrist"/><child link="r_hand_marker"/><origin xyz="0.045 0 0.0175" rpy="0 0 0"/>
  </joint>
  <link name="r_hand_marker">
  </link>
  <joint name="LHipYawPitch" type="revolute">
    <parent link="torso"/><child link="LPelvis"/><origin xyz="0 0.05 -0.085" rpy="0 0 0"/>
    <axis xyz="0 0.707107 -0.707107"/>
    <limit lower="-1.1453" upper="0.7407" effort="2" velocity="5"/>
  </joint>
  <link name="LPelvis">
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="0.07"/><inertia ixx="7e-05" ixy="0" ixz="0" iyy="7e-05" iyz="0" izz="7e-05"/></inertial>
  </link>
  <joint name="LHipRoll" type="revolute">
    <parent link="LPelvis"/><child link="LHip"/><origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.3794" upper="0.7905" effort="2" velocity="5"/>
  </joint>
  <link name="LHip">
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="0.14"/><inertia ixx="0.00014" ixy="0" ixz="0" iyy="0.00014" iyz="0" izz="0.00014"/></inertial>
    <visual name="LHip_sphere0"><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.03"/></geometry><material name="grey"/></visual>
    <collision name="LHip_sphere0"><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.03"/></geometry></collision>
  </link>
  <joint name="LHipPitch" type="revolute">
    <parent link="LHip"/><child link="LThigh"/><origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.5359" upper="0.484" effort="2" velocity="5"/>
  </joint>
  <link name="LThigh">
    <inertial><origin xyz="0 0 -0.05" rpy="0 0 0"/><mass value="0.39"/><inertia ixx="0.00039" ixy="0" ixz="0" iyy="0.00039" iyz="0" izz="0.00039"/></inertial>
    <visual name="LThigh_capsule0"><origin xyz="0 0 -0.05" rpy="0 0 0"/><geometry><cylinder radius="0.034" length="0.06"/></geometry><material name="white"/></visual>
    <collision name="LThigh_capsule0"><origin xyz="0 0 -0.05" rpy="0 0 0"/><geometry><cylinder radius="0.034" length="0.06"/></geometry></collision>
  </link>
  <joint name="LKneePitch" type="revolute">
    <parent link="LThigh"/><child link="LTibia"/><origin xyz="0 0 -0.1" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.0923" upper="2.1126" effort="2" velocity="5"/>
  </joint>
  <link name="LTibia">
    <inertial><origin xyz="0 0 -0.05" rpy="0 0 0"/><mass value="0.29"/><inertia ixx="0.00029" ixy="0" ixz="0" iyy="0.00029" iyz="0" izz="0.00029"/></inertial>
    <visual name="LTibia_capsule0"><origin xyz="0 0 -0.05" rpy="0 0 0"/><geometry><cylinder radius="0.032" length="0.06"/></geometry><material name="white"/></visual>
    <collision name="LTibia_capsule0"><origin xyz="0 0 -0.05" rpy="0 0 0"/><geometry><cylinder radius="0.032" length="0.06"/></geometry></collision>
  </link>
  <joint name="LAnklePitch" type="revolute">
    <parent link="LTibia"/><child link="LAnklePitch_link"/><origin xyz="0 0 -0.1029" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.1894" upper="0.9226" effort="2" velocity="5"/>
  </joint>
  <link name="LAnklePitch_link">
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="0.13"/><inertia ixx="0.00013" ixy="0" ixz="0" iyy="0.00013" iyz="0" izz="0.00013"/></inertial>
  </link>
  <joint name="LAnkleRoll" type="revolute">
    <parent link="LAnklePitch_link"/><child link="l_ankle"/><origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.3978" upper="0.769" effort="2" velocity="5"/>
  </joint>
  <link name="l_ankle">
    <inertial><origin xyz="0.02 0 -0.03" rpy="0 0 0"/><mass value="0.17"/><inertia ixx="0.00017" ixy="0" ixz="0" iyy="0.00017" iyz="0" izz="0.00017"/></inertial>
    <visual name="l_ankle_box0"><origin xyz="0.02 0.006 -0.02511" rpy="0 0 0"/><geometry><box size="0.16 0.088 0.03"/></geometry><material name="white"/></visual>
    <collision name="l_ankle_box0"><origin xyz="0.02 0.006 -0.02511" rpy="0 0 0"/><geometry><box size="0.16 0.088 0.03"/></geometry></collision>
    <visual name="l_ankle_box1"><origin xyz="0 0 0" rpy="0 0 0"/><geometry><box size="0.05 0.05 0.03"/></geometry><material name="grey"/></visual>
    <collision name="l_ankle_box1"><origin xyz="0 0 0" rpy="0 0 0"/><geometry><box size="0.05 0.05 0.03"/></geometry></collision>
  </link>
  <joint name="l_sole_joint" type="fixed">
    <parent link="l_ankle"/><child link="l_sole"/><origin xyz="0 0 -0.04511" rpy="0 0 0"/>
  </joint>
  <link name="l_sole">
  </link>
  <joint name="l_foot_marker_joint" type="fixed">
    <parent link="l_ankle"/><child link="l_foot_marker"/><origin xyz="0.07 0 -0.0101" rpy="0 0 0"/>
  </joint>
  <link name="l_foot_marker">
  </link>
  <joint name="RHipYawPitch" type="revolute">
    <parent link="torso"/><child link="RPelvis"/><origin xyz="0 -0.05 -0.085" rpy="0 0 0"/>
    <axis xyz="0 0.707107 0.707107"/>
    <limit lower="-1.1453" upper="0.7407" effort="2" velocity="5"/>
    <mimic joint="LHipYawPitch" multiplier="1" offset="0"/>
  </joint>
  <link name="RPelvis">
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="0.07"/><inertia ixx="7e-05" ixy="0" ixz="0" iyy="7e-05" iyz="0" izz="7e-05"/></inertial>
  </link>
  <joint name="RHipRoll" type="revolute">
    <parent link="RPelvis"/><child link="RHip"/><origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.7905" upper="0.3794" effort="2" velocity="5"/>
  </joint>
  <link name="RHip">
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="0.14"/><inertia ixx="0.00014" ixy="0" ixz="0" iyy="0.00014" iyz="0" izz="0.00014"/></inertial>
    <visual name="RHip_sphere0"><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.03"/></geometry><material name="grey"/></visual>
    <collision name="RHip_sphere0"><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.03"/></geometry></collision>
  </link>
  <joint name="RHipPitch" type="revolute">
    <parent link="RHip"/><child link="RThigh"/><origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.5359" upper="0.484" effort="2" velocity="5"/>
  </joint>
  <link name="RThigh">
    <inertial><origin xyz="0 0 -0.05" rpy="0 0 0"/><mass value="0.39"/><inertia ixx="0.00039" ixy="0" ixz="0" iyy="0.00039" iyz="0" izz="0.00039"/></inertial>
    <visual name="RThigh_capsule0"><origin xyz="0 0 -0.05" rpy="0 0 0"/><geometry><cylinder radius="0.034" length="0.06"/></geometry><material name="white"/></visual>
    <collision name="RThigh_capsule0"><origin xyz="0 0 -0.05" rpy="0 0 0"/><geometry><cylinder radius="0.034" length="0.06"/></geometry></collision>
  </link>
  <joint name="RKneePitch" type="revolute">
    <parent link="RThigh"/><child link="RTibia"/><origin xyz="0 0 -0.1" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.0923" upper="2.1126" effort="2" velocity="5"/>
  </joint>
  <link name="RTibia">
    <inertial><origin xyz="0 0 -0.05" rpy="0 0 0"/><mass value="0.29"/><inertia ixx="0.00029" ixy="0" ixz="0" iyy="0.00029" iyz="0" izz="0.00029"/></inertial>
    <visual name="RTibia_capsule0"><origin xyz="0 0 -0.05" rpy="0 0 0"/><geometry><cylinder radius="0.032" length="0.06"/></geometry><material name="white"/></visual>
    <collision name="RTibia_capsule0"><origin xyz="0 0 -0.05" rpy="0 0 0"/><geometry><cylinder radius="0.032" length="0.06"/></geometry></collision>
  </link>
  <joint name="RAnklePitch" type="revolute">
    <parent link="RTibia"/><child link="RAnklePitch_link"/><origin xyz="0 0 -0.1029" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.1863" upper="0.932" effort="2" velocity="5"/>
  </joint>
  <link name="RAnklePitch_link">
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="0.13"/><inertia ixx="0.00013" ixy="0" ixz="0" iyy="0.00013" iyz="0" izz="0.00013"/></inertial>
  </link>
  <joint name="RAnkleRoll" type="revolute">
    <parent link="RAnklePitch_link"/><child link="r_ankle"/><origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.769" upper="0.3978" effort="2" velocity="5"/>
  </joint>
  <link name="r_ankle">
    <inertial><origin xyz="0.02 0 -0.03" rpy="0 0 0"/><mass value="0.17"/><inertia ixx="0.00017" ixy="0" ixz="0" iyy="0.00017" iyz="0" izz="0.00017"/></inertial>
    <visual name="r_ankle_box0"><origin xyz="0.02 -0.006 -0.02511" rpy="0 0 0"/><geometry><box size="0.16 0.088 0.03"/></geometry><material name="white"/></visual>
    <collision name="r_ankle_box0"><origin xyz="0.02 -0.006 -0.02511" rpy="0 0 0"/><geometry><box size="0.16 0.088 0.03"/></geometry></collision>
    <visual name="r_ankle_box1"><origin xyz="0 0 0" rpy="0 0 0"/><geometry><box size="0.05 0.05 0.03"/></geometry><material name="grey"/></visual>
    <collision name="r_ankle_box1"><origin xyz="0 0 0" rpy="0 0 0"/><geometry><box size="0.05 0.05 0.03"/></geometry></collision>
  </link>
  <joint name="r_sole_joint" type="fixed">
    <parent link="r_ankle"/><child link="r_sole"/><origin xyz="0 0 -0.04511" rpy="0 0 0"/>
  </joint>
  <link name="r_sole">
  </link>
  <joint name="r_foot_marker_joint" type="fixed">
    <parent link="r_ankle"/><child link="r_foot_marker"/><origin xyz="0.07 0 -0.0101" rpy="0 0 0"/>
  </joint>
  <link name="r_foot_marker">
  </link>
  <joint name="ImuTorsoAccelerometer_joint" type="fixed">
    <parent link="torso"/><child link="ImuTorsoAccelerometer"/><origin xyz="-0.008 0.006 0.027" rpy="0 0 0"/>
  </joint>
  <link name="ImuTorsoAccelerometer">
  </link>
  <joint name="ImuTorsoGyrometer_joint" type="fixed">
    <parent link="torso"/><child link="ImuTorsoGyrometer"/><origin xyz="-0.008 0.006 0.029" rpy="0 0 0"/>
  </joint>
  <link name="ImuTorsoGyrometer">
  </link>
</robot>
