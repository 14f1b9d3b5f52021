# The default scenario: the paper's testbed (default_workcell.yaml) with a UR10e on a closed
# pedestal doing pick-and-place between two bins, a closed box and a screen near the edge,
# and one worker in the navy uniform who walks in, restocks a bin, reaches towards the
# robot, steps back and leaves. Layout and blind spots: docs/simulator.md.
version: 1
name: default
workcell: default
duration_s: 30
seed: 1

objects:
  - {id: pedestal, shape: box, size_m: [0.45, 0.45, 0.595], at_m: [0.0, 0.0, 0.0], material: matte_grey}
  - {id: stand_a, shape: box, size_m: [0.5, 0.4, 0.55], at_m: [0.85, -0.55, 0.0], material: matte_grey}
  - {id: bin_a, shape: bin, size_m: [0.5, 0.4, 0.2], wall_m: 0.01, at_m: [0.85, -0.55, 0.55], material: plastic_blue}
  - {id: stand_b, shape: box, size_m: [0.5, 0.4, 0.55], at_m: [0.85, 0.55, 0.0], material: matte_grey}
  - {id: bin_b, shape: bin, size_m: [0.5, 0.4, 0.2], wall_m: 0.01, at_m: [0.85, 0.55, 0.55], material: plastic_blue}
  - {id: crate, shape: box, size_m: [0.6, 0.5, 0.7], at_m: [-1.3, -1.3, 0.0], material: cardboard}
  - {id: screen, shape: box, size_m: [0.04, 1.4, 1.95], at_m: [-1.3, 0.7, 0.0], material: white_paint}

robots:
  - robot: ur10e
    speed_fraction: 0.5
    dwell_s: 0.4
    waypoints_deg:
      - [-35, -80, 100, -110, -90, 0]
      - [-35, -60, 110, -140, -90, 0]
      - [-35, -80, 100, -110, -90, 0]
      - [35, -80, 100, -110, -90, 0]
      - [35, -60, 110, -140, -90, 0]
      - [35, -80, 100, -110, -90, 0]

people:
  - id: worker
    clothing: navy_uniform
    height_m: 1.78
    start_s: 6.0
    start_m: [2.6, 1.4]
    script:
      - {action: walk, path_m: [[1.9, 1.4], [1.3, 1.1]], speed_m_s: 1.2}
      - {action: bend, duration_s: 5.0, facing: {toward_m: [0.85, 0.55]}}
      - {action: reach, duration_s: 3.0, facing: {toward_m: [0.0, 0.0]}}
      - {action: walk, path_m: [[1.7, 1.4]], speed_m_s: 0.6, facing: reverse}
      - {action: walk, path_m: [[2.6, 1.6]], speed_m_s: 1.2}
