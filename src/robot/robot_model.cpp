#include "robot/robot_model.hpp"

#include <console_bridge/console.h>
#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <urdf_parser/urdf_parser.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <mutex>
#include <sstream>

#include "core/config_error.hpp"

namespace cellguard {

std::string_view to_string(JointType t) {
  switch (t) {
    case JointType::revolute: return "revolute";
    case JointType::continuous: return "continuous";
    case JointType::prismatic: return "prismatic";
  }
  return "?";
}

namespace {

// urdfdom reports why it rejects a file through console_bridge; capture those lines so
// the ConfigError can carry them.
class CaptureHandler : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN) lines += (lines.empty() ? "" : "; ") + text;
  }
  std::string lines;
};

urdf::ModelInterfaceSharedPtr parse_urdf(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw ConfigError(file.string() + ": URDF file not found or unreadable");
  std::stringstream ss;
  ss << in.rdbuf();
  static std::mutex mutex;  // console_bridge's handler is process-global
  std::lock_guard lock(mutex);
  CaptureHandler capture;
  console_bridge::useOutputHandler(&capture);
  urdf::ModelInterfaceSharedPtr model;
  try {
    model = urdf::parseURDF(ss.str());
  } catch (const std::exception& e) {
    capture.lines += e.what();
  }
  console_bridge::restorePreviousOutputHandler();
  if (!model)
    throw ConfigError(file.string() + ": malformed URDF (urdfdom: " +
                      (capture.lines.empty() ? std::string("no details") : capture.lines) + ")");
  return model;
}

Pose3d to_pose(const urdf::Pose& p) {
  double qx, qy, qz, qw;
  p.rotation.getQuaternion(qx, qy, qz, qw);
  Pose3d T = Pose3d::Identity();
  T.linear() = Eigen::Quaterniond(qw, qx, qy, qz).normalized().toRotationMatrix();
  T.translation() = Vec3d(p.position.x, p.position.y, p.position.z);
  return T;
}

// package://pkg/rest and file:// URIs, or a path relative to the URDF's folder.
std::filesystem::path resolve_mesh(const std::string& uri, const std::filesystem::path& urdf_dir) {
  const std::string pkg = "package://", file = "file://";
  if (uri.rfind(file, 0) == 0) return uri.substr(file.size());
  if (uri.rfind(pkg, 0) == 0) {
    const std::string rest = uri.substr(pkg.size());
    const auto slash = rest.find('/');
    const std::string inner = slash == std::string::npos ? rest : rest.substr(slash + 1);
    if (std::filesystem::exists(urdf_dir / inner)) return urdf_dir / inner;
    for (auto dir = urdf_dir; !dir.empty() && dir != dir.parent_path(); dir = dir.parent_path())
      if (std::filesystem::exists(dir / rest)) return dir / rest;
    return urdf_dir / inner;
  }
  std::filesystem::path p(uri);
  return p.is_absolute() ? p : urdf_dir / p;
}

// A robot link (or tool) spans at most a few metres: the largest arm links are about
// 1.5 m, and the rail of a linear axis (a prismatic base joint) may be 10 m or more. Anything
// bigger is a unit mistake (CAD exported in millimetres: a 1 m link becomes 1000 m) or a
// corrupt vertex, and would size the voxel model and the sweep grids absurdly.
constexpr double kMaxLinkExtent_m = 20.0;

