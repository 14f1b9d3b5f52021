#pragma once
// The ray-traced world: an Embree 3 scene holding static geometry (built once, high quality
// BVH), rigid moving bodies (robot links, carts: instances of a mesh whose BVH is built once;
// only the 3x4 transforms change per step) and people (round linear curves = capsules for
// limbs, instanced unit spheres and cubes for head, trunk, hands and feet). Each capture sets
// every dynamic body's pose at the start and at the end of the exposure and commits; Embree's
// linear motion blur then gives every ray its own time inside the exposure.
//
// Besides the full top-level scene, the dynamic bodies (robot links, tools, moving objects,
// people) also form a dynamic-only top-level scene that shares their geometries. The static
// scene does not depend on time, so a camera that samples one ray at several times can trace
// the static scene once and re-trace only the dynamic bodies, up to the static hit, per time:
// intersect_split() is that fast path for one ray and gives the same closest hit as
// intersect() (the reference; tested to agree exactly in distance).
#include <embree3/rtcore.h>

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "core/geometry.hpp"
#include "robot/mesh.hpp"
#include "sim/human.hpp"
#include "sim/labels.hpp"
#include "sim/material.hpp"

namespace cellguard::sim {

struct Hit {
  float distance_m = 0;        // along the (unit) ray
  Label label = kNoLabel;
  int material = -1;
  Vec3d p_world_m = Vec3d::Zero();
  Vec3d p_local_m = Vec3d::Zero();  // in the hit body's rigid frame (texture coordinates)
  Vec3d normal_world = Vec3d::UnitZ();  // unit, facing the ray origin
};

// Materials a person wears, per body part (indices into the MaterialLibrary).
using PartMaterials = std::array<int, kBodyPartCount>;

class Scene {
 public:
  Scene();
  ~Scene();
  Scene(const Scene&) = delete;
  Scene& operator=(const Scene&) = delete;

  // --- building (before finalize) ---
  void add_static(const TriangleMesh& mesh_world, int material, Label label);
  // A rigid body whose mesh is given in its own frame; returns its handle.
  int add_rigid(const TriangleMesh& mesh_body, int material, Label label);
  // A person; returns its handle.
  int add_person(const PartMaterials& materials, Label label_base);
  void finalize();

  // --- per capture (single-threaded) ---
  // Poses at the start (time 0) and end (time 1) of the exposure.
  void set_rigid(int handle, const Pose3d& T_world_body0, const Pose3d& T_world_body1, bool visible = true);
  void set_person(int handle, const BodyPose& pose0, const BodyPose& pose1, bool visible);
  void commit();

  // --- tracing (thread-safe after commit) ---
  // dir_world must be unit length; time in [0, 1] across the exposure.
  // with_local: also compute hit.p_local_m (texture coordinates; costs a matrix inverse).
  bool intersect(const Vec3d& org, const Vec3d& dir_world, double tnear_m, double tfar_m, float time, Hit& hit,
                 bool with_local = true) const;
  // Distance only (no surface evaluation); returns false on a miss.
  bool intersect_distance(const Vec3d& org, const Vec3d& dir_world, double tnear_m, double tfar_m, float time,
                          float& distance_m, Label& label) const;
  bool occluded(const Vec3d& org, const Vec3d& dir_world, double tnear_m, double tfar_m, float time) const;

  // The static scene alone (time-independent), and the dynamic bodies alone at `time`.
  bool intersect_static(const Vec3d& org, const Vec3d& dir_world, double tnear_m, double tfar_m, Hit& hit,
                        bool with_local = true) const;
  bool intersect_dynamic(const Vec3d& org, const Vec3d& dir_world, double tnear_m, double tfar_m, float time,
                         Hit& hit, bool with_local = true) const;
  bool occluded_static(const Vec3d& org, const Vec3d& dir_world, double tnear_m, double tfar_m) const;
  bool occluded_dynamic(const Vec3d& org, const Vec3d& dir_world, double tnear_m, double tfar_m, float time) const;
  // Same closest hit as intersect(): the static scene, then the dynamic bodies up to its hit
  // (a dynamic body exactly at the static hit's distance wins the tie).
  bool intersect_split(const Vec3d& org, const Vec3d& dir_world, double tnear_m, double tfar_m, float time,
                       Hit& hit, bool with_local = true) const;

