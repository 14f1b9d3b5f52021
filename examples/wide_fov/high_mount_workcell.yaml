# examples/wide_fov/workcell.yaml with the sensors on 3.5 m posts (ceiling mounts) instead of
# 2.5 m: the same corners, aim, fields of view and projector. The original comment follows.
# The paper's testbed volume and robot with wide-angle sensors mounted higher: the same four
# corners, but on 2.5 m posts (above the 2 m monitored volume), each aimed at a floor point
# 0.42 m from the centre towards its own corner, with 100 x 80 deg time-of-flight cameras
# (176 x 144 px) and 110 x 70 deg active stereo cameras (512 x 320 px, infrared dot projector
# effective to about 4 m), like current wide-angle devices. Every corner's floor is then seen by a neighbouring sensor:
# `cellguard placement examples/wide_fov/scenario.yaml` reports 86.6 % of the free volume
# seen by >= 1 sensor (paper layout: 44.9 %). See docs/placement.md.
# Units are in the key names. `cellguard config dump` prints this file.
version: 1
name: wide-fov-high-mount
bounds_m:
  min: [-2.0, -2.0, 0.0]
  max: [2.0, 2.0, 2.0]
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
  intrusion_allowance_m: 0.4   # C of ISO 13855: limbs swing faster than the body (cellguard eval zones: the running human model reaches up to 0.37 m beyond v·Δt)
  measurement_uncertainty_m: 0.05   # Z_d of ISO/TS 15066
  track_gate_m: 0.8
  foot_height_m: 0.5          # people stand on the floor ...
  floor_clearance_m: 0.3       # ... above the floor's own hit band (`cellguard validate` prints its height)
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

access_faces: [x_min, x_max, y_min, y_max]

sensors:
  - id: range_ne
    modality: range
    resolution: {width_px: 176, height_px: 144}
    intrinsics: {fx: 73.84, fy: 85.81, cx: 87.5, cy: 71.5}
    T_world_sensor: {position_m: [1.95, 1.95, 3.5], look_at_m: [0.3, 0.3, 0]}
    frame_rate_hz: 30
    phase_s: 0.0
    range_m: {min: 0.1, max: 5.0}
    range: {noise_sigma_at_1m_m: 0.005, noise_growth_per_m: 1.0, exposure_s: 0.02, min_ir_return: 0.05}
  - id: range_sw
    modality: range
    resolution: {width_px: 176, height_px: 144}
    intrinsics: {fx: 73.84, fy: 85.81, cx: 87.5, cy: 71.5}
    T_world_sensor: {position_m: [-1.95, -1.95, 3.5], look_at_m: [-0.3, -0.3, 0]}
    frame_rate_hz: 30
    phase_s: 0.011
    range_m: {min: 0.1, max: 5.0}
    range: {noise_sigma_at_1m_m: 0.005, noise_growth_per_m: 1.0, exposure_s: 0.02, min_ir_return: 0.05}
  - id: stereo_nw
    modality: stereo
    resolution: {width_px: 512, height_px: 320}
    intrinsics: {fx: 179.25, fy: 228.50, cx: 255.5, cy: 159.5}
    T_world_sensor: {position_m: [-1.95, 1.95, 3.5], look_at_m: [-0.3, 0.3, 0]}
    frame_rate_hz: 30
    phase_s: 0.005
    range_m: {min: 0.5, max: 6.0}
    stereo: {baseline_m: 0.22, disparity_sigma_px: 0.15, exposure_s: 0.002, min_texture: 0.08, projector_range_m: 4.0}
  - id: stereo_se
    modality: stereo
    resolution: {width_px: 512, height_px: 320}
    intrinsics: {fx: 179.25, fy: 228.50, cx: 255.5, cy: 159.5}
    T_world_sensor: {position_m: [1.95, -1.95, 3.5], look_at_m: [0.3, -0.3, 0]}
    frame_rate_hz: 30
    phase_s: 0.016
    range_m: {min: 0.5, max: 6.0}
    stereo: {baseline_m: 0.22, disparity_sigma_px: 0.15, exposure_s: 0.002, min_texture: 0.08, projector_range_m: 4.0}

robots:
  - id: ur10e
    urdf: ${shared}/data/robots/ur10e/robot.urdf
    T_world_base: {translation_m: [0.0, 0.0, 0.6], rpy_rad: [0.0, 0.0, 0.0]}
    # UR does not publish acceleration limits; these are conservative assumptions.
    max_accel_rad_s2: [4.0, 4.0, 6.0, 8.0, 8.0, 8.0]
    geometry: collision
    tools: []