// Throws when the geometry, in its link's (or tool's) frame, reaches farther than
// kMaxLinkExtent_m from the origin or has a bounding box side longer than that.
void check_extent(const TriangleMesh& mesh, const std::string& where, std::string_view frame) {
  double farthest = 0.0;
  Vec3f farthest_vertex = Vec3f::Zero();
  size_t beyond = 0;
  for (const Vec3f& v : mesh.vertices_m) {
    // Meshes are checked when read; this catches primitives (<box size="nan ..."/>).
    if (!v.allFinite())
      throw ConfigError(
          fmt::format("{}: expected finite geometry, found a vertex ({} {} {})", where, v.x(), v.y(), v.z()));
    const double r = v.cast<double>().norm();
    if (r > farthest) farthest = r, farthest_vertex = v;
    beyond += r > kMaxLinkExtent_m;
  }
  const Vec3d size = mesh.bounds().size_m();
  if (farthest <= kMaxLinkExtent_m && size.maxCoeff() <= kMaxLinkExtent_m) return;
  std::string found = fmt::format("its bounding box is {:.4g} x {:.4g} x {:.4g} m", size.x(), size.y(), size.z());
  if (farthest > kMaxLinkExtent_m)
    found = fmt::format("vertex ({:.4g} {:.4g} {:.4g}) is {:.4g} m from it and {}", farthest_vertex.x(),
                        farthest_vertex.y(), farthest_vertex.z(), farthest, found);
  // Most of the mesh out of bounds, yet a thousandth of it would fit: drawn in millimetres.
  const bool looks_mm = 2 * beyond > mesh.vertices_m.size() && farthest <= 1000 * kMaxLinkExtent_m;
  throw ConfigError(fmt::format("{}: expected geometry within {} m of the {} origin (bounding box at most {} m), "
                                "but {}{}",
                                where, kMaxLinkExtent_m, frame, kMaxLinkExtent_m, found,
                                looks_mm ? "; it looks 1000 times too large: a mesh in millimetres needs "
                                           "scale=\"0.001 0.001 0.001\"?"
                                         : ""));
}

// How a URDF geometry is named in messages: the file, the link and the <mesh> element.
std::string geometry_where(const urdf::Geometry& g, const std::filesystem::path& urdf_file, const std::string& link) {
  std::string where = urdf_file.string() + ": link '" + link + "'";
  if (g.type != urdf::Geometry::MESH) return where;
  const auto& m = static_cast<const urdf::Mesh&>(g);
  where += " <mesh filename=\"" + m.filename + "\"";
  if (m.scale.x != 1 || m.scale.y != 1 || m.scale.z != 1)
    where += fmt::format(" scale=\"{} {} {}\"", m.scale.x, m.scale.y, m.scale.z);
  return where + ">";
}

std::filesystem::path mesh_path(const urdf::Mesh& m, const std::filesystem::path& urdf_file) {
  return resolve_mesh(m.filename, urdf_file.parent_path());
}

TriangleMesh geometry_mesh(const urdf::Geometry& g, const std::filesystem::path& urdf_file,
                           const std::string& link) {
  const std::string where = urdf_file.string() + ": link '" + link + "'";
  switch (g.type) {
    case urdf::Geometry::BOX: {
      const auto& b = static_cast<const urdf::Box&>(g);
      return make_box({b.dim.x, b.dim.y, b.dim.z});
    }
    case urdf::Geometry::CYLINDER: {
      const auto& c = static_cast<const urdf::Cylinder&>(g);
      return make_cylinder(c.radius, c.length, 32);
    }
    case urdf::Geometry::SPHERE:
      return make_sphere(static_cast<const urdf::Sphere&>(g).radius, 2);
    case urdf::Geometry::MESH: {
      const auto& m = static_cast<const urdf::Mesh&>(g);
      try {
        return load_mesh(mesh_path(m, urdf_file), Vec3d(m.scale.x, m.scale.y, m.scale.z));
      } catch (const ConfigError& e) {
        throw ConfigError(geometry_where(g, urdf_file, link) + ": " + e.what());
      }
    }
  }
  throw ConfigError(where + ": unsupported geometry type");
}

}  // namespace

class RobotModelBuilder {
 public:
  RobotModelBuilder(const RobotConfig& cfg, const GridGeometry& grid) : cfg_(cfg) {
    m_.id_ = cfg.id;
    m_.urdf_ = cfg.urdf;
    m_.T_world_base_ = cfg.T_world_base;
    m_.fused_grid_ = grid;
  }

