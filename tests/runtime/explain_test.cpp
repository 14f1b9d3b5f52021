// The hiding path of --explain (runtime/explain.hpp) on hand-made foregrounds.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "runtime/explain.hpp"
#include "runtime/run.hpp"
#include "sim/scenario.hpp"
#include "sim/simulator.hpp"

namespace cellguard::runtime {
namespace {

const GridGeometry kGrid(Vec3d::Zero(), Vec3d(2.0, 1.0, 1.0), 0.1);  // 20 x 10 x 10

// An L-shaped corridor of foreground at z = 5: along y = 2 from the x_max face to x = 4,
// then along x = 4 down to the pocket at y = 7.
BitGrid corridor(bool broken = false) {
  BitGrid fg(kGrid);
  for (int x = 4; x < 20; ++x)
    if (!(broken && x == 12)) fg.set(x, 2, 5);
  for (int y = 2; y <= 7; ++y) fg.set(4, y, 5);
  return fg;
}

TEST(HidingPath, FollowsTheForegroundToTheAccessFace) {
  const std::vector<AccessFace> faces{AccessFace::x_max};
  const HidingPath h = hiding_path(corridor(), faces, kGrid.center_of(Vec3i(4, 7, 5)));
  ASSERT_TRUE(h.found);
  EXPECT_EQ(h.face, AccessFace::x_max);
  EXPECT_NEAR(h.entry_m.x(), 1.95, 1e-9);
  EXPECT_NEAR(h.entry_m.y(), 0.25, 1e-9);
  // 26-connected shortest path: the corner is cut by one diagonal step.
  EXPECT_EQ(h.voxels, 15 + 1 + 4);  // x = 19..5, the diagonal to (4, 3), then y = 4..7
  EXPECT_NEAR(h.length_m, 0.1 * (19 - 1) + 0.1 * std::sqrt(2.0), 1e-9);
  ASSERT_GE(h.waypoints_m.size(), 2u);
  EXPECT_EQ(h.waypoints_m.front(), h.entry_m);
  EXPECT_EQ(h.waypoints_m.back(), kGrid.center_of(Vec3i(4, 7, 5)));
  const BitGrid fg = corridor();
  for (const Vec3d& p : h.waypoints_m) EXPECT_TRUE(fg.test(kGrid.voxel_of(p)));
}

TEST(HidingPath, NoPathWhenTheCorridorIsSeenFreeOrTheFaceIsNotAnAccessFace) {
  const Vec3d pocket = kGrid.center_of(Vec3i(4, 7, 5));
  EXPECT_FALSE(hiding_path(corridor(true), std::vector<AccessFace>{AccessFace::x_max}, pocket).found);
  EXPECT_FALSE(hiding_path(corridor(), std::vector<AccessFace>{AccessFace::x_min, AccessFace::y_max}, pocket).found);
  EXPECT_FALSE(hiding_path(corridor(), std::vector<AccessFace>{}, pocket).found);
  // A contact on the face itself is its own way in.
  const HidingPath on_face = hiding_path(corridor(), std::vector<AccessFace>{AccessFace::x_max},
                                         kGrid.center_of(Vec3i(19, 2, 5)));
  ASSERT_TRUE(on_face.found);
  EXPECT_EQ(on_face.voxels, 1);
  EXPECT_DOUBLE_EQ(on_face.length_m, 0.0);
}


// cellguard run --explain end to end: the testbed cell (held by hidden space from the start,
// docs/placement.md) at quarter resolution and 10 cm voxels, nobody inside. Each explain event
// names the robot and either a path from an access face (its entry on that face's layer) or
// none; while none is found, the explanation is retried once a second, not every cycle.
TEST(Explain, TheDefaultCellsHoldIsExplainedOnceAndRetriedOnceASecond) {
  sim::Scenario sc = sim::testbed_scenario();
  for (auto& s : sc.workcell.sensors) {
    s.width_px /= 4, s.height_px /= 4;
    s.intrinsics.fx /= 4, s.intrinsics.fy /= 4;
    s.intrinsics.cx = (s.intrinsics.cx + 0.5) / 4 - 0.5, s.intrinsics.cy = (s.intrinsics.cy + 0.5) / 4 - 0.5;
  }
  set_voxel_size(sc.workcell, 0.10);
  sc.workcell.timing.cycle_deadline_s = 60.0;
  sc.workcell.background.learn_frames = 3;
  sc.people.clear();
  sc.duration_s = 3.0;
  Pipeline pipeline(sc.workcell);
  sim::Simulator sim(sc);
  RunOptions o;
  o.out_dir = std::filesystem::temp_directory_path() / ("cg_explain_" + std::to_string(::getpid()));
  std::filesystem::remove_all(o.out_dir);
  o.quiet = true;
  o.pictures = false;
  o.explain = true;
  run_safety(pipeline, sim, &sim, nullptr, o);
  std::ifstream ev(o.out_dir / "events.jsonl");
  std::vector<nlohmann::json> explains;
  for (std::string line; std::getline(ev, line);) {
    const auto e = nlohmann::json::parse(line);
    if (e["type"] == "explain") explains.push_back(e);
  }
  ASSERT_FALSE(explains.empty());
  const int period_cycles = int(std::lround(1.0 / sc.workcell.timing.sensor_period_s));
  for (size_t i = 0; i < explains.size(); ++i) {
    const auto& e = explains[i];
    EXPECT_EQ(e["robot"], "ur10e");
    if (e["found"].get<bool>()) {
      EXPECT_GT(e["length_m"].get<double>(), -1e-9);
      EXPECT_GE(e["voxels"].get<int>(), 1);
      EXPECT_GE(e["waypoints_m"].size(), 1u);
      const double x = e["entry_m"][0].get<double>(), y = e["entry_m"][1].get<double>();
      EXPECT_TRUE(std::abs(std::abs(x) - 1.95) < 1e-6 || std::abs(std::abs(y) - 1.95) < 1e-6) << e.dump();
      EXPECT_EQ(i + 1, explains.size()) << "a found path is not explained again in the same episode";
    }
    if (i > 0) {
      EXPECT_GE(e["cycle"].get<int>() - explains[i - 1]["cycle"].get<int>(), period_cycles);
    }
  }
  std::filesystem::remove_all(o.out_dir);
}

}  // namespace
}  // namespace cellguard::runtime
