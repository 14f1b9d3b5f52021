#include "sim/scene.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <stdexcept>

namespace cellguard::sim {

namespace {

constexpr std::array<BodyPart, 10> kCapsuleParts = {
    BodyPart::neck, BodyPart::shoulders, BodyPart::upper_arm_l, BodyPart::upper_arm_r,
    BodyPart::lower_arm_l, BodyPart::lower_arm_r, BodyPart::upper_leg_l, BodyPart::upper_leg_r,
    BodyPart::lower_leg_l, BodyPart::lower_leg_r};
constexpr std::array<BodyPart, 7> kSolidParts = {
    BodyPart::head, BodyPart::torso, BodyPart::pelvis, BodyPart::hand_l, BodyPart::hand_r,
    BodyPart::foot_l, BodyPart::foot_r};

void error_callback(void* user, RTCError code, const char* str) {
  auto* msg = static_cast<std::string*>(user);
  *msg = fmt::format("embree error {}: {}", int(code), str ? str : "");
}

RTCGeometry make_triangles(RTCDevice dev, const TriangleMesh& mesh) {
  RTCGeometry g = rtcNewGeometry(dev, RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                        3 * sizeof(float), mesh.vertices_m.size()));
  for (size_t i = 0; i < mesh.vertices_m.size(); ++i)
    for (int k = 0; k < 3; ++k) v[3 * i + size_t(k)] = mesh.vertices_m[i][k];
  auto* t = static_cast<uint32_t*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                           3 * sizeof(uint32_t), mesh.triangles.size()));
  for (size_t i = 0; i < mesh.triangles.size(); ++i)
    for (int k = 0; k < 3; ++k) t[3 * i + size_t(k)] = mesh.triangles[i][size_t(k)];
  rtcCommitGeometry(g);
  return g;
}

RTCScene single_mesh_scene(RTCDevice dev, const TriangleMesh& mesh) {
  RTCScene s = rtcNewScene(dev);
  rtcSetSceneBuildQuality(s, RTC_BUILD_QUALITY_HIGH);
  RTCGeometry g = make_triangles(dev, mesh);
  rtcAttachGeometry(s, g);
  rtcReleaseGeometry(g);
  rtcCommitScene(s);
  return s;
}

// Column-major 3x4 as Embree wants it.
void to_3x4(const Eigen::Matrix<double, 3, 4>& M, float out[12]) {
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 3; ++r) out[c * 3 + r] = float(M(r, c));
}

Eigen::Matrix<double, 3, 4> affine_of(const Pose3d& T, const Vec3d& scale) {
  Eigen::Matrix<double, 3, 4> M;
  M.leftCols<3>() = T.linear() * scale.asDiagonal();
  M.col(3) = T.translation();
  return M;
}

void init_ray(RTCRayHit& rh, const Vec3d& org, const Vec3d& dir, double tnear, double tfar, float time) {
  rh.ray.org_x = float(org.x());
  rh.ray.org_y = float(org.y());
  rh.ray.org_z = float(org.z());
  rh.ray.dir_x = float(dir.x());
  rh.ray.dir_y = float(dir.y());
  rh.ray.dir_z = float(dir.z());
  rh.ray.tnear = float(tnear);
  rh.ray.tfar = float(tfar);
  rh.ray.time = time;
  rh.ray.mask = 0xffffffffu;
  rh.ray.id = 0;
  rh.ray.flags = 0;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.primID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
}

// Grows b to hold M * p for the corners p of the box [lo, hi].
void add_corners(const Eigen::Matrix<double, 3, 4>& M, const Vec3d& lo, const Vec3d& hi, Aabb& b) {
  for (int c = 0; c < 8; ++c) {
    const Vec3d p(c & 1 ? hi.x() : lo.x(), c & 2 ? hi.y() : lo.y(), c & 4 ? hi.z() : lo.z());
    const Vec3d q = M.leftCols<3>() * p + M.col(3);
    b.min_m = b.min_m.cwiseMin(q);
    b.max_m = b.max_m.cwiseMax(q);
  }
}

Aabb empty_box() { return {Vec3d::Constant(1e300), Vec3d::Constant(-1e300)}; }

