# push_and_carry: an open room for object-pose tasks — a chair on the
# floor (pushed: configs/objects/chair.yaml, constraint planar) and a box on a
# table (carried: configs/objects/box.yaml, constraint free) to a second table
# behind a 0.65 m divider. The layouts are those of tests/tasks/
# object_pose_goal_test.cc (the chair's room shifted to y = 1.7, the tables
# as there). Frames: W z up, the floor top at z = 0.
# The chair's root frame stands ON the floor (z = 0: its plane). The box is
# placed RELEASED 3 cm above table_a's top (0.45 m), see box.yaml: z = 0.48.
name: push_and_carry
bounds: {min: [-1.0, -1.2, -0.05], max: [3.0, 2.8, 2.0]}
elements:
  - {name: floor, type: box, size: [4.0, 4.0, 0.05], xyz: [1.0, 0.8, -0.025], tags: [floor]}
  - {name: wall, type: box, size: [0.1, 1.8, 2.0], xyz: [2.8, 1.9, 1.0], tags: [wall]}
  - {name: chair, type: object, config: ../objects/chair.yaml, xyz: [1.0, 1.7, 0.0], rpy: [0, 0, 0], tags: [task]}
  - {name: table_a, type: box, size: [0.6, 0.6, 0.45], xyz: [1.05, -0.5, 0.225], tags: [furniture]}
  - {name: table_b, type: box, size: [0.6, 0.6, 0.45], xyz: [1.05, 0.5, 0.225], tags: [furniture]}
  - {name: divider, type: box, size: [0.4, 0.06, 0.65], xyz: [1.05, 0.0, 0.325], tags: [furniture]}
  - {name: box, type: object, config: ../objects/box.yaml, xyz: [1.05, -0.5, 0.48], rpy: [0, 0, 0], tags: [task]}
