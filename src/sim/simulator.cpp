#include "sim/simulator.hpp"

#include <cmath>

#include "sim/rng.hpp"

namespace cellguard::sim {

Simulator::Simulator(Scenario scenario, SimulatorOptions options)
    : world_(std::make_unique<World>(std::move(scenario))), options_(options) {
  const WorkcellConfig& wc = world_->workcell();
  const Artifacts& art = world_->scenario().artifacts;
  const size_t n = wc.sensors.size();
  range_.resize(n);
  stereo_.resize(n);
  stereo_scratch_.resize(n);
  range_scratch_.resize(n);
  frames_.resize(n);
  frame_truth_.resize(n);
  frame_index_.assign(n, -1);
  for (size_t i = 0; i < n; ++i) {
    const SensorConfig& s = wc.sensors[i];
    if (s.modality == Modality::range) range_[i] = std::make_unique<RangeCamera>(s, art, world_->materials());
    else stereo_[i] = std::make_unique<StereoCamera>(s, art, world_->materials());
    centre_rays_.emplace_back(s);
    frames_[i].sensor = int(i);
  }
  truth_.people.resize(world_->scenario().people.size());
  truth_.person_occupancy.resize(world_->scenario().people.size());
  for (size_t o = 0; o < world_->scenario().objects.size(); ++o)
    if (world_->scenario().objects[o].track) truth_.tracked_objects.push_back(int(o));
  truth_.object_occupancy.resize(truth_.tracked_objects.size());
  truth_.robots.resize(wc.robots.size());
  truth_.frames.resize(n);
}

Simulator::~Simulator() = default;

int Simulator::cycle_count() const {
  return int(std::floor(world_->scenario().duration_s / period_s() + 1e-9)) + 1;
}

double Simulator::exposure_s(int sensor) const {
  const SensorConfig& s = world_->workcell().sensors[size_t(sensor)];
  return s.modality == Modality::range ? s.range.exposure_s : s.stereo.exposure_s;
}

double Simulator::capture_time_s(int sensor, int64_t k) const {
  const SensorConfig& s = world_->workcell().sensors[size_t(sensor)];
  const SensorClock& c = world_->scenario().clocks[size_t(sensor)];
  double t = s.phase_s + double(k) / s.frame_rate_hz;
  if (c.jitter_s > 0) {
    PixelRng rng(frame_stream(world_->scenario().seed, sensor, uint64_t(k)), 0xc10c);
    // Clamp to a third of the period so frames never swap order.
    t += std::clamp(c.jitter_s * rng.normal(), -0.33 / s.frame_rate_hz, 0.33 / s.frame_rate_hz);
  }
  return t;
}

double Simulator::reported_time_s(int sensor, int64_t k) const {
  return capture_time_s(sensor, k) + world_->scenario().clocks[size_t(sensor)].clock_offset_s;
}

int64_t Simulator::latest_frame(int sensor, double t_s) const {
  const SensorConfig& s = world_->workcell().sensors[size_t(sensor)];
  int64_t k = int64_t(std::floor((t_s - s.phase_s) * s.frame_rate_hz)) + 1;
  while (k >= 0 && capture_time_s(sensor, k) > t_s + 1e-12) --k;
  return k;
}

void Simulator::stray_lights(int sensor, double t_s, uint64_t sequence, std::vector<StrayLight>& out) const {
  out.clear();
  const WorkcellConfig& wc = world_->workcell();
  const double e = exposure_s(sensor);
  for (size_t j = 0; j < wc.sensors.size(); ++j) {
    const SensorConfig& o = wc.sensors[j];
    if (int(j) == sensor || o.modality != Modality::range) continue;
    const double e_o = o.range.exposure_s;
    const int64_t k0 = int64_t(std::floor((t_s - o.phase_s) * o.frame_rate_hz));
    double overlap = 0;
    for (int64_t k = k0 - 1; k <= k0 + 2; ++k) {
      if (k < 0) continue;
      const double c = capture_time_s(int(j), k);
      overlap += std::max(0.0, std::min(t_s + 0.5 * e, c + 0.5 * e_o) - std::max(t_s - 0.5 * e, c - 0.5 * e_o));
    }
    if (overlap <= 0) continue;
    PixelRng rng(frame_stream(world_->scenario().seed, sensor, sequence), 0x57a7 + j);
    out.push_back({o.T_world_sensor, o.intrinsics, o.width_px, o.height_px, std::min(1.0, overlap / e),
                   6.283185307179586 * rng.uniform()});
  }
}

void Simulator::render_frame(int sensor, double t_s, uint64_t sequence, DepthFrame& out, FrameTruth* truth) {
  const SensorConfig& s = world_->workcell().sensors[size_t(sensor)];
  const double e = exposure_s(sensor);
  world_->prepare(t_s - 0.5 * e, t_s + 0.5 * e);
  const uint64_t stream = frame_stream(world_->scenario().seed, sensor, sequence);
  out.sensor = sensor;
  out.sequence = sequence;
  out.timestamp_s = t_s + world_->scenario().clocks[size_t(sensor)].clock_offset_s;
  if (range_[size_t(sensor)]) {
    if (world_->scenario().artifacts.interference) stray_lights(sensor, t_s, sequence, stray_);
    else stray_.clear();
    if (options_.reference_kernels) range_[size_t(sensor)]->render_reference(world_->scene(), s.T_world_sensor, stream, stray_, range_scratch_[size_t(sensor)], out);
    else range_[size_t(sensor)]->render(world_->scene(), s.T_world_sensor, stream, stray_, range_scratch_[size_t(sensor)], out);
  } else {
    StereoCamera& cam = *stereo_[size_t(sensor)];
    if (options_.reference_kernels) cam.render_reference(world_->scene(), s.T_world_sensor, stream, stereo_scratch_[size_t(sensor)], out);
    else cam.render(world_->scene(), s.T_world_sensor, stream, stereo_scratch_[size_t(sensor)], out);
  }
  if (truth) {
    truth->sensor = sensor;
    truth->sequence = sequence;
    truth->capture_time_s = t_s;
    render_truth(world_->scene(), s.T_world_sensor, centre_rays_[size_t(sensor)], 3.0 * s.max_range_m, *truth);
  }
}

void Simulator::fill_truth(double t_s) {
  truth_.time_s = t_s;
  const GridGeometry grid = world_->workcell().grid();
  BodyPose pose;
  for (size_t p = 0; p < truth_.people.size(); ++p) {
    truth_.people[p] = world_->person_state(int(p), t_s);
    BitGrid& g = truth_.person_occupancy[p];
    if (g.geometry() != grid) g = BitGrid(grid);
    g.clear();
    if (truth_.people[p].present) {
      pose_body(world_->person_dims(int(p)), truth_.people[p], pose);
      voxelize_body(pose, g);
    }
  }
  for (size_t i = 0; i < truth_.tracked_objects.size(); ++i) {
    BitGrid& g = truth_.object_occupancy[i];
    if (g.geometry() != grid) g = BitGrid(grid);
    g.clear();
    world_->voxelize_object(truth_.tracked_objects[i], t_s, g);
  }
}

bool Simulator::next(CycleInput& in) {
  if (cycle_ >= cycle_count()) return false;
  const double t = cycle_ * period_s();
  const WorkcellConfig& wc = world_->workcell();
  in.cycle = cycle_;
  in.time_s = t;
  in.sensors.resize(wc.sensors.size());
  in.robots.resize(wc.robots.size());
  for (size_t i = 0; i < wc.sensors.size(); ++i) {
    const int64_t k = latest_frame(int(i), t);
    SensorSample& sample = in.sensors[i];
    sample.error.clear();
    if (k < 0) {
      sample.present = false;
      continue;
    }
    if (k != frame_index_[i]) {
      render_frame(int(i), capture_time_s(int(i), k), uint64_t(k), frames_[i],
                   options_.truth_images ? &frame_truth_[i] : nullptr);
      frames_[i].timestamp_s = reported_time_s(int(i), k);
      frame_index_[i] = k;
    }
    sample.present = true;
    sample.frame.sensor = frames_[i].sensor;
    sample.frame.timestamp_s = frames_[i].timestamp_s;
    sample.frame.sequence = frames_[i].sequence;
    sample.frame.depth_m = frames_[i].depth_m;
    sample.frame.intensity = frames_[i].intensity;
  }
  for (size_t r = 0; r < wc.robots.size(); ++r) {
    RobotSample& rs = in.robots[r];
    const int dof = world_->robots()[r].dof();
    rs.q.resize(size_t(dof));
    rs.qd.resize(size_t(dof));
    world_->robot_state(int(r), t, rs.q, rs.qd);
    rs.present = true;
    rs.timestamp_s = t;
  }
  truth_.cycle = cycle_;
  if (options_.ground_truth) {
    fill_truth(t);
    truth_.robots = in.robots;
  }
  if (options_.truth_images)
    for (size_t i = 0; i < wc.sensors.size(); ++i) truth_.frames[i] = frame_truth_[i];
  ++cycle_;
  return true;
}

}  // namespace cellguard::sim
