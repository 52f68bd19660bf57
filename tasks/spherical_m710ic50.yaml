# The spherical-wrist case of Section 3.2 of P. Milenkovic, "Optimal path crossing the
# orientation exclusion zone of a robot with offset wrist": on a wrist whose axes 4, 5 and 6
# meet in one point, the least-maximum tool deviation occurs at θ5 = 0 (the true singular
# posture, ω4 ∥ ω6 collinear), so the deviation equals the tool deflection and every actual
# path passing near the singularity is a "through" path; at deflection 0 the path passes
# exactly through the singular posture. A control case for the offset-wrist tables
# (table2_ma1400.yaml, table3_m710ic50e.yaml), swept over the same span as Table 3.
#
# Robot: the FANUC M-710iC/50 as users feed it, the ROS-Industrial vendor model
# (`fanuc` repository, fanuc_m710ic_support/urdf/m710ic50.urdf; licence BSD per its
# package.xml; joint limits from the FANUC M-710iC operator manual B-82274EN/09), unmodified:
# see tests/data/README.md. Its tip link is `tool0` on the flange; the 0.375 m tool of
# Table 3 is added beyond it along the joint-6 axis (0.550 m from the wrist centre to the TCP).
#
# Fields as in table3_m710ic50e.yaml; omitted ones take their defaults. The sweep makes the
# cases from + i·step (degrees) up to `to` inclusive, named defl_-16, defl_-15.5, ..., defl_16.

robot: ../tests/data/fanuc_m710ic50.urdf
tool_length: 0.375
traversal_rate: 0.08   # rad/s, as Table 3: joint 4 within its velocity limit at C4/C9 = 48
rate_limit: 48
acceleration_limit: 5000
output: out/spherical_m710ic50
sweep:
  from: -16
  to: 16
  step: 0.5