// Slab test of the ray o + t d, t in [t0, t1], against [lo, hi].
bool ray_meets_box(const Vec3d& o, const Vec3d& d, double t0, double t1, const Vec3d& lo_w, const Vec3d& hi_w) {
  for (int a = 0; a < 3; ++a) {
    const double lo = lo_w[a] - o[a], hi = hi_w[a] - o[a];
    if (std::abs(d[a]) < 1e-12) {
      if (lo > 0 || hi < 0) return false;
      continue;
    }
    const double inv = 1.0 / d[a];
    const double ta = lo * inv, tb = hi * inv;
    t0 = std::max(t0, std::min(ta, tb));
    t1 = std::min(t1, std::max(ta, tb));
    if (t0 > t1) return false;
  }
  return true;
}

// The frame box of points given in the frame (A, b), grown by margin_local per axis.
Scene::FrameBox frame_box(const Mat3d& A, const Vec3d& b, std::initializer_list<Vec3d> lo_hi_pairs_world,
                          const Vec3d& pad_local) {
  Scene::FrameBox f;
  f.A = A;
  f.b = b;
  f.lo = Vec3d::Constant(1e300);
  f.hi = Vec3d::Constant(-1e300);
  for (const Vec3d& p : lo_hi_pairs_world) {
    const Vec3d q = A * p + b;
    f.lo = f.lo.cwiseMin(q);
    f.hi = f.hi.cwiseMax(q);
  }
  f.lo -= pad_local;
  f.hi += pad_local;
  return f;
}

}  // namespace

struct Scene::Rigid {
  RTCScene child = nullptr;
  Vec3d lo_body = Vec3d::Zero(), hi_body = Vec3d::Zero();  // its mesh's bounds
  RTCGeometry instance = nullptr;
  int material = 0;
  Label label = kNoLabel;
  Pose3d T0 = Pose3d::Identity(), T1 = Pose3d::Identity();
  bool visible = true;
};

struct Scene::Person {
  RTCGeometry curves = nullptr;
  std::array<RTCGeometry, kSolidParts.size()> solids{};
  PartMaterials materials{};
  Label label_base = kNoLabel;
  std::array<Pose3d, kBodyPartCount> T0, T1;      // rigid part frames (texture)
  std::array<Eigen::Matrix<double, 3, 4>, kSolidParts.size()> M0, M1;  // scaled solid transforms
  std::array<Aabb, kBodyPartCount> bounds;  // per part, over the exposure
  std::array<FrameBox, kBodyPartCount> frame_boxes;  // per part, over the exposure, in its own frame
  bool visible = false;
};

Scene::Scene() {
  device_ = rtcNewDevice("verbose=0");
  if (!device_) throw std::runtime_error("embree: rtcNewDevice failed");
  rtcSetDeviceErrorFunction(device_, error_callback, &error_);
  top_ = rtcNewScene(device_);
  rtcSetSceneFlags(top_, RTC_SCENE_FLAG_DYNAMIC);
  rtcSetSceneBuildQuality(top_, RTC_BUILD_QUALITY_LOW);
  dynamic_ = rtcNewScene(device_);
  rtcSetSceneFlags(dynamic_, RTC_SCENE_FLAG_DYNAMIC);
  rtcSetSceneBuildQuality(dynamic_, RTC_BUILD_QUALITY_LOW);
  static_ = rtcNewScene(device_);
  rtcSetSceneBuildQuality(static_, RTC_BUILD_QUALITY_HIGH);
  unit_sphere_ = single_mesh_scene(device_, make_sphere(1.0, 3));
  unit_cube_ = single_mesh_scene(device_, make_box(Vec3d(2, 2, 2)));
}

Scene::~Scene() {
  for (auto& r : rigids_) rtcReleaseScene(r->child);
  if (unit_sphere_) rtcReleaseScene(unit_sphere_);
  if (unit_cube_) rtcReleaseScene(unit_cube_);
  if (static_) rtcReleaseScene(static_);
  if (dynamic_) rtcReleaseScene(dynamic_);
  if (top_) rtcReleaseScene(top_);
  if (device_) rtcReleaseDevice(device_);
}

