#include "eval/zones_eval.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <memory>
#include <random>

#include <tbb/parallel_for.h>

#include "core/config_error.hpp"
#include "core/workcell_config.hpp"
#include "people/components.hpp"
#include "robot/robot_model.hpp"
#include "robot/zone_property.hpp"
#include "safety/collision_check.hpp"
#include "safety/safety_zone.hpp"
#include "sim/human.hpp"
#include "sim/person_script.hpp"

namespace cellguard::eval {

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// Robots have no published acceleration limits in their URDFs; the robot module's tests use
// the same assumption.
constexpr double kAssumedAccel_rad_s2 = 6.0;

std::vector<std::string> robot_names(const ZonesEvalOptions& o) {
  if (!o.robots.empty()) return o.robots;
  std::vector<std::string> names;
  const auto dir = shared_dir() / "data" / "robots";
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec))
    if (std::filesystem::exists(e.path() / "robot.urdf")) names.push_back(e.path().filename().string());
  if (ec || names.empty()) throw ConfigError(fmt::format("{}: no robots (robot.urdf) found", dir.string()));
  std::sort(names.begin(), names.end());
  return names;
}

// Each robot's cases run in independent chunks (own seeds) spread over the cores.
constexpr int kChunksPerRobot = 4;

struct RobotJob {
  std::string name;
  std::unique_ptr<RobotModel> model;
  std::vector<ZonePropertyResult> chunks = std::vector<ZonePropertyResult>(kChunksPerRobot);
  double seconds = 0;
};

DangerZoneRow danger_zone_row(const RobotJob& job, int64_t states) {
  ZonePropertyResult r;
  for (const auto& c : job.chunks) {
    r.cases += c.cases, r.checks += c.checks, r.escaped_voxels += c.escaped_voxels;
    r.escaping_cases += c.escaping_cases, r.zone_voxels += c.zone_voxels, r.covered_voxels += c.covered_voxels;
  }
  DangerZoneRow row;
  row.robot = job.name;
  row.states = states;
  row.cases = r.cases;
  row.checks = r.checks;
  row.escaped_voxels = r.escaped_voxels;
  row.escaping_cases = r.escaping_cases;
  row.coverage = r.zone_voxels ? double(r.covered_voxels) / double(r.zone_voxels) : 0.0;
  row.seconds = job.seconds;
  return row;
}

std::vector<DangerZoneRow> danger_zone_rows(const ZonesEvalOptions& o, double horizon_s, int64_t cases) {
  std::vector<RobotJob> jobs;
  const GridGeometry grid({-2.0, -2.0, -0.2}, {2.0, 2.0, 2.2}, o.voxel_size_m);
  for (const auto& name : robot_names(o)) {
    RobotConfig rc =
        robot_config_for(shared_dir() / "data" / "robots" / name / "robot.urdf", kAssumedAccel_rad_s2, name);
    rc.T_world_base = pose_from_xyz_rpy({0.0, 0.0, 0.2}, {0.0, 0.0, 0.3});
    RobotJob job;
    job.name = name;
    job.model = std::make_unique<RobotModel>(RobotModel::load(rc, grid));
    jobs.push_back(std::move(job));
  }
  const int profiles = std::max(1, o.profiles_per_state);
  const int64_t states = std::max<int64_t>(kChunksPerRobot, (cases + profiles - 1) / profiles);
  std::vector<double> chunk_seconds(jobs.size() * kChunksPerRobot, 0.0);
  tbb::parallel_for(size_t(0), jobs.size() * kChunksPerRobot, [&](size_t i) {
    const auto t0 = Clock::now();
    RobotJob& job = jobs[i / kChunksPerRobot];
    const int chunk = int(i % kChunksPerRobot);
    ZonePropertyOptions zo;
    zo.profiles_per_state = profiles;
    zo.states = int(states / kChunksPerRobot + (chunk < states % kChunksPerRobot ? 1 : 0));
    zo.time_samples = std::max(2, o.time_samples);
    zo.horizon_s = horizon_s;
    zo.seed = uint32_t(o.seed * 7919 + std::hash<std::string>{}(job.name) + 104729u * uint32_t(chunk));
    job.chunks[size_t(chunk)] = check_zone_property(*job.model, zo);
    chunk_seconds[i] = seconds_since(t0);
  });
  std::vector<DangerZoneRow> rows;
  for (size_t j = 0; j < jobs.size(); ++j) {
    for (int c = 0; c < kChunksPerRobot; ++c) jobs[j].seconds += chunk_seconds[j * kChunksPerRobot + size_t(c)];
    rows.push_back(danger_zone_row(jobs[j], states));
  }
  return rows;
}

Vec3d random_unit(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0, 1);
  Vec3d d;
  do d = Vec3d(n(rng), n(rng), n(rng));
  while (d.norm() < 1e-9);
  return d.normalized();
}