  RobotModel build() {
    urdf_ = parse_urdf(cfg_.urdf);
    m_.urdf_name_ = urdf_->getName();
    check_tree();
    const auto root = urdf_->getRoot();
    if (!root) throw ConfigError(file() + ": URDF has no root link");
    add_link(*root, -1, nullptr, Pose3d::Identity());
    resolve_dofs();
    apply_accelerations();
    add_tools();
    voxelize_all();
    return std::move(m_);
  }

 private:
  std::string file() const { return cfg_.urdf.string(); }

  // urdfdom keeps only the last parent of a link; a link that is the child of two joints
  // (a kinematic loop) must be rejected before walking the tree.
  // urdfdom links children to parents with owning pointers: a loop in the file is a
  // reference cycle. Cut every link before rejecting such a file so that nothing leaks.
  [[noreturn]] void reject_cycle(const std::string& message) {
    for (auto& [name, link] : urdf_->links_) {
      link->child_links.clear();
      link->child_joints.clear();
      link->parent_joint.reset();
    }
    throw ConfigError(message);
  }

  void check_tree() {
    std::map<std::string, std::string> parent_joint;
    for (const auto& [name, joint] : urdf_->joints_) {
      auto [it, inserted] = parent_joint.emplace(joint->child_link_name, name);
      if (!inserted)
        reject_cycle(file() + ": link '" + joint->child_link_name + "' is the child of joints '" + it->second +
                     "' and '" + name + "' (a kinematic cycle or a duplicate; expected a tree)");
    }
    for (const auto& [child, jname] : parent_joint) {
      std::string cur = child;
      for (size_t steps = 0; parent_joint.count(cur); ++steps) {
        cur = urdf_->joints_.at(parent_joint.at(cur))->parent_link_name;
        if (steps > parent_joint.size())
          reject_cycle(file() + ": joint '" + jname + "' closes a kinematic cycle through link '" + child +
                       "' (expected a tree)");
      }
    }
  }

  TriangleMesh link_mesh(const urdf::Link& link) {
    TriangleMesh mesh;
    const bool want_visual = cfg_.geometry == GeometrySource::visual;
    auto add = [&](const urdf::GeometrySharedPtr& g, const urdf::Pose& origin) {
      if (!g) return;
      const TriangleMesh in_link = transform(geometry_mesh(*g, cfg_.urdf, link.name), to_pose(origin));
      std::string where = geometry_where(*g, cfg_.urdf, link.name);
      if (g->type == urdf::Geometry::MESH)
        where += " (" + mesh_path(static_cast<const urdf::Mesh&>(*g), cfg_.urdf).string() + ")";
      check_extent(in_link, where, "link");
      append(mesh, in_link);
    };
    if (want_visual && !link.visual_array.empty()) {
      for (const auto& v : link.visual_array) add(v->geometry, v->origin);
    } else {
      if (want_visual && !link.collision_array.empty())
        spdlog::warn("{}: link '{}' has no <visual>; using its <collision> geometry", file(), link.name);
      for (const auto& c : link.collision_array) add(c->geometry, c->origin);
    }
    return mesh;
  }

