#include "robot/danger_zone.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "robot/internal/arc_sweep.hpp"
#include "robot/internal/bit_ops.hpp"

namespace cellguard {

using robot_internal::Box;

JointInterval reachable_interval(double q0, double qd0, double max_velocity, double max_accel,
                                 double lower, double upper, double horizon_s) {
  const double v = std::max(max_velocity, std::abs(qd0));
  const double a = max_accel, T = std::max(horizon_s, 0.0);
  // Highest position at time t: full acceleration until the speed limit, then cruise.
  // It is convex in t, so its maximum over [0, T] is at t = 0 or t = T.
  auto extreme = [&](double v0) {
    const double t1 = (v - v0) / a;
    if (T <= t1) return v0 * T + 0.5 * a * T * T;
    return v0 * t1 + 0.5 * a * t1 * t1 + v * (T - t1);
  };
  const double up = q0 + std::max(0.0, extreme(qd0));
  const double down = q0 - std::max(0.0, extreme(-qd0));
  // The robot never leaves its limits (a measured q0 outside them widens them).
  return {std::max(down, std::min(lower, q0)), std::min(up, std::max(upper, q0))};
}

void joint_intervals(const RobotModel& model, std::span<const double> q, std::span<const double> qd,
                     double horizon_s, RobotData& data) {
  const auto& joints = model.joints();
  for (size_t i = 0; i < joints.size(); ++i) {
    const Joint& j = joints[i];
    const Joint& d = j.is_mimic ? joints[size_t(model.dof_joints()[size_t(j.q_index)])] : j;
    const size_t k = size_t(j.q_index);
    const JointInterval r =
        reachable_interval(q[k], qd[k], d.max_velocity, d.max_accel, d.lower, d.upper, horizon_s);
    const double a = j.value(r.lo), b = j.value(r.hi);
    data.joint_interval[i] = {std::min(a, b), std::max(a, b)};
  }
}

namespace {

// A quarter model cell between samples: with the cloud radius (half a cell diagonal,
// 0.866 c) the error ball stays below one cell (0.991 c), so a sample's cell dilated by
// its 26 neighbours covers everything the continuous motion can touch.
constexpr double kStepFraction = 0.25;
constexpr double kEpsilon_m = 2e-5;

struct Stage {
  bool prismatic = false;
  Vec3d u = Vec3d::UnitZ();  // world axis
  Vec3d a = Vec3d::Zero();   // world point on the axis
  double d0 = 0, width = 0;  // motion range relative to the current pose
  int n = 0;                 // samples 0..n
  double step_m = 0;         // max allowed point motion between samples
  double dmax = 0;
};

double axis_distance(const Stage& s, const Vec3d& p) {
  return s.prismatic ? 1.0 : (p - s.a).cross(s.u).norm();
}

void make_samples(const Stage& s, const GridGeometry& mg, RobotData& d) {
  const double inv_c = 1.0 / mg.voxel_size_m();
  for (int i = 0; i <= s.n; ++i) {
    const double th = s.d0 + (s.n ? s.width * i / s.n : 0.0);
    Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
    Vec3d t = s.u * th;
    if (!s.prismatic) {
      R = Eigen::AngleAxisd(th, s.u).toRotationMatrix();
      t = s.a - R * s.a;
    }
    Eigen::Matrix<float, 3, 4> M;
    M.leftCols<3>() = (R * inv_c).cast<float>();
    M.col(3) = ((t - mg.origin_m()) * inv_c).cast<float>();
    d.sample_T[size_t(i)] = M;
  }
}

// The previous sweep, kept as the simple twin of the fast one (reference_swept_zone):
// one rotation matrix per stage sample, each point uses every stride-th of them.
class Sweeper {
 public:
  Sweeper(RobotData& d)
      : d_(d), g_(d.model_geometry), words_(d.hits.words()), wpr_(d.hits.words_per_row()),
        dims_(g_.dims().cast<float>()) {}

  void set_stage(const Stage& s) {
    s_ = s;
    make_samples(s_, g_, d_);
    // How far a point 1 m from the axis moves per sample index.
    per_index_ = s_.n ? s_.width / s_.n : 0.0;
  }

