# The 50E figures of docs/figures/README.md: Table 3's 4° row (a reversal) and 12.2°, the
# inflected reversal of the paper's Figs. 7-9, at the conditions of the paper's Section 4.
robot: ../../urdf/m710ic50e.urdf
rate_limit: 48
acceleration_limit: 5000
sample_period: 0.002
output: ../../out/figures/m710ic50e
cases:
  - {name: 50e_4, deflection: 4}
  - {name: 50e_12.2, deflection: 12.2}
