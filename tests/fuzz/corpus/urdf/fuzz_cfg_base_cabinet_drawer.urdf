<?xml version="1.0"?>
<!--
  base_cabinet_drawer: the project's own base (floor) cabinet, counter height 0.85 m,
  with one top drawer.
  Frames (metres / radians):
    cabinet_body (root, world-fixed): origin on the FLOOR at the bottom-back-centre of
      the carcass, x out of the front, z up; carcass x in [0, 0.56], y in [-0.3, 0.3],
      countertop z in [0.82, 0.85] overhanging the front by 0.04 m.
    drawer_joint: prismatic along +x (out of the front), 0 (closed) .. 0.4 m; the
      drawer frame is the body frame translated to (x = 0.56, y = 0, z = 0.62) at q = 0:
      the carcass front plane, bottom of the drawer front.
    drawer: front panel x in [0, 0.02], y in [-0.295, 0.295], z in [0, 0.18]; box
      0.50 deep behind it.
    drawer_handle: fixed to the drawer, frame at the centre of a horizontal bar
      (0.02 x 0.20 x 0.02, along y), axes parallel to the drawer frame, bar centre
      0.05 m in front of the drawer front, 0.09 m above its bottom edge (z = 0.71 above the floor).
-->
<robot name="base_cabinet_drawer">
  <material name="wood"><color rgba="0.76 0.62 0.45 1"/></material>
  <material name="steel"><color rgba="0.75 0.76 0.78 1"/></material>
  <link name="cabinet_body">
    <inertial>
      <origin xyz="0.278753722162711 0 0.473107764608549" rpy="0 0 0"/>
      <mass value="25"/>
      <inertia ixx="3.0627" ixy="0" ixz="0.0370062" iyy="2.94109" iyz="0" izz="2.15747"/>
    </inertial>
    <visual name="back">
      <origin xyz="0.009 0 0.41" rpy="0 0 0"/>
      <geometry><box size="0.018 0.6 0.82"/></geometry>
      <material name="wood"/>
    </visual>
    <visual name="side_neg_y">
      <origin xyz="0.289 -0.291 0.41" rpy="0 0 0"/>
      <geometry><box size="0.542 0.018 0.82"/></geometry>
      <material name="wood"/>
    </visual>
    <visual name="side_pos_y">
      <origin xyz="0.289 0.291 0.41" rpy="0 0 0"/>
      <geometry><box size="0.542 0.018 0.82"/></geometry>
      <material name="wood"/>
    </visual>
    <visual name="bottom">
      <origin xyz="0.289 0 0.109" rpy="0 0 0"/>
      <geometry><box size="0.542 0.564 0.018"/></geometry>
      <material name="wood"/>
    </visual>
    <visual name="toe_kick">
      <origin xyz="0.509 0 0.05" rpy="0 0 0"/>
      <geometry><box size="0.018 0.564 0.1"/></geometry>
      <material name="wood"/>
    </visual>
    <visual name="drawer_rail_panel">
      <origin xyz="0.289 0 0.609" rpy="0 0 0"/>
      <geometry><box size="0.542 0.564 0.018"/></geometry>
      <material name="wood"/>
    </visual>
    <visual name="lower_front">
      <origin xyz="0.57 0 0.3575" rpy="0 0 0"/>
      <geometry><box size="0.02 0.596 0.475"/></geometry>
      <material name="wood"/>
    </visual>
    <visual name="countertop">
      <origin xyz="0.3 0 0.835" rpy="0 0 0"/>
      <geometry><box size="0.6 0.6 0.03"/></geometry>
      <material name="wood"/>
    </visual>
    <collision name="back">
      <origin xyz="0.009 0 0.41" rpy="0 0 0"/>
      <geometry><box size="0.018 0.6 0.82"/></geometry>
    </collision>
    <collision name="side_neg_y">
      <origin xyz="0.289 -0.291 0.41" rpy="0 0 0"/>
      <geometry><box size="0.542 0.018 0.82"/></geometry>
    </collision>
    <collision name="side_pos_y">
      <origin xyz="0.289 0.291 0.41" rpy="0 0 0"/>
      <geometry><box size="0.542 0.018 0.82"/></geometry>
    </collision>
    <collision name="bottom">
      <origin xyz="0.289 0 0.109" rpy="0 0 0"/>
      <geometry><box size="0.542 0.564 0.018"/></geometry>
    </collision>
    <collision name="toe_kick">
      <origin xyz="0.509 0 0.05" rpy="0 0 0"/>
      <geometry><box size="0.018 0.564 0.1"/></geometry>
    </collision>
    <collision name="drawer_rail_panel">
      <origin xyz="0.289 0 0.609" rpy="0 0 0"/>
      <geometry><box size="0.542 0.564 0.018"/></geometry>
    </collision>
    <collision name="lower_front">
      <origin xyz="0.57 0 0.3575" rpy="0 0 0"/>
      <geometry><box size="0.02 0.596 0.475"/></geometry>
    </collision>
    <collision name="countertop">
      <origin xyz="0.3 0 0.835" rpy="0 0 0"/>
      <geometry><box size="0.6 0.6 0.03"/></geometry>
    </collision>
  </link>
  <joint name="drawer_joint" type="prismatic">
    <parent link="cabinet_body"/>
    <child link="drawer"/>
    <origin xyz="0.56 0 0.62" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="0.4" effort="50" velocity="0.5"/>
  </joint>
  <link name="drawer">
    <inertial>
      <origin xyz="-0.203350937839288 0 0.0576214698431319" rpy="0 0 0"/>
      <mass value="3"/>
      <inertia ixx="0.110628" ixy="0" ixz="-0.00483296" iyy="0.113984" iyz="0" izz="0.210051"/>
    </inertial>
    <visual name="drawer_front">
      <origin xyz="0.01 0 0.09" rpy="0 0 0"/>
      <geometry><box size="0.02 0.59 0.18"/></geometry>
      <material name="wood"/>
    </visual>
    <visual name="drawer_bottom">
      <origin xyz="-0.25 0 0.016" rpy="0 0 0"/>
      <geometry><box size="0.5 0.54 0.012"/></geometry>
      <material name="wood"/>
    </visual>
    <visual name="drawer_side_pos_y">
      <origin xyz="-0.25 0.264 0.086" rpy="0 0 0"/>
      <geometry><box size="0.5 0.012 0.128"/></geometry>
      <material name="wood"/>
    </visual>
    <visual name="drawer_side_neg_y">
      <origin xyz="-0.25 -0.264 0.086" rpy="0 0 0"/>
      <geometry><box size="0.5 0.012 0.128"/></geometry>
      <material name="wood"/>
    </visual>
    <visual name="drawer_back">
      <origin xyz="-0.494 0 0.086" rpy="0 0 0"/>
      <geometry><box size="0.012 0.516 0.128"/></geometry>
      <material name="wood"/>
    </visual>
    <collision name="drawer_front">
      <origin xyz="0.01 0 0.09" rpy="0 0 0"/>
      <geometry><box size="0.02 0.59 0.18"/></geometry>
    </collision>
    <collision name="drawer_bottom">
      <origin xyz="-0.25 0 0.016" rpy="0 0 0"/>
      <geometry><box size="0.5 0.54 0.012"/></geometry>
    </collision>
    <collision name="drawer_side_pos_y">
      <origin xyz="-0.25 0.264 0.086" rpy="0 0 0"/>
      <geometry><box size="0.5 0.012 0.128"/></geometry>
    </collision>
    <collision name="drawer_side_neg_y">
      <origin xyz="-0.25 -0.264 0.086" rpy="0 0 0"/>
      <geometry><box size="0.5 0.012 0.128"/></geometry>
    </collision>
    <collision name="drawer_back">
      <origin xyz="-0.494 0 0.086" rpy="0 0 0"/>
      <geometry><box size="0.012 0.516 0.128"/></geometry>
    </collision>
  </link>
  <joint name="drawer_handle_joint" type="fixed">
    <parent link="drawer"/>
    <child link="drawer_handle"/>
    <origin xyz="0.07 0 0.09" rpy="0 0 0"/>
  </joint>
  <link name="drawer_handle">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="0.000336667" ixy="0" ixz="0" iyy="6.66667e-06" iyz="0" izz="0.000336667"/>
    </inertial>
    <visual name="drawer_handle_bar">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.02 0.2 0.02"/></geometry>
      <material name="steel"/>
    </visual>
    <visual name="drawer_handle_post_0">
      <origin xyz="-0.03 -0.08 0" rpy="0 0 0"/>
      <geometry><box size="0.04 0.012 0.012"/></geometry>
      <material name="steel"/>
    </visual>
    <visual name="drawer_handle_post_1">
      <origin xyz="-0.03 0.08 0" rpy="0 0 0"/>
      <geometry><box size="0.04 0.012 0.012"/></geometry>
      <material name="steel"/>
    </visual>
    <collision name="drawer_handle_bar">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.02 0.2 0.02"/></geometry>
    </collision>
    <collision name="drawer_handle_post_0">
      <origin xyz="-0.03 -0.08 0" rpy="0 0 0"/>
      <geometry><box size="0.04 0.012 0.012"/></geometry>
    </collision>
    <collision name="drawer_handle_post_1">
      <origin xyz="-0.03 0.08 0" rpy="0 0 0"/>
      <geometry><box size="0.04 0.012 0.012"/></geometry>
    </collision>
  </link>
</robot>
