<?xml version="1.0"?>
<!-- lifter7: the project's second mobile manipulator, a Fetch-class robot written from
     the published kinematics of that class (round base, prismatic torso lift of 0.386 m,
     7-DoF arm: shoulder pan / lift, upper-arm roll, elbow flex, forearm roll, wrist
     flex / roll with continuous roll joints; joint origins, axes and limits as published
     for the Fetch arm) and a parallel gripper whose TCP approaches along x (gripper_tcp:
     x = approach, y = closing; the fingers open 0.045 m each and reach 0.01 m past it).
     Collision geometry: primitives sized to the links (no meshes). The planner moves
     the base through the virtual planar base (x, y, yaw); a differential drive's
     non-holonomic constraint is not modelled. -->
<robot name="lifter7">
  <link name="base_link">
    <visual><origin xyz="0 0 0.19" rpy="0 0 0"/><geometry><cylinder radius="0.28" length="0.36"/></geometry></visual>
    <collision><origin xyz="0 0 0.19" rpy="0 0 0"/><geometry><cylinder radius="0.28" length="0.36"/></geometry></collision>
  </link>
  <link name="torso_lift_link">
    <visual><origin xyz="-0.05 0 0.3" rpy="0 0 0"/><geometry><box size="0.2 0.3 0.6"/></geometry></visual>
    <collision><origin xyz="-0.05 0 0.3" rpy="0 0 0"/><geometry><box size="0.2 0.3 0.6"/></geometry></collision>
  </link>
  <link name="shoulder_pan_link">
    <visual><origin xyz="0.0 0 0.05" rpy="0 0 0"/><geometry><cylinder radius="0.06" length="0.1"/></geometry></visual>
    <collision><origin xyz="0.0 0 0.05" rpy="0 0 0"/><geometry><cylinder radius="0.06" length="0.1"/></geometry></collision>
    <visual><origin xyz="0.07 0 0.06" rpy="0 0 0"/><geometry><box size="0.12 0.1 0.08"/></geometry></visual>
    <collision><origin xyz="0.07 0 0.06" rpy="0 0 0"/><geometry><box size="0.12 0.1 0.08"/></geometry></collision>
  </link>
  <link name="shoulder_lift_link">
    <visual><origin xyz="0.11 0 0" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.055" length="0.2"/></geometry></visual>
    <collision><origin xyz="0.11 0 0" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.055" length="0.2"/></geometry></collision>
  </link>
  <link name="upperarm_roll_link">
    <visual><origin xyz="0.066 0 0" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.05" length="0.12"/></geometry></visual>
    <collision><origin xyz="0.066 0 0" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.05" length="0.12"/></geometry></collision>
  </link>
  <link name="elbow_flex_link">
    <visual><origin xyz="0.098 0 0" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.05" length="0.18"/></geometry></visual>
    <collision><origin xyz="0.098 0 0" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.05" length="0.18"/></geometry></collision>
  </link>
  <link name="forearm_roll_link">
    <visual><origin xyz="0.062 0 0" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.045" length="0.11"/></geometry></visual>
    <collision><origin xyz="0.062 0 0" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.045" length="0.11"/></geometry></collision>
  </link>
  <link name="wrist_flex_link">
    <visual><origin xyz="0.069 0 0" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.045" length="0.12"/></geometry></visual>
    <collision><origin xyz="0.069 0 0" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.045" length="0.12"/></geometry></collision>
  </link>
  <link name="wrist_roll_link">
    <visual><origin xyz="0.05 0 0" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.04" length="0.08"/></geometry></visual>
    <collision><origin xyz="0.05 0 0" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.04" length="0.08"/></geometry></collision>
  </link>
  <link name="gripper_link">
    <visual><origin xyz="-0.04 0 0" rpy="0 0 0"/><geometry><box size="0.06 0.12 0.06"/></geometry></visual>
    <collision><origin xyz="-0.04 0 0" rpy="0 0 0"/><geometry><box size="0.06 0.12 0.06"/></geometry></collision>
  </link>
  <link name="l_gripper_finger_link">
    <visual><origin xyz="0.02 0.007 0" rpy="0 0 0"/><geometry><box size="0.06 0.014 0.03"/></geometry></visual>
    <collision><origin xyz="0.02 0.007 0" rpy="0 0 0"/><geometry><box size="0.06 0.014 0.03"/></geometry></collision>
  </link>
  <link name="r_gripper_finger_link">
    <visual><origin xyz="0.02 -0.007 0" rpy="0 0 0"/><geometry><box size="0.06 0.014 0.03"/></geometry></visual>
    <collision><origin xyz="0.02 -0.007 0" rpy="0 0 0"/><geometry><box size="0.06 0.014 0.03"/></geometry></collision>
  </link>
  <link name="gripper_tcp">
  </link>
  <joint name="torso_lift_joint" type="prismatic"><parent link="base_link"/><child link="torso_lift_link"/>
    <origin xyz="-0.086875 0 0.37743" rpy="0 0 0"/><axis xyz="0 0 1"/><limit lower="0.0" upper="0.386" effort="30" velocity="0.1"/></joint>
  <joint name="shoulder_pan_joint" type="revolute"><parent link="torso_lift_link"/><child link="shoulder_pan_link"/>
    <origin xyz="0.119525 0 0.34858" rpy="0 0 0"/><axis xyz="0 0 1"/><limit lower="-1.6056" upper="1.6056" effort="30" velocity="1.256"/></joint>
  <joint name="shoulder_lift_joint" type="revolute"><parent link="shoulder_pan_link"/><child link="shoulder_lift_link"/>
    <origin xyz="0.117 0 0.06" rpy="0 0 0"/><axis xyz="0 1 0"/><limit lower="-1.221" upper="1.518" effort="30" velocity="1.454"/></joint>
  <joint name="upperarm_roll_joint" type="continuous"><parent link="shoulder_lift_link"/><child link="upperarm_roll_link"/>
    <origin xyz="0.219 0 0" rpy="0 0 0"/><axis xyz="1 0 0"/><limit effort="30" velocity="1.571"/></joint>
  <joint name="elbow_flex_joint" type="revolute"><parent link="upperarm_roll_link"/><child link="elbow_flex_link"/>
    <origin xyz="0.133 0 0" rpy="0 0 0"/><axis xyz="0 1 0"/><limit lower="-2.251" upper="2.251" effort="30" velocity="1.521"/></joint>
  <joint name="forearm_roll_joint" type="continuous"><parent link="elbow_flex_link"/><child link="forearm_roll_link"/>
    <origin xyz="0.197 0 0" rpy="0 0 0"/><axis xyz="1 0 0"/><limit effort="30" velocity="1.571"/></joint>
  <joint name="wrist_flex_joint" type="revolute"><parent link="forearm_roll_link"/><child link="wrist_flex_link"/>
    <origin xyz="0.1245 0 0" rpy="0 0 0"/><axis xyz="0 1 0"/><limit lower="-2.16" upper="2.16" effort="30" velocity="2.268"/></joint>
  <joint name="wrist_roll_joint" type="continuous"><parent link="wrist_flex_link"/><child link="wrist_roll_link"/>
    <origin xyz="0.1385 0 0" rpy="0 0 0"/><axis xyz="1 0 0"/><limit effort="30" velocity="2.268"/></joint>
  <joint name="gripper_axis" type="fixed"><parent link="wrist_roll_link"/><child link="gripper_link"/>
    <origin xyz="0.16645 0 0" rpy="0 0 0"/></joint>
  <joint name="l_gripper_finger_joint" type="prismatic"><parent link="gripper_link"/><child link="l_gripper_finger_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 1 0"/><limit lower="0" upper="0.05" effort="60" velocity="0.05"/></joint>
  <joint name="r_gripper_finger_joint" type="prismatic"><parent link="gripper_link"/><child link="r_gripper_finger_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 -1 0"/><limit lower="0" upper="0.05" effort="60" velocity="0.05"/>
    <mimic joint="l_gripper_finger_joint" multiplier="1" offset="0"/></joint>
  <joint name="gripper_tcp_joint" type="fixed"><parent link="gripper_link"/><child link="gripper_tcp"/>
    <origin xyz="0.04 0 0" rpy="0 0 0"/></joint>
</robot>
