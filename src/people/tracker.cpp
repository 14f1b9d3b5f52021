#include "people/tracker.hpp"

#include <algorithm>
#include <stdexcept>

namespace cellguard::people {

Tracker::Tracker(double gate_m) : gate2_m2_(gate_m * gate_m) {
  if (!(gate_m > 0.0)) throw std::invalid_argument("Tracker: gate_m must be > 0");
}

void Tracker::reset() {
  tracks_.clear();
  next_id_ = 0;
}

void Tracker::update(double time_s, std::vector<Component>& components) {
  pairs_.clear();
  for (size_t t = 0; t < tracks_.size(); ++t)
    for (size_t c = 0; c < components.size(); ++c) {
      const double d2 = (tracks_[t].centroid_m - components[c].centroid_m).squaredNorm();
      if (d2 <= gate2_m2_) pairs_.push_back({d2, int32_t(t), int32_t(c)});
    }
  // Closest first; ties broken by index so the result does not depend on sort stability.
  std::sort(pairs_.begin(), pairs_.end(), [](const Pair& a, const Pair& b) {
    if (a.distance2_m2 != b.distance2_m2) return a.distance2_m2 < b.distance2_m2;
    if (a.track != b.track) return a.track < b.track;
    return a.component < b.component;
  });
  track_taken_.assign(tracks_.size(), 0);
  for (Component& c : components) c.track_id = -1;
  next_tracks_.clear();
  for (const Pair& p : pairs_) {
    Component& c = components[size_t(p.component)];
    if (track_taken_[size_t(p.track)] || c.track_id >= 0) continue;
    track_taken_[size_t(p.track)] = 1;
    const Track& old = tracks_[size_t(p.track)];
    c.track_id = old.track_id;
    next_tracks_.push_back({old.track_id, c.centroid_m, old.first_seen_s, time_s, c.voxel_count});
  }
  for (Component& c : components) {
    if (c.track_id >= 0) continue;
    c.track_id = next_id_++;
    next_tracks_.push_back({c.track_id, c.centroid_m, time_s, time_s, c.voxel_count});
  }
  std::sort(next_tracks_.begin(), next_tracks_.end(),
            [](const Track& a, const Track& b) { return a.track_id < b.track_id; });
  tracks_.swap(next_tracks_);
}

}  // namespace cellguard::people