void Scene::add_static(const TriangleMesh& mesh_world, int material, Label label) {
  if (finalized_) throw std::logic_error("Scene::add_static after finalize");
  if (mesh_world.empty()) return;
  RTCGeometry g = make_triangles(device_, mesh_world);
  const unsigned id = rtcAttachGeometry(static_, g);
  rtcReleaseGeometry(g);
  if (id >= static_pieces_.size()) static_pieces_.resize(id + 1);
  static_pieces_[id] = {material, label};
}

int Scene::add_rigid(const TriangleMesh& mesh_body, int material, Label label) {
  if (finalized_) throw std::logic_error("Scene::add_rigid after finalize");
  auto r = std::make_unique<Rigid>();
  r->child = single_mesh_scene(device_, mesh_body);
  RTCBounds b;
  rtcGetSceneBounds(r->child, &b);
  r->lo_body = Vec3d(b.lower_x, b.lower_y, b.lower_z);
  r->hi_body = Vec3d(b.upper_x, b.upper_y, b.upper_z);
  r->material = material;
  r->label = label;
  r->instance = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_INSTANCE);
  rtcSetGeometryInstancedScene(r->instance, r->child);
  rtcSetGeometryTimeStepCount(r->instance, 2);
  rigids_.push_back(std::move(r));
  return int(rigids_.size()) - 1;
}

int Scene::add_person(const PartMaterials& materials, Label label_base) {
  if (finalized_) throw std::logic_error("Scene::add_person after finalize");
  auto p = std::make_unique<Person>();
  p->materials = materials;
  p->label_base = label_base;
  p->curves = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_ROUND_LINEAR_CURVE);
  rtcSetGeometryTimeStepCount(p->curves, 2);
  auto* idx = static_cast<uint32_t*>(rtcSetNewGeometryBuffer(p->curves, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT,
                                                             sizeof(uint32_t), kCapsuleParts.size()));
  for (size_t i = 0; i < kCapsuleParts.size(); ++i) idx[i] = uint32_t(2 * i);
  for (unsigned slot = 0; slot < 2; ++slot) {
    auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(p->curves, RTC_BUFFER_TYPE_VERTEX, slot, RTC_FORMAT_FLOAT4,
                                                          4 * sizeof(float), 2 * kCapsuleParts.size()));
    for (size_t i = 0; i < 2 * kCapsuleParts.size(); ++i) {
      v[4 * i + 0] = 0;
      v[4 * i + 1] = 0;
      v[4 * i + 2] = -100.0f - float(i);
      v[4 * i + 3] = 0.01f;
    }
  }
  for (size_t k = 0; k < kSolidParts.size(); ++k) {
    RTCGeometry g = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_INSTANCE);
    rtcSetGeometryInstancedScene(g, kSolidParts[k] == BodyPart::foot_l || kSolidParts[k] == BodyPart::foot_r
                                        ? unit_cube_ : unit_sphere_);
    rtcSetGeometryTimeStepCount(g, 2);
    p->solids[k] = g;
  }
  people_.push_back(std::move(p));
  return int(people_.size()) - 1;
}

void Scene::finalize() {
  if (finalized_) return;
  rtcCommitScene(static_);
  {
    RTCGeometry inst = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_INSTANCE);
    rtcSetGeometryInstancedScene(inst, static_);
    const float I[12] = {1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0};
    rtcSetGeometryTransform(inst, 0, RTC_FORMAT_FLOAT3X4_COLUMN_MAJOR, I);
    rtcCommitGeometry(inst);
    const unsigned id = rtcAttachGeometry(top_, inst);
    rtcReleaseGeometry(inst);
    entries_.resize(id + 1);
    entries_[id] = {Entry::static_scene, -1, 0};
  }
  const auto attach = [&](RTCGeometry g, Entry e) {
    rtcCommitGeometry(g);
    const unsigned id = rtcAttachGeometry(top_, g);
    rtcAttachGeometryByID(dynamic_, g, id);
    rtcReleaseGeometry(g);
    if (id >= entries_.size()) entries_.resize(id + 1);
    entries_[id] = e;
    rtcDisableGeometry(g);
  };
  for (size_t i = 0; i < rigids_.size(); ++i) {
    set_rigid(int(i), Pose3d::Identity(), Pose3d::Identity(), false);
    attach(rigids_[i]->instance, {Entry::rigid, int(i), 0});
  }
  for (size_t i = 0; i < people_.size(); ++i) {
    auto& p = *people_[i];
    for (size_t k = 0; k < kSolidParts.size(); ++k) {
      const float I[12] = {0.01f, 0, 0, 0, 0.01f, 0, 0, 0, 0.01f, 0, 0, -100};
      for (unsigned t = 0; t < 2; ++t) rtcSetGeometryTransform(p.solids[k], t, RTC_FORMAT_FLOAT3X4_COLUMN_MAJOR, I);
      attach(p.solids[k], {Entry::person_solid, int(i), int(kSolidParts[k])});
    }
    attach(p.curves, {Entry::person_curves, int(i), 0});
  }
  finalized_ = true;
  static std::atomic<uint64_t> next_static_id{1};
  static_id_ = next_static_id.fetch_add(1);
  commit();
  if (!error_.empty()) throw std::runtime_error(error_);
}

