# default: the project's small smoke job — summit_franka opens the wall-cabinet
# door of kitchen_basic from closed to 1.2 rad, with three grasps and a few
# trajectories each (3 units × 4 items). `automoma generate configs/jobs/default.yaml --local`.
# Relative paths are relative to this file (engine/dataset/job.h documents every key).
name: default
robot: ../robots/summit_franka.yaml
scenes: [../scenes/kitchen_basic.yaml]
objects:
  - element: wall_cabinet
    grasps: [front_center, front_upper, front_lower]
    tasks:
      - {name: open_door, start: {door_joint: 0.0}, goal: {door_joint: 1.2}}
trajectories_per_unit: 4
ik: {seeds: 512, clusters: 8}
validation: {max_position_drift: 0.001, max_rotation_drift: 0.01}   # m, rad, at the grasp and the object root (the AutoMoMa code's recommended thresholds)
seed: 1
output: {dir: ../../out/default, format: hdf5}
