# A fenced variant of the paper's testbed (docs/placement.md, "Session 6"): concrete fences on
# the x_min, y_min and y_max sides, 12 cm outside the monitored box (so the stereo cameras'
# second eyes stay inside), a hall wall 1 m beyond the open x_max side, the UR10e folded over
# its base until the background is learned (home_deg), working towards -x between two bins.
# The two stereo cameras aim at (0, 0, 0.95) so that their top rays run just above horizontal
# across the top of the cell and end on the fences; the range cameras aim low at (0, 0, 0.3).
# `cellguard placement` says the robot runs in the empty cell from an empty start (0 of 8
# samples halt, 1.30 m to the nearest possibly-a-person voxel); `cellguard run` says it does not
# (HALT for all 9.5 armed seconds, possibly a person 10.5 m^3), because the fused grid leaves far
# more unknown than the geometric view: the stereo cameras get no depth from the far floor and
# fences (texture lost at grazing angles beyond ~4 m), and the unknown strips under the sensor
# lines join the open side to the floor around the robot's stands.
version: 1
name: fenced_cell
workcell: workcell.yaml
duration_s: 30
seed: 1
objects:
  - {id: fence_w, shape: box, size_m: [0.05, 4.3, 2.2], at_m: [-2.145, 0.0, 0.0], material: concrete}
  - {id: fence_s, shape: box, size_m: [4.3, 0.05, 2.2], at_m: [0.0, -2.145, 0.0], material: concrete}
  - {id: fence_n, shape: box, size_m: [4.3, 0.05, 2.2], at_m: [0.0, 2.145, 0.0], material: concrete}
  - {id: hall_wall, shape: box, size_m: [0.1, 8.0, 3.0], at_m: [3.05, 0.0, 0.0], material: concrete}
  - {id: pedestal, shape: box, size_m: [0.45, 0.45, 0.595], at_m: [-0.5, 0.0, 0.0], material: wood}
  - {id: stand_a, shape: box, size_m: [0.5, 0.4, 0.550], at_m: [-1.350, 0.550, 0.0], material: wood}
  - {id: bin_a, shape: bin, size_m: [0.5, 0.4, 0.2], wall_m: 0.01, at_m: [-1.350, 0.550, 0.550], material: plastic_blue}
  - {id: stand_b, shape: box, size_m: [0.5, 0.4, 0.550], at_m: [-1.350, -0.550, 0.0], material: wood}
  - {id: bin_b, shape: bin, size_m: [0.5, 0.4, 0.2], wall_m: 0.01, at_m: [-1.350, -0.550, 0.550], material: plastic_blue}
  - {id: crate, shape: box, size_m: [0.6, 0.5, 0.7], at_m: [1.2, -1.45, 0.0], material: cardboard}
  - {id: screen, shape: box, size_m: [0.04, 1.2, 1.95], at_m: [1.3, 1.4, 0.0], material: white_paint}
  - {id: screen_s, shape: box, size_m: [0.5, 0.04, 1.95], at_m: [1.55, 0.8, 0.0], material: white_paint}
robots:
  - robot: ur10e
    speed_fraction: 0.5
    home_deg: [80, -90, 150, -150, -90, 0]
    start_s: 1.0
    dwell_s: 0.4
    waypoints_deg:
      - [-43, -56, 76, -110, -90, 0]
      - [-43, -45, 84, -129, -90, 0]
      - [-43, -56, 76, -110, -90, 0]
      - [23, -56, 76, -110, -90, 0]
      - [23, -45, 84, -129, -90, 0]
      - [23, -56, 76, -110, -90, 0]
people: []
