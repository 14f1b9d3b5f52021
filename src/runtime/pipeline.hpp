#pragma once
// The safety cycle end to end (docs/architecture.md):
//   checks → fusion → robots (posed, danger, warning) → background / shadows → people
//   → collision checks → decisions.
// Pipeline holds the immutable models, built once; SafetyCycle holds every per-run buffer,
// allocated at start-up, and runs one cycle at a time. A cycle never throws: an exception
// in a stage, a bad frame, a bad robot state or an overrun becomes a Fault, and the
// decision stage turns it into HALT for the robots it concerns.
#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include "background/background_model.hpp"
#include "background/fixtures.hpp"
#include "background/foreground.hpp"
#include "background/shadow_tracker.hpp"
#include "background/support.hpp"
#include "fusion/fuse.hpp"
#include "fusion/fused_grid.hpp"
#include "fusion/fusion_model.hpp"
#include "people/components.hpp"
#include "people/tracker.hpp"
#include "robot/kinematics.hpp"
#include "robot/robot_model.hpp"
#include "runtime/frame_check.hpp"
#include "runtime/report.hpp"
#include "safety/collision_check.hpp"
#include "safety/decision.hpp"

namespace cellguard::runtime {

class Pipeline {
 public:
  // Loads every robot and builds the fusion model; throws ConfigError on bad input.
  explicit Pipeline(WorkcellConfig cfg);
  const WorkcellConfig& config() const { return cfg_; }
  const GridGeometry& grid() const { return grid_; }
  const std::vector<RobotModel>& robots() const { return robots_; }
  // The same robots on a grid of twice the voxel size: the warning zone (a SLOW decision
  // with its own extra horizon) is swept there, 8x cheaper, and refined back to the grid
  // (a conservative over-approximation of up to about one coarse voxel).
  const std::vector<RobotModel>& warning_robots() const { return warning_robots_; }
  const GridGeometry& warning_grid() const { return warning_grid_; }
  static constexpr int kWarningCoarsening = 2;
  const fusion::FusionModel& fusion() const { return *fusion_; }

 private:
  WorkcellConfig cfg_;
  GridGeometry grid_, warning_grid_;
  std::vector<RobotModel> robots_, warning_robots_;
  std::unique_ptr<fusion::FusionModel> fusion_;
};

// Called at the start of each stage; tests use it to inject exceptions and overruns.
using StageHook = std::function<void(Stage)>;

class SafetyCycle {
 public:
  // With a background: armed from the first cycle. Without: the first
  // background.learn_frames cycles learn it (nobody may be inside; robots are held in HALT).
  SafetyCycle(const Pipeline& pipeline, std::optional<background::BackgroundModel> background);

  // One cycle. Never throws.
  void step(const CycleInput& in, CycleReport& out);

  bool learning() const { return !background_.has_value(); }
  const background::BackgroundModel* background() const { return background_ ? &*background_ : nullptr; }
  // Called before each stage (tests inject faults with it). The fusion and robots stages run
  // side by side, so the hook may be called from two threads at once for those two.
  void set_stage_hook(StageHook hook) { hook_ = std::move(hook); }

  // This cycle's intermediate results, for pictures and evaluation.
  const fusion::FusedGrid& fused() const { return fused_; }
  const BitGrid& occupied() const { return occupied_; }
  const BitGrid& free_space() const { return free_; }
  const BitGrid& unknown() const { return unknown_; }
  const background::Foreground& foreground() const { return foreground_; }
  const BitGrid& robot_posed(int r) const { return robot_[size_t(r)].posed; }
  const BitGrid& danger_zone(int r) const { return robot_[size_t(r)].danger; }
  const BitGrid& warning_zone(int r) const { return robot_[size_t(r)].warning; }
  bool robot_state_valid(int r) const { return robot_[size_t(r)].valid; }
  const std::vector<people::Component>& components() const { return components_; }
  const people::ComponentBuffers& component_buffers() const { return component_buffers_; }
  const std::vector<safety::Decision>& decisions() const { return decisions_->decisions(); }
  double safety_radius_m() const { return checker_.safety_radius_m(); }

 private:
  struct RobotBuffers {
    RobotData data;
    RobotData warning_data;  // the warning zone is swept in parallel with the danger zone
    BitGrid posed, danger, warning, warning_coarse;
    bool valid = false;
    safety::RobotMotionTerms motion;
  };
  void run_stages(const CycleInput& in, CycleReport& out);
  void stage_check(const CycleInput& in, CycleReport& out);
  void stage_fusion(const CycleInput& in);
  void stage_robots(const CycleInput& in);
  void stage_background(const CycleInput& in, CycleReport& out);
  void stage_people(const CycleInput& in);
  void stage_safety();
  void warm_up_armed_stages();  // once, when learning ends
  void decide(const CycleInput& in, CycleReport& out);
  void hook(Stage s) {
    if (hook_) hook_(s);
  }

  const Pipeline& p_;
  const WorkcellConfig& cfg_;
  std::optional<background::BackgroundModel> background_;
  std::unique_ptr<background::BackgroundLearner> learner_;
  BitGrid learning_moving_, learning_fixed_;
  FrameChecker frame_checker_;
  std::vector<char> usable_;
  std::vector<const DepthFrame*> frames_;
  fusion::FusionBuffers fusion_buffers_;
  fusion::FusedGrid fused_;
  BitGrid occupied_, free_, unknown_;
  std::vector<RobotBuffers> robot_;
  BitGrid all_robots_, removal_mask_;
  background::RobotRemovalMask removal_;
  background::ShadowTracker shadows_;
  background::SupportFilter support_;
  background::FixtureMonitor fixtures_;
  background::Foreground foreground_;
  people::ComponentBuffers component_buffers_;
  std::vector<people::Component> components_;
  people::Tracker tracker_;
  safety::CollisionChecker checker_;
  safety::CollisionBuffers collision_buffers_;
  std::vector<safety::RobotZones> zones_;
  std::vector<safety::RobotCheck> checks_;
  std::unique_ptr<safety::DecisionMaker> decisions_;
  std::vector<Fault> faults_;
  double last_time_s_ = 0.0;
  bool has_last_time_ = false;
  bool stages_ok_ = true;
  double startup_ms_ = 0;  // this cycle's end of learning and warm-up, not held against the deadline
  StageHook hook_;
};

}  // namespace cellguard::runtime
