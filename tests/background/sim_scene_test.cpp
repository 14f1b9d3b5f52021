// Simulated-scene tests on the default scenario (simulator -> fusion -> classify -> robot
// posing -> background stage), the "Done when" list.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <filesystem>

#include "background/shadow_tracker.hpp"
#include "background/sim_pipeline.hpp"
#include "background/test_helpers.hpp"
#include "core/config_error.hpp"

namespace cellguard::background {
namespace {

using testing::SimPipeline;

sim::Scenario scenario_without_people() {
  sim::Scenario s = sim::default_scenario();
  s.people.clear();
  return s;
}

Vec3i voxel(const WorkcellConfig& cfg, double x, double y, double z) { return cfg.grid().voxel_of(Vec3d(x, y, z)); }

TEST(SimScene, DISABLED_Explore) {
  std::fprintf(stderr, "A\n");
  sim::Scenario sc = scenario_without_people();
  std::fprintf(stderr, "B\n");
  SimPipeline p(std::move(sc));
  std::fprintf(stderr, "C\n");
  const auto t0 = std::chrono::steady_clock::now();
  const BackgroundModel model = p.learn(p.cfg.background.learn_frames);
  const auto t1 = std::chrono::steady_clock::now();
  std::printf("learn %.1f ms, static %ld inacc %ld\n", std::chrono::duration<double, std::milli>(t1 - t0).count(),
              long(model.static_occupied().count()), long(model.inaccessible_unknown().count()));
  RobotRemovalMask removal(p.cfg);
  ShadowTracker tracker(p.cfg);
  Foreground fg(p.cfg.grid());
  BitGrid mask(p.cfg.grid()), near(p.cfg.grid());
  BallDilator near_dilator(p.cfg.grid(), 0.5);
  double last_t = p.time_s();
  int64_t largest_near = 0, largest_near_untracked = 0, largest_all = 0;
  for (int c = 0; c < 200 && p.step(); ++c) {
    removal.build(p.robots_posed, mask);
    tracker.update(model, p.occupied, p.free, p.unknown, mask, p.time_s() - last_t, fg);
    last_t = p.time_s();
    near_dilator.apply(p.robots_posed, near);
    BitGrid a(fg.all), b(tracker.untracked().all);
    a &= near;
    b &= near;
    const int64_t la = testing::largest_component(a), lb = testing::largest_component(b);
    largest_near = std::max(largest_near, la);
    largest_near_untracked = std::max(largest_near_untracked, lb);
    largest_all = std::max(largest_all, testing::largest_component(fg.all));
    if (c % 20 == 0)
      std::printf("cycle %d t %.2f occ %ld unk %ld fg obs %ld unobs %ld P %ld near tracked %ld untracked %ld pruned %ld\n",
                  c, p.time_s(), long(p.occupied.count()), long(p.unknown.count()), long(fg.observed.count()),
                  long(fg.unobserved.count()), long(tracker.possible_people().count()), long(la), long(lb),
                  long(tracker.last_pruned_voxels()));
  }
  const auto t2 = std::chrono::steady_clock::now();
  std::printf("run %.1f ms; largest near robot tracked %ld untracked %ld, largest overall %ld\n",
              std::chrono::duration<double, std::milli>(t2 - t1).count(), long(largest_near),
              long(largest_near_untracked), long(largest_all));
}

}  // namespace
}  // namespace cellguard::background
