#pragma once
// Posed voxel occupancy: which fused-grid voxels the robot occupies at pose q.
#include <span>

#include "core/bit_grid.hpp"
#include "robot/kinematics.hpp"

namespace cellguard {

// Runs forward_kinematics, then marks (after clearing `out`) every fused voxel that
// intersects the ball of radius point_radius_m() around a posed cloud point of a link
// or an attached tool. Conservative: every point of the real surface at q lies in an
// occupied voxel. `out` must have the model's fused grid geometry. Allocation-free.
void posed_occupancy(const RobotModel& model, std::span<const double> q, RobotData& data,
                     BitGrid& out);
// Same without clearing and without FK (uses data.T_world_link as it is).
void add_posed_occupancy(const RobotModel& model, const RobotData& data, BitGrid& out);

// Reference twin: per point, tests the 3x3x3 voxels around it with an exact ball-box test.
void reference_posed_occupancy(const RobotModel& model, std::span<const double> q,
                               RobotData& data, BitGrid& out);

}  // namespace cellguard
