# chair: four legs, a backrest and a push handle behind it (see chair.urdf).
# Planar push task: the chain holds the chair's root frame on the floor plane
# (z, roll, pitch) while the robot moves it in x, y, yaw; the chair rides
# rigidly on the TCP (no object DoFs). Place the root frame ON the floor (z = 0).
# Grasp convention: see wall_cabinet.yaml. The handle's x points backward (toward
# the robot), the bar runs along its y; the TCP approaches along -x_handle with
# the fingers closing vertically (TCP y = -z_handle) across the bar.
name: chair
urdf: chair.urdf
handle_link: push_handle
constraint: planar
grasps:
  - {name: back_center, xyz: [0, 0, 0], rpy: [-1.5707963267949, 0, 1.5707963267949]}
