# dishwasher: door hinged about a horizontal axis at the bottom front edge;
# the handle ends up low as the door opens, so several grasps rotated about the bar
# are given for grasp switching.  Root frame dishwasher_body on the floor at the
# bottom-back-centre (see the URDF).  rack_joint is a non-task branch (locked at
# its default value when planning the door task).
# Grasp convention (same for every object in configs/objects/):
#   Each grasp is X_HandleTcp: the pose of the gripper TCP frame (robot link
#   panda_tcp) expressed in the handle link frame; xyz in metres, rpy in radians
#   (URDF convention: R = Rz(yaw) Ry(pitch) Rx(roll)).  The planner's virtual
#   grasp joint (TCP -> handle) therefore has origin X_TcpHandle = inverse(X_HandleTcp).
#   TCP frame: z = approach direction (points from the gripper INTO the handle),
#   y = finger closing axis (the fingers close along +-y, across the bar),
#   x = y cross z.  With the fingers open (0.04 m each) the pads are +-0.04 m from
#   the TCP along y, and the fingertips reach 0.009 m beyond the TCP along z.
#   Handle frame: origin at the centre of the handle bar; axes parallel to the
#   parent door/drawer frame (x out of the front face, z up when closed).
#   Every grasp puts the TCP inside the bar with the bar between the open fingers,
#   approaching from the front; tools/check_assets.py verifies this and that the
#   open gripper does not touch the object.
name: dishwasher
urdf: dishwasher.urdf
fixed_link: dishwasher_body
handle_link: dishwasher_handle
task_joints: [door_joint]
default_joint_values: {door_joint: 0.0, rack_joint: 0.0}
grasps:
  - {name: front_center, xyz: [0, 0, 0], rpy: [1.5707963267949, 0, -1.5707963267949]}
  - {name: front_pos_y, xyz: [0, 0.08, 0], rpy: [1.5707963267949, 0, -1.5707963267949]}
  - {name: front_neg_y, xyz: [0, -0.08, 0], rpy: [1.5707963267949, 0, -1.5707963267949]}
  - {name: front_center_flipped, xyz: [0, 0, 0], rpy: [-1.5707963267949, 0, 1.5707963267949]}
  - {name: from_door_top_45, xyz: [0, 0, 0], rpy: [2.35619449019234, 0, -1.5707963267949]}
  - {name: from_door_top_45_pos_y, xyz: [0, 0.08, 0], rpy: [2.35619449019234, 0, -1.5707963267949]}
  - {name: from_door_bottom_45, xyz: [0, 0, 0], rpy: [0.785398163397448, 0, -1.5707963267949]}