  // World boxes that hold the enabled dynamic bodies throughout the exposure (as of the last
  // commit): a ray that meets none of them sees the static scene only.
  const std::vector<Aabb>& dynamic_bounds() const { return dynamic_bounds_; }
  // Could the ray meet a dynamic body between tnear and tfar? False only when it misses every
  // box of dynamic_bounds() (enlarged by a millimetre against single-precision rounding).
  bool may_meet_dynamic(const Vec3d& org, const Vec3d& dir_world, double tnear_m, double tfar_m) const;
  // The same for body i of dynamic_bounds() alone: its world box, then a tighter box in the
  // body's own frame at the exposure start (rigid bodies: the mesh bounds; capsules: along
  // their axis; ellipsoids and feet: their scaled frame) that holds the body at both poses and
  // hence throughout the exposure (linear motion blur moves each point on the segment
  // between its two poses).
  bool may_meet_dynamic_box(int i, const Vec3d& org, const Vec3d& dir_world, double tnear_m, double tfar_m) const;

  // A box [lo, hi] in an affine frame: local = A * world + b.
  struct FrameBox {
    Mat3d A = Mat3d::Identity();
    Vec3d b = Vec3d::Zero(), lo = Vec3d::Zero(), hi = Vec3d::Zero();
  };

  // Unique per finalized scene (0 before finalize): the static geometry never changes after
  // finalize, so (static_id, sensor pose) keys the cameras' caches of static traces.
  uint64_t static_id() const { return static_id_; }

  int rigid_count() const { return int(rigids_.size()); }
  int person_count() const { return int(people_.size()); }
  // Last Embree error message, empty if none.
  const std::string& error() const { return error_; }

 private:
  struct Rigid;
  struct Person;
  // What a top-level geometry id stands for.
  struct Entry {
    enum Kind : uint8_t { static_scene, rigid, person_curves, person_solid } kind = static_scene;
    int owner = -1;     // rigid or person index
    int part = 0;       // person part for person_solid
  };
  struct StaticPiece {
    int material;
    Label label;
  };

  // What the hit of a ray traced in top_ or dynamic_ (whose geometry ids agree) stands for.
  const Entry& entry_of(const RTCRayHit& rh) const;
  void evaluate(const RTCRayHit& rh, const Entry& e, Hit& hit, bool with_local) const;
  // First hit in `scene` (one of top_, static_, dynamic_); `entry`: the hit's entry, or null
  // to look it up by geometry id.
  bool trace(RTCScene scene, const Vec3d& org, const Vec3d& dir, double tnear, double tfar, float time,
             const Entry* entry, Hit& hit, bool with_local) const;
  Pose3d interpolate(const Pose3d& a, const Pose3d& b, float time) const;

  RTCDevice device_ = nullptr;
  RTCScene top_ = nullptr;
  RTCScene static_ = nullptr;
  RTCScene dynamic_ = nullptr;              // the dynamic geometries of top_, same geometry ids
  RTCScene unit_sphere_ = nullptr;
  RTCScene unit_cube_ = nullptr;
  std::vector<StaticPiece> static_pieces_;  // by geometry id in static_
  std::vector<std::unique_ptr<Rigid>> rigids_;
  std::vector<std::unique_ptr<Person>> people_;
  std::vector<Entry> entries_;              // by geometry id in top_
  std::vector<Aabb> dynamic_bounds_;
  std::vector<FrameBox> dynamic_frame_boxes_;  // same order
  bool finalized_ = false;
  uint64_t static_id_ = 0;
  std::string error_;
};

}  // namespace cellguard::sim
