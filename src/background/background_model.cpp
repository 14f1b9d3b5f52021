#include "background/background_model.hpp"

#include <cmath>
#include <stdexcept>

#include "background/accessibility.hpp"
#include "background/dilation.hpp"
#include "background/fixtures.hpp"
#include "background/support.hpp"

namespace cellguard::background {

BackgroundModel::BackgroundModel(BitGrid static_occupied, BitGrid inaccessible_unknown,
                                 std::vector<AccessFace> access_faces, uint64_t config_hash, int learned_frames,
                                 int floor_layers)
    : static_occupied_(std::move(static_occupied)),
      inaccessible_unknown_(std::move(inaccessible_unknown)),
      background_(static_occupied_),
      surface_shell_(static_occupied_.geometry()),
      scratch_(static_occupied_.geometry()),
      access_faces_(std::move(access_faces)),
      config_hash_(config_hash),
      learned_frames_(learned_frames),
      floor_layers_(floor_layers) {
  if (inaccessible_unknown_.geometry() != static_occupied_.geometry())
    throw std::invalid_argument("BackgroundModel: the two grids have different geometries");
  background_ |= inaccessible_unknown_;
  scratch_.fill_all();
  scratch_.clear_layers(floor_layers_, background_.geometry().nz());
  background_ |= scratch_;  // the floor layers
  update_surface_shell();
}

// No allocation (absorb() may run during a run).
void BackgroundModel::update_surface_shell() {
  dilate_cube(static_occupied_, 1, scratch_, surface_shell_);
  surface_shell_.and_not(background_);
}

void BackgroundModel::absorb(const BitGrid& voxels) {
  static_occupied_ |= voxels;
  background_ |= voxels;
  update_surface_shell();
}

bool BackgroundModel::operator==(const BackgroundModel& o) const {
  return static_occupied_ == o.static_occupied_ && inaccessible_unknown_ == o.inaccessible_unknown_ &&
         access_faces_ == o.access_faces_ && config_hash_ == o.config_hash_ &&
         learned_frames_ == o.learned_frames_ && floor_layers_ == o.floor_layers_;
}

BackgroundLearner::BackgroundLearner(const WorkcellConfig& cfg)
    : BackgroundLearner(cfg, LearnOptions{cfg.background.occupied_fraction}) {}

BackgroundLearner::BackgroundLearner(const WorkcellConfig& cfg, LearnOptions options)
    : geometry_(cfg.grid()),
      access_faces_(cfg.access_faces),
      config_hash_(cfg.content_hash),
      exclusion_margin_m_(cfg.background.robot_exclusion_margin_m),
      floor_layers_(first_foot_layer(cfg.people, cfg.grid())),
      options_(options),
      fixtures_(fixtures_inside(geometry_, cfg.fixtures)),
      occupied_count_(geometry_, 0),
      free_count_(geometry_, 0) {}

void BackgroundLearner::add_frame(const BitGrid& occupied, const BitGrid& free) {
  if (occupied.geometry() != geometry_ || free.geometry() != geometry_)
    throw std::invalid_argument("BackgroundLearner::add_frame: grid geometry differs from the workcell's");
  if (frames_ == 0xffff) throw std::length_error("BackgroundLearner: more than 65535 learning frames");
  occupied.for_each_set([&](int x, int y, int z) { ++occupied_count_.at(x, y, z); });
  free.for_each_set([&](int x, int y, int z) { ++free_count_.at(x, y, z); });
  ++frames_;
}

BackgroundModel BackgroundLearner::finish(const BitGrid& robots_posed) const {
  return finish(robots_posed, BitGrid(geometry_));
}

BackgroundModel BackgroundLearner::finish(const BitGrid& robots_moving, const BitGrid& robots_fixed) const {
  if (frames_ == 0) throw std::logic_error("BackgroundLearner::finish: no learning frame was added");
  if (robots_moving.geometry() != geometry_ || robots_fixed.geometry() != geometry_)
    throw std::invalid_argument("BackgroundLearner::finish: robot grid geometry differs from the workcell's");
  BitGrid exclusion(geometry_);
  BallDilator(geometry_, exclusion_margin_m_).apply(robots_moving, exclusion);

  const int occ_min = std::max(1, int(std::ceil(options_.occupied_fraction * frames_ - 1e-9)));
  const int free_min = std::max(1, int(std::ceil(options_.free_fraction * frames_ - 1e-9)));
  BitGrid sensed_occupied(geometry_), mostly_free(geometry_);
  for (int z = 0; z < geometry_.nz(); ++z)
    for (int y = 0; y < geometry_.ny(); ++y)
      for (int x = 0; x < geometry_.nx(); ++x) {
        if (occupied_count_.at(x, y, z) >= occ_min) sensed_occupied.set(x, y, z);
        else if (free_count_.at(x, y, z) >= free_min) mostly_free.set(x, y, z);
      }
  BitGrid static_occupied(sensed_occupied);
  static_occupied.and_not(exclusion);

  // Walls for the accessibility analysis: what the sensors saw occupied, except the
  // moving links (they will move away, so their inside and their shadows are reachable),
  // plus the fixed base links (solid, static).
  BitGrid walls(sensed_occupied);
  walls.and_not(robots_moving);
  walls |= robots_fixed;
  walls |= fixtures_;
  BitGrid passable(geometry_);
  close_one_voxel_gaps(walls, passable);  // a face voxel the sensors missed does not open a box
  passable.invert();
  passable.clear_layers(0, floor_layers_);  // nobody moves through the floor's hit band
  BitGrid accessible(geometry_);
  AccessBuffers buffers(geometry_);
  accessible_space(passable, access_faces_, buffers, accessible);
  BitGrid inaccessible_unknown(passable);      // not a wall ...
  inaccessible_unknown.and_not(accessible);    // ... unreachable ...
  inaccessible_unknown.and_not(mostly_free);   // ... and not observed free
  inaccessible_unknown.and_not(exclusion);
  inaccessible_unknown.and_not(static_occupied);
  // A declared fixture's inside is solid: nobody can be there (not even inside the robots'
  // exclusion zone, which only keeps places a person could later stand out of the background).
  BitGrid fixtures(fixtures_);
  fixtures.and_not(robots_moving);
  fixtures.and_not(static_occupied);
  inaccessible_unknown |= fixtures;
  return BackgroundModel(std::move(static_occupied), std::move(inaccessible_unknown), access_faces_,
                         config_hash_, frames_, floor_layers_);
}

}  // namespace cellguard::background
