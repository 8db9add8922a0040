# kitchen_fridges: the procedural kitchens that have a fridge (levels 3–6;
# configs/scenes/kitchen_level{3..6}.yaml, element fridge_N_4 at the open
# end of the north run, its hinge side kept clear by the generator) — open
# the fridge door, an object that stands on the floor. Measured
# (2 threads, seed 1): 13/24 valid at 1.0 rad (10/24 at 1.2 rad). What stops
# the rest is named in the summary: summit_franka's fitted base spheres
# against the galley's island and counters or the open door, with the exact
# geometry clear — the sphere model's overshoot, not the floor.
# `automoma generate configs/jobs/kitchen_fridges.yaml --local --threads 2`.
name: kitchen_fridges
robot: ../robots/summit_franka.yaml
scenes:
  - ../scenes/kitchen_level3.yaml
  - ../scenes/kitchen_level4.yaml
  - ../scenes/kitchen_level5.yaml
  - ../scenes/kitchen_level6.yaml
objects:
  - element: fridge_N_4
    grasps: [front_center, front_upper, front_lower]
    tasks:
      - {name: open_door, start: {door_joint: 0.0}, goal: {door_joint: 1.0}}
trajectories_per_unit: 2
ik: {seeds: 256, clusters: 4}
validation: {max_position_drift: 0.001, max_rotation_drift: 0.01}   # m, rad, at the grasp and the object root
seed: 1
output: {dir: ../../out/kitchen_fridges, format: hdf5}
