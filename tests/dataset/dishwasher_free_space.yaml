# Test scene for the grasp-switching job (grasp_switch_job_test): the
# dishwasher alone, 1.1 m in front of the origin and facing it — the setup of
# tests/tasks/grasp_switch_test.cc (free space there). Opening it 0 → 1.2 rad
# over [front_neg_y, from_door_top_45] switches at φ_mid = 0.8 rad (seed 1).
name: dishwasher_free_space
bounds: {min: [-1.5, -1.5, -0.1], max: [2.0, 1.5, 2.3]}
elements:
  - {name: dishwasher, type: object, config: ../../configs/objects/dishwasher.yaml,
     xyz: [1.1, 0.0, 0.0], rpy: [0, 0, 3.14159265358979], joints: {door_joint: 0.0}, tags: [task]}
