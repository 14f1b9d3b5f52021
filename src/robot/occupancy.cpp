#include "robot/occupancy.hpp"

#include <cmath>

namespace cellguard {
namespace {

// Slack for float rounding of posed points (float has ~2.4e-7 m resolution at 2 m).
constexpr double kEpsilon_m = 2e-5;

// Marks every voxel that meets the cube of half-width r around each posed point (the
// cube contains the ball of radius r). r < voxel / 2, so at most 2 voxels per axis.
void mark_points(const VoxelModel& vm, int count, const Pose3d& T_world_link, BitGrid& out) {
  const GridGeometry& g = out.geometry();
  const float inv = float(1.0 / g.voxel_size_m());
  const float r = float((vm.point_radius_m() + kEpsilon_m) / g.voxel_size_m());
  const Eigen::Matrix3f R = (T_world_link.linear() / g.voxel_size_m()).cast<float>();
  const Vec3f t = ((T_world_link.translation() - g.origin_m()) * (1.0 / g.voxel_size_m())).cast<float>();
  const int nx = g.nx(), ny = g.ny(), nz = g.nz();
  (void)inv;
  for (int i = 0; i < count; ++i) {
    const Vec3f f = R * vm.points_m[size_t(i)] + t;  // in voxel units
    const int x0 = std::max(int(std::floor(f.x() - r)), 0), x1 = std::min(int(std::floor(f.x() + r)), nx - 1);
    const int y0 = std::max(int(std::floor(f.y() - r)), 0), y1 = std::min(int(std::floor(f.y() + r)), ny - 1);
    const int z0 = std::max(int(std::floor(f.z() - r)), 0), z1 = std::min(int(std::floor(f.z() + r)), nz - 1);
    for (int z = z0; z <= z1; ++z)
      for (int y = y0; y <= y1; ++y)
        for (int x = x0; x <= x1; ++x) out.set(x, y, z);
  }
}

}  // namespace

void add_posed_occupancy(const RobotModel& model, const RobotData& data, BitGrid& out) {
  const auto& links = model.links();
  for (size_t k = 0; k < links.size(); ++k)
    mark_points(links[k].voxels, int(links[k].voxels.points_m.size()), data.T_world_link[k], out);
  const auto& tools = model.tools();
  for (size_t t = 0; t < tools.size(); ++t)
    if (data.tool_attached[t])
      mark_points(tools[t].voxels, int(tools[t].voxels.points_m.size()), data.T_world_link[size_t(tools[t].link)], out);
}

void posed_occupancy(const RobotModel& model, std::span<const double> q, RobotData& data, BitGrid& out) {
  forward_kinematics(model, q, data);
  out.clear();
  add_posed_occupancy(model, data, out);
}

namespace {

// Exact distance from a point to an axis-aligned box.
double box_distance(const Vec3d& p, const Vec3d& lo, const Vec3d& hi) {
  return (p.cwiseMax(lo).cwiseMin(hi) - p).norm();
}

void reference_mark(const VoxelModel& vm, const Pose3d& T, BitGrid& out) {
  const GridGeometry& g = out.geometry();
  const double r = vm.point_radius_m() + kEpsilon_m;
  for (const Vec3f& pl : vm.points_m) {
    const Vec3d p = T * pl.cast<double>();
    const Vec3i c = g.voxel_of(p);
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const Vec3i v = c + Vec3i(dx, dy, dz);
          if (!g.contains(v)) continue;
          const Vec3d lo = g.min_corner_of(v);
          if (box_distance(p, lo, lo + Vec3d::Constant(g.voxel_size_m())) <= r) out.set(v);
        }
  }
}

}  // namespace

void reference_posed_occupancy(const RobotModel& model, std::span<const double> q, RobotData& data,
                               BitGrid& out) {
  forward_kinematics(model, q, data);
  out.clear();
  for (size_t k = 0; k < model.links().size(); ++k) reference_mark(model.links()[k].voxels, data.T_world_link[k], out);
  for (size_t t = 0; t < model.tools().size(); ++t)
    if (data.tool_attached[t]) reference_mark(model.tools()[t].voxels, data.T_world_link[size_t(model.tools()[t].link)], out);
}

}  // namespace cellguard
