# kitchen_basic: the project's default scene — a 5 m × 4 m kitchen corner with
# a base-cabinet run along the east wall (x = +2), the wall cabinet above it
# (the default task object), a fridge and a dishwasher, and a small table.
# Frames: W has z up, the floor top at z = 0. Object roots sit at their
# carcass bottom-back-centre, x out of the front (see configs/objects/*.urdf),
# so yaw = π turns a cabinet on the east wall to face the room (−x).
# The wall cabinet's bottom is at 1.28 m, 0.43 m over the 0.85 m worktop (as
# in the generated kitchens; handle centre 1.40 m): at 1.35 m (handle 1.47 m)
# its upper grasps were out of summit_franka's reach from the counter front
# (engine/scenegen reach rule; configs/jobs/default.yaml planned 5/12 there,
# 9/12 at 1.30 m, 12/12 at 1.28 m).
name: kitchen_basic
bounds: {min: [-2.5, -2.0, -0.05], max: [2.5, 2.0, 2.5]}
elements:
  - {name: floor, type: box, size: [5.0, 4.0, 0.05], xyz: [0, 0, -0.025], tags: [floor]}
  - {name: wall_east, type: box, size: [0.1, 4.0, 2.5], xyz: [2.05, 0, 1.25], tags: [wall]}
  - {name: wall_north, type: box, size: [5.0, 0.1, 2.5], xyz: [0, 2.05, 1.25], tags: [wall]}
  - {name: counter_run, type: object, config: ../objects/base_cabinet_drawer.yaml,
     xyz: [2.0, -0.3, 0.0], rpy: [0, 0, 3.14159265358979], joints: {drawer_joint: 0.0}, tags: [counter]}
  - {name: wall_cabinet, type: object, config: ../objects/wall_cabinet.yaml,
     xyz: [2.0, -0.3, 1.28], rpy: [0, 0, 3.14159265358979], joints: {door_joint: 0.0}, tags: [task]}
  - {name: dishwasher, type: object, config: ../objects/dishwasher.yaml,
     xyz: [2.0, 0.45, 0.0], rpy: [0, 0, 3.14159265358979], tags: [appliance]}
  - {name: fridge, type: object, config: ../objects/fridge.yaml,
     xyz: [1.4, 1.95, 0.0], rpy: [0, 0, -1.5707963267949], tags: [appliance]}
  - {name: table, type: cylinder, radius: 0.4, length: 0.75, xyz: [-1.2, -0.8, 0.375], tags: [furniture]}
