<?xml version="1.0"?>
<!--
  chair: the project's own four-legged chair with a push handle, for planar
  push tasks (configs/objects/chair.yaml, constraint: planar).
  Frames (metres / radians):
    chair (root): origin on the FLOOR under the seat centre, x toward the seat
      front, z up, y = z cross x. Legs 0.04 x 0.04 x 0.435 at (+-0.195, +-0.195),
      seat 0.45 x 0.45 x 0.03 (top at 0.465), backrest 0.03 x 0.45 x 0.435 at the
      back (x in [-0.225, -0.195], z in [0.465, 0.9]).
    push_handle: fixed, frame at the centre of a horizontal bar (0.02 x 0.30 x
      0.02, along its y) 0.075 m behind the backrest at z = 0.84; its x points
      BACKWARD (out of the backrest, toward a robot pushing the chair), z up
      (rpy 0 0 pi relative to chair). Two posts (0.065 long, at y = +-0.12) join
      the bar to the backrest.
-->
<robot name="chair">
  <material name="wood"><color rgba="0.62 0.45 0.30 1"/></material>
  <material name="steel"><color rgba="0.75 0.76 0.78 1"/></material>
  <link name="chair">
    <inertial>
      <origin xyz="0 0 0.45" rpy="0 0 0"/>
      <mass value="5"/>
      <inertia ixx="0.3" ixy="0" ixz="0" iyy="0.3" iyz="0" izz="0.3"/>
    </inertial>
    <visual name="leg_0">
      <origin xyz="0.195 0.195 0.2175" rpy="0 0 0"/>
      <geometry><box size="0.04 0.04 0.435"/></geometry>
      <material name="wood"/>
    </visual>
    <collision name="leg_0">
      <origin xyz="0.195 0.195 0.2175" rpy="0 0 0"/>
      <geometry><box size="0.04 0.04 0.435"/></geometry>
    </collision>
    <visual name="leg_1">
      <origin xyz="0.195 -0.195 0.2175" rpy="0 0 0"/>
      <geometry><box size="0.04 0.04 0.435"/></geometry>
      <material name="wood"/>
    </visual>
    <collision name="leg_1">
      <origin xyz="0.195 -0.195 0.2175" rpy="0 0 0"/>
      <geometry><box size="0.04 0.04 0.435"/></geometry>
    </collision>
    <visual name="leg_2">
      <origin xyz="-0.195 0.195 0.2175" rpy="0 0 0"/>
      <geometry><box size="0.04 0.04 0.435"/></geometry>
      <material name="wood"/>
    </visual>
    <collision name="leg_2">
      <origin xyz="-0.195 0.195 0.2175" rpy="0 0 0"/>
      <geometry><box size="0.04 0.04 0.435"/></geometry>
    </collision>
    <visual name="leg_3">
      <origin xyz="-0.195 -0.195 0.2175" rpy="0 0 0"/>
      <geometry><box size="0.04 0.04 0.435"/></geometry>
      <material name="wood"/>
    </visual>
    <collision name="leg_3">
      <origin xyz="-0.195 -0.195 0.2175" rpy="0 0 0"/>
      <geometry><box size="0.04 0.04 0.435"/></geometry>
    </collision>
    <visual name="seat">
      <origin xyz="0 0 0.45" rpy="0 0 0"/>
      <geometry><box size="0.45 0.45 0.03"/></geometry>
      <material name="wood"/>
    </visual>
    <collision name="seat">
      <origin xyz="0 0 0.45" rpy="0 0 0"/>
      <geometry><box size="0.45 0.45 0.03"/></geometry>
    </collision>
    <visual name="backrest">
      <origin xyz="-0.21 0 0.6825" rpy="0 0 0"/>
      <geometry><box size="0.03 0.45 0.435"/></geometry>
      <material name="wood"/>
    </visual>
    <collision name="backrest">
      <origin xyz="-0.21 0 0.6825" rpy="0 0 0"/>
      <geometry><box size="0.03 0.45 0.435"/></geometry>
    </collision>
  </link>
  <joint name="push_handle_joint" type="fixed">
    <parent link="chair"/>
    <child link="push_handle"/>
    <origin xyz="-0.3 0 0.84" rpy="0 0 3.14159265358979"/>
  </joint>
  <link name="push_handle">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.2"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/>
    </inertial>
    <visual name="push_handle_bar">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.02 0.3 0.02"/></geometry>
      <material name="steel"/>
    </visual>
    <collision name="push_handle_bar">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.02 0.3 0.02"/></geometry>
    </collision>
    <visual name="push_handle_post_0">
      <origin xyz="-0.0425 0.12 0" rpy="0 0 0"/>
      <geometry><box size="0.065 0.02 0.02"/></geometry>
      <material name="steel"/>
    </visual>
    <collision name="push_handle_post_0">
      <origin xyz="-0.0425 0.12 0" rpy="0 0 0"/>
      <geometry><box size="0.065 0.02 0.02"/></geometry>
    </collision>
    <visual name="push_handle_post_1">
      <origin xyz="-0.0425 -0.12 0" rpy="0 0 0"/>
      <geometry><box size="0.065 0.02 0.02"/></geometry>
      <material name="steel"/>
    </visual>
    <collision name="push_handle_post_1">
      <origin xyz="-0.0425 -0.12 0" rpy="0 0 0"/>
      <geometry><box size="0.065 0.02 0.02"/></geometry>
    </collision>
  </link>
</robot>
