# floor_objects: objects that stand on the floor of kitchen_basic —
# the fridge door, the dishwasher door and the base cabinet's drawer. Their
# carcasses rest on the floor (allowed: the object's world-fixed links may
# touch what they stand on); the robot and every moving object link may not.
# kitchen_basic's fridge opens toward the dishwasher beside it: past ~0.9 rad
# its door would hit the dishwasher (measured: 0.6 rad 11/12, 0.8 rad 10/12,
# 0.9 rad and beyond 0/6 with "no collision-free goal"), so the task is 0.6 rad.
# `automoma generate configs/jobs/floor_objects.yaml --local --threads 2`.
name: floor_objects
robot: ../robots/summit_franka.yaml
scenes: [../scenes/kitchen_basic.yaml]
objects:
  - element: fridge
    grasps: [front_center, front_upper, front_lower]
    tasks:
      - {name: open_door, start: {door_joint: 0.0}, goal: {door_joint: 0.6}}
  - element: dishwasher
    grasps: [front_center]
    tasks:
      - {name: open_door, start: {door_joint: 0.0}, goal: {door_joint: 0.6}}
  - element: counter_run
    grasps: [front_center, front_pos_y]
    tasks:
      - {name: open_drawer, start: {drawer_joint: 0.0}, goal: {drawer_joint: 0.3}}
trajectories_per_unit: 2
ik: {seeds: 256, clusters: 4}
validation: {max_position_drift: 0.001, max_rotation_drift: 0.01}   # m, rad, at the grasp and the object root
seed: 1
output: {dir: ../../out/floor_objects, format: hdf5}
