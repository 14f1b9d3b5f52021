#pragma once
// Robot occupancy the background stage needs from the robot module, split by whether a
// joint moves the link. Background learning excludes the moving links (dilated) and keeps
// the fixed base links as static walls (background_model.hpp).
#include <span>

#include "core/bit_grid.hpp"
#include "robot/kinematics.hpp"

namespace cellguard::background {

// ORs into `fixed` the posed occupancy of the links no joint moves (the root link and
// what fixed joints merged into it, with their attached tools) and into `moving` that of
// every other link and tool, at pose q. Same voxelization as posed_occupancy(); leaves
// data.T_world_link at the pose q. Allocation-free.
void add_fixed_and_moving_occupancy(const RobotModel& model, std::span<const double> q, RobotData& data,
                                    BitGrid& fixed, BitGrid& moving);

}  // namespace cellguard::background