// A random 26-connected voxel body: a random walk from the grid centre.
void random_body(std::mt19937_64& rng, BitGrid& fg, int max_voxels) {
  const GridGeometry& g = fg.geometry();
  fg.clear();
  Vec3i v = g.dims() / 2;
  const int n = std::uniform_int_distribution<int>(1, max_voxels)(rng);
  std::uniform_int_distribution<int> step(-1, 1);
  for (int i = 0; i < n; ++i) {
    fg.set_if_inside(v);
    v += Vec3i(step(rng), step(rng), step(rng));
  }
}

// Points of random voxel bodies moving up to v·Δt along random paths (the safety module's
// unit-test property, run long), plus the collision check reporting the end point.
SafetyZoneRow safety_points(const WorkcellConfig& cfg, double voxel_m, int cases, uint64_t seed) {
  const auto t0 = Clock::now();
  SafetyZoneRow row;
  row.kind = "points";
  const double reach_m = cfg.people.max_speed_m_s * cfg.timing.danger_horizon_s();
  const GridGeometry g(Vec3d(-1.2, -1.2, 0.0), Vec3d(1.2, 1.2, 2.4), voxel_m);
  const safety::CollisionChecker checker(cfg.timing, cfg.people, voxel_m);
  const safety::ZoneStencil stencil(checker.radius());
  BitGrid fg(g), zone(g), target(g);
  people::ComponentBuffers cb;
  std::vector<people::Component> comps;
  safety::CollisionBuffers buffers;
  std::vector<safety::RobotCheck> checks;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<Vec3i> body;
  for (int c = 0; c < cases; ++c) {
    random_body(rng, fg, 60);
    people::find_components(fg, fg, 26, 1, cb, comps);
    zone.clear();
    safety::materialize_safety_zone(cb, -1, stencil, zone);
    body.clear();
    fg.for_each_set([&](int x, int y, int z) { body.emplace_back(x, y, z); });
    bool escaped = false;
    for (int p = 0; p < 8; ++p) {
      const Vec3i v = body[size_t(std::uniform_int_distribution<int>(0, int(body.size()) - 1)(rng))];
      Vec3d frac(u(rng), u(rng), u(rng));
      for (int k = 0; k < 3; ++k)
        if (u(rng) < 0.3) frac[k] = u(rng) < 0.5 ? 0.0 : 1.0;
      Vec3d point = g.min_corner_of(v) + frac * voxel_m;
      const int legs = std::uniform_int_distribution<int>(1, 6)(rng);
      const double total = u(rng) < 0.33 ? reach_m : reach_m * u(rng);
      std::vector<double> split(size_t(legs), 0.0);
      double sum = 0;
      for (double& s : split) sum += (s = u(rng) + 1e-3);
      for (int leg = 0; leg < legs; ++leg) {
        const Vec3d dir = random_unit(rng);
        const double len = total * split[size_t(leg)] / sum;
        for (double t : {u(rng), u(rng), 1.0}) {
          const Vec3i q = g.voxel_of(point + dir * (len * t));
          if (!g.contains(q)) continue;
          ++row.checks;
          if (!zone.test(q)) {
            ++row.escapes;
            escaped = true;
          }
        }
        point += dir * len;
      }
      // The collision check must report a one-voxel danger zone where the point ended.
      const Vec3i q = g.voxel_of(point);
      if (!g.contains(q)) continue;
      target.clear();
      target.set(q);
      const safety::RobotZones robot{&target, nullptr, {}};
      checker.check(fg, fg, comps, cb, std::span<const safety::RobotZones>(&robot, 1), buffers, checks);
      ++row.checks;
      if (checks[0].level != safety::ZoneLevel::danger) {
        ++row.escapes;
        escaped = true;
      }
    }
    row.escaping_cases += escaped;
    ++row.cases;
  }
  row.seconds = seconds_since(t0);
  return row;
}

