# Experiment (session 4), not a working layout: the UR10e on a closed wooden table with two
# shallow trays, in the hall cell of workcell.yaml. Run it with
#   cellguard run examples/hall_cell/scenario.yaml --duration 10
#   cellguard placement examples/hall_cell/scenario.yaml
# Measured (docs/runtime.md, "Session 4: layout experiments"): the robot is held in HALT
# throughout, now by possibly-a-person space in the one- to three-voxel unknown skins along the
# table's sides, where the arm's 0.4 s danger zone reaches down to the floor, and at times by
# holes in the table top next to the trays and the robot base (grazing views, views blocked by
# the tray walls and by the arm) that open the table's inside.
version: 1
name: hall-cell
workcell: workcell.yaml
duration_s: 30
seed: 1

objects:
  - {id: wall_n, shape: box, size_m: [4.1, 0.05, 2.0], at_m: [0.0, 2.03, 0.0], material: concrete}
  - {id: wall_s, shape: box, size_m: [4.1, 0.05, 2.0], at_m: [0.0, -2.03, 0.0], material: concrete}
  - {id: table, shape: box, size_m: [1.200, 1.497, 0.575], at_m: [0.0, 0.4485, 0.0], material: wood}
  - {id: bin_a, shape: bin, size_m: [0.4, 0.5, 0.08], wall_m: 0.01, at_m: [-0.35, 0.947, 0.575], material: plastic_blue}
  - {id: bin_b, shape: bin, size_m: [0.4, 0.5, 0.08], wall_m: 0.01, at_m: [0.35, 0.947, 0.575], material: plastic_blue}
  - {id: crate, shape: box, size_m: [0.6, 0.5, 0.7], at_m: [1.3, -1.3, 0.0], material: cardboard}
  - {id: screen, shape: box, size_m: [0.04, 1.24, 1.95], at_m: [-1.6, 0.0, 0.0], material: white_paint}
  - {id: screen_north, shape: box, size_m: [0.400, 0.04, 1.95], at_m: [-1.800, 0.6, 0.0], material: white_paint}
  - {id: screen_south, shape: box, size_m: [0.400, 0.04, 1.95], at_m: [-1.800, -0.6, 0.0], material: white_paint}

robots:
  # Pick in bin_b (+x), place in bin_a (-x) and back, tool straight down (waypoints solved with
  # the robot model's forward kinematics), at half the joint velocity limits. The robot rests
  # folded over its base until the background is learned: a working pose would hide part of
  # the table from the sensors, and that part would open the table's inside.
  - robot: ur10e
    speed_fraction: 0.5
    dwell_s: 0.4
    home_deg: [80, -90, 150, -150, -90, 0]
    waypoints_deg:
      - [59.8, -50.0, 82.7, -122.7, -90.0, 0.0]
      - [59.8, -43.2, 84.7, -131.5, -90.0, 0.0]
      - [59.8, -50.0, 82.7, -122.7, -90.0, 0.0]
      - [100.4, -50.0, 82.7, -122.7, -90.0, 0.0]
      - [100.4, -43.2, 84.7, -131.5, -90.0, 0.0]
      - [100.4, -50.0, 82.7, -122.7, -90.0, 0.0]

people:
  # Enters through the x_max aisle, restocks bin_b from the table's east end, reaches towards
  # the robot, steps back and leaves.
  - id: worker
    clothing: navy_uniform
    height_m: 1.78
    start_s: 6.0
    start_m: [2.6, 0.8]
    script:
      - {action: walk, path_m: [[1.9, 0.8], [0.95, 0.9]], speed_m_s: 1.2}
      - {action: bend, duration_s: 5.0, facing: {toward_m: [0.35, 0.95]}}
      - {action: reach, duration_s: 3.0, facing: {toward_m: [0.0, 0.0]}}
      - {action: walk, path_m: [[1.6, 0.8]], speed_m_s: 0.6, facing: reverse}
      - {action: walk, path_m: [[2.6, 0.8]], speed_m_s: 1.2}
