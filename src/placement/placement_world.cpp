#include "placement/placement_world.hpp"

#include <algorithm>

#include "robot/danger_zone.hpp"
#include "robot/occupancy.hpp"
#include "sim/robot_program.hpp"
#include "sim/world.hpp"

namespace cellguard::placement {

void SimRayScene::first_hits(std::span<const Ray> rays, std::span<float> t_hit_m) const {
  for (size_t i = 0; i < rays.size(); ++i) {
    float d = 0.0f;
    sim::Label label = sim::kNoLabel;
    const bool hit = scene_.intersect_distance(rays[i].origin_m.cast<double>(), rays[i].dir.cast<double>(), 0.0,
                                               double(rays[i].t_max_m), 0.0f, d, label);
    t_hit_m[i] = hit ? d : kNoHit;
  }
}

namespace {

// The longest program cycle among the robots (0 when nobody moves), and when the latest
// first cycle starts (after start_s and the move from a home pose).
double longest_cycle_s(const sim::Scenario& sc, const std::vector<RobotModel>& robots, double& first_cycle_s) {
  double cycle = 0.0;
  first_cycle_s = 0.0;
  for (const sim::RobotProgram& prog : sc.programs) {
    const int r = sc.workcell.robot_index(prog.robot);
    if (r < 0) continue;
    const RobotModel& model = robots[size_t(r)];
    std::vector<double> v_max, a_max;
    for (int j = 0; j < model.dof(); ++j) {
      const Joint& jt = model.joints()[size_t(model.dof_joints()[size_t(j)])];
      v_max.push_back(jt.max_velocity > 0 ? jt.max_velocity : 1.0);
      a_max.push_back(jt.max_accel > 0 ? jt.max_accel : 1.0);
    }
    const sim::JointTrajectory tr(prog, v_max, a_max);
    cycle = std::max(cycle, tr.cycle_s());
    first_cycle_s = std::max(first_cycle_s, tr.cycle_start_s());
  }
  return cycle;
}

}  // namespace

PlacementWorld::PlacementWorld(sim::Scenario scenario, const SampleOptions& options) {
  scenario.people.clear();
  workcell_ = scenario.workcell;
  sim::Scenario statics = scenario;
  statics.workcell.robots.clear();
  statics.programs.clear();
  statics.program_origins.clear();
  world_ = std::make_unique<sim::World>(std::move(scenario));
  static_world_ = std::make_unique<sim::World>(std::move(statics));
  rays_ = std::make_unique<SimRayScene>(world_->scene());
  static_rays_ = std::make_unique<SimRayScene>(static_world_->scene());
  const GridGeometry g = grid();
  statics_ = analyse_static(*static_rays_, g, workcell_.access_faces);

  const std::vector<RobotModel>& robots = world_->robots();
  double first_cycle_s = 0.0;
  cycle_s_ = longest_cycle_s(world_->scenario(), robots, first_cycle_s);
  const int n = cycle_s_ > 0.0 ? std::max(1, options.samples) : 1;
  std::vector<RobotData> data;
  for (const RobotModel& m : robots) data.emplace_back(m);
  BitGrid tmp(g);
  for (int k = 0; k < n; ++k) {
    const double t = first_cycle_s + cycle_s_ * (double(k) + 0.5) / double(n);
    sample_times_s_.push_back(t);
    RobotSample s{BitGrid(g), BitGrid(g), BitGrid(g)};
    for (size_t r = 0; r < robots.size(); ++r) {
      std::vector<double> q(size_t(robots[r].dof())), qd(size_t(robots[r].dof()));
      world_->robot_state(int(r), t, q, qd);
      posed_occupancy(robots[r], q, data[r], tmp);
      s.robots |= tmp;
      warning_zone(robots[r], workcell_.timing, q, qd, data[r], tmp);
      s.warning |= tmp;
      danger_zone(robots[r], workcell_.timing, q, qd, data[r], tmp);
      s.danger |= tmp;
    }
    samples_.push_back(std::move(s));
  }
}

PlacementWorld::~PlacementWorld() = default;

SceneAtSample PlacementWorld::scene_at() const {
  return [this](int k) -> const RayScene& {
    const double t = sample_times_s_[size_t(k)];
    world_->prepare(t, t);
    return *rays_;
  };
}

}  // namespace cellguard::placement
