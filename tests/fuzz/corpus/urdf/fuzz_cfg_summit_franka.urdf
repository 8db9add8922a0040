<?xml version="1.0"?>
<!--
  summit_franka: the AutoMoMa service's own default mobile manipulator.
  Written for this project from published kinematic facts; no third-party file copied.

  Frames
    base_link      on the floor (z = 0 at the floor), centred in the footprint,
                   x forward, y left, z up.  The planner inserts its virtual planar
                   base (base_x, base_y prismatic, base_yaw revolute) in front of
                   base_link; this file has no planar/floating joint.
    Base           Summit-XL-class 4-wheel skid-steer base: footprint 0.72 x 0.61 m
                   (wheels included), wheel radius 0.127 m (wheel diameter ~0.25 m),
                   wheelbase 0.46 m, track 0.51 m, chassis top plate at z = 0.38 m,
                   about 45 kg.  Wheel joints are continuous and meant to be locked.
    Arm mount      panda_link0 at (0.16, 0, 0.38) in base_link (on the top plate,
                   slightly forward of the centre).
    Arm            Franka-Panda-like 7-DoF arm.  Joint origins are the Craig
                   (modified DH) parameters published by Franka Emika,
                     T_(i-1,i) = RotX(alpha_i) TransX(a_i) RotZ(q_i) TransZ(d_i)
                     a     = [0, 0, 0, 0.0825, -0.0825, 0, 0.088]
                     d     = [0.333, 0, 0.316, 0, 0.384, 0, 0]
                     alpha = [0, -pi/2, pi/2, pi/2, -pi/2, pi/2, pi/2]
                   written as URDF origins xyz = (a, -d sin(alpha), d cos(alpha)),
                   rpy = (alpha, 0, 0), axis 0 0 1.  Flange panda_link8 at
                   d = 0.107 along link7 z; panda_hand rotated -pi/4 about the
                   flange z.  Limits and velocities from Franka's datasheet.
    Gripper        parallel gripper, fingers on prismatic joints (0 .. 0.04 m each,
                   0.08 m stroke) 0.0584 m along the hand z; panda_finger_joint2
                   mimics panda_finger_joint1.  Finger pad inner faces lie on the
                   finger frames' y = 0 planes, so the opening is 2 q.
    panda_tcp      tool centre point, 0.1034 m along the hand z (between the finger
                   pads), same orientation as panda_hand: z = approach, y = closing.
  Collision geometry: primitives only (box/cylinder), sized to envelop each link
  (checked against the Panda link extents and a published cuRobo sphere model).
  Masses: base ~45 kg; arm link masses from the identified Panda model of
  Gaz et al. (RA-L 2019); inertia tensors are those of the collision primitives
  (uniform density) at that mass.
