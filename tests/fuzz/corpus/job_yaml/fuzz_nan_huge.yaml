name: j
robot: ../robots/summit_franka.yaml
scenes: [../scenes/kitchen_basic.yaml]
objects:
  - element: e
    grasps: [-1, 99999999999999999999, front]
    tasks:
      - {name: t, start: {door_joint: .nan}, goal: {door_joint: 1e308}}
      - {name: t, goal_offset: {xyz: [.inf, 0, 0], yaw: .nan}}
trajectories_per_unit: 4294967297
ik: {seeds: -1, clusters: 1e308}
validation: {max_position_drift: .nan, max_rotation_drift: -.inf}
seed: 18446744073709551616
output: {dir: ../../out/x, format: hdf5}
