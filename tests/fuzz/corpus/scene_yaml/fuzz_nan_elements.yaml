name: s
bounds: {min: [.nan, 0, 0], max: [1e308, .inf, -1e308]}
elements:
  - {name: a, type: box, size: [1e308, 1e-320, .nan], xyz: [0, 0, 0]}
  - {name: b, type: sphere, radius: -.inf}
  - {name: c, type: mesh, file: ../../fuzz/fixtures/cube.obj, scale: [1e308, 1, 1]}
  - {name: d, type: object, config: ../objects/box.yaml, xyz: [.nan, 0, 0], joints: {ghost: 1}}
  - {name: a, type: octomap, file: /etc/passwd}
