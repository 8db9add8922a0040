# default_lifter7: the default job (configs/jobs/default.yaml) with the project's second robot,
# lifter7 (torso lift, 7-DoF arm, a TCP that approaches along x): the same scene,
# object, grasps and task. `automoma generate configs/jobs/default_lifter7.yaml --local`.
# Relative paths are relative to this file (engine/dataset/job.h documents every key).
name: default_lifter7
robot: ../robots/lifter7.yaml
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
output: {dir: ../../out/default_lifter7, format: hdf5}
