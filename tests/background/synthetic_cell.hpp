#pragma once
// A synthetic workcell on the default 5 cm grid (80 x 80 x 40), written directly as the
// classified grids fusion would produce: a floor, a closed box, a screen near the x_max
// side (unseen space behind it), a closed pedestal carrying a "robot" (a column and an
// arm that swings about the column; the space just under the arm is its shadow), and
// optional people as boxes. Lets the grid algorithms be tested without sim/fusion/robot.
#include <cmath>
#include <vector>

#include "background/test_helpers.hpp"
#include "core/workcell_config.hpp"

namespace cellguard::background::testing {

struct Person {
  Vec3i lo, hi;         // voxel box
  bool hidden = false;  // invisible to every sensor: unknown, not occupied
};

struct ArmPose {
  double yaw_rad = 0.0;  // direction of the arm in the xy plane
  bool raised = false;   // arm pointing up (no shadow)
};

struct CellFrame {
  explicit CellFrame(const GridGeometry& g) : occupied(g), free(g), unknown(g), robot(g) {}
  BitGrid occupied, free, unknown, robot;  // robot: the robot's posed (solid) occupancy
};

class SyntheticCell {
 public:
  static constexpr int kShadowDepth = 3;  // voxels of unseen space below the arm

  explicit SyntheticCell(const WorkcellConfig& cfg) : g_(cfg.grid()) {}
  const GridGeometry& geometry() const { return g_; }

  static Vec3i box_lo() { return {10, 10, 0}; }
  static Vec3i box_hi() { return {20, 20, 8}; }
  static Vec3i behind_screen_lo() { return {61, 5, 1}; }
  static Vec3i behind_screen_hi() { return {70, 30, 30}; }

  BitGrid robot(const ArmPose& pose) const {
    BitGrid r = robot_moving(pose);
    r |= robot_fixed();
    return r;
  }
  // The column is the robot's fixed base; the arm is its moving link.
  BitGrid robot_fixed() const {
    BitGrid r(g_);
    set_box(r, {38, 38, 12}, {42, 42, 24});
    return r;
  }
  BitGrid robot_moving(const ArmPose& pose) const {
    BitGrid r(g_);
    if (pose.raised) {
      set_box(r, {39, 39, 25}, {41, 41, 36});
      return r;
    }
    for (int i = 0; i <= 14; ++i) arm_cross_section(r, pose, i, 0, 2);
    return r;
  }
  BitGrid shadow(const ArmPose& pose) const {
    BitGrid s(g_);
    if (pose.raised) return s;
    for (int i = 3; i <= 14; ++i) arm_cross_section(s, pose, i, -kShadowDepth, -1);
    return s;
  }

  CellFrame frame(const ArmPose& pose, const std::vector<Person>& people = {}) const {
    CellFrame f(g_);
    BitGrid& occ = f.occupied;
    set_box(occ, {0, 0, 0}, {g_.nx() - 1, g_.ny() - 1, 0});  // floor
    set_shell(occ, box_lo(), box_hi());
    set_box(occ, {60, 5, 0}, {60, 30, 30});  // screen
    set_shell(occ, {36, 36, 0}, {44, 44, 11});  // pedestal
    f.robot = robot(pose);
    BitGrid robot_inside(g_);
    erode_into(f.robot, robot_inside);
    occ |= f.robot;
    occ.and_not(robot_inside);

    BitGrid& unk = f.unknown;
    set_box(unk, box_lo() + Vec3i::Ones(), box_hi() - Vec3i::Ones());
    set_box(unk, {37, 37, 1}, {43, 43, 10});
    set_box(unk, behind_screen_lo(), behind_screen_hi());
    unk |= robot_inside;
    unk |= shadow(pose);
    for (const Person& p : people) {
      BitGrid body(g_);
      set_box(body, p.lo, p.hi);
      if (p.hidden) {
        unk |= body;
      } else {
        BitGrid inside(g_);
        erode_into(body, inside);
        body.and_not(inside);
        occ |= body;
        unk |= inside;
      }
    }
    unk.and_not(occ);
    f.free.fill_all();
    f.free.and_not(occ);
    f.free.and_not(unk);
    return f;
  }

 private:
  // Voxels of a 3 x 3 square cross-section of the arm at distance i along it, z from
  // 22 + dz0 to 22 + dz1 + 2 relative to the arm's bottom.
  void arm_cross_section(BitGrid& b, const ArmPose& pose, int i, int dz0, int dz1) const {
    const double cx = 40 + (2 + i) * std::cos(pose.yaw_rad), cy = 40 + (2 + i) * std::sin(pose.yaw_rad);
    for (int dz = dz0; dz <= dz1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx)
          b.set_if_inside(Vec3i(int(std::lround(cx)) + dx, int(std::lround(cy)) + dy, 22 + dz));
  }
  // Voxels of `solid` whose 6 neighbours are all in `solid` (the part sensors cannot see).
  void erode_into(const BitGrid& solid, BitGrid& out) const {
    solid.for_each_set([&](int x, int y, int z) {
      static const int d[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
      for (const auto& s : d) {
        const Vec3i n(x + s[0], y + s[1], z + s[2]);
        if (!g_.contains(n) || !solid.test(n)) return;
      }
      out.set(x, y, z);
    });
  }
  GridGeometry g_;
};

}  // namespace cellguard::background::testing
