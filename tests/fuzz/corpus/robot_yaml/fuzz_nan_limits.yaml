name: r
urdf: summit_franka.urdf
end_effector_link: panda_tcp
virtual_base: {x: [.nan, 1e308], y: [-.inf, .inf], yaw: continuous, velocity: [0, -1, .nan]}
locked_joints: {panda_finger_joint1: .nan}
joint_weights: {base_x: 1e-320, panda_joint1: -.inf}
default_acceleration_limit: 1e308
retract_config: {panda_joint1: 1e308}
