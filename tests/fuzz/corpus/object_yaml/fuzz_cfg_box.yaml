# box: a 0.2 m box with a bar handle on its top (see box.urdf). Rigid
# relocation: the box rides on the TCP (no object DoFs, no chain rows) from its
# start placement to a target placement. Support rule: place it RELEASED
# 3 cm above its support surface (a table top), see planner.h ("object pose
# goals"): the planner's collision spheres reach 1.5 cm below the box and its
# ESDF has 2 cm voxels, so a box resting on the table would "penetrate" it.
# No fixed_link: a rigid object (tools/check_assets.py's front-handle and
# root checks do not apply to this top grasp).
# Grasp convention: see wall_cabinet.yaml. Top grasp: the TCP approaches down
# (TCP z = -z_handle), the fingers close along x_handle across the bar.
name: box
urdf: box.urdf
handle_link: box_handle
constraint: free
grasps:
  - {name: top, xyz: [0, 0, 0], rpy: [3.14159265358979, 0, 1.5707963267949]}
  - {name: top_pos_y, xyz: [0, 0.025, 0], rpy: [3.14159265358979, 0, 1.5707963267949]}
  - {name: top_neg_y, xyz: [0, -0.025, 0], rpy: [3.14159265358979, 0, 1.5707963267949]}
  - {name: top_flipped, xyz: [0, 0, 0], rpy: [3.14159265358979, 0, -1.5707963267949]}