  void add_link(const urdf::Link& link, int parent_body, const urdf::Joint* joint, const Pose3d& T_parent_link) {
    int body = parent_body;
    Pose3d T_body_link = T_parent_link;
    if (parent_body < 0 || joint->type != urdf::Joint::FIXED) {
      body = int(m_.links_.size());
      Link l;
      l.name = link.name;
      l.parent = parent_body;
      if (parent_body >= 0) {
        l.T_parent_joint = T_parent_link;
        l.joint = add_joint(*joint, body);
        m_.links_[size_t(parent_body)].children.push_back(body);
      }
      m_.links_.push_back(std::move(l));
      T_body_link = Pose3d::Identity();
    }
    Link& l = m_.links_[size_t(body)];
    if (l.name != link.name) l.merged.push_back(link.name);
    else l.merged.insert(l.merged.begin(), link.name);
    append(l.mesh, transform(link_mesh(link), T_body_link));
    m_.frames_.push_back({link.name, body, T_body_link});
    for (const auto& child_joint : link.child_joints) {
      const auto child = urdf_->getLink(child_joint->child_link_name);
      if (!child)
        throw ConfigError(file() + ": joint '" + child_joint->name + "' names a missing child link '" +
                          child_joint->child_link_name + "'");
      add_link(*child, body, child_joint.get(), T_body_link * to_pose(child_joint->parent_to_joint_origin_transform));
    }
  }

  int add_joint(const urdf::Joint& uj, int child_body) {
    const std::string where = file() + ": joint '" + uj.name + "'";
    Joint j;
    j.name = uj.name;
    j.child_link = child_body;
    switch (uj.type) {
      case urdf::Joint::REVOLUTE: j.type = JointType::revolute; break;
      case urdf::Joint::CONTINUOUS: j.type = JointType::continuous; break;
      case urdf::Joint::PRISMATIC: j.type = JointType::prismatic; break;
      default:
        throw ConfigError(where + ": unsupported joint type (expected revolute, continuous, prismatic or fixed)");
    }
    const Vec3d axis(uj.axis.x, uj.axis.y, uj.axis.z);
    if (!(axis.norm() > 1e-9)) throw ConfigError(where + " <axis>: expected a non-zero axis, found (0 0 0)");
    j.axis = axis.normalized();
    if (!uj.limits)
      throw ConfigError(where + ": has no <limit> (expected <limit velocity=...> and, unless continuous, lower/upper)");
    j.max_velocity = uj.limits->velocity;
    if (!(j.max_velocity > 0) || !std::isfinite(j.max_velocity))
      throw ConfigError(where + " <limit velocity>: expected > 0, found " + std::to_string(j.max_velocity));
    if (j.type == JointType::continuous) {
      j.lower = -std::numeric_limits<double>::infinity();
      j.upper = std::numeric_limits<double>::infinity();
    } else {
      j.lower = uj.limits->lower;
      j.upper = uj.limits->upper;
      if (!(j.lower <= j.upper))
        throw ConfigError(where + " <limit>: expected lower <= upper, found lower=" + std::to_string(j.lower) +
                          " upper=" + std::to_string(j.upper));
    }
    if (uj.mimic) {
      j.is_mimic = true;
      j.mimic_of = uj.mimic->joint_name;
      j.mimic_multiplier = uj.mimic->multiplier;
      j.mimic_offset = uj.mimic->offset;
    }
    m_.joints_.push_back(std::move(j));
    return int(m_.joints_.size() - 1);
  }

  void resolve_dofs() {
    for (size_t i = 0; i < m_.joints_.size(); ++i)
      if (!m_.joints_[i].is_mimic) {
        m_.joints_[i].q_index = m_.dof_++;
        m_.dof_joints_.push_back(int(i));
      }
    for (Joint& j : m_.joints_) {
      if (!j.is_mimic) continue;
      const int d = m_.joint_index(j.mimic_of);
      if (d < 0 || m_.joints_[size_t(d)].is_mimic)
        throw ConfigError(file() + ": joint '" + j.name + "' <mimic joint=\"" + j.mimic_of +
                          "\">: expected a moving, non-mimic joint, found " + (d < 0 ? "none" : "a mimic"));
      j.q_index = m_.joints_[size_t(d)].q_index;
    }
  }

