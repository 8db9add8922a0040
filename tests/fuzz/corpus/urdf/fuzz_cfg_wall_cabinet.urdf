<?xml version="1.0"?>
<!--
  wall_cabinet: the project's own wall-mounted cabinet with one hinged door.
  Frames (all metres / radians):
    cabinet_body (root, world-fixed): origin at the BOTTOM-BACK-CENTRE of the carcass,
      x out of the front (toward the robot), z up, y = z cross x (to the viewer's
      right when facing the front); the carcass occupies
      x in [0, 0.35], y in [-0.3, 0.3], z in [0, 0.7] (panels 0.018 thick).
      Scenes place this frame on the wall; a typical kitchen puts the cabinet bottom
      ~1.3-1.4 m above the floor (root at z = 1.3).
    door_joint: revolute about +z, hinge line at the front edge x = 0.35, y = +0.3
      (door frame = body frame translated there at q = 0); 0 (closed) .. 1.9 rad,
      positive q swings the free edge (y < 0) outward (+x).
    door: panel x in [0, 0.018], y in [-0.6, 0], z in [0, 0.7] of the door frame.
    door_handle: fixed to the door, frame at the centre of a vertical bar
      (0.02 x 0.02 x 0.20, along z), axes parallel to the door frame, bar centre
      0.05 m in front of the door's outer face, 0.05 m from the free edge, 0.12 m
      above the cabinet bottom.
-->
<robot name="wall_cabinet">
  <material name="wood"><color rgba="0.76 0.62 0.45 1"/></material>
  <material name="steel"><color rgba="0.75 0.76 0.78 1"/></material>
  <link name="cabinet_body">
    <inertial>
      <origin xyz="0.131563876750201 0 0.35" rpy="0 0 0"/>
      <mass value="12"/>
      <inertia ixx="1.22281" ixy="0" ixz="0" iyy="0.817461" iyz="0" izz="0.707709"/>
    </inertial>
    <visual name="back">
      <origin xyz="0.009 0 0.35" rpy="0 0 0"/>
      <geometry><box size="0.018 0.6 0.7"/></geometry>
      <material name="wood"/>
    </visual>
    <visual name="side_neg_y">
      <origin xyz="0.184 -0.291 0.35" rpy="0 0 0"/>
      <geometry><box size="0.332 0.018 0.7"/></geometry>
      <material name="wood"/>
    </visual>
    <visual name="side_pos_y">
      <origin xyz="0.184 0.291 0.35" rpy="0 0 0"/>
      <geometry><box size="0.332 0.018 0.7"/></geometry>
      <material name="wood"/>
    </visual>
    <visual name="bottom">
      <origin xyz="0.184 0 0.009" rpy="0 0 0"/>
      <geometry><box size="0.332 0.564 0.018"/></geometry>
      <material name="wood"/>
    </visual>
    <visual name="top">
      <origin xyz="0.184 0 0.691" rpy="0 0 0"/>
      <geometry><box size="0.332 0.564 0.018"/></geometry>
      <material name="wood"/>
    </visual>
    <visual name="shelf">
      <origin xyz="0.174 0 0.35" rpy="0 0 0"/>
      <geometry><box size="0.312 0.564 0.018"/></geometry>
      <material name="wood"/>
    </visual>
    <collision name="back">
      <origin xyz="0.009 0 0.35" rpy="0 0 0"/>
      <geometry><box size="0.018 0.6 0.7"/></geometry>
    </collision>
    <collision name="side_neg_y">
      <origin xyz="0.184 -0.291 0.35" rpy="0 0 0"/>
      <geometry><box size="0.332 0.018 0.7"/></geometry>
    </collision>
    <collision name="side_pos_y">
      <origin xyz="0.184 0.291 0.35" rpy="0 0 0"/>
      <geometry><box size="0.332 0.018 0.7"/></geometry>
    </collision>
    <collision name="bottom">
      <origin xyz="0.184 0 0.009" rpy="0 0 0"/>
      <geometry><box size="0.332 0.564 0.018"/></geometry>
    </collision>
    <collision name="top">
      <origin xyz="0.184 0 0.691" rpy="0 0 0"/>
      <geometry><box size="0.332 0.564 0.018"/></geometry>
    </collision>
    <collision name="shelf">
      <origin xyz="0.174 0 0.35" rpy="0 0 0"/>
      <geometry><box size="0.312 0.564 0.018"/></geometry>
    </collision>
  </link>
  <joint name="door_joint" type="revolute">
    <parent link="cabinet_body"/>
    <child link="door"/>
    <origin xyz="0.35 0.3 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="1.9" effort="10" velocity="1.5"/>
  </joint>
  <link name="door">
    <inertial>
      <origin xyz="0.009 -0.3 0.35" rpy="0 0 0"/>
      <mass value="2.5"/>
      <inertia ixx="0.174923" ixy="0" ixz="0" iyy="0.100987" iyz="0" izz="0.0740708"/>
    </inertial>
    <visual name="door_panel">
      <origin xyz="0.009 -0.3 0.35" rpy="0 0 0"/>
      <geometry><box size="0.018 0.596 0.696"/></geometry>
      <material name="wood"/>
    </visual>
    <collision name="door_panel">
      <origin xyz="0.009 -0.3 0.35" rpy="0 0 0"/>
      <geometry><box size="0.018 0.596 0.696"/></geometry>
    </collision>
  </link>
  <joint name="door_handle_joint" type="fixed">
    <parent link="door"/>
    <child link="door_handle"/>
    <origin xyz="0.068 -0.55 0.12" rpy="0 0 0"/>
  </joint>
  <link name="door_handle">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="0.000336667" ixy="0" ixz="0" iyy="0.000336667" iyz="0" izz="6.66667e-06"/>
    </inertial>
    <visual name="door_handle_bar">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.02 0.02 0.2"/></geometry>
      <material name="steel"/>
    </visual>
    <visual name="door_handle_post_0">
      <origin xyz="-0.03 0 -0.08" rpy="0 0 0"/>
      <geometry><box size="0.04 0.012 0.012"/></geometry>
      <material name="steel"/>
    </visual>
    <visual name="door_handle_post_1">
      <origin xyz="-0.03 0 0.08" rpy="0 0 0"/>
      <geometry><box size="0.04 0.012 0.012"/></geometry>
      <material name="steel"/>
    </visual>
    <collision name="door_handle_bar">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.02 0.02 0.2"/></geometry>
    </collision>
    <collision name="door_handle_post_0">
      <origin xyz="-0.03 0 -0.08" rpy="0 0 0"/>
      <geometry><box size="0.04 0.012 0.012"/></geometry>
    </collision>
    <collision name="door_handle_post_1">
      <origin xyz="-0.03 0 0.08" rpy="0 0 0"/>
      <geometry><box size="0.04 0.012 0.012"/></geometry>
    </collision>
  </link>
</robot>
