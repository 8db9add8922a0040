# dishwasher: door hinged about a horizontal axis at the bottom front edge, with
# a grip bar on the door's top edge (see the URDF).  Root frame dishwasher_body
# on the floor at the bottom-back-centre.  rack_joint is a non-task branch
# (locked at its default value when planning the door task).
# Grasps, by the approach direction a (from the gripper toward the bar) in the
# handle frame's x-z plane, a = cos(alpha) x + sin(alpha) z (x out of the door's
# front face, z along the door toward its top edge); every one closes across
# the bar (TCP y in the x-z plane):
#   front_*          alpha = 45 deg: from the front and above the top edge.  The
#                    door CLOSED or partly open; with the door flat these come
#                    from under the floor (bar 0.10 m up).
#   from_door_edge   alpha = 90 deg: from beyond the top edge, along the door.
#   from_door_top_45* alpha = 135 deg: from over the top edge, 45 deg from the
#                    door's inner side: from above and beyond once the door is
#                    down; on the closed door the hand would pass through the
#                    carcass top.
#   The top-edge bar leaves no room for a square-on front grasp (alpha = 0: the
#   lower finger would sit in the door panel).  alpha = 90 and 135 fall outside
#   tools/check_assets.py's front-handle rule ("approach into the front face").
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
name: dishwasher
urdf: dishwasher.urdf
fixed_link: dishwasher_body
handle_link: dishwasher_handle
task_joints: [door_joint]
default_joint_values: {door_joint: 0.0, rack_joint: 0.0}
grasps:
  - {name: front_center, xyz: [0, 0, 0], rpy: [2.35619449019234, 0, -1.5707963267949]}
  - {name: front_pos_y, xyz: [0, 0.08, 0], rpy: [2.35619449019234, 0, -1.5707963267949]}
  - {name: front_neg_y, xyz: [0, -0.08, 0], rpy: [2.35619449019234, 0, -1.5707963267949]}
  - {name: front_center_flipped, xyz: [0, 0, 0], rpy: [-2.35619449019234, 0, 1.5707963267949]}
  - {name: from_door_top_45, xyz: [0, 0, 0], rpy: [-2.35619449019234, 0, -1.5707963267949]}
  - {name: from_door_top_45_pos_y, xyz: [0, 0.08, 0], rpy: [-2.35619449019234, 0, -1.5707963267949]}
  - {name: from_door_edge, xyz: [0, 0, 0], rpy: [3.14159265358979, 0, -1.5707963267949]}
