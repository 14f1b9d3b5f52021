#include "background/shadow_tracker.hpp"

#include <cassert>
#include <cmath>

namespace cellguard::background {

namespace {

// a ⊆ b, in one pass that stops at the first word of a outside b (same geometry).
bool within(const BitGrid& a, const BitGrid& b) {
  assert(a.geometry() == b.geometry());
  const uint64_t *wa = a.words(), *wb = b.words();
  for (int64_t i = 0; i < a.word_count(); ++i)
    if (wa[i] & ~wb[i]) return false;
  return true;
}

}  // namespace

ShadowTracker::ShadowTracker(const WorkcellConfig& cfg)
    : ShadowTracker(cfg.grid(), ShadowTrackerOptions{cfg.people.max_speed_m_s, cfg.people.min_blob_voxels, true,
                                                      kHiddenLayer_m + cfg.safety.robot_margin_m}) {}

ShadowTracker::ShadowTracker(const GridGeometry& geometry, ShadowTrackerOptions options)
    : geometry_(geometry),
      options_(options),
      possible_(geometry),
      scratch_a_(geometry),
      scratch_b_(geometry),
      seen_(geometry),
      gate_(geometry),
      raw_(geometry),
      fg_buffers_(geometry),
      shell_dilator_(geometry, geometry.voxel_size_m()) {
  component_.reserve(size_t(std::max(1, options.min_person_voxels)));
  if (options.hidden_reach_m > 0)
    gate_vox_ = int(std::ceil(options.hidden_reach_m / geometry.voxel_size_m() - 1e-9)) + 1;
}

void ShadowTracker::update(const BackgroundModel& model, const BitGrid& occupied, const BitGrid& free,
                           const BitGrid& unknown, const BitGrid& robot_removal_mask, double dt_s,
                           Foreground& out) {
  assert(model.geometry() == geometry_);
  compute_foreground(model, occupied, unknown, robot_removal_mask, fg_buffers_, raw_);
  if (!std::isfinite(dt_s) || dt_s < 0) initialized_ = false;
  if (!initialized_) {
    possible_.copy_from(raw_.all);
    last_k_ = 0;
    initialized_ = true;
  } else {
    last_k_ = int(std::ceil(options_.max_speed_m_s * dt_s / geometry_.voxel_size_m() - 1e-9));
    scratch_a_.copy_from(possible_);
    mark_face_layers(model.access_faces(), scratch_a_);  // anyone may be just outside
    dilate_cube(scratch_a_, last_k_, scratch_b_, possible_);
    if (gate_vox_ < 0) {
      possible_ |= raw_.observed;
    } else if (!within(raw_.observed, possible_)) {
      // Only observed voxels outside cube(.., k) can add anything: usually there are none
      // (nobody seen, or everyone seen is already within reach of P), and the gate's large
      // dilation is skipped.
      dilate_cube(scratch_a_, last_k_ + gate_vox_, scratch_b_, gate_);
      gate_ &= raw_.observed;
      possible_ |= gate_;
    }
  }
  possible_.and_not(free);
  possible_.and_not(model.background());  // with the floor's hit band
  possible_.and_not(robot_removal_mask);
  last_pruned_ = 0;
  if (options_.prune_small_shadows) prune(robot_removal_mask, raw_.observed);

  out.observed.copy_from(raw_.observed);
  out.unobserved.copy_from(possible_);
  out.unobserved &= fg_buffers_.unknown;  // unknown' (compute_foreground)
  out.all.copy_from(out.observed);
  out.all |= out.unobserved;
}

// Breadth-first search from each possible voxel on the robot mask's shell, stopped as
// soon as the component is known to be large (N_p voxels, an observed voxel, or a voxel
// a previous search already found in a large component). Small closed components are
// removed. Work is bounded by N_p per component; no allocation (component_ is reserved).
void ShadowTracker::prune(const BitGrid& robot_removal_mask, const BitGrid& observed) {
  const int n_p = options_.min_person_voxels;
  if (n_p <= 1) return;
  shell_dilator_.apply(robot_removal_mask, scratch_a_);
  scratch_a_.and_not(robot_removal_mask);
  scratch_a_ &= possible_;  // seeds: possible voxels touching the mask
  if (!scratch_a_.any()) return;
  seen_.clear();
  const GridGeometry& g = geometry_;
  scratch_a_.for_each_set([&](int sx, int sy, int sz) {
    if (seen_.test(sx, sy, sz)) return;
    component_.clear();
    component_.push_back(g.index(sx, sy, sz));
    seen_.set(sx, sy, sz);
    bool large = observed.test(sx, sy, sz);
    for (size_t head = 0; head < component_.size() && !large; ++head) {
      const Vec3i v = g.coords(component_[head]);
      for (int dz = -1; dz <= 1 && !large; ++dz)
        for (int dy = -1; dy <= 1 && !large; ++dy)
          for (int dx = -1; dx <= 1 && !large; ++dx) {
            const int x = v.x() + dx, y = v.y() + dy, z = v.z() + dz;
            if (!g.contains(x, y, z) || !possible_.test(x, y, z)) continue;
            if (seen_.test(x, y, z)) {
              // Either this component (already listed) or a large one found earlier:
              // small components are closed, so no other search can reach them.
              bool mine = false;
              const int64_t idx = g.index(x, y, z);
              for (int64_t c : component_) mine |= (c == idx);
              if (!mine) large = true;
              continue;
            }
            if (observed.test(x, y, z) || int(component_.size()) + 1 >= n_p) {
              large = true;
              seen_.set(x, y, z);
              continue;
            }
            seen_.set(x, y, z);
            component_.push_back(g.index(x, y, z));
          }
    }
    if (large) return;
    for (int64_t c : component_) {
      const Vec3i v = g.coords(c);
      possible_.reset(v.x(), v.y(), v.z());
    }
    last_pruned_ += int64_t(component_.size());
  });
}

}  // namespace cellguard::background
