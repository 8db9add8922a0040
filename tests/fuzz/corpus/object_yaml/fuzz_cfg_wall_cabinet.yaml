# wall_cabinet: one hinged door (vertical hinge), vertical bar handle.
# Root frame cabinet_body at the carcass bottom-back-centre (see the URDF header);
# place it on a wall with the cabinet bottom ~1.3-1.4 m above the floor.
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
name: wall_cabinet
urdf: wall_cabinet.urdf
fixed_link: cabinet_body
handle_link: door_handle
task_joints: [door_joint]
default_joint_values: {door_joint: 0.0}
grasps:
  - {name: front_center, xyz: [0, 0, 0], rpy: [0, -1.5707963267949, 0]}
  - {name: front_upper, xyz: [0, 0, 0.05], rpy: [0, -1.5707963267949, 0]}
  - {name: front_lower, xyz: [0, 0, -0.05], rpy: [0, -1.5707963267949, 0]}
  - {name: front_center_flipped, xyz: [0, 0, 0], rpy: [3.14159265358979, 1.5707963267949, 0]}
  - {name: yaw_plus_30, xyz: [0, 0, 0], rpy: [0.523598775598299, -1.5707963267949, 0]}
  - {name: yaw_minus_30, xyz: [0, 0, 0], rpy: [-0.523598775598299, -1.5707963267949, 0]}
