#include "background/background_model.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "background/dilation.hpp"
#include "background/synthetic_cell.hpp"
#include "core/config_error.hpp"

namespace cellguard::background {
namespace {

using testing::ArmPose;
using testing::SyntheticCell;

BackgroundModel learn(const WorkcellConfig& cfg, const SyntheticCell& cell, const ArmPose& pose, int frames = 10) {
  BackgroundLearner learner(cfg);
  const auto f = cell.frame(pose);
  for (int i = 0; i < frames; ++i) learner.add_frame(f.occupied, f.free);
  return learner.finish(cell.robot_moving(pose), cell.robot_fixed());
}

TEST(BackgroundModel, ClosedBoxInsideIsBackgroundScreenShadowIsNot) {
  const WorkcellConfig cfg = testbed_workcell();
  SyntheticCell cell(cfg);
  const BackgroundModel m = learn(cfg, cell, ArmPose{});
  EXPECT_EQ(m.learned_frames(), 10);
  EXPECT_TRUE(m.inaccessible_unknown().test(15, 15, 4));   // inside the closed box
  EXPECT_TRUE(m.background().test(15, 15, 4));
  EXPECT_TRUE(m.background().test(40, 40, 5));              // inside the closed pedestal
  EXPECT_TRUE(m.static_occupied().test(10, 15, 4));         // the box wall
  EXPECT_FALSE(m.background().test(65, 20, 10));            // behind the screen: accessible
  EXPECT_FALSE(m.background().test(30, 30, 10));            // open space
  EXPECT_TRUE(m.static_occupied().test(60, 20, 10));        // the screen
}

TEST(BackgroundModel, MovingLinksAndTheirMarginAreNeverBackground) {
  const WorkcellConfig cfg = testbed_workcell();
  SyntheticCell cell(cfg);
  const ArmPose pose{};
  const BackgroundModel m = learn(cfg, cell, pose);
  BitGrid zone(cfg.grid());
  dilate_ball_reference(cell.robot_moving(pose), cfg.background.robot_exclusion_margin_m, zone);
  EXPECT_GT(zone.count(), cell.robot_moving(pose).count());
  EXPECT_FALSE(m.background().intersects(zone));
  // The fixed base and the pedestal it stands on are static background.
  EXPECT_TRUE(m.static_occupied().test(40, 40, 11));
  EXPECT_TRUE(m.static_occupied().test(38, 40, 14));
  EXPECT_TRUE(m.background().test(40, 40, 5));
}

TEST(BackgroundModel, WholeRobotAsMovingIsConservative) {
  const WorkcellConfig cfg = testbed_workcell();
  SyntheticCell cell(cfg);
  BackgroundLearner learner(cfg);
  const auto f = cell.frame(ArmPose{});
  for (int i = 0; i < 3; ++i) learner.add_frame(f.occupied, f.free);
  const BackgroundModel all_moving = learner.finish(f.robot);
  const BackgroundModel split = learner.finish(cell.robot_moving(ArmPose{}), cell.robot_fixed());
  BitGrid extra(all_moving.background());
  extra.and_not(split.background());
  EXPECT_FALSE(extra.any());  // never more background
  EXPECT_FALSE(all_moving.static_occupied().test(40, 40, 11));  // the pedestal top is excluded
}

TEST(BackgroundModel, OccupiedInHalfTheFramesIsStatic) {
  const WorkcellConfig cfg = testbed_workcell();
  const GridGeometry g = cfg.grid();
  BackgroundLearner learner(cfg, LearnOptions{0.5});
  BitGrid occ(g), free(g), none(g);
  free.fill_all();
  for (int i = 0; i < 10; ++i) {
    occ.clear();
    if (i < 5) occ.set(5, 5, 5);   // 5 of 10 frames
    if (i < 4) occ.set(7, 7, 7);   // 4 of 10 frames
    BitGrid f(free);
    f.and_not(occ);
    learner.add_frame(occ, f);
  }
  const BackgroundModel m = learner.finish(none);
  EXPECT_TRUE(m.static_occupied().test(5, 5, 5));
  EXPECT_FALSE(m.static_occupied().test(7, 7, 7));
  EXPECT_EQ(m.static_occupied().count(), 1);
  EXPECT_EQ(m.inaccessible_unknown().count(), 0);
}

// background.occupied_fraction (default 0.1): a voxel the empty cell showed occupied in one
// learning frame of ten is structure (surface noise), one never shown occupied is not.
TEST(BackgroundModel, OccupiedOnceInTenFramesIsStaticByDefault) {
  WorkcellConfig cfg = testbed_workcell();
  EXPECT_DOUBLE_EQ(cfg.background.occupied_fraction, 0.1);
  const GridGeometry g = cfg.grid();
  // Ten frames of an empty cell in which voxel (5, 5, 5) shows occupied once.
  auto learn_one_flicker = [&](const WorkcellConfig& c) {
    BackgroundLearner learner(c);
    BitGrid occ(g), free(g);
    for (int i = 0; i < 10; ++i) {
      occ.clear();
      if (i == 3) occ.set(5, 5, 5);
      free.fill_all();
      free.and_not(occ);
      learner.add_frame(occ, free);
    }
    return learner.finish(BitGrid(g));
  };
  const BackgroundModel m = learn_one_flicker(cfg);
  EXPECT_TRUE(m.static_occupied().test(5, 5, 5));
  EXPECT_EQ(m.static_occupied().count(), 1);
  cfg.background.occupied_fraction = 0.2;  // now two frames are needed
  EXPECT_EQ(learn_one_flicker(cfg).static_occupied().count(), 0);
}

// The surface shell: the 26-neighbours of static surfaces that are not background.
TEST(BackgroundModel, SurfaceShellIsTheNeighbourhoodOfStaticSurfaces) {
  const WorkcellConfig cfg = testbed_workcell();
  const GridGeometry g = cfg.grid();
  BitGrid st(g), inacc(g);
  st.set(10, 10, 10);
  inacc.set(11, 10, 10);
  const BackgroundModel m(st, inacc, cfg.access_faces, 0, 1, /*floor_layers=*/0);
  EXPECT_EQ(m.surface_shell().count(), 27 - 2);
  EXPECT_TRUE(m.surface_shell().test(9, 9, 9));
  EXPECT_TRUE(m.surface_shell().test(11, 11, 11));
  EXPECT_FALSE(m.surface_shell().test(11, 10, 10));  // background itself
  EXPECT_FALSE(m.surface_shell().test(12, 10, 10));  // next to inaccessible space only
  BackgroundModel absorbed = m;
  BitGrid more(g);
  more.set(30, 30, 30);
  absorbed.absorb(more);
  EXPECT_EQ(absorbed.surface_shell().count(), 2 * 26 - 1);
}

// The floor layers are background, whole; the layer above them is not. The shell leaves them out.
TEST(BackgroundModel, FloorLayersArePartOfTheBackground) {
  const WorkcellConfig cfg = testbed_workcell();
  const GridGeometry g = cfg.grid();
  BitGrid st(g), none(g);
  st.set(10, 10, 2);
  const BackgroundModel m(st, none, cfg.access_faces, 0, 1, /*floor_layers=*/2);
  EXPECT_EQ(m.floor_layers(), 2);
  EXPECT_EQ(m.background().count(), 2 * int64_t(g.nx()) * g.ny() + 1);
  for (int z = 0; z < 3; ++z)
    for (int y = 0; y < g.ny(); ++y)
      for (int x = 0; x < g.nx(); ++x)
        ASSERT_EQ(m.background().test(x, y, z), z < 2 || (x == 10 && y == 10)) << x << " " << y << " " << z;
  EXPECT_EQ(m.surface_shell().count(), 8 + 9);  // the ring around (10, 10, 2) and the layer above
  // The learner derives them from people.floor_clearance_m (0.1 m at 5 cm: two layers).
  BackgroundLearner learner(cfg);
  learner.add_frame(none, none);
  EXPECT_EQ(learner.finish(none).floor_layers(), 2);
}

// The floor's hit band is a wall for the accessibility analysis: a closed stand whose walls'
// bottom voxels the band leaves unknown is still closed (its inside is background).
TEST(BackgroundModel, FloorBandSealsAClosedStandWhoseBottomEdgeIsUnknown) {
  for (double clearance_m : {0.1, 0.0}) {
    WorkcellConfig cfg = testbed_workcell();
    cfg.people.floor_clearance_m = clearance_m;  // 0.1 m: two floor layers at 5 cm
    const GridGeometry g = cfg.grid();
    BitGrid occ(g), free(g), none(g), inside(g), upper(g);
    testing::set_shell(occ, {30, 30, 0}, {36, 36, 8});
    testing::set_box(inside, {31, 31, 1}, {35, 35, 7});
    testing::set_box(upper, {31, 31, 2}, {35, 35, 7});  // above the band
    free.fill_all();
    free.and_not(occ);
    free.and_not(inside);
    for (int z = 0; z < 2; ++z)  // the band: unknown, not a wall, 2 x 2 (narrower is sealed)
      for (int y = 33; y < 35; ++y) occ.reset(36, y, z);
    BackgroundLearner learner(cfg);
    for (int i = 0; i < 3; ++i) learner.add_frame(occ, free);
    const BackgroundModel m = learner.finish(none);
    if (clearance_m > 0)
      EXPECT_EQ(m.inaccessible_unknown().count_and(upper), upper.count());
    else
      EXPECT_EQ(m.inaccessible_unknown().count_and(inside), 0);
  }
}

TEST(BackgroundModel, AOneVoxelHoleInAFaceDoesNotOpenABoxButATwoByTwoHoleDoes) {
  const WorkcellConfig cfg = testbed_workcell();
  const GridGeometry g = cfg.grid();
  for (int width : {1, 2}) {
    for (int face = 0; face < 3; ++face) {  // a side face (x), a side face (y), the lid (z)
      BitGrid occ(g), free(g), none(g), inside(g);
      testing::set_shell(occ, {30, 30, 2}, {38, 38, 10});
      testing::set_box(inside, {31, 31, 3}, {37, 37, 9});
      for (int i = 0; i < width; ++i)  // width x width holes
        for (int j = 0; j < width; ++j) {
          if (face == 0) occ.reset(38, 33 + i, 5 + j);
          if (face == 1) occ.reset(33 + i, 38, 5 + j);
          if (face == 2) occ.reset(33 + i, 34 + j, 10);
        }
      free.fill_all();
      free.and_not(occ);
      free.and_not(inside);
      BackgroundLearner learner(cfg);
      for (int k = 0; k < 3; ++k) learner.add_frame(occ, free);
      const BackgroundModel m = learner.finish(none);
      if (width == 1)
        EXPECT_EQ(m.inaccessible_unknown().count_and(inside), inside.count()) << "face " << face;
      else
        EXPECT_EQ(m.inaccessible_unknown().count_and(inside), 0) << "face " << face;
    }
  }
}

TEST(BackgroundModel, FinishWithoutFramesThrows) {
  const WorkcellConfig cfg = testbed_workcell();
  BackgroundLearner learner(cfg);
  EXPECT_THROW(learner.finish(BitGrid(cfg.grid())), std::logic_error);
}

class BackgroundFile : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::path(CELLGUARD_BINARY_DIR) / "test_background_files";
    std::filesystem::create_directories(dir_);
  }
  std::filesystem::path dir_;
};