void Scene::set_rigid(int handle, const Pose3d& T0, const Pose3d& T1, bool visible) {
  Rigid& r = *rigids_[size_t(handle)];
  r.T0 = T0;
  r.T1 = T1;
  float m[12];
  to_3x4(affine_of(T0, Vec3d::Ones()), m);
  rtcSetGeometryTransform(r.instance, 0, RTC_FORMAT_FLOAT3X4_COLUMN_MAJOR, m);
  to_3x4(affine_of(T1, Vec3d::Ones()), m);
  rtcSetGeometryTransform(r.instance, 1, RTC_FORMAT_FLOAT3X4_COLUMN_MAJOR, m);
  rtcCommitGeometry(r.instance);
  if (finalized_ && visible != r.visible) visible ? rtcEnableGeometry(r.instance) : rtcDisableGeometry(r.instance);
  r.visible = visible;
}

void Scene::set_person(int handle, const BodyPose& pose0, const BodyPose& pose1, bool visible) {
  Person& p = *people_[size_t(handle)];
  if (visible) {
    const BodyPose* poses[2] = {&pose0, &pose1};
    for (auto& b : p.bounds) b = empty_box();
    for (unsigned t = 0; t < 2; ++t) {
      auto* v = static_cast<float*>(rtcGetGeometryBufferData(p.curves, RTC_BUFFER_TYPE_VERTEX, t));
      for (size_t i = 0; i < kCapsuleParts.size(); ++i) {
        const BodyPrimitive& c = (*poses[t])[kCapsuleParts[i]];
        for (int k = 0; k < 3; ++k) {
          v[8 * i + size_t(k)] = float(c.a_m[k]);
          v[8 * i + 4 + size_t(k)] = float(c.b_m[k]);
        }
        v[8 * i + 3] = v[8 * i + 7] = float(c.radius_m);
        Aabb& b = p.bounds[size_t(kCapsuleParts[i])];
        for (const Vec3d& e : {c.a_m, c.b_m}) {
          b.min_m = b.min_m.cwiseMin(e - Vec3d::Constant(c.radius_m));
          b.max_m = b.max_m.cwiseMax(e + Vec3d::Constant(c.radius_m));
        }
      }
      rtcUpdateGeometryBuffer(p.curves, RTC_BUFFER_TYPE_VERTEX, t);
      for (size_t k = 0; k < kSolidParts.size(); ++k) {
        const BodyPrimitive& s = (*poses[t])[kSolidParts[k]];
        auto& M = t == 0 ? p.M0[k] : p.M1[k];
        M = affine_of(s.T_world_part, s.half_extent_m);
        float m[12];
        to_3x4(M, m);
        rtcSetGeometryTransform(p.solids[k], t, RTC_FORMAT_FLOAT3X4_COLUMN_MAJOR, m);
        add_corners(M, Vec3d::Constant(-1), Vec3d::Constant(1), p.bounds[size_t(kSolidParts[k])]);
      }
      for (int i = 0; i < kBodyPartCount; ++i) (t == 0 ? p.T0 : p.T1)[size_t(i)] = poses[t]->parts[size_t(i)].T_world_part;
    }
    // Frame boxes. Capsules: along the start pose's axis; both poses' segments +- radius.
    constexpr double kMargin_m = 1e-3;
    for (size_t i = 0; i < kCapsuleParts.size(); ++i) {
      const BodyPrimitive& c0 = pose0[kCapsuleParts[i]];
      const BodyPrimitive& c1 = pose1[kCapsuleParts[i]];
      const Vec3d axis = c0.b_m - c0.a_m;
      Mat3d B = Mat3d::Identity();  // rows: the frame's axes
      if (axis.norm() > 1e-9) {
        const Vec3d e = axis.normalized();
        const Vec3d any = std::abs(e.x()) < 0.9 ? Vec3d::UnitX() : Vec3d::UnitY();
        const Vec3d n1 = e.cross(any).normalized(), n2 = e.cross(n1);
        B.row(0) = e.transpose();
        B.row(1) = n1.transpose();
        B.row(2) = n2.transpose();
      }
      const double r = std::max(c0.radius_m, c1.radius_m) + kMargin_m;
      p.frame_boxes[size_t(kCapsuleParts[i])] =
          frame_box(B, -(B * c0.a_m), {c0.a_m, c0.b_m, c1.a_m, c1.b_m}, Vec3d::Constant(r));
    }
    // Ellipsoids and feet: the unit sphere / cube [-1, 1]^3 of the start pose's scaled frame,
    // and the end pose's cube corners in it.
    for (size_t k = 0; k < kSolidParts.size(); ++k) {
      const Mat3d L0 = p.M0[k].leftCols<3>();
      const Mat3d A = L0.inverse();
      const Vec3d b = -(A * p.M0[k].col(3));
      FrameBox f;
      f.A = A;
      f.b = b;
      f.lo = Vec3d::Constant(-1);
      f.hi = Vec3d::Constant(1);
      for (int c = 0; c < 8; ++c) {
        const Vec3d u(c & 1 ? 1 : -1, c & 2 ? 1 : -1, c & 4 ? 1 : -1);
        const Vec3d q = A * (p.M1[k].leftCols<3>() * u + p.M1[k].col(3)) + b;
        f.lo = f.lo.cwiseMin(q);
        f.hi = f.hi.cwiseMax(q);
      }
      for (int a = 0; a < 3; ++a) {
        const double pad = kMargin_m / std::max(L0.col(a).norm(), 1e-9);
        f.lo[a] -= pad;
        f.hi[a] += pad;
      }
      p.frame_boxes[size_t(kSolidParts[k])] = f;
    }
    rtcCommitGeometry(p.curves);
    for (auto g : p.solids) rtcCommitGeometry(g);
  }
  if (visible != p.visible) {
    const auto toggle = [&](RTCGeometry g) { visible ? rtcEnableGeometry(g) : rtcDisableGeometry(g); };
    toggle(p.curves);
    for (auto g : p.solids) toggle(g);
    p.visible = visible;
  }
}