  // Samples the point's motion so that it moves at most step_m between samples: the
  // stride over the stage's samples follows the point's own lever arm.
  void sweep(const Vec3f& p_world) {
    int stride = 1;
    if (!s_.prismatic) {
      const double move = axis_distance(s_, p_world.cast<double>()) * per_index_;
      const double ratio = move > 0 ? s_.step_m / move : double(s_.n);
      stride = ratio >= s_.n ? std::max(s_.n, 1) : std::max(int(ratio), 1);
    }
    for (int i = 0; i < s_.n; i += stride) hit(i, p_world);
    hit(s_.n, p_world);
  }

  Box box() const {
    if (lo_.x() > hi_.x()) return robot_internal::empty_box();
    return {lo_.x(), lo_.y(), lo_.z(), hi_.x(), hi_.y(), hi_.z()};
  }
  int64_t outside = 0;

 private:
  void hit(int i, const Vec3f& p) {
    const auto& M = d_.sample_T[size_t(i)];
    const Vec3f f = M.leftCols<3>() * p + M.col(3);  // model-cell units
    if (!((f.array() >= 0.f).all() && (f.array() < dims_.array()).all())) {
      ++outside;  // cannot happen: the grid holds the robot's reach (tests check)
      return;
    }
    const Vec3i v = f.cast<int>();  // truncation == floor for f >= 0
    words_[(int64_t(v.y()) + int64_t(g_.ny()) * v.z()) * wpr_ + (v.x() >> 6)] |= 1ull << (v.x() & 63);
    lo_ = lo_.cwiseMin(v);
    hi_ = hi_.cwiseMax(v);
  }

