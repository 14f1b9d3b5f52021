# The compact cell with eight sensors (session 7): each corner carries a second camera of the
# same kind aimed along the next wall (a pinwheel), so that the floor under every corner sensor
# and along every wall is seen from 3 m or less. Measured with nobody inside
# (`cellguard run examples/compact_cell/scenario_8.yaml --duration 8`): still HALT for all 7.5
# armed seconds, possibly a person 2.60 m^3 (free 72.7 %); the last contacts are the one- and
# two-voxel unobserved gaps beside the bins' stands under the arm; docs/placement.md, "Session 7".
version: 1
name: compact_cell_8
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
  floor_clearance_m: 0.1       # ... above the floor's own hit band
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
    T_world_sensor: {position_m: [1.400, 1.400, 1.980], look_at_m: [0.000, 0.000, 0.300]}
    frame_rate_hz: 30
    phase_s: 0.0
    range_m: {min: 0.1, max: 5.0}
    range: {noise_sigma_at_1m_m: 0.005, noise_growth_per_m: 1.0, exposure_s: 0.02, min_ir_return: 0.05}
  - id: range_sw
    modality: range
    resolution: {width_px: 176, height_px: 144}
    intrinsics: {fx: 220.0, fy: 231.0, cx: 87.5, cy: 71.5}
    T_world_sensor: {position_m: [-1.400, -1.400, 1.980], look_at_m: [0.000, 0.000, 0.300]}
    frame_rate_hz: 30
    phase_s: 0.011
    range_m: {min: 0.1, max: 5.0}
    range: {noise_sigma_at_1m_m: 0.005, noise_growth_per_m: 1.0, exposure_s: 0.02, min_ir_return: 0.05}
  - id: stereo_nw
    modality: stereo
    resolution: {width_px: 512, height_px: 320}
    intrinsics: {fx: 426.0, fy: 386.0, cx: 255.5, cy: 159.5}
    T_world_sensor: {position_m: [-1.400, 1.400, 1.980], look_at_m: [0.000, 0.000, 0.950]}
    frame_rate_hz: 30
    phase_s: 0.005
    range_m: {min: 0.5, max: 6.0}
    stereo: {baseline_m: 0.22, disparity_sigma_px: 0.15, exposure_s: 0.002, min_texture: 0.08}
  - id: stereo_se
    modality: stereo
    resolution: {width_px: 512, height_px: 320}
    intrinsics: {fx: 426.0, fy: 386.0, cx: 255.5, cy: 159.5}
    T_world_sensor: {position_m: [1.400, -1.400, 1.980], look_at_m: [0.000, 0.000, 0.950]}
    frame_rate_hz: 30
    phase_s: 0.016
    range_m: {min: 0.5, max: 6.0}
    stereo: {baseline_m: 0.22, disparity_sigma_px: 0.15, exposure_s: 0.002, min_texture: 0.08}

  - id: range_ne_w
    modality: range
    resolution: {width_px: 176, height_px: 144}
    intrinsics: {fx: 220.0, fy: 231.0, cx: 87.5, cy: 71.5}
    T_world_sensor: {position_m: [1.400, 1.400, 1.980], look_at_m: [0.900, -0.500, 0.300]}
    frame_rate_hz: 30
    phase_s: 0.003
    range_m: {min: 0.1, max: 5.0}
    range: {noise_sigma_at_1m_m: 0.005, noise_growth_per_m: 1.0, exposure_s: 0.02, min_ir_return: 0.05}
  - id: range_sw_w
    modality: range
    resolution: {width_px: 176, height_px: 144}
    intrinsics: {fx: 220.0, fy: 231.0, cx: 87.5, cy: 71.5}
    T_world_sensor: {position_m: [-1.400, -1.400, 1.980], look_at_m: [-0.900, 0.500, 0.300]}
    frame_rate_hz: 30
    phase_s: 0.009
    range_m: {min: 0.1, max: 5.0}
    range: {noise_sigma_at_1m_m: 0.005, noise_growth_per_m: 1.0, exposure_s: 0.02, min_ir_return: 0.05}
  - id: stereo_nw_w
    modality: stereo
    resolution: {width_px: 512, height_px: 320}
    intrinsics: {fx: 426.0, fy: 386.0, cx: 255.5, cy: 159.5}
    T_world_sensor: {position_m: [-1.400, 1.400, 1.980], look_at_m: [0.500, 0.900, 0.300]}
    frame_rate_hz: 30
    phase_s: 0.015
    range_m: {min: 0.5, max: 6.0}
    stereo: {baseline_m: 0.22, disparity_sigma_px: 0.15, exposure_s: 0.002, min_texture: 0.08}
  - id: stereo_se_w
    modality: stereo
    resolution: {width_px: 512, height_px: 320}
    intrinsics: {fx: 426.0, fy: 386.0, cx: 255.5, cy: 159.5}
    T_world_sensor: {position_m: [1.400, -1.400, 1.980], look_at_m: [-0.500, -0.900, 0.300]}
    frame_rate_hz: 30
    phase_s: 0.021
    range_m: {min: 0.5, max: 6.0}
    stereo: {baseline_m: 0.22, disparity_sigma_px: 0.15, exposure_s: 0.002, min_texture: 0.08}

robots:
  - id: ur5e
    urdf: ${shared}/data/robots/ur5e/robot.urdf
    T_world_base: {translation_m: [-0.6, 0.0, 0.6], rpy_rad: [0.0, 0.0, 3.141592653589793]}
    max_accel_rad_s2: [4.0, 4.0, 6.0, 8.0, 8.0, 8.0]
    geometry: collision
    tools: []
