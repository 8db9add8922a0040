<?xml version="1.0"?>
<!--
  dishwasher: the project's own under-counter dishwasher, door hinged about a
  horizontal axis near the floor, plus a sliding lower rack.
  Frames (metres / radians):
    dishwasher_body (root, world-fixed): origin on the FLOOR at the bottom-back-centre,
      x out of the front, z up; body x in [0, 0.56], y in [-0.3, 0.3], z in [0, 0.85];
      with the 0.04 m door the unit is 0.6000000000000001 deep.
    door_joint: revolute about +y, hinge line at the bottom front edge
      (x = 0.56, z = 0.12, i.e. 0.12 m above the floor over the kick plate); 0 (closed,
      vertical) .. 1.57 rad (horizontal); positive q tips the door top outward and
      down toward the floor.
    dishwasher_door: panel x in [0, 0.04], y in [-0.298, 0.298], z in [0, 0.73] of the
      door frame (= body frame translated to the hinge at q = 0).
    dishwasher_handle: a grip bar on the door's TOP EDGE (as on real dishwashers,
      where the hand takes the door at its top), fixed to the door; frame at the
      centre of a horizontal bar (0.02 x 0.36 x 0.02, along y), axes parallel to the
      door frame, bar centre over the middle of the door's thickness (x = 0.02 of the
      door frame) and 0.02 m above the top edge (z = 0.75: the bar spans z in
      [0.74, 0.76], a 1 cm gap over the edge), on two posts (0.012 x 0.012 x 0.01)
      at y = +-0.15 that stand on the edge.  Closed: bar centre 0.87 m above the
      floor (2 cm above the carcass top).  Open flat (q = 1.57): bar centre 1.31 m
      out from the back and 0.10 m above the floor, beyond the door's free edge,
      where a hand can take it from beyond the edge or from above.
    rack_joint: prismatic along +x, 0 .. 0.45 m (rolls out over the open door);
      rack frame at its back-bottom-centre, (x = 0.04, y = 0, z = 0.15) in the body
      frame at q = 0.  An extra branch that is not on the handle's path.
