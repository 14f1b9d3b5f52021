#pragma once
// The world-axis box that holds a declared fixture at any yaw (config validation and the
// voxels a fixture seals both start from it).
#include "core/geometry.hpp"
#include "core/workcell_config.hpp"

namespace cellguard {

Aabb fixture_bounds_m(const FixtureConfig& fixture);

}  // namespace cellguard