-->
<robot name="summit_franka">
  <material name="chassis_grey"><color rgba="0.35 0.35 0.38 1"/></material>
  <material name="wheel_black"><color rgba="0.08 0.08 0.08 1"/></material>
  <material name="panda_white"><color rgba="0.92 0.92 0.92 1"/></material>
  <material name="panda_dark"><color rgba="0.25 0.25 0.27 1"/></material>
  <!-- chassis: body between the wheels + top plate over them (z = 0 is the floor) -->
  <link name="base_link">
    <inertial>
      <origin xyz="0 0 0.244698795180723" rpy="0 0 0"/>
      <mass value="39"/>
      <inertia ixx="0.860972" ixy="0" ixz="0" iyy="1.9534" iyz="0" izz="2.27717"/>
    </inertial>
    <visual name="chassis_body">
      <origin xyz="0 0 0.23" rpy="0 0 0"/>
      <geometry><box size="0.72 0.4 0.26"/></geometry>
      <material name="chassis_grey"/>
    </visual>
    <visual name="chassis_top_plate">
      <origin xyz="0 0 0.37" rpy="0 0 0"/>
      <geometry><box size="0.72 0.61 0.02"/></geometry>
      <material name="chassis_grey"/>
    </visual>
    <collision name="chassis_body">
      <origin xyz="0 0 0.23" rpy="0 0 0"/>
      <geometry><box size="0.72 0.4 0.26"/></geometry>
    </collision>
    <collision name="chassis_top_plate">
      <origin xyz="0 0 0.37" rpy="0 0 0"/>
      <geometry><box size="0.72 0.61 0.02"/></geometry>
    </collision>
  </link>
  <joint name="front_left_wheel_joint" type="continuous">
    <parent link="base_link"/>
    <child link="front_left_wheel_link"/>
    <origin xyz="0.23 0.2525 0.127" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit effort="100" velocity="10"/>
  </joint>
  <link name="front_left_wheel_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1.5"/>
      <inertia ixx="0.00706087" ixy="0" ixz="0" iyy="0.0120967" iyz="0" izz="0.00706087"/>
    </inertial>
    <visual name="front_left_wheel_link_tyre">
      <origin xyz="0 0 0" rpy="1.5707963267949 0 0"/>
      <geometry><cylinder radius="0.127" length="0.09"/></geometry>
      <material name="wheel_black"/>
    </visual>
    <collision name="front_left_wheel_link_tyre">
      <origin xyz="0 0 0" rpy="1.5707963267949 0 0"/>
      <geometry><cylinder radius="0.127" length="0.09"/></geometry>
    </collision>
  </link>
  <joint name="front_right_wheel_joint" type="continuous">
    <parent link="base_link"/>
    <child link="front_right_wheel_link"/>
    <origin xyz="0.23 -0.2525 0.127" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit effort="100" velocity="10"/>
  </joint>
  <link name="front_right_wheel_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1.5"/>
      <inertia ixx="0.00706087" ixy="0" ixz="0" iyy="0.0120967" iyz="0" izz="0.00706087"/>
    </inertial>
    <visual name="front_right_wheel_link_tyre">
      <origin xyz="0 0 0" rpy="1.5707963267949 0 0"/>
      <geometry><cylinder radius="0.127" length="0.09"/></geometry>
      <material name="wheel_black"/>
    </visual>
    <collision name="front_right_wheel_link_tyre">
      <origin xyz="0 0 0" rpy="1.5707963267949 0 0"/>
      <geometry><cylinder radius="0.127" length="0.09"/></geometry>
    </collision>
  </link>
  <joint name="rear_left_wheel_joint" type="continuous">
    <parent link="base_link"/>
    <child link="rear_left_wheel_link"/>
    <origin xyz="-0.23 0.2525 0.127" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit effort="100" velocity="10"/>
  </joint>
  <link name="rear_left_wheel_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1.5"/>
      <inertia ixx="0.00706087" ixy="0" ixz="0" iyy="0.0120967" iyz="0" izz="0.00706087"/>
    </inertial>
    <visual name="rear_left_wheel_link_tyre">
      <origin xyz="0 0 0" rpy="1.5707963267949 0 0"/>
      <geometry><cylinder radius="0.127" length="0.09"/></geometry>
      <material name="wheel_black"/>
    </visual>
    <collision name="rear_left_wheel_link_tyre">
      <origin xyz="0 0 0" rpy="1.5707963267949 0 0"/>
      <geometry><cylinder radius="0.127" length="0.09"/></geometry>
    </collision>
  </link>
  <joint name="rear_right_wheel_joint" type="continuous">
    <parent link="base_link"/>
    <child link="rear_right_wheel_link"/>
    <origin xyz="-0.23 -0.2525 0.127" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit effort="100" velocity="10"/>
  </joint>
  <link name="rear_right_wheel_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1.5"/>
      <inertia ixx="0.00706087" ixy="0" ixz="0" iyy="0.0120967" iyz="0" izz="0.00706087"/>
    </inertial>
    <visual name="rear_right_wheel_link_tyre">
      <origin xyz="0 0 0" rpy="1.5707963267949 0 0"/>
      <geometry><cylinder radius="0.127" length="0.09"/></geometry>
      <material name="wheel_black"/>
    </visual>
    <collision name="rear_right_wheel_link_tyre">
      <origin xyz="0 0 0" rpy="1.5707963267949 0 0"/>
      <geometry><cylinder radius="0.127" length="0.09"/></geometry>
    </collision>
  </link>
  <!-- arm mount on the top plate -->
  <joint name="panda_mount_joint" type="fixed">
    <parent link="base_link"/>
    <child link="panda_link0"/>
    <origin xyz="0.16 0 0.38" rpy="0 0 0"/>
  </joint>
  <link name="panda_link0">
    <inertial>
      <origin xyz="-0.0427992351922736 0 0.0598135434095074" rpy="0 0 0"/>
      <mass value="2.9"/>
      <inertia ixx="0.00955631" ixy="0" ixz="-0.000213371" iyy="0.0131319" iyz="0" izz="0.0145249"/>
    </inertial>
    <visual name="link0_base">
      <origin xyz="0 0 0.07" rpy="0 0 0"/>
      <geometry><cylinder radius="0.075" length="0.14"/></geometry>
      <material name="panda_white"/>
    </visual>
    <visual name="link0_rear">
      <origin xyz="-0.1 0 0.0625" rpy="0 0 0"/>
      <geometry><box size="0.12 0.14 0.125"/></geometry>
      <material name="panda_white"/>
    </visual>
    <visual name="link0_foot">
      <origin xyz="-0.0325 0 0.0375" rpy="0 0 0"/>
      <geometry><box size="0.095 0.194 0.075"/></geometry>
      <material name="panda_white"/>
    </visual>
    <collision name="link0_base">
      <origin xyz="0 0 0.07" rpy="0 0 0"/>
      <geometry><cylinder radius="0.075" length="0.14"/></geometry>
    </collision>
    <collision name="link0_rear">
      <origin xyz="-0.1 0 0.0625" rpy="0 0 0"/>
      <geometry><box size="0.12 0.14 0.125"/></geometry>
    </collision>
    <collision name="link0_foot">
      <origin xyz="-0.0325 0 0.0375" rpy="0 0 0"/>
      <geometry><box size="0.095 0.194 0.075"/></geometry>
    </collision>
  </link>
  <!-- DH: a=0 d=0.333 alpha=+0.0000 -->
  <joint name="panda_joint1" type="revolute">
    <parent link="panda_link0"/>
    <child link="panda_link1"/>
    <origin xyz="0 0 0.333" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" effort="87" velocity="2.175"/>
  </joint>
  <link name="panda_link1">
    <inertial>
      <origin xyz="0 -0.018025641025641 -0.0512820512820513" rpy="0 0 0"/>
      <mass value="4.970684"/>
      <inertia ixx="0.0340809" ixy="0" ixz="0" iyy="0.0271324" iyz="0.00459486" izz="0.0153092"/>
    </inertial>
    <visual name="link1_column">
      <origin xyz="0 0 -0.1" rpy="0 0 0"/>
      <geometry><cylinder radius="0.058" length="0.2"/></geometry>
      <material name="panda_white"/>
    </visual>
    <visual name="link1_j2_housing">
      <origin xyz="0 -0.037 0" rpy="1.5707963267949 0 0"/>
      <geometry><cylinder radius="0.058" length="0.19"/></geometry>
      <material name="panda_white"/>
    </visual>
    <collision name="link1_column">
      <origin xyz="0 0 -0.1" rpy="0 0 0"/>
      <geometry><cylinder radius="0.058" length="0.2"/></geometry>
    </collision>
    <collision name="link1_j2_housing">
      <origin xyz="0 -0.037 0" rpy="1.5707963267949 0 0"/>
      <geometry><cylinder radius="0.058" length="0.19"/></geometry>
    </collision>
  </link>
  <!-- DH: a=0 d=0 alpha=-1.5708 -->
  <joint name="panda_joint2" type="revolute">
    <parent link="panda_link1"/>
    <child link="panda_link2"/>
    <origin xyz="0 0 0" rpy="-1.5707963267949 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.7628" upper="1.7628" effort="87" velocity="2.175"/>
  </joint>
  <link name="panda_link2">
    <inertial>
      <origin xyz="0 -0.0512820512820513 0.018025641025641" rpy="0 0 0"/>
      <mass value="0.646926"/>
      <inertia ixx="0.00443557" ixy="0" ixz="0" iyy="0.00199247" iyz="-0.000598013" izz="0.00353123"/>
    </inertial>
    <visual name="link2_j2_housing">
      <origin xyz="0 0 0.037" rpy="0 0 0"/>
      <geometry><cylinder radius="0.058" length="0.19"/></geometry>
      <material name="panda_white"/>
    </visual>
    <visual name="link2_upper_arm">
      <origin xyz="0 -0.1 0" rpy="1.5707963267949 0 0"/>
      <geometry><cylinder radius="0.058" length="0.2"/></geometry>
      <material name="panda_white"/>
    </visual>
    <collision name="link2_j2_housing">
      <origin xyz="0 0 0.037" rpy="0 0 0"/>
      <geometry><cylinder radius="0.058" length="0.19"/></geometry>
    </collision>
    <collision name="link2_upper_arm">
      <origin xyz="0 -0.1 0" rpy="1.5707963267949 0 0"/>
      <geometry><cylinder radius="0.058" length="0.2"/></geometry>
    </collision>
  </link>
  <!-- DH: a=0 d=0.316 alpha=+1.5708 -->
  <joint name="panda_joint3" type="revolute">
    <parent link="panda_link2"/>
    <child link="panda_link3"/>
    <origin xyz="0 -0.316 0" rpy="1.5707963267949 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" effort="87" velocity="2.175"/>
  </joint>
  <link name="panda_link3">
    <inertial>
      <origin xyz="0.0462256943194053 0.0127592215274716 -0.0209414744082715" rpy="0 0 0"/>
      <mass value="3.228604"/>
      <inertia ixx="0.0116625" ixy="-0.0014943" ixz="-0.0031254" iyy="0.0128132" iyz="-0.000862673" izz="0.0124383"/>
    </inertial>
    <visual name="link3_column">
      <origin xyz="0 0 -0.0625" rpy="0 0 0"/>
      <geometry><cylinder radius="0.058" length="0.125"/></geometry>
      <material name="panda_white"/>
    </visual>
    <visual name="link3_j4_housing">
      <origin xyz="0.0825 0.028 0" rpy="1.5707963267949 0 0"/>
      <geometry><cylinder radius="0.058" length="0.17"/></geometry>
      <material name="panda_white"/>
    </visual>
    <visual name="link3_bridge">
      <origin xyz="0.04125 0 0" rpy="0 0 0"/>
      <geometry><box size="0.0825 0.1 0.1"/></geometry>
      <material name="panda_white"/>
    </visual>
    <collision name="link3_column">
      <origin xyz="0 0 -0.0625" rpy="0 0 0"/>
      <geometry><cylinder radius="0.058" length="0.125"/></geometry>
    </collision>
    <collision name="link3_j4_housing">
      <origin xyz="0.0825 0.028 0" rpy="1.5707963267949 0 0"/>
      <geometry><cylinder radius="0.058" length="0.17"/></geometry>
    </collision>
    <collision name="link3_bridge">
      <origin xyz="0.04125 0 0" rpy="0 0 0"/>
      <geometry><box size="0.0825 0.1 0.1"/></geometry>
    </collision>
  </link>
  <!-- DH: a=0.0825 d=0 alpha=+1.5708 -->
  <joint name="panda_joint4" type="revolute">
    <parent link="panda_link3"/>
    <child link="panda_link4"/>
    <origin xyz="0.0825 0 0" rpy="1.5707963267949 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.0718" upper="-0.0698" effort="87" velocity="2.175"/>
  </joint>
  <link name="panda_link4">
    <inertial>
      <origin xyz="-0.0368856539433754 0.0223507419263502 0.0125904771088079" rpy="0 0 0"/>
      <mass value="3.587895"/>
      <inertia ixx="0.0133683" ixy="0.00365791" ixz="-0.00166625" iyy="0.0138271" iyz="0.00100966" izz="0.0147225"/>
    </inertial>
    <visual name="link4_j4_housing">
      <origin xyz="0 0 0.028" rpy="0 0 0"/>
      <geometry><cylinder radius="0.058" length="0.17"/></geometry>
      <material name="panda_white"/>
    </visual>
    <visual name="link4_forearm_root">
      <origin xyz="-0.0825 0.065 0" rpy="1.5707963267949 0 0"/>
      <geometry><cylinder radius="0.058" length="0.13"/></geometry>
      <material name="panda_white"/>
    </visual>
    <visual name="link4_bridge">
      <origin xyz="-0.04125 0 0" rpy="0 0 0"/>
      <geometry><box size="0.0825 0.1 0.1"/></geometry>
      <material name="panda_white"/>
    </visual>
    <collision name="link4_j4_housing">
      <origin xyz="0 0 0.028" rpy="0 0 0"/>
      <geometry><cylinder radius="0.058" length="0.17"/></geometry>
    </collision>
    <collision name="link4_forearm_root">
      <origin xyz="-0.0825 0.065 0" rpy="1.5707963267949 0 0"/>
      <geometry><cylinder radius="0.058" length="0.13"/></geometry>
    </collision>
    <collision name="link4_bridge">
      <origin xyz="-0.04125 0 0" rpy="0 0 0"/>
      <geometry><box size="0.0825 0.1 0.1"/></geometry>
    </collision>
  </link>
  <!-- DH: a=-0.0825 d=0.384 alpha=-1.5708 -->
  <joint name="panda_joint5" type="revolute">
    <parent link="panda_link4"/>
    <child link="panda_link5"/>
    <origin xyz="-0.0825 0.384 0" rpy="-1.5707963267949 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" effort="12" velocity="2.61"/>
  </joint>
  <link name="panda_link5">
    <inertial>
      <origin xyz="0 0.027412361659233 -0.089707855866321" rpy="0 0 0"/>
      <mass value="1.225946"/>
      <inertia ixx="0.0119888" ixy="0" ixz="0" iyy="0.0100515" iyz="-0.000912253" izz="0.00377815"/>
    </inertial>
    <visual name="link5_forearm">
      <origin xyz="0 0 -0.145" rpy="0 0 0"/>
      <geometry><cylinder radius="0.058" length="0.25"/></geometry>
      <material name="panda_white"/>
    </visual>
    <visual name="link5_j6_housing">
      <origin xyz="0 0.0375 0" rpy="1.5707963267949 0 0"/>
      <geometry><cylinder radius="0.058" length="0.19"/></geometry>
      <material name="panda_white"/>
    </visual>
    <visual name="link5_rib">
      <origin xyz="0 0.07 -0.1175" rpy="0 0 0"/>
      <geometry><box size="0.07 0.1 0.175"/></geometry>
      <material name="panda_white"/>
    </visual>
    <collision name="link5_forearm">
      <origin xyz="0 0 -0.145" rpy="0 0 0"/>
      <geometry><cylinder radius="0.058" length="0.25"/></geometry>
    </collision>
    <collision name="link5_j6_housing">
      <origin xyz="0 0.0375 0" rpy="1.5707963267949 0 0"/>
      <geometry><cylinder radius="0.058" length="0.19"/></geometry>
    </collision>
    <collision name="link5_rib">
      <origin xyz="0 0.07 -0.1175" rpy="0 0 0"/>
      <geometry><box size="0.07 0.1 0.175"/></geometry>
    </collision>
  </link>
  <!-- DH: a=0 d=0 alpha=+1.5708 -->
  <joint name="panda_joint6" type="revolute">
    <parent link="panda_link5"/>
    <child link="panda_link6"/>
    <origin xyz="0 0 0" rpy="1.5707963267949 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.0175" upper="3.7525" effort="12" velocity="2.61"/>
  </joint>
  <link name="panda_link6">
    <inertial>
      <origin xyz="0.046803324099723 0.00824376731301939 0.00280886426592798" rpy="0 0 0"/>
      <mass value="1.666555"/>
      <inertia ixx="0.00331711" ixy="-0.000565988" ixz="0.000219092" iyy="0.00549359" iyz="3.85901e-05" izz="0.00632614"/>
    </inertial>
    <visual name="link6_j6_housing">
      <origin xyz="0 0 0.006" rpy="0 0 0"/>
      <geometry><cylinder radius="0.052" length="0.105"/></geometry>
      <material name="panda_white"/>
    </visual>
    <visual name="link6_j7_housing">
      <origin xyz="0.088 0.0155 0" rpy="1.5707963267949 0 0"/>
      <geometry><cylinder radius="0.048" length="0.14"/></geometry>
      <material name="panda_white"/>
    </visual>
    <collision name="link6_j6_housing">
      <origin xyz="0 0 0.006" rpy="0 0 0"/>
      <geometry><cylinder radius="0.052" length="0.105"/></geometry>
    </collision>
    <collision name="link6_j7_housing">
      <origin xyz="0.088 0.0155 0" rpy="1.5707963267949 0 0"/>
      <geometry><cylinder radius="0.048" length="0.14"/></geometry>
    </collision>
  </link>
  <!-- DH: a=0.088 d=0 alpha=+1.5708 -->
  <joint name="panda_joint7" type="revolute">
    <parent link="panda_link6"/>
    <child link="panda_link7"/>
    <origin xyz="0.088 0 0" rpy="1.5707963267949 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" effort="12" velocity="2.61"/>
  </joint>
  <link name="panda_link7">
    <inertial>
      <origin xyz="0.0145948420840438 0.0145948420840438 0.0786145196666966" rpy="0 0 0"/>
      <mass value="0.735522"/>
      <inertia ixx="0.00108824" ixy="-0.000353231" ixz="-1.48729e-05" iyy="0.00108824" iyz="-1.48729e-05" izz="0.00177536"/>
    </inertial>
    <visual name="link7_flange_disc">
      <origin xyz="0 0 0.078" rpy="0 0 0"/>
      <geometry><cylinder radius="0.058" length="0.06"/></geometry>
      <material name="panda_dark"/>
    </visual>
    <visual name="link7_connector">
      <origin xyz="0.0475 0.0475 0.08" rpy="0 0 0"/>
      <geometry><box size="0.075 0.075 0.05"/></geometry>
      <material name="panda_dark"/>
    </visual>
    <collision name="link7_flange_disc">
      <origin xyz="0 0 0.078" rpy="0 0 0"/>
      <geometry><cylinder radius="0.058" length="0.06"/></geometry>
    </collision>
    <collision name="link7_connector">
      <origin xyz="0.0475 0.0475 0.08" rpy="0 0 0"/>
      <geometry><box size="0.075 0.075 0.05"/></geometry>
    </collision>
  </link>
  <!-- flange: d = 0.107 along link7 z -->
  <joint name="panda_joint8" type="fixed">
    <parent link="panda_link7"/>
    <child link="panda_link8"/>
    <origin xyz="0 0 0.107" rpy="0 0 0"/>
  </joint>
  <link name="panda_link8"/>
  <!-- hand rotated -pi/4 about the flange z -->
  <joint name="panda_hand_joint" type="fixed">
    <parent link="panda_link8"/>
    <child link="panda_hand"/>
    <origin xyz="0 0 0" rpy="0 0 -0.785398163397448"/>
  </joint>
  <link name="panda_hand">
    <inertial>
      <origin xyz="0 0 0.0195" rpy="0 0 0"/>
      <mass value="0.73"/>
      <inertia ixx="0.0032089" ixy="0" ixz="0" iyy="0.000775321" iyz="0" izz="0.00293192"/>
    </inertial>
    <visual name="hand_body">
      <origin xyz="0 0 0.0195" rpy="0 0 0"/>
      <geometry><box size="0.064 0.21 0.093"/></geometry>
      <material name="panda_white"/>
    </visual>
    <collision name="hand_body">
      <origin xyz="0 0 0.0195" rpy="0 0 0"/>
      <geometry><box size="0.064 0.21 0.093"/></geometry>
    </collision>
  </link>
  <!-- left finger moves along +y of the hand -->
  <joint name="panda_finger_joint1" type="prismatic">
    <parent link="panda_hand"/>
    <child link="panda_leftfinger"/>
    <origin xyz="0 0 0.0584" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="0.04" effort="20" velocity="0.2"/>
  </joint>
  <link name="panda_leftfinger">
    <inertial>
      <origin xyz="0 0.013 0.027" rpy="0 0 0"/>
      <mass value="0.015"/>
      <inertia ixx="4.49e-06" ixy="0" ixz="0" iyy="4.25e-06" iyz="0" izz="1.45e-06"/>
    </inertial>
    <visual name="leftfinger_pad">
      <origin xyz="0 0.013 0.027" rpy="0 0 0"/>
      <geometry><box size="0.022 0.026 0.054"/></geometry>
      <material name="panda_dark"/>
    </visual>
    <collision name="leftfinger_pad">
      <origin xyz="0 0.013 0.027" rpy="0 0 0"/>
      <geometry><box size="0.022 0.026 0.054"/></geometry>
    </collision>
  </link>
  <!-- right finger moves along -y of the hand -->
  <joint name="panda_finger_joint2" type="prismatic">
    <parent link="panda_hand"/>
    <child link="panda_rightfinger"/>
    <origin xyz="0 0 0.0584" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="0.04" effort="20" velocity="0.2"/>
    <mimic joint="panda_finger_joint1" multiplier="1" offset="0"/>
  </joint>
  <link name="panda_rightfinger">
    <inertial>
      <origin xyz="0 -0.013 0.027" rpy="0 0 0"/>
      <mass value="0.015"/>
      <inertia ixx="4.49e-06" ixy="0" ixz="0" iyy="4.25e-06" iyz="0" izz="1.45e-06"/>
    </inertial>
    <visual name="rightfinger_pad">
      <origin xyz="0 -0.013 0.027" rpy="0 0 0"/>
      <geometry><box size="0.022 0.026 0.054"/></geometry>
      <material name="panda_dark"/>
    </visual>
    <collision name="rightfinger_pad">
      <origin xyz="0 -0.013 0.027" rpy="0 0 0"/>
      <geometry><box size="0.022 0.026 0.054"/></geometry>
    </collision>
  </link>
  <!-- tool centre point between the finger pads: z = approach, y = finger closing axis -->
  <joint name="panda_tcp_joint" type="fixed">
    <parent link="panda_hand"/>
    <child link="panda_tcp"/>
    <origin xyz="0 0 0.1034" rpy="0 0 0"/>
  </joint>
  <link name="panda_tcp"/>
</robot>
