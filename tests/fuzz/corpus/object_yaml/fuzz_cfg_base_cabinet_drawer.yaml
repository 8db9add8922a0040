# base_cabinet_drawer: one drawer (prismatic along +x), horizontal bar handle.
# Root frame cabinet_body on the floor at the carcass bottom-back-centre (see the URDF).
# Grasp convention (same for every object in configs/objects/):
#   Each grasp is X_HG: the pose of the gripper TCP frame (robot link
#   panda_tcp) expressed in the handle link frame; xyz in metres, rpy in radians
#   (URDF convention: R = Rz(yaw) Ry(pitch) Rx(roll)).  The planner's virtual
#   grasp joint (TCP -> handle) therefore has origin X_TcpHandle = inverse(X_HG).
#   TCP frame: z = approach direction (points from the gripper INTO the handle),
#   y = finger closing axis (the fingers close along +-y, across the bar),
#   x = y cross z.  With the fingers open (0.04 m each) the pads are +-0.04 m from
#   the TCP along y, and the fingertips reach 0.009 m beyond the TCP along z.
#   Handle frame: origin at the centre of the handle bar; axes parallel to the
#   parent door/drawer frame (x out of the front face, z up when closed).
#   Every grasp puts the TCP inside the bar with the bar between the open fingers,
#   approaching from the front; tools/check_assets.py verifies this and that the
#   open gripper does not touch the object.
name: base_cabinet_drawer
urdf: base_cabinet_drawer.urdf
fixed_link: cabinet_body
handle_link: drawer_handle
task_joints: [drawer_joint]
default_joint_values: {drawer_joint: 0.0}
grasps:
  - {name: front_center, xyz: [0, 0, 0], rpy: [1.5707963267949, 0, -1.5707963267949]}
  - {name: front_pos_y, xyz: [0, 0.05, 0], rpy: [1.5707963267949, 0, -1.5707963267949]}
  - {name: front_neg_y, xyz: [0, -0.05, 0], rpy: [1.5707963267949, 0, -1.5707963267949]}
  - {name: front_center_flipped, xyz: [0, 0, 0], rpy: [-1.5707963267949, 0, 1.5707963267949]}
  - {name: from_above_30, xyz: [0, 0, 0], rpy: [2.0943951023932, 0, -1.5707963267949]}
  - {name: from_below_30, xyz: [0, 0, 0], rpy: [1.0471975511966, 0, -1.5707963267949]}
