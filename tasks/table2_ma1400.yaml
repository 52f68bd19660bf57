# Source: Table 2 of P. Milenkovic, "Optimal path crossing the orientation exclusion zone of a
# robot with offset wrist": "Singularity avoidance paths of MA1400 robot: wrist offset 0.045 m,
# tool length 0.55 m". One case per row, the 16 deflections in the table's order (the rows are
# transcribed in tests/data/table2_ma1400.csv).
# Conditions of the paper's Section 4: rate limit |C4/C9| = 48 (reduced by the planner where
# the actual path needs less), acceleration limit 5000 rad/s² at C9 = 1 rad/s.
#
# Fields (lengths in m, angles in degrees, paths relative to this file's directory; every key
# other than these is refused):
#   robot               required: the URDF of the 6R robot.
#   tip                 optional: the tip link (default: `tcp` if the URDF has one, else the
#                       single leaf link), as for `wristcross inspect --tip`.
#   tool_length         optional, m beyond the tip link along the joint-6 axis, ≥ 0, default 0
#                       (the shipped URDFs already carry the tool in their `tcp` link).
#   tilt_about          optional: `tcp` (default) or `pivot`: where the deflection tilt is
#                       centred (docs/DESIGN.md 2.3).
#   pivot               optional, m, > 0 and ≤ 100, default 0.3: distance of the joint-9
#                       pivot beyond the TCP (Table 1, row J8).
#   traversal_rate      optional, C9 in rad/s, > 0 and ≤ 100, default 1 (on a line seam the
#                       TCP's speed in m/s, ≤ 10).
#   rate_limit          optional, limit of |C4/C9| (dimensionless), > 0 and ≤ 10000, default 48.
#   acceleration_limit  optional, joint-4 acceleration limit in rad/s² at C9 = 1 rad/s, > 0,
#                       default 5000.
#   order               optional, power-series order, integer 4..=24, default 10.
#   window              optional, half-width of the θ9 window analysed around the
#                       singularity, degrees, > 0 and ≤ 90, default 30.
#   output              optional, output directory, default "out".
#   sample_period       optional, s, > 0, default 0.001: sampling of the trajectory CSV (`plan`).
#   reference           optional: a CSV of the paper's rows (columns deflection_deg, ...) that
#                       the results are compared with, matched by deflection; default none.
#   speed               optional, the TCP speed along the path in m/s, > 0 and ≤ 10, instead of
#                       `traversal_rate` (not both): C9 = speed / the TCP's travel per radian
#                       of θ9 (docs/DESIGN.md 14.1).
#   export              optional: `json` or `yaml`: `plan` also writes each trajectory as a
#                       ROS 2 trajectory_msgs/JointTrajectory (as `plan --export`; DESIGN 14.3).
#   controller          optional, by URDF joint name: {sign: 1 | -1, offset: degrees}, the
#                       controller's angle = sign · URDF angle + offset, for the export only
#                       (its file is then <case>.trajectory_controller.*; DESIGN 14.4).
#   cases               a list of cases, each with
#     deflection          required, the tool deflection δ in degrees, |δ| < 90;
#     name                optional, default "defl_<δ>" (e.g. defl_-8, defl_0.49); letters,
#                         digits and _ . + - only, unique ignoring case (it names output files);
#     rate_limit          optional, overrides the task's for this case;
#     acceleration_limit  optional, overrides the task's for this case.
#   sweep               instead of `cases` (exactly one of the two): {from, to, step} in
#                       degrees, making the cases from + i·step up to `to` inclusive; see
#                       sweep_m710ic50e.yaml.

robot: ../urdf/ma1400.urdf
tip: tcp
tool_length: 0.0
tilt_about: tcp
pivot: 0.3
traversal_rate: 0.1   # rad/s; the normalised results do not depend on it (DESIGN 11.6)
rate_limit: 48
acceleration_limit: 5000
order: 10
window: 30
output: out/table2_ma1400
sample_period: 0.001
reference: ../tests/data/table2_ma1400.csv
cases:
  - {name: t2_r01, deflection: -8}
  - {name: t2_r02, deflection: -4}
  - {name: t2_r03, deflection: -2}
  - {name: t2_r04, deflection: -1}
  - {name: t2_r05, deflection: -0.408}
  - {name: t2_r06, deflection: -0.289}
  - {name: t2_r07, deflection: -0.197}
  - {name: t2_r08, deflection: -0.196}
  - {name: t2_r09, deflection: -0.195}
  - {name: t2_r10, deflection: 0.49}
  - {name: t2_r11, deflection: 0.5}
  - {name: t2_r12, deflection: 0.594}
  - {name: t2_r13, deflection: 0.698}
  - {name: t2_r14, deflection: 2}
  - {name: t2_r15, deflection: 4}
  - {name: t2_r16, deflection: 8}
