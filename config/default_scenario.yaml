# The default scenario (`cellguard run`, `make run`): the cell of default_workcell.yaml. A
# worker in the navy uniform walks in through the open x_max face, reaches towards the working
# UR5e, steps back and leaves: the robot runs, slows, halts, and runs again.
# `cellguard run --no-people` runs the same cell with nobody inside.
version: 1
name: default
workcell: default
duration_s: 30
seed: 1
environment: {floor: true, frame: false}
objects:
  - {id: roof, shape: box, size_m: [3.4, 3.4, 0.05], at_m: [0.0, 0.0, 2.8], material: concrete}
  - {id: fence_w, shape: box, size_m: [0.05, 3.3, 2.2], at_m: [-1.645, 0.0, 0.0], material: concrete}
  - {id: fence_s, shape: box, size_m: [3.3, 0.05, 2.2], at_m: [0.0, -1.645, 0.0], material: concrete}
  - {id: fence_n, shape: box, size_m: [3.3, 0.05, 2.2], at_m: [0.0, 1.645, 0.0], material: concrete}
  - {id: hall_wall, shape: box, size_m: [0.1, 8.0, 3.0], at_m: [2.55, 0.0, 0.0], material: concrete}
  - {id: pedestal, shape: box, size_m: [0.3, 0.3, 0.595], at_m: [-0.3, 0.0, 0.0], material: wood}
  - {id: stand_a, shape: box, size_m: [0.3, 0.3, 0.45], at_m: [-0.85, 0.38, 0.0], material: wood}
  - {id: bin_a, shape: bin, size_m: [0.4, 0.3, 0.15], wall_m: 0.01, at_m: [-0.85, 0.38, 0.45], material: plastic_blue}
  - {id: stand_b, shape: box, size_m: [0.3, 0.3, 0.45], at_m: [-0.85, -0.38, 0.0], material: wood}
  - {id: bin_b, shape: bin, size_m: [0.4, 0.3, 0.15], wall_m: 0.01, at_m: [-0.85, -0.38, 0.45], material: plastic_blue}
  - {id: crate, shape: box, size_m: [0.5, 0.4, 0.6], at_m: [-1.25, 1.3, 0.0], material: cardboard}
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
people:
  # Enters through the open x_max face, walks up to the robot, reaches towards it, steps
  # back and leaves.
  - id: worker
    clothing: navy_uniform
    height_m: 1.78
    start_s: 6.0
    start_m: [2.3, 0.9]
    script:
      - {action: walk, path_m: [[1.2, 0.9], [0.6, 0.7]], speed_m_s: 1.2}
      - {action: reach, duration_s: 3.0, facing: {toward_m: [-0.3, 0.0]}}
      - {action: walk, path_m: [[1.2, 0.9]], speed_m_s: 0.6, facing: reverse}
      - {action: walk, path_m: [[2.3, 0.9]], speed_m_s: 1.2}