void Scene::commit() {
  rtcCommitScene(top_);
  rtcCommitScene(dynamic_);
  // Linear motion blur moves every point of a body on a line between its two poses, so the
  // box of both poses holds the body throughout the exposure.
  dynamic_bounds_.clear();
  dynamic_frame_boxes_.clear();
  constexpr double kMargin_m = 1e-3;  // against Embree's single-precision geometry
  for (const auto& r : rigids_) {
    if (!r->visible) continue;
    Aabb b = empty_box();
    for (const Pose3d* T : {&r->T0, &r->T1}) add_corners(affine_of(*T, Vec3d::Ones()), r->lo_body, r->hi_body, b);
    dynamic_bounds_.push_back(b);
    // In the body frame at the start: the mesh bounds and the corners of its end pose.
    const Mat3d A = r->T0.linear().transpose();
    const Vec3d t = -(A * r->T0.translation());
    FrameBox f;
    f.A = A;
    f.b = t;
    f.lo = r->lo_body;
    f.hi = r->hi_body;
    const Eigen::Matrix<double, 3, 4> M1 = affine_of(r->T1, Vec3d::Ones());
    for (int c = 0; c < 8; ++c) {
      const Vec3d p(c & 1 ? r->hi_body.x() : r->lo_body.x(), c & 2 ? r->hi_body.y() : r->lo_body.y(),
                    c & 4 ? r->hi_body.z() : r->lo_body.z());
      const Vec3d q = A * (M1.leftCols<3>() * p + M1.col(3)) + t;
      f.lo = f.lo.cwiseMin(q);
      f.hi = f.hi.cwiseMax(q);
    }
    f.lo -= Vec3d::Constant(kMargin_m);
    f.hi += Vec3d::Constant(kMargin_m);
    dynamic_frame_boxes_.push_back(f);
  }
  for (const auto& p : people_)
    if (p->visible)
      for (size_t k = 0; k < p->bounds.size(); ++k)
        if (p->bounds[k].min_m.x() <= p->bounds[k].max_m.x()) {
          dynamic_bounds_.push_back(p->bounds[k]);
          dynamic_frame_boxes_.push_back(p->frame_boxes[k]);
        }
}