// The articulated human in random actions and speeds: later voxelizations within Δt must
// stay inside the safety zone of the first.
SafetyZoneRow safety_human(const WorkcellConfig& cfg, double voxel_m, int cases, uint64_t seed,
                           std::vector<SafetyZoneRow>& by_action) {
  const auto t0 = Clock::now();
  SafetyZoneRow row;
  row.kind = "human";
  by_action.assign(sim::kActionNames.size(), SafetyZoneRow{});
  for (size_t a = 0; a < by_action.size(); ++a) by_action[a].kind = "human " + std::string(sim::kActionNames[a]);
  const double horizon = cfg.timing.danger_horizon_s();
  const double v_max = cfg.people.max_speed_m_s;
  const GridGeometry g(Vec3d(-1.6, -1.6, 0.0), Vec3d(1.6, 1.6, 2.4), voxel_m);
  const safety::CollisionChecker checker(cfg.timing, cfg.people, voxel_m);
  const safety::ZoneStencil stencil(checker.radius());
  BitGrid start(g), later(g), zone(g);
  people::ComponentBuffers cb;
  std::vector<people::Component> comps;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  sim::BodyPose pose;
  std::vector<Vec3i> start_voxels;
  constexpr int kSamples = 8;
  for (int c = 0; c < cases; ++c) {
    const auto action = sim::Action(std::uniform_int_distribution<int>(0, int(sim::kActionNames.size()) - 1)(rng));
    const double height = 1.5 + 0.45 * u(rng);
    sim::PersonScript script;
    script.height_m = height;
    const double yaw = 2 * M_PI * u(rng);
    const Vec2d dir(std::cos(yaw), std::sin(yaw));
    // Walk/run move through the grid centre at up to v_max; other actions stay in place.
    const bool moves = action == sim::Action::walk || action == sim::Action::run;
    const double speed = moves ? v_max * (u(rng) < 0.3 ? 1.0 : u(rng)) : 0.0;
    script.start_m = moves ? Vec2d(-dir * speed * 5.0) : Vec2d(0, 0);
    script.start_yaw_rad = yaw;
    sim::ScriptSegment seg;
    seg.action = action;
    if (moves) {
      seg.path_m = {Vec2d(dir * speed * 5.0 + dir * 0.01)};
      seg.speed_m_s = std::max(speed, 0.05);
    } else {
      seg.duration_s = 20.0;
      seg.facing = sim::FacingMode::fixed;
      seg.facing_yaw_rad = yaw;
    }
    script.segments = {seg};
    const sim::PersonTimeline timeline(script);
    const double t = moves ? 4.5 + u(rng) : 10.0 * u(rng);
    sim::PersonState s0 = timeline.at(t);
    if (!s0.present) continue;
    start.clear();
    sim::pose_body(sim::HumanDims(height), s0, pose);
    sim::voxelize_body(pose, start);
    people::find_components(start, start, 26, 1, cb, comps);
    zone.clear();
    safety::materialize_safety_zone(cb, -1, stencil, zone);
    start_voxels.clear();
    start.for_each_set([&](int x, int y, int z) { start_voxels.emplace_back(x, y, z); });
    bool escaped = false;
    SafetyZoneRow& act = by_action[size_t(action)];
    for (int k = 1; k <= kSamples; ++k) {
      const sim::PersonState s1 = timeline.at(t + horizon * k / kSamples);
      if (!s1.present) continue;
      later.clear();
      sim::pose_body(sim::HumanDims(height), s1, pose);
      sim::voxelize_body(pose, later);
      ++row.checks;
      ++act.checks;
      later.and_not(zone);
      if (!later.any()) continue;
      escaped = true;
      later.for_each_set([&](int x, int y, int z) {
        ++row.escapes;
        ++act.escapes;
        int64_t best = INT64_MAX;
        for (const Vec3i& v : start_voxels)
          best = std::min<int64_t>(best, safety::cube_gap2(x - v.x(), y - v.y(), z - v.z()));
        const double beyond = std::sqrt(double(best)) * voxel_m - checker.safety_radius_m();
        row.max_escape_m = std::max(row.max_escape_m, beyond);
        act.max_escape_m = std::max(act.max_escape_m, beyond);
      });
    }
    row.escaping_cases += escaped;
    act.escaping_cases += escaped;
    ++row.cases;
    ++act.cases;
  }
  row.seconds = seconds_since(t0);
  return row;
}

}  // namespace

ZonesEvalResult run_zones_eval(const ZonesEvalOptions& o) {
  ZonesEvalResult r;
  WorkcellConfig cfg = testbed_workcell();
  if (o.intrusion_allowance_m >= 0) cfg.people.intrusion_allowance_m = o.intrusion_allowance_m;
  r.horizon_s = cfg.timing.danger_horizon_s();
  r.voxel_size_m = o.voxel_size_m;
  r.max_speed_m_s = cfg.people.max_speed_m_s;
  r.safety_radius_m = safety::safety_radius_m(cfg.people, cfg.timing);
  const int64_t danger_cases = o.danger_cases > 0 ? o.danger_cases : o.quick ? 320 : 100000;
  r.danger = danger_zone_rows(o, r.horizon_s, danger_cases);
  const int points = o.safety_point_cases > 0 ? o.safety_point_cases : o.quick ? 300 : 100000;
  const int human = o.safety_human_cases > 0 ? o.safety_human_cases : o.quick ? 40 : 2000;
  r.safety.push_back(safety_points(cfg, o.voxel_size_m, points, o.seed * 31 + 1));
  r.safety.push_back(safety_human(cfg, o.voxel_size_m, human, o.seed * 31 + 2, r.human_by_action));
  return r;
}

}  // namespace cellguard::eval
