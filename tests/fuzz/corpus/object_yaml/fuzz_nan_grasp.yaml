name: o
urdf: base_cabinet_drawer.urdf
fixed_link: cabinet_body
handle_link: drawer_handle
task_joints: [drawer_joint, drawer_joint]
default_joint_values: {drawer_joint: .nan}
grasps:
  - {name: g, xyz: [1e308, .inf, 0], rpy: [.nan, 0, 0]}
  - {name: g, link: ghost, xyz: [0, 0], rpy: []}
