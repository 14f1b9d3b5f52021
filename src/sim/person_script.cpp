#include "sim/person_script.hpp"

#include <algorithm>
#include <cmath>

namespace cellguard::sim {

namespace {
double yaw_of(const Vec2d& d) { return std::atan2(d.y(), d.x()); }
}

PersonTimeline::PersonTimeline(const PersonScript& script) {
  start_s_ = script.start_s;
  double t = script.start_s;
  Vec2d p = script.start_m;
  double yaw = script.start_yaw_rad;
  for (const auto& seg : script.segments) {
    const double seg_t0 = t;
    const auto face = [&](const Vec2d& motion, const Vec2d& at) {
      switch (seg.facing) {
        case FacingMode::path: return motion.norm() > 1e-9 ? yaw_of(motion) : yaw;
        case FacingMode::reverse: return motion.norm() > 1e-9 ? yaw_of(-motion) : yaw;
        case FacingMode::fixed: return seg.facing_yaw_rad;
        case FacingMode::toward: return (seg.toward_m - at).norm() > 1e-9 ? yaw_of(seg.toward_m - at) : yaw;
      }
      return yaw;
    };
    if (seg.path_m.empty()) {
      yaw = face(Vec2d::Zero(), p);
      pieces_.push_back({t, t + seg.duration_s, p, p, 0.0, seg_t0, 0.0, yaw, seg.action});
      t += seg.duration_s;
      continue;
    }
    double d = 0;
    for (const Vec2d& q : seg.path_m) {
      const double len = (q - p).norm();
      if (len < 1e-9) continue;
      const double dt = len / seg.speed_m_s;
      yaw = face(q - p, p);
      pieces_.push_back({t, t + dt, p, q, d, seg_t0, seg.speed_m_s, yaw, seg.action});
      max_speed_ = std::max(max_speed_, seg.speed_m_s);
      t += dt;
      d += len;
      p = q;
    }
  }
  end_s_ = std::min(t, script.end_s);
}

PersonState PersonTimeline::at(double t_s) const {
  PersonState st;
  if (pieces_.empty() || t_s < start_s_ || t_s >= end_s_) return st;
  // Pieces are few (tens): a linear scan is simplest and fast enough.
  const Piece* pc = &pieces_.back();
  for (const auto& q : pieces_)
    if (t_s < q.t1_s) {
      pc = &q;
      break;
    }
  const double span = pc->t1_s - pc->t0_s;
  const double f = span > 0 ? std::clamp((t_s - pc->t0_s) / span, 0.0, 1.0) : 0.0;
  st.present = true;
  st.position_m = pc->p0_m + f * (pc->p1_m - pc->p0_m);
  st.yaw_rad = pc->yaw_rad;
  st.action = pc->action;
  st.action_time_s = t_s - pc->seg_t0_s;
  st.speed_m_s = pc->speed_m_s;
  st.distance_m = pc->d0_m + f * (pc->p1_m - pc->p0_m).norm();
  return st;
}

}  // namespace cellguard::sim
