# A sweep of the tool deflection over -10° .. 10° in 0.5° steps (41 cases) on the Universal
# Robots UR5, read from its unmodified vendor URDF (tests/data/ur5_robot.urdf, see
# tests/data/README.md). Its joints 2, 3 and 4 are parallel: the offset wrist is compensated by
# the arm, and the paper expects no path reversal (Section 4.1.1).
#
# The URDF zero of the UR5 is the arm stretched out, an elbow singularity where path following
# cannot take a step; the loop is built instead at a bent-elbow reference posture (DESIGN 13):
#
#   posture   joints: angles in degrees by URDF joint name, the others at 0; joint 5
#             (wrist_2_joint) is then moved to the nearest angle where ω4 ∥ ω6.
#             (Or tcp: [x, y, z] in m with direction: [x, y, z], solved by inverse kinematics.)
#   tip       the UR5 URDF has two leaves after six joints (ee_link, tool0): ROS-Industrial's
#             tool0 is the flange, +z out of it.
#   traversal_rate, sample_period
#             the maneuver turns joint 4 at up to 48 times the tool's rate C9; at 0.05 rad/s
#             (the TCP at 15 mm/s on its 0.3 m circle) every joint stays within the UR5's
#             velocity limits of 3.15-3.2 rad/s (at 0.1 rad/s five cases exceed them).

robot: ../tests/data/ur5_robot.urdf
tip: tool0
traversal_rate: 0.05
sample_period: 0.01
output: out/ur5_sweep
posture:
  joints: {shoulder_lift_joint: -90, elbow_joint: 90}
sweep:
  from: -10
  to: 10
  step: 0.5
