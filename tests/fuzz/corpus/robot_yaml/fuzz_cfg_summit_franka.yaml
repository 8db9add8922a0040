# summit_franka: the project's default mobile manipulator (Summit-XL-class 4-wheel
# base + Franka-Panda-like 7-DoF arm + parallel gripper), see summit_franka.urdf.
#
# Schema note: written to the project\'s robot schema; the loader
# (engine/kinematics/robot.h) did not exist yet when this file was written.
#
# Units: metres, radians, seconds.  Joint-indexed maps are keyed by joint name;
# base_x, base_y, base_yaw are the virtual planar base joints that the planner
# inserts in front of base_link (world -> prismatic x -> prismatic y -> revolute z).
# Position and velocity limits of the real joints come from the URDF.
name: summit_franka
urdf: summit_franka.urdf        # relative to this file
base_link: base_link
end_effector_link: panda_tcp    # TCP between the finger pads: z = approach, y = closing axis

# Virtual planar base.  x/y limits are defaults; the planner narrows them to the
# scene bounds.  velocity / acceleration are [x (m/s), y (m/s), yaw (rad/s)] and
# [x (m/s^2), y (m/s^2), yaw (rad/s^2)].
virtual_base: {x: [-5.0, 5.0], y: [-5.0, 5.0], yaw: continuous, velocity: [0.5, 0.5, 1.0], acceleration: [1.0, 1.0, 2.0]}

# Held at these values (not planning DoF).  panda_finger_joint2 is a mimic of
# panda_finger_joint1 and follows it (fingers fully open, 0.08 m gap).
locked_joints: {front_left_wheel_joint: 0.0, front_right_wheel_joint: 0.0, rear_left_wheel_joint: 0.0, rear_right_wheel_joint: 0.0, panda_finger_joint1: 0.04}

# Per-DoF weights w of the smoothness cost (DESIGN.md section 3, eq. 7): a larger
# weight makes that DoF more expensive to move (here: prefer the arm over the base).
joint_weights: {base_x: 2.0, base_y: 2.0, base_yaw: 1.5, panda_joint1: 1.0, panda_joint2: 1.0, panda_joint3: 1.0, panda_joint4: 1.0, panda_joint5: 1.0, panda_joint6: 1.0, panda_joint7: 1.0}

# rad/s^2, Franka's published maximum joint accelerations.
acceleration_limits: {panda_joint1: 15.0, panda_joint2: 7.5, panda_joint3: 10.0, panda_joint4: 12.5, panda_joint5: 15.0, panda_joint6: 20.0, panda_joint7: 20.0}

# The arm's usual "ready" pose (hand pointing down in front of the robot).
retract_config: {panda_joint1: 0.0, panda_joint2: -0.785, panda_joint3: 0.0, panda_joint4: -2.356, panda_joint5: 0.0, panda_joint6: 1.571, panda_joint7: 0.785}
