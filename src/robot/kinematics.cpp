#include "robot/kinematics.hpp"

#include <cmath>

namespace cellguard {
namespace {

// The sweep grids: a box around the base that holds the robot in every configuration,
// snapped to the fused grid's lattice (so model cells nest in fused voxels) with one
// fused voxel of padding for the dilations and the cavity fill.
void size_sweep_grids(const RobotModel& model, RobotData& d) {
  const GridGeometry& g = model.fused_grid();
  const double s = g.voxel_size_m();
  const Vec3d centre = model.T_world_base().translation();
  const Vec3d half = Vec3d::Constant(model.reach_bound_m() + s);
  const Vec3d lo_f = ((centre - half - g.origin_m()) / s).array().floor();
  const Vec3d hi_f = ((centre + half - g.origin_m()) / s).array().ceil();
  const Vec3i lo = lo_f.cast<int>() - Vec3i::Ones();
  const Vec3i hi = hi_f.cast<int>() + Vec3i::Ones();
  const Vec3d min_m = g.origin_m() + lo.cast<double>() * s;
  const Vec3d max_m = g.origin_m() + hi.cast<double>() * s;
  d.coarse_offset = lo;
  d.coarse_geometry = GridGeometry(min_m, max_m, s);
  d.model_geometry = GridGeometry(min_m, max_m, 0.5 * s);
  d.hits = BitGrid(d.model_geometry);
  d.tmp = BitGrid(d.model_geometry);
  d.coarse = BitGrid(d.coarse_geometry);
  d.coarse_box = {0, 0, 0, -1, -1, -1};
  d.outside = BitGrid(d.coarse_geometry);
}

// Links are swept from the last to the first; link p's accumulator lives from the first
// of its children's sweeps to its own. Assign reusable slots to keep memory small.
void assign_slots(const RobotModel& model, RobotData& d) {
  const int n = int(model.links().size());
  d.slot_of_link.assign(size_t(n), -1);
  std::vector<int> free_slots;
  int count = 0;
  auto take = [&] {
    if (!free_slots.empty()) {
      const int s = free_slots.back();
      free_slots.pop_back();
      return s;
    }
    return count++;
  };
  for (int k = n - 1; k >= 1; --k) {
    const int p = model.links()[size_t(k)].parent;
    if (d.slot_of_link[size_t(p)] < 0) d.slot_of_link[size_t(p)] = take();
    if (d.slot_of_link[size_t(k)] >= 0) free_slots.push_back(d.slot_of_link[size_t(k)]);
  }
  if (d.slot_of_link[0] < 0) d.slot_of_link[0] = take();
  d.slots.assign(size_t(count), BitGrid(d.model_geometry));
  d.slot_box.assign(size_t(count), {0, 0, 0, -1, -1, -1});
}

}  // namespace

RobotData::RobotData(const RobotModel& model)
    : T_world_link(model.links().size(), Pose3d::Identity()),
      joint_q(model.joints().size(), 0.0),
      tool_attached(model.tools().size(), 1),
      joint_interval(model.joints().size()),
      joint_travel(model.joints().size(), 0.0) {
  size_sweep_grids(model, *this);
  assign_slots(model, *this);
  // Enough samples for a full turn of the farthest point at a quarter model cell.
  const double step = 0.25 * model.model_cell_m();
  const double turns = 2.0 * M_PI * model.reach_bound_m();
  const double travel = [&] {
    double t = 0;
    for (const Joint& j : model.joints())
      if (j.type == JointType::prismatic) t = std::max(t, j.upper - j.lower);
    return t;
  }();
  sample_T.resize(size_t(std::ceil(std::max(turns, travel) / step)) + 8);
  arc_step.resize(sample_T.size());
  arc_step_stamp.assign(sample_T.size(), 0);
  // Angle tables of one stage: every step count up to the largest fits (a stage uses the
  // counts of its points' lever arms), capped at 2^20 entries (4 MB per array); a count
  // without room falls back to the recurrence, which gives the same angles.
  size_t table = 0;
  for (size_t n = 0; n < sample_T.size() && table < (size_t(1) << 20); ++n) table += size_t((n + 4) & ~size_t(3));
  table = std::min(table, size_t(1) << 20);
  arc_angles_offset.assign(sample_T.size(), -1);
  arc_angles_c.assign(table, 0.f);
  arc_angles_s.assign(table, 0.f);
  column_plane.assign(size_t(hits.words_per_row()) * size_t(model_geometry.ny()), 0);
  column_shortcut.assign(size_t(model_geometry.nx()) * size_t(model_geometry.ny()), ColumnShortcut{});
}

void forward_kinematics(const RobotModel& model, std::span<const double> q, RobotData& data) {
  const auto& links = model.links();
  const auto& joints = model.joints();
  for (size_t j = 0; j < joints.size(); ++j) data.joint_q[j] = joints[j].value(q[size_t(joints[j].q_index)]);
  data.T_world_link[0] = model.T_world_base();
  for (size_t k = 1; k < links.size(); ++k) {
    const Link& l = links[k];
    const Joint& j = joints[size_t(l.joint)];
    const double v = data.joint_q[size_t(l.joint)];
    Pose3d motion = Pose3d::Identity();
    if (j.type == JointType::prismatic) motion.translation() = j.axis * v;
    else motion.linear() = Eigen::AngleAxisd(v, j.axis).toRotationMatrix();
    data.T_world_link[k] = data.T_world_link[size_t(l.parent)] * l.T_parent_joint * motion;
  }
}

Pose3d frame_pose(const RobotModel& model, const RobotData& data, int frame_index) {
  const Frame& f = model.frames()[size_t(frame_index)];
  return data.T_world_link[size_t(f.link)] * f.T_link_frame;
}

void attach_tool(RobotData& data, int tool_index) { data.tool_attached[size_t(tool_index)] = 1; }
void detach_tool(RobotData& data, int tool_index) { data.tool_attached[size_t(tool_index)] = 0; }

}  // namespace cellguard
