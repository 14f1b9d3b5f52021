# The paper's testbed: a 4 m x 4 m x 2 m sensor frame, two range cameras and two stereo
# cameras in the four top corners looking down at the centre, one UR10e on a closed pedestal.
# Units are in the key names. `cellguard config dump` prints this file.
version: 1
name: paper-testbed
# Known limitation (docs/placement.md, docs/runtime.md): with corner sensors at 1.98 m, rays
# through the upper part of the cell end out of range, so much of it stays unknown.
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

access_faces: [x_min, x_max, y_min, y_max]

# Plausibility bounds (a value outside is refused as a typo): images at most 16384 px a side,
# focal lengths giving a 1-179 degree field of view, principal point within one image size of
# the image, frame_rate_hz 0.1-1000, phase_s and exposure_s within one frame period,
# range_m.max at most 100 m, every coordinate within 1000 m of the origin.
sensors:
  - id: range_ne
    modality: range
    resolution: {width_px: 176, height_px: 144}
    intrinsics: {fx: 220.0, fy: 231.0, cx: 87.5, cy: 71.5}
    T_world_sensor: {position_m: [1.95, 1.95, 1.98], look_at_m: [0.0, 0.0, 0.5]}
    frame_rate_hz: 30
    phase_s: 0.0
    range_m: {min: 0.1, max: 5.0}
    range: {noise_sigma_at_1m_m: 0.005, noise_growth_per_m: 1.0, exposure_s: 0.02, min_ir_return: 0.05}
  - id: range_sw
    modality: range
    resolution: {width_px: 176, height_px: 144}
    intrinsics: {fx: 220.0, fy: 231.0, cx: 87.5, cy: 71.5}
    T_world_sensor: {position_m: [-1.95, -1.95, 1.98], look_at_m: [0.0, 0.0, 0.5]}
    frame_rate_hz: 30
    phase_s: 0.011
    range_m: {min: 0.1, max: 5.0}
    range: {noise_sigma_at_1m_m: 0.005, noise_growth_per_m: 1.0, exposure_s: 0.02, min_ir_return: 0.05}
  - id: stereo_nw
    modality: stereo
    resolution: {width_px: 512, height_px: 320}
    intrinsics: {fx: 426.0, fy: 386.0, cx: 255.5, cy: 159.5}
    T_world_sensor: {position_m: [-1.95, 1.95, 1.98], look_at_m: [0.0, 0.0, 0.5]}
    frame_rate_hz: 30
    phase_s: 0.005
    range_m: {min: 0.5, max: 6.0}
    stereo: {baseline_m: 0.22, disparity_sigma_px: 0.15, exposure_s: 0.002, min_texture: 0.08}
  - id: stereo_se
    modality: stereo
    resolution: {width_px: 512, height_px: 320}
    intrinsics: {fx: 426.0, fy: 386.0, cx: 255.5, cy: 159.5}
    T_world_sensor: {position_m: [1.95, -1.95, 1.98], look_at_m: [0.0, 0.0, 0.5]}
    frame_rate_hz: 30
    phase_s: 0.016
    range_m: {min: 0.5, max: 6.0}
    stereo: {baseline_m: 0.22, disparity_sigma_px: 0.15, exposure_s: 0.002, min_texture: 0.08}

robots:
  - id: ur10e
    urdf: ${shared}/data/robots/ur10e/robot.urdf
    T_world_base: {translation_m: [0.0, 0.0, 0.6], rpy_rad: [0.0, 0.0, 0.0]}
    # UR does not publish acceleration limits; these are conservative assumptions.
    max_accel_rad_s2: [4.0, 4.0, 6.0, 8.0, 8.0, 8.0]
    geometry: collision
    tools: []
