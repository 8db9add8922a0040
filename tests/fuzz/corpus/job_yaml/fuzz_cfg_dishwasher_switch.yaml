# dishwasher_switch: grasp switching in a dataset job — summit_franka opens the
# kitchen_basic dishwasher door from closed to 1.2 rad (the handle ends ~0.3 m
# above the floor). Per item the planner first tries each listed grasp alone
# and otherwise switches (engine/tasks/grasp_switch.h): grasp A up to φ_mid,
# release – move – regrasp, grasp B to the goal. The episodes say which
# (grasp_names, transition_begin_index, grasp_switch_index; -1 = one grasp).
# One unit (kitchen_basic__dishwasher__switch__open_fully) × 4 items. Measured
# on the 2-core dev machine, one thread: 4/4 valid in 10–37 s; 1–2 of the 4
# switch (front_neg_y → from_door_top_45 at φ_mid 0.6 or 0.8 rad), the others
# succeed with one grasp — the split depends on the planner version.
# `automoma generate configs/jobs/dishwasher_switch.yaml --local`.
# Relative paths are relative to this file (engine/dataset/job.h documents every key).
name: dishwasher_switch
robot: ../robots/summit_franka.yaml
scenes: [../scenes/kitchen_basic.yaml]
objects:
  - element: dishwasher
    grasps: [front_neg_y, from_door_top_45]     # the context list of the switch (A and B among them)
    tasks:
      - {name: open_fully, start: {door_joint: 0.0}, goal: {door_joint: 1.2}, grasp_switch: true}
trajectories_per_unit: 4
ik: {seeds: 64, clusters: 4}
validation: {max_position_drift: 0.001, max_rotation_drift: 0.01}   # m, rad, at the grasp and the object root (the AutoMoMa code's recommended thresholds)
seed: 1
output: {dir: ../../out/dishwasher_switch, format: hdf5}