  void apply_accelerations() {
    const auto& a = cfg_.max_accel_rad_s2;
    if (a.size() != 1 && int(a.size()) != m_.dof_)
      throw ConfigError("robot '" + cfg_.id + "' max_accel_rad_s2: expected 1 or " + std::to_string(m_.dof_) +
                        " values (one per joint of " + file() + "), found " + std::to_string(a.size()));
    for (double v : a)
      if (!(v > 0) || !std::isfinite(v))
        throw ConfigError("robot '" + cfg_.id + "' max_accel_rad_s2: expected values > 0, found " + std::to_string(v));
    for (int d = 0; d < m_.dof_; ++d) m_.joints_[size_t(m_.dof_joints_[size_t(d)])].max_accel = a.size() == 1 ? a[0] : a[size_t(d)];
    for (Joint& j : m_.joints_)
      if (j.is_mimic) j.max_accel = std::abs(j.mimic_multiplier) * m_.joints_[size_t(m_.dof_joints_[size_t(j.q_index)])].max_accel;
  }

  void add_tools() {
    for (const ToolConfig& tc : cfg_.tools) {
      const int f = m_.frame_index(tc.link);
      if (f < 0) throw ConfigError("robot '" + cfg_.id + "' tool '" + tc.id + "' link: no link '" + tc.link + "' in " + file());
      Tool t;
      t.id = tc.id;
      t.link = m_.frames_[size_t(f)].link;
      t.T_link_tool = m_.frames_[size_t(f)].T_link_frame * tc.T_link_tool;
      const std::string where = "robot '" + cfg_.id + "' tool '" + tc.id + "'";
      TriangleMesh local;
      if (tc.box_size_m) local = make_box(*tc.box_size_m);
      else {
        try {
          local = load_mesh(tc.mesh, tc.mesh_scale);
        } catch (const ConfigError& e) {
          throw ConfigError(where + " mesh: " + e.what());
        }
      }
      check_extent(local, where + (tc.box_size_m ? " box" : " mesh " + tc.mesh.string()), "tool");
      t.mesh = transform(local, t.T_link_tool);
      m_.tools_.push_back(std::move(t));
    }
  }

  void voxelize_all() {
    const double cell = m_.model_cell_m();
    std::vector<double> chain(m_.links_.size(), 0.0);  // bound on |origin of link| from the base
    double reach = 0.0;
    auto extent = [](const VoxelModel& v) {
      double r = 0;
      for (const Vec3f& p : v.points_m) r = std::max(r, double(p.norm()));
      return v.points_m.empty() ? 0.0 : r + v.point_radius_m();
    };
    for (size_t k = 0; k < m_.links_.size(); ++k) {
      Link& l = m_.links_[k];
      l.voxels = voxelize_or_throw(l.mesh, cell, file() + ": link '" + l.name + "'");
      if (!l.mesh.empty() && !l.voxels.watertight)
        spdlog::warn("{}: link '{}' mesh is not watertight; its voxel model keeps the surface and fills only enclosed cells",
                     file(), l.name);
      if (l.parent >= 0) {
        const Joint& j = m_.joints_[size_t(l.joint)];
        double travel = 0;
        if (j.type == JointType::prismatic) travel = std::max(std::abs(j.lower), std::abs(j.upper));
        chain[k] = chain[size_t(l.parent)] + l.T_parent_joint.translation().norm() + travel;
      }
      reach = std::max(reach, chain[k] + extent(l.voxels));
    }
    for (Tool& t : m_.tools_) {
      t.voxels = voxelize_or_throw(t.mesh, cell, "robot '" + cfg_.id + "' tool '" + t.id + "'");
      reach = std::max(reach, chain[size_t(t.link)] + extent(t.voxels));
    }
    m_.reach_bound_m_ = reach + cell;
    check_sweep_size();
  }

  static VoxelModel voxelize_or_throw(const TriangleMesh& mesh, double cell, const std::string& where) {
    try {
      return voxelize(mesh, cell);
    } catch (const ConfigError& e) {
      throw ConfigError(where + ": " + e.what());
    }
  }

