# The MA1400 figure of docs/figures/README.md: Table 2's first row (deflection -8°, a through
# path, the paper's Fig. 4(a) kind), at the conditions of the paper's Section 4.
robot: ../../urdf/ma1400.urdf
rate_limit: 48
acceleration_limit: 5000
sample_period: 0.002
output: ../../out/figures/ma1400
cases:
  - {name: ma1400_-8, deflection: -8}
