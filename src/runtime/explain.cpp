#include "runtime/explain.hpp"

#include <algorithm>
#include <cmath>
#include <deque>

#include "background/accessibility.hpp"
#include "runtime/pipeline.hpp"

namespace cellguard::runtime {

namespace {

// The access face whose layer holds voxel v (the first one, in the order faces lists them).
bool on_face(const GridGeometry& g, std::span<const AccessFace> faces, const Vec3i& v, AccessFace& which) {
  for (AccessFace f : faces) {
    if (background::in_face_layer(g, f, v)) {
      which = f;
      return true;
    }
  }
  return false;
}

}  // namespace

HidingPath hiding_path(const BitGrid& foreground, std::span<const AccessFace> faces, const Vec3d& contact_m) {
  const GridGeometry& g = foreground.geometry();
  HidingPath out;
  const Vec3i start = g.voxel_of(contact_m);
  if (!g.contains(start) || faces.empty()) return out;
  std::vector<int64_t> parent(size_t(g.voxel_count()), -2);
  std::deque<Vec3i> queue{start};
  parent[size_t(g.index(start))] = -1;
  int64_t end = -1;
  AccessFace face = AccessFace::x_min;
  if (on_face(g, faces, start, face)) end = g.index(start);
  while (!queue.empty() && end < 0) {
    const Vec3i v = queue.front();
    queue.pop_front();
    for (int dz = -1; dz <= 1 && end < 0; ++dz)
      for (int dy = -1; dy <= 1 && end < 0; ++dy)
        for (int dx = -1; dx <= 1 && end < 0; ++dx) {
          const Vec3i w = v + Vec3i(dx, dy, dz);
          if (!g.contains(w) || !foreground.test(w)) continue;
          const int64_t i = g.index(w);
          if (parent[size_t(i)] != -2) continue;
          parent[size_t(i)] = g.index(v);
          if (on_face(g, faces, w, face)) end = i;
          queue.push_back(w);
        }
  }
  if (end < 0) return out;
  out.found = true;
  out.face = face;
  out.entry_m = g.center_of(g.coords(end));
  const double spacing_m = 0.25;
  double since_m = spacing_m;  // the entry voxel is the first waypoint
  Vec3d prev = out.entry_m;
  for (int64_t i = end; i >= 0; i = parent[size_t(i)]) {
    const Vec3d c = g.center_of(g.coords(i));
    const double step = (c - prev).norm();
    out.length_m += step;
    since_m += step;
    ++out.voxels;
    if (since_m >= spacing_m || parent[size_t(i)] < 0) {
      out.waypoints_m.push_back(c);
      since_m = 0.0;
    }
    prev = c;
  }
  return out;
}

Explainer::Explainer(double cycle_period_s)
    : retry_cycles_(std::max(1, int(std::lround(1.0 / std::max(cycle_period_s, 1e-3))))) {}

void Explainer::update(int cycle, const CycleReport& report, const SafetyCycle& state,
                       std::vector<std::optional<HidingPath>>& out) {
  out.assign(report.robots.size(), std::nullopt);
  robots_.resize(report.robots.size());
  for (size_t r = 0; r < report.robots.size(); ++r) {
    const RobotReport& rr = report.robots[r];
    Robot& e = robots_[r];
    const bool held_by_hidden = rr.command != Command::run && rr.unobserved && !rr.fault;
    if (!held_by_hidden) {
      e.explained = Command::run;
      continue;
    }
    const bool due = e.explained != rr.command || (!e.found && cycle - e.cycle >= retry_cycles_);
    if (!due || !state.background() || r >= state.decisions().size()) continue;
    for (const auto& contact : state.decisions()[r].cause.contacts) {
      if (contact.person_point_observed) continue;
      out[r] = hiding_path(state.foreground().all, state.background()->access_faces(), contact.person_point_m);
      e = Robot{rr.command, out[r]->found, cycle};
      break;
    }
  }
}

}  // namespace cellguard::runtime