  // RobotData sizes its sweep grids (kinematics.cpp) as a cube of half-side reach bound +
  // one voxel around the base, at the fused voxel and at half of it. Refuse a reach (from
  // joint origins far away, say) that would need more memory than any real cell: 1e9
  // voxels is 1 GB per half-voxel grid.
  void check_sweep_size() const {
    const double s = m_.fused_grid_.voxel_size_m();
    const double side = std::ceil(2.0 * (m_.reach_bound_m_ + s) / s) + 3.0;
    if (side * side * side <= 1e9) return;
    throw ConfigError(fmt::format("{}: robot '{}' reaches up to {:.4g} m from its base, so its sweep grid at {} m "
                                  "voxels would hold {:.3g} voxels (expected at most 1e9); check the joint origins "
                                  "and link geometry for unit mistakes",
                                  file(), cfg_.id, m_.reach_bound_m_, s, side * side * side));
  }

  const RobotConfig& cfg_;
  RobotModel m_;
  urdf::ModelInterfaceSharedPtr urdf_;
};

RobotModel RobotModel::load(const RobotConfig& config, const GridGeometry& fused_grid) {
  if (fused_grid.voxel_count() <= 0) throw ConfigError("robot '" + config.id + "': empty fused grid");
  return RobotModelBuilder(config, fused_grid).build();
}

int RobotModel::link_index(std::string_view name) const {
  for (size_t i = 0; i < links_.size(); ++i)
    if (links_[i].name == name) return int(i);
  return -1;
}
int RobotModel::joint_index(std::string_view name) const {
  for (size_t i = 0; i < joints_.size(); ++i)
    if (joints_[i].name == name) return int(i);
  return -1;
}
int RobotModel::frame_index(std::string_view name) const {
  for (size_t i = 0; i < frames_.size(); ++i)
    if (frames_[i].name == name) return int(i);
  return -1;
}
int RobotModel::tool_index(std::string_view id) const {
  for (size_t i = 0; i < tools_.size(); ++i)
    if (tools_[i].id == id) return int(i);
  return -1;
}

bool RobotModel::within_limits(const std::vector<double>& q, double tol) const {
  return int(q.size()) == dof_ && !joint_limit_problem(*this, q, tol);
}

std::optional<JointLimitProblem> joint_limit_problem(const RobotModel& model, std::span<const double> q,
                                                     double slack_m_or_rad) {
  for (const Joint& j : model.joints()) {
    const double v = j.value(q[size_t(j.q_index)]);
    if (!j.bounded() || (v >= j.lower - slack_m_or_rad && v <= j.upper + slack_m_or_rad)) continue;
    const char* unit = j.type == JointType::prismatic ? "m" : "rad";
    return JointLimitProblem{j.q_index, fmt::format("joint '{}'{} at {:g} {} is outside its limits [{:.4f}, {:.4f}] {}",
                                                    j.name, j.is_mimic ? fmt::format(" (mimic of '{}')", j.mimic_of) : "",
                                                    v, unit, j.lower, j.upper, unit)};
  }
  return std::nullopt;
}

void check_joint_limits(const RobotModel& model, std::span<const double> q, std::string_view source) {
  if (int(q.size()) != model.dof())
    throw ConfigError(fmt::format("{}: expected {} joint values (the dof of {}), got {}", source, model.dof(),
                                  model.urdf().string(), q.size()));
  if (auto p = joint_limit_problem(model, q))
    throw ConfigError(fmt::format("{}[{}]: {} ({})", source, p->q_index, p->reason, model.urdf().string()));
}

RobotConfig robot_config_for(const std::filesystem::path& urdf, double max_accel_rad_s2, std::string id) {
  RobotConfig c;
  c.id = std::move(id);
  c.urdf = std::filesystem::absolute(urdf);
  c.max_accel_rad_s2 = {max_accel_rad_s2};
  return c;
}

}  // namespace cellguard
