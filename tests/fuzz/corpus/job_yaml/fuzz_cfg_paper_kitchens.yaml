# paper_kitchens: the AutoMoMa paper's experiment — summit_franka opens the
# wall-cabinet door (closed → 1.2 rad) in the six generated kitchens
# kitchen_level1..6 (engine/scenegen: the task object is the element
# `task_wall_cabinet` in every level), three front grasps each.
# 6 scenes × 3 grasps × 1 task = 18 units.
#   automoma generate configs/jobs/paper_kitchens.yaml --local --threads 2
name: paper_kitchens
robot: ../robots/summit_franka.yaml
scenes:
  - ../scenes/kitchen_level1.yaml
  - ../scenes/kitchen_level2.yaml
  - ../scenes/kitchen_level3.yaml
  - ../scenes/kitchen_level4.yaml
  - ../scenes/kitchen_level5.yaml
  - ../scenes/kitchen_level6.yaml
objects:
  - element: task_wall_cabinet
    grasps: [front_center, front_upper, front_lower]
    tasks:
      - {name: open_door, start: {door_joint: 0.0}, goal: {door_joint: 1.2}}
trajectories_per_unit: 4
ik: {seeds: 512, clusters: 8}
validation: {max_position_drift: 0.001, max_rotation_drift: 0.01}   # m, rad, at the grasp and the object root (the AutoMoMa code's recommended thresholds)
seed: 1
output: {dir: ../../out/paper_kitchens, format: hdf5}
