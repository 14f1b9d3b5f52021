# The paper's testbed scenario (`cellguard run testbed`): the testbed of testbed_workcell.yaml
# with a UR10e on a closed pedestal doing pick-and-place between two bins, a closed box and a
# screen near the edge, and one worker in the navy uniform who walks in, restocks a bin,
# reaches towards the robot, steps back and leaves. Layout and blind spots: docs/simulator.md.
# The section IV experiments run here. Four corner sensors see about 45 % of its volume, so
# the conservative rule holds the robot in HALT (docs/runtime.md); the default scenario
# (default_scenario.yaml) is a cell whose sensors let it run.
version: 1
name: testbed
workcell: testbed
duration_s: 30
seed: 1

objects:
  # The robot's pedestal and the bins' stands are closed: nothing can hide under them.
  - {id: pedestal, shape: box, size_m: [0.45, 0.45, 0.595], at_m: [0.0, 0.0, 0.0], material: matte_grey}
  - {id: stand_a, shape: box, size_m: [0.5, 0.4, 0.55], at_m: [0.85, -0.55, 0.0], material: matte_grey}
  - {id: bin_a, shape: bin, size_m: [0.5, 0.4, 0.2], wall_m: 0.01, at_m: [0.85, -0.55, 0.55], material: plastic_blue}
  - {id: stand_b, shape: box, size_m: [0.5, 0.4, 0.55], at_m: [0.85, 0.55, 0.0], material: matte_grey}
  - {id: bin_b, shape: bin, size_m: [0.5, 0.4, 0.2], wall_m: 0.01, at_m: [0.85, 0.55, 0.55], material: plastic_blue}
  # A closed box: its interior is never visible.
  - {id: crate, shape: box, size_m: [0.6, 0.5, 0.7], at_m: [-1.3, -1.3, 0.0], material: cardboard}
  # A U-shaped screen at the x_min edge: the booth behind it (-2 < x < -1.32,
  # -0.18 < y < 1.18) is seen by no sensor and open only to the x_min access face, so a
  # person could hide there. Its safety zone (~0.7 m) ends near x = -0.6, clear of the
  # robot's danger zone (the arm works on the +x side of its base).
  - {id: screen, shape: box, size_m: [0.04, 1.44, 1.95], at_m: [-1.3, 0.5, 0.0], material: white_paint}
  - {id: screen_north, shape: box, size_m: [0.68, 0.04, 1.95], at_m: [-1.66, 1.2, 0.0], material: white_paint}
  - {id: screen_south, shape: box, size_m: [0.68, 0.04, 1.95], at_m: [-1.66, -0.2, 0.0], material: white_paint}

robots:
  # Pick in bin_a, place in bin_b and back (tool straight down; waypoints solved with the
  # robot model's forward kinematics), at half the joint velocity limits.
  - robot: ur10e
    speed_fraction: 0.5
    dwell_s: 0.4
    waypoints_deg:
      - [-43, -56, 76, -110, -90, 0]
      - [-43, -45, 84, -129, -90, 0]
      - [-43, -56, 76, -110, -90, 0]
      - [23, -56, 76, -110, -90, 0]
      - [23, -45, 84, -129, -90, 0]
      - [23, -56, 76, -110, -90, 0]

people:
  # Enters through the x_max face, restocks bin_b from its +y side, reaches towards the
  # robot, steps back and leaves.
  - id: worker
    clothing: navy_uniform
    height_m: 1.78
    start_s: 6.0
    start_m: [2.6, 1.4]
    script:
      - {action: walk, path_m: [[1.9, 1.4], [1.1, 1.15]], speed_m_s: 1.2}
      - {action: bend, duration_s: 5.0, facing: {toward_m: [0.85, 0.55]}}
      - {action: reach, duration_s: 3.0, facing: {toward_m: [0.0, 0.0]}}
      - {action: walk, path_m: [[1.6, 1.5]], speed_m_s: 0.6, facing: reverse}
      - {action: walk, path_m: [[2.6, 1.6]], speed_m_s: 1.2}
