#include "runtime/frame_check.hpp"

#include <fmt/format.h>
#include <tbb/parallel_for.h>

#include <cmath>
#include <cstring>

namespace cellguard::runtime {

// Every pixel: noise makes consecutive real frames differ in many pixels, so equality of the
// whole image is a reliable sign of a frozen source. FNV-1a over the raw bits in four
// interleaved lanes: one chain of dependent multiplies per pixel made this check take 4.3 ms
// of the cycle with 18 sensors.
DepthScan scan_depth(const Image<float>& depth) {
  constexpr uint64_t kPrime = 1099511628211ull;
  uint64_t h[4] = {1469598103934665603ull, 1469598103934665603ull ^ 1, 1469598103934665603ull ^ 2,
                   1469598103934665603ull ^ 3};
  const float* p = depth.data();
  const int64_t n = depth.size(), n4 = n & ~int64_t(3);
  bool bad = false, any = false;
  for (int64_t i = 0; i < n4; i += 4)
    for (int l = 0; l < 4; ++l) {
      uint32_t bits;
      std::memcpy(&bits, p + i + l, 4);
      h[l] = (h[l] ^ bits) * kPrime;
      bad |= !(p[i + l] >= 0.0f) || std::isinf(p[i + l]);
      any |= p[i + l] > 0.0f;
    }
  for (int64_t i = n4; i < n; ++i) {
    uint32_t bits;
    std::memcpy(&bits, p + i, 4);
    h[0] = (h[0] ^ bits) * kPrime;
    bad |= !(p[i] >= 0.0f) || std::isinf(p[i]);
    any |= p[i] > 0.0f;
  }
  uint64_t f = h[0];
  for (int l = 1; l < 4; ++l) f = (f ^ h[l]) * kPrime;
  return {f, bad, any};
}

uint64_t depth_fingerprint(const Image<float>& depth) { return scan_depth(depth).fingerprint; }

FrameChecker::FrameChecker(const WorkcellConfig& cfg) : cfg_(cfg), last_(cfg.sensors.size()), scans_(cfg.sensors.size()) {}

void FrameChecker::check(const CycleInput& in, std::vector<char>& usable, std::vector<Fault>& faults) {
  const size_t n = cfg_.sensors.size();
  usable.assign(n, 0);
  // The pixel scans first, sensors side by side; the decisions below stay in sensor order.
  tbb::parallel_for(size_t(0), n, [&](size_t i) {
    const bool scan = i < in.sensors.size() && in.sensors[i].present &&
                      in.sensors[i].frame.depth_m.width() == cfg_.sensors[i].width_px &&
                      in.sensors[i].frame.depth_m.height() == cfg_.sensors[i].height_px;
    scans_[i] = scan ? scan_depth(in.sensors[i].frame.depth_m) : DepthScan{};
  });
  for (size_t i = 0; i < n; ++i) {
    const SensorConfig& sc = cfg_.sensors[i];
    if (i >= in.sensors.size() || !in.sensors[i].present) {
      if (i < in.sensors.size() && !in.sensors[i].error.empty())
        faults.push_back({FaultKind::invalid_frame, sc.id, in.sensors[i].error});
      else
        faults.push_back({FaultKind::missing_frame, sc.id, "no frame delivered"});
      continue;
    }
    const DepthFrame& f = in.sensors[i].frame;
    if (f.depth_m.width() != sc.width_px || f.depth_m.height() != sc.height_px) {
      faults.push_back({FaultKind::invalid_frame, sc.id,
                        fmt::format("depth image is {}x{}, expected {}x{}", f.depth_m.width(), f.depth_m.height(),
                                    sc.width_px, sc.height_px)});
      continue;
    }
    if (!f.intensity.empty() && (f.intensity.width() != sc.width_px || f.intensity.height() != sc.height_px)) {
      faults.push_back({FaultKind::invalid_frame, sc.id, "intensity image size differs from depth image"});
      continue;
    }
    if (!std::isfinite(f.timestamp_s)) {
      faults.push_back({FaultKind::invalid_frame, sc.id, "timestamp is not finite"});
      continue;
    }
    if (scans_[i].corrupt) {
      faults.push_back({FaultKind::invalid_frame, sc.id, "depth image holds NaN, infinite or negative values"});
      continue;
    }
    // A sensor in a workcell always sees something (floor, fixtures) within its range: a frame
    // without a single return is a covered lens or an emitter, exposure or driver failure, and
    // the cell has silently lost a sensor. (A partly blind frame is not flagged: its pixels
    // without a return leave their space unknown, which the conservative rule handles.)
    if (!scans_[i].any_return) {
      faults.push_back({FaultKind::invalid_frame, sc.id,
                        "no pixel has a depth return (lens covered? emitter, exposure or driver failure?)"});
      continue;
    }
    const double age_s = in.time_s - f.timestamp_s;
    if (age_s > cfg_.timing.sync_window_s + 1e-9) {
      faults.push_back({FaultKind::stale_frame, sc.id,
                        fmt::format("latest frame is {:.3f} s old (sync window {:.3f} s)", age_s,
                                    cfg_.timing.sync_window_s)});
      continue;
    }
    if (age_s < -1e-6) {
      faults.push_back({FaultKind::invalid_frame, sc.id,
                        fmt::format("frame timestamp {:.3f} s lies in the future of cycle time {:.3f} s",
                                    f.timestamp_s, in.time_s)});
      continue;
    }
    Last& last = last_[i];
    const uint64_t hash = scans_[i].fingerprint;
    const bool same_frame = last.seen && f.sequence == last.sequence && f.timestamp_s == last.timestamp_s;
    const bool same_content = last.seen && !same_frame && hash == last.content_hash;
    last.seen = true;
    last.sequence = f.sequence;
    last.timestamp_s = f.timestamp_s;
    last.content_hash = hash;
    if (same_content) {
      faults.push_back({FaultKind::frozen_frame, sc.id, "new frame has exactly the content of the previous one"});
      continue;
    }
    // The same frame seen again by a cycle faster than the sensor is fine while it is fresh.
    usable[i] = 1;
  }
}

namespace {

// The first joint of a finite state outside its limits or over its speed, as a reason.
std::optional<std::string> impossible_joint(const RobotModel& model, const RobotSample& s) {
  for (int k = 0; k < model.dof(); ++k) {
    const Joint& j = model.joints()[size_t(model.dof_joints()[size_t(k)])];
    const double q = s.q[size_t(k)], qd = s.qd[size_t(k)];
    if (j.bounded() && (q < j.lower - kJointLimitSlack || q > j.upper + kJointLimitSlack))
      return fmt::format("joint {} ({}) at {:.4g} is outside its limits [{:.4g}, {:.4g}]", k, j.name, q, j.lower,
                         j.upper);
    if (std::abs(qd) > j.max_velocity * kJointSpeedSlack)
      return fmt::format("joint {} ({}) moves at {:.4g}, over its velocity limit {:.4g}", k, j.name, qd,
                         j.max_velocity);
  }
  return std::nullopt;
}

}  // namespace

std::optional<Fault> check_robot_state(const RobotConfig& robot, const RobotModel& model, const RobotSample& s,
                                       double cycle_time_s, double max_age_s) {
  const int dof = model.dof();
  if (!s.present) return Fault{FaultKind::robot_state, robot.id, "no joint state delivered"};
  if (int(s.q.size()) != dof || int(s.qd.size()) != dof)
    return Fault{FaultKind::robot_state, robot.id,
                 fmt::format("joint state has {} positions and {} velocities, expected {}", s.q.size(), s.qd.size(),
                             dof)};
  for (int j = 0; j < dof; ++j)
    if (!std::isfinite(s.q[size_t(j)]) || !std::isfinite(s.qd[size_t(j)]))
      return Fault{FaultKind::robot_state, robot.id, fmt::format("joint {} state is not finite", j)};
  if (auto why = impossible_joint(model, s)) return Fault{FaultKind::robot_state, robot.id, *why};
  const double age_s = cycle_time_s - s.timestamp_s;
  if (!(age_s <= max_age_s + 1e-9))
    return Fault{FaultKind::robot_state, robot.id,
                 fmt::format("joint state is {:.3f} s old (max {:.3f} s)", age_s, max_age_s)};
  return std::nullopt;
}

}  // namespace cellguard::runtime
