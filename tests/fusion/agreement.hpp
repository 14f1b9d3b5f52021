#pragma once
// Voxel-state agreement of two fused grids (projective vs ray-cast integrator), shared by the
// fusion tests on synthetic frames and the eval test on the simulator's frames.
#include <cstdint>

#include "core/workcell_config.hpp"
#include "fusion/fused_grid.hpp"

namespace cellguard::fusion_test {

enum class State { unknown, free_, occupied };

inline State state_of(float l, const FusionConfig& f) {
  return l >= f.occupied_threshold ? State::occupied : l <= f.free_threshold ? State::free_ : State::unknown;
}

struct Agreement {
  int64_t observed_by_either = 0, same = 0;
  int64_t ray_occ = 0, both_occ = 0, ray_free = 0, both_free = 0;
  int64_t proj_free_ray_not_free = 0, proj_occ_ray_free = 0;
  double share() const { return double(same) / double(observed_by_either); }
};

inline Agreement compare(const fusion::FusedGrid& proj, const fusion::FusedGrid& ray, const FusionConfig& f) {
  Agreement r;
  for (int64_t i = 0; i < proj.log_odds.size(); ++i) {
    const State sp = state_of(proj.log_odds[i], f), sr = state_of(ray.log_odds[i], f);
    if (sp == State::unknown && sr == State::unknown) continue;
    ++r.observed_by_either;
    r.same += sp == sr;
    r.ray_occ += sr == State::occupied;
    r.both_occ += sr == State::occupied && sp == State::occupied;
    r.ray_free += sr == State::free_;
    r.both_free += sr == State::free_ && sp == State::free_;
    r.proj_free_ray_not_free += sp == State::free_ && sr != State::free_;
    r.proj_occ_ray_free += sp == State::occupied && sr == State::free_;
  }
  return r;
}

}  // namespace cellguard::fusion_test