  RobotData& d_;
  const GridGeometry& g_;
  uint64_t* words_;
  int64_t wpr_;
  Vec3f dims_;
  Vec3i lo_ = Vec3i::Constant(std::numeric_limits<int>::max());
  Vec3i hi_ = Vec3i::Constant(std::numeric_limits<int>::min());
  Stage s_;
  double per_index_ = 0;
};

// World corners of a box of model cells.
template <class F>
void for_box_corners(const GridGeometry& g, const Box& b, F&& f) {
  for (int k = 0; k < 8; ++k) {
    const Vec3i c((k & 1) ? b[3] + 1 : b[0], (k & 2) ? b[4] + 1 : b[1], (k & 4) ? b[5] + 1 : b[2]);
    f(g.min_corner_of(c));
  }
}

// with_samples: also the stage's sample count n (from the farthest point), which only the
// reference sweep uses; the fast sweep counts each point's own steps and skips the scan.
Stage make_stage(const RobotModel& model, const RobotData& d, int link, bool with_samples = true) {
  Stage s;
  const Link& l = model.links()[size_t(link)];
  s.step_m = kStepFraction * model.model_cell_m();
  if (l.joint < 0) return s;  // the root does not move
  const Joint& j = model.joints()[size_t(l.joint)];
  const Pose3d& T = d.T_world_link[size_t(link)];
  s.prismatic = j.type == JointType::prismatic;
  s.u = T.linear() * j.axis;
  s.a = T.translation();
  const JointInterval& iv = d.joint_interval[size_t(l.joint)];
  const double v = d.joint_q[size_t(l.joint)];
  s.d0 = iv.lo - v;
  s.width = iv.hi - iv.lo;
  if (!s.prismatic && s.width >= 2 * M_PI) s.d0 = -M_PI, s.width = 2 * M_PI;
  if (!with_samples) return s;
  // Largest lever arm among the stage's points: exact for link and tool clouds, the
  // corners of the accumulator's box for the swept children (distance to an axis is
  // convex, so a box's farthest point is a corner).
  double dmax = 0;
  auto consider = [&](const Vec3d& p) { dmax = std::max(dmax, axis_distance(s, p)); };
  for (const Vec3f& p : l.voxels.points_m) consider(T * p.cast<double>());
  for (size_t t = 0; t < model.tools().size(); ++t)
    if (d.tool_attached[t] && model.tools()[t].link == link)
      for (const Vec3f& p : model.tools()[t].voxels.points_m) consider(T * p.cast<double>());
  const int slot = d.slot_of_link[size_t(link)];
  if (slot >= 0 && !robot_internal::is_empty(d.slot_box[size_t(slot)]))
    for_box_corners(d.model_geometry, d.slot_box[size_t(slot)], consider);
  s.dmax = dmax;
  const double travel = s.prismatic ? s.width : s.width * dmax;
  s.n = travel > 0 ? int(std::ceil(travel / s.step_m)) : 0;
  s.n = std::min<int>(s.n, int(d.sample_T.size()) - 1);
  return s;
}

// Sweeps one link (its cloud, its attached tools, its accumulated children) through
// its joint's interval into the accumulator of `dst_slot` (reference twin).
void reference_sweep_link(const RobotModel& model, RobotData& d, int link, int dst_slot) {
  const Stage s = make_stage(model, d, link);
  Sweeper sw(d);
  sw.set_stage(s);
  const Eigen::Isometry3f T = d.T_world_link[size_t(link)].cast<float>();
  const VoxelModel& vm = model.links()[size_t(link)].voxels;
  for (int i = 0; i < vm.shell_count; ++i) sw.sweep(T * vm.points_m[size_t(i)]);
  for (size_t t = 0; t < model.tools().size(); ++t)
    if (d.tool_attached[t] && model.tools()[t].link == link) {
      const VoxelModel& tv = model.tools()[t].voxels;
      for (int i = 0; i < tv.shell_count; ++i) sw.sweep(T * tv.points_m[size_t(i)]);
    }
  const int src = d.slot_of_link[size_t(link)];
  if (link != 0 && src >= 0) {
    const GridGeometry& g = d.model_geometry;
    const Vec3f o = (g.origin_m() + Vec3d::Constant(0.5 * g.voxel_size_m())).cast<float>();
    const float c = float(g.voxel_size_m());
    // Only the outer boundary of the children's swept volume needs sweeping: fill its
    // cavities first so that their walls are not swept as well.
    Box& box = d.slot_box[size_t(src)];
    box = robot_internal::expand(box, 1, g);
    robot_internal::fill_cavities(d.slots[size_t(src)], box, d.tmp);
    robot_internal::clear_box(d.tmp, box);
    robot_internal::for_each_boundary(d.slots[size_t(src)], d.slot_box[size_t(src)], [&](int x, int y, int z) {
      sw.sweep(o + c * Vec3f(float(x), float(y), float(z)));
    });
    robot_internal::clear_box(d.slots[size_t(src)], d.slot_box[size_t(src)]);
    d.slot_box[size_t(src)] = robot_internal::empty_box();
  }
  d.sweep_outside += sw.outside;
  const Box written = robot_internal::dilate26_or(d.hits, sw.box(), d.tmp, d.slots[size_t(dst_slot)]);
  robot_internal::unite(d.slot_box[size_t(dst_slot)], written);
  robot_internal::clear_box(d.hits, sw.box());
}

// The fast sweep. Each point is sampled at its own count of equal steps (its arc at most
// a quarter cell per step, the rotation advanced by a recurrence), and a boundary cell of
// the children's solid that the motion carries into the solid's interior is sampled only
// over the first (or last) step of the range: the rest of its path lies inside the swept
// set (see robot_internal::classify_shortcut), whose boundary stays covered, and the
// cavity fill recovers the inside.
constexpr int kLadder = 48;      // shortcut steps width / 2^j, j = 1..kLadder-1
constexpr int kMaxColumn = 2048;  // grid layers for the per-column sweep

void sweep_link(const RobotModel& model, RobotData& d, int link, int dst_slot) {
  using namespace robot_internal;
  const Stage st = make_stage(model, d, link, false);
  SweepMotion m;
  m.prismatic = st.prismatic, m.u = st.u, m.a = st.a, m.d0 = st.d0, m.width = st.width;
  const GridGeometry& g = d.model_geometry;
  const double c = g.voxel_size_m(), inv_c = 1.0 / c;  // arc_frame's scale, computed once
  const Vec3d origin_m = g.origin_m();
  const Pose3d& T = d.T_world_link[size_t(link)];
  // The step of the reference (a quarter cell), the same error budget: every input point
  // stands for a ball of radius c sqrt(3)/2, every path point is within c/8 of a sample,
  // and a sample's cell dilated by 26 neighbours holds its ball (0.991 c < c).
  m.step_m = st.step_m;
  SampleMarker mk(d.hits);
  const double cos_d0 = std::cos(m.d0), sin_d0 = std::sin(m.d0);
  const uint64_t stamp = ++d.arc_step_stage;
  d.arc_angles_used = 0;
  // cos/sin of the step of n equal steps over the range and the table of the n + 1 angles
  // (cached per n for the stage; a.c == nullptr: no table, the kernels' recurrence gives
  // the same angles).
  auto step_trig = [&](int n, double& cs, double& ss, ArcAngles& a) {
    cs = 1.0, ss = 0.0;
    a = ArcAngles{};
    if (m.prismatic) return;
    if (size_t(n) >= d.arc_step.size()) {
      const double step = n ? m.width / n : 0.0;
      cs = std::cos(step), ss = std::sin(step);
      return;
    }
    if (d.arc_step_stamp[size_t(n)] != stamp) {
      const double step = n ? m.width / n : 0.0;
      if (n) d.arc_step[size_t(n)] = {std::cos(step), std::sin(step)};
      else d.arc_step[size_t(n)] = {1.0, 0.0};
      d.arc_step_stamp[size_t(n)] = stamp;
      d.arc_angles_offset[size_t(n)] = -1;
      const size_t need = size_t(arc_angles_size(n));
      if (d.arc_angles_used + need <= d.arc_angles_c.size()) {
        const size_t o = d.arc_angles_used;
        fill_arc_angles(cos_d0, sin_d0, d.arc_step[size_t(n)][0], d.arc_step[size_t(n)][1], n, &d.arc_angles_c[o],
                        &d.arc_angles_s[o]);
        d.arc_angles_offset[size_t(n)] = int64_t(o);
        d.arc_angles_used += need;
      }
    }
    cs = d.arc_step[size_t(n)][0], ss = d.arc_step[size_t(n)][1];
    const int64_t o = d.arc_angles_offset[size_t(n)];
    if (o >= 0) a = ArcAngles{&d.arc_angles_c[size_t(o)], &d.arc_angles_s[size_t(o)], n};
  };
  // A point's whole range in n equal steps.
  auto sweep_full = [&](const ArcFrame& f) {
    const int n = arc_steps(m, f, m.width);
    double cs, ss;
    ArcAngles a;
    step_trig(n, cs, ss, a);
    if (a.c) mk.mark_rotation(f, a);
    else sample_arc(m, f, cos_d0, sin_d0, cs, ss, m.d0, n ? m.width / n : 0.0, n, mk);
  };
  const VoxelModel& vm = model.links()[size_t(link)].voxels;
  for (int i = 0; i < vm.shell_count; ++i) sweep_full(arc_frame(m, origin_m, inv_c, T * vm.points_m[size_t(i)].cast<double>()));
  for (size_t t = 0; t < model.tools().size(); ++t)
    if (d.tool_attached[t] && model.tools()[t].link == link) {
      const VoxelModel& tv = model.tools()[t].voxels;
      for (int i = 0; i < tv.shell_count; ++i) sweep_full(arc_frame(m, origin_m, inv_c, T * tv.points_m[size_t(i)].cast<double>()));
    }
  const int src = d.slot_of_link[size_t(link)];
  if (link != 0 && src >= 0) {
    BitGrid& acc = d.slots[size_t(src)];
    Box& box = d.slot_box[size_t(src)];
    box = expand(box, 1, g);
    fill_cavities(acc, box, d.tmp);
    clear_box(d.tmp, box);
    const Vec3d o = g.origin_m() + Vec3d::Constant(0.5 * c);
    // Shortcut steps: delta_j = width / 2^j, with its first and last sub-range samples.
    struct Level {
      ShortcutStep step;
      double cos_delta = 1, sin_delta = 0, cos_back = 1, sin_back = 0;
      // The two samples of each direction as angle tables (revolute).
      std::array<float, 4> fwd_c, fwd_s, bwd_c, bwd_s;
      bool ready = false;
      bool z_free = false;  // its masks do not depend on the cell's z (see column_masks_z_free)
    };
    std::array<Level, kLadder> levels;
    auto level = [&](int j) -> const Level& {
      Level& l = levels[size_t(j)];
      if (!l.ready) {
        const double delta = std::ldexp(m.width, -j);
        l.step = make_shortcut_step(m, delta);
        l.cos_delta = std::cos(delta), l.sin_delta = std::sin(delta);
        l.cos_back = std::cos(m.d0 + m.width - delta), l.sin_back = std::sin(m.d0 + m.width - delta);
        fill_arc_angles(cos_d0, sin_d0, l.cos_delta, l.sin_delta, 1, l.fwd_c.data(), l.fwd_s.data());
        fill_arc_angles(l.cos_back, l.sin_back, l.cos_delta, l.sin_delta, 1, l.bwd_c.data(), l.bwd_s.data());
        l.z_free = column_masks_z_free(m, l.step);
        l.ready = true;
      }
      return l;
    };
    // An axis along the grid's z (the base joint of an upright robot): cells of one column
    // share their xy path, so their full sweeps are collected in d.tmp (clear here) and
    // done per column.
    const bool by_column = !m.prismatic && m.u.x() == 0.0 && m.u.y() == 0.0 && g.nz() <= kMaxColumn;
    int64_t boundary = 0, shortcuts = 0, pending = 0;
    // The boundary cells are handled in chunks: first each cell's frame and shortcut level
    // (branch-free, so that the square roots and divisions of consecutive cells overlap),
    // then the classification and the sampling (in the same order as one cell at a time).
    constexpr int kChunk = 128;
    std::array<Vec3i, kChunk> cells;
    std::array<ArcFrame, kChunk> frames;
    std::array<Vec3d, kChunk> w_cells;
    std::array<int, kChunk> levels_of;
    std::array<ShortcutMasks, kChunk> masks;
    std::array<int, kChunk> short_list, full_list;
    std::array<SampleMarker::TwoSamples, kChunk> two;
    int count = 0;
    const uint64_t stage = stamp;
    auto flush = [&] {
      if (by_column) {
        // A column's cells share their level and (for a z-free level) their masks: computed
        // for the first of its cells that the stage meets, the same as for every other.
        for (int i = 0; i < count; ++i) {
          const Vec3i& v = cells[size_t(i)];
          RobotData::ColumnShortcut& e = d.column_shortcut[size_t(v.x()) + size_t(g.nx()) * size_t(v.y())];
          if (e.stage == stage) {
            levels_of[size_t(i)] = e.level, masks[size_t(i)] = {e.forward, e.backward};
            continue;
          }
          const Vec3d p = o + c * Vec3d(double(v.x()), double(v.y()), double(v.z()));
          const ArcFrame f = arc_frame(m, origin_m, inv_c, p);
          const double ratio = (m.width * f.r_m) / m.step_m;
          const int j = std::min(ratio > 1.0 ? shortcut_level(ratio) : 0, kLadder);
          ShortcutMasks k{};
          bool z_free = std::abs(m.u.z()) == 1.0;  // the lever arm (so the level) does not depend on z
          if (j > 0 && j < kLadder) {
            const Level& l = level(j);
            k = shortcut_masks(m, l.step, c, (p - m.a) / c);
            z_free = l.z_free;
          }
          levels_of[size_t(i)] = j, masks[size_t(i)] = k;
          if (z_free) e = {stage, int16_t(j), int8_t(k.forward), int8_t(k.backward)};
        }
      } else {
        for (int i = 0; i < count; ++i) {
          const Vec3i& v = cells[size_t(i)];
          const Vec3d p = o + c * Vec3d(double(v.x()), double(v.y()), double(v.z()));
          frames[size_t(i)] = arc_frame(m, origin_m, inv_c, p);
          w_cells[size_t(i)] = (p - m.a) / c;
          // Smallest j with delta_j * r <= step: one step covers the shortcut's sub-range.
          const double ratio = (m.prismatic ? m.width : m.width * frames[size_t(i)].r_m) / m.step_m;
          levels_of[size_t(i)] = ratio > 1.0 ? shortcut_level(ratio) : 0;
        }
        for (int i = 0; i < count; ++i) {
          const int j = levels_of[size_t(i)];
          masks[size_t(i)] = j > 0 && j < kLadder ? shortcut_masks(m, level(j).step, c, w_cells[size_t(i)]) : ShortcutMasks{};
        }
      }
      // Classify without branching on the outcome (it is close to a coin flip): shortcut
      // cells (with their direction) and full cells go to two lists.
      int n_short = 0, n_full = 0;
      for (int i = 0; i < count; ++i) {
        const Vec3i& v = cells[size_t(i)];
        const ShortcutMasks& k = masks[size_t(i)];
        const uint32_t e27 = k.forward >= 0 || k.backward >= 0 ? empty_neighbours(acc, v.x(), v.y(), v.z()) : 0;
        const Shortcut sc = shortcut_of(k, e27);
        const bool is_short = sc != Shortcut::none;
        short_list[size_t(n_short)] = i | (sc == Shortcut::backward ? 0x10000 : 0);
        full_list[size_t(n_full)] = i;
        n_short += is_short, n_full += !is_short;
      }
      shortcuts += n_short;
      // Revolute shortcut cells: their two samples are marked as one list (mark_two_list).
      int n_two = 0;
      for (int t = 0; t < n_short; ++t) {
        const int i = short_list[size_t(t)] & 0xffff;
        const bool back = short_list[size_t(t)] >> 16;
        const Level& l = level(levels_of[size_t(i)]);
        const float* lc = back ? l.bwd_c.data() : l.fwd_c.data();
        const float* ls = back ? l.bwd_s.data() : l.fwd_s.data();
        if (by_column) {
          const Vec3i& v = cells[size_t(i)];
          frames[size_t(i)] = arc_frame(m, origin_m, inv_c, o + c * Vec3d(double(v.x()), double(v.y()), double(v.z())));
          two[size_t(n_two++)] = {&frames[size_t(i)], lc, ls};
          continue;
        }
        const ArcFrame& f = frames[size_t(i)];
        if (m.prismatic) {
          const double delta = l.step.delta;
          if (!back)
            sample_arc(m, f, cos_d0, sin_d0, l.cos_delta, l.sin_delta, m.d0, delta, 1, mk);
          else
            sample_arc(m, f, l.cos_back, l.sin_back, l.cos_delta, l.sin_delta, m.d0 + m.width - delta, delta, 1, mk);
          continue;
        }
        two[size_t(n_two++)] = {&f, lc, ls};
      }
      mk.mark_two_list(two.data(), n_two);
      for (int t = 0; t < n_full; ++t) {
        const int i = full_list[size_t(t)];
        if (by_column) {
          const Vec3i& v = cells[size_t(i)];
          d.tmp.set(v.x(), v.y(), v.z());
          ++pending;
          continue;
        }
        sweep_full(frames[size_t(i)]);
      }
      count = 0;
    };
    for_each_boundary(acc, box, [&](int x, int y, int z) {
      ++boundary;
      cells[size_t(count++)] = Vec3i(x, y, z);
      if (count == kChunk) flush();
    });
    flush();
    if (pending) {
      std::array<int, kMaxColumn> zs;
      const int w0 = box[0] >> 6, w1 = box[3] >> 6;
      std::array<int, kMaxColumn> lz;  // layers with a pending cell in word w of row y
      std::array<uint64_t, kMaxColumn> lw;
      std::array<int, kMaxColumn> gz;  // the layer list of the columns in the plane
      int gk = 0;
      uint64_t* const plane = d.column_plane.data();
      SampleMarker::PlaneBox pb = SampleMarker::empty_plane_box();
      for (int y = box[1]; y <= box[4]; ++y)
        for (int w = w0; w <= w1; ++w) {
          uint64_t any = 0;
          int layers = 0;
          for (int z = box[2]; z <= box[5]; ++z) {
            const uint64_t bits = d.tmp.row(y, z)[w];
            any |= bits;
            lz[size_t(layers)] = z, lw[size_t(layers)] = bits;
            layers += bits != 0;
          }
          while (any) {
            const int x = w * 64 + std::countr_zero(any);
            any &= any - 1;
            int k = 0;
            for (int i = 0; i < layers; ++i) {  // branch-free: the bits are close to random
              zs[size_t(k)] = lz[size_t(i)];
              k += int((lw[size_t(i)] >> (x & 63)) & 1u);
            }
            const ArcFrame f = arc_frame(m, origin_m, inv_c, o + c * Vec3d(double(x), double(y), double(zs[0])));
            const int n = arc_steps(m, f, m.width);
            double cs, ss;
            ArcAngles a;
            step_trig(n, cs, ss, a);
            if (!a.c) {
              mk.mark_rotation_column(f, cos_d0, sin_d0, cs, ss, n, zs.data(), k);
            } else if (k == 1) {
              mk.mark_rotation_column(f, a, zs.data(), k);
            } else {
              // Several layers: through the plane, one flush per run of columns with the
              // same layer list.
              if (k != gk || !std::equal(zs.begin(), zs.begin() + k, gz.begin())) {
                mk.flush_plane(plane, pb, gz.data(), gk);
                std::copy(zs.begin(), zs.begin() + k, gz.begin());
                gk = k;
              }
              mk.mark_plane(f, a, k, plane, pb);
            }
          }
        }
      mk.flush_plane(plane, pb, gz.data(), gk);
      clear_box(d.tmp, box);
    }
    d.sweep_boundary_cells += boundary;
    d.sweep_shortcut_cells += shortcuts;
    clear_box(acc, box);
    box = empty_box();
  }
  d.sweep_outside += mk.outside();
  d.sweep_samples += mk.samples();
  const Box written = dilate26_or(d.hits, mk.box(), d.tmp, d.slots[size_t(dst_slot)]);
  unite(d.slot_box[size_t(dst_slot)], written);
  clear_box(d.hits, mk.box());
}

template <class SweepLink>
void swept_zone_with(const RobotModel& model, std::span<const double> q, std::span<const double> qd, double horizon_s,
                     RobotData& data, BitGrid& out, SweepLink&& sweep) {
  forward_kinematics(model, q, data);
  joint_intervals(model, q, qd, horizon_s, data);
  data.sweep_outside = 0;
  data.sweep_samples = 0;
  data.sweep_boundary_cells = 0;
  data.sweep_shortcut_cells = 0;
  for (size_t s = 0; s < data.slots.size(); ++s) {
    robot_internal::clear_box(data.slots[s], data.slot_box[s]);
    data.slot_box[s] = robot_internal::empty_box();
  }
  const int n = int(model.links().size());
  for (int k = n - 1; k >= 1; --k) sweep(model, data, k, data.slot_of_link[size_t(model.links()[size_t(k)].parent)]);
  const int root = data.slot_of_link[0];
  sweep(model, data, 0, root);
  // Coarsen to fused voxels, fill enclosed cavities (the sweeps carry only shells), and
  // copy into the workcell grid.
  // (coarse is zero outside the box the previous zone wrote: clear only that box.)
  BitGrid& coarse = data.coarse;
  robot_internal::clear_box(coarse, data.coarse_box);
  data.coarse_box = robot_internal::empty_box();
  Box cb = robot_internal::coarsen_or(data.slots[size_t(root)], data.slot_box[size_t(root)], coarse);
  out.clear();
  if (robot_internal::is_empty(cb)) return;
  cb = robot_internal::expand(cb, 1, coarse.geometry());
  data.coarse_box = cb;  // coarsen_or and the fill write inside cb only
  robot_internal::fill_cavities(coarse, cb, data.outside);
  robot_internal::or_shifted(coarse, cb, data.coarse_offset, out);
}

}  // namespace

void swept_zone(const RobotModel& model, std::span<const double> q, std::span<const double> qd, double horizon_s,
                RobotData& data, BitGrid& out) {
  swept_zone_with(model, q, qd, horizon_s, data, out, sweep_link);
}

void reference_swept_zone(const RobotModel& model, std::span<const double> q, std::span<const double> qd,
                          double horizon_s, RobotData& data, BitGrid& out) {
  swept_zone_with(model, q, qd, horizon_s, data, out, reference_sweep_link);
}

void danger_zone(const RobotModel& model, const TimingConfig& timing, std::span<const double> q,
                 std::span<const double> qd, RobotData& data, BitGrid& out) {
  swept_zone(model, q, qd, timing.danger_horizon_s(), data, out);
}

void warning_zone(const RobotModel& model, const TimingConfig& timing, std::span<const double> q,
                  std::span<const double> qd, RobotData& data, BitGrid& out) {
  swept_zone(model, q, qd, timing.warning_horizon_s(), data, out);
}

namespace {

// Upper bound on the path length of point p of `link` when every joint j moves at most
// data.joint_travel[j] (its path length): walking from the link to the base, each joint
// adds its travel times the largest lever arm the point can have about it (the current
// arm plus how far the distal joints can already have carried the point).
double path_bound(const RobotModel& model, const RobotData& d, int link, const Vec3d& p) {
  double carried = 0;
  // Configuration-independent bound on the point's distance from joint k's origin: its
  // distance from its own link origin plus the joint offsets (and prismatic ranges) between.
  double rigid = (p - d.T_world_link[size_t(link)].translation()).norm();
  for (int k = link; k > 0; k = model.links()[size_t(k)].parent) {
    const Link& l = model.links()[size_t(k)];
    const Joint& jt = model.joints()[size_t(l.joint)];
    const double travel = d.joint_travel[size_t(l.joint)];
    if (jt.type == JointType::prismatic) {
      carried += travel;
    } else {
      const double arm = std::min((p - d.T_world_link[size_t(k)].translation()).norm() + carried, rigid);
      carried += travel * arm;
    }
    rigid += l.T_parent_joint.translation().norm() +
             (jt.type == JointType::prismatic ? std::max(std::abs(jt.lower), std::abs(jt.upper)) : 0.0);
  }
  return carried;
}

// Path length of a joint over [0, T]: its speed is at most min(v_max, |qd0| + a t).
void joint_travels(const RobotModel& model, std::span<const double> qd, double T, RobotData& d) {
  for (size_t i = 0; i < model.joints().size(); ++i) {
    const Joint& j = model.joints()[i];
    const Joint& dr = model.joints()[size_t(model.dof_joints()[size_t(j.q_index)])];
    const double v0 = std::abs(qd[size_t(j.q_index)]), vm = std::max(dr.max_velocity, v0), a = dr.max_accel;
    const double t1 = (vm - v0) / a;
    const double s = T <= t1 ? v0 * T + 0.5 * a * T * T : v0 * t1 + 0.5 * a * t1 * t1 + vm * (T - t1);
    d.joint_travel[i] = s * std::abs(j.mimic_multiplier);
  }
}

Vec3d point_velocity(const RobotModel& model, const RobotData& d, std::span<const double> qd, int link,
                     const Vec3d& p) {
  Vec3d v = Vec3d::Zero();
  for (int k = link; k > 0; k = model.links()[size_t(k)].parent) {
    const int j = model.links()[size_t(k)].joint;
    const Joint& jt = model.joints()[size_t(j)];
    const Pose3d& T = d.T_world_link[size_t(k)];
    const Vec3d u = T.linear() * jt.axis;
    const double w = qd[size_t(jt.q_index)] * jt.mimic_multiplier;
    v += jt.type == JointType::prismatic ? Vec3d(u * w) : Vec3d(w * u.cross(p - T.translation()));
  }
  return v;
}

}  // namespace

StoppingDistance stopping_distance(const RobotModel& model, const TimingConfig& timing, std::span<const double> q,
                                   std::span<const double> qd, RobotData& data) {
  StoppingDistance r;
  forward_kinematics(model, q, data);
  const double t_react = timing.sensor_period_s + timing.processing_latency_s;
  auto visit = [&](auto&& f) {
    for (size_t k = 0; k < model.links().size(); ++k) {
      const VoxelModel& vm = model.links()[k].voxels;
      for (int i = 0; i < vm.shell_count; ++i) f(int(k), data.T_world_link[k] * vm.points_m[size_t(i)].cast<double>());
    }
    for (size_t t = 0; t < model.tools().size(); ++t) {
      if (!data.tool_attached[t]) continue;
      const int k = model.tools()[t].link;
      const VoxelModel& vm = model.tools()[t].voxels;
      for (int i = 0; i < vm.shell_count; ++i) f(k, data.T_world_link[size_t(k)] * vm.points_m[size_t(i)].cast<double>());
    }
  };
  visit([&](int k, const Vec3d& p) {
    const double s = point_velocity(model, data, qd, k, p).norm();
    if (s > r.fastest_point_speed_m_s) r.fastest_point_speed_m_s = s, r.fastest_link = k;
  });
  joint_travels(model, qd, t_react, data);
  double s_r = 0;
  visit([&](int k, const Vec3d& p) { s_r = std::max(s_r, path_bound(model, data, k, p)); });
  joint_travels(model, qd, timing.danger_horizon_s(), data);
  double total = 0;
  visit([&](int k, const Vec3d& p) { total = std::max(total, path_bound(model, data, k, p)); });
  r.reaction_distance_m = s_r;
  r.stopping_distance_m = std::max(0.0, total - s_r);
  return r;
}

}  // namespace cellguard
