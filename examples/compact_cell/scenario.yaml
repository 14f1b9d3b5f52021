# examples/compact_cell (session 7): the paper's layout scaled down to a 3 m cell with a UR5e
# (workcell.yaml), fenced on three sides 12 cm outside the monitored box, a hall wall 1 m beyond
# the open x_max side, the robot folded over its base while the background is learned and then
# picking between two bins towards -x. scenario_8.yaml is the same scene with eight sensors.
version: 1
name: compact_cell
workcell: workcell.yaml
duration_s: 30
seed: 1
objects:
  - {id: fence_w, shape: box, size_m: [0.05, 3.3, 2.2], at_m: [-1.645, 0.0, 0.0], material: concrete}
  - {id: fence_s, shape: box, size_m: [3.3, 0.05, 2.2], at_m: [0.0, -1.645, 0.0], material: concrete}
  - {id: fence_n, shape: box, size_m: [3.3, 0.05, 2.2], at_m: [0.0, 1.645, 0.0], material: concrete}
  - {id: hall_wall, shape: box, size_m: [0.1, 8.0, 3.0], at_m: [2.55, 0.0, 0.0], material: concrete}
  - {id: pedestal, shape: box, size_m: [0.4, 0.4, 0.595], at_m: [-0.6, 0.0, 0.0], material: wood}
  - {id: stand_a, shape: box, size_m: [0.4, 0.3, 0.45], at_m: [-1.15, 0.38, 0.0], material: wood}
  - {id: bin_a, shape: bin, size_m: [0.4, 0.3, 0.15], wall_m: 0.01, at_m: [-1.15, 0.38, 0.45], material: plastic_blue}
  - {id: stand_b, shape: box, size_m: [0.4, 0.3, 0.45], at_m: [-1.15, -0.38, 0.0], material: wood}
  - {id: bin_b, shape: bin, size_m: [0.4, 0.3, 0.15], wall_m: 0.01, at_m: [-1.15, -0.38, 0.45], material: plastic_blue}
  - {id: crate, shape: box, size_m: [0.5, 0.4, 0.6], at_m: [0.9, -1.1, 0.0], material: cardboard}
robots:
  - robot: ur5e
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
