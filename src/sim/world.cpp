#include "sim/world.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "core/config_error.hpp"

namespace cellguard::sim {

namespace {

TriangleMesh translated(const TriangleMesh& m, const Vec3d& t) {
  Pose3d T = Pose3d::Identity();
  T.translation() = t;
  return transform(m, T);
}

// The object's mesh in its own frame (origin at the centre of its bottom face).
TriangleMesh object_mesh(const SceneObject& o) {
  switch (o.shape) {
    case ObjectShape::box:
      return translated(make_box(o.size_m), Vec3d(0, 0, 0.5 * o.size_m.z()));
    case ObjectShape::cylinder:
      return translated(make_cylinder(o.radius_m, o.height_m, 32), Vec3d(0, 0, 0.5 * o.height_m));
    case ObjectShape::bin: {
      const Vec3d s = o.size_m;
      const double w = o.wall_m;
      TriangleMesh m = translated(make_box({s.x(), s.y(), w}), {0, 0, 0.5 * w});
      append(m, translated(make_box({w, s.y(), s.z()}), {0.5 * (s.x() - w), 0, 0.5 * s.z()}));
      append(m, translated(make_box({w, s.y(), s.z()}), {-0.5 * (s.x() - w), 0, 0.5 * s.z()}));
      append(m, translated(make_box({s.x() - 2 * w, w, s.z()}), {0, 0.5 * (s.y() - w), 0.5 * s.z()}));
      append(m, translated(make_box({s.x() - 2 * w, w, s.z()}), {0, -0.5 * (s.y() - w), 0.5 * s.z()}));
      return m;
    }
    case ObjectShape::table: {
      const Vec3d s = o.size_m;
      const double top = o.wall_m, leg = 0.05;
      TriangleMesh m = translated(make_box({s.x(), s.y(), top}), {0, 0, s.z() - 0.5 * top});
      for (int sx = -1; sx <= 1; sx += 2)
        for (int sy = -1; sy <= 1; sy += 2)
          append(m, translated(make_box({leg, leg, s.z() - top}),
                               {sx * (0.5 * s.x() - leg), sy * (0.5 * s.y() - leg), 0.5 * (s.z() - top)}));
      return m;
    }
    case ObjectShape::mesh:
      return load_mesh(o.mesh, o.mesh_scale);
  }
  return {};
}

Pose3d along_track(const Track& tr, const Pose3d& base, double t_s) {
  double d = std::max(0.0, t_s - tr.start_s) * tr.speed_m_s;
  Pose3d T = base;
  for (size_t i = 0; i + 1 < tr.path_m.size(); ++i) {
    const double len = (tr.path_m[i + 1] - tr.path_m[i]).norm();
    if (d <= len || i + 2 == tr.path_m.size()) {
      const double f = len > 0 ? std::min(1.0, d / len) : 1.0;
      T.translation() = tr.path_m[i] + f * (tr.path_m[i + 1] - tr.path_m[i]);
      return T;
    }
    d -= len;
  }
  T.translation() = tr.path_m.back();
  return T;
}

}  // namespace

World::World(Scenario scenario) : scenario_(std::move(scenario)) {
  for (const auto& m : scenario_.materials) materials_.add(m);
  const WorkcellConfig& wc = scenario_.workcell;
  const GridGeometry grid = wc.grid();
  for (const auto& rc : wc.robots) robots_.push_back(RobotModel::load(rc, grid));
  trajectories_.resize(robots_.size());
  {
    const double stop_s = scenario_.workcell.timing.robot_stop_time_s;
    warps_.assign(robots_.size(), TimeWarp(stop_s > 0 ? 1.0 / stop_s : 1e6));
  }
  rest_q_.resize(robots_.size());
  for (size_t r = 0; r < robots_.size(); ++r) {
    const RobotModel& model = robots_[r];
    for (int j = 0; j < model.dof(); ++j) {
      const Joint& jt = model.joints()[size_t(model.dof_joints()[size_t(j)])];
      rest_q_[r].push_back(std::clamp(0.0, jt.lower, jt.upper));
    }
  }
  for (size_t p = 0; p < scenario_.programs.size(); ++p) {
    const RobotProgram& prog = scenario_.programs[p];
    const int r = wc.robot_index(prog.robot);
    const RobotModel& model = robots_[size_t(r)];
    const std::string& where = scenario_.program_origins.size() > p ? scenario_.program_origins[p] : scenario_.source_name;
    std::vector<double> v_max, a_max;
    for (int j = 0; j < model.dof(); ++j) {
      const Joint& jt = model.joints()[size_t(model.dof_joints()[size_t(j)])];
      v_max.push_back(jt.max_velocity > 0 ? jt.max_velocity : 1.0);
      a_max.push_back(jt.max_accel > 0 ? jt.max_accel : 1.0);
    }
    auto check_pose = [&](const std::vector<double>& q, const std::string& name) {
      if (int(q.size()) != model.dof())
        throw ConfigError(fmt::format("{}.{}: expected {} joint values (robot {}), got {}", where, name, model.dof(),
                                      model.id(), q.size()));
      for (int j = 0; j < model.dof(); ++j) {
        const Joint& jt = model.joints()[size_t(model.dof_joints()[size_t(j)])];
        if (jt.bounded() && (q[size_t(j)] < jt.lower - 1e-9 || q[size_t(j)] > jt.upper + 1e-9))
          throw ConfigError(fmt::format("{}.{}[{}]: expected {} within its limits [{:.4f}, {:.4f}] rad, got {:.4f}",
                                        where, name, j, jt.name, jt.lower, jt.upper, q[size_t(j)]));
      }
    };
    for (size_t k = 0; k < prog.waypoints_rad.size(); ++k)
      check_pose(prog.waypoints_rad[k], fmt::format("waypoints[{}]", k));
    if (!prog.home_rad.empty()) check_pose(prog.home_rad, "home");
    trajectories_[size_t(r)] = JointTrajectory(prog, v_max, a_max);
  }
  for (const auto& ps : scenario_.people) timelines_.emplace_back(ps);
  for (const auto& o : scenario_.objects) object_names_.push_back(o.id);
  object_names_.push_back("floor");
  object_names_.push_back("frame");
  for (const auto& model : robots_) robot_data_.emplace_back(model);
  build_static();
  build_dynamic();
  scene_.finalize();
  prepare(0.0, 0.0);
}

void World::build_static() {
  const WorkcellConfig& wc = scenario_.workcell;
  const Environment& env = scenario_.environment;
  const int n_obj = int(scenario_.objects.size());
  const Vec3d lo = wc.bounds_min_m, hi = wc.bounds_max_m;
  const Vec3d c = 0.5 * (lo + hi);
  if (env.floor) {
    const Vec3d size(hi.x() - lo.x() + 2.0, hi.y() - lo.y() + 2.0, 0.05);
    scene_.add_static(translated(make_box(size), Vec3d(c.x(), c.y(), lo.z() - 0.025)),
                      materials_.index_of(env.floor_material), make_label(LabelKind::static_object, n_obj));
  }
  if (env.frame) {
    // Corner posts and top bars of 45 mm aluminium profile just outside the monitored box.
    const double p = 0.045, top = hi.z() + p;
    TriangleMesh frame;
    for (int sx = 0; sx < 2; ++sx)
      for (int sy = 0; sy < 2; ++sy) {
        const double x = sx ? hi.x() + 0.5 * p : lo.x() - 0.5 * p;
        const double y = sy ? hi.y() + 0.5 * p : lo.y() - 0.5 * p;
        append(frame, translated(make_box({p, p, top - lo.z()}), {x, y, 0.5 * (top + lo.z())}));
      }
    const double len_x = hi.x() - lo.x() + 2 * p, len_y = hi.y() - lo.y() + 2 * p;
    for (int s = 0; s < 2; ++s) {
      append(frame, translated(make_box({len_x, p, p}), {c.x(), s ? hi.y() + 0.5 * p : lo.y() - 0.5 * p, top - 0.5 * p}));
      append(frame, translated(make_box({p, len_y, p}), {s ? hi.x() + 0.5 * p : lo.x() - 0.5 * p, c.y(), top - 0.5 * p}));
    }
    scene_.add_static(frame, materials_.index_of(env.frame_material), make_label(LabelKind::static_object, n_obj + 1));
  }
  for (int i = 0; i < n_obj; ++i) {
    const SceneObject& o = scenario_.objects[size_t(i)];
    const TriangleMesh mesh = object_mesh(o);
    object_box_.push_back({mesh.bounds().min_m, mesh.bounds().max_m});
    const int mat = materials_.index_of(o.material);
    const Label label = make_label(LabelKind::static_object, i);
    if (o.track) {
      moving_handles_.push_back({i, scene_.add_rigid(mesh, mat, label)});
    } else {
      scene_.add_static(transform(mesh, o.T_world_object), mat, label);
    }
  }
}

void World::build_dynamic() {
  const int paint = materials_.index_of("robot_paint");
  link_handles_.resize(robots_.size());
  tool_handles_.resize(robots_.size());
  for (size_t r = 0; r < robots_.size(); ++r) {
    const RobotModel& model = robots_[r];
    for (size_t l = 0; l < model.links().size(); ++l) {
      const Link& link = model.links()[l];
      link_handles_[r].push_back(link.mesh.empty() ? -1
                                 : scene_.add_rigid(link.mesh, paint, make_label(LabelKind::robot_link, int(r), int(l))));
    }
    for (size_t t = 0; t < model.tools().size(); ++t) {
      const Tool& tool = model.tools()[t];
      if (tool.mesh.empty()) continue;
      tool_handles_[r].push_back({int(t), scene_.add_rigid(tool.mesh, materials_.index_of("metal"),
                                                         make_label(LabelKind::robot_link, int(r), tool.link))});
    }
  }
  for (size_t p = 0; p < scenario_.people.size(); ++p) {
    const Clothing& c = scenario_.people[p].clothing;
    PartMaterials mats{};
    for (int part = 0; part < kBodyPartCount; ++part) {
      const BodyRegion reg = region_of(BodyPart(part));
      const std::string& name = reg == BodyRegion::skin ? c.skin : reg == BodyRegion::top ? c.top
                              : reg == BodyRegion::pants ? c.pants : c.shoes;
      mats[size_t(part)] = materials_.index_of(name);
    }
    person_handles_.push_back(scene_.add_person(mats, make_label(LabelKind::person, int(p), 0)));
  }
}

void World::robot_state(int robot, double t_s, std::span<double> q, std::span<double> qd) const {
  const JointTrajectory& tr = trajectories_[size_t(robot)];
  if (tr.dof() == 0 || scenario_.programs.empty()) {
    const auto& rest = rest_q_[size_t(robot)];
    for (size_t j = 0; j < rest.size(); ++j) {
      q[j] = rest[j];
      qd[j] = 0;
    }
    return;
  }
  const TimeWarp& warp = warps_[size_t(robot)];
  tr.at(warp.tau(t_s), q, qd);
  const double speed = warp.speed(t_s);
  for (size_t j = 0; j < qd.size(); ++j) qd[j] *= speed;
}

void World::command_robot(int robot, double t_s, double speed_factor) {
  warps_[size_t(robot)].command(t_s, speed_factor);
}

Pose3d World::object_pose(int object, double t_s) const {
  const SceneObject& o = scenario_.objects[size_t(object)];
  return o.track ? along_track(*o.track, o.T_world_object, t_s) : o.T_world_object;
}

void World::voxelize_object(int object, double t_s, BitGrid& out) const {
  BodyPrimitive box;
  box.shape = Shape::box;
  const Aabb& b = object_box_[size_t(object)];
  Pose3d T_box = Pose3d::Identity();
  T_box.translation() = 0.5 * (b.min_m + b.max_m);
  box.T_world_part = object_pose(object, t_s) * T_box;
  box.half_extent_m = 0.5 * b.size_m();
  BodyPose single;
  for (auto& p : single.parts) p = box;
  voxelize_body(single, out);
}

void World::prepare(double t0_s, double t1_s) {
  for (size_t r = 0; r < robots_.size(); ++r) {
    const RobotModel& model = robots_[r];
    RobotData& data = robot_data_[r];
    q0_.resize(size_t(model.dof()));
    qd0_.resize(size_t(model.dof()));
    robot_state(int(r), t0_s, q0_, qd0_);
    forward_kinematics(model, q0_, data);
    link_T0_.assign(data.T_world_link.begin(), data.T_world_link.end());
    robot_state(int(r), t1_s, q0_, qd0_);
    forward_kinematics(model, q0_, data);
    for (size_t l = 0; l < link_handles_[r].size(); ++l)
      if (link_handles_[r][l] >= 0) scene_.set_rigid(link_handles_[r][l], link_T0_[l], data.T_world_link[l]);
    for (const auto& [t, h] : tool_handles_[r]) {
      const Tool& tool = model.tools()[size_t(t)];
      scene_.set_rigid(h, link_T0_[size_t(tool.link)], data.T_world_link[size_t(tool.link)],
                       data.tool_attached[size_t(t)] != 0);
    }
  }
  for (const auto& [o, h] : moving_handles_) scene_.set_rigid(h, object_pose(o, t0_s), object_pose(o, t1_s));
  for (size_t p = 0; p < person_handles_.size(); ++p) {
    const PersonState s0 = timelines_[p].at(t0_s), s1 = timelines_[p].at(t1_s);
    const HumanDims dims = person_dims(int(p));
    if (s0.present) pose_body(dims, s0, pose0_);
    if (s1.present) pose_body(dims, s1, pose1_);
    if (!s0.present) pose0_ = pose1_;
    if (!s1.present) pose1_ = pose0_;
    scene_.set_person(person_handles_[p], pose0_, pose1_, s0.present || s1.present);
  }
  scene_.commit();
}

}  // namespace cellguard::sim
