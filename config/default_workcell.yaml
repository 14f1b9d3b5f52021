# The default workcell (session 9; designed in session 8 as examples/runnable_cell): the first
# layout in which the robot runs with nobody inside. A 3 m x 3 m x 2 m cell (the compact cell
# of session 7) with a UR5e, fenced on three sides, people only through x_max, a hall wall 1 m
# beyond that face and a light roof at 2.8 m.
# What it took (docs/placement.md, "Session 8: a cell in which the robot runs"):
# - 18 sensors: the 8 of compact_cell/workcell_8.yaml, 4 overhead, 4 mid-wall, and 2 on the
#   west fence looking east across the upper cell towards the open face;
# - all but those two mounted 0.6 m above the monitored volume (2.6 m), so that rays cross its
#   top layers (the two fence sensors sit at 1.95 m); active stereo (projector_range_m) so that
#   plain floors return depth;
# - the pedestal, the bins' stands and the crate declared as fixtures (below): the lower parts
#   of their faces are seen at grazing angles or not at all, and one unseen face would open
#   their inside to the accessibility analysis.
# The paper's four-sensor testbed is testbed_workcell.yaml. Measured: `cellguard run` and
# `cellguard run --no-people` (the figures are in README.md and docs/placement.md).
version: 1
name: default
bounds_m:
  min: [-1.5, -1.5, 0.0]
  max: [1.5, 1.5, 2.0]
voxel_size_m: 0.05

timing:
  sensor_period_s: 0.05        # one safety cycle per 50 ms (20 Hz)
  processing_latency_s: 0.10
  robot_stop_time_s: 0.25      # paper: about 400 ms in total
  sync_window_s: 0.035
  cycle_deadline_s: 0.10
  warning_extra_s: 0.40

people:
  max_speed_m_s: 1.6           # ISO 13855 approach speed
  min_blob_voxels: 10          # N_p of the paper
  connectivity: 26
  intrusion_allowance_m: 0.4
  measurement_uncertainty_m: 0.05   # Z_d of ISO/TS 15066
  track_gate_m: 0.8
  foot_height_m: 0.3           # people stand on the floor ...
  # ... above the floor's own hit band (0.08 m here) and the layer above it: that layer
  # (0.10-0.15 m) flickers between free and unknown along the fences, and possibly-a-person
  # space crept along it from the open face (a 0.55 s false halt at 27.65 s of the empty run
  # with 0.1). Sound: a person lying flat is at least 0.18 m thick, so everyone has a part
  # above 0.15 m, where they are seen or possibly a person.
  floor_clearance_m: 0.15
  max_reach_m: 1.2             # ... and reach at most this far from their feet
  max_body_path_m: 2.5         # foot to fingertip through the body (raised arm)
  min_leg_diameter_m: 0.08     # every leg or shoe below foot_height_m is at least this thick

safety:
  slow_speed_factor: 0.3
  resume_hold_s: 0.5
  robot_margin_m: 0.06

fusion:
  log_odds_occupied: 0.85
  log_odds_free: -0.4
  clamp_min: -2.0
  clamp_max: 3.5
  occupied_threshold: 0.5
  free_threshold: -0.3
  integrator: projective
  mixed_pixel_filter: true
  # Stereo holes (texture-less surfaces) say nothing: a voxel is free when every pixel of its
  # footprint that has a return sees past it and at least a quarter of them have one.
  free_min_return_share: 0.25

background:
  learn_frames: 10
  occupied_fraction: 0.1       # occupied in 1 of 10 learning frames: structure (surface noise)
  robot_exclusion_margin_m: 0.1
  allow_absorb: false

access_faces: [x_max]

