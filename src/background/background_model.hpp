#pragma once
// The learned background (paper §III-D): what is static and will not move. Learned once
// at start-up from fused frames with no people present and every robot at a known pose;
// then const for the whole run (the optional moving background, absorb(), is the one
// exception and is off unless background.allow_absorb is set).
//
// background = static_occupied ∪ inaccessible_unknown, where
//   static_occupied      voxels occupied in at least occupied_fraction of the learning
//                        frames, outside the robots' learning-pose exclusion zone;
//   inaccessible_unknown voxels not occupied, not mostly free during learning, and not
//                        reachable from an access face without crossing static_occupied
//                        or the floor's hit band (the inside of a closed box or a closed
//                        pedestal, whose walls' bottom voxels the band's mixed evidence
//                        leaves unknown);
//   floor layers         the floor's hit band itself, the layers below
//                        people.floor_clearance_m (first_foot_layer()): the floor. So they are
//                        never foreground, nobody moves through them, and P never holds them
//                        (a person on the floor always has a part in the layers above).
//                        Derived from the workcell config, not stored in the file.
// The robots' exclusion zone (the posed occupancy of their moving links dilated by
// background.robot_exclusion_margin_m) is never background: a robot moves, and a person
// may later stand where it stood. The accessibility analysis at learning treats the
// moving links as passable (they will move away), and sensed occupied voxels elsewhere
// and the fixed base links as walls.
#include <cstdint>
#include <filesystem>
#include <vector>

#include "core/bit_grid.hpp"
#include "core/grid.hpp"
#include "core/workcell_config.hpp"

namespace cellguard::background {

class BackgroundModel {
 public:
  BackgroundModel() = default;
  BackgroundModel(BitGrid static_occupied, BitGrid inaccessible_unknown, std::vector<AccessFace> access_faces,
                  uint64_t config_hash, int learned_frames, int floor_layers);

  const GridGeometry& geometry() const { return background_.geometry(); }
  const BitGrid& background() const { return background_; }
  const BitGrid& static_occupied() const { return static_occupied_; }
  const BitGrid& inaccessible_unknown() const { return inaccessible_unknown_; }
  // The voxels next to static_occupied (26-neighbours) that are not background. Sensor noise
  // at a surface (the hit band's tail behind it, mixed pixels along its edges) makes them
  // flicker occupied now and then although nothing is there, so an occupied reading in them
  // proves nothing new; compute_foreground treats it as unknown. Derived, not stored.
  const BitGrid& surface_shell() const { return surface_shell_; }
  const std::vector<AccessFace>& access_faces() const { return access_faces_; }
  uint64_t config_hash() const { return config_hash_; }
  int learned_frames() const { return learned_frames_; }
  int floor_layers() const { return floor_layers_; }

  // Moving background (optional): adds voxels to static_occupied. Only BackgroundAbsorber
  // calls this, and only when background.allow_absorb is true.
  void absorb(const BitGrid& voxels);

  // Versioned binary file (docs/background.md): grid geometry, access faces, config hash,
  // both grids, checksum. save() throws ConfigError when the file cannot be written.
  void save(const std::filesystem::path& file) const;
  // Throws ConfigError naming the file and what mismatched: not a background file,
  // unsupported version, truncated/corrupt, grid geometry, access faces or workcell config
  // hash different from `cfg` (the workcell changed since learning: learn again).
  static BackgroundModel load(const std::filesystem::path& file, const WorkcellConfig& cfg);

  bool operator==(const BackgroundModel& o) const;

 private:
  void update_surface_shell();
  BitGrid static_occupied_;
  BitGrid inaccessible_unknown_;
  BitGrid background_;
  BitGrid surface_shell_, scratch_;
  std::vector<AccessFace> access_faces_;
  uint64_t config_hash_ = 0;
  int learned_frames_ = 0;
  int floor_layers_ = 0;
};

struct LearnOptions {
  // A voxel occupied in at least this share of the learning frames is static background
  // (background.occupied_fraction). Low: sensor noise flickers the voxels at a surface, and
  // the floor's hit band, between occupied and unknown; with nobody present, every one of
  // them is structure, and one the learning never saw occupied flickers at run time as an
  // "observed person" next to the surface.
  double occupied_fraction = 0.1;
  // A voxel free in at least this share of the frames counts as observed free (not unknown).
  double free_fraction = 0.5;
};

// Accumulates learning frames; finish() builds the model. Start-up only (allocates).
class BackgroundLearner {
 public:
  // Options from cfg.background.
  explicit BackgroundLearner(const WorkcellConfig& cfg);
  BackgroundLearner(const WorkcellConfig& cfg, LearnOptions options);

  const GridGeometry& geometry() const { return geometry_; }
  // One fused frame, classified (occupied and free; everything else is unknown).
  void add_frame(const BitGrid& occupied, const BitGrid& free);
  int frames() const { return frames_; }
  // robots_moving: union of the posed occupancy (with tools) of every robot link that a
  // joint moves, at the learning pose; it is dilated by robot_exclusion_margin_m and never
  // becomes background (a person may later stand where it stood).
  // Declared fixtures (cfg.fixtures) are solid: they block the accessibility analysis and
  // their inside is background (inaccessible), whether or not the sensors saw their faces.
  // robots_fixed: the links no joint moves (each robot's base). They are static: voxels
  // seen occupied there may become background, and they block the accessibility analysis
  // (the inside of a closed pedestal under the base is inaccessible).
  // Throws std::logic_error when no frame was added.
  BackgroundModel finish(const BitGrid& robots_moving, const BitGrid& robots_fixed) const;
  // Treats the whole robot as moving: conservative (never less foreground), but a base's
  // pedestal may then leak into the robot's exclusion zone and count as accessible.
  BackgroundModel finish(const BitGrid& robots_posed) const;

 private:
  GridGeometry geometry_;
  std::vector<AccessFace> access_faces_;
  uint64_t config_hash_ = 0;
  double exclusion_margin_m_ = 0.0;
  int floor_layers_ = 0;  // the floor's hit band: a wall for the accessibility analysis
  LearnOptions options_;
  BitGrid fixtures_;  // declared fixtures' inside (background/fixtures.hpp): walls, background
  Grid<uint16_t> occupied_count_;
  Grid<uint16_t> free_count_;
  int frames_ = 0;
};

}  // namespace cellguard::background
