<?xml version="1.0"?>
<!--
  fridge: the project's own tall refrigerator with one hinged door.
  Frames (metres / radians):
    fridge_body (root, world-fixed): origin on the FLOOR at the bottom-back-centre,
      x out of the front, z up; cabinet x in [0, 0.64], y in [-0.35, 0.35], z in [0, 1.8]
      (walls 0.04 thick, two shelves); with the 0.06 m door the unit is 0.7 deep.
    door_joint: revolute about +z, hinge line at the front edge x = 0.64, y = +0.35,
      starting 0.02 m above the floor; 0 (closed) .. 2.0 rad, positive q swings the
      free edge (y < 0) outward (+x).
    fridge_door: panel x in [0, 0.06], y in [-0.7, 0], z in [0, 1.76] of the door frame.
    fridge_handle: fixed to the door, frame at the centre of a vertical bar
      (0.02 x 0.02 x 0.40, along z), axes parallel to the door frame, bar centre
      0.05 m in front of the door, 0.06 m from the free edge, 1.07 m above the floor.
-->
<robot name="fridge">
  <material name="steel"><color rgba="0.75 0.76 0.78 1"/></material>
  <material name="white_goods"><color rgba="0.95 0.95 0.95 1"/></material>
  <link name="fridge_body">
    <inertial>
      <origin xyz="0.250342965073895 0 0.863317317250977" rpy="0 0 0"/>
      <mass value="60"/>
      <inertia ixx="26.0026" ixy="0" ixz="0.195751" iyy="24.2519" iyz="0" izz="6.79623"/>
    </inertial>
    <visual name="back">
      <origin xyz="0.02 0 0.9" rpy="0 0 0"/>
      <geometry><box size="0.04 0.7 1.8"/></geometry>
      <material name="white_goods"/>
    </visual>
    <visual name="side_neg_y">
      <origin xyz="0.34 -0.33 0.9" rpy="0 0 0"/>
      <geometry><box size="0.6 0.04 1.8"/></geometry>
      <material name="white_goods"/>
    </visual>
    <visual name="side_pos_y">
      <origin xyz="0.34 0.33 0.9" rpy="0 0 0"/>
      <geometry><box size="0.6 0.04 1.8"/></geometry>
      <material name="white_goods"/>
    </visual>
    <visual name="bottom">
      <origin xyz="0.34 0 0.03" rpy="0 0 0"/>
      <geometry><box size="0.6 0.62 0.06"/></geometry>
      <material name="white_goods"/>
    </visual>
    <visual name="top">
      <origin xyz="0.34 0 1.78" rpy="0 0 0"/>
      <geometry><box size="0.6 0.62 0.04"/></geometry>
      <material name="white_goods"/>
    </visual>
    <visual name="shelf_low">
      <origin xyz="0.325 0 0.605" rpy="0 0 0"/>
      <geometry><box size="0.57 0.62 0.01"/></geometry>
      <material name="white_goods"/>
    </visual>
    <visual name="shelf_high">
      <origin xyz="0.325 0 1.105" rpy="0 0 0"/>
      <geometry><box size="0.57 0.62 0.01"/></geometry>
      <material name="white_goods"/>
    </visual>
    <collision name="back">
      <origin xyz="0.02 0 0.9" rpy="0 0 0"/>
      <geometry><box size="0.04 0.7 1.8"/></geometry>
    </collision>
    <collision name="side_neg_y">
      <origin xyz="0.34 -0.33 0.9" rpy="0 0 0"/>
      <geometry><box size="0.6 0.04 1.8"/></geometry>
    </collision>
    <collision name="side_pos_y">
      <origin xyz="0.34 0.33 0.9" rpy="0 0 0"/>
      <geometry><box size="0.6 0.04 1.8"/></geometry>
    </collision>
    <collision name="bottom">
      <origin xyz="0.34 0 0.03" rpy="0 0 0"/>
      <geometry><box size="0.6 0.62 0.06"/></geometry>
    </collision>
    <collision name="top">
      <origin xyz="0.34 0 1.78" rpy="0 0 0"/>
      <geometry><box size="0.6 0.62 0.04"/></geometry>
    </collision>
    <collision name="shelf_low">
      <origin xyz="0.325 0 0.605" rpy="0 0 0"/>
      <geometry><box size="0.57 0.62 0.01"/></geometry>
    </collision>
    <collision name="shelf_high">
      <origin xyz="0.325 0 1.105" rpy="0 0 0"/>
      <geometry><box size="0.57 0.62 0.01"/></geometry>
    </collision>
  </link>
  <joint name="door_joint" type="revolute">
    <parent link="fridge_body"/>
    <child link="fridge_door"/>
    <origin xyz="0.64 0.35 0.02" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="2" effort="20" velocity="1.5"/>
  </joint>
  <link name="fridge_door">
    <inertial>
      <origin xyz="0.03 -0.35 0.88" rpy="0 0 0"/>
      <mass value="8"/>
      <inertia ixx="2.38801" ixy="0" ixz="0" iyy="2.06747" iyz="0" izz="0.325344"/>
    </inertial>
    <visual name="fridge_door_panel">
      <origin xyz="0.03 -0.35 0.88" rpy="0 0 0"/>
      <geometry><box size="0.06 0.696 1.76"/></geometry>
      <material name="white_goods"/>
    </visual>
    <collision name="fridge_door_panel">
      <origin xyz="0.03 -0.35 0.88" rpy="0 0 0"/>
      <geometry><box size="0.06 0.696 1.76"/></geometry>
    </collision>
  </link>
  <joint name="fridge_handle_joint" type="fixed">
    <parent link="fridge_door"/>
    <child link="fridge_handle"/>
    <origin xyz="0.11 -0.64 1.05" rpy="0 0 0"/>
  </joint>
  <link name="fridge_handle">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.2"/>
      <inertia ixx="0.00267333" ixy="0" ixz="0" iyy="0.00267333" iyz="0" izz="1.33333e-05"/>
    </inertial>
    <visual name="fridge_handle_bar">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.02 0.02 0.4"/></geometry>
      <material name="steel"/>
    </visual>
    <visual name="fridge_handle_post_0">
      <origin xyz="-0.03 0 -0.17" rpy="0 0 0"/>
      <geometry><box size="0.04 0.012 0.012"/></geometry>
      <material name="steel"/>
    </visual>
    <visual name="fridge_handle_post_1">
      <origin xyz="-0.03 0 0.17" rpy="0 0 0"/>
      <geometry><box size="0.04 0.012 0.012"/></geometry>
      <material name="steel"/>
    </visual>
    <collision name="fridge_handle_bar">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.02 0.02 0.4"/></geometry>
    </collision>
    <collision name="fridge_handle_post_0">
      <origin xyz="-0.03 0 -0.17" rpy="0 0 0"/>
      <geometry><box size="0.04 0.012 0.012"/></geometry>
    </collision>
    <collision name="fridge_handle_post_1">
      <origin xyz="-0.03 0 0.17" rpy="0 0 0"/>
      <geometry><box size="0.04 0.012 0.012"/></geometry>
    </collision>
  </link>
</robot>
