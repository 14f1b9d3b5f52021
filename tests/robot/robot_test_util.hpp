#pragma once
// Shared helpers of the robot tests: the six real robots, a workcell-sized grid, and a
// temporary folder for bad URDFs.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <string>

#include "robot/robot_model.hpp"

namespace cellguard::test {

inline std::filesystem::path robots_dir() { return std::filesystem::path(CELLGUARD_SHARED_DIR) / "data" / "robots"; }

inline const std::vector<std::string>& robot_names() {
  static const std::vector<std::string> names = {"ur5", "ur10", "ur5e", "ur10e", "franka_panda", "abb_irb2400"};
  return names;
}

// A 4 m x 4 m x 2.4 m cell around a robot based at (0, 0, 0.2).
inline GridGeometry test_grid(double voxel_m = 0.05) {
  return GridGeometry({-2.0, -2.0, -0.2}, {2.0, 2.0, 2.2}, voxel_m);
}

inline RobotConfig test_config(const std::string& name) {
  RobotConfig c = robot_config_for(robots_dir() / name / "robot.urdf", 6.0, name);
  c.T_world_base = pose_from_xyz_rpy({0.0, 0.0, 0.2}, {0.0, 0.0, 0.3});
  return c;
}

// Models are expensive to build: share one per (robot, voxel size) across tests.
inline const RobotModel& cached_model(const std::string& name, double voxel_m = 0.05) {
  static std::map<std::pair<std::string, double>, RobotModel> cache;
  auto key = std::make_pair(name, voxel_m);
  auto it = cache.find(key);
  if (it == cache.end()) it = cache.emplace(key, RobotModel::load(test_config(name), test_grid(voxel_m))).first;
  return it->second;
}

// A random configuration within the limits (continuous joints within +-pi).
inline std::vector<double> random_q(const RobotModel& m, std::mt19937& rng) {
  std::vector<double> q(size_t(m.dof()));
  for (int d = 0; d < m.dof(); ++d) {
    const Joint& j = m.joints()[size_t(m.dof_joints()[size_t(d)])];
    const double lo = j.bounded() ? j.lower : -M_PI, hi = j.bounded() ? j.upper : M_PI;
    q[size_t(d)] = std::uniform_real_distribution<double>(lo, hi)(rng);
  }
  return q;
}

struct TempDir {
  std::filesystem::path path;
  TempDir() {
    path = std::filesystem::temp_directory_path() / ("cellguard_robot_" + std::to_string(std::random_device{}()));
    std::filesystem::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
  std::filesystem::path write(const std::string& name, const std::string& text) const {
    std::ofstream(path / name) << text;
    return path / name;
  }
};

}  // namespace cellguard::test