TEST_F(BackgroundFile, RoundTrips) {
  const WorkcellConfig cfg = testbed_workcell();
  SyntheticCell cell(cfg);
  const BackgroundModel m = learn(cfg, cell, ArmPose{});
  const auto file = dir_ / "roundtrip.cgbg";
  m.save(file);
  const BackgroundModel back = BackgroundModel::load(file, cfg);
  EXPECT_TRUE(back == m);
  EXPECT_EQ(back.background(), m.background());
  EXPECT_LT(std::filesystem::file_size(file), 200000u);  // 2 x 51,200 bytes of bits + header
}

std::string load_error(const std::filesystem::path& file, const WorkcellConfig& cfg) {
  try {
    BackgroundModel::load(file, cfg);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST_F(BackgroundFile, MismatchingConfigIsRefusedWithAClearMessage) {
  const WorkcellConfig cfg = testbed_workcell();
  SyntheticCell cell(cfg);
  const auto file = dir_ / "mismatch.cgbg";
  learn(cfg, cell, ArmPose{}).save(file);

  WorkcellConfig other = cfg;
  other.content_hash ^= 1;  // any edit of the workcell file changes its hash
  const std::string hash_msg = load_error(file, other);
  EXPECT_NE(hash_msg.find(file.string()), std::string::npos) << hash_msg;
  EXPECT_NE(hash_msg.find("workcell config hash mismatch"), std::string::npos) << hash_msg;

  WorkcellConfig finer = cfg;
  set_voxel_size(finer, 0.02);
  const std::string grid_msg = load_error(file, finer);
  EXPECT_NE(grid_msg.find("grid geometry mismatch"), std::string::npos) << grid_msg;
  EXPECT_NE(grid_msg.find("200x200x100"), std::string::npos) << grid_msg;
  EXPECT_NE(grid_msg.find("80x80x40"), std::string::npos) << grid_msg;

  WorkcellConfig faces = cfg;
  faces.access_faces.push_back(AccessFace::z_max);
  const std::string face_msg = load_error(file, faces);
  EXPECT_NE(face_msg.find("access faces mismatch"), std::string::npos) << face_msg;
  EXPECT_NE(face_msg.find("z_max"), std::string::npos) << face_msg;
}

TEST_F(BackgroundFile, BrokenFilesAreRefused) {
  const WorkcellConfig cfg = testbed_workcell();
  SyntheticCell cell(cfg);
  const auto good = dir_ / "good.cgbg";
  learn(cfg, cell, ArmPose{}).save(good);
  std::string bytes;
  {
    std::ifstream in(good, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  auto write = [&](const std::string& name, const std::string& content) {
    const auto p = dir_ / name;
    std::ofstream(p, std::ios::binary) << content;
    return p;
  };
  EXPECT_NE(load_error(dir_ / "missing.cgbg", cfg).find("cannot open"), std::string::npos);
  EXPECT_NE(load_error(write("magic.cgbg", "hello world, not a background"), cfg).find("not a cellguard background"),
            std::string::npos);
  std::string v2 = bytes;
  v2[8] = 2;
  EXPECT_NE(load_error(write("v2.cgbg", v2), cfg).find("unsupported version 2"), std::string::npos);
  EXPECT_NE(load_error(write("short.cgbg", bytes.substr(0, bytes.size() / 2)), cfg).find("truncated"),
            std::string::npos);
  std::string flipped = bytes;
  flipped[bytes.size() / 2] ^= 0x10;
  EXPECT_NE(load_error(write("flipped.cgbg", flipped), cfg).find("checksum"), std::string::npos);
}

}  // namespace
}  // namespace cellguard::background
