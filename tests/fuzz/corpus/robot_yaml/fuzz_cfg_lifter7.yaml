# lifter7: the project's second mobile manipulator (see lifter7.urdf): a round
# base, a prismatic torso lift and a 7-DoF arm with continuous roll joints,
# and a gripper whose TCP approaches along x. The object YAMLs' grasps are
# written for a TCP that approaches along z (configs/objects/*.yaml);
# tcp_axes maps this hand onto that convention, so the same grasps serve it.
name: lifter7
urdf: lifter7.urdf
base_link: base_link
end_effector_link: gripper_tcp
tcp_axes: {approach: x, closing: y}
virtual_base: {x: [-5.0, 5.0], y: [-5.0, 5.0], yaw: continuous, velocity: [0.5, 0.5, 1.0], acceleration: [1.0, 1.0, 2.0]}
locked_joints: {l_gripper_finger_joint: 0.045}
joint_weights: {base_x: 2.0, base_y: 2.0, base_yaw: 1.5, torso_lift_joint: 2.0}
default_acceleration_limit: 5.0
retract_config: {torso_lift_joint: 0.2, shoulder_pan_joint: 0.0, shoulder_lift_joint: 0.0, upperarm_roll_joint: 0.0, elbow_flex_joint: 0.8, forearm_roll_joint: 0.0, wrist_flex_joint: -0.8, wrist_roll_joint: 0.0}
