#include "background/robot_occupancy.hpp"

#include "robot/occupancy.hpp"

namespace cellguard::background {

namespace {
// A pose that puts every point of a link far outside any workcell grid, so that
// add_posed_occupancy() draws nothing for it (it clips to the grid).
Pose3d far_away() {
  Pose3d T = Pose3d::Identity();
  T.translation() = Vec3d(1e6, 1e6, 1e6);
  return T;
}
}  // namespace

void add_fixed_and_moving_occupancy(const RobotModel& model, std::span<const double> q, RobotData& data,
                                    BitGrid& fixed, BitGrid& moving) {
  const auto& links = model.links();
  const auto is_fixed = [&](size_t l) { return links[l].joint < 0; };
  for (int pass = 0; pass < 2; ++pass) {
    const bool want_fixed = pass == 0;
    forward_kinematics(model, q, data);
    for (size_t l = 0; l < links.size(); ++l)
      if (is_fixed(l) != want_fixed) data.T_world_link[l] = far_away();
    add_posed_occupancy(model, data, want_fixed ? fixed : moving);
  }
  forward_kinematics(model, q, data);
}

}  // namespace cellguard::background
