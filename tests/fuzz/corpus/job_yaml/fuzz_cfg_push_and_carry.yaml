# push_and_carry: object-pose tasks in a dataset job (engine/dataset/job.h,
# "Object-pose tasks") — summit_franka pushes the chair of
# configs/scenes/push_and_carry.yaml 0.5 m forward with a 0.3 rad turn
# (goal_offset, in the chair's own frame: fits any scene) and carries the box
# from table_a over the divider to table_b (goal_pose, world frame, released
# 3 cm above the table top as the box was placed). The object is grasped at
# the start (the carry only; no approach phase). Episodes: obs/object_pose
# (the object's root in W), goal_object_pose / start_object_pose attributes,
# obs/object_joint_pos with zero columns (episode_file.h).
# Two units × 4 items. Measured once on the 2-core dev machine
# (`automoma generate configs/jobs/push_and_carry.yaml --local --threads 2`):
# 8/8 valid (4 distinct trajectories per unit), 1.65 s wall = 17,430 valid/h
# (a rerun on the shared machine after the planner's floor change, same
# trajectories: 2.24 s = 12,840 valid/h); plan time per item 0.07–0.14 s
# (chair), 0.20–0.52 s (box).
# Relative paths are relative to this file.
name: push_and_carry
robot: ../robots/summit_franka.yaml
scenes: [../scenes/push_and_carry.yaml]
objects:
  - element: chair
    grasps: [back_center]
    tasks:
      - name: push_forward
        goal_offset: {xyz: [0.5, 0.0, 0.0], yaw: 0.3}
  - element: box
    grasps: [top]
    tasks:
      - name: to_table_b
        goal_pose: {xyz: [1.05, 0.5, 0.48], rpy: [0, 0, 0]}
trajectories_per_unit: 4
ik: {seeds: 64, clusters: 4}
validation: {max_position_drift: 0.001, max_rotation_drift: 0.01}   # m, rad, at the grasp and the object root (the AutoMoMa code's recommended thresholds)
seed: 1
output: {dir: ../../out/push_and_carry, format: hdf5}
