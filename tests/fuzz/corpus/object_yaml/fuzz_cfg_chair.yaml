# chair: four legs, a backrest and a push handle behind it (see chair.urdf).
# Planar push task: the chain holds the chair's root frame on the floor plane
# (z, roll, pitch) while the robot moves it in x, y, yaw; the chair rides
# rigidly on the TCP (no object DoFs). Place the root frame ON the floor (z = 0).
# fixed_link names the link the plane holds (the root).
# Grasp convention: see wall_cabinet.yaml. The handle's x points backward (toward
# the robot), the bar runs along its y; the TCP approaches along -x_handle with
# the fingers closing vertically (TCP y = -z_handle) across the bar.
name: chair
urdf: chair.urdf
fixed_link: chair
handle_link: push_handle
constraint: planar
grasps:
  - {name: back_center, xyz: [0, 0, 0], rpy: [-1.5707963267949, 0, 1.5707963267949]}
  - {name: back_pos_y, xyz: [0, 0.07, 0], rpy: [-1.5707963267949, 0, 1.5707963267949]}
  - {name: back_neg_y, xyz: [0, -0.07, 0], rpy: [-1.5707963267949, 0, 1.5707963267949]}
  - {name: back_center_flipped, xyz: [0, 0, 0], rpy: [1.5707963267949, 0, -1.5707963267949]}
