<?xml version="1.0"?>
<!--
  box: the project's own 0.2 m carry box with a handle on its top, for rigid
  relocation tasks (configs/objects/box.yaml, constraint: free).
  Frames (metres / radians):
    box (root): origin at the centre of the box's BOTTOM face, z up; the box
      occupies x, y in [-0.1, 0.1], z in [0, 0.2].
    box_handle: fixed, frame at the centre of a bar (0.02 x 0.12 x 0.02, along
      its y) 0.04 m above the top face (z = 0.24), axes parallel to the box;
      two posts (0.015 x 0.015 x 0.03 at y = +-0.05) join it to the top.
-->
<robot name="box">
  <material name="cardboard"><color rgba="0.72 0.55 0.36 1"/></material>
  <material name="steel"><color rgba="0.75 0.76 0.78 1"/></material>
  <link name="box">
    <inertial>
      <origin xyz="0 0 0.1" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="0.007" ixy="0" ixz="0" iyy="0.007" iyz="0" izz="0.007"/>
    </inertial>
    <visual name="box_body">
      <origin xyz="0 0 0.1" rpy="0 0 0"/>
      <geometry><box size="0.2 0.2 0.2"/></geometry>
      <material name="cardboard"/>
    </visual>
    <collision name="box_body">
      <origin xyz="0 0 0.1" rpy="0 0 0"/>
      <geometry><box size="0.2 0.2 0.2"/></geometry>
    </collision>
  </link>
  <joint name="box_handle_joint" type="fixed">
    <parent link="box"/>
    <child link="box_handle"/>
    <origin xyz="0 0 0.24" rpy="0 0 0"/>
  </joint>
  <link name="box_handle">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="0.0002" ixy="0" ixz="0" iyy="0.0002" iyz="0" izz="0.0002"/>
    </inertial>
    <visual name="box_handle_bar">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.02 0.12 0.02"/></geometry>
      <material name="steel"/>
    </visual>
    <collision name="box_handle_bar">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.02 0.12 0.02"/></geometry>
    </collision>
    <visual name="box_handle_post_0">
      <origin xyz="0 0.05 -0.025" rpy="0 0 0"/>
      <geometry><box size="0.015 0.015 0.03"/></geometry>
      <material name="steel"/>
    </visual>
    <collision name="box_handle_post_0">
      <origin xyz="0 0.05 -0.025" rpy="0 0 0"/>
      <geometry><box size="0.015 0.015 0.03"/></geometry>
    </collision>
    <visual name="box_handle_post_1">
      <origin xyz="0 -0.05 -0.025" rpy="0 0 0"/>
      <geometry><box size="0.015 0.015 0.03"/></geometry>
      <material name="steel"/>
    </visual>
    <collision name="box_handle_post_1">
      <origin xyz="0 -0.05 -0.025" rpy="0 0 0"/>
      <geometry><box size="0.015 0.015 0.03"/></geometry>
    </collision>
  </link>
</robot>
