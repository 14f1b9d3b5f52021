#pragma once
// Track ids across cycles so that events can say "the same person": each cycle's
// components are matched to last cycle's tracks by nearest centroid (globally greedy:
// the closest pair first), within a gate of people.track_gate_m. Unmatched components
// start new tracks; unmatched tracks end. Ids are never reused.
#include <cstdint>
#include <vector>

#include "core/geometry.hpp"
#include "people/components.hpp"

namespace cellguard::people {

struct Track {
  int track_id = -1;
  Vec3d centroid_m = Vec3d::Zero();
  double first_seen_s = 0.0;
  double last_seen_s = 0.0;
  int64_t voxel_count = 0;
};

class Tracker {
 public:
  explicit Tracker(double gate_m);

  // Sets track_id of every component and updates the track list. Allocation-free once
  // the scratch vectors have grown to the scene's number of people.
  void update(double time_s, std::vector<Component>& components);
  void reset();

  const std::vector<Track>& tracks() const { return tracks_; }
  int next_track_id() const { return next_id_; }

 private:
  struct Pair {
    double distance2_m2;
    int32_t track, component;
  };
  double gate2_m2_;
  int next_id_ = 0;
  std::vector<Track> tracks_;
  std::vector<Track> next_tracks_;
  std::vector<Pair> pairs_;
  std::vector<uint8_t> track_taken_;
};

}  // namespace cellguard::people
