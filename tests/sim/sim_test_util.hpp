#pragma once
// Small single-sensor test cells for the sensor-model tests.
#include "core/workcell_config.hpp"
#include "sim/scenario.hpp"

namespace cellguard::sim::test {

// The testbed workcell with only sensor `sensor_id` (moved to eye, looking at target) and no
// robot; optionally a smaller image (same field of view) to keep tests fast.
inline WorkcellConfig one_sensor_cell(const std::string& sensor_id, const Vec3d& eye, const Vec3d& target,
                                      double image_scale = 1.0) {
  WorkcellConfig wc = testbed_workcell();
  const int i = wc.sensor_index(sensor_id);
  SensorConfig s = wc.sensors[size_t(i)];
  s.T_world_sensor = look_at(eye, target);
  if (image_scale != 1.0) {
    s.width_px = int(s.width_px * image_scale);
    s.height_px = int(s.height_px * image_scale);
    s.intrinsics.fx *= image_scale;
    s.intrinsics.fy *= image_scale;
    s.intrinsics.cx = (s.intrinsics.cx + 0.5) * image_scale - 0.5;
    s.intrinsics.cy = (s.intrinsics.cy + 0.5) * image_scale - 0.5;
  }
  wc.sensors = {s};
  wc.robots.clear();
  return wc;
}

inline SceneObject box_object(const std::string& id, const Vec3d& size, const Vec3d& at, const std::string& material) {
  SceneObject o;
  o.id = id;
  o.shape = ObjectShape::box;
  o.size_m = size;
  o.T_world_object.translation() = at;
  o.material = material;
  return o;
}

// Everything off except what a test switches on.
inline Artifacts no_artifacts() {
  Artifacts a;
  a.noise = a.mixed_pixels = a.motion_blur = a.ir_dropouts = a.phase_wrap = false;
  a.interference = a.stereo_texture = a.stereo_occlusion = a.wrong_matches = false;
  a.image_noise = 0.0;
  return a;
}

inline PersonScript standing_person(const std::string& id, const Vec2d& at, double yaw_rad, Action action,
                                    const std::string& clothing, double duration_s = 100.0) {
  PersonScript p;
  p.id = id;
  p.clothing = clothing_preset(clothing);
  p.start_m = at;
  p.start_yaw_rad = yaw_rad;
  ScriptSegment s;
  s.action = action;
  s.duration_s = duration_s;
  s.facing = FacingMode::fixed;
  s.facing_yaw_rad = yaw_rad;
  p.segments = {s};
  return p;
}

}  // namespace cellguard::sim::test