Pose3d Scene::interpolate(const Pose3d& a, const Pose3d& b, float time) const {
  Pose3d T;
  T.matrix() = (1.0 - double(time)) * a.matrix() + double(time) * b.matrix();
  return T;
}

const Scene::Entry& Scene::entry_of(const RTCRayHit& rh) const {
  const bool top_level = rh.hit.instID[0] == RTC_INVALID_GEOMETRY_ID;
  return entries_[top_level ? rh.hit.geomID : rh.hit.instID[0]];
}

void Scene::evaluate(const RTCRayHit& rh, const Entry& e, Hit& hit, bool with_local) const {
  const Vec3d org(rh.ray.org_x, rh.ray.org_y, rh.ray.org_z);
  const Vec3d dir(rh.ray.dir_x, rh.ray.dir_y, rh.ray.dir_z);
  const float time = rh.ray.time;
  hit.distance_m = rh.ray.tfar;
  hit.p_world_m = org + double(rh.ray.tfar) * dir;
  Vec3d n(rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z);
  switch (e.kind) {
    case Entry::static_scene: {
      const StaticPiece& s = static_pieces_[rh.hit.geomID];
      hit.label = s.label;
      hit.material = s.material;
      hit.p_local_m = hit.p_world_m;
      break;
    }
    case Entry::rigid: {
      const Rigid& r = *rigids_[size_t(e.owner)];
      const Pose3d T = interpolate(r.T0, r.T1, time);
      hit.label = r.label;
      hit.material = r.material;
      if (with_local) hit.p_local_m = T.inverse(Eigen::Affine) * hit.p_world_m;
      n = T.linear() * n;
      break;
    }
    case Entry::person_solid:
    case Entry::person_curves: {
      const Person& p = *people_[size_t(e.owner)];
      int part = e.part;
      if (e.kind == Entry::person_curves) {
        part = int(kCapsuleParts[rh.hit.primID]);
      } else {
        size_t k = 0;
        while (kSolidParts[k] != BodyPart(part)) ++k;
        const Eigen::Matrix<double, 3, 4> M = (1.0 - double(time)) * p.M0[k] + double(time) * p.M1[k];
        n = M.leftCols<3>().inverse().transpose() * n;
      }
      hit.label = p.label_base | Label(part);
      hit.material = p.materials[size_t(part)];
      if (with_local) {
        const Pose3d T = interpolate(p.T0[size_t(part)], p.T1[size_t(part)], time);
        hit.p_local_m = T.inverse(Eigen::Affine) * hit.p_world_m;
      }
      break;
    }
  }
  const double len = n.norm();
  n = len > 0 ? Vec3d(n / len) : Vec3d(-dir);
  if (n.dot(dir) > 0) n = -n;
  hit.normal_world = n;
}

bool Scene::trace(RTCScene scene, const Vec3d& org, const Vec3d& dir, double tnear, double tfar, float time,
                  const Entry* entry, Hit& hit, bool with_local) const {
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  RTCRayHit rh;
  init_ray(rh, org, dir, tnear, tfar, time);
  rtcIntersect1(scene, &ctx, &rh);
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return false;
  evaluate(rh, entry ? *entry : entry_of(rh), hit, with_local);
  return true;
}

bool Scene::intersect(const Vec3d& org, const Vec3d& dir, double tnear, double tfar, float time, Hit& hit,
                      bool with_local) const {
  return trace(top_, org, dir, tnear, tfar, time, nullptr, hit, with_local);
}

