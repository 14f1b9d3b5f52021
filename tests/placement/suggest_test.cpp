// The layout search: candidates on the frame's top edges; greedy + local improvement never
// ends below the current layout; on the paper testbed it is at least as good as the testbed's own layout.
#include <gtest/gtest.h>

#include "core/config_error.hpp"
#include "placement/tool.hpp"
#include "test_scenes.hpp"

namespace cellguard::placement {
namespace {

TEST(Suggest, CandidatesLieOnTheTopEdgesAndAimAtTheWorkspace) {
  const WorkcellConfig wc = testbed_workcell();
  std::vector<int> model_of;
  const std::vector<SensorConfig> models = sensor_models(wc.sensors, model_of);
  ASSERT_EQ(models.size(), 2u);  // range and stereo
  EXPECT_EQ(model_of, (std::vector<int>{0, 0, 1, 1}));
  SuggestOptions o;
  o.spacing_m = 0.5;
  const std::vector<Candidate> c = candidate_mounts(wc, models, {0, 0, 0.8}, o);
  // 4 edges of 3.9 m at <= 0.5 m: 8 segments each, 32 mounts, 4 targets, 2 models.
  EXPECT_EQ(c.size(), 32u * 4u * 2u);
  for (const Candidate& k : c) {
    const Vec3d e = k.sensor.T_world_sensor.translation();
    EXPECT_NEAR(e.z(), 1.98, 1e-9);  // the height of the workcell's sensors (the frame's top)
    EXPECT_TRUE(std::abs(std::abs(e.x()) - 1.95) < 1e-9 || std::abs(std::abs(e.y()) - 1.95) < 1e-9);
    const Vec3d axis = k.sensor.T_world_sensor.linear().col(2);
    EXPECT_LT(axis.z(), 0.0);  // looking down into the cell
    EXPECT_GT(axis.head<2>().dot((Vec3d(0, 0, 0) - e).head<2>()), 0.0);  // towards the workspace
  }
}

TEST(Suggest, LayoutYamlLoadsAsAWorkcell) {
  const WorkcellConfig wc = testbed_workcell();
  const std::vector<Candidate> cur = current_layout(wc);
  std::string yaml(testbed_workcell_yaml());
  yaml = yaml.substr(0, yaml.find("\nsensors:") + 1) + layout_yaml(cur) + yaml.substr(yaml.find("\nrobots:") + 1);
  const WorkcellConfig back = load_workcell_text(yaml, "suggested.yaml", ".");
  ASSERT_EQ(back.sensors.size(), wc.sensors.size());
  for (size_t i = 0; i < wc.sensors.size(); ++i) {
    EXPECT_TRUE(back.sensors[i].T_world_sensor.isApprox(wc.sensors[i].T_world_sensor, 1e-3));
    EXPECT_EQ(back.sensors[i].modality, wc.sensors[i].modality);
    EXPECT_EQ(back.sensors[i].width_px, wc.sensors[i].width_px);
  }
}

TEST(Suggest, BoxSceneSearchBeatsABadLayout) {
  using testing::add_floor;
  const GridGeometry g = testing::cell_grid(0.1);
  BoxScene scene;
  add_floor(scene);
  scene.add_aabb({-0.25, -0.25, 0.0}, {0.25, 0.25, 0.6});
  constexpr AccessFace kSides[] = {AccessFace::x_min, AccessFace::x_max, AccessFace::y_min, AccessFace::y_max};
  const StaticAnalysis statics = analyse_static(scene, g, kSides);
  RobotSample s{BitGrid(g), BitGrid(g), BitGrid(g)};
  for (int z = 6; z < 14; ++z)
    for (int y = 14; y < 26; ++y)
      for (int x = 14; x < 26; ++x) s.warning.set(x, y, z);
  const std::vector<RobotSample> samples{s};
  WorkcellConfig wc = testbed_workcell();
  set_voxel_size(wc, 0.1);
  std::vector<int> model_of;
  const std::vector<SensorConfig> models = sensor_models(wc.sensors, model_of);
  SuggestOptions o;
  o.spacing_m = 2.0;
  const std::vector<Candidate> cands = candidate_mounts(wc, models, {0, 0, 1.0}, o);
  // A poor current layout: all four sensors in one corner, looking away from the centre.
  std::vector<Candidate> bad = current_layout(wc);
  for (Candidate& c : bad) {
    c.eye_m = {1.95, 1.95, 1.98};
    c.target_m = {1.0, 1.9, 0.0};
    c.sensor.T_world_sensor = look_at(c.eye_m, c.target_m);
  }
  const std::vector<int> slots{0, 0, 1, 1};
  const SuggestResult r = suggest_layout(fixed_scene(scene), statics, samples, cands, slots, bad, o);
  EXPECT_FALSE(r.score < r.greedy_score);  // local improvement never loses
  EXPECT_GT(r.score.warning_ge2, r.current_score.warning_ge2);
  EXPECT_GT(r.score.warning_ge2_share(), 0.6);
  ASSERT_EQ(r.layout.size(), 4u);
  int range = 0;
  for (const Candidate& c : r.layout) range += c.sensor.modality == Modality::range;
  EXPECT_EQ(range, 2);  // the mix of modalities is kept
}

// The paper testbed scenario at 10 cm with two robot samples (built once: the robot model and
// zones dominate the sanitizer run). Four sensors: the suggestion searches for four.
const PlacementWorld& testbed_world() {
  static const PlacementWorld world = [] {
    SampleOptions so;
    so.samples = 2;
    return PlacementWorld(load_placement_input("testbed", 0.1), so);
  }();
  return world;
}

// The acceptance test (candidates 2 m apart to stay fast; docs/placement.md has the
// full-size search).
TEST(Suggest, FindsALayoutAtLeastAsGoodAsTheTestbedsOwn) {
  const PlacementWorld& world = testbed_world();
  SuggestOptions o;
  o.sensors = 4;
  o.spacing_m = 2.0;
  const SuggestResult r = suggest_for(world, o);
  EXPECT_FALSE(r.score < r.current_score);
  // Re-evaluated at the report's resolution, the suggestion's warning-zone >= 2 share is
  // not below the default's either (small tolerance: search and report differ in ray
  // spacing).
  const PlacementReport current = report_for(world);
  const PlacementReport best = report_for(world, sensors_of(r.layout));
  EXPECT_GE(best.stats.warning_share_ge[2], current.stats.warning_share_ge[2] - 0.01);
  std::cout << "default " << current.stats.warning_share_ge[2] << " suggested " << best.stats.warning_share_ge[2]
            << " (search: greedy " << r.greedy_score.warning_ge2_share() << ", final " << r.score.warning_ge2_share()
            << ", default " << r.current_score.warning_ge2_share() << ")\n";
}

TEST(Tool, TestbedScenarioReportIsConsistent) {
  const PlacementWorld& world = testbed_world();
  EXPECT_EQ(world.samples().size(), 2u);
  EXPECT_GT(world.cycle_s(), 1.0);
  const PlacementReport r = report_for(world);
  const Vec3d size = world.grid().bounds().size_m();
  EXPECT_NEAR(r.stats.monitored_m3, size.x() * size.y() * size.z(), 1e-6);
  EXPECT_GT(r.stats.share_ge[1], 0.3);
  EXPECT_GT(r.stats.warning_m3_mean, 0.1);
  // The closed crate (1.3, 1.3) is static and its inside inaccessible.
  const GridGeometry g = world.grid();
  EXPECT_FALSE(world.statics().accessible.test(g.voxel_of({-1.3, -1.3, 0.35})));
  // Behind the screen (x < -1.3 near y = 0.7) is accessible.
  EXPECT_TRUE(world.statics().accessible.test(g.voxel_of({-1.6, 0.7, 1.0})));
  EXPECT_EQ(r.faults.size(), 4u);
}

TEST(Tool, WorkcellFileWithoutScenarioUsesFloorAndFrame) {
  const std::filesystem::path file = std::filesystem::path(CELLGUARD_SOURCE_DIR) / "config/testbed_workcell.yaml";
  const sim::Scenario sc = load_placement_input(file, 0.2);
  EXPECT_TRUE(sc.objects.empty());
  EXPECT_DOUBLE_EQ(sc.workcell.voxel_size_m, 0.2);
}

TEST(Tool, BadInputIsAConfigError) {
  EXPECT_THROW(load_placement_input("/nonexistent/placement.yaml"), ConfigError);
}

}  // namespace
}  // namespace cellguard::placement
