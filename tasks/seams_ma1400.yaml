# Seams given in the robot's base frame instead of the paper's deflection construction
# (docs/DESIGN.md 15), on the Yaskawa Motoman MA1400 of tasks/table2_ma1400.yaml. `inspect`
# prints what is needed to write them: at the reference posture (here the URDF zero, ω4 ∥ ω6 at
# joint 5 = 0) the TCP is at (-0.045, 1.57, 0.98) m, the tool points along +y and joint 5's
# axis is +z.
#
#   seam: {arc: ...}   the tool swinging about a pivot axis, as the paper's joint 9:
#     pivot_point      m: the pivot, the centre of the TCP's circle (the tool points at it)
#     pivot_direction  the axis; θ9 grows in the right-hand sense about it
#     radius           m, optional: default the pivot's distance from the reference TCP
#     from, to         deg about the axis from the circle's point nearest the reference TCP,
#                      from < to; optional: default θ9ref ± window (30°)
#   seam: {line: ...}  the TCP along a straight line, the tool direction constant:
#     start, end       m: the trajectory runs from start to end
#     tool_direction   optional: default the reference posture's tool direction
# On a line θ9 is the TCP's travel (mm in the outputs) and `rate_limit` joint 4's turn per
# metre (rad/m); `acceleration_limit` is at 1 m/s. `speed` is the TCP's along every seam (m/s).
# Every case reports its equivalent deflection: the paper's deflection with the same
# least-maximum tool deviation (docs/DESIGN.md 15.4).

robot: ../urdf/ma1400.urdf
speed: 0.02   # m/s: 20 mm/s, a welding speed
rate_limit: 48
acceleration_limit: 5000
output: out/seams_ma1400
cases:
  # the paper's construction at a deflection of 2°, written as an arc: the pivot 0.3 m beyond
  # the TCP along the tool tilted by 2° about +x, the axis joint 5's turned with it (negated)
  - name: arc_2deg
    seam:
      arc:
        pivot_point: [-0.045, 1.8698172481, 0.990469849]
        pivot_direction: [0, 0.0348994967, -0.999390827]
        from: -25
        to: 25
  # 300 mm welds along -x through the reference TCP, the tool tilted about +x by about 1°,
  # 0.1° and -1° from the reference tool direction
  - name: weld_up_1
    seam:
      line: {start: [0.105, 1.57, 0.98], end: [-0.195, 1.57, 0.98], tool_direction: [0, 1, 0.0175]}
  - name: weld_up_0.1
    seam:
      line: {start: [0.105, 1.57, 0.98], end: [-0.195, 1.57, 0.98], tool_direction: [0, 1, 0.00175]}
  - name: weld_down_1
    seam:
      line: {start: [0.105, 1.57, 0.98], end: [-0.195, 1.57, 0.98], tool_direction: [0, 1, -0.0175]}