-->
<robot name="dishwasher">
  <material name="steel"><color rgba="0.75 0.76 0.78 1"/></material>
  <material name="white_goods"><color rgba="0.95 0.95 0.95 1"/></material>
  <link name="dishwasher_body">
    <inertial>
      <origin xyz="0.235070977917981 0 0.440644716088328" rpy="0 0 0"/>
      <mass value="30"/>
      <inertia ixx="4.06681" ixy="0" ixz="0.148115" iyy="3.50434" iyz="0" izz="2.63163"/>
    </inertial>
    <visual name="back">
      <origin xyz="0.01 0 0.475" rpy="0 0 0"/>
      <geometry><box size="0.02 0.6 0.75"/></geometry>
      <material name="white_goods"/>
    </visual>
    <visual name="side_neg_y">
      <origin xyz="0.29 -0.29 0.425" rpy="0 0 0"/>
      <geometry><box size="0.54 0.02 0.85"/></geometry>
      <material name="white_goods"/>
    </visual>
    <visual name="side_pos_y">
      <origin xyz="0.29 0.29 0.425" rpy="0 0 0"/>
      <geometry><box size="0.54 0.02 0.85"/></geometry>
      <material name="white_goods"/>
    </visual>
    <visual name="top">
      <origin xyz="0.29 0 0.84" rpy="0 0 0"/>
      <geometry><box size="0.54 0.56 0.02"/></geometry>
      <material name="white_goods"/>
    </visual>
    <visual name="tub_bottom">
      <origin xyz="0.29 0 0.11" rpy="0 0 0"/>
      <geometry><box size="0.54 0.56 0.02"/></geometry>
      <material name="white_goods"/>
    </visual>
    <visual name="kick_plate">
      <origin xyz="0.55 0 0.05" rpy="0 0 0"/>
      <geometry><box size="0.02 0.56 0.1"/></geometry>
      <material name="white_goods"/>
    </visual>
    <collision name="back">
      <origin xyz="0.01 0 0.475" rpy="0 0 0"/>
      <geometry><box size="0.02 0.6 0.75"/></geometry>
    </collision>
    <collision name="side_neg_y">
      <origin xyz="0.29 -0.29 0.425" rpy="0 0 0"/>
      <geometry><box size="0.54 0.02 0.85"/></geometry>
    </collision>
    <collision name="side_pos_y">
      <origin xyz="0.29 0.29 0.425" rpy="0 0 0"/>
      <geometry><box size="0.54 0.02 0.85"/></geometry>
    </collision>
    <collision name="top">
      <origin xyz="0.29 0 0.84" rpy="0 0 0"/>
      <geometry><box size="0.54 0.56 0.02"/></geometry>
    </collision>
    <collision name="tub_bottom">
      <origin xyz="0.29 0 0.11" rpy="0 0 0"/>
      <geometry><box size="0.54 0.56 0.02"/></geometry>
    </collision>
    <collision name="kick_plate">
      <origin xyz="0.55 0 0.05" rpy="0 0 0"/>
      <geometry><box size="0.02 0.56 0.1"/></geometry>
    </collision>
  </link>
  <joint name="door_joint" type="revolute">
    <parent link="dishwasher_body"/>
    <child link="dishwasher_door"/>
    <origin xyz="0.56 0 0.12" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="1.57" effort="20" velocity="1"/>
  </joint>
  <link name="dishwasher_door">
    <inertial>
      <origin xyz="0.02 0 0.365" rpy="0 0 0"/>
      <mass value="6"/>
      <inertia ixx="0.444058" ixy="0" ixz="0" iyy="0.26725" iyz="0" izz="0.178408"/>
    </inertial>
    <visual name="dishwasher_door_panel">
      <origin xyz="0.02 0 0.365" rpy="0 0 0"/>
      <geometry><box size="0.04 0.596 0.73"/></geometry>
      <material name="white_goods"/>
    </visual>
    <collision name="dishwasher_door_panel">
      <origin xyz="0.02 0 0.365" rpy="0 0 0"/>
      <geometry><box size="0.04 0.596 0.73"/></geometry>
    </collision>
  </link>
  <joint name="dishwasher_handle_joint" type="fixed">
    <parent link="dishwasher_door"/>
    <child link="dishwasher_handle"/>
    <origin xyz="0.02 0 0.75" rpy="0 0 0"/>
  </joint>
  <link name="dishwasher_handle">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.15"/>
      <inertia ixx="0.001625" ixy="0" ixz="0" iyy="1e-05" iyz="0" izz="0.001625"/>
    </inertial>
    <visual name="dishwasher_handle_bar">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.02 0.36 0.02"/></geometry>
      <material name="steel"/>
    </visual>
    <visual name="dishwasher_handle_post_0">
      <origin xyz="0 -0.15 -0.015" rpy="0 0 0"/>
      <geometry><box size="0.012 0.012 0.01"/></geometry>
      <material name="steel"/>
    </visual>
    <visual name="dishwasher_handle_post_1">
      <origin xyz="0 0.15 -0.015" rpy="0 0 0"/>
      <geometry><box size="0.012 0.012 0.01"/></geometry>
      <material name="steel"/>
    </visual>
    <collision name="dishwasher_handle_bar">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.02 0.36 0.02"/></geometry>
    </collision>
    <collision name="dishwasher_handle_post_0">
      <origin xyz="0 -0.15 -0.015" rpy="0 0 0"/>
      <geometry><box size="0.012 0.012 0.01"/></geometry>
    </collision>
    <collision name="dishwasher_handle_post_1">
      <origin xyz="0 0.15 -0.015" rpy="0 0 0"/>
      <geometry><box size="0.012 0.012 0.01"/></geometry>
    </collision>
  </link>
  <joint name="rack_joint" type="prismatic">
    <parent link="dishwasher_body"/>
    <child link="rack"/>
    <origin xyz="0.04 0 0.15" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="0.45" effort="50" velocity="0.5"/>
  </joint>
  <link name="rack">
    <inertial>
      <origin xyz="0.24 0 0.0259302325581395" rpy="0 0 0"/>
      <mass value="2"/>
      <inertia ixx="0.0591839" ixy="0" ixz="0" iyy="0.0552754" iyz="0" izz="0.110876"/>
    </inertial>
    <visual name="rack_floor">
      <origin xyz="0.24 0 0.005" rpy="0 0 0"/>
      <geometry><box size="0.48 0.5 0.01"/></geometry>
      <material name="steel"/>
    </visual>
    <visual name="rack_wall_pos_y">
      <origin xyz="0.24 0.245 0.055" rpy="0 0 0"/>
      <geometry><box size="0.48 0.01 0.09"/></geometry>
      <material name="steel"/>
    </visual>
    <visual name="rack_wall_neg_y">
      <origin xyz="0.24 -0.245 0.055" rpy="0 0 0"/>
      <geometry><box size="0.48 0.01 0.09"/></geometry>
      <material name="steel"/>
    </visual>
    <visual name="rack_wall_back">
      <origin xyz="0.005 0 0.055" rpy="0 0 0"/>
      <geometry><box size="0.01 0.48 0.09"/></geometry>
      <material name="steel"/>
    </visual>
    <visual name="rack_wall_front">
      <origin xyz="0.475 0 0.055" rpy="0 0 0"/>
      <geometry><box size="0.01 0.48 0.09"/></geometry>
      <material name="steel"/>
    </visual>
    <collision name="rack_floor">
      <origin xyz="0.24 0 0.005" rpy="0 0 0"/>
      <geometry><box size="0.48 0.5 0.01"/></geometry>
    </collision>
    <collision name="rack_wall_pos_y">
      <origin xyz="0.24 0.245 0.055" rpy="0 0 0"/>
      <geometry><box size="0.48 0.01 0.09"/></geometry>
    </collision>
    <collision name="rack_wall_neg_y">
      <origin xyz="0.24 -0.245 0.055" rpy="0 0 0"/>
      <geometry><box size="0.48 0.01 0.09"/></geometry>
    </collision>
    <collision name="rack_wall_back">
      <origin xyz="0.005 0 0.055" rpy="0 0 0"/>
      <geometry><box size="0.01 0.48 0.09"/></geometry>
    </collision>
    <collision name="rack_wall_front">
      <origin xyz="0.475 0 0.055" rpy="0 0 0"/>
      <geometry><box size="0.01 0.48 0.09"/></geometry>
    </collision>
  </link>
</robot>