sensors:
  - id: range_ne
    modality: range
    resolution: {width_px: 176, height_px: 144}
    intrinsics: {fx: 220.0, fy: 231.0, cx: 87.5, cy: 71.5}
    T_world_sensor: {position_m: [1.400, 1.400, 2.600], look_at_m: [0.000, 0.000, 0.300]}
    frame_rate_hz: 30
    phase_s: 0.0
    range_m: {min: 0.1, max: 5.0}
    range: {noise_sigma_at_1m_m: 0.005, noise_growth_per_m: 1.0, exposure_s: 0.02, min_ir_return: 0.05}
  - id: range_sw
    modality: range
    resolution: {width_px: 176, height_px: 144}
    intrinsics: {fx: 220.0, fy: 231.0, cx: 87.5, cy: 71.5}
    T_world_sensor: {position_m: [-1.400, -1.400, 2.600], look_at_m: [0.000, 0.000, 0.300]}
    frame_rate_hz: 30
    phase_s: 0.011
    range_m: {min: 0.1, max: 5.0}
    range: {noise_sigma_at_1m_m: 0.005, noise_growth_per_m: 1.0, exposure_s: 0.02, min_ir_return: 0.05}
  - id: stereo_nw
    modality: stereo
    resolution: {width_px: 512, height_px: 320}
    intrinsics: {fx: 426.0, fy: 386.0, cx: 255.5, cy: 159.5}
    T_world_sensor: {position_m: [-1.400, 1.400, 2.600], look_at_m: [0.000, 0.000, 0.950]}
    frame_rate_hz: 30
    phase_s: 0.005
    range_m: {min: 0.5, max: 6.0}
    stereo: {baseline_m: 0.22, disparity_sigma_px: 0.15, exposure_s: 0.002, min_texture: 0.08, projector_range_m: 5.0}
  - id: stereo_se
    modality: stereo
    resolution: {width_px: 512, height_px: 320}
    intrinsics: {fx: 426.0, fy: 386.0, cx: 255.5, cy: 159.5}
    T_world_sensor: {position_m: [1.400, -1.400, 2.600], look_at_m: [0.000, 0.000, 0.950]}
    frame_rate_hz: 30
    phase_s: 0.016
    range_m: {min: 0.5, max: 6.0}
    stereo: {baseline_m: 0.22, disparity_sigma_px: 0.15, exposure_s: 0.002, min_texture: 0.08, projector_range_m: 5.0}

  - id: range_ne_w
    modality: range
    resolution: {width_px: 176, height_px: 144}
    intrinsics: {fx: 220.0, fy: 231.0, cx: 87.5, cy: 71.5}
    T_world_sensor: {position_m: [1.400, 1.400, 2.600], look_at_m: [0.900, -0.500, 0.300]}
    frame_rate_hz: 30
    phase_s: 0.003
    range_m: {min: 0.1, max: 5.0}
    range: {noise_sigma_at_1m_m: 0.005, noise_growth_per_m: 1.0, exposure_s: 0.02, min_ir_return: 0.05}
  - id: range_sw_w
    modality: range
    resolution: {width_px: 176, height_px: 144}
    intrinsics: {fx: 220.0, fy: 231.0, cx: 87.5, cy: 71.5}
    T_world_sensor: {position_m: [-1.400, -1.400, 2.600], look_at_m: [-0.900, 0.500, 0.300]}
    frame_rate_hz: 30
    phase_s: 0.009
    range_m: {min: 0.1, max: 5.0}
    range: {noise_sigma_at_1m_m: 0.005, noise_growth_per_m: 1.0, exposure_s: 0.02, min_ir_return: 0.05}
  - id: stereo_nw_w
    modality: stereo
    resolution: {width_px: 512, height_px: 320}
    intrinsics: {fx: 426.0, fy: 386.0, cx: 255.5, cy: 159.5}
    T_world_sensor: {position_m: [-1.400, 1.400, 2.600], look_at_m: [0.500, 0.900, 0.300]}
    frame_rate_hz: 30
    phase_s: 0.015
    range_m: {min: 0.5, max: 6.0}
    stereo: {baseline_m: 0.22, disparity_sigma_px: 0.15, exposure_s: 0.002, min_texture: 0.08, projector_range_m: 5.0}
  - id: stereo_se_w
    modality: stereo
    resolution: {width_px: 512, height_px: 320}
    intrinsics: {fx: 426.0, fy: 386.0, cx: 255.5, cy: 159.5}
    T_world_sensor: {position_m: [1.400, -1.400, 2.600], look_at_m: [-0.500, -0.900, 0.300]}
    frame_rate_hz: 30
    phase_s: 0.021
    range_m: {min: 0.5, max: 6.0}
    stereo: {baseline_m: 0.22, disparity_sigma_px: 0.15, exposure_s: 0.002, min_texture: 0.08, projector_range_m: 5.0}

  - id: ov_ne
    modality: stereo
    resolution: {width_px: 512, height_px: 320}
    intrinsics: {fx: 426.0, fy: 386.0, cx: 255.5, cy: 159.5}
    T_world_sensor: {position_m: [0.75, 0.75, 2.6], look_at_m: [0.8, 0.7, 0.0]}
    frame_rate_hz: 30
    phase_s: 0.0
    range_m: {min: 0.5, max: 6.0}
    stereo: {baseline_m: 0.22, disparity_sigma_px: 0.15, exposure_s: 0.002, min_texture: 0.08, projector_range_m: 5.0}
  - id: ov_nw
    modality: stereo
    resolution: {width_px: 512, height_px: 320}
    intrinsics: {fx: 426.0, fy: 386.0, cx: 255.5, cy: 159.5}
    T_world_sensor: {position_m: [-0.75, 0.75, 2.6], look_at_m: [-0.8, 0.7, 0.0]}
    frame_rate_hz: 30
    phase_s: 0.003
    range_m: {min: 0.5, max: 6.0}
    stereo: {baseline_m: 0.22, disparity_sigma_px: 0.15, exposure_s: 0.002, min_texture: 0.08, projector_range_m: 5.0}
  - id: ov_sw
    modality: stereo
    resolution: {width_px: 512, height_px: 320}
    intrinsics: {fx: 426.0, fy: 386.0, cx: 255.5, cy: 159.5}
    T_world_sensor: {position_m: [-0.75, -0.75, 2.6], look_at_m: [-0.8, -0.7, 0.0]}
    frame_rate_hz: 30
    phase_s: 0.006
    range_m: {min: 0.5, max: 6.0}
    stereo: {baseline_m: 0.22, disparity_sigma_px: 0.15, exposure_s: 0.002, min_texture: 0.08, projector_range_m: 5.0}
  - id: ov_se
    modality: stereo
    resolution: {width_px: 512, height_px: 320}
    intrinsics: {fx: 426.0, fy: 386.0, cx: 255.5, cy: 159.5}
    T_world_sensor: {position_m: [0.75, -0.75, 2.6], look_at_m: [0.8, -0.7, 0.0]}
    frame_rate_hz: 30
    phase_s: 0.009
    range_m: {min: 0.5, max: 6.0}
    stereo: {baseline_m: 0.22, disparity_sigma_px: 0.15, exposure_s: 0.002, min_texture: 0.08, projector_range_m: 5.0}
  - id: mw_n
    modality: stereo
    resolution: {width_px: 512, height_px: 320}
    intrinsics: {fx: 426.0, fy: 386.0, cx: 255.5, cy: 159.5}
    T_world_sensor: {position_m: [0.0, 1.45, 2.6], look_at_m: [0.0, 0.0, 0.3]}
    frame_rate_hz: 30
    phase_s: 0.012
    range_m: {min: 0.5, max: 6.0}
    stereo: {baseline_m: 0.22, disparity_sigma_px: 0.15, exposure_s: 0.002, min_texture: 0.08, projector_range_m: 5.0}
  - id: mw_s
    modality: stereo
    resolution: {width_px: 512, height_px: 320}
    intrinsics: {fx: 426.0, fy: 386.0, cx: 255.5, cy: 159.5}
    T_world_sensor: {position_m: [0.0, -1.45, 2.6], look_at_m: [0.0, 0.0, 0.3]}
    frame_rate_hz: 30
    phase_s: 0.015
    range_m: {min: 0.5, max: 6.0}
    stereo: {baseline_m: 0.22, disparity_sigma_px: 0.15, exposure_s: 0.002, min_texture: 0.08, projector_range_m: 5.0}
  - id: mw_w
    modality: stereo
    resolution: {width_px: 512, height_px: 320}
    intrinsics: {fx: 426.0, fy: 386.0, cx: 255.5, cy: 159.5}
    T_world_sensor: {position_m: [-1.45, 0.0, 2.6], look_at_m: [0.0, 0.0, 0.3]}
    frame_rate_hz: 30
    phase_s: 0.018
    range_m: {min: 0.5, max: 6.0}
    stereo: {baseline_m: 0.22, disparity_sigma_px: 0.15, exposure_s: 0.002, min_texture: 0.08, projector_range_m: 5.0}
  - id: mw_e
    modality: stereo
    resolution: {width_px: 512, height_px: 320}
    intrinsics: {fx: 426.0, fy: 386.0, cx: 255.5, cy: 159.5}
    T_world_sensor: {position_m: [1.45, 0.0, 2.6], look_at_m: [0.0, 0.0, 0.3]}
    frame_rate_hz: 30
    phase_s: 0.021
    range_m: {min: 0.5, max: 6.0}
    stereo: {baseline_m: 0.22, disparity_sigma_px: 0.15, exposure_s: 0.002, min_texture: 0.08, projector_range_m: 5.0}
  - id: side_n
    modality: stereo
    resolution: {width_px: 512, height_px: 320}
    intrinsics: {fx: 426.0, fy: 386.0, cx: 255.5, cy: 159.5}
    T_world_sensor: {position_m: [-1.45, 0.75, 1.95], look_at_m: [1.5, 0.75, 1.75]}
    frame_rate_hz: 30
    phase_s: 0.021
    range_m: {min: 0.5, max: 6.0}
    stereo: {baseline_m: 0.22, disparity_sigma_px: 0.15, exposure_s: 0.002, min_texture: 0.08, projector_range_m: 5.0}
  - id: side_s
    modality: stereo
    resolution: {width_px: 512, height_px: 320}
    intrinsics: {fx: 426.0, fy: 386.0, cx: 255.5, cy: 159.5}
    T_world_sensor: {position_m: [-1.45, -0.75, 1.95], look_at_m: [1.5, -0.75, 1.75]}
    frame_rate_hz: 30
    phase_s: 0.024
    range_m: {min: 0.5, max: 6.0}
    stereo: {baseline_m: 0.22, disparity_sigma_px: 0.15, exposure_s: 0.002, min_texture: 0.08, projector_range_m: 5.0}
robots:
  - id: ur5e
    urdf: ${shared}/data/robots/ur5e/robot.urdf
    T_world_base: {translation_m: [-0.3, 0.0, 0.6], rpy_rad: [0.0, 0.0, 3.141592653589793]}
    max_accel_rad_s2: [4.0, 4.0, 6.0, 8.0, 8.0, 8.0]
    geometry: collision
    tools: []

# Closed, solid boxes the integrator vouches for (the scenario's pedestal, stands and crate).
fixtures:
  - {id: pedestal, size_m: [0.3, 0.3, 0.595], at_m: [-0.3, 0.0, 0.0]}
  - {id: stand_a, size_m: [0.3, 0.3, 0.45], at_m: [-0.85, 0.38, 0.0]}
  - {id: stand_b, size_m: [0.3, 0.3, 0.45], at_m: [-0.85, -0.38, 0.0]}
  - {id: crate, size_m: [0.5, 0.4, 0.6], at_m: [-1.25, 1.3, 0.0]}
