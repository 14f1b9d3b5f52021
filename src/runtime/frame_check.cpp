#include "runtime/frame_check.hpp"

#include <fmt/format.h>
#include <tbb/parallel_for.h>

#include <nmmintrin.h>

#include <cmath>
#include <cstring>
#include <limits>

namespace cellguard::runtime {

// Every pixel: noise makes consecutive real frames differ in many pixels, so equality of the
// whole image is a reliable sign of a frozen source. The fingerprint is CRC-32C (the SSE4.2
// instruction, in every x86-64-v2 CPU) over the raw bits in four interleaved streams of two
// pixels each, folded into 64 bits; the value checks run four pixels at a time. FNV-1a's
// dependent 64-bit multiplies made this check 6 % of the default cell's cycle (18 sensors);
// a fingerprint only has to tell frames apart, not resist an adversary.
namespace {

constexpr uint32_t kSeeds[4] = {0x9e3779b9u, 0x7f4a7c15u, 0x85ebca6bu, 0xc2b2ae35u};

uint64_t fold(const uint32_t (&c)[4], int64_t n) {
  return ((uint64_t(c[0] ^ c[2]) << 32) | (c[1] ^ c[3])) ^ (uint64_t(c[2]) << 13) ^ (uint64_t(n) * 0x100000001b3ull);
}

// Pixel i's check in scalar form: corrupt (NaN, inf, negative) and has a return (> 0).
inline void check_pixel(float d, bool& bad, bool& any) {
  bad |= !(d >= 0.0f) || std::isinf(d);
  any |= d > 0.0f;
}

}  // namespace

DepthScan scan_depth(const Image<float>& depth) {
  const float* p = depth.data();
  const int64_t n = depth.size(), n8 = n & ~int64_t(7);
  uint64_t c[4] = {kSeeds[0], kSeeds[1], kSeeds[2], kSeeds[3]};
  const __m128 zero = _mm_setzero_ps(), inf = _mm_set1_ps(std::numeric_limits<float>::infinity());
  __m128 bad = _mm_setzero_ps(), any = _mm_setzero_ps();
  for (int64_t i = 0; i < n8; i += 8) {
    for (int l = 0; l < 4; ++l) {
      uint64_t two;
      std::memcpy(&two, p + i + 2 * l, 8);
      c[l] = _mm_crc32_u64(c[l], two);
    }
    for (int h = 0; h < 8; h += 4) {
      const __m128 d = _mm_loadu_ps(p + i + h);
      // not (d >= 0) is NaN or negative; +inf is the other corrupt value.
      bad = _mm_or_ps(bad, _mm_or_ps(_mm_cmpnge_ps(d, zero), _mm_cmpeq_ps(d, inf)));
      any = _mm_or_ps(any, _mm_cmpgt_ps(d, zero));
    }
  }
  bool is_bad = _mm_movemask_ps(bad) != 0, has_any = _mm_movemask_ps(any) != 0;
  for (int64_t i = n8; i < n; ++i) {
    uint32_t bits;
    std::memcpy(&bits, p + i, 4);
    c[0] = _mm_crc32_u32(uint32_t(c[0]), bits);
    check_pixel(p[i], is_bad, has_any);
  }
  const uint32_t c32[4] = {uint32_t(c[0]), uint32_t(c[1]), uint32_t(c[2]), uint32_t(c[3])};
  return {fold(c32, n), is_bad, has_any};
}

DepthScan scan_depth_reference(const Image<float>& depth) {
  const float* p = depth.data();
  const int64_t n = depth.size(), n8 = n & ~int64_t(7);
  uint32_t c[4] = {kSeeds[0], kSeeds[1], kSeeds[2], kSeeds[3]};
  bool bad = false, any = false;
  // CRC-32C (Castagnoli, reflected polynomial 0x82F63B78) bit by bit, as the instruction does.
  auto crc_bytes = [](uint32_t crc, const unsigned char* b, int len) {
    for (int k = 0; k < len; ++k) {
      crc ^= b[k];
      for (int bit = 0; bit < 8; ++bit) crc = (crc >> 1) ^ (0x82F63B78u & (0u - (crc & 1u)));
    }
    return crc;
  };
  for (int64_t i = 0; i < n; ++i) {
    const int stream = i < n8 ? int((i % 8) / 2) : 0;
    c[stream] = crc_bytes(c[stream], reinterpret_cast<const unsigned char*>(p + i), 4);
    check_pixel(p[i], bad, any);
  }
  return {fold(c, n), bad, any};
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

// The first joint of a finite state outside its limits (joint_limit_problem, the robot
// module's rule) or over its speed, as a reason.
std::optional<std::string> impossible_joint(const RobotModel& model, const RobotSample& s) {
  if (auto p = joint_limit_problem(model, s.q, kJointLimitSlack)) return fmt::format("q[{}]: {}", p->q_index, p->reason);
  for (int k = 0; k < model.dof(); ++k) {
    const Joint& j = model.joints()[size_t(model.dof_joints()[size_t(k)])];
    const double qd = s.qd[size_t(k)];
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