bool Scene::intersect_static(const Vec3d& org, const Vec3d& dir, double tnear, double tfar, Hit& hit,
                             bool with_local) const {
  static const Entry kStatic{Entry::static_scene, -1, 0};
  return trace(static_, org, dir, tnear, tfar, 0.0f, &kStatic, hit, with_local);
}

bool Scene::intersect_dynamic(const Vec3d& org, const Vec3d& dir, double tnear, double tfar, float time, Hit& hit,
                              bool with_local) const {
  return trace(dynamic_, org, dir, tnear, tfar, time, nullptr, hit, with_local);
}

bool Scene::may_meet_dynamic_box(int i, const Vec3d& org, const Vec3d& dir, double tnear, double tfar) const {
  constexpr double kMargin_m = 1e-3;
  const Aabb& b = dynamic_bounds_[size_t(i)];
  const double t0 = tnear - kMargin_m, t1 = tfar + kMargin_m;
  if (!ray_meets_box(org, dir, t0, t1, b.min_m - Vec3d::Constant(kMargin_m), b.max_m + Vec3d::Constant(kMargin_m)))
    return false;
  const FrameBox& f = dynamic_frame_boxes_[size_t(i)];
  return ray_meets_box(f.A * org + f.b, f.A * dir, t0, t1, f.lo, f.hi);
}

bool Scene::may_meet_dynamic(const Vec3d& org, const Vec3d& dir, double tnear, double tfar) const {
  for (int i = 0; i < int(dynamic_bounds_.size()); ++i)
    if (may_meet_dynamic_box(i, org, dir, tnear, tfar)) return true;
  return false;
}

bool Scene::intersect_split(const Vec3d& org, const Vec3d& dir, double tnear, double tfar, float time, Hit& hit,
                            bool with_local) const {
  const bool s = intersect_static(org, dir, tnear, tfar, hit, with_local);
  // hit.distance_m is a float: the dynamic trace ends exactly where the static hit lies.
  return intersect_dynamic(org, dir, tnear, s ? double(hit.distance_m) : tfar, time, hit, with_local) || s;
}

bool Scene::intersect_distance(const Vec3d& org, const Vec3d& dir, double tnear, double tfar, float time,
                               float& distance_m, Label& label) const {
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  RTCRayHit rh;
  init_ray(rh, org, dir, tnear, tfar, time);
  rtcIntersect1(top_, &ctx, &rh);
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return false;
  distance_m = rh.ray.tfar;
  const Entry& e = entry_of(rh);
  switch (e.kind) {
    case Entry::static_scene: label = static_pieces_[rh.hit.geomID].label; break;
    case Entry::rigid: label = rigids_[size_t(e.owner)]->label; break;
    case Entry::person_solid: label = people_[size_t(e.owner)]->label_base | Label(e.part); break;
    case Entry::person_curves:
      label = people_[size_t(e.owner)]->label_base | Label(kCapsuleParts[rh.hit.primID]);
      break;
  }
  return true;
}

namespace {
bool occluded_in(RTCScene scene, const Vec3d& org, const Vec3d& dir, double tnear, double tfar, float time) {
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  RTCRay r;
  r.org_x = float(org.x());
  r.org_y = float(org.y());
  r.org_z = float(org.z());
  r.dir_x = float(dir.x());
  r.dir_y = float(dir.y());
  r.dir_z = float(dir.z());
  r.tnear = float(tnear);
  r.tfar = float(tfar);
  r.time = time;
  r.mask = 0xffffffffu;
  r.id = 0;
  r.flags = 0;
  rtcOccluded1(scene, &ctx, &r);
  return r.tfar < 0;  // Embree sets tfar = -inf on a hit
}
}  // namespace

bool Scene::occluded(const Vec3d& org, const Vec3d& dir, double tnear, double tfar, float time) const {
  return occluded_in(top_, org, dir, tnear, tfar, time);
}

bool Scene::occluded_static(const Vec3d& org, const Vec3d& dir, double tnear, double tfar) const {
  return occluded_in(static_, org, dir, tnear, tfar, 0.0f);
}

bool Scene::occluded_dynamic(const Vec3d& org, const Vec3d& dir, double tnear, double tfar, float time) const {
  return occluded_in(dynamic_, org, dir, tnear, tfar, time);
}

}  // namespace cellguard::sim
